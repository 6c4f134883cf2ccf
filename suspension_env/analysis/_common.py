"""Shared pieces of the analysis tools: argument checks, the body point, the road under each wheel."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..models import Vehicle, VehicleParams, describe
from ..roads import Road, RoadPair
from ..validation import check_real


def positive(name: str, value: Any, unit: str) -> float:
    """``value`` as a finite float > 0 (TypeError for a non-number, ValueError for a bad value)."""
    out = check_real(name, value)
    if out <= 0:
        raise ValueError(f"{name} must be > 0 {unit}, got {value!r}")
    return out


def vehicle_at(params: VehicleParams, point: Any) -> Vehicle:
    """The description of ``params`` with its body point (seat) at ``point``: ``x`` or ``(x, y)``, m.

    The point must lie within the wheels' footprint, the rule the env applies to its seat
    (:func:`~suspension_env.models.vehicle.seat_point`); errors are re-raised naming ``point``.
    """
    describe(params)  # the parameter set itself is checked first: its errors are not the point's
    try:
        return describe(params, point)
    except TypeError as exc:
        raise TypeError(f"point (x, or (x, y), m from the CG): {exc}") from None
    except ValueError as exc:
        raise ValueError(f"point (x, or (x, y), m from the CG): {exc}") from None


def check_road(road: Any) -> Road | RoadPair:
    """``road`` if it is a :class:`Road` or a :class:`RoadPair`, else TypeError."""
    if not isinstance(road, (Road, RoadPair)):
        raise TypeError(f"road must be a suspension_env.roads.Road or RoadPair, got {type(road).__name__} {road!r}")
    return road


def track_breakpoints(road: Road | RoadPair, track: str, x_min: float, x_max: float) -> np.ndarray:
    """Breakpoints (m) of the road under ``track`` in ``[x_min, x_max]``."""
    if isinstance(road, RoadPair):
        return np.asarray(road.track(track).breakpoints(x_min, x_max))
    return np.asarray(road.breakpoints(x_min, x_max))
