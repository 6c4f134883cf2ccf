"""Build a vehicle from its parameters: the :class:`LinearModel` and the :class:`Vehicle` description.

One builder per parameter class, registered in :data:`VEHICLE_BUILDERS`; everything above this module
reads the description. Corners are assembled from the same :class:`Corner` pieces for every vehicle.

* Quarter car: dofs ``[heave, wheel]``, one corner at the CG.
* Half car: dofs ``[heave, pitch, front wheel, rear wheel]``, pitch positive nose-down, corners at
  ``x = lf`` and ``x = -lr`` on the centre line.
* Full car: dofs ``[heave, pitch, roll, 4 wheels]``, roll positive right side down, corners
  front_left ``(lf, tf/2)``, front_right ``(lf, -tf/2)``, rear_left ``(-lr, tr/2)``, rear_right
  ``(-lr, -tr/2)`` with the left wheels on the left road track; anti-roll bars couple each axle.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np

from .linear import Corner, LinearModel
from .params import FullCarParams, HalfCarParams, QuarterCarParams, VehicleParams
from .vehicle import Vehicle, comfort_channels, seat_point


def _quarter(p: QuarterCarParams) -> LinearModel:
    corner = Corner("corner", 0.0, 0.0, "center", "corner", p.mu, p.ks, p.cs, p.kt, p.ct,
                    p.static_tire_load, p.damper, p.bump_stops)
    return LinearModel(body_dofs=("heave",), body_mass=(p.ms,), corners=(corner,), g=p.g)


def _half(p: HalfCarParams) -> LinearModel:
    wf, wr = p.static_tire_loads
    front = Corner("front", p.lf, 0.0, "center", "front", p.muf, p.kf, p.cf, p.ktf, p.ctf, wf,
                   p.damper_front, p.bump_stops_front)
    rear = Corner("rear", -p.lr, 0.0, "center", "rear", p.mur, p.kr, p.cr, p.ktr, p.ctr, wr,
                  p.damper_rear, p.bump_stops_rear)
    return LinearModel(body_dofs=("heave", "pitch"), body_mass=(p.ms, p.iy), corners=(front, rear), g=p.g)


def _full(p: FullCarParams) -> LinearModel:
    loads = p.static_tire_loads
    corners = []
    for i, (axle, side) in enumerate((("front", "left"), ("front", "right"), ("rear", "left"), ("rear", "right"))):
        front = axle == "front"
        half_track = 0.5 * (p.tf if front else p.tr)
        corners.append(Corner(
            f"{axle}_{side}", p.lf if front else -p.lr, half_track if side == "left" else -half_track, side, axle,
            p.muf if front else p.mur, p.kf if front else p.kr, p.cf if front else p.cr,
            p.ktf if front else p.ktr, p.ctf if front else p.ctr, loads[i],
            p.damper_front if front else p.damper_rear, p.bump_stops_front if front else p.bump_stops_rear,
        ))
    bars = tuple((i, i + 1, rate) for i, rate in ((0, p.karb_f), (2, p.karb_r)) if rate > 0)
    return LinearModel(body_dofs=("heave", "pitch", "roll"), body_mass=(p.ms, p.iy, p.ix), corners=tuple(corners),
                       g=p.g, couplings=bars)


#: parameter class -> (vehicle name, builder of its linear model)
VEHICLE_BUILDERS: dict[type, tuple[str, Callable[[Any], LinearModel]]] = {
    QuarterCarParams: ("quarter_car", _quarter),
    HalfCarParams: ("half_car", _half),
    FullCarParams: ("full_car", _full),
}


def vehicle_kind(params: Any) -> str:
    """The registered vehicle name of a parameter set ("quarter_car", ...)."""
    entry = VEHICLE_BUILDERS.get(type(params))
    if entry is None:
        names = ", ".join(c.__name__ for c in VEHICLE_BUILDERS)
        raise TypeError(f"vehicle parameters must be one of {names}, got {type(params).__name__}")
    return entry[0]


@lru_cache(maxsize=256)
def build_model(params: VehicleParams) -> LinearModel:
    """The linear model of ``params`` (built once per parameter set and cached)."""
    vehicle_kind(params)
    return VEHICLE_BUILDERS[type(params)][1](params)


def _seat_key(seat: Any) -> Any:
    if isinstance(seat, (list, tuple, np.ndarray)):
        return tuple(np.asarray(seat).tolist()) if isinstance(seat, np.ndarray) else tuple(seat)
    return seat


def describe(params: VehicleParams, seat: Any = 0.0) -> Vehicle:
    """The :class:`Vehicle` description of ``params`` with the comfort seat at ``seat`` (``x`` or
    ``(x, y)``, m; see :func:`~suspension_env.models.vehicle.seat_point`)."""
    return _describe(params, _seat_key(seat))


@lru_cache(maxsize=256)
def _describe(params: VehicleParams, seat: Any) -> Vehicle:
    model = build_model(params)
    kind = vehicle_kind(params)
    return Vehicle(kind, params, model, seat_point(model, seat, kind), comfort_channels(model.body_dofs))

