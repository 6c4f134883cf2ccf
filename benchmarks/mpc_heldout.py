"""The MPC targets on the held-out episodes: the task's shipped `mpc_rt` (tuned, or built around the tuned LQR)
and, with ``--full``, the shipped `mpc` against the tuned LQR, paired over the task's 32 held-out episodes (95 %
CI), with the textbook LQR beside them.

    .venv/bin/python benchmarks/mpc_heldout.py quarter_severe quarter_course [--full] [--out FILE.json]

The full `mpc` takes some 50 ms per car and step: about 25 minutes per task on this machine.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable

from suspension_env.controllers import LQR, MPC, Controller
from suspension_env.evaluation.report import confidence_interval
from suspension_env.evaluation.rollout import rollout
from suspension_env.tasks import get_task
from suspension_env.tasks.references import reference, reference_env, tuned_kwargs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tasks", nargs="+")
    ap.add_argument("--out", default=None)
    ap.add_argument("--full", action="store_true", help="also the full mpc (about 25 minutes per task)")
    args = ap.parse_args()
    out = {}
    for name in args.tasks:
        task = get_task(name)
        tuned = tuned_kwargs(task, "lqr")
        if tuned is None:
            raise SystemExit(f"{task.id}: no tuned lqr shipped (suspension-env tune --task {name} --controller lqr "
                             "--ship)")
        env = reference_env(task, "mpc", num_envs=task.episodes, info_signals=True)
        w = tuned["reward"]
        # each called with no arguments (the defaults bind this task's env and weights)
        makers: dict[str, Callable[..., Controller]] = {
            "lqr_tuned": lambda env=env, w=w: LQR(env, reward=w), "lqr_textbook": lambda env=env: LQR(env),
            "mpc_rt": lambda env=env, task=task: reference(task, "mpc_rt", env)}
        if args.full:  # the full MPC around the tuned LQR, its terminal cost priced as the tuned mpc_rt's
            cost = (tuned_kwargs(task, "mpc_rt") or {}).get("terminal_cost", "reward")
            makers["mpc"] = lambda env=env, w=w, cost=cost: MPC(env, lqr_reward=w, terminal_cost=cost)
        print(f"{task.id}: mpc_rt {tuned_kwargs(task, 'mpc_rt')}", flush=True)
        rows = {}
        for label, make in makers.items():
            t = time.perf_counter()
            rows[label] = rollout(env, make(), task.episodes, task.heldout_seed, record=0).returns
            print(f"{task.id} {label}: return {rows[label].mean():.1f} ({time.perf_counter() - t:.0f} s)", flush=True)
        env.close()
        for label in [k for k in ("mpc", "mpc_rt", "lqr_textbook") if k in rows]:
            m, lo, hi = confidence_interval(rows[label] - rows["lqr_tuned"])
            print(f"{task.id}: {label} - tuned lqr = {m:+.1f} [{lo:+.1f}, {hi:+.1f}]", flush=True)
        out[task.id] = {k: v.tolist() for k, v in rows.items()}
    if args.out:
        with open(args.out, "w", encoding="utf-8") as fh:
            json.dump(out, fh)


if __name__ == "__main__":
    main()
