"""Road scenarios: the road and speed of one episode, realized at reset.

At reset the episode's road under every wheel is sampled once at every physics sample time (warm-up
included), exactly as :func:`suspension_env.analysis.simulate` samples it, and the preview heights
once at every control step; stepping then only indexes these arrays.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import roads
from ..models import Vehicle
from ..roads.grid import _UniformGridRoad
from ..roads.pair import RoadPair, track_road, wheel_heights
from ..roads.registry import events_pair, synthesis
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


@functools.lru_cache(maxsize=8)
def _sample_times(n_samples: int, n_warm: int, n_sub: int, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The times (s) of an episode's physics samples, ``n_samples + 1`` from 0, and of its control steps (the
    warm-up's end, then every ``n_sub`` samples): the same at every reset, made once; not to be written (left
    writable: the compiled samplers are typed for writable arrays, and a read-only one would compile them again)."""
    t = np.arange(n_samples + 1) * dt
    tc = (n_warm + np.arange((n_samples - n_warm) // n_sub + 1) * n_sub) * dt
    return t, tc


@dataclass(frozen=True)
class Episode:
    """The realized road of one episode (its heights under the wheels are written by :func:`realize`)."""

    road: roads.Road | RoadPair  # one profile for every track, or a left/right pair
    speed: float  # m/s
    road_class: str | None
    x0: float  # m, position of the leading wheel at the start of the warm-up
    events: tuple[dict[str, Any], ...] = ()  # the episode's event mappings (fixed, or drawn by the road's layout)


def check_options(config: EnvConfig, vehicles: list[Vehicle], n_samples: int, options: dict[str, Any] | None
                  ) -> tuple[float | None, str | None, int | None]:
    """The reset ``options`` of :func:`realize` checked for the episodes of ``vehicles``: the speed (m/s; the road
    it needs fits every episode), the ISO 8608 class and the road seed, each None where not given (``ValueError``,
    ``TypeError`` naming the option)."""
    opts = dict(options or {})
    rc = config.road
    speed_opt = opts.get("speed")
    if speed_opt is not None:
        speed_opt = check_speed("options['speed']", speed_opt)
        longest = max(vehicles, key=lambda v: iso_road_length(config, v, speed_opt, n_samples))
        check_road_size(config, longest, speed_opt, n_samples, "options['speed']")
    class_opt, seed = None, None
    if rc.kind == "iso8608":
        class_opt = opts.get("road_class")
        if class_opt is not None:
            if not isinstance(class_opt, str) or class_opt.strip().upper() not in roads.ROAD_CLASSES:
                raise ValueError(f"options['road_class'] must be an ISO 8608 class letter "
                                 f"{', '.join(roads.ROAD_CLASSES)}, got {class_opt!r}")
            class_opt = class_opt.strip().upper()
        if opts.get("road_seed") is not None:
            seed = check_int("options['road_seed']", opts["road_seed"], minimum=0)
    else:
        for key in ("road_class", "road_seed"):
            if key in opts:
                raise ValueError(f"options[{key!r}] applies to ISO 8608 roads; this env's road.kind is 'events'")
    return speed_opt, class_opt, seed


def realize(
    config: EnvConfig,
    vehicles: list[Vehicle],
    rngs: list[np.random.Generator],
    n_samples: int,
    n_warm: int,
    options: dict[str, Any] | None,
    zr: np.ndarray,
    preview: np.ndarray,
    rows: np.ndarray,
) -> list[Episode]:
    """Draw the roads of a batch of episodes and sample them under every wheel.

    Episode ``j`` draws from ``rngs[j]`` (its speed, its road class, its road's phases, then the events of a layout
    drawn per episode, in that order; with ``road_seed`` the phases and the layout from that seed) and
    gets ``vehicles[j]``; its road heights go to ``zr[rows[j]]`` (``(n_samples + 1, nc)``: at every physics
    sample) and ``preview[rows[j]]`` (``(n_control + 1, nc, n_preview)``: ahead of each wheel at every control
    step). The ISO 8608 roads are made together by the config's ``road.synthesis``
    (:data:`~suspension_env.roads.registry.SYNTHESES`: by default :func:`~suspension_env.roads.batch.iso8608_roads`,
    and :func:`~suspension_env.roads.batch.iso8608_pairs` for two-track cars) and sampled by the grid road's compiled
    interpolation (``sample_moving``, for each wheel its track: an ISO 8608 pair too); a road with events is
    sampled through :func:`~suspension_env.roads.pair.wheel_heights`. The
    roads are the same to the bit as one episode at a time makes them.

    ``options`` (evaluation): ``road_class`` (A-H), ``road_seed`` (int), ``speed`` (m/s), for every episode.
    """
    speed_opt, class_opt, seed = check_options(config, vehicles, n_samples, options)
    rc = config.road
    dt = config.physics_dt
    lo, hi = rc.speed_range
    speeds, classes, road_rngs = [], [], []
    for rng in rngs:
        speeds.append(float(speed_opt if speed_opt is not None else (rng.uniform(lo, hi) if hi > lo else lo)))
        if rc.kind == "iso8608":
            classes.append(class_opt if class_opt is not None else (
                rc.classes[int(rng.integers(len(rc.classes)))] if len(rc.classes) > 1 else rc.classes[0]))
            road_rngs.append(np.random.default_rng(seed) if seed is not None else rng)
    x0s = [v.wheelbase + ISO_START_MARGIN if rc.kind == "iso8608" else -speed * n_warm * dt
           for v, speed in zip(vehicles, speeds, strict=True)]  # events: measured from the leading wheel at t = 0
    episode_roads: list[roads.Road | RoadPair]
    if rc.kind == "iso8608":
        lengths = [iso_road_length(config, v, speed, n_samples) for v, speed in zip(vehicles, speeds, strict=True)]
        make = synthesis(rc.synthesis)  # fft: an inverse FFT per episode; bank: a window of a bank (roads.bank)
        if iso_road_tracks(config, vehicles[0]) == 2:
            episode_roads = list(make.pairs(classes, lengths, [v.track_width for v in vehicles], road_rngs,
                                            gd_n0=rc.gd_n0, start=0.0, coherence=rc.coherence))
        else:
            episode_roads = list(make.roads(classes, lengths, road_rngs, gd_n0=rc.gd_n0, start=0.0))
    # the episode's events: a fixed course draws nothing; a layout draws from the road's generator (after its
    # phases), over the distance the leading wheel drives in the episode
    layout, duration = rc.layout, config.n_steps * config.control_period
    events = [layout.draw(g, speed * duration) for g, speed in zip(road_rngs or rngs, speeds, strict=True)]
    if rc.kind == "iso8608":
        if rc.events:  # an event course on top of the random road, placed from the leading wheel at episode start
            episode_roads = [road + events_road(ev, shift=x0 + speed * n_warm * dt) if ev else road
                             for road, ev, x0, speed in zip(episode_roads, events, x0s, speeds, strict=True)]
    elif layout.random:
        episode_roads = [events_road(ev) for ev in events]
    else:
        episode_roads = [events_road(events[0])] * len(rngs)  # a fixed course: the same road in every episode
    t, tc = _sample_times(n_samples, n_warm, config.n_sub, dt)
    prev = np.asarray(config.observation.preview, dtype=np.float64)
    no_extra = np.zeros(1)
    for i, road, vehicle, speed, x0 in zip(rows, episode_roads, vehicles, speeds, x0s, strict=True):
        offsets, zr_i, preview_i = vehicle.wheel_offsets, zr[i], preview[i]
        tracks = [track_road(road, track) for track in vehicle.tracks]  # the road under each wheel
        grids = [g for g in tracks if isinstance(g, _UniformGridRoad)]
        if len(grids) == len(tracks):
            on_road = True
            for c, g in enumerate(grids):
                on_road &= g.sample_moving(x0, speed, t, offsets[c : c + 1], no_extra, zr_i[:, c : c + 1, None])
                if prev.size:
                    on_road &= g.sample_moving(x0, speed, tc, offsets[c : c + 1], prev, preview_i[:, c : c + 1])
            if on_road:
                continue
            # a position off the road: the road's own check raises, naming the position and the road's range
        zr_i[:] = wheel_heights(road, vehicle.tracks, x0 + speed * t[:, None] + offsets)
        if prev.size:
            pos = x0 + speed * tc[:, None, None] + offsets[None, :, None] + prev[None, None, :]
            preview_i[:] = wheel_heights(road, vehicle.tracks, pos, axis=1)
    drawn: list[str | None] = [*classes] if classes else [None] * len(rngs)
    return [Episode(road=road, speed=speed, road_class=c, x0=x0, events=ev) for road, speed, c, x0, ev in
            zip(episode_roads, speeds, drawn, x0s, events, strict=True)]
