"""The page's inputs: fields in the units vehicle engineers type, presets, and their validation.

Everything the page lets a person type is described here once (label, unit, factor to SI, bounds),
and :func:`parse_scenario` turns the raw form values into a validated :class:`Scenario` in SI units,
or raises :class:`InputError` naming the field and what is allowed. Nothing is clipped.

Nothing here asks a vehicle's kind. A tab (:data:`TABS`) is a vehicle given by its default preset;
its vehicle fields are the scalar quantities of the preset's parameters and of their parts
(:mod:`.editable`: a flat parameter class's own fields, ``ks``; a vehicle built from a body and
axles, the body's and each axle's, by the dotted keys of ``load_vehicle(params, overrides)``,
``body.mass``, ``axles.front.k``), each typed in the unit its field metadata names
(:func:`~suspension_env.models.quantity`; :data:`FIELD_UNITS` is derived from them); its seat
coordinates, its road side selector and its controllers are read from the vehicle's description
(:func:`~suspension_env.models.describe`) and from the env that drives it. A new vehicle needs its
preset and a line in :data:`TABS` (a vehicle with more axles gets more fields, by the same rule); a
new field declares its unit and label where it is declared. A field's component id on the page is
``<model>-<key>`` with each "." of the key as "-" (:func:`component_id`, and back :func:`input_key`: Dash
ids cannot hold ".").
Road names come from the road registry (:mod:`suspension_env.roads.registry`); its aliases keep older
names working (``bump``).
"""

from __future__ import annotations

import inspect
import json
import math
from dataclasses import dataclass, field
from functools import cache
from typing import Any

from .. import envs
from ..analysis.modes import modes
from ..config_files import safe_load
from ..envs.config import EnvConfig, ObservationConfig, env_config
from ..envs.registration import ENV_CLASSES, MAX_EPISODE_STEPS, env_id_for
from ..models import (
    VEHICLE_BUILDERS,
    Quantity,
    Vehicle,
    VehicleParams,
    describe,
    load_vehicle,
    preset_names,
    quantities,
    vehicle_kind,
)
from ..roads import ROAD_CLASSES, ROADS, SIDES, canonical, event_names
from ..validation import MAX_EVENT_LENGTH, MAX_ROAD_HEIGHT, MAX_SPEED
from .editable import KEY_SEPARATOR, NOT_EDITED, editable_quantities, parameter_value, scalar_quantities

#: the longest text a typed field or a choice may hold (a number or a name is far shorter); a longer value is
#: refused naming the field, and messages show at most :data:`SHOWN_CHARS` characters of what was sent
MAX_TEXT = 200
SHOWN_CHARS = 40


def shown(raw: Any) -> str:
    """``repr(raw)``, cut to :data:`SHOWN_CHARS` characters: messages never echo a long value whole."""
    text = "true" if raw is True else "false" if raw is False else repr(raw)
    return text if len(text) <= SHOWN_CHARS else f"{text[:SHOWN_CHARS]}... ({len(text)} characters)"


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
    #: typed value = SI value * from_si, when that factor is exact and 1 / to_si is not (km/h: 3.6), so that the
    #: largest typed value becomes exactly the SI limit it was made from (300 km/h -> MAX_SPEED)
    from_si: float | None = None

    @property
    def title(self) -> str:
        """The label with its unit, as the page shows it and as messages name the field."""
        return f"{self.label} ({self.unit})" if self.unit else self.label

    def parse(self, raw: Any) -> float:
        """The SI value of a typed ``raw`` value, or :class:`InputError`.

        ``raw`` is what the form sends: text, or a number; anything else (a JSON ``true``, a list, an
        object) is refused, as is text longer than :data:`MAX_TEXT` characters.
        """
        what = self.title
        if raw is None or (isinstance(raw, str) and not raw.strip()):
            raise InputError(self.key, f"{what}: enter a number")
        if isinstance(raw, bool) or not isinstance(raw, (str, int, float)):
            raise InputError(self.key, f"{what}: {shown(raw)} is not a number")
        if isinstance(raw, str) and len(raw) > MAX_TEXT:
            raise InputError(self.key, f"{what}: at most {MAX_TEXT} characters, got {len(raw)} "
                                       f"(starting {raw[:SHOWN_CHARS]!r})")
        try:
            value = float(raw)
        except (TypeError, ValueError, OverflowError):
            hint = " (use a decimal point)" if isinstance(raw, str) and "," in raw else ""
            raise InputError(self.key, f"{what}: {shown(raw)} is not a number{hint}") from None
        if not math.isfinite(value):
            raise InputError(self.key, f"{what}: must be a finite number, got {shown(raw)}")
        low_ok = value >= self.minimum if self.inclusive else value > self.minimum
        if not low_ok:
            sign = ">=" if self.inclusive else ">"
            raise InputError(self.key, f"{what}: must be {sign} {self.minimum:g}, got {value:g}")
        if self.maximum is not None and value > self.maximum:
            raise InputError(self.key, f"{what}: must be <= {self.maximum:g}, got {value:g}")
        return value / self.from_si if self.from_si else value * self.to_si

    def display(self, si_value: float) -> float:
        """The typed-units value of an SI value (rounded for the form)."""
        typed = si_value * self.from_si if self.from_si else si_value / self.to_si
        return float(f"{typed:.6g}")


class InputError(ValueError):
    """An input the page cannot use; ``key`` names the field, the message says what is allowed."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(message)
        self.key = key


# ---- vehicle fields ---------------------------------------------------------------------------------
#: typed unit -> factor to SI
UNITS: dict[str, float] = {"kg": 1.0, "kg·m²": 1.0, "N/mm": 1e3, "N·s/mm": 1e3, "N·s/m": 1.0, "N/m": 1.0, "m": 1.0,
                           "m/s²": 1.0}


def quantity_field(key: str, q: Quantity) -> Field:
    """The page's field of a parameter declared with :func:`~suspension_env.models.quantity`: its label, typed
    in its ``typed`` unit (the SI unit when none), with its bounds converted to that unit."""
    unit = q.typed or q.unit
    to_si = UNITS[unit]
    maximum = None if q.maximum is None else q.maximum / to_si
    return Field(key, q.label, unit, to_si, q.minimum / to_si, inclusive=q.inclusive, maximum=maximum)


def _field_units() -> dict[str, Field]:
    out: dict[str, Field] = {}
    for cls in VEHICLE_BUILDERS:
        for key, q in quantities(cls).items():
            f = quantity_field(key, q)
            if key not in NOT_EDITED and out.setdefault(key, f) != f:
                raise ValueError(f"vehicle field {key!r} is declared with different units or labels: "
                                 f"{out[key]} and {f} ({cls.__name__})")
    return out


#: every scalar parameter of the registered parameter classes that the page edits, by field name: label, typed
#: unit, bounds (a number typed far beyond the upper one is a typo, not a vehicle). Derived from the parameter
#: classes' field metadata (:func:`~suspension_env.models.quantity`), where each field is declared; the classes'
#: docstrings give the meanings; per-corner values for the full car, per axle for the half car. The fields of a
#: vehicle's parts (``axles.front.k``) are its own (:func:`params_fields`).
FIELD_UNITS: dict[str, Field] = _field_units()


def vehicle_fields(params_class: type) -> tuple[Field, ...]:
    """The page's fields of a parameter class: its scalar (float) quantity fields, in declaration order.

    Raises
    ------
    KeyError
        If a scalar field is not declared as a quantity (no unit and label; the message names it).
    """
    return tuple(quantity_field(key, q) for key, q in scalar_quantities(params_class).items())


def params_fields(params: VehicleParams) -> tuple[Field, ...]:
    """The page's fields of vehicle parameters: the scalar quantities of the parameters and of their parts
    (:func:`~.editable.editable_quantities`: ``ks``; ``body.mass``, ``axles.front.k``), in the order of the
    vehicle's override keys."""
    return tuple(quantity_field(key, q) for key, q in editable_quantities(params).items())


# ---- tabs -------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Tab:
    """One tab of the page: the vehicle of its default ``preset`` and the road it opens on.

    The tab offers every shipped preset of the same vehicle kind (:func:`tab_presets`). ``road``
    holds the form's road and run values in typed units (road type, height mm, length m, speed
    km/h, duration s, and a ``side`` for a vehicle with left and right tracks); ``seat`` the seat
    it opens with, m ahead of and left of the CG.
    """

    key: str
    title: str
    preset: str
    road: dict[str, Any] = field(default_factory=dict)
    seat: tuple[float, float] = (0.0, 0.0)  # m


TABS: dict[str, Tab] = {t.key: t for t in (
    Tab("quarter", "Quarter car (2-DOF)", "sedan_quarter",
        {"road_type": "half_sine_bump", "height": 50.0, "length": 2.5, "speed": 36.0, "duration": 3.0}),
    Tab("half", "Half car (4-DOF pitch plane)", "service_vehicle_half",
        {"road_type": "half_sine_bump", "height": 150.0, "length": 1.2, "speed": 20.0, "duration": 4.0}),
    # the quarter car's bump under the left wheels only; the driver's seat of a left-hand-drive car
    Tab("full", "Full car (7-DOF)", "sedan_full",
        {"road_type": "half_sine_bump", "height": 50.0, "length": 2.5, "speed": 36.0, "duration": 3.0,
         "side": "left"}, seat=(0.0, 0.35)),
    # a laden truck at an urban speed over a bump under its left wheels; the driver's seat of a left-hand-drive cab
    # over the front axle
    Tab("truck", "Truck (3 axles)", "truck_3axle",
        {"road_type": "half_sine_bump", "height": 50.0, "length": 2.5, "speed": 50.0, "duration": 3.0,
         "side": "left"}, seat=(3.0, 0.5)),
)}
MODELS: tuple[str, ...] = tuple(TABS)


def _tab(model: Any) -> Tab:
    if model not in TABS:
        raise InputError("model", f"model must be one of {MODELS}, got {shown(model)}")
    return TABS[model]


@cache
def tab_params(model: str) -> VehicleParams:
    """The parameters of the tab's default preset."""
    return load_vehicle(_tab(model).preset)


def tab_vehicle(model: str) -> Vehicle:
    """The description of the tab's default preset (its dofs, corners and tracks)."""
    return describe(tab_params(model))


@cache
def tab_presets(model: str) -> tuple[str, ...]:
    """The tab's presets: its default first, then the other shipped presets that fill the same form (the same
    vehicle fields, :func:`params_fields`)."""
    tab = _tab(model)
    keys = [f.key for f in tab_fields(model)]
    others = [p for p in preset_names() if p != tab.preset and [f.key for f in params_fields(_preset_params(p))] == keys]
    return (tab.preset, *others)


@cache
def tab_fields(model: str) -> tuple[Field, ...]:
    """The vehicle fields of the tab (see :func:`params_fields`; read once a process)."""
    return params_fields(tab_params(model))


# ---- the seat ---------------------------------------------------------------------------------------
SEAT_X = Field("point", "Seat position ahead of the CG", "m", 1.0, -50.0, maximum=50.0)
SEAT_Y = Field("point_y", "Seat position left of the CG", "m", 1.0, -50.0, maximum=50.0)


def seat_fields(vehicle: Vehicle) -> tuple[Field, ...]:
    """The seat coordinates a person may choose: x where the wheels span a length, y where they span a width."""
    xs = [c.x for c in vehicle.corners]
    ys = [c.y for c in vehicle.corners]
    return tuple(f for f, values in ((SEAT_X, xs), (SEAT_Y, ys)) if max(values) > min(values))


def two_track(vehicle: Vehicle) -> bool:
    """Whether the vehicle's wheels run on a left and a right road track (the side selector applies)."""
    return {"left", "right"} <= set(vehicle.tracks)


# ---- roads ------------------------------------------------------------------------------------------
#: the analysis samples at 1 ms (:func:`~suspension_env.analysis.simulate`'s default step): motions and road
#: inputs faster than this are sampled fewer than ten times a period (ISO 2631-1's Wk band ends at 80 Hz)
FASTEST_HZ = 100.0
SHORTEST_EVENT = 0.01  # s, a bump or pothole must last at least ten 1 ms samples

ISO_ROAD = "iso8608"
#: labels of the registry's road names on the page (a name without one shows as itself)
ROAD_LABELS: dict[str, str] = {
    "half_sine_bump": "Bump (half-sine)",
    "cosine_bump": "Bump (cosine)",
    "pothole": "Pothole (cosine)",
    "step": "Step",
    "sine": "Sine",
    ISO_ROAD: "ISO 8608 random road",
}
#: the page's road types: the registry's event roads, then its random road
ROAD_TYPES: dict[str, str] = {name: ROAD_LABELS.get(name, name) for name in (*event_names(), ISO_ROAD)}

#: road and run settings, typed units
# the road events' physical limits (suspension_env.validation): heights to 0.5 m, lengths and wavelengths to 100 m
HEIGHT = Field("height", "Height, depth or amplitude", "mm", 1e-3, 0.0, maximum=MAX_ROAD_HEIGHT * 1e3)
LENGTH = Field("length", "Bump or pothole length, sine wavelength", "m", 1.0, 0.0, maximum=MAX_EVENT_LENGTH)
# the package's one speed limit (suspension_env.validation.MAX_SPEED, m/s), typed in km/h
SPEED = Field("speed", "Vehicle speed V", "km/h", 1 / 3.6, 0.0, maximum=round(MAX_SPEED * 3.6, 9), from_si=3.6)
# at most the envs' time limit, so that the controllers drive the whole run
DURATION = Field("duration", "Duration", "s", 1.0, 0.1, inclusive=True,
                 maximum=MAX_EPISODE_STEPS * EnvConfig.control_period)
SEED = Field("seed", "Road seed", "", 1.0, 0.0, inclusive=True, maximum=2**31 - 1)
MAX_FORCE = Field("max_force", "Actuator force limit", "N", 1.0, 0.0, maximum=1e6)
SIDE_LABEL = "Road side of the event"

#: event constructor argument -> the field that sets it; ``start`` is :data:`EVENT_START`
EVENT_ARGUMENTS: dict[str, Field] = {"height": HEIGHT, "depth": HEIGHT, "amplitude": HEIGHT,
                                     "length": LENGTH, "wavelength": LENGTH}
EVENT_START = 2.0  # m ahead of the leading wheel at t = 0, where bumps, potholes, steps and sines begin


def road_name(road_type: Any) -> str:
    """The registry's canonical name of a road type (aliases such as ``bump`` accepted), or InputError."""
    name = None
    if isinstance(road_type, str) and len(road_type) <= MAX_TEXT:
        try:
            name = canonical(road_type)
        except (TypeError, ValueError):
            name = None
    if name not in ROAD_TYPES:
        raise InputError("road_type", f"road type must be one of {tuple(ROAD_TYPES)}, got {shown(road_type)}")
    return name


def road_fields(road_type: str) -> dict[str, Field]:
    """Event argument -> field for the arguments of ``road_type`` the page sets (none for a random road)."""
    name = road_name(road_type)
    if name == ISO_ROAD:
        return {}
    return {arg: EVENT_ARGUMENTS[arg] for arg in inspect.signature(ROADS[name]).parameters if arg in EVENT_ARGUMENTS}


def road_events(road_type: str, height: float, length: float, side: str = "both") -> tuple[dict[str, Any], ...]:
    """The road as env event mappings (SI), starting :data:`EVENT_START` m ahead of the leading wheel.

    ``side`` (``"left"``, ``"right"`` or ``"both"``) is recorded only when it is not ``"both"``.
    """
    name = road_name(road_type)
    if name == ISO_ROAD:
        raise InputError("road_type", "the ISO 8608 road is random, not an event")
    values = {HEIGHT.key: height, LENGTH.key: length}
    event: dict[str, Any] = {"type": name, **{arg: values[f.key] for arg, f in road_fields(name).items()},
                             "start": EVENT_START}
    if side != "both":
        event["side"] = side
    return (event,)


# ---- controllers ------------------------------------------------------------------------------------
#: the env's baseline controllers the page offers, then "pretrained" (the tab's shipped policies)
BASELINE_CONTROLLERS: tuple[str, ...] = ("skyhook", "groundhook", "hybrid", "lqr", "lqr_wheelbase")
PRETRAINED = "pretrained"
ACTUATOR_MODE = "active"  # the page's actuator: a force at each corner, up to the typed limit
CONTROLLERS: tuple[str, ...] = (*BASELINE_CONTROLLERS, PRETRAINED)


def pretrained_metadata() -> dict[str, dict[str, Any]]:
    """Name -> the metadata file (env id, algorithm, ...) of every shipped pretrained policy.

    The files are read once a process (every analysis request asks which policies a tab offers); the
    mappings returned are copies.
    """
    return {name: dict(meta) for name, meta in _shipped_metadata()}


@cache
def _shipped_metadata() -> tuple[tuple[str, dict[str, Any]], ...]:
    from ..evaluation.policies import PRETRAINED_DIR, pretrained_names  # noqa: PLC0415

    out = []
    for name in pretrained_names():
        path = PRETRAINED_DIR / f"{name}.yaml"
        meta = safe_load(path.read_text(encoding="utf-8")) if path.is_file() else None
        out.append((name, meta if isinstance(meta, dict) else {}))
    return tuple(out)


def env_for(model: str) -> tuple[str, Any]:
    """The registered env id that drives the tab's vehicle and its env class (its defaults)."""
    env_id = env_id_for(vehicle_kind(tab_params(model)))
    return env_id, getattr(envs, ENV_CLASSES[env_id][0])


def env_defaults(model: str) -> dict[str, Any]:
    """The config defaults the tab's env applies where a config sets nothing (its vehicle, reward weights)."""
    cls = env_for(model)[1]
    return {"vehicle": cls.default_vehicle, **cls.default_config}


def pretrained_models(model: str) -> tuple[str, ...]:
    """The shipped pretrained policies that can drive the tab's env as the page configures it (looked up, not
    listed): trained on the env that drives the tab's vehicle, on the tab's preset as shipped (no field overrides, no
    randomization: quarter_severe's bump stops are another car), with the page's actuator mode and observation
    (an observation with road preview, or a semi-active damper command, means another interface). A task shipped
    with several training seeds is offered once, by its first seed's model (``<task>``, not ``<task>_seed1``, ...)."""
    from ..evaluation.policies import SEED_SUFFIXES  # noqa: PLC0415

    env_id = env_for(model)[0]
    further = tuple(s for s in SEED_SUFFIXES if s)
    out = []
    for name, meta in pretrained_metadata().items():
        if name.endswith(further):
            continue
        if meta.get("env_id") == env_id and _drives(model, json.dumps(meta.get("env") or {}, sort_keys=True, default=str)):
            out.append(name)
    return tuple(out)


@cache
def _drives(model: str, env_kwargs: str) -> bool:
    """Whether a policy trained on the env of ``env_kwargs`` (its metadata's ``env``, as JSON) can drive the tab's
    env as the page configures it (see :func:`pretrained_models`; decided once a process, as it reads config files)."""
    page = ObservationConfig()
    kwargs = json.loads(env_kwargs)
    try:
        trained = env_config(kwargs.pop("config", None), defaults=env_defaults(model), **kwargs)
    except (TypeError, ValueError):
        return False
    # the preset the page starts from, as shipped (a vehicle named otherwise, overridden or randomized is another car)
    same_car = trained.vehicle == _tab(model).preset and not trained.vehicle_overrides and not trained.randomization
    return same_car and trained.actuator.mode == ACTUATOR_MODE and (
        trained.observation.mode, trained.observation.preview) == (page.mode, page.preview)


def controller_choices(model: str) -> tuple[str, ...]:
    """The controllers the tab offers: the baselines, and "pretrained" when a policy is shipped for it."""
    return BASELINE_CONTROLLERS + ((PRETRAINED,) if pretrained_models(model) else ())


# ---- the form ---------------------------------------------------------------------------------------
ID_SEPARATOR = "-"  # what stands for each "." of a dotted key in a component id (no key holds "-")


def component_id(model: str, key: str, role: str = "") -> str:
    """The id of the tab's component for the input ``key`` (``truck-axles-front-k`` for ``axles.front.k``), or of
    its ``role`` element (``row``: ``truck-row-axles-front-k``). Dash ids cannot hold "."; :func:`input_key` is the
    way back."""
    if ID_SEPARATOR in key:
        raise ValueError(f"an input key cannot hold {ID_SEPARATOR!r} (it stands for {KEY_SEPARATOR!r} in component "
                         f"ids), got {key!r}")
    return ID_SEPARATOR.join((model, *((role,) if role else ()), key.replace(KEY_SEPARATOR, ID_SEPARATOR)))


def input_key(model: str, component_id: str) -> str:
    """The input key of the tab's component ``component_id`` (the inverse of :func:`component_id` without a role)."""
    prefix = f"{model}{ID_SEPARATOR}"
    if not component_id.startswith(prefix):
        raise ValueError(f"component id {component_id!r} is not of the tab {model!r}")
    return component_id[len(prefix):].replace(ID_SEPARATOR, KEY_SEPARATOR)


def text_fields(model: str) -> tuple[Field, ...]:
    """Every typed field of the tab, in page order: vehicle, seat, road, run, actuator."""
    return (*tab_fields(model), *seat_fields(tab_vehicle(model)), HEIGHT, LENGTH, SEED, SPEED, DURATION, MAX_FORCE)


def choice_keys(model: str) -> tuple[str, ...]:
    """The tab's drop-down and check-list inputs: the road type, its ISO class, the side of an event
    (for a vehicle with left and right tracks) and the controllers."""
    return ("road_type", "road_class", *(("side",) if two_track(tab_vehicle(model)) else ()), "controllers")


# ---- the request ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Scenario:
    """A validated analysis request, SI units."""

    model: str  # a key of TABS
    params: VehicleParams
    road_type: str  # the registry's canonical name
    events: tuple[dict[str, Any], ...]  # the road as env events (empty for ISO 8608)
    road_class: str | None
    seed: int
    speed: float  # m/s
    duration: float  # s
    point: tuple[float, float]  # the seat, m ahead of and left of the CG
    controllers: tuple[str, ...]
    max_force: float  # N

    @property
    def vehicle(self) -> Vehicle:
        """The description of the vehicle with its seat at :attr:`point`."""
        return describe(self.params, self.point)


def _check_preset(model: str, preset: Any) -> None:
    if not isinstance(preset, str) or preset not in tab_presets(model):
        raise InputError("preset", f"preset must be one of {tab_presets(model)}, got {shown(preset)}")


@cache
def _preset_params(preset: str) -> VehicleParams:
    """A shipped preset's parameters (frozen), read once a process: every request starts from one."""
    return load_vehicle(preset)


def preset_values(model: str, preset: str) -> dict[str, float]:
    """The form values (typed units) of a shipped preset."""
    _tab(model)
    _check_preset(model, preset)
    params = _preset_params(preset)
    return {f.key: f.display(parameter_value(params, f.key)) for f in tab_fields(model)}


def parse_vehicle(model: str, preset: str, values: dict[str, Any]) -> VehicleParams:
    """Vehicle parameters: the preset with the typed fields replacing its values."""
    _tab(model)
    _check_preset(model, preset)
    overrides = {f.key: f.parse(values.get(f.key)) for f in tab_fields(model)}
    try:
        params = load_vehicle(_preset_params(preset), overrides)
    except ValueError as exc:  # the params' own checks name the field
        raise InputError("vehicle", f"vehicle: {exc}") from None
    fastest = max(m.natural_frequency for m in modes(params))
    if fastest > FASTEST_HZ:
        raise InputError("vehicle", f"vehicle: its fastest mode is at {fastest:.4g} Hz, above the {FASTEST_HZ:g} Hz "
                                    "that the 1 ms analysis step resolves (ten samples a period); check the masses "
                                    "and stiffnesses (kg, N/mm)")
    return params


def parse_seat(model: str, params: VehicleParams, form: dict[str, Any]) -> tuple[float, float]:
    """The seat (x, y), m: the typed coordinates the vehicle lets a person choose, else the tab's default.

    The footprint rule is the package's own (:func:`~suspension_env.models.describe`): its message
    says what is allowed.
    """
    vehicle = describe(params)
    default = dict(zip((SEAT_X.key, SEAT_Y.key), _tab(model).seat, strict=True))
    chosen = {f.key: f.parse(form.get(f.key, default[f.key])) for f in seat_fields(vehicle)}
    x, y = (chosen.get(k, default[k]) for k in (SEAT_X.key, SEAT_Y.key))
    try:
        describe(params, (x, y))
    except ValueError as exc:
        xs = [c.x for c in vehicle.corners]
        key = SEAT_X.key if not min(xs) <= x <= max(xs) else SEAT_Y.key
        raise InputError(key, f"Seat position (m): {exc}") from None
    return float(x), float(y)


def parse_scenario(form: dict[str, Any]) -> Scenario:
    """Validate the raw form values of one model's tab (typed units) into a :class:`Scenario` (SI)."""
    model = _tab(form.get("model")).key
    params = parse_vehicle(model, form.get("preset", ""), form)
    vehicle = describe(params)
    name = road_name(form.get("road_type"))
    speed = SPEED.parse(form.get("speed"))
    duration = DURATION.parse(form.get("duration"))
    road_class = None
    seed = 0
    events: tuple[dict[str, Any], ...] = ()
    if name == ISO_ROAD:
        raw_class = form.get("road_class")
        road_class = raw_class.strip().upper() if isinstance(raw_class, str) and len(raw_class) <= MAX_TEXT else ""
        if road_class not in ROAD_CLASSES:
            raise InputError("road_class", f"ISO 8608 class: must be one of {', '.join(ROAD_CLASSES)}, "
                                           f"got {shown(raw_class)}")
        seed_value = SEED.parse(form.get("seed"))
        if seed_value != int(seed_value):
            raise InputError("seed", f"Road seed: must be a whole number, got {seed_value:g}")
        seed = int(seed_value)
    else:
        args = road_fields(name)
        typed = {f.key: f.parse(form.get(f.key)) for f in args.values()}
        height, length = typed.get(HEIGHT.key, 0.0), typed.get(LENGTH.key, 0.0)
        if "wavelength" in args and speed / length > FASTEST_HZ:
            raise InputError(LENGTH.key, f"{LENGTH.title}: at {speed * 3.6:g} km/h a {length:g} m "
                                         f"wavelength excites {speed / length:.4g} Hz, above the {FASTEST_HZ:g} Hz "
                                         f"that the 1 ms analysis step resolves; give at least {speed / FASTEST_HZ:.3g} m")
        if "length" in args and length / speed < SHORTEST_EVENT:
            raise InputError(LENGTH.key, f"{LENGTH.title}: at {speed * 3.6:g} km/h a {length:g} m "
                                         f"event lasts {1e3 * length / speed:.3g} ms, less than the "
                                         f"{1e3 * SHORTEST_EVENT:g} ms (ten 1 ms samples) the analysis needs; give at "
                                         f"least {speed * SHORTEST_EVENT:.3g} m")
        side = form.get("side") or "both"
        if not isinstance(side, str) or side not in SIDES:
            raise InputError("side", f"{SIDE_LABEL}: must be one of {', '.join(SIDES)}, got {shown(side)}")
        if side != "both" and not two_track(vehicle):
            raise InputError("side", f"{SIDE_LABEL}: this vehicle's wheels run on one track; only 'both' applies, "
                                     f"got {shown(side)}")
        events = road_events(name, height, length, side)
    point = parse_seat(model, params, form)
    offered = controller_choices(model)
    raw = form.get("controllers")
    raw = [] if raw is None else raw
    if not isinstance(raw, (list, tuple)) or not all(isinstance(c, str) for c in raw):
        raise InputError("controllers", f"controllers must be a list of names among {offered}, got {shown(raw)}")
    chosen = tuple(raw)
    bad = [c for c in chosen if c not in offered]
    if bad:
        raise InputError("controllers", f"controllers must be among {offered}, got {shown(bad)}")
    controllers = tuple(c for c in offered if c in chosen)  # a fixed order, whatever the clicks
    max_force = MAX_FORCE.parse(form.get("max_force", 2500.0))
    return Scenario(model, params, name, events, road_class, seed, speed, duration, point, controllers, max_force)
