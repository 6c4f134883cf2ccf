"""The ``train`` command (``python train.py`` and ``suspension-env train``)."""

from __future__ import annotations

import argparse
import shlex
import signal
import sys
from typing import Any

from suspension_env.cli_types import check_output_dir, int_at_least
from suspension_env.extras import MissingExtra, require_extra

from .algorithms import ALGORITHMS

_positive_int = int_at_least(1)
_seed = int_at_least(0)


def add_train_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", default=None, metavar="YAML",
                   help="training config: a YAML file or the name of one in configs/train (default: quarter_active)")
    p.add_argument("--timesteps", type=_positive_int, default=None, help="total environment steps (overrides the config)")
    p.add_argument("--seed", type=_seed, default=None, help="random seed (overrides the config)")
    p.add_argument("--run-dir", default=None, metavar="DIR", help="run folder (default: runs/<env>-<mode>-<algo>-<time>)")
    p.add_argument("--resume", default=None, metavar="DIR", help="continue the run in DIR from its last checkpoint")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--no-evaluation", action="store_true", help="skip the final evaluation against the baselines")
    p.add_argument("--address", default=None, metavar="ADDRESS",
                   help="rllib_ppo: join the Ray cluster at ADDRESS (HEAD_IP:6379; sets RAY_ADDRESS); default: a "
                        "Ray of the run's own on this machine")


def cmd_train(args: argparse.Namespace) -> int:
    require_extra("train", "train")
    if getattr(args, "address", None):  # read by suspension_env.agents.ray_session.start_ray (the RLlib engine)
        import os

        os.environ["RAY_ADDRESS"] = args.address
    from .run import train
    from .run_folder import TrainingStopped

    if args.resume and args.config:
        raise ValueError("--resume continues a run with its own config.yaml; do not give --config too")
    if args.resume and args.run_dir:
        raise ValueError("--resume continues the run in its own folder; do not give --run-dir too")
    if args.run_dir:  # created if missing, but never a missing parent of it (a mistyped path is an error)
        check_output_dir("--run-dir", args.run_dir)
    from .callbacks import TrainingInterrupted

    try:
        result = train(
            args.config or "quarter_active", run_dir=args.run_dir, resume=args.resume,
            progress_bar=not args.no_progress, evaluate_at_end=not args.no_evaluation, timesteps=args.timesteps,
            seed=args.seed,
        )
    except TrainingStopped as exc:
        print(f"train: stopped: {exc}", file=sys.stderr)
        return 1
    except TrainingInterrupted as exc:  # before the run folder was written: nothing to resume
        print(f"train: interrupted by {exc.signal_name} before anything was written", file=sys.stderr)
        return 128 + signal.Signals[exc.signal_name].value
    if result.interrupted:
        prog = getattr(args, "resume_prog", None) or "python train.py"
        print(f"train: interrupted by {result.interrupted} at {result.timesteps} timesteps (checkpoint "
              f"{result.model_path}); resume with: {prog} --resume {shlex.quote(str(result.run_dir))}",
              file=sys.stderr)
        return 128 + signal.Signals[result.interrupted].value  # the shell's code for a death by that signal
    print(f"{result.status}: {result.timesteps} timesteps in {result.seconds:.0f} s; run folder {result.run_dir}")
    if result.evaluation is not None:
        print(result.evaluation.table())
        print(f"evaluation written to {result.run_dir / 'evaluation'}")
    return 0


def add_train_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("train", help=f"train a control policy ({', '.join(ALGORITHMS)}; see configs/train)")
    add_train_flags(p)
    p.set_defaults(func=cmd_train, resume_prog="suspension-env train")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="train.py", description="Train a suspension control policy.")
    add_train_flags(parser)
    args = parser.parse_args(argv)
    try:
        return cmd_train(args)
    except (TypeError, ValueError, MissingExtra) as exc:
        print(f"train.py: error: {exc}", file=sys.stderr)
        return 2
