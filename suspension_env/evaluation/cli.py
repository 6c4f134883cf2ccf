"""The ``suspension-env evaluate`` subcommand.

Wire it into a parser with :func:`add_evaluate_parser` (``suspension_env.cli`` does).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..cli_types import check_output_dir, int_at_least, output_dir, positive_float, speed_kmh
from ..controllers import CONTROLLERS
from ..envs.registration import ENV_IDS
from .evaluate import MAX_EPISODES
from .video import DEFAULT_SECONDS as DEFAULT_VIDEO_SECONDS
from .video import check_seconds, check_video_dir, record_videos, require_moviepy

DEFAULT_POLICIES = "passive,skyhook,lqr"
DEFAULT_OUT = Path("runs/evaluate")  # created with its parents; a typed --out needs its parent folder


_episodes = int_at_least(1, MAX_EPISODES)
_num_envs = int_at_least(1)
_seed = int_at_least(0)
_speed = speed_kmh
_seconds = positive_float("s")


def _road(text: str) -> str:
    from ..roads import ROAD_CLASSES  # noqa: PLC0415

    c = text.strip().upper()
    if c not in ROAD_CLASSES:
        raise argparse.ArgumentTypeError(f"must be an ISO 8608 class letter ({', '.join(ROAD_CLASSES)}), got {text!r}")
    return c


def add_evaluate_parser(subparsers: Any) -> None:
    """Add the ``evaluate`` subcommand to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    p = subparsers.add_parser(
        "evaluate",
        help="roll out policies on the same seeded episodes and compare their ride metrics",
        description="Roll out every policy on the same seeded episodes in the native vector env and print a table "
                    "(weighted RMS acceleration with its 95 % confidence interval, MTVV, VDV, RMS dynamic tire load, "
                    "max travel, airborne time, actuator power, episode return, change against passive); write it as "
                    "CSV and JSON, with plots, to --out. Loading a model .zip runs pickled code: only load files you "
                    "trust.",
    )
    p.add_argument("--env", default="suspension_env/QuarterCar-v0",
                   help=f"registered env id ({', '.join(ENV_IDS)}), a shipped env "
                        "config name (configs/envs) or an env config YAML file (default: %(default)s)")
    p.add_argument("--policy", default=DEFAULT_POLICIES,
                   help=f"comma-separated policies: {', '.join(CONTROLLERS)} (on a benchmark task's env config: "
                        "the controller tuned for the task where one is shipped; textbook:<name> is the untuned "
                        "design), pretrained:<name>, the path of a Stable-Baselines3 PPO/SAC/TD3/ARS model .zip, or a "
                        "Python factory package.module:function called with the vector env (default: %(default)s; "
                        "passive, the reference, is added when missing)")
    p.add_argument("--episodes", type=_episodes, default=10,
                   help=f"episodes per policy, at most {MAX_EPISODES} (default: %(default)s)")
    p.add_argument("--seed", type=_seed, default=0,
                   help="episode e is seeded SEED + e, the same for every policy (default: %(default)s)")
    p.add_argument("--road", type=_road, default=None, metavar="CLASS",
                   help="ISO 8608 road class letter A-H for every episode (default: the env's road)")
    p.add_argument("--speed", type=_speed, default=None, metavar="KMH",
                   help="vehicle speed in km/h for every episode, at most 300 (default: the env's speed range)")
    p.add_argument("--num-envs", type=_num_envs, default=None, metavar="N",
                   help="number of envs stepped together (default: min(episodes, 16))")
    p.add_argument("--out", type=output_dir, default=DEFAULT_OUT, metavar="DIR",
                   help="output folder for evaluation.csv, evaluation.json and the plots, created if missing; its "
                        "parent folder must exist (default: %(default)s)")
    p.add_argument("--no-plots", action="store_true", help="do not write the plots")
    p.add_argument("--no-progress", action="store_true", help="do not show the progress bar")
    p.add_argument("--video", default=None, metavar="DIR",
                   help="also record one episode per policy (episode 0: seed SEED, the same --road and --speed) as "
                        "MP4 in DIR with Gymnasium's RecordVideo; needs the video extra "
                        "(pip install \"suspension-env[video]\")")
    p.add_argument("--video-seconds", type=_seconds, default=None, metavar="S",
                   help=f"seconds of driving per video, at most the episode (default: {DEFAULT_VIDEO_SECONDS:g}; "
                        "drawing a frame takes some 10-13 ms)")
    p.set_defaults(func=cmd_evaluate)


def cmd_evaluate(args: argparse.Namespace) -> int:
    from .evaluate import REFERENCE, evaluate  # noqa: PLC0415

    policies = [s for s in (x.strip() for x in args.policy.split(",")) if s]
    video = getattr(args, "video", None)
    video_seconds = getattr(args, "video_seconds", None)
    if video is not None:  # fail before the evaluation, not after it
        require_moviepy()
        check_video_dir(video)
        check_output_dir("--video", video)  # its parent folder exists: a mistyped folder is an error
        check_seconds(video_seconds)
    elif video_seconds is not None:
        raise ValueError("--video-seconds applies to the videos: give --video DIR too")
    ev = evaluate(
        args.env, policies, args.episodes, args.seed, road_class=args.road,
        speed=None if args.speed is None else args.speed / 3.6, num_envs=args.num_envs, out_dir=args.out,
        plots=not args.no_plots, progress=not args.no_progress and sys.stderr.isatty(),
        create_parents=Path(args.out) == DEFAULT_OUT,
    )
    opts = ", ".join(f"{k}={v:g} m/s ({3.6 * v:g} km/h)" if k == "speed" else f"{k}={v}" for k, v in ev.options.items())
    print(f"{ev.env_id}, {ev.episodes} episodes from seed {ev.seed}" + (f", {opts}" if opts else ""))
    print(ev.table())
    print("written: " + ", ".join(str(p) for p in ev.files.values()))
    if video is not None:
        seconds = DEFAULT_VIDEO_SECONDS if video_seconds is None else video_seconds
        specs = policies if REFERENCE in policies else [REFERENCE, *policies]
        print(f"recording {len(specs)} video(s) of up to {seconds:g} s (episode 0, seed {ev.seed}) ...", flush=True)
        paths = record_videos(args.env, specs, video, ev.seed, ev.options or None, seconds)
        print("videos: " + ", ".join(str(p) for p in paths.values()))
    return 0
