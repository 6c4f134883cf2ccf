"""One vocabulary of road names, and roads built from mappings.

:data:`ROADS` maps each canonical road name to its class; :data:`ALIASES` maps the other
spellings in use (the CLI's ``--road`` choices, the app's road types) to a canonical
name. The env config, the scenario builder, the CLI and the app resolve names here.

Deterministic events (:func:`event_names`) are built from mappings such as
``{"type": "half_sine_bump", "height": 0.05, "length": 1.0, "start": 10.0}``: the
``type`` and the class's constructor arguments in SI units, plus an optional ``side``
(``"left"``, ``"right"`` or ``"both"``) saying which wheel track of a full car the
event is on. :func:`events_pair` sums a list of them into one road, or into a
:class:`~suspension_env.roads.RoadPair` when an event is on one side only.

:data:`SYNTHESES` names the ways an env makes its ISO 8608 episode roads (the env config's
``road.synthesis``): ``fft``, an inverse FFT per episode, and ``bank``, a window of a bank of
roads synthesised once (:mod:`suspension_env.roads.bank`).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from suspension_env.roads._validation import as_event_height, as_event_length
from suspension_env.roads.bank import bank_pairs, bank_roads
from suspension_env.roads.base import Road
from suspension_env.roads.batch import iso8608_pairs, iso8608_roads
from suspension_env.roads.composite import CompositeRoad
from suspension_env.roads.events import CosineBump, HalfSineBump, Pothole, Sine, Step
from suspension_env.roads.flat import Flat
from suspension_env.roads.iso8608 import ISO8608
from suspension_env.roads.pair import RoadPair

#: Canonical road names and their classes.
ROADS: dict[str, type[Road]] = {
    "half_sine_bump": HalfSineBump,
    "cosine_bump": CosineBump,
    "step": Step,
    "pothole": Pothole,
    "sine": Sine,
    "iso8608": ISO8608,
    "flat": Flat,
}

#: Other spellings in use, mapped to their canonical name (canonical names map to
#: themselves and are not listed): ``bump`` is the CLI's ``--road`` choice and the app's
#: road type for the half-sine bump, ``cosine-bump`` the CLI's for the cosine bump.
ALIASES: dict[str, str] = {
    "bump": "half_sine_bump",
    "cosine-bump": "cosine_bump",
}

#: Where an event mapping's optional ``side`` key may put it; ``"both"`` is the default.
SIDES: tuple[str, ...] = ("left", "right", "both")


@dataclass(frozen=True)
class Synthesis:
    """How an env makes its ISO 8608 episode roads: ``roads(road_classes, lengths, rngs, *, gd_n0, start)`` the
    single-track batch, ``pairs(road_classes, lengths, track_widths, rngs, *, gd_n0, start, coherence)`` the
    left/right pairs (the signatures of :func:`~suspension_env.roads.batch.iso8608_roads` and
    :func:`~suspension_env.roads.batch.iso8608_pairs`)."""

    roads: Callable[..., list[Any]]
    pairs: Callable[..., list[Any]]
    summary: str


#: The env config's ``road.synthesis``: ``fft`` (the default; every task's roads) synthesises each episode's road
#: by its own inverse FFT; ``bank`` draws a window of a bank of roads synthesised once by that FFT
#: (:mod:`suspension_env.roads.bank`: the same distribution per episode, no synthesis at reset).
SYNTHESES: dict[str, Synthesis] = {
    "fft": Synthesis(iso8608_roads, iso8608_pairs, "an inverse FFT per episode (every task's roads)"),
    "bank": Synthesis(bank_roads, bank_pairs, "a window of a bank of roads synthesised once (roads.bank)"),
}


def synthesis(name: object, where: str = "road.synthesis") -> Synthesis:
    """The :class:`Synthesis` registered as ``name``; ``TypeError`` (not a str) or ``ValueError`` (unknown) naming
    ``where`` and the registered names."""
    if not isinstance(name, str):
        raise TypeError(f"{where} must be a str, one of {list(SYNTHESES)}, got {type(name).__name__} {name!r}")
    if name not in SYNTHESES:
        raise ValueError(f"{where} must be one of {list(SYNTHESES)} "
                         f"({'; '.join(f'{k}: {v.summary}' for k, v in SYNTHESES.items())}), got {name!r}")
    return SYNTHESES[name]


# The deterministic events that event mappings may name, in ROADS order.
_EVENTS: tuple[str, ...] = ("half_sine_bump", "cosine_bump", "step", "pothole", "sine")


def _valid_names() -> str:
    aliases = ", ".join(f"{alias} -> {name}" for alias, name in ALIASES.items())
    return f"{', '.join(ROADS)} (aliases: {aliases})"


def canonical(name: str) -> str:
    """The canonical road name of ``name``, a canonical name or an alias.

    Parameters
    ----------
    name : str
        A key of :data:`ROADS` or :data:`ALIASES` (exact spelling).

    Returns
    -------
    str
        The key of :data:`ROADS`.

    Raises
    ------
    TypeError
        If ``name`` is not a str.
    ValueError
        If ``name`` is unknown; the message lists the valid names and aliases.
    """
    if not isinstance(name, str):
        raise TypeError(f"road name must be a str, got {type(name).__name__} {name!r}")
    if name in ROADS:
        return name
    if name in ALIASES:
        return ALIASES[name]
    raise ValueError(f"unknown road {name!r}; valid names: {_valid_names()}")


def road_class(name: str) -> type[Road]:
    """The road class registered as ``name`` (aliases resolved), e.g. ``HalfSineBump`` for ``"bump"``.

    Not to be confused with an ISO 8608 road class (A-H). Raises as :func:`canonical`.
    """
    return ROADS[canonical(name)]


def event_names() -> tuple[str, ...]:
    """Canonical names of the deterministic event roads an event mapping may use as ``type``."""
    return _EVENTS


def split_side(spec: Mapping[str, Any], where: str = "event") -> tuple[str, dict[str, Any]]:
    """Separate an event mapping's optional ``side`` from the road's description.

    Parameters
    ----------
    spec : Mapping
        Event mapping, possibly with a ``side`` key.
    where : str, default "event"
        Name of the mapping in error messages, e.g. ``"road.events[2]"``.

    Returns
    -------
    side : str
        ``"left"``, ``"right"`` or ``"both"`` (the default when ``side`` is absent).
    rest : dict
        A new dict with the other keys of ``spec``.

    Raises
    ------
    TypeError
        If ``spec`` is not a mapping or ``side`` is not a str.
    ValueError
        If ``side`` is not one of :data:`SIDES`.
    """
    if not isinstance(spec, Mapping):
        raise TypeError(f"{where} must be a mapping with a 'type' and its arguments, got {spec!r}")
    side = spec.get("side", "both")
    if not isinstance(side, str):
        raise TypeError(f"{where}: side must be a str, one of {SIDES}, got {side!r}")
    if side not in SIDES:
        raise ValueError(f"{where}: side must be one of {SIDES}, got {side!r}")
    return side, {key: value for key, value in spec.items() if key != "side"}


def build_event(spec: Mapping[str, Any], where: str = "event") -> Road:
    """Build a deterministic event road from its mapping.

    The constructor arguments are checked against the class signature before the
    class is called, so a misspelt argument is reported by name. A ``side`` key is
    validated but does not change the road (it says which track the road is on; read it
    with :func:`split_side`, or let :func:`events_pair` place the event).

    Parameters
    ----------
    spec : Mapping
        ``{"type": name, <constructor arguments in SI units>, ["side": side]}``; ``name``
        is one of :func:`event_names` or an alias of one (e.g. ``"bump"``).
    where : str, default "event"
        Name of the mapping in error messages, e.g. ``"road.events[2]"``.

    Returns
    -------
    Road
        The event.

    Raises
    ------
    TypeError
        If ``spec`` is not a mapping, or ``type`` / ``side`` is not a str.
    ValueError
        If ``type`` is missing, unknown or not an event road; an argument is unknown
        (the message names it and lists the valid ones); the class rejects the
        arguments (missing or bad values; the message starts with ``where``); or a size
        is beyond the physical limits of :func:`check_event_size`.
    """
    _, kwargs = split_side(spec, where)
    if "type" not in kwargs:
        raise ValueError(f"{where}: missing 'type'; one of {event_names()}")
    kind = kwargs.pop("type")
    try:
        name = canonical(kind)
    except TypeError as exc:
        raise TypeError(f"{where}: type: {exc}") from None
    except ValueError:
        name = None
    if name not in _EVENTS:
        aliases = [alias for alias, target in ALIASES.items() if target in _EVENTS]
        raise ValueError(f"{where}: type must be an event road, one of {event_names()} or an alias {aliases}, "
                         f"got {kind!r}")
    cls = ROADS[name]
    valid = list(inspect.signature(cls).parameters)
    unknown = sorted(str(key) for key in kwargs if key not in valid)
    if unknown:
        raise ValueError(f"{where} ({name}): unknown argument(s) {unknown}; valid: {valid} "
                         "(besides 'type' and 'side')")
    required = [
        param.name
        for param in inspect.signature(cls).parameters.values()
        if param.default is inspect.Parameter.empty and param.name not in kwargs
    ]
    if required:
        raise ValueError(f"{where} ({name}): missing argument(s) {required}; valid: {valid}")
    try:
        event = cls(**kwargs)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where} ({name}): {exc}") from exc
    return check_event_size(event, f"{where} ({name})")


#: an event's size attributes: the height-like ones (attribute, argument) and the length-like ones
_HEIGHTS = (("peak_height", "height"), ("step_height", "height"), ("depth", "depth"), ("amplitude", "amplitude"))
_LENGTHS = (("length", "length"), ("ramp_length", "ramp_length"))


def check_event_size(event: Road, where: str = "event") -> Road:
    """``event`` unchanged if its sizes are within the physical limits of a road event, else a ``ValueError``
    naming ``where`` and the argument: a height, depth or amplitude of magnitude at most
    ``validation.MAX_ROAD_HEIGHT`` (0.5 m), a length, ramp or sine wavelength at most
    ``validation.MAX_EVENT_LENGTH`` (100 m). The event classes themselves take any size (they are profiles);
    every event built from a mapping (env config, command line, app) is checked here."""
    for attr, arg in _HEIGHTS:
        if hasattr(event, attr):
            as_event_height(f"{where}: {arg}", getattr(event, attr), nonzero=attr == "step_height")
    for attr, arg in _LENGTHS:
        if hasattr(event, attr):
            as_event_length(f"{where}: {arg}", getattr(event, attr), zero_allowed=attr == "ramp_length")
    if isinstance(event, Sine):
        arg = "wavelength" if event.wavelength is not None else "wavelength (speed / frequency)"
        as_event_length(f"{where}: {arg}", event.effective_wavelength)
    return event


def _total(parts: list[Road]) -> Road:
    if not parts:
        return Flat()
    if len(parts) == 1:
        return parts[0]
    return CompositeRoad(tuple(parts))


def events_pair(specs: Sequence[Mapping[str, Any]], where: str = "events") -> Road | RoadPair:
    """The sum of several event mappings, as one road or as a pair of wheel tracks.

    Parameters
    ----------
    specs : sequence of Mapping
        Event mappings as for :func:`build_event`, each with an optional ``side``.
    where : str, default "events"
        Name of the sequence in error messages; item ``i`` is reported as ``where[i]``.

    Returns
    -------
    Road or RoadPair
        A plain road, the sum of all events, when no event has a ``side`` other than
        ``"both"``: the same under every track. Otherwise a
        :class:`~suspension_env.roads.RoadPair` whose left track sums the ``"left"``
        and ``"both"`` events and whose right track the ``"right"`` and ``"both"``
        events. An empty sum (no specs, or no event on a side) is
        :class:`~suspension_env.roads.Flat`; a single event is returned itself.

    Raises
    ------
    TypeError
        If ``specs`` is not a sequence of mappings (a single mapping or a string is
        refused), or as :func:`build_event`.
    ValueError
        As :func:`build_event`, for the first bad item.
    """
    if isinstance(specs, (str, bytes, Mapping)) or not isinstance(specs, Sequence):
        raise TypeError(f"{where} must be a list of event mappings, got {specs!r}")
    placed: list[tuple[str, Road]] = []
    for i, spec in enumerate(specs):
        item = f"{where}[{i}]"
        side, _ = split_side(spec, item)
        placed.append((side, build_event(spec, item)))
    if all(side == "both" for side, _ in placed):
        return _total([road for _, road in placed])
    left = _total([road for side, road in placed if side in ("left", "both")])
    right = _total([road for side, road in placed if side in ("right", "both")])
    return RoadPair(left, right)
