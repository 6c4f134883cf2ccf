"""Environment throughput, side by side with Gymnasium's CartPole in the same process.

Single env: steps per second through ``gym.make`` (wrappers included) of both suspension envs and of
``CartPole-v1``. Vector env: env-steps per second of the native vector envs at N = 1, 64, 1024
against CartPole's native vector env at the same N. Each figure is the median of ``--repeats``
interleaved runs; the ratios are what to read (the machine is shared and noisy).

Run: ``.venv/bin/python benchmarks/throughput.py``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import suspension_env

CARTPOLE = "CartPole-v1"


def single_rate(env_id: str, steps: int) -> float:
    env = gym.make(env_id)
    env.reset(seed=0)
    if env_id == CARTPOLE:
        actions = [0, 1] * (steps // 2 + 1)
    else:
        rng = np.random.default_rng(0)
        actions = list(rng.uniform(-0.2, 0.2, (steps, *env.action_space.shape)).astype(np.float32))
    t = time.perf_counter()
    for i in range(steps):
        _, _, term, trunc, _ = env.step(actions[i])
        if term or trunc:
            env.reset()
    return steps / (time.perf_counter() - t)


def vector_rate(env_id: str, n: int, steps: int) -> float:
    env = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point")
    env.reset(seed=0)
    if env_id == CARTPOLE:
        a = np.zeros(n, dtype=np.int64)
    else:
        a = np.zeros(env.action_space.shape, dtype=np.float32)
    t = time.perf_counter()
    for _ in range(steps):
        env.step(a)
    return n * steps / (time.perf_counter() - t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5, help="interleaved repetitions (default: %(default)s)")
    ap.add_argument("--steps", type=int, default=3000, help="single-env steps per run (default: %(default)s)")
    ap.add_argument("--sizes", default="1,64,1024", help="vector env sizes N, comma-separated (default: %(default)s)")
    args = ap.parse_args()
    ids = (CARTPOLE, *suspension_env.ENV_IDS)
    runs: dict[str, list[float]] = {i: [] for i in ids}
    for _ in range(args.repeats):
        for env_id in ids:
            runs[env_id].append(single_rate(env_id, args.steps))
    base = statistics.median(runs[CARTPOLE])
    print(f"single env through gym.make (median steps/s of {args.repeats} runs)")
    print(f"{'env':<32s} {'steps/s':>10s} {'x CartPole':>11s}")
    for env_id in ids:
        med = statistics.median(runs[env_id])
        print(f"{env_id:<32s} {med:10.0f} {med / base:11.2f}")
    print("\nnative vector envs (median env-steps/s)")
    print(f"{'N':>5s} " + " ".join(f"{i:>30s}" for i in ids) + "   ratios to CartPole")
    for n in (int(x) for x in args.sizes.split(",")):
        steps = max(200, 20000 // n) if n > 1 else 1000
        vr: dict[str, list[float]] = {i: [] for i in ids}
        for _ in range(args.repeats):
            for env_id in ids:
                vr[env_id].append(vector_rate(env_id, n, steps))
        meds = {i: statistics.median(v) for i, v in vr.items()}
        ratios = " ".join(f"{meds[i] / meds[CARTPOLE]:.2f}" for i in ids[1:])
        print(f"{n:5d} " + " ".join(f"{meds[i]:30.0f}" for i in ids) + f"   {ratios}")
    print("\nNote: a suspension step is one 10 ms control period = 10 exact 1 ms physics steps with ISO 2631 "
          "filtering, reward terms and episode records; a CartPole step is one Euler step of 4 states.")


if __name__ == "__main__":
    main()
