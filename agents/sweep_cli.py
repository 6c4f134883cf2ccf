"""The ``sweep`` command (``suspension-env sweep``): a Ray Tune sweep over a training config."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from suspension_env.cli_types import int_at_least
from suspension_env.extras import MissingExtra, require_extra

_positive_int = int_at_least(1)


def add_sweep_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", required=True, metavar="YAML",
                   help="sweep config: a YAML file or the name of one in configs/sweeps (e.g. quarter_active_ppo)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default: sweeps/<config>-<time>); with --resume, the sweep's folder")
    p.add_argument("--resume", default=None, metavar="DIR",
                   help="continue the interrupted sweep in DIR (finished trials are not rerun)")
    p.add_argument("--num-samples", type=_positive_int, default=None,
                   help="configurations to draw (overrides the config; each runs on every grid value)")
    p.add_argument("--max-concurrent", type=_positive_int, default=None, help="trials running at once")
    p.add_argument("--address", default=None, metavar="ADDRESS",
                   help="join a running Ray cluster (HEAD_IP:6379, or 'auto': the one `ray start` recorded on "
                        "this machine; see docs/ray_cluster.md); default: a Ray of its own on this machine's CPUs")
    p.add_argument("--num-cpus", type=_positive_int, default=None,
                   help="CPUs of the embedded Ray (default: all of this machine's)")
    p.add_argument("--timesteps", type=_positive_int, default=None,
                   help="every trial's total environment steps (overrides the config: for smoke runs)")


def cmd_sweep(args: argparse.Namespace) -> int:
    import time

    require_extra("sweep (Ray Tune and Optuna running training runs)", "train", "ray")
    from .sweep import sweep
    from .sweep_results import SweepFailed

    if args.resume and args.out:
        raise ValueError("--resume continues the sweep in its own folder; do not give --out too")
    if args.address is not None and args.num_cpus is not None:
        raise ValueError("--num-cpus sizes the embedded Ray; a cluster joined with --address has its own CPUs")
    name = Path(args.config).stem
    out = args.resume or args.out or f"sweeps/{name}-{time.strftime('%Y%m%d-%H%M%S')}"
    try:
        result = sweep(args.config, out, resume=args.resume is not None, address=args.address,
                       num_cpus=args.num_cpus, timesteps=args.timesteps, num_samples=args.num_samples,
                       max_concurrent=args.max_concurrent)
    except SweepFailed as exc:
        print(f"suspension-env sweep: {exc}", file=sys.stderr)
        return 1
    if result.best_config is not None:
        print(f"results in {result.out} (results.csv, results.json, summary.txt, metric.png); best configuration: "
              f"{result.best_config}")
    else:
        print(f"no trial has reported yet; the trials so far are in {result.out} (results.csv, results.json, "
              "summary.txt)")
    if not result.finished:
        print("the sweep was interrupted before every trial ended (the results above are partial); continue it "
              f"with: {resume_command(args, result.out)}")
        return 130
    failed = [r["trial_id"] for r in result.rows if str(r["status"]).startswith("error")]
    if failed:
        print(f"suspension-env sweep: {len(failed)} of {len(result.rows)} trial(s) ended in an error after their "
              f"retries ({', '.join(failed)}); their errors are under {result.out / 'tune'}", file=sys.stderr)
        return 1
    return 0


def resume_command(args: argparse.Namespace, out: Path) -> str:
    """The command that continues this sweep: the same config, cluster address and CPUs."""
    import shlex

    cmd = ["suspension-env", "sweep", "--config", str(args.config), "--resume", str(out)]
    if args.address is not None:
        cmd += ["--address", str(args.address)]
    if args.num_cpus is not None:
        cmd += ["--num-cpus", str(args.num_cpus)]
    return shlex.join(cmd)


def add_sweep_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("sweep", help="a Ray Tune sweep of training runs (see configs/sweeps)")
    add_sweep_flags(p)
    p.set_defaults(func=cmd_sweep)


def main(argv: list[str] | None = None) -> int:
    """``python -m suspension_env.agents.sweep_cli``: the same as ``suspension-env sweep``."""
    parser = argparse.ArgumentParser(prog="suspension-env sweep", description="A Ray Tune sweep of training runs.")
    add_sweep_flags(parser)
    args = parser.parse_args(argv)
    try:
        return cmd_sweep(args)
    except (TypeError, ValueError, MissingExtra) as exc:
        print(f"suspension-env sweep: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
