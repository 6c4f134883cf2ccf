"""Two parallel wheel tracks: the roads under a full car's left and right wheels.

A full car's left and right wheels run on two tracks a distance ``track_width`` apart.
:class:`RoadPair` holds one :class:`~suspension_env.roads.Road` per track; a plain
``Road`` is the same on every track (:func:`track_height`). A single-track vehicle
(quarter or half car) reads the ``"center"`` track, which is the left track.

Random pairs of tracks of an ISO 8608 road, and their coherence, are in
:mod:`suspension_env.roads.tracks`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from suspension_env.roads.base import Road

#: Track names: a full car's ``"left"`` and ``"right"`` wheels; ``"center"`` is the
#: single track of a quarter or half car and reads the left track.
TRACKS: tuple[str, ...] = ("left", "right", "center")


def _check_track(track: object) -> str:
    if not isinstance(track, str):
        raise TypeError(f"track must be a str, one of {TRACKS}, got {type(track).__name__} {track!r}")
    if track not in TRACKS:
        raise ValueError(f"track must be one of {TRACKS} ('center' reads the left track), got {track!r}")
    return track


@dataclass(frozen=True)
class RoadPair:
    """The roads under a full car's left and right wheel tracks.

    ``"center"`` is the track of a single-track vehicle (a quarter or half car driving
    on a pair): it reads the **left** track, so a single-track simulation of a pair
    sees what the full car's left wheels see.

    A pair is not itself a :class:`~suspension_env.roads.Road`; read it with
    :meth:`height_on` / :meth:`slope_on` or :func:`track_height`, which also accept a
    plain road. Pairs add track by track, and a road added to a pair is added to both
    tracks: ``pair + bump`` puts the bump under both wheels.

    Parameters
    ----------
    left, right : Road
        Road under the left and the right wheel track.

    Raises
    ------
    TypeError
        If ``left`` or ``right`` is not a Road.
    """

    left: Road
    right: Road

    def __post_init__(self) -> None:
        for name in ("left", "right"):
            value = getattr(self, name)
            if not isinstance(value, Road):
                raise TypeError(f"{name} must be a Road, got {type(value).__name__} {value!r}")

    @classmethod
    def identical(cls, road: Road) -> RoadPair:
        """A pair with the same ``road`` under both tracks (always a plain :class:`RoadPair`)."""
        return RoadPair(road, road)

    def track(self, track: str) -> Road:
        """The road of ``track``: ``"left"``, ``"right"`` or ``"center"`` (= left).

        Raises
        ------
        TypeError
            If ``track`` is not a str.
        ValueError
            If ``track`` is not one of :data:`TRACKS`.
        """
        return self.right if _check_track(track) == "right" else self.left

    def height_on(self, track: str, x: ArrayLike) -> np.ndarray:
        """Height (m) of ``track`` at the positions ``x`` (m); see :meth:`Road.height`."""
        return self.track(track).height(x)

    def slope_on(self, track: str, x: ArrayLike) -> np.ndarray:
        """Slope dh/dx (m/m) of ``track`` at the positions ``x`` (m); see :meth:`Road.slope`."""
        return self.track(track).slope(x)

    def breakpoints(self, x_min: float, x_max: float) -> np.ndarray:
        """Sorted union of both tracks' breakpoints (m) in ``[x_min, x_max]``; see :meth:`Road.breakpoints`."""
        return np.union1d(self.left.breakpoints(x_min, x_max), self.right.breakpoints(x_min, x_max))

    def __add__(self, other: object) -> RoadPair:
        if isinstance(other, RoadPair):
            return RoadPair(self.left + other.left, self.right + other.right)
        if isinstance(other, Road):
            return RoadPair(self.left + other, self.right + other)
        return NotImplemented

    def __radd__(self, other: object) -> RoadPair:
        # ``road + pair`` (Road.__add__ declines a pair) and ``sum(pairs)`` (start value 0).
        if isinstance(other, Road):
            return RoadPair(other + self.left, other + self.right)
        if isinstance(other, (int, float)) and not isinstance(other, bool) and other == 0:
            return self
        return NotImplemented


def track_road(road: Road | RoadPair, track: str) -> Road:
    """The road under ``track``: a plain road is the same on every track.

    Parameters
    ----------
    road : Road or RoadPair
        Single road or pair of tracks.
    track : {"left", "right", "center"}
        Track; ``"center"`` reads a pair's left track.

    Returns
    -------
    Road
        ``road`` itself for a plain road, else ``road.track(track)``.

    Raises
    ------
    TypeError
        If ``road`` is neither a Road nor a RoadPair, or ``track`` is not a str.
    ValueError
        If ``track`` is not one of :data:`TRACKS`.
    """
    if isinstance(road, RoadPair):
        return road.track(track)
    _check_track(track)
    if not isinstance(road, Road):
        raise TypeError(f"road must be a Road or a RoadPair, got {type(road).__name__} {road!r}")
    return road


def track_height(road: Road | RoadPair, track: str, x: ArrayLike) -> np.ndarray:
    """Height (m) of ``track`` at the positions ``x`` (m); a plain road is the same on every track.

    See :func:`track_road` for the arguments and errors, :meth:`Road.height` for ``x``.
    """
    return track_road(road, track).height(x)


def track_slope(road: Road | RoadPair, track: str, x: ArrayLike) -> np.ndarray:
    """Slope dh/dx (m/m) of ``track`` at the positions ``x`` (m); a plain road is the same on every track.

    See :func:`track_road` for the arguments and errors, :meth:`Road.slope` for ``x``.
    """
    return track_road(road, track).slope(x)


def wheel_heights(road: Road | RoadPair, tracks: tuple[str, ...], x: ArrayLike, axis: int = -1) -> np.ndarray:
    """Road height (m) under each wheel: ``x`` holds the wheels' positions (m) with the wheel on
    ``axis``, wheel ``c`` reading track ``tracks[c]`` (a plain road is the same under every wheel)."""
    return _per_wheel(track_height, road, tracks, x, axis)


def wheel_slopes(road: Road | RoadPair, tracks: tuple[str, ...], x: ArrayLike, axis: int = -1) -> np.ndarray:
    """Road slope dh/dx (m/m) under each wheel, as :func:`wheel_heights`."""
    return _per_wheel(track_slope, road, tracks, x, axis)


def _per_wheel(fn, road, tracks, x, axis):  # type: ignore[no-untyped-def]
    if isinstance(road, Road):
        return fn(road, "center", x)
    x = np.asarray(x, dtype=float)
    out = np.empty(x.shape)
    for c, track in enumerate(tracks):
        idx = [slice(None)] * x.ndim
        idx[axis] = c  # type: ignore[call-overload]
        out[tuple(idx)] = fn(road, track, x[tuple(idx)])
    return out
