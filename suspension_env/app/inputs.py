"""The page's inputs: fields in the units vehicle engineers type, presets, and their validation.

Everything the page lets a person type is described here once (label, unit, factor to SI, bounds),
and :func:`parse_scenario` turns the raw form values into a validated :class:`Scenario` in SI units,
or raises :class:`InputError` naming the field and what is allowed. Nothing is clipped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..analysis.modes import modes
from ..envs.config import EnvConfig
from ..envs.registration import MAX_EPISODE_STEPS
from ..models import HalfCarParams, QuarterCarParams, VehicleParams, load_vehicle
from ..roads import ROAD_CLASSES

MODELS: tuple[str, ...] = ("quarter", "half")


@dataclass(frozen=True)
class Field:
    """One numeric input: ``key`` (the params field or road/run setting), label, unit, factor to SI."""

    key: str
    label: str
    unit: str
    to_si: float  # SI value = typed value * to_si
    minimum: float  # typed units; the value must be > minimum (or >= when inclusive)
    inclusive: bool = False
    maximum: float | None = None  # typed units, inclusive

    def parse(self, raw: Any) -> float:
        """The SI value of a typed ``raw`` value, or :class:`InputError`."""
        what = f"{self.label} ({self.unit})" if self.unit else self.label
        if raw is None or (isinstance(raw, str) and not raw.strip()):
            raise InputError(self.key, f"{what}: enter a number")
        try:
            value = float(raw)
        except (TypeError, ValueError):
            hint = " (use a decimal point)" if isinstance(raw, str) and "," in raw else ""
            raise InputError(self.key, f"{what}: {raw!r} is not a number{hint}") from None
        if not math.isfinite(value):
            raise InputError(self.key, f"{what}: must be a finite number, got {raw!r}")
        low_ok = value >= self.minimum if self.inclusive else value > self.minimum
        if not low_ok:
            sign = ">=" if self.inclusive else ">"
            raise InputError(self.key, f"{what}: must be {sign} {self.minimum:g}, got {value:g}")
        if self.maximum is not None and value > self.maximum:
            raise InputError(self.key, f"{what}: must be <= {self.maximum:g}, got {value:g}")
        return value * self.to_si

    def display(self, si_value: float) -> float:
        """The typed-units value of an SI value (rounded for the form)."""
        return float(f"{si_value / self.to_si:.6g}")


class InputError(ValueError):
    """An input the page cannot use; ``key`` names the field, the message says what is allowed."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(message)
        self.key = key


_N_MM = 1e3  # N/mm -> N/m, N*s/mm -> N*s/m

VEHICLE_FIELDS: dict[str, tuple[Field, ...]] = {
    "quarter": (
        Field("ms", "Sprung mass ms", "kg", 1.0, 0.0, maximum=1e5),
        Field("mu", "Unsprung mass mu", "kg", 1.0, 0.0, maximum=1e4),
        Field("ks", "Spring stiffness ks", "N/mm", _N_MM, 0.0, maximum=1e4),
        Field("kt", "Tire stiffness kt", "N/mm", _N_MM, 0.0, maximum=1e5),
        Field("cs", "Damping coefficient c", "N·s/mm", _N_MM, 0.0, inclusive=True, maximum=1e3),
        Field("ct", "Tire damping ct", "N·s/m", 1.0, 0.0, inclusive=True, maximum=1e5),
    ),
    "half": (
        Field("ms", "Sprung mass ms", "kg", 1.0, 0.0, maximum=1e5),
        Field("iy", "Pitch inertia Iy", "kg·m²", 1.0, 0.0, maximum=1e6),
        Field("muf", "Front unsprung mass", "kg", 1.0, 0.0, maximum=1e4),
        Field("mur", "Rear unsprung mass", "kg", 1.0, 0.0, maximum=1e4),
        Field("kf", "Front spring rate", "N/mm", _N_MM, 0.0, maximum=1e4),
        Field("kr", "Rear spring rate", "N/mm", _N_MM, 0.0, maximum=1e4),
        Field("cf", "Front damping", "N·s/mm", _N_MM, 0.0, inclusive=True, maximum=1e3),
        Field("cr", "Rear damping", "N·s/mm", _N_MM, 0.0, inclusive=True, maximum=1e3),
        Field("ktf", "Front tire stiffness", "N/mm", _N_MM, 0.0, maximum=1e5),
        Field("ktr", "Rear tire stiffness", "N/mm", _N_MM, 0.0, maximum=1e5),
        Field("ctf", "Front tire damping", "N·s/m", 1.0, 0.0, inclusive=True, maximum=1e5),
        Field("ctr", "Rear tire damping", "N·s/m", 1.0, 0.0, inclusive=True, maximum=1e5),
        Field("lf", "CG to front axle lf", "m", 1.0, 0.0, maximum=10.0),
        Field("lr", "CG to rear axle lr", "m", 1.0, 0.0, maximum=10.0),
    ),
}

#: the analysis samples at 1 ms (:func:`~suspension_env.analysis.simulate`'s default step): motions and road
#: inputs faster than this are sampled fewer than ten times a period (ISO 2631-1's Wk band ends at 80 Hz)
FASTEST_HZ = 100.0
SHORTEST_EVENT = 0.01  # s, a bump or pothole must last at least ten 1 ms samples

PRESETS: dict[str, tuple[str, ...]] = {
    "quarter": ("sedan_quarter", "matlab_quarter"),
    "half": ("service_vehicle_half",),
}

ROAD_TYPES: dict[str, str] = {
    "bump": "Bump (half-sine)",
    "cosine_bump": "Bump (cosine)",
    "pothole": "Pothole (cosine)",
    "step": "Step",
    "sine": "Sine",
    "iso8608": "ISO 8608 random road",
}

#: road and run settings, typed units
HEIGHT = Field("height", "Height, depth or amplitude", "mm", 1e-3, 0.0, maximum=500.0)
LENGTH = Field("length", "Bump or pothole length, sine wavelength", "m", 1.0, 0.0, maximum=1000.0)
SPEED = Field("speed", "Vehicle speed V", "km/h", 1 / 3.6, 0.0, maximum=300.0)
# at most the envs' time limit, so that the controllers drive the whole run
DURATION = Field("duration", "Duration", "s", 1.0, 0.1, inclusive=True,
                 maximum=MAX_EPISODE_STEPS * EnvConfig.control_period)
SEED = Field("seed", "Road seed", "", 1.0, 0.0, inclusive=True, maximum=2**31 - 1)
SEAT = Field("point", "Seat position ahead of the CG", "m", 1.0, -50.0, maximum=50.0)
MAX_FORCE = Field("max_force", "Actuator force limit", "N", 1.0, 0.0, maximum=1e6)

EVENT_START = 2.0  # m ahead of the leading wheel at t = 0, where bumps, potholes, steps and sines begin
CONTROLLERS: tuple[str, ...] = ("skyhook", "groundhook", "hybrid", "lqr", "pretrained")
PRETRAINED: dict[str, str] = {"quarter": "quarter_active", "half": "half_active"}


@dataclass(frozen=True)
class Scenario:
    """A validated analysis request, SI units."""

    model: str  # "quarter" or "half"
    params: VehicleParams
    road_type: str
    events: tuple[dict[str, Any], ...]  # the road as env events (empty for ISO 8608)
    road_class: str | None
    seed: int
    speed: float  # m/s
    duration: float  # s
    point: float  # m ahead of the CG (half car)
    controllers: tuple[str, ...]
    max_force: float  # N


def preset_values(model: str, preset: str) -> dict[str, float]:
    """The form values (typed units) of a shipped preset."""
    if model not in MODELS:
        raise InputError("model", f"model must be one of {MODELS}, got {model!r}")
    if preset not in PRESETS[model]:
        raise InputError("preset", f"preset must be one of {PRESETS[model]}, got {preset!r}")
    params = load_vehicle(preset)
    return {f.key: f.display(getattr(params, f.key)) for f in VEHICLE_FIELDS[model]}


def parse_vehicle(model: str, preset: str, values: dict[str, Any]) -> VehicleParams:
    """Vehicle parameters: the preset with the typed fields replacing its values."""
    if model not in MODELS:
        raise InputError("model", f"model must be one of {MODELS}, got {model!r}")
    if preset not in PRESETS[model]:
        raise InputError("preset", f"preset must be one of {PRESETS[model]}, got {preset!r}")
    overrides = {f.key: f.parse(values.get(f.key)) for f in VEHICLE_FIELDS[model]}
    try:
        params = load_vehicle(load_vehicle(preset), overrides)
    except ValueError as exc:  # the params' own checks name the field
        raise InputError("vehicle", f"vehicle: {exc}") from None
    expected = QuarterCarParams if model == "quarter" else HalfCarParams
    if not isinstance(params, expected):
        raise InputError("preset", f"preset {preset!r} is not a {model} car")
    fastest = max(m.natural_frequency for m in modes(params))
    if fastest > FASTEST_HZ:
        raise InputError("vehicle", f"vehicle: its fastest mode is at {fastest:.4g} Hz, above the {FASTEST_HZ:g} Hz "
                                    "that the 1 ms analysis step resolves (ten samples a period); check the masses "
                                    "and stiffnesses (kg, N/mm)")
    return params


def road_events(road_type: str, height: float, length: float) -> tuple[dict[str, Any], ...]:
    """The road as env event mappings (SI), starting :data:`EVENT_START` m ahead of the leading wheel."""
    s = EVENT_START
    if road_type == "bump":
        return ({"type": "half_sine_bump", "height": height, "length": length, "start": s},)
    if road_type == "cosine_bump":
        return ({"type": "cosine_bump", "height": height, "length": length, "start": s},)
    if road_type == "pothole":
        return ({"type": "pothole", "depth": height, "length": length, "start": s},)
    if road_type == "step":
        return ({"type": "step", "height": height, "start": s},)
    if road_type == "sine":
        return ({"type": "sine", "amplitude": height, "wavelength": length, "start": s},)
    raise InputError("road_type", f"road type must be one of {tuple(ROAD_TYPES)}, got {road_type!r}")


def parse_scenario(form: dict[str, Any]) -> Scenario:
    """Validate the raw form values of one model's tab (typed units) into a :class:`Scenario` (SI)."""
    model = form.get("model")
    if model not in MODELS:
        raise InputError("model", f"model must be one of {MODELS}, got {model!r}")
    params = parse_vehicle(model, form.get("preset", ""), form)
    road_type = form.get("road_type")
    if road_type not in ROAD_TYPES:
        raise InputError("road_type", f"road type must be one of {tuple(ROAD_TYPES)}, got {road_type!r}")
    speed = SPEED.parse(form.get("speed"))
    duration = DURATION.parse(form.get("duration"))
    road_class = None
    seed = 0
    events: tuple[dict[str, Any], ...] = ()
    if road_type == "iso8608":
        road_class = str(form.get("road_class") or "").strip().upper()
        if road_class not in ROAD_CLASSES:
            raise InputError("road_class", f"ISO 8608 class: must be one of {', '.join(ROAD_CLASSES)}, "
                                           f"got {form.get('road_class')!r}")
        seed_value = SEED.parse(form.get("seed"))
        if seed_value != int(seed_value):
            raise InputError("seed", f"Road seed: must be a whole number, got {seed_value:g}")
        seed = int(seed_value)
    else:
        height = HEIGHT.parse(form.get("height"))
        length = LENGTH.parse(form.get("length")) if road_type != "step" else 0.0
        if road_type == "sine" and speed / length > FASTEST_HZ:
            raise InputError(LENGTH.key, f"{LENGTH.label} ({LENGTH.unit}): at {speed * 3.6:g} km/h a {length:g} m "
                                         f"wavelength excites {speed / length:.4g} Hz, above the {FASTEST_HZ:g} Hz "
                                         f"that the 1 ms analysis step resolves; give at least {speed / FASTEST_HZ:.3g} m")
        if road_type in ("bump", "cosine_bump", "pothole") and length / speed < SHORTEST_EVENT:
            raise InputError(LENGTH.key, f"{LENGTH.label} ({LENGTH.unit}): at {speed * 3.6:g} km/h a {length:g} m "
                                         f"event lasts {1e3 * length / speed:.3g} ms, less than the "
                                         f"{1e3 * SHORTEST_EVENT:g} ms (ten 1 ms samples) the analysis needs; give at "
                                         f"least {speed * SHORTEST_EVENT:.3g} m")
        events = road_events(road_type, height, length)
    point = SEAT.parse(form.get("point", 0.0)) if model == "half" else 0.0
    if isinstance(params, HalfCarParams) and not -params.lr <= point <= params.lf:
        raise InputError(SEAT.key, f"{SEAT.label} ({SEAT.unit}): must lie between the axles, -lr..lf = "
                                   f"[{-params.lr:g}, {params.lf:g}] m, got {point:g}")
    chosen = tuple(form.get("controllers") or ())
    bad = [c for c in chosen if c not in CONTROLLERS]
    if bad:
        raise InputError("controllers", f"controllers must be among {CONTROLLERS}, got {bad}")
    controllers = tuple(c for c in CONTROLLERS if c in chosen)  # a fixed order, whatever the clicks
    max_force = MAX_FORCE.parse(form.get("max_force", 2500.0))
    return Scenario(model, params, road_type, events, road_class, seed, speed, duration, point,
                    controllers, max_force)
