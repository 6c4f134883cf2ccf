"""Vehicle presets and YAML vehicle files (``configs/vehicles/*.yaml``: ``yaml.safe_load``, duplicate keys refused).

A vehicle file is a mapping with ``type: quarter_car``, ``half_car`` or ``full_car`` and the fields
of :class:`QuarterCarParams` / :class:`HalfCarParams` / :class:`FullCarParams` in SI units, or ``type: axles``
with a ``body`` mapping and a list of ``axles`` (:class:`~.parts.AxleVehicle`: any number of axles, one or two
wheels each; ``configs/vehicles/truck_3axle.yaml``). Conveniences: ``damping_ratio``
instead of ``cs`` (quarter car, ``cs = 2*zeta*sqrt(ks*ms)``) and ``radius_of_gyration`` instead of
``iy`` (half car, ``iy = ms*r^2``). Unknown keys are errors that name the key and list the valid ones.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import yaml

from ..config_files import safe_load
from ..resources import data_dir
from ..validation import check_real
from .build import VEHICLE_BUILDERS
from .parts import AxleVehicle, VehicleParams, axle_vehicle_from_dict

AXLES = "axles"  # the type of a vehicle file given as a body and axles

PRESET_DIR = data_dir("configs", "vehicles")
#: the ``type`` of a vehicle file -> its parameter class (``axles``: a body and a list of axles)
_TYPES: dict[str, type] = {name: cls for cls, (name, _) in VEHICLE_BUILDERS.items() if cls is not AxleVehicle}
_TYPES[AXLES] = AxleVehicle
#: the conveniences a type accepts beside its fields
_ALIASES: dict[str, set[str]] = {"quarter_car": {"damping_ratio"}, "half_car": {"radius_of_gyration"}}


def preset_names() -> tuple[str, ...]:
    """Names of the shipped presets."""
    return tuple(sorted(p.stem for p in PRESET_DIR.glob("*.yaml")))


def valid_fields(kind: str) -> tuple[str, ...]:
    """The keys a vehicle file of ``type: kind`` may hold (ValueError for an unknown type)."""
    if kind not in _TYPES:
        raise ValueError(f"vehicle type must be one of {sorted(_TYPES)}, got {kind!r}")
    cls = _TYPES[kind]
    return tuple(f.name for f in dataclasses.fields(cls)) + tuple(sorted(_ALIASES.get(kind, set())))


def params_from_dict(data: dict[str, Any], source: str = "vehicle") -> VehicleParams:
    """Build validated parameters from a mapping (``type`` plus fields)."""
    if not isinstance(data, dict):
        raise ValueError(f"{source}: expected a mapping of vehicle fields, got {type(data).__name__}")
    data = dict(data)
    kind = data.pop("type", None)
    if kind not in _TYPES:
        raise ValueError(f"{source}: 'type' must be one of {sorted(_TYPES)}, got {kind!r}")
    if kind == AXLES:
        return axle_vehicle_from_dict(data, source)
    allowed = set(valid_fields(kind))
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ValueError(f"{source}: unknown key(s) {unknown} for {kind}; valid keys: {sorted(allowed)}")
    for key, value in data.items():
        if key in ("damper", "damper_front", "damper_rear", "bump_stops", "bump_stops_front", "bump_stops_rear"):
            continue
        if isinstance(value, str):  # YAML 1.1 reads 2e4 (no dot) as a string
            try:
                data[key] = value = float(value)
            except ValueError:
                raise ValueError(f"{source}: {key} must be a number, got {value!r}") from None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{source}: {key} must be a number, got {value!r}")
    if kind == "quarter_car":
        zeta = data.pop("damping_ratio", None)
        if zeta is not None:
            if "cs" in data:
                raise ValueError(f"{source}: give either cs or damping_ratio, not both")
            for need in ("ms", "ks"):
                if need not in data:
                    raise ValueError(f"{source}: damping_ratio needs {need}")
                check_real(f"{source}: {need}", data[need], 0.0, open_min=True)
            check_real(f"{source}: damping_ratio", zeta, 0.0)
            data["cs"] = 2.0 * zeta * math.sqrt(data["ks"] * data["ms"])
    elif kind == "half_car":
        r = data.pop("radius_of_gyration", None)
        if r is not None:
            if "iy" in data:
                raise ValueError(f"{source}: give either iy or radius_of_gyration, not both")
            if "ms" not in data:
                raise ValueError(f"{source}: radius_of_gyration needs ms")
            check_real(f"{source}: ms", data["ms"], 0.0, open_min=True)
            check_real(f"{source}: radius_of_gyration", r, 0.0, open_min=True)
            data["iy"] = data["ms"] * r**2
    required = [
        f.name
        for f in dataclasses.fields(_TYPES[kind])
        if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
    ]
    missing = [k for k in required if k not in data]
    if missing:
        raise ValueError(f"{source}: missing key(s) {missing} for {kind}")
    try:
        return _TYPES[kind](**{k: (float(v) if isinstance(v, int) else v) for k, v in data.items()})
    except (TypeError, ValueError) as exc:  # a field's check (a bump stop's number given as a string: TypeError)
        raise ValueError(f"{source}: {exc}") from exc


#: the vehicle fields whose values are not numbers (a damper curve, bump stops, the body's dof list): an override
#: of one of them (or of a dotted key ending in one, ``axles.front.bump_stops``) is a mapping, a list or None,
#: which the parameter classes check
STRUCTURED_FIELDS: tuple[str, ...] = ("damper", "damper_front", "damper_rear", "bump_stops", "bump_stops_front",
                                      "bump_stops_rear", "dofs")


def override_keys(params: VehicleParams, positions: bool = False) -> tuple[str, ...]:
    """The keys that ``load_vehicle(params, overrides)`` replaces one field with: a flat parameter class's field
    names; an axle vehicle's ``g``, ``body.<field>`` and ``axles.<axle>.<field>`` (axles by name; ``positions``:
    also by position, ``axles.0.k``)."""
    if isinstance(params, AxleVehicle):
        return params.override_keys(positions)
    return tuple(f.name for f in dataclasses.fields(params))


def load_vehicle(vehicle: str | Path | VehicleParams, overrides: dict[str, Any] | None = None) -> VehicleParams:
    """Load a preset by name (see :func:`preset_names`), a YAML file path, or pass parameters through.

    ``overrides`` replaces fields (SI units), e.g. ``{"ks": 18000.0}``; an axle vehicle's by dotted key,
    ``{"body.mass": 21000.0, "axles.front.k": 320000.0}`` (:meth:`~.parts.AxleVehicle.with_overrides`). Unknown
    fields are errors naming the key.
    """
    if not isinstance(vehicle, (str, Path)):
        if type(vehicle) not in VEHICLE_BUILDERS:
            raise TypeError(f"vehicle must be a preset name, a YAML path or vehicle parameters "
                            f"({', '.join(c.__name__ for c in VEHICLE_BUILDERS)}), got {type(vehicle).__name__}")
        params: VehicleParams = vehicle
        if overrides and isinstance(params, AxleVehicle):
            return params.with_overrides(overrides)
        if overrides:
            fnames = {f.name for f in dataclasses.fields(params)}
            unknown = sorted(set(overrides) - fnames)
            if unknown:
                raise ValueError(f"unknown vehicle field(s) {unknown}; valid fields: {sorted(fnames)}")
            params = dataclasses.replace(params, **overrides)
        return params
    path = Path(vehicle)
    if path.suffix in (".yaml", ".yml") or path.exists():
        if not path.is_file():
            raise ValueError(f"vehicle file {str(path)!r} does not exist")
        source = str(path)
    else:
        names = preset_names()
        if str(vehicle) not in names:
            raise ValueError(f"unknown vehicle preset {str(vehicle)!r}; valid presets: {list(names)} "
                             "(or give the path of a YAML vehicle file)")
        path = PRESET_DIR / f"{vehicle}.yaml"
        source = f"preset {vehicle}"
    try:
        with open(path, encoding="utf-8") as fh:
            data = safe_load(fh)  # duplicate keys refused, naming the key and its line
    except yaml.YAMLError as exc:
        raise ValueError(f"vehicle file {str(path)!r} is not valid YAML: {exc}") from None
    dotted: dict[str, Any] = {}
    if isinstance(data, dict) and data.get("type") == AXLES and overrides:
        # an axle vehicle: its top-level keys (body, axles, g, name) replace the file's, checked as the file's are;
        # the dotted ones (body.mass, axles.front.k) replace one field, in the built vehicle
        dotted = {k: v for k, v in overrides.items() if "." in k}
        overrides = {k: v for k, v in overrides.items() if "." not in k}
    if isinstance(data, dict) and overrides:
        data = dict(data)
        kind = data.get("type")
        if kind in _TYPES:
            allowed = set(valid_fields(kind))
            unknown = sorted(set(overrides) - allowed)
            if unknown:
                dots = " or a dotted key (body.<field>, axles.<axle>.<field>)" if kind == AXLES else ""
                raise ValueError(f"unknown vehicle field(s) {unknown}; valid fields: {sorted(allowed)}{dots}")
            # an explicit cs overrides a damping ratio and vice versa
            if "cs" in overrides:
                data.pop("damping_ratio", None)
            if "damping_ratio" in overrides:
                data.pop("cs", None)
            if "iy" in overrides:
                data.pop("radius_of_gyration", None)
            if "radius_of_gyration" in overrides:
                data.pop("iy", None)
        data.update(overrides)
    if isinstance(data, dict) and data.get("type") == AXLES and "name" not in data and source.startswith("preset "):
        data = {**data, "name": str(vehicle)}  # an axle vehicle is named after its preset
    params = params_from_dict(data, source)
    if dotted and isinstance(params, AxleVehicle):
        return params.with_overrides(dotted, f"{source}: overrides")
    return params
