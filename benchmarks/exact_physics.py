"""The exact physics path (issue 13): env-steps/s of the tasks that leave the one-matrix path, beside CartPole.

The hard tasks step most control periods through the exact physics (contact switches located within the
step, bump stops, damper curves, the semi-active damper's state-dependent force): ``quarter_severe``
(bump stops, classes D-E at 108 km/h), ``quarter_semi_active`` (every period: the damping depends on the
state), ``quarter_course`` (bumps, potholes and steps). For each env config of ``--configs`` this measures,
in one child process per tree and round (the same Python, ``PYTHONPATH`` at the tree):

- **single**: steps/s of ``gym.make("suspension_env/QuarterCar-v0", config=...)`` over ``--episodes`` whole
  episodes (resets included) with seeded random actions in [-1, 1];
- **vector**: env-steps/s of the native vector env of ``--num-envs`` cars (``gym.make_vec``, vector entry
  point), one episode, the same actions;
- the anchor in the same process: ``CartPole-v1`` through ``gym.make`` (alternating actions, resets
  included) and CartPole's native vector env of the same N.

Trees: **after** is this working tree; **before** is ``--before REV`` (default e3dde53: the exact steps in
NumPy, the one-matrix path compiled) in a temporary ``git worktree``, removed at the end. Rounds alternate
before and after (``--repeats``, default 3); medians of the rates and of the per-process ratios to CartPole
are printed. ``--before none`` measures this tree only.

Run: ``.venv/bin/python benchmarks/exact_physics.py`` (about 4 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from training_speed import REPO, resolve_revision, worktrees  # noqa: E402

CONFIGS = ("quarter_severe", "quarter_semi_active", "quarter_course")

CHILD = r'''
import json, sys, time
import gymnasium as gym
import numpy as np
import suspension_env

configs, episodes, n = sys.argv[1].split(","), int(sys.argv[2]), int(sys.argv[3])
out = {"module": suspension_env.__file__}
env_id = "suspension_env/QuarterCar-v0"

def single(make, actions_for):
    env = make()
    env.reset(seed=0)
    acts = actions_for(env)
    env.step(acts[0])  # compiled kernels loaded (or compiled) before the clock starts
    env.reset(seed=1)
    steps, done_eps, i = 0, 0, 0
    t = time.perf_counter()
    while done_eps < episodes:
        _, _, term, trunc, _ = env.step(acts[i % len(acts)])
        steps += 1
        i += 1
        if term or trunc:
            done_eps += 1
            env.reset()
    return steps / (time.perf_counter() - t)

def vector(make, action):
    env = make()
    env.reset(seed=0)
    env.step(action(env, 0))
    env.reset(seed=1)
    steps = 1000
    acts = [action(env, k) for k in range(steps)]
    t = time.perf_counter()
    for k in range(steps):
        env.step(acts[k])
    return n * steps / (time.perf_counter() - t)

rng = np.random.default_rng(0)
cp_single = single(lambda: gym.make("CartPole-v1"), lambda env: [0, 1])
cp_vector = vector(lambda: gym.make_vec("CartPole-v1", num_envs=n, vectorization_mode="vector_entry_point"),
                   lambda env, k: np.full(n, k % 2))
out["CartPole"] = {"single": cp_single, "vector": cp_vector}
for cfg in configs:
    s = single(lambda: gym.make(env_id, config=cfg),
               lambda env: list(rng.uniform(-1, 1, (4000, *env.action_space.shape)).astype(np.float32)))
    v = vector(lambda: gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", config=cfg),
               lambda env, k: rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
    out[cfg] = {"single": s, "vector": v, "single_ratio": s / cp_single, "vector_ratio": v / cp_vector}
print("RESULT " + json.dumps(out))
'''


def run_child(tree: Path, configs: str, episodes: int, n: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    done = subprocess.run([sys.executable, "-c", CHILD, configs, str(episodes), str(n)], cwd=tree, env=env,
                          capture_output=True, text=True, timeout=1800)
    lines = [ln for ln in done.stdout.splitlines() if ln.startswith("RESULT ")]
    if done.returncode != 0 or not lines:
        raise RuntimeError(f"the benchmark child in {tree} failed: {done.stderr.strip()[-2000:]}")
    result = json.loads(lines[-1][len("RESULT "):])
    if not Path(result["module"]).resolve().is_relative_to(tree.resolve()):
        raise RuntimeError(f"the child in {tree} imported suspension_env from {result['module']}")
    return result


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--configs", default=",".join(CONFIGS), help="env configs, comma-separated (default: %(default)s)")
    ap.add_argument("--before", default="e3dde53", help="the revision to compare with, or 'none' (default: %(default)s)")
    ap.add_argument("--repeats", type=int, default=3, help="interleaved rounds (default: %(default)s)")
    ap.add_argument("--episodes", type=int, default=2, help="single-env episodes per run (default: %(default)s)")
    ap.add_argument("--num-envs", type=int, default=64, help="cars of the vector env (default: %(default)s)")
    args = ap.parse_args()
    if args.repeats < 1 or args.episodes < 1 or args.num_envs < 1:
        ap.error("--repeats, --episodes and --num-envs must be >= 1")
    configs = [c.strip() for c in args.configs.split(",") if c.strip()]
    if not configs:
        ap.error("--configs: give at least one env config")
    before = None if args.before == "none" else resolve_revision("--before", args.before)
    results: dict[str, list[dict]] = {"after": [], "before": []}
    with worktrees({"before": before} if before else {}) as (_, trees):
        labels = {"after": REPO, **trees}
        for _ in range(args.repeats):
            for label, tree in labels.items():
                results[label].append(run_child(Path(tree), ",".join(configs), args.episodes, args.num_envs))
    med = statistics.median
    for label in ("before", "after"):
        runs = results[label]
        if not runs:
            continue
        name = f"before ({args.before})" if label == "before" else "after (this tree)"
        cp_s, cp_v = med(r["CartPole"]["single"] for r in runs), med(r["CartPole"]["vector"] for r in runs)
        print(f"\n{name}: median of {len(runs)} processes; CartPole-v1 single {cp_s:,.0f} steps/s, "
              f"vector N = {args.num_envs} {cp_v:,.0f} env-steps/s")
        print(f"{'config':<22s} {'single steps/s':>15s} {'x CartPole':>11s} {'vector env-steps/s':>19s} {'x CartPole':>11s}")
        for cfg in configs:
            row = {k: med(r[cfg][k] for r in runs) for k in ("single", "single_ratio", "vector", "vector_ratio")}
            print(f"{cfg:<22s} {row['single']:15,.0f} {row['single_ratio']:11.3f} {row['vector']:19,.0f} "
                  f"{row['vector_ratio']:11.3f}")
    if results["before"]:
        print("\nspeed-up after / before (medians of the rates)")
        for cfg in configs:
            s = med(r[cfg]["single"] for r in results["after"]) / med(r[cfg]["single"] for r in results["before"])
            v = med(r[cfg]["vector"] for r in results["after"]) / med(r[cfg]["vector"] for r in results["before"])
            print(f"{cfg:<22s} single {s:6.1f} x   vector {v:6.1f} x")


if __name__ == "__main__":
    main()
