"""Everything built once per parameter set and step sizes, cached: the physics of one car.

The envs, the vector envs, the controllers and the analysis tools all step a car through the
:class:`Physics` of its parameters, so the discretizations are computed once per parameter set.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from .augmented import AugmentedModel
from .build import describe
from .control import ControlPeriodMap
from .parts import VehicleParams
from .stepper import Stepper
from .vehicle import Vehicle


@dataclass(frozen=True, eq=False)
class Physics:
    """The augmented model, stepper and control-period map of one car."""

    params: VehicleParams
    vehicle: Vehicle
    model: AugmentedModel
    stepper: Stepper
    control_map: ControlPeriodMap
    c_nominal: np.ndarray  # (nc,) linear suspension damping, N*s/m
    damper_curve: bool  # a non-linear damper: never the one-matrix path
    travel_lo: np.ndarray  # (K*nc,) sample-major: bump-stop compression limits (-inf without stops), m
    travel_hi: np.ndarray  # (K*nc,) extension limits (+inf without stops), m
    fast_cache: dict[Any, Any] = field(default_factory=dict)  # one-matrix maps and output tables, per env layout


def augmented_model(params: VehicleParams, seat: Any = 0.0) -> AugmentedModel:
    """Car plus its comfort filters, as every consumer builds it."""
    return _augmented(describe(params, seat))


@lru_cache(maxsize=256)
def _augmented(vehicle: Vehicle) -> AugmentedModel:
    return AugmentedModel(vehicle)


def physics_for(params: VehicleParams, dt: float, n_sub: int, contact: str, seat: Any = 0.0) -> Physics:
    """The cached :class:`Physics` of ``params`` at physics step ``dt`` (s), ``n_sub`` steps per
    control period, ``contact`` ("one_sided" or "linear") and the comfort seat ``seat``."""
    model = augmented_model(params, seat)
    return _physics(model, float(dt), int(n_sub), str(contact))


@lru_cache(maxsize=256)
def _physics(model: AugmentedModel, dt: float, n_sub: int, contact: str) -> Physics:
    car = model.car
    stepper = Stepper(model, dt=dt, contact=contact)  # type: ignore[arg-type]
    stops = [c.bump_stops for c in car.corners]
    lo = np.array([-s.compression if s else -np.inf for s in stops])
    hi = np.array([s.extension if s else np.inf for s in stops])
    return Physics(model.vehicle.params, model.vehicle, model, stepper, ControlPeriodMap(stepper, n_sub),
                   car.c_susp.copy(), any(c.damper is not None for c in car.corners),
                   np.tile(lo, n_sub), np.tile(hi, n_sub))
