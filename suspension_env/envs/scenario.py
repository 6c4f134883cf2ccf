"""Road scenarios: the road and speed of one episode, realized at reset.

At reset the episode's road under every wheel is sampled once at every physics sample time (warm-up
included), exactly as :func:`suspension_env.analysis.simulate` samples it, and the preview heights
once at every control step; stepping then only indexes these arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import roads
from ..models import Vehicle
from ..roads.registry import events_pair
from ..roads.tracks import ISO8608Pair, RoadPair, wheel_heights
from ..validation import check_int, check_speed
from .config import EnvConfig

ISO_START_MARGIN = 1.0  # m between the road's start (zero height, fade-in) and the rear wheel at t = 0


def events_road(events: tuple[dict[str, Any], ...], shift: float = 0.0) -> roads.Road | RoadPair:
    """A road from event mappings ``{type: ..., side: left|right|both, <arguments in SI>}`` (the road
    registry's names): one profile for every track, or a left/right pair when an event has a side.
    ``shift`` (m) moves every event's ``start`` along the road."""
    if shift:
        events = tuple({**e, "start": float(e.get("start", 0.0)) + shift} for e in events)
    return events_pair(events, "road.events")


def iso_road_length(config: EnvConfig, vehicle: Vehicle, speed: float, n_samples: int) -> float:
    """Length (m) of the ISO 8608 road an episode at ``speed`` (m/s) synthesises: from the road's start to the
    leading wheel's last position plus the longest preview and 1 m."""
    reach = max(config.observation.preview, default=0.0)
    x0 = vehicle.wheelbase + ISO_START_MARGIN
    return max(x0 + speed * n_samples * config.physics_dt + reach + 1.0, 2 * roads.FADE_IN_DEFAULT)


def iso_road_tracks(config: EnvConfig, vehicle: Vehicle) -> int:
    """Tracks an ISO 8608 episode road synthesises: 2 for a two-track vehicle (unless ``identical``), else 1."""
    two_track = any(t != "center" for t in vehicle.tracks)
    return 2 if two_track and config.road.tracks != "identical" else 1


def check_road_size(config: EnvConfig, vehicle: Vehicle, speed: float, n_samples: int, speed_name: str) -> None:
    """Refuse an ISO 8608 episode road whose synthesis exceeds ``validation.MAX_BYTES`` (``speed_name`` names
    where the speed comes from in the message)."""
    if config.road.kind != "iso8608":
        return
    length = iso_road_length(config, vehicle, speed, n_samples)
    what = (f"road length ({speed_name} {speed:g} m/s x (warmup + episode_duration) "
            f"{n_samples * config.physics_dt:g} s + max(observation.preview) + {vehicle.wheelbase + 2:g} m) / dx")
    roads.check_synthesis_size(length, n_roads=iso_road_tracks(config, vehicle), what=what,
                               remedy="shorten episode_duration, warmup or observation.preview, or lower the speed")


@dataclass(frozen=True)
class Episode:
    """The realized road of one episode."""

    road: roads.Road | RoadPair  # one profile for every track, or a left/right pair
    speed: float  # m/s
    road_class: str | None
    x0: float  # m, position of the leading wheel at the start of the warm-up
    zr: np.ndarray  # (n_samples, nc) road height under each wheel at every physics sample, m
    preview: np.ndarray  # (n_control + 1, nc, n_preview) road height ahead of each wheel, m


def realize(
    config: EnvConfig,
    vehicle: Vehicle,
    rng: np.random.Generator,
    n_samples: int,
    n_warm: int,
    options: dict[str, Any] | None = None,
) -> Episode:
    """Draw and sample the road of one episode.

    ``options`` (evaluation): ``road_class`` (A-H), ``road_seed`` (int), ``speed`` (m/s).
    """
    opts = dict(options or {})
    rc = config.road
    speed = opts.get("speed")
    if speed is None:
        lo, hi = rc.speed_range
        speed = float(rng.uniform(lo, hi)) if hi > lo else lo
    else:
        speed = check_speed("options['speed']", speed)
        check_road_size(config, vehicle, speed, n_samples, "options['speed']")
    speed = float(speed)
    dt = config.physics_dt
    offsets = vehicle.wheel_offsets
    wheelbase = vehicle.wheelbase
    road_class = None
    if rc.kind == "iso8608":
        road_class = opts.get("road_class")
        if road_class is None:
            road_class = rc.classes[int(rng.integers(len(rc.classes)))] if len(rc.classes) > 1 else rc.classes[0]
        elif not isinstance(road_class, str) or road_class.strip().upper() not in roads.ROAD_CLASSES:
            raise ValueError(f"options['road_class'] must be an ISO 8608 class letter {', '.join(roads.ROAD_CLASSES)}, "
                             f"got {road_class!r}")
        else:
            road_class = road_class.strip().upper()
        seed = opts.get("road_seed")
        if seed is not None:
            seed = check_int("options['road_seed']", seed, minimum=0)
        road_rng = np.random.default_rng(seed) if seed is not None else rng
        x0 = wheelbase + ISO_START_MARGIN
        length = iso_road_length(config, vehicle, speed, n_samples)
        road: roads.Road | RoadPair
        if iso_road_tracks(config, vehicle) == 2:
            road = ISO8608Pair(road_class, length=length, track_width=vehicle.track_width, rng=road_rng,
                               gd_n0=rc.gd_n0, start=0.0, coherence=rc.tracks)
        else:
            road = roads.ISO8608(road_class, length=length, rng=road_rng, gd_n0=rc.gd_n0, start=0.0)
        if rc.events:  # an event course on top of the random road, placed from the leading wheel at episode start
            road = road + events_road(rc.events, shift=x0 + speed * n_warm * dt)
    else:
        for key in ("road_class", "road_seed"):
            if key in opts:
                raise ValueError(f"options[{key!r}] applies to ISO 8608 roads; this env's road.kind is 'events'")
        road = events_road(rc.events)
        x0 = -speed * n_warm * dt  # the events' positions are measured from the leading wheel at episode start
    t = np.arange(n_samples + 1) * dt
    zr = wheel_heights(road, vehicle.tracks, x0 + speed * t[:, None] + offsets)  # (samples, nc)
    n_sub = config.n_sub
    prev = np.asarray(config.observation.preview)
    if prev.size:
        tc = (n_warm + np.arange((n_samples - n_warm) // n_sub + 1) * n_sub) * dt
        pos = x0 + speed * tc[:, None, None] + offsets[None, :, None] + prev[None, None, :]
        preview = wheel_heights(road, vehicle.tracks, pos, axis=1)  # (steps, nc, n_preview)
    else:
        preview = np.zeros(((n_samples - n_warm) // n_sub + 1, len(offsets), 0))
    return Episode(road=road, speed=speed, road_class=road_class, x0=x0, zr=zr, preview=preview)

