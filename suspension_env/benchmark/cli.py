"""The ``benchmark`` subcommand: ``suspension-env benchmark --policy P [--tasks T1,T2] [--episodes N] [--seed S]
[--out DIR]``."""

from __future__ import annotations

import argparse
from typing import Any

from ..cli_types import check_output_dir, int_at_least
from ..tasks import task_names


def cmd_benchmark(args: argparse.Namespace) -> int:
    from .run import benchmark, markdown

    if args.out is not None:
        check_output_dir("--out", args.out)
    tasks = [t.strip() for t in args.tasks.split(",") if t.strip()] if args.tasks else None
    data = benchmark(args.policy, tasks, args.episodes, args.seed, args.out, progress=not args.no_progress)
    if args.episodes is not None or args.seed is not None:
        print("note: --episodes/--seed take another sample than the frozen protocol (exploration); the scores "
              "are not the suite's")
    print(markdown(data), end="")
    if args.out is not None:
        print(f"written to {args.out}: benchmark.json, benchmark.md, benchmark.png")
    return 0


def add_benchmark_parser(subparsers: Any) -> None:
    """Add the ``benchmark`` subcommand to the ``suspension-env`` sub-parsers."""
    p = subparsers.add_parser(
        "benchmark", help="score a policy on the task suite's held-out episodes (0 = passive, 100 = best reference)",
        description="Run the task suite's frozen protocol (each task's held-out episodes) for a policy and score it "
                    "per task against passive (0) and the best classical reference of its information class "
                    f"(100), with paired 95 %% intervals and rliable-style aggregates. Tasks: {', '.join(task_names())}.")
    p.add_argument("--policy", required=True,
                   help="a baseline name, pretrained:<name>, or a model file; several comma-separated are the training "
                        "seeds of one policy; or task=P[+P2];task2=... per task")
    p.add_argument("--tasks", default=None, help="comma-separated task names (default: every task of the suite)")
    p.add_argument("--episodes", type=int_at_least(2), default=None,
                   help="episodes per task (default: the task's frozen number; another is an exploration run)")
    p.add_argument("--seed", type=int_at_least(0), default=None,
                   help="first episode seed (default: the task's held-out seed; another is an exploration run)")
    p.add_argument("--out", default=None, metavar="DIR", help="write benchmark.json, benchmark.md and benchmark.png")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_benchmark)
