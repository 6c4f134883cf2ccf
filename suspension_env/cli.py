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

from .cli_types import check_output_dir, check_output_file
from .extras import MissingExtra, require_extra
from .iso2631 import MIN_FS
from .roads.registry import ALIASES, ROADS
from .validation import MAX_EVENT_LENGTH, MAX_REACH, MAX_ROAD_HEIGHT, MAX_SPEED, check_int, check_real, check_speed

#: The ``--road`` choices: the road registry's aliases (today's CLI spellings) and canonical names.
ROAD_KINDS: tuple[str, ...] = tuple(dict.fromkeys([*ALIASES, *ROADS]))
SIDES = ("both", "left", "right")


def _parse_set(items: list[str]) -> dict[str, Any]:
    """``--set FIELD=VALUE`` items: a number, or for a field that holds a structure (a damper curve, bump stops,
    the body's dofs; also as the last part of a dotted key, ``axles.front.bump_stops``) a YAML value
    (``{compression: 0.08, extension: 0.08, stiffness: 2000000}``, ``[heave, pitch]``, ``null``)."""
    import yaml

    from .config_files import safe_load
    from .models import STRUCTURED_FIELDS

    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--set expects field=value (SI units), got {item!r}")
        key, value = (part.strip() for part in item.split("=", 1))
        if key.rsplit(".", 1)[-1] in STRUCTURED_FIELDS:
            try:
                out[key] = safe_load(value)
            except yaml.YAMLError as exc:
                raise ValueError(f"--set {key}: the value must be YAML (a mapping, a list or null), got {value!r} "
                                 f"({str(exc).splitlines()[0]})") from None
            continue
        try:
            out[key] = float(value)
        except ValueError:
            raise ValueError(f"--set {key}: value must be a number, got {value!r} (a structure is read as YAML only "
                             f"for the fields {', '.join(STRUCTURED_FIELDS)})") from None
    return out


#: The largest physics step of a run (ms): the metrics' ISO 2631-1 Wk filter needs >= 260 Hz.
MAX_DT_MS = 1e3 / MIN_FS["Wk"]
DEFAULT_DEMO_OUT = Path("runs/demo")


def _positive(name: str, value: float, unit: str) -> float:
    return check_real(name, value, 0.0, open_min=True, allowed=f"a finite number > 0 ({unit})")


def _event_arguments(name: str, args: argparse.Namespace) -> dict[str, Any]:
    """Constructor arguments (SI) of the event road ``name`` from the flags (heights in mm, lengths in m)."""
    import inspect

    from .roads import ROADS

    h = args.height / 1e3
    flags: dict[str, Any] = {"height": h, "depth": h, "amplitude": h, "length": args.length, "start": args.start}
    if name == "sine":
        if (args.wavelength is None) == (args.frequency is None):
            raise ValueError("--road sine needs exactly one of --wavelength (m) or --frequency (Hz)")
        if args.wavelength is not None:
            flags["wavelength"] = args.wavelength
        else:
            flags.update(frequency=args.frequency, speed=args.speed / 3.6)
    accepted = inspect.signature(ROADS[name]).parameters
    return {key: value for key, value in flags.items() if key in accepted}


#: the fewest samples of the run's --dt in one period of a sine road (a faster one is not resolved)
SAMPLES_PER_PERIOD = 10


def _check_event_flags(kind: str, args: argparse.Namespace) -> None:
    """The flags of the event road ``kind``, against the events' physical limits and the run: ``--height`` at
    most ``validation.MAX_ROAD_HEIGHT`` (in mm; a step may go down), ``--length`` and ``--wavelength`` at most
    ``validation.MAX_EVENT_LENGTH``, a sine's excitation frequency (``--frequency``, or ``--speed /
    --wavelength``) resolved by at least :data:`SAMPLES_PER_PERIOD` samples of ``--dt`` and its wavelength at
    most the longest, and ``--start`` from 0 to ``validation.MAX_REACH`` (as the env's road events)."""
    h_max = MAX_ROAD_HEIGHT * 1e3  # mm
    h = args.height
    if kind == "step":
        name, allowed = ("--height (the step, mm; negative: a step down)",
                         f"non-zero and at most {h_max:g} mm either way (validation.MAX_ROAD_HEIGHT)")
        if check_real(name, h, -h_max, h_max, allowed=allowed) == 0:
            raise ValueError(f"{name} must be {allowed}, got {h!r}")
    else:
        check_real("--height", h, 0.0, h_max, open_min=True, allowed=f"> 0 and <= {h_max:g} mm (validation."
                   f"MAX_ROAD_HEIGHT, above any kerb, hump or pothole a road vehicle drives over)")
    if kind in ("half_sine_bump", "cosine_bump", "pothole") and args.length > MAX_EVENT_LENGTH:
        raise ValueError(f"--length must be at most {MAX_EVENT_LENGTH:g} m (validation.MAX_EVENT_LENGTH: a longer "
                         f"undulation is the road's grade), got {args.length!r}")
    v = args.speed / 3.6
    check_real("--start", args.start, 0.0, MAX_REACH, allowed=f"from 0 (the front wheel at t = 0; the run starts at "
               f"rest on a level road) to {MAX_REACH:.3g} m (validation.MAX_REACH, farther than any run drives)")
    if kind == "sine":
        f_max = 1e3 / (SAMPLES_PER_PERIOD * args.dt)  # Hz
        if args.frequency is not None:
            f = args.frequency
            f_min = v / MAX_EVENT_LENGTH
            check_real("--frequency", f, f_min, f_max, allowed=f"from {f_min:.4g} Hz (a {MAX_EVENT_LENGTH:g} m "
                       f"wavelength at --speed {args.speed:g} km/h, validation.MAX_EVENT_LENGTH) to {f_max:.4g} Hz "
                       f"({SAMPLES_PER_PERIOD} samples a period at --dt {args.dt:g} ms)")
        elif args.wavelength is not None:
            lam = args.wavelength
            lam_min = v / f_max
            check_real("--wavelength", lam, lam_min, MAX_EVENT_LENGTH, allowed=f"from {lam_min:.4g} m (at --speed "
                       f"{args.speed:g} km/h it excites {f_max:.4g} Hz, {SAMPLES_PER_PERIOD} samples a period at --dt "
                       f"{args.dt:g} ms) to {MAX_EVENT_LENGTH:g} m (validation.MAX_EVENT_LENGTH)")


def build_road(args: argparse.Namespace, vehicle: Any = None) -> Any:
    """The road described by the command-line flags (heights in mm, lengths in m, speed in km/h).

    Road names are those of :mod:`suspension_env.roads.registry` (canonical names and aliases).
    ``--side left`` / ``right`` puts an event under one side's wheels only (a
    :class:`~suspension_env.roads.RoadPair` with a flat other track); it needs ``vehicle``, the
    description of a vehicle with left and right wheel tracks. An ISO 8608 road under such a vehicle
    is a pair of tracks of one surface (``--tracks`` sets their coherence).
    """
    from . import roads

    kind = roads.canonical(args.road)
    side = getattr(args, "side", "both")
    two_track = vehicle is not None and all(t in ("left", "right") for t in vehicle.tracks)
    tracks = getattr(args, "tracks", None)
    if tracks is not None and not (kind == "iso8608" and two_track):
        what = (f"--road {args.road} has no ISO 8608 tracks" if kind != "iso8608" else
                f"this {vehicle.kind.replace('_', ' ') if vehicle is not None else 'vehicle'} runs on one track")
        raise ValueError(f"--tracks sets how the left and right ISO 8608 tracks under a vehicle with left and right "
                         f"wheels relate; {what} (remove --tracks), got {tracks!r}")
    if side != "both":
        if kind not in roads.event_names():
            raise ValueError(f"--side {side} applies to event roads {roads.event_names()}, not to --road {args.road}")
        if not two_track:
            what = f"this {vehicle.kind.replace('_', ' ')}" if vehicle is not None else "the vehicle"
            raise ValueError(f"--side {side} needs a vehicle with left and right wheel tracks; {what} runs on one "
                             "track (use --side both)")
    if kind in roads.event_names():
        if hasattr(args, "duration") and hasattr(args, "dt"):
            _check_event_flags(kind, args)
        event = roads.build_event({"type": kind, **_event_arguments(kind, args)}, where=f"--road {args.road}")
        if side == "both":
            return event
        return roads.RoadPair(event, roads.Flat()) if side == "left" else roads.RoadPair(roads.Flat(), event)
    if kind == "iso8608":
        behind = vehicle.wheelbase if vehicle is not None else 0.0  # the trailing wheels start behind x = 0
        length = args.speed / 3.6 * args.duration + 20.0 + behind
        roads.check_synthesis_size(length, n_roads=2 if two_track else 1,
                                   what=f"road length (--speed {args.speed:g} km/h x --duration {args.duration:g} s "
                                        f"+ {20.0 + behind:g} m) / dx", remedy="shorten --duration or lower --speed")
        if two_track:
            return roads.ISO8608Pair(args.road_class, length=length, track_width=vehicle.track_width,
                                     seed=args.seed, start=-behind, coherence=tracks or "isotropic")
        return roads.ISO8608(road_class=args.road_class, length=length, seed=args.seed, start=-behind)
    if kind == "flat":
        return roads.Flat()
    raise ValueError(f"--road must be one of {ROAD_KINDS}, got {args.road!r}")


def _add_run_flags(p: argparse.ArgumentParser) -> None:
    from .models import preset_names
    from .roads import COHERENCE_MODELS

    aliases = ", ".join(f"{a} = {n}" for a, n in ALIASES.items())
    p.add_argument("--vehicle", default="sedan_quarter",
                   help=f"preset name or YAML vehicle file (presets: {', '.join(preset_names())}; "
                        "default: %(default)s)")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="override a vehicle field in SI units, e.g. --set ks=18000, an axle vehicle's by dotted key "
                        "(--set axles.front.k=320000); a damper, bump stops or dofs as YAML (--set "
                        "'axles.front.bump_stops={compression: 0.08, extension: 0.08, stiffness: 2000000}') "
                        "(repeatable)")
    p.add_argument("--road", default="bump", choices=ROAD_KINDS, metavar="ROAD",
                   help=f"road profile, one of {', '.join(ROAD_KINDS)} ({aliases}): half-sine bump, "
                        "one-minus-cosine bump, step, pothole, sine, ISO 8608 random road, flat "
                        "(default: %(default)s)")
    p.add_argument("--side", default="both", choices=SIDES,
                   help="event roads: which wheel track the event is on, both or one side only "
                        "(left/right need a vehicle with left and right wheels; default: %(default)s)")
    p.add_argument("--height", type=float, default=50.0,
                   help=f"bump height / step height / pothole depth / sine amplitude in mm, at most "
                        f"{MAX_ROAD_HEIGHT * 1e3:g} (default: %(default)s)")
    p.add_argument("--length", type=float, default=1.0,
                   help=f"bump or pothole length in m, at most {MAX_EVENT_LENGTH:g} (default: %(default)s)")
    p.add_argument("--start", type=float, default=2.0,
                   help="distance from the front wheel to the event's leading edge at t = 0, m, >= 0 "
                        "(default: %(default)s)")
    p.add_argument("--wavelength", type=float, default=None, help="sine road: wavelength in m")
    p.add_argument("--frequency", type=float, default=None,
                   help=f"sine road: excitation frequency in Hz at --speed, resolved by at least {SAMPLES_PER_PERIOD} "
                        "samples of --dt (at most 100 Hz at 1 ms)")
    p.add_argument("--road-class", default="C", help="ISO 8608 road class A-H (default: %(default)s)")
    p.add_argument("--seed", type=int, default=0, help="ISO 8608 road seed, >= 0 (default: %(default)s)")
    p.add_argument("--tracks", default=None, choices=COHERENCE_MODELS,
                   help="ISO 8608 road under a vehicle with left and right wheels: how the two tracks are "
                        "related (default: isotropic; refused where there are no such tracks)")
    p.add_argument("--speed", type=float, default=36.0,
                   help=f"vehicle speed in km/h, at most {MAX_SPEED * 3.6:g} (default: %(default)s)")
    p.add_argument("--duration", type=float, default=4.0,
                   help="simulated time in s; --duration / --dt is bounded by the memory of the run "
                        "(default: %(default)s)")
    p.add_argument("--dt", type=float, default=1.0,
                   help=f"physics step in ms, at most {MAX_DT_MS:.4g} (default: %(default)s)")
    p.add_argument("--contact", default="one_sided", choices=("one_sided", "linear"),
                   help="tire contact: one_sided (tires can lift off) or linear (default: %(default)s)")
    p.add_argument("--point", type=float, default=0.0,
                   help="body point (seat) in m ahead of the CG, between the axles (default: %(default)s)")
    p.add_argument("--point-y", type=float, default=0.0,
                   help="body point (seat) in m left of the CG, between the wheel tracks (default: %(default)s)")


def _run(args: argparse.Namespace) -> Any:
    from .analysis.panel import check_metrics_dt, results_panel
    from .analysis.simulate import check_simulation_size
    from .models import describe, load_vehicle

    check_speed("--speed", args.speed, unit="km/h")
    _positive("--duration", args.duration, "s")
    check_metrics_dt(args.dt, name="--dt", unit="ms")
    _positive("--length", args.length, "m")
    check_int("--seed", args.seed, minimum=0)
    params = load_vehicle(args.vehicle, _parse_set(args.set))
    check_simulation_size(params, args.duration, args.dt / 1e3,
                          what=f"--duration {args.duration:g} s / --dt {args.dt:g} ms",
                          remedy="shorten --duration or raise --dt")
    road = build_road(args, describe(params))
    point = (args.point, args.point_y) if args.point_y else args.point
    return results_panel(params, road, args.speed / 3.6, args.duration, dt=args.dt / 1e3,
                         contact=args.contact, point=point)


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
    if args.plot is not None:  # before the run, not after it
        check_output_file("--plot", args.plot)
    panel = _run(args)
    if args.json:
        print(json.dumps(_jsonable(panel.values), indent=2))
    else:
        side = "" if args.side == "both" else f" under the {args.side} wheels"
        print(f"suspension-env analyze: {args.vehicle}, road {args.road}{side}, {args.speed:g} km/h, "
              f"{args.duration:g} s")
        print("\n".join(panel.lines()))
    if args.plot:
        from .analysis.plots import plot_analysis

        path = plot_analysis(panel, args.plot)
        print(f"plot written to {path}", file=sys.stderr if args.json else sys.stdout)
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    check_output_file("--csv", args.csv)  # before the run, not after it
    panel = _run(args)
    cols = panel.result.to_columns()
    path = Path(args.csv)  # its folder exists (checked when the flags were parsed)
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
    if out != DEFAULT_DEMO_OUT:  # the default folder is created with its parents; a typed one needs its parent
        check_output_dir("--out", out)
    out.mkdir(parents=True, exist_ok=True)
    require_extra("demo (it trains a policy)", "train")
    from suspension_env.agents.run import train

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
        ("sedan_full_left_bump", [
            "analyze", "--vehicle", "sedan_full", "--road", "bump", "--height", "50", "--length", "1.0", "--side", "left",
            "--start", "5", "--speed", "36", "--duration", "4", "--plot", str(analysis / "sedan_full_left_bump.png"),
        ]),
    ]
    summary = {}
    from .analysis.plots import plot_analysis

    analysis.mkdir(exist_ok=True)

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
    p = sub.add_parser("analyze", help="print the results panel of a passive vehicle over a road",
                       description="Modes, step response and the metrics of one run of a passive vehicle (any "
                                   "preset: quarter, half or full car) over a road. Flags use engineering units: "
                                   "speed in km/h, heights in mm, lengths in m, the physics step in ms; "
                                   "--set takes SI units and every --json key names its unit.")
    _add_run_flags(p)
    p.add_argument("--json", action="store_true", help="print the panel as JSON")
    p.add_argument("--plot", default=None, metavar="FILE",
                   help="write the bump response and transmissibility PNG (its folder must exist)")
    p.set_defaults(func=cmd_analyze)
    p = sub.add_parser("simulate", help="simulate a passive vehicle and write the time series as CSV")
    _add_run_flags(p)
    p.add_argument("--csv", required=True, metavar="FILE",
                   help="CSV file for the time series (SI units; its folder must exist)")
    p.set_defaults(func=cmd_simulate)
    from .app.cli import add_app_parser
    from .benchmark.cli import add_benchmark_parser, add_tune_parser
    from .evaluation.cli import add_evaluate_parser
    from .reproduction.cli import add_reproduce_parser

    add_app_parser(sub)
    add_benchmark_parser(sub)
    add_tune_parser(sub)
    add_evaluate_parser(sub)
    add_reproduce_parser(sub)
    # the train and sweep commands are always listed; each names the extra it needs when it is missing
    from suspension_env.agents.cli import add_train_parser
    from suspension_env.agents.sweep_cli import add_sweep_parser

    add_train_parser(sub)
    add_sweep_parser(sub)
    p = sub.add_parser("demo", help="the main job: train the default agent, compare it with passive, skyhook and "
                                    "LQR, and analyse the passive vehicles")
    p.add_argument("--out", default=str(DEFAULT_DEMO_OUT),
                   help="output folder, created if missing; its parent folder must exist (default: %(default)s)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_demo)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except (ValueError, MissingExtra) as exc:
        print(f"suspension-env {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
