"""Vehicle models: parameters, the linear state-space core and the batch stepper."""

from .build import VEHICLE_BUILDERS, build_model, describe, vehicle_kind
from .dofs import BODY_DOF_TABLE, BODY_DOFS, BodyDof
from .linear import Corner, LinearModel, patterns_from_contact, point_row
from .params import BumpStops, DamperCurve, FullCarParams, G, HalfCarParams, QuarterCarParams
from .parts import Axle, AxleVehicle, Body, VehicleParams
from .physics import Physics, augmented_model, physics_for
from .presets import STRUCTURED_FIELDS, load_vehicle, override_keys, params_from_dict, preset_names
from .stepper import CONTACT_MODES, ContactMode, Stepper, discrete_tables
from .units import Quantity, quantities, quantity
from .vehicle import ComfortChannel, Point, Vehicle, seat_point

__all__ = [
    "BODY_DOFS",
    "BODY_DOF_TABLE",
    "BodyDof",
    "CONTACT_MODES",
    "VEHICLE_BUILDERS",
    "Axle",
    "AxleVehicle",
    "Body",
    "Quantity",
    "quantities",
    "quantity",
    "ComfortChannel",
    "FullCarParams",
    "Physics",
    "Point",
    "Vehicle",
    "augmented_model",
    "describe",
    "physics_for",
    "point_row",
    "seat_point",
    "vehicle_kind",
    "G",
    "BumpStops",
    "ContactMode",
    "Corner",
    "DamperCurve",
    "HalfCarParams",
    "LinearModel",
    "QuarterCarParams",
    "Stepper",
    "VehicleParams",
    "build_model",
    "discrete_tables",
    "load_vehicle",
    "override_keys",
    "STRUCTURED_FIELDS",
    "params_from_dict",
    "patterns_from_contact",
    "preset_names",
]
