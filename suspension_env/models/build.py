"""Build a vehicle from its parameters: the :class:`LinearModel` and the :class:`Vehicle` description.

Every vehicle is a body plus axles (:class:`~.parts.AxleVehicle`); the flat parameter classes convert to one
(``to_axles``), registered in :data:`VEHICLE_BUILDERS`; everything above this module reads the description.
Corners are assembled from the same :class:`~.linear.Corner` pieces for every vehicle, and the static loads are
solved from the assembled stiffness.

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

from .linear import LinearModel
from .params import FullCarParams, HalfCarParams, QuarterCarParams
from .parts import AxleVehicle, VehicleParams
from .vehicle import Vehicle, comfort_channels, seat_point


def _from_axles(p: AxleVehicle) -> LinearModel:
    return p.linear_model()


def _converted(p: Any) -> LinearModel:
    return p.to_axles().linear_model()


#: parameter class -> (vehicle name, builder of its linear model): every builder goes through the vehicle's
#: body and axles (:class:`~.parts.AxleVehicle`); an axle vehicle's name is its own ``name``
VEHICLE_BUILDERS: dict[type, tuple[str, Callable[[Any], LinearModel]]] = {
    QuarterCarParams: ("quarter_car", _converted),
    HalfCarParams: ("half_car", _converted),
    FullCarParams: ("full_car", _converted),
    AxleVehicle: ("axle_vehicle", _from_axles),
}


def vehicle_kind(params: Any) -> str:
    """The registered vehicle name of a parameter set ("quarter_car", ...)."""
    entry = VEHICLE_BUILDERS.get(type(params))
    if entry is None:
        names = ", ".join(c.__name__ for c in VEHICLE_BUILDERS)
        raise TypeError(f"vehicle parameters must be one of {names}, got {type(params).__name__}")
    return params.name if isinstance(params, AxleVehicle) else entry[0]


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

