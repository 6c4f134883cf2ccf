"""The ``suspension-env`` command.

Flags speak as vehicle engineers do: speed in km/h, heights in mm, lengths in m, the physics step in
ms. The Python API underneath is SI throughout.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROAD_KINDS = ("bump", "cosine-bump", "step", "pothole", "sine", "iso8608", "flat")


def _parse_set(items: list[str]) -> dict[str, float]:
    out: dict[str, float] = {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--set expects field=value (SI units), got {item!r}")
        key, value = item.split("=", 1)
        try:
            out[key.strip()] = float(value)
        except ValueError:
            raise ValueError(f"--set {key}: value must be a number, got {value!r}") from None
    return out


def _positive(name: str, value: float) -> float:
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return value


def build_road(args: argparse.Namespace) -> Any:
    """The road described by the command-line flags (heights in mm, lengths in m)."""
    from . import roads

    kind = args.road
    h = args.height / 1e3
    if kind == "bump":
        return roads.HalfSineBump(height=h, length=args.length, start=args.start)
    if kind == "cosine-bump":
        return roads.CosineBump(height=h, length=args.length, start=args.start)
    if kind == "step":
        return roads.Step(height=h, start=args.start)
    if kind == "pothole":
        return roads.Pothole(depth=h, length=args.length, start=args.start)
    if kind == "sine":
        if (args.wavelength is None) == (args.frequency is None):
            raise ValueError("--road sine needs exactly one of --wavelength (m) or --frequency (Hz)")
        if args.wavelength is not None:
            return roads.Sine(amplitude=h, wavelength=args.wavelength, start=args.start)
        return roads.Sine(amplitude=h, frequency=args.frequency, speed=args.speed / 3.6, start=args.start)
    if kind == "iso8608":
        length = args.speed / 3.6 * args.duration + 20.0
        return roads.ISO8608(road_class=args.road_class, length=length, seed=args.seed, start=0.0)
    if kind == "flat":
        return roads.Flat()
    raise ValueError(f"--road must be one of {ROAD_KINDS}, got {kind!r}")


def _add_run_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--vehicle", default="sedan_quarter",
                   help="preset name or YAML vehicle file (presets: sedan_quarter, matlab_quarter, "
                        "service_vehicle_half; default: %(default)s)")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="override a vehicle field in SI units, e.g. --set ks=18000 (repeatable)")
    p.add_argument("--road", default="bump", choices=ROAD_KINDS,
                   help="road profile: half-sine bump, one-minus-cosine bump, step, pothole, sine, "
                        "ISO 8608 random road, flat (default: %(default)s)")
    p.add_argument("--height", type=float, default=50.0,
                   help="bump height / step height / pothole depth / sine amplitude in mm (default: %(default)s)")
    p.add_argument("--length", type=float, default=1.0, help="bump or pothole length in m (default: %(default)s)")
    p.add_argument("--start", type=float, default=2.0,
                   help="distance from the front wheel to the event's leading edge at t = 0, m (default: %(default)s)")
    p.add_argument("--wavelength", type=float, default=None, help="sine road: wavelength in m")
    p.add_argument("--frequency", type=float, default=None, help="sine road: excitation frequency in Hz at --speed")
    p.add_argument("--road-class", default="C", help="ISO 8608 road class A-H (default: %(default)s)")
    p.add_argument("--seed", type=int, default=0, help="ISO 8608 road seed (default: %(default)s)")
    p.add_argument("--speed", type=float, default=36.0, help="vehicle speed in km/h (default: %(default)s)")
    p.add_argument("--duration", type=float, default=4.0, help="simulated time in s (default: %(default)s)")
    p.add_argument("--dt", type=float, default=1.0, help="physics step in ms (default: %(default)s)")
    p.add_argument("--contact", default="one_sided", choices=("one_sided", "linear"),
                   help="tire contact: one_sided (tires can lift off) or linear (default: %(default)s)")
    p.add_argument("--point", type=float, default=0.0,
                   help="half car: body point (seat) in m ahead of the CG (default: %(default)s)")


def _run(args: argparse.Namespace) -> Any:
    from .analysis.panel import results_panel
    from .models import load_vehicle

    for name in ("speed", "duration", "dt"):
        _positive(f"--{name}", getattr(args, name))
    for name in ("length",):
        _positive(f"--{name}", getattr(args, name))
    params = load_vehicle(args.vehicle, _parse_set(args.set))
    road = build_road(args)
    return results_panel(params, road, args.speed / 3.6, args.duration, dt=args.dt / 1e3,
                         contact=args.contact, point=args.point)


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        return _jsonable(obj.item())
    return obj


def cmd_analyze(args: argparse.Namespace) -> int:
    panel = _run(args)
    if args.json:
        print(json.dumps(_jsonable(panel.values), indent=2))
    else:
        print(f"suspension-env analyze: {args.vehicle}, road {args.road}, {args.speed:g} km/h, {args.duration:g} s")
        print("\n".join(panel.lines()))
    if args.plot:
        from .analysis.plots import plot_analysis

        path = plot_analysis(panel, args.plot)
        print(f"plot written to {path}", file=sys.stderr if args.json else sys.stdout)
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    panel = _run(args)
    cols = panel.result.to_columns()
    path = Path(args.csv)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(cols.keys())
        w.writerows(np.column_stack(list(cols.values())).tolist())
    print(f"{len(panel.result.t)} samples of {len(cols)} signals written to {path}")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    """The main job: train the default agent, compare it with passive, skyhook and LQR, and the passive
    analysis of the default vehicles, with plots."""
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        from agents.run import train
    except ImportError as exc:
        raise ValueError(
            f"demo trains a policy and needs the train extra (pip install 'suspension-env[train]'): {exc}"
        ) from None
    print("=== 1/2 training the default agent (configs/train/quarter_active.yaml) ===", flush=True)
    run_dir = out / f"train-{time.strftime('%Y%m%d-%H%M%S')}"
    result = train("quarter_active", run_dir=run_dir, progress_bar=not args.no_progress,
                   command=["suspension-env", "demo", "--out", str(out)])
    print(f"{result.status}: {result.timesteps} timesteps in {result.seconds:.0f} s")
    if result.evaluation is not None:
        print("\nHeld-out evaluation (seeds from 100000, class C at 72 km/h):")
        print(result.evaluation.table())
    print("\n=== 2/2 passive analysis of the default vehicles ===", flush=True)
    parser = build_parser()
    analysis = out / "analysis"
    jobs = [
        ("sedan_quarter", ["analyze", "--vehicle", "sedan_quarter", "--plot", str(analysis / "sedan_quarter.png")]),
        ("service_vehicle_half", [
            "analyze", "--vehicle", "service_vehicle_half", "--road", "bump", "--height", "150", "--length", "1.2",
            "--start", "10", "--speed", "20", "--duration", "4", "--plot", str(analysis / "service_vehicle_half.png"),
        ]),
        ("sedan_quarter_iso8608_C", [
            "analyze", "--vehicle", "sedan_quarter", "--road", "iso8608", "--road-class", "C", "--speed", "72",
            "--duration", "20", "--plot", str(analysis / "sedan_quarter_iso8608_C.png"),
        ]),
    ]
    summary = {}
    from .analysis.plots import plot_analysis

    for name, argv in jobs:
        a = parser.parse_args(argv)
        panel = _run(a)
        print(f"\n--- {name}: suspension-env {' '.join(argv)}")
        print("\n".join(panel.lines()))
        plot_analysis(panel, a.plot)
        summary[name] = _jsonable(panel.values)
    (analysis / "summary.json").write_text(json.dumps(summary, indent=2))
    print("\nWhere everything went:")
    print(f"  trained model      {result.run_dir / 'best' / 'best_model.zip'} (final: {result.model_path})")
    print(f"  training logs      {result.run_dir / 'logs'} (progress.csv, TensorBoard)")
    print(f"  evaluation         {result.run_dir / 'evaluation'} (evaluation.csv/.json, time histories, PSD, bars)")
    print(f"  passive analysis   {analysis} (plots, summary.json)")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="suspension-env",
        description="Vehicle suspension analysis and RL environments. Flags use engineering units "
                    "(km/h, mm, ms); the Python API is SI.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("analyze", help="print the results panel of a passive vehicle over a road")
    _add_run_flags(p)
    p.add_argument("--json", action="store_true", help="print the panel as JSON")
    p.add_argument("--plot", default=None, metavar="FILE", help="write the bump response and transmissibility PNG")
    p.set_defaults(func=cmd_analyze)
    p = sub.add_parser("simulate", help="simulate a passive vehicle and write the time series as CSV")
    _add_run_flags(p)
    p.add_argument("--csv", required=True, metavar="FILE", help="CSV file for the time series (SI units)")
    p.set_defaults(func=cmd_simulate)
    from .app.cli import add_app_parser
    from .evaluation.cli import add_evaluate_parser
    from .reproduction.cli import add_reproduce_parser

    add_app_parser(sub)
    add_evaluate_parser(sub)
    add_reproduce_parser(sub)
    try:
        from agents.cli import add_train_parser
    except ImportError:  # the train extra (stable-baselines3, torch) is not installed
        pass
    else:
        add_train_parser(sub)
    p = sub.add_parser("demo", help="the main job: train the default agent, compare it with passive, skyhook and "
                                    "LQR, and analyse the passive vehicles")
    p.add_argument("--out", default="runs/demo", help="output folder (default: %(default)s)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_demo)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:
        print(f"suspension-env {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
