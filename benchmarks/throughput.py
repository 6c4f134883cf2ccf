"""Environment throughput, side by side with Gymnasium's CartPole in the same process.

Single env: steps per second through ``gym.make`` (wrappers included) of both suspension envs and of
``CartPole-v1``. Vector env: env-steps per second of the native vector envs at N = 1, 64, 1024
against CartPole's native vector env at the same N (which runs on one thread); at N >= 128 also with
``num_threads=2`` (the call's cars in two parts on Numba's threads, ``--threads``). Each figure is the median of
``--repeats`` interleaved runs; the ratios are what to read (the machine is shared and noisy).

The run ends with issue 25's targets beside what it measured (the single env, N = 1024, the 1024-car reset
of the quarter car with every task's FFT roads and with the road bank).

Run: ``.venv/bin/python benchmarks/throughput.py``.
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import gymnasium as gym
import numpy as np

import suspension_env
from suspension_env.envs.core import PARTS_MIN

CARTPOLE = "CartPole-v1"
QUARTER, HALF, FULL = suspension_env.ENV_IDS[:3]
#: issue 25's targets: the single env (x CartPole), N = 1024 (x CartPoleVectorEnv), the 1024-car reset (s)
SINGLE_TARGETS = {QUARTER: 1.0, HALF: 1.0}
WIDE_N, WIDE_TARGETS = 1024, {QUARTER: 0.3, HALF: 0.15, FULL: 0.08}
RESET_N, RESET_TARGET = 1024, 0.020


def single_rate(env_id: str, steps: int, **kwargs: Any) -> float:
    env = gym.make(env_id, **kwargs)
    env.reset(seed=0)
    if env_id == CARTPOLE:
        actions = [0, 1] * (steps // 2 + 1)
    else:
        rng = np.random.default_rng(0)
        shape = env.action_space.shape
        assert shape is not None  # a Box
        actions = list(rng.uniform(-0.2, 0.2, (steps, *shape)).astype(np.float32))
    t = time.perf_counter()
    for i in range(steps):
        _, _, term, trunc, _ = env.step(actions[i])
        if term or trunc:
            env.reset()
    return steps / (time.perf_counter() - t)


def vector_rate(env_id: str, n: int, steps: int, threads: int = 1) -> float:
    kw: dict[str, Any] = {} if env_id == CARTPOLE else {"num_threads": threads}
    env = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)
    env.reset(seed=0)
    a: np.ndarray
    if env_id == CARTPOLE:
        a = np.zeros(n, dtype=np.int64)
    else:
        shape = env.action_space.shape
        assert shape is not None  # a Box
        a = np.zeros(shape, dtype=np.float32)
    t = time.perf_counter()
    for _ in range(steps):
        env.step(a)
    return n * steps / (time.perf_counter() - t)


def reset_seconds(env_id: str, n: int, threads: int = 1, synthesis: str = "fft") -> float:
    """Wall time of one ``reset(seed)`` of the native vector env of ``n`` cars (new roads, warm-up); ``synthesis``:
    the config's ``road.synthesis`` (``fft``, every task's, or ``bank``)."""
    env = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", num_threads=threads,
                       config={"road": {"synthesis": synthesis}})
    env.reset(seed=0)
    t = time.perf_counter()
    env.reset(seed=1)
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5, help="interleaved repetitions (default: %(default)s)")
    ap.add_argument("--steps", type=int, default=3000, help="single-env steps per run (default: %(default)s)")
    ap.add_argument("--sizes", default="1,64,1024", help="vector env sizes N, comma-separated (default: %(default)s)")
    ap.add_argument("--reset-size", type=int, default=1024, help="cars of the timed vector reset; 0 skips it "
                    "(default: %(default)s)")
    ap.add_argument("--threads", type=int, default=2, help="the native vector envs' num_threads of the second rows "
                    "(N >= 128 and the reset); 1 leaves them out (default: %(default)s)")
    args = ap.parse_args()
    if args.repeats < 1 or args.steps < 1 or args.reset_size < 0 or args.threads < 1:
        ap.error("--repeats, --steps and --threads must be >= 1 and --reset-size >= 0")
    threads = [1] + ([args.threads] if args.threads > 1 else [])
    ids = (CARTPOLE, *suspension_env.ENV_IDS)
    runs: dict[str, list[float]] = {i: [] for i in ids}
    for _ in range(args.repeats):
        for env_id in ids:
            runs[env_id].append(single_rate(env_id, args.steps))
    full: dict[str, list[float]] = {i: [] for i in suspension_env.ENV_IDS}  # with the per-step arrays in info
    for _ in range(args.repeats):
        runs[CARTPOLE].append(single_rate(CARTPOLE, args.steps))
        for env_id in full:
            full[env_id].append(single_rate(env_id, args.steps, info_signals=True))
    base = statistics.median(runs[CARTPOLE])
    got: list[tuple[str, str, float, float]] = []  # (what, threads, measured, target) against issue 25's targets
    print(f"single env through gym.make (median steps/s of {len(runs[CARTPOLE])} runs; episodes of 1000 steps, "
          "resets included)")
    print(f"{'env':<32s} {'steps/s':>10s} {'x CartPole':>11s}   {'info_signals=True':>17s} {'x CartPole':>11s}")
    for env_id in ids:
        med = statistics.median(runs[env_id])
        extra = f"   {statistics.median(full[env_id]):17.0f} {statistics.median(full[env_id]) / base:11.2f}" \
            if env_id in full else ""
        print(f"{env_id:<32s} {med:10.0f} {med / base:11.2f}{extra}")
        if env_id in SINGLE_TARGETS:
            got.append((f"single env {env_id.split('/')[1]} (x CartPole)", "-", med / base, SINGLE_TARGETS[env_id]))
    print("\nnative vector envs (median env-steps/s)")
    print(f"{'N':>5s} " + " ".join(f"{i:>30s}" for i in ids) + "   ratios to CartPole")
    for n in (int(x) for x in args.sizes.split(",")):
        steps = max(200, 20000 // n) if n > 1 else 1000
        ths = threads if n >= PARTS_MIN else [1]
        vr: dict[tuple[str, int], list[float]] = {(i, t): [] for i in ids for t in ths if i != CARTPOLE or t == 1}
        for _ in range(args.repeats):
            for key in vr:
                vr[key].append(vector_rate(key[0], n, steps, key[1]))
        meds = {key: statistics.median(v) for key, v in vr.items()}
        cp = meds[(CARTPOLE, 1)]
        for t in ths:
            row = [meds[(CARTPOLE, 1)]] + [meds[(i, t)] for i in ids[1:]]
            ratios = " ".join(f"{meds[(i, t)] / cp:.2f}" for i in ids[1:])
            label = f"{n:5d}" if t == 1 else f"{'':5s}"
            print(f"{label} " + " ".join(f"{x:30.0f}" for x in row) + f"   {ratios}"
                  + (f"   (num_threads={t}; CartPole's on one)" if t > 1 else ""))
            if n == WIDE_N:
                got += [(f"N = {n} {i.split('/')[1]} (x CartPoleVectorEnv)", str(t), meds[(i, t)] / cp, target)
                        for i, target in WIDE_TARGETS.items()]
    if args.reset_size:
        n = args.reset_size
        print(f"\nreset of the native vector env, N = {n} (new ISO 8608 roads, 2 s warm-up; median of {args.repeats})")
        cases = [(env_id, "fft") for env_id in suspension_env.ENV_IDS] + [(QUARTER, "bank")]
        for env_id, synthesis in cases:
            secs: dict[int, list[float]] = {t: [] for t in threads}
            for _ in range(args.repeats):
                for t in threads:
                    secs[t].append(reset_seconds(env_id, n, t, synthesis))
            for t in threads:
                sec = statistics.median(secs[t])
                print(f"{env_id:<32s} {1e3 * sec:8.0f} ms   {1e6 * sec / n:6.0f} us a car   num_threads={t}"
                      f"   road.synthesis {synthesis}")
                if env_id == QUARTER and n == RESET_N:
                    got.append((f"reset of {n} {env_id.split('/')[1]}, road.synthesis {synthesis} (ms)", str(t),
                                1e3 * sec, 1e3 * RESET_TARGET))
    if got:
        print("\nagainst issue 25's targets (this run; a ratio is met at or above its target, a reset at or below)")
        print(f"{'':56s} {'num_threads':>11s} {'measured':>9s} {'target':>7s}")
        for what, t, value, target in got:
            met = value <= target if what.startswith("reset") else value >= target
            print(f"{what:56s} {t:>11s} {value:9.2f} {target:7.2f}   {'met' if met else 'not met'}")
    print("\nNote: a suspension step is one 10 ms control period = 10 exact 1 ms physics steps with ISO 2631 "
          "filtering, reward terms and episode records; a CartPole step is one Euler step of 4 states.")


if __name__ == "__main__":
    main()
