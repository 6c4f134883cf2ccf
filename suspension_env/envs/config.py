"""Environment configuration: frozen dataclasses in SI units, loadable from YAML and validated.

Every section is a dataclass; :func:`env_config` builds an :class:`EnvConfig` from keyword arguments,
a mapping, a YAML file or a shipped config name (``configs/envs/<name>.yaml``), rejecting unknown keys
with an error that names the key and lists the valid ones.
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..config_files import build_section, load_mapping
from ..iso2631 import MIN_FS
from ..models import STRUCTURED_FIELDS, VEHICLE_BUILDERS
from ..resources import data_dir
from ..roads import ROAD_CLASSES
from ..roads.layouts import LAYOUTS, EventLayout, FixedLayout, build_layout, check_event_reach, check_layout_fits
from ..roads.registry import build_event, event_names, synthesis
from ..roads.tracks import COHERENCE_MODELS
from ..validation import check_overrides, check_real, check_speed
from .reward import REWARD_TABLE

CONFIG_DIR = data_dir("configs", "envs")
ACTUATOR_MODES = ("active", "semi_active")
OBSERVATION_MODES = ("sensors", "state")
ROAD_KINDS = ("iso8608", "events")
EVENT_TYPES = event_names()


#: The largest physics step: the episode metrics weight the seat acceleration with ISO 2631-1's Wk filter,
#: whose digital design needs a sampling rate of at least MIN_FS["Wk"] = 260 Hz.
MAX_PHYSICS_DT = 1.0 / MIN_FS["Wk"]  # s


@dataclass(frozen=True)
class RoadConfig:
    """Road scenario sampled at every reset.

    ``kind="iso8608"``: a class drawn uniformly from ``classes`` and a speed uniformly from
    ``speed_range`` (m/s); the profile is new at every reset (seeded from the env's ``np_random``).
    ``kind="events"``: the fixed events in ``events`` (mappings with ``type`` in
    half_sine_bump / cosine_bump / step / pothole / sine and that road's arguments in SI units, e.g.
    ``{type: half_sine_bump, height: 0.15, length: 1.2, start: 10.0}``), positions measured from the
    leading wheel at the start of the episode; an event may name the ``side`` it lies on (``left``,
    ``right`` or ``both``, the default) for a vehicle with left and right tracks. With
    ``kind="iso8608"``, ``events`` (optional) are an event course added on top of the random road,
    placed the same way. ``events`` may instead be a mapping naming a layout drawn per episode from the
    episode's generator (``{random: {count: [5, 9], types: {...}, ...}}``, :data:`~suspension_env.roads.LAYOUTS`,
    documented in :mod:`suspension_env.roads.layouts`); the drawn events are in the reset ``info["road_events"]``.
    ``tracks``: how the left and right ISO 8608 tracks of a two-track vehicle (the full car) relate:
    ``isotropic`` (Kamash and Robson's coherence of an isotropic surface at the vehicle's track
    width; the default, ``null``), ``identical`` or ``independent``. A road without ISO 8608 tracks
    (``kind="events"``) or a single-track vehicle has nothing it could set: giving it there is an error.
    ``synthesis``: how the ISO 8608 episode roads are made (:data:`~suspension_env.roads.registry.SYNTHESES`):
    ``fft`` (the default, every task's roads), an inverse FFT per episode; ``bank``, a window of a bank of
    roads synthesised once per process (:mod:`suspension_env.roads.bank`: each episode's road has the same
    distribution, the reset no synthesis; episodes may share stretches of the bank). ``kind="events"`` has
    nothing to synthesise: ``bank`` there is an error.

    An event's ``start`` is from 0 (the leading wheel at the start of the episode; the road of the warm-up is
    behind it) to the farthest the episode reads the road (``speed_range`` max x ``episode_duration`` + the longest
    preview; one beyond is never met), and a drawn layout must fit the slowest episode; heights and lengths are bounded
    by the road events' physical limits (``validation.MAX_ROAD_HEIGHT``, ``validation.MAX_EVENT_LENGTH``).
    """

    kind: str = "iso8608"
    classes: tuple[str, ...] = ("C",)
    speed_range: tuple[float, float] = (20.0, 20.0)  # m/s (72 km/h)
    events: tuple[dict[str, Any], ...] | dict[str, Any] = ()  # a fixed course, or {<layout>: {...}} drawn per episode
    gd_n0: float | None = None  # m^3, overrides the class geometric mean when given
    tracks: str | None = None  # left/right ISO tracks of a two-track vehicle: isotropic (None), identical, independent
    synthesis: str = "fft"  # the ISO 8608 episode roads: fft (an inverse FFT per episode) or bank (roads.bank)

    def __post_init__(self) -> None:
        if self.kind not in ROAD_KINDS:
            raise ValueError(f"road.kind must be one of {ROAD_KINDS}, got {self.kind!r}")
        classes = tuple(str(c).strip().upper() for c in self.classes)
        bad = [c for c in classes if c not in ROAD_CLASSES]
        if not classes or bad:
            raise ValueError(
                f"road.classes must be a non-empty list of ISO 8608 classes {ROAD_CLASSES}, got {self.classes!r}"
            )
        object.__setattr__(self, "classes", classes)
        if isinstance(self.speed_range, (str, bytes, dict)) or not hasattr(self.speed_range, "__len__") \
                or len(self.speed_range) != 2:
            raise ValueError(f"road.speed_range must be [min, max] in m/s, got {self.speed_range!r}")
        lo, hi = (check_speed(f"road.speed_range[{i}]", v) for i, v in enumerate(self.speed_range))
        if hi < lo:
            raise ValueError(f"road.speed_range must have min <= max, got {self.speed_range!r}")
        object.__setattr__(self, "speed_range", (lo, hi))
        if isinstance(self.events, dict):  # a layout drawn per episode: {random: {...}} (roads.LAYOUTS)
            object.__setattr__(self, "_layout", build_layout(self.events, "road.events"))
            object.__setattr__(self, "events", copy.deepcopy(self.events))
        else:
            if isinstance(self.events, (str, bytes)) or not isinstance(self.events, (list, tuple)):
                raise TypeError(f"road.events must be a list of event mappings or a mapping naming a drawn layout "
                                f"{list(LAYOUTS)}, got {type(self.events).__name__} {self.events!r}")
            if self.kind == "events" and not self.events:
                raise ValueError("road.events must list at least one event when road.kind is 'events'")
            for i, ev in enumerate(self.events):
                if not isinstance(ev, dict) or ev.get("type") not in EVENT_TYPES:
                    raise ValueError(f"road.events[{i}] must be a mapping with type in {EVENT_TYPES}, got {ev!r}")
                build_event(ev, f"road.events[{i}]")  # arguments checked now, not at the first reset
            object.__setattr__(self, "events", tuple(dict(e) for e in self.events))
            object.__setattr__(self, "_layout", FixedLayout(self.events))
        if self.gd_n0 is not None:
            check_real("road.gd_n0", self.gd_n0, 0.0, open_min=True)
        if self.tracks is not None and self.tracks not in COHERENCE_MODELS:
            raise ValueError(f"road.tracks must be one of {COHERENCE_MODELS} (or null: isotropic), got {self.tracks!r}")
        if self.tracks is not None and self.kind != "iso8608":
            raise ValueError(f"road.tracks sets how the ISO 8608 tracks of a two-track vehicle relate; road.kind "
                             f"{self.kind!r} has no ISO 8608 tracks (remove road.tracks), got {self.tracks!r}")
        synthesis(self.synthesis)  # TypeError / ValueError naming road.synthesis and the registered names
        if self.synthesis != "fft" and self.kind != "iso8608":
            raise ValueError(f"road.synthesis sets how the ISO 8608 episode roads are made; road.kind {self.kind!r} "
                             f"has none (remove road.synthesis), got {self.synthesis!r}")

    @property
    def layout(self) -> EventLayout:
        """The episode events: a :class:`~suspension_env.roads.FixedLayout` of ``events``, or the layout drawn per
        episode that the ``events`` mapping names (:data:`~suspension_env.roads.LAYOUTS`)."""
        return self._layout  # type: ignore[attr-defined,no-any-return]

    @property
    def coherence(self) -> str:
        """The relation of the left and right ISO 8608 tracks: ``tracks``, or ``isotropic`` when not given."""
        return self.tracks or "isotropic"


@dataclass(frozen=True)
class ActuatorConfig:
    """Actuator between body and wheel (one per corner).

    ``active``: action in [-1, 1] commands a force ``a * max_force`` (N) added to the passive spring
    and damper; action 0 is the passive car. ``semi_active``: action in [-1, 1] sets the damper
    coefficient linearly within ``[c_min, c_max]`` (N*s/m); the device replaces the passive damper and
    can only dissipate. ``lag`` (s) is a first-order lag of the force or coefficient; ``rate_limit``
    (N/s, active only) limits how fast the commanded force may change between control steps.
    """

    mode: str = "active"
    max_force: float = 2500.0  # N
    c_min: float = 300.0  # N*s/m
    c_max: float = 5000.0  # N*s/m
    lag: float = 0.0  # s
    rate_limit: float | None = None  # N/s

    def __post_init__(self) -> None:
        if self.mode not in ACTUATOR_MODES:
            raise ValueError(f"actuator.mode must be one of {ACTUATOR_MODES}, got {self.mode!r}")
        check_real("actuator.max_force", self.max_force, 0.0, open_min=True)
        check_real("actuator.c_min", self.c_min, 0.0)
        check_real("actuator.c_max", self.c_max, 0.0, open_min=True)
        if self.c_max <= self.c_min:
            raise ValueError(f"actuator.c_max must exceed c_min, got c_min={self.c_min}, c_max={self.c_max}")
        check_real("actuator.lag", self.lag, 0.0)
        if self.rate_limit is not None:
            check_real("actuator.rate_limit", self.rate_limit, 0.0, open_min=True)


@dataclass(frozen=True)
class ObservationConfig:
    """What the agent observes.

    ``sensors``: what a production car measures (see the env docstring); ``state``: the full model
    state including the road height under each wheel and the comfort-filter states. ``preview``:
    distances ahead of each wheel (m) at which the road height is observed. ``noise``: Gaussian sensor
    noise, standard deviation as a fraction of each channel's scale.
    """

    mode: str = "sensors"
    preview: tuple[float, ...] = ()  # m
    noise: float = 0.0  # fraction of the channel scale

    def __post_init__(self) -> None:
        if self.mode not in OBSERVATION_MODES:
            raise ValueError(f"observation.mode must be one of {OBSERVATION_MODES}, got {self.mode!r}")
        if isinstance(self.preview, (str, bytes, dict)) or not isinstance(self.preview, (list, tuple)):
            raise TypeError(f"observation.preview must be a list of distances in m, got {type(self.preview).__name__} "
                            f"{self.preview!r}")
        prev = tuple(check_real(f"observation.preview[{i}]", d, 0.0) for i, d in enumerate(self.preview))
        object.__setattr__(self, "preview", prev)
        check_real("observation.noise", self.noise, 0.0)


def _check_weights(self: Any) -> None:
    for f in dataclasses.fields(self):
        check_real(f"reward.{f.name}", getattr(self, f.name), 0.0)


if TYPE_CHECKING:
    class RewardConfig:
        """The generated dataclass below, as type checkers see it: one float weight per reward term."""

        def __init__(self, **weights: float) -> None: ...
        def __getattr__(self, name: str) -> float: ...
else:
    RewardConfig = dataclasses.make_dataclass(
        "RewardConfig",
        [(t.name, float, field(default=t.default)) for t in REWARD_TABLE],
        frozen=True,
        namespace={"__post_init__": _check_weights, "__module__": __name__},
    )
RewardConfig.__doc__ = """Weights of the named reward terms; reward = -sum(weight * term) per control step.

The fields and their defaults are :data:`suspension_env.envs.reward.REWARD_TABLE`'s:

""" + "\n".join(f"* ``{t.name}`` (default {t.default:g}): {t.signal}, {t.unit}" for t in REWARD_TABLE) + """

The defaults are chosen so that the env's own LQR (:class:`suspension_env.controllers.LQR`) keeps
RMS dynamic tire load and RMS travel no higher than passive on the default road (sedan, class C,
72 km/h): it then lowers the weighted acceleration by about 9 % (tire load -1 %, travel -4 to -6 %);
more comfort costs tire load, the binding constraint. ``pitch`` = 0.4^2 and ``roll`` = 0.63^2 are
ISO 2631-1's seat factors (m/rad) squared. The half and full cars have their own defaults
(``HALF_CAR_DEFAULTS``, ``FULL_CAR_DEFAULTS``).
"""


@dataclass(frozen=True)
class EnvConfig:
    """Everything that defines an environment (SI units)."""

    vehicle: Any = "sedan_quarter"  # preset name, YAML path, mapping or params object
    vehicle_overrides: dict[str, float] = field(default_factory=dict)
    road: RoadConfig = field(default_factory=RoadConfig)
    actuator: ActuatorConfig = field(default_factory=ActuatorConfig)
    observation: ObservationConfig = field(default_factory=ObservationConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    control_period: float = 0.01  # s
    physics_dt: float = 0.001  # s
    episode_duration: float = 10.0  # s per episode: the env truncates after episode_duration / control_period steps
    warmup: float = 2.0  # s of passive driving before the episode starts (state and filters settle)
    seat: Any = 0.0  # m ahead of the CG, or [x, y] (m ahead, m left of the CG): where comfort is measured
    travel_limit: float = 0.1  # m, normalizes the travel term
    contact: str = "one_sided"
    randomization: dict[str, tuple[float, float]] = field(default_factory=dict)  # field -> [lo, hi], SI
    # the per-step signal arrays in the step's info (samples, per-corner forces and travel, contact, clipped
    # action) besides the reward terms, the cost and the body accelerations; evaluation and the app turn it on
    info_signals: bool = False

    def __post_init__(self) -> None:
        dt = check_real("physics_dt", self.physics_dt, 0.0, open_min=True)
        if dt > MAX_PHYSICS_DT * (1 + 1e-12):
            raise ValueError(
                f"physics_dt must be > 0 and <= 1/{MIN_FS['Wk']:g} s = {1e3 * MAX_PHYSICS_DT:.4g} ms (the episode "
                f"metrics' ISO 2631-1 Wk filter needs a sampling rate >= {MIN_FS['Wk']:g} Hz), got {self.physics_dt!r}"
            )
        cp = check_real("control_period", self.control_period, 0.0, open_min=True)
        ratio = cp / dt
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(f"control_period must be a whole multiple of physics_dt, got {cp} and {dt}")
        duration = check_real("episode_duration", self.episode_duration, 0.0, open_min=True)
        if round(duration / cp) < 1:
            raise ValueError(f"episode_duration must be at least one control_period ({cp:g} s), "
                             f"got {self.episode_duration!r}")
        check_real("warmup", self.warmup, 0.0)
        if not isinstance(self.randomization, dict):
            raise TypeError(f"randomization must be a mapping of vehicle field -> [low, high] (SI), e.g. "
                            f"{{'ks': [15000.0, 25000.0]}}, got {type(self.randomization).__name__} "
                            f"{self.randomization!r}")
        object.__setattr__(self, "vehicle_overrides",
                           check_overrides("vehicle_overrides", self.vehicle_overrides, STRUCTURED_FIELDS))
        if isinstance(self.seat, (list, tuple)):
            if len(self.seat) != 2:  # one item would be read as [x, 0]: on a two-track car a silent y
                raise ValueError(f"seat must be x (a number, m ahead of the CG) or [x, y] (m ahead, m left of the "
                                 f"CG), got a list of {len(self.seat)}: {self.seat!r}")
            object.__setattr__(self, "seat", tuple(check_real(f"seat[{i}]", v) for i, v in enumerate(self.seat)))
        else:
            check_real("seat", self.seat)
        check_real("travel_limit", self.travel_limit, 0.0, open_min=True)
        if not isinstance(self.info_signals, bool):
            raise TypeError(f"info_signals must be true or false, got {type(self.info_signals).__name__} "
                            f"{self.info_signals!r}")
        if self.contact not in ("one_sided", "linear"):
            raise ValueError(f"contact must be 'one_sided' or 'linear', got {self.contact!r}")
        rnd = {}
        for k, v in dict(self.randomization).items():
            if not isinstance(v, (list, tuple)) or len(v) != 2:
                raise ValueError(f"randomization.{k} must be [low, high] in SI units, got {v!r}")
            lo, hi = (check_real(f"randomization.{k}", x) for x in v)
            if hi < lo:
                raise ValueError(f"randomization.{k} must have low <= high, got {v!r}")
            rnd[k] = (lo, hi)
        object.__setattr__(self, "randomization", rnd)
        self._check_event_starts()

    def _check_event_starts(self) -> None:
        """Every fixed road event's ``start`` (from the leading wheel at the start of the episode) is from 0, since
        an event behind is driven over in the warm-up or never, to the farthest the episode reads the road (the
        fastest speed times the episode's duration, plus the longest preview): one beyond is never met. A layout
        drawn per episode must fit the shortest episode (the slowest speed times the duration)."""
        road = self.road
        if not isinstance(road, RoadConfig) or not road.events:
            return
        lo, hi = road.speed_range
        duration = self.n_steps * self.control_period
        preview = max(self.observation.preview, default=0.0) if isinstance(self.observation, ObservationConfig) else 0.0
        layout = road.layout
        if isinstance(layout, FixedLayout):
            check_event_reach(layout.events, hi * duration + preview,
                              f"the farthest the episode reads the road: road.speed_range max {hi:g} m/s x "
                              f"episode_duration {duration:g} s + max(observation.preview) {preview:g} m")
        else:
            check_layout_fits(layout, lo * duration,
                              f"road.speed_range min {lo:g} m/s x episode_duration {duration:g} s")

    @property
    def n_sub(self) -> int:
        return int(round(self.control_period / self.physics_dt))

    @property
    def n_steps(self) -> int:
        """Control steps of an episode: ``episode_duration / control_period`` (the episode's own time limit)."""
        return int(round(self.episode_duration / self.control_period))


_SECTIONS = {"road": RoadConfig, "actuator": ActuatorConfig, "observation": ObservationConfig, "reward": RewardConfig}
#: the actuator keys that apply to one mode only (the other mode would ignore them)
_MODE_KEYS = {"active": ("max_force", "rate_limit"), "semi_active": ("c_min", "c_max")}


def _check_mode_keys(section: Any, merged_into: Any = None) -> None:
    """Refuse, in one actuator mapping as written, a key of another mode than its own ``mode`` (else the mode
    of the section ``merged_into``, a mapping or an ActuatorConfig, else the default): it would be ignored."""
    if not isinstance(section, dict):
        return
    base = merged_into.get("mode") if isinstance(merged_into, dict) else getattr(merged_into, "mode", None)
    mode = section.get("mode", base or ActuatorConfig.mode)
    for other, keys in _MODE_KEYS.items():
        bad = [k for k in keys if k in section]
        if other != mode and bad and mode in _MODE_KEYS:
            raise ValueError(f"actuator.{bad[0]} applies to actuator.mode {other!r}, not {mode!r}; remove it "
                             f"(keys of mode {mode!r}: {', '.join(_MODE_KEYS[mode])}, lag)")


def env_config(
    config: EnvConfig | str | Path | dict[str, Any] | None = None,
    defaults: dict[str, Any] | None = None,
    **overrides: Any,
) -> EnvConfig:
    """Build a validated :class:`EnvConfig`.

    ``config`` is an EnvConfig, a mapping, a YAML file, or the name of a shipped config in
    ``configs/envs/``; ``defaults`` (an env's own defaults, e.g. the half car's reward weights) fill the
    top-level keys the config does not set; keyword ``overrides`` replace top-level keys (sections
    given as mappings are merged key by key into the config's section).
    """
    if config is None:
        data: dict[str, Any] = {}
    elif isinstance(config, EnvConfig):
        data = {f.name: getattr(config, f.name) for f in dataclasses.fields(EnvConfig)}
    elif isinstance(config, dict):
        data = dict(config)
    else:
        data = load_mapping(config, CONFIG_DIR, "env config")
    for k, v in (defaults or {}).items():
        data.setdefault(k, v)
    _check_mode_keys(data.get("actuator"))
    _check_mode_keys(overrides.get("actuator"), data.get("actuator"))
    for k, v in overrides.items():
        if k in _SECTIONS and isinstance(v, dict) and isinstance(data.get(k), (dict, *_SECTIONS.values())):
            base = data[k]
            base = dataclasses.asdict(base) if dataclasses.is_dataclass(base) and not isinstance(base, type) else dict(base)
            base.update(v)
            data[k] = base
        else:
            data[k] = v
    valid = [f.name for f in dataclasses.fields(EnvConfig)]
    unknown = sorted(set(data) - set(valid))
    if unknown:
        raise ValueError(f"unknown env config key(s) {unknown}; valid keys: {valid}")
    for k, cls in _SECTIONS.items():
        if k in data:
            data[k] = build_section(cls, data[k], k)
    vehicle = data.get("vehicle", "sedan_quarter")
    if not isinstance(vehicle, (str, Path, dict)) and type(vehicle) not in VEHICLE_BUILDERS:
        raise ValueError(f"vehicle must be a preset name, a YAML path, a mapping or a params object, got {vehicle!r}")
    return EnvConfig(**data)
