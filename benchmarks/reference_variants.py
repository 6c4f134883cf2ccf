"""Is each shipped tuned reference a local optimum on the held-out episodes? Simple variants against it.

For every task and every shipped tuned reference, each tunable parameter is moved up and down (a factor 1.25
on a log scale, a tenth of the range on a linear one, 2 for an integer and for a log-scale one also a factor 1.5,
an integer kept inside its tuning space: past the bounds it is another controller, as `mpc_rt`'s real-time budget
bounds its horizon and samples; the other choice of a categorical one) and the variant
drives the task's held-out episodes beside the tuned design; the table gives the paired difference in return
(variant - tuned, 95 % CI). The references were tuned on training episodes only: this is the check the issue
asks for ("no simple variant beats its shipped tuned version significantly"), made after the fact.

    .venv/bin/python benchmarks/reference_variants.py [--tasks quarter_severe,...] [--only mpc_rt | --skip mpc_rt]
"""

from __future__ import annotations

import argparse

import numpy as np

from suspension_env.benchmark.spaces import space_for
from suspension_env.controllers import CONTROLLERS
from suspension_env.evaluation.report import confidence_interval
from suspension_env.evaluation.rollout import rollout
from suspension_env.tasks import get_task, task_names
from suspension_env.tasks.references import reference_env, shipped_references


def variants(kwargs: dict, space, weights) -> list[tuple[str, dict]]:
    out = []
    for p in space:
        if "." in p.name:
            head, key = p.name.split(".", 1)
            value = kwargs[head][key]
        else:
            head, key, value = None, p.name, kwargs.get(p.name)
        if value is None:
            continue
        if p.choices is not None:
            moves = [(f"{p.name}={c}", c) for c in p.choices if c != value]
        elif p.integer:  # +-2, and for a count searched on a log scale (the MPC's samples) x1.5 and /1.5
            steps = [value - 2, value + 2] + ([round(value * 1.5), round(value / 1.5)] if p.log else [])
            # inside the space: past its bounds is another controller (mpc_rt's real-time budget caps its horizon
            # and samples)
            inside = dict.fromkeys(min(max(v, int(p.low)), int(p.high)) for v in steps)
            moves = [(f"{p.name}={v}", v) for v in inside if v != value]
        elif p.log:
            moves = [(f"{p.name}x1.25", value * 1.25), (f"{p.name}/1.25", value / 1.25)]
        else:
            d = 0.1 * (p.high - p.low)
            moves = [(f"{p.name}+{d:g}", value + d), (f"{p.name}-{d:g}", value - d)]
        for label, v in moves:
            new = {k: (dict(v2) if isinstance(v2, dict) else v2) for k, v2 in kwargs.items()}
            if head is None:
                new[key] = v
            else:
                new[head][key] = v
            out.append((label, new))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tasks", default=None)
    ap.add_argument("--skip", default="", help="comma-separated references to leave out (mpc_rt: minutes per variant)")
    ap.add_argument("--only", default="", help="comma-separated references to check, the others left out")
    args = ap.parse_args()
    skip = {s.strip() for s in args.skip.split(",") if s.strip()}
    only = {s.strip() for s in args.only.split(",") if s.strip()}
    names = [t.strip() for t in args.tasks.split(",")] if args.tasks else task_names()
    print("| task | reference | tuned return | variants | best variant | best - tuned [95 % CI] | significant |")
    print("|---|---|---|---|---|---|---|")
    for name in names:
        task = get_task(name)
        for ref, rec in shipped_references(task).items():
            if ref in skip or (only and ref not in only):
                continue
            env = reference_env(task, ref, num_envs=task.episodes, info_signals=True)
            cfg = env.unwrapped.config
            cls = CONTROLLERS[ref]
            extra = {"speed": cfg.road.speed_range[0]} if cls.needs_speed and len(set(cfg.road.speed_range)) == 1 else {}
            space = space_for(ref, cfg.actuator.mode == "semi_active")

            def returns(kw: dict, cls=cls, env=env, extra=extra, task=task) -> np.ndarray:
                return rollout(env, cls(env, **kw, **extra), task.episodes, task.heldout_seed, record=0).returns

            tuned = returns(rec["kwargs"])
            best = None
            for label, kw in variants(rec["kwargs"], space, cfg.reward):
                try:
                    diff = returns(kw) - tuned
                except ValueError:
                    continue
                if best is None or diff.mean() > best[1].mean():
                    best = (label, diff)
            env.close()
            if best is None:
                continue
            m, lo, hi = confidence_interval(best[1])
            print(f"| {task.id} | {ref} | {tuned.mean():.1f} | {len(variants(rec['kwargs'], space, cfg.reward))} | "
                  f"{best[0]} | {m:+.1f} [{lo:+.1f}, {hi:+.1f}] | {'YES' if lo > 0 else 'no'} |", flush=True)


if __name__ == "__main__":
    main()
