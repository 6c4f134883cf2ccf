"""Event layouts: the events of an episode's road, fixed or drawn per episode from a distribution.

An env config's ``road.events`` is either a list of event mappings (a fixed course, the same in every episode:
:class:`FixedLayout`) or a mapping that names one layout of :data:`LAYOUTS` and gives its parameters, e.g.::

    events:
      random:
        count: [5, 9]
        first: 5.0
        clearance: 5.0
        gap: 2.0
        types:
          half_sine_bump: {weight: 2, height: [0.04, 0.12], length: [0.4, 1.0]}
          pothole: {weight: 2, depth: [0.04, 0.08], length: [0.3, 0.8], shape: [cosine, rectangular]}
          step: {weight: 2, height: [0.04, 0.06], ramp_length: [0.05, 0.2]}

Every layout turns the episode's random generator and the distance the episode drives into the episode's
event mappings (:meth:`EventLayout.draw`), positions measured from the leading wheel at the start of the
episode, as a fixed course's are. A layout is registered in :data:`LAYOUTS` by name: a new one is a class with
``from_mapping``, ``draw`` and ``min_distance``.

:class:`RandomLayout` (``random``) draws, from the episode's generator and in this order:

1. the number of events ``n``, uniform on the integers ``count[0] .. count[1]``;
2. for each event ``k = 0 .. n - 1``, in road order:

   a. its type, from ``types`` with probabilities proportional to the ``weight`` of each (default 1);
   b. its arguments in the order of the event's constructor: a ``[low, high]`` range uniformly (``low < high``),
      a list of choices (the pothole's ``shape``) uniformly; a single value (or ``[x, x]``) is fixed and draws
      nothing. A step's ``height`` is its magnitude; its direction follows the road's level: on the base level
      the step goes up or down with probability 1/2 each (one draw, then its magnitude), and the next step
      returns the road to the base level (its height is minus the level: no draw), so the road stays within one
      step of its base level;
   c. its start: the course ``[first, D - clearance]`` (``D`` = the episode's speed x its duration, the distance
      the leading wheel drives) is cut into ``n`` equal slots, and event ``k`` starts uniformly in slot ``k``
      such that its whole length (a bump's or pothole's ``length``, a step's ``ramp_length``) and then ``gap``
      metres of road without events lie inside the slot.

So the events never overlap, keep ``gap`` metres between them and arrive in a random order of types; their
positions and sizes change with every episode seed, and one seed always gives one layout.
"""

from __future__ import annotations

import inspect
import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from suspension_env.roads.events import POTHOLE_SHAPES
from suspension_env.roads.registry import ALIASES, ROADS, build_event, canonical, event_names
from suspension_env.validation import check_real

#: the most events a drawn layout may hold (every event is summed at every road sample of the episode)
MAX_LAYOUT_EVENTS = 1000
#: the event types a drawn layout may use: the finite events and the step (a sine never ends)
LAYOUT_EVENTS: tuple[str, ...] = tuple(name for name in event_names() if name != "sine")
#: the argument that is an event's length along the road, per type (what must fit in a slot)
_LENGTH_ARG = {"half_sine_bump": "length", "cosine_bump": "length", "pothole": "length", "step": "ramp_length"}


_real = check_real  # a finite float; TypeError for a wrong type (the package's one rule)


def _int(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__} {value!r}")
    return int(value)


def _pair(name: str, value: Any, convert: Any, what: str) -> tuple[Any, Any]:
    """``value`` as ``(low, high)``: a single value (fixed) or a list of two, ``low <= high``."""
    if isinstance(value, (list, tuple)):
        if len(value) != 2:
            raise ValueError(f"{name} must be {what} or [low, high], got a list of {len(value)}: {value!r}")
        lo, hi = convert(f"{name}[0]", value[0]), convert(f"{name}[1]", value[1])
        if hi < lo:
            raise ValueError(f"{name} must have low <= high, got {value!r}")
        return lo, hi
    if isinstance(value, (str, bytes, Mapping)):
        raise TypeError(f"{name} must be {what} or [low, high], got {type(value).__name__} {value!r}")
    out = convert(name, value)
    return out, out


def _check_keys(where: str, spec: Mapping[str, Any], valid: Sequence[str], required: Sequence[str] = ()) -> None:
    unknown = sorted(str(k) for k in spec if k not in valid)
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; valid keys: {list(valid)}")
    missing = [k for k in required if k not in spec]
    if missing:
        raise ValueError(f"{where}: missing key(s) {missing}; valid keys: {list(valid)}")


class EventLayout:
    """The events of an episode's road: :meth:`draw` gives them for one episode."""

    #: whether the layout draws from the episode's generator (a fixed course does not)
    random: ClassVar[bool] = False

    def draw(self, rng: np.random.Generator, distance: float) -> tuple[dict[str, Any], ...]:
        """The episode's event mappings, positions from the leading wheel at the start of the episode.

        Parameters
        ----------
        rng : numpy.random.Generator
            The episode's generator (a fixed course does not draw from it).
        distance : float
            The distance the leading wheel drives in the episode (m): its speed times its duration.
        """
        raise NotImplementedError

    def min_distance(self) -> float:
        """The shortest episode (m) every draw of the layout fits in."""
        raise NotImplementedError


@dataclass(frozen=True)
class FixedLayout(EventLayout):
    """A fixed course: the same events in every episode (draws nothing)."""

    events: tuple[dict[str, Any], ...]

    def draw(self, rng: np.random.Generator, distance: float) -> tuple[dict[str, Any], ...]:
        return self.events

    def min_distance(self) -> float:
        return 0.0


@dataclass(frozen=True)
class EventType:
    """One event type of a :class:`RandomLayout`: its probability weight and its arguments' distributions.

    ``args`` maps each constructor argument (but ``start``) to ``(low, high)`` (a number, uniform when
    ``low < high``) or to a tuple of choices (a str argument: the pothole's ``shape``), in constructor order.
    """

    name: str
    weight: float
    args: tuple[tuple[str, tuple[Any, ...]], ...]
    choices: frozenset[str]  # the arguments drawn from a list of choices

    def max_length(self) -> float:
        """The longest this type can be along the road (m): the upper bound of its length argument."""
        arg = _LENGTH_ARG[self.name]
        return float(dict(self.args).get(arg, (0.0, 0.0))[-1])


def _event_type(name: Any, spec: Any, where: str) -> EventType:
    """One ``types`` entry, validated: each bound (and each choice) is built as an event, so its sizes are
    checked as a fixed event's are."""
    try:
        kind = canonical(name)
    except (TypeError, ValueError):
        kind = None
    if kind not in LAYOUT_EVENTS:
        aliases = [a for a, t in ALIASES.items() if t in LAYOUT_EVENTS]
        extra = " (a sine never ends: it cannot lie in a slot)" if kind == "sine" else ""
        raise ValueError(f"{where}: unknown event type {name!r}{extra}; a drawn layout's types are "
                         f"{list(LAYOUT_EVENTS)} (aliases {aliases})")
    here = f"{where}.{name}"
    if not isinstance(spec, Mapping):
        raise TypeError(f"{here} must be a mapping of the event's arguments (and an optional weight), got "
                        f"{type(spec).__name__} {spec!r}")
    params = inspect.signature(ROADS[kind]).parameters
    valid = [p for p in params if p != "start"]
    if "start" in spec:
        raise ValueError(f"{here}: start is drawn by the layout (first, gap, clearance); remove it")
    if "side" in spec:
        raise ValueError(f"{here}: a drawn layout's events lie on every track (both); remove side")
    required = [p for p in valid if params[p].default is inspect.Parameter.empty]
    _check_keys(here, spec, ["weight", *valid], required)
    weight = _real(f"{here}.weight", spec.get("weight", 1.0))
    if weight <= 0:
        raise ValueError(f"{here}.weight must be > 0 (a relative probability; remove the type to never draw it), "
                         f"got {spec['weight']!r}")
    args: list[tuple[str, tuple[Any, ...]]] = []
    choices = set()
    for arg in valid:
        if arg not in spec:
            continue
        value, key = spec[arg], f"{here}.{arg}"
        if isinstance(params[arg].default, str):  # a choice (the pothole's shape)
            items = [value] if isinstance(value, str) else value
            if not isinstance(items, (list, tuple)) or not items or not all(isinstance(v, str) for v in items):
                raise TypeError(f"{key} must be one of {list(POTHOLE_SHAPES)} or a non-empty list of them, got "
                                f"{type(value).__name__} {value!r}")
            args.append((arg, tuple(items)))
            choices.add(arg)
        else:
            args.append((arg, _pair(key, value, _real, "a number")))
    drawn = dict(args)
    if kind == "step" and drawn["height"][0] <= 0:
        raise ValueError(f"{here}.height is the step's magnitude: > 0 (the layout draws its direction, up or down, "
                         f"and the next step comes back), got {spec['height']!r}")
    # every bound with every choice, built as an event: the sizes are checked as a fixed event's are
    numeric = {a: v for a, v in drawn.items() if a not in choices}
    options = [[(c, item) for item in drawn[c]] for c in sorted(choices)]
    for i in (0, 1):
        for combo in itertools.product(*options):
            build_event({"type": kind, **{a: v[i] for a, v in numeric.items()}, **dict(combo)}, here)
    return EventType(kind, weight, tuple(args), frozenset(choices))


@dataclass(frozen=True)
class RandomLayout(EventLayout):
    """Events drawn per episode: their number, types, order, sizes and positions (see the module doc).

    Parameters (the keys of ``road.events.random``)
    ------------------------------------------------
    count : int or [int, int]
        Number of events per episode, uniform on ``count[0] .. count[1]`` (0 to :data:`MAX_LAYOUT_EVENTS`).
    types : mapping
        Event type (one of :data:`LAYOUT_EVENTS`, or an alias) to ``{weight: w, <argument>: value, ...}``: the
        relative probability ``w`` (> 0, default 1) and each constructor argument but ``start`` as a number
        (fixed) or ``[low, high]`` (uniform), the pothole's ``shape`` as one name or a list (uniform). The
        bounds are the events' own limits (sizes up to ``validation.MAX_ROAD_HEIGHT`` and
        ``validation.MAX_EVENT_LENGTH``). A step's ``height`` is its magnitude, > 0.
    first : float, default 5.0
        No event starts closer than this to the leading wheel at the start of the episode (m, >= 0).
    clearance : float, default 5.0
        No event ends within this of the leading wheel's last position (m, >= 0).
    gap : float, default 2.0
        Road without events after each event (m, >= 0).
    """

    count: tuple[int, int]
    types: tuple[EventType, ...]
    first: float = 5.0  # m
    clearance: float = 5.0  # m
    gap: float = 2.0  # m

    random: ClassVar[bool] = True
    KEYS: ClassVar[tuple[str, ...]] = ("count", "types", "first", "clearance", "gap")

    @classmethod
    def from_mapping(cls, spec: Any, where: str) -> RandomLayout:
        """The layout of the mapping ``spec`` (the value of ``random``), every key checked; ``where`` names it."""
        if not isinstance(spec, Mapping):
            raise TypeError(f"{where} must be a mapping with keys {list(cls.KEYS)}, got {type(spec).__name__} "
                            f"{spec!r}")
        _check_keys(where, spec, cls.KEYS, ("count", "types"))
        lo, hi = _pair(f"{where}.count", spec["count"], _int, "an integer")
        if lo < 0 or hi > MAX_LAYOUT_EVENTS:
            raise ValueError(f"{where}.count must be from 0 to {MAX_LAYOUT_EVENTS} (roads.MAX_LAYOUT_EVENTS) events, "
                             f"got {spec['count']!r}")
        types = spec["types"]
        if not isinstance(types, Mapping):
            raise TypeError(f"{where}.types must be a mapping of event type to its arguments, e.g. "
                            f"{{pothole: {{depth: [0.04, 0.08], length: [0.3, 0.8]}}}}, got {type(types).__name__} "
                            f"{types!r}")
        if not types:
            raise ValueError(f"{where}.types must name at least one event type of {list(LAYOUT_EVENTS)}")
        built = tuple(_event_type(name, value, f"{where}.types") for name, value in types.items())
        names = [t.name for t in built]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"{where}.types names {twice} twice (an alias and its name); give each type once")
        margins = {}
        for key in ("first", "clearance", "gap"):
            value = _real(f"{where}.{key}", spec.get(key, getattr(cls, key)))
            if value < 0:
                raise ValueError(f"{where}.{key} must be >= 0 m, got {spec[key]!r}")
            margins[key] = value
        return cls((lo, hi), built, **margins)

    def min_distance(self) -> float:
        """The shortest episode (m) the most events fit in: ``first + count[1] x (longest event + gap) +
        clearance``."""
        longest = max(t.max_length() for t in self.types)
        return self.first + self.count[1] * (longest + self.gap) + self.clearance

    def draw(self, rng: np.random.Generator, distance: float) -> tuple[dict[str, Any], ...]:
        need = self.min_distance()
        if not distance >= need:
            raise ValueError(f"the drawn layout needs an episode of at least {need:g} m (first + count max x "
                             f"(longest event + gap) + clearance), this one drives {distance:g} m")
        lo, hi = self.count
        n = int(rng.integers(lo, hi + 1)) if hi > lo else lo
        weights = np.array([t.weight for t in self.types])
        p = weights / weights.sum()
        width = (distance - self.clearance - self.first) / n if n else 0.0
        level = 0.0  # the road's level after the steps so far (m)
        out = []
        for k in range(n):
            kind = self.types[int(rng.choice(len(self.types), p=p))] if len(self.types) > 1 else self.types[0]
            event: dict[str, Any] = {"type": kind.name}
            for arg, dist in kind.args:
                if arg in kind.choices:
                    event[arg] = dist[int(rng.integers(len(dist)))] if len(dist) > 1 else dist[0]
                elif kind.name == "step" and arg == "height":
                    if level == 0.0:
                        sign = 1.0 if int(rng.integers(2)) else -1.0
                        event[arg] = sign * _uniform(rng, dist)
                    else:
                        event[arg] = -level
                    level += event[arg]
                    if abs(level) < 1e-15:
                        level = 0.0
                else:
                    event[arg] = _uniform(rng, dist)
            length = float(event.get(_LENGTH_ARG[kind.name], 0.0))
            a = self.first + k * width
            event["start"] = _uniform(rng, (a, a + width - length - self.gap))
            out.append(event)
        return tuple(out)


def _uniform(rng: np.random.Generator, bounds: tuple[float, float]) -> float:
    lo, hi = bounds
    return float(rng.uniform(lo, hi)) if hi > lo else float(lo)


#: Layouts drawn per episode, by the name their mapping gives (``road.events: {random: {...}}``).
LAYOUTS: dict[str, type[RandomLayout]] = {"random": RandomLayout}


def layout_names() -> tuple[str, ...]:
    """The names of the registered layouts (the key of a ``road.events`` mapping)."""
    return tuple(LAYOUTS)


def build_layout(spec: Any, where: str = "road.events") -> EventLayout:
    """The event layout of ``spec``: a list of event mappings (a fixed course, each event checked by
    :func:`~suspension_env.roads.build_event`) or a mapping ``{<name>: {<parameters>}}`` naming one layout of
    :data:`LAYOUTS`.

    Raises
    ------
    TypeError
        If ``spec`` is neither a list nor a mapping, or a parameter has the wrong type.
    ValueError
        If the mapping does not name exactly one registered layout, or a parameter is unknown, missing or out of
        its range; the message names the key (``road.events.random.types.pothole.depth``) and what is allowed.
    """
    if isinstance(spec, Mapping):
        if len(spec) != 1 or next(iter(spec)) not in LAYOUTS:
            raise ValueError(f"{where} as a mapping names one drawn layout, one of {list(LAYOUTS)} (e.g. "
                             f"{{random: {{count: [5, 9], types: ...}}}}), got the key(s) {sorted(map(str, spec))}")
        name, params = next(iter(spec.items()))
        return LAYOUTS[name].from_mapping(params, f"{where}.{name}")
    if isinstance(spec, (str, bytes)) or not isinstance(spec, (list, tuple)):
        raise TypeError(f"{where} must be a list of event mappings or a mapping naming a drawn layout "
                        f"({list(LAYOUTS)}), got {type(spec).__name__} {spec!r}")
    for i, ev in enumerate(spec):
        build_event(ev, f"{where}[{i}]")
    return FixedLayout(tuple(dict(ev) for ev in spec))


def check_event_reach(events: Sequence[Mapping[str, Any]], reach: float, what: str,
                      where: str = "road.events") -> None:
    """Refuse a fixed event that starts behind the leading wheel at the start of the episode (< 0: driven over
    in the warm-up, or never) or beyond ``reach`` (m), the farthest road position the episode reads (``what``
    says how it was computed): one there is never met. The message names the event and its start."""
    for i, ev in enumerate(events):
        start = float(ev.get("start", 0.0))
        if not 0.0 <= start <= reach:
            raise ValueError(
                f"{where}[{i}].start must be from 0 (the leading wheel at the start of the episode; the warm-up's "
                f"road is behind it) to {reach:g} m ({what}: an event beyond is never met), got {start:g} m "
                f"({ev.get('type')})")


def check_layout_fits(layout: EventLayout, distance: float, what: str, where: str = "road.events") -> None:
    """Refuse a drawn layout that does not fit the shortest episode, ``distance`` m (``what`` says how it was
    computed), naming what to change."""
    need = layout.min_distance()
    if distance < need:
        raise ValueError(f"{where}: the layout needs episodes of at least {need:g} m (first + count max x (longest "
                         f"event + gap) + clearance), the shortest drives {distance:g} m ({what}); lower count, gap, "
                         f"the lengths, first or clearance, or raise the slowest speed or episode_duration")
