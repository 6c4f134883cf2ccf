"""The ``benchmark`` subcommand: ``suspension-env benchmark --policy P [--tasks T1,T2] [--episodes N] [--seed S]
[--out DIR]``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..cli_types import check_output_dir, fraction_at_most, int_at_least
from ..tasks import task_names


def _fixed_value(text: str) -> tuple[str, Any]:
    """``NAME=VALUE`` of ``--fix``: the value read as YAML's scalars read (16 an int, 0.5 a float, reward a string)."""
    import yaml

    name, sep, value = text.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise argparse.ArgumentTypeError(f"must be NAME=VALUE (a tuning parameter and its value), got {text!r}")
    return name.strip(), yaml.safe_load(value)


def _progress(args: argparse.Namespace) -> bool:
    """Progress bars on a terminal only (as ``evaluate``'s): redirected, their redraws would fill the log."""
    return not args.no_progress and sys.stderr.isatty()


def cmd_benchmark(args: argparse.Namespace) -> int:
    from .run import benchmark, markdown

    if args.out is not None:
        check_output_dir("--out", args.out)
    tasks = [t.strip() for t in args.tasks.split(",") if t.strip()] if args.tasks else None
    if (args.policy is None) == (not args.leaderboard):
        raise ValueError("give --policy P (score one policy) or --leaderboard (every reference and shipped policy), "
                         "not both")
    if args.leaderboard:
        from . import leaderboard as board

        data = board.leaderboard(tasks, args.episodes, args.seed, args.out, progress=_progress(args))
        print(board.markdown(data), end="")
        if args.out is not None:
            print(f"written to {args.out}: leaderboard.json, leaderboard.md, leaderboard.png")
        return 0
    data = benchmark(args.policy, tasks, args.episodes, args.seed, args.out, progress=_progress(args))
    if args.episodes is not None or args.seed is not None:
        print("note: --episodes/--seed take another sample than the frozen protocol (exploration); the scores "
              "are not the suite's")
    print(markdown(data), end="")
    if args.out is not None:
        print(f"written to {args.out}: benchmark.json, benchmark.md, benchmark.png")
    return 0


def cmd_tune(args: argparse.Namespace) -> int:
    from ..tasks import get_task
    from .spaces import TUNING_SPACES
    from .tune import inherit, plot_convergence, ship, tune

    task = get_task(args.task)
    if args.controller == "all":
        names = [n for n in task.all_references if n in TUNING_SPACES]
    else:
        names = [c.strip() for c in args.controller.split(",") if c.strip()]
    if not names:
        raise ValueError(f"--controller: no tunable controller given for task {task.id}")
    out = Path(args.out) if args.out is not None else Path("runs") / "tune" / task.id  # the default is created
    if args.out is not None:
        check_output_dir("--out", out)
    results = []
    for name in names:
        if args.inherit:
            r = inherit(task, name, args.episodes, args.tuning_seed)
            print(f"{task.id} {name}: around the tuned base, tuning return {r.tuned_return:.1f} (textbook "
                  f"{r.textbook_return:.1f}) with {r.kwargs} on {r.episodes} episodes")
            if args.ship:
                print(f"  shipped to {ship(r)}")
            continue
        r = tune(task, name, args.trials, args.episodes, args.tuning_seed, args.seed, out / name,
                 progress=_progress(args), polish=args.polish, polish_moves=args.polish_moves,
                 polish_tol=args.polish_tol, from_shipped=args.from_shipped, fixed=dict(args.fix or []))
        results.append(r)
        gain = r.tuned_return - r.textbook_return
        print(f"{task.id} {name}: tuning return {r.tuned_return:.1f} (textbook {r.textbook_return:.1f}, "
              f"{gain:+.1f}) with {r.kwargs}; {len(r.values)} trials on {r.episodes} episodes from seed "
              f"{r.first_seed}; curve: {r.files['plot']}")
        if args.ship:
            print(f"  shipped to {ship(r)}")
    if len(results) > 1:
        print(f"convergence of every controller: {plot_convergence(results, out / 'convergence.png')}")
    return 0


def add_tune_parser(subparsers: Any) -> None:
    """Add the ``tune`` subcommand to the ``suspension-env`` sub-parsers."""
    from .spaces import tunable_names
    from .tune import POLISH_MOVES, POLISH_ROUNDS, POLISH_TOL_MAX, TUNING_EPISODES, TUNING_SEED, TUNING_TRIALS

    p = subparsers.add_parser(
        "tune", help="tune a classical controller for a task's own return on training episodes (Optuna TPE)",
        description="Tune a classical controller's parameters (design weights, gains, grid) for a task's return on "
                    "training episodes, never the held-out ones, with Optuna's seeded TPE (trial 0 is the textbook "
                    "design). Writes tuning.csv, convergence.png and reference.yaml under --out; --ship merges the "
                    "result into the package's configs/references/<task>.yaml, which evaluate and benchmark use. "
                    f"Tunable: {', '.join(tunable_names())}. Tasks: {', '.join(task_names())}.")
    p.add_argument("--task", required=True, help="the task (quarter_severe or quarter_severe-v1, ...)")
    p.add_argument("--controller", required=True,
                   help="a controller, several comma-separated, or 'all' (every tunable reference of the task)")
    p.add_argument("--trials", type=int_at_least(1, 2000), default=TUNING_TRIALS, help="Optuna trials per controller")
    p.add_argument("--episodes", type=int_at_least(2, 10_000), default=TUNING_EPISODES,
                   help="tuning episodes per trial (the same for every trial)")
    p.add_argument("--tuning-seed", type=int_at_least(0), default=TUNING_SEED,
                   help="first tuning episode seed (training seeds; a range reaching into a held-out one is refused)")
    p.add_argument("--seed", type=int_at_least(0, 2**32 - 1), default=0, help="the sampler's seed")
    p.add_argument("--polish", type=int_at_least(0, 100), default=POLISH_ROUNDS,
                   help="the most rounds of coordinate steps after the trials (default %(default)s; the polish ends "
                        "earlier where a round at its smallest step finds nothing better: converged)")
    p.add_argument("--polish-moves", choices=POLISH_MOVES, default="best",
                   help="what a polish round keeps: 'best', the best single coordinate step from the round's start "
                        "(default); 'every', each parameter's best step in turn, the next stepping from there (a "
                        "coordinate sweep, fewer rounds when several parameters still gain)")
    p.add_argument("--polish-tol", type=fraction_at_most(POLISH_TOL_MAX, "a gain relative to the return"),
                   default=0.0,
                   metavar="REL",
                   help="the gain a polish round must exceed to pay, relative to the return's size (default 0: any "
                        f"gain; at most {POLISH_TOL_MAX:g}); a round gaining less halves the step, so the polish "
                        "converges where the gains fall below it")
    p.add_argument("--out", default=None, metavar="DIR", help="output folder (default runs/tune/<task>)")
    p.add_argument("--fix", action="append", type=_fixed_value, metavar="NAME=VALUE",
                   help="hold a tuning parameter at VALUE, neither searched nor polished (repeatable; e.g. "
                        "samples=16, the sampling MPC's compute budget)")
    p.add_argument("--from-shipped", action="store_true",
                   help="also try the design the task ships for the controller as a trial (after the textbook and "
                        "the inherited ones): with few --trials the polish goes on from where the shipped one ended")
    p.add_argument("--inherit", action="store_true",
                   help="for mpc, mpc_rt, mpc_preview: take the tuned base LQR's design weights (searching nothing; "
                        "the record says so) instead of an Optuna search")
    p.add_argument("--ship", action="store_true",
                   help="write the result into the package's configs/references/<task>.yaml (in a checkout)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_tune)


def add_benchmark_parser(subparsers: Any) -> None:
    """Add the ``benchmark`` subcommand to the ``suspension-env`` sub-parsers."""
    p = subparsers.add_parser(
        "benchmark", help="score a policy on the task suite's held-out episodes (0 = passive, 100 = best reference)",
        description="Run the task suite's frozen protocol (each task's held-out episodes) for a policy and score it "
                    "per task against passive (0) and the best classical reference of its information class "
                    f"(100), with paired 95 % intervals and rliable-style aggregates. Tasks: {', '.join(task_names())}.")
    p.add_argument("--policy", default=None,
                   help="a baseline name, pretrained:<name>, a model file or a Python factory package.module:function; "
                        "several comma-separated are the training seeds of one policy; or task=P[+P2];task2=... per "
                        "task")
    p.add_argument("--leaderboard", action="store_true",
                   help="instead of one policy: every reference and every shipped policy family on every task")
    p.add_argument("--tasks", default=None, help="comma-separated task names (default: every task of the suite)")
    p.add_argument("--episodes", type=int_at_least(2), default=None,
                   help="episodes per task (default: the task's frozen number; another is an exploration run)")
    p.add_argument("--seed", type=int_at_least(0), default=None,
                   help="first episode seed (default: the task's held-out seed; another is an exploration run)")
    p.add_argument("--out", default=None, metavar="DIR", help="write benchmark.json, benchmark.md and benchmark.png")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_benchmark)
