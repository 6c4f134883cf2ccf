"""A vehicle from parts: a rigid body with its degrees of freedom and a list of axles.

:class:`AxleVehicle` is the general parameter set every vehicle is built from (the quarter, half and full
car's flat parameter classes convert to it, :meth:`~.params.QuarterCarParams.to_axles`). A new vehicle is
data: a body, its axles and a YAML file (``type: axles``), no new class.

* :class:`Body`: sprung mass, the inertias of its rotational dofs and the dof list (``heave`` first, then any of
  ``pitch``, ``roll``; see :data:`~.dofs.BODY_DOF_TABLE`). The body's centre of gravity is the origin of the corner
  positions.
* :class:`Axle`: its position ``x`` (m ahead of the CG) and track width (0: one wheel on the centre line, a
  single-track vehicle; > 0: a left and a right wheel at ``y = +-track/2`` on the left and right road tracks),
  and per wheel: unsprung mass, spring, linear damping (and an optional damper curve), bump stops, tire, plus
  the axle's anti-roll bar (rate at the wheel, N/m; two-wheel axles only).

Corner names: a single-wheel axle's corner is named after the axle; a two-wheel axle's are
``<axle>_left`` and ``<axle>_right``, left first. Corners are in axle order.

Static loads (:meth:`AxleVehicle.static_loads`) are solved from the assembled stiffness: ``K q = F_g`` with
``F_g`` the weights (the body's at its CG, each wheel's at its wheel dof) and every tire on the road; each tire
carries ``kt * (-z_wheel)``. With two axles (or one) this is the lever rule; with three or more, the load
distribution depends on the springs (a statically indeterminate support).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, replace
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from .dofs import BODY_DOF_TABLE, BODY_DOFS
from .linear import Corner, LinearModel, point_row
from .params import BumpStops, DamperCurve, FlatParams, G, _coerce_damper, _coerce_stops
from .units import check_quantities, quantity

#: the inertia field of :class:`Body` that each body dof needs (each dof's ``inertia``, :data:`~.dofs.BODY_DOFS`)
DOF_INERTIA: dict[str, str] = {d.name: d.inertia.field for d in BODY_DOF_TABLE}


class _BodyMethods:
    """The checks and the derived values of :class:`Body` (its fields come from the dof table)."""

    dofs: tuple[str, ...]

    def __post_init__(self) -> None:
        check_quantities(self, "body.")
        dofs = tuple(self.dofs) if isinstance(self.dofs, (list, tuple)) else self.dofs
        if not isinstance(dofs, tuple) or not dofs or dofs[0] != "heave" or len(set(dofs)) != len(dofs) \
                or any(d not in BODY_DOFS for d in dofs):
            raise ValueError(f"body.dofs must start with 'heave' and list each of {tuple(BODY_DOFS)} at most once, "
                             f"got {self.dofs!r}")
        object.__setattr__(self, "dofs", dofs)
        for dof in dofs:
            if getattr(self, DOF_INERTIA[dof]) <= 0:
                raise ValueError(f"body.{DOF_INERTIA[dof]} must be > 0 for the {dof} dof, "
                                 f"got {getattr(self, DOF_INERTIA[dof])!r}")

    @property
    def inertias(self) -> tuple[float, ...]:
        """The body's mass matrix diagonal, in dof order (kg, kg*m^2)."""
        return tuple(float(getattr(self, DOF_INERTIA[d])) for d in self.dofs)


def _inertia_field(i: int) -> tuple[str, type, Any]:
    d = BODY_DOF_TABLE[i]
    extra: dict[str, Any] = {} if i == 0 else {"default": 0.0, "inclusive": True}  # heave's, the mass, is required
    return (d.inertia.field, float, quantity(d.inertia.unit, d.inertia.label, maximum=d.inertia.maximum, **extra))


if TYPE_CHECKING:
    @dataclass(frozen=True)
    class Body(_BodyMethods):
        """The generated dataclass below, as type checkers see it: the mass, one inertia per dof, the dof list."""

        mass: float
        dofs: tuple[str, ...] = ("heave",)

        def __init__(self, mass: float, *args: float, dofs: tuple[str, ...] = ("heave",), **inertias: float) -> None:
            ...

        def __getattr__(self, name: str) -> float: ...
else:
    Body = dataclasses.make_dataclass(
        "Body",
        [_inertia_field(i) for i in range(len(BODY_DOF_TABLE))] + [("dofs", tuple[str, ...], ("heave",))],
        bases=(_BodyMethods,), frozen=True,
    )
    Body.__module__ = __name__  # make_dataclass's module= needs Python 3.12

Body.__doc__ = """The sprung body: its mass, inertias about its centre of gravity and its degrees of freedom.

Its fields are ``mass`` (kg) and one inertia per rotational dof of :data:`~.dofs.BODY_DOF_TABLE` (each dof's
``inertia``), then ``dofs``, the body's dof list (``heave`` first):

""" + "\n".join(f"* ``{d.inertia.field}`` ({d.inertia.unit}): {d.inertia.label}, for the ``{d.name}`` dof"
                + ("" if i == 0 else " (0 = not used)") for i, d in enumerate(BODY_DOF_TABLE)) + """

An inertia is needed (> 0) when the dof list has its dof.
"""


@dataclass(frozen=True)
class Axle:
    """One axle: position, track and the parts of each of its wheels (per wheel, SI)."""

    name: str
    x: float = quantity("m", "Axle position ahead of the CG", minimum=-100.0, maximum=100.0)
    mass: float = quantity("kg", "Unsprung mass per wheel", maximum=1e4)
    k: float = quantity("N/m", "Spring rate per wheel", maximum=1e8, typed="N/mm")
    c: float = quantity("N·s/m", "Damping per wheel", inclusive=True, maximum=1e6, typed="N·s/mm")
    kt: float = quantity("N/m", "Tire stiffness per wheel", maximum=1e8, typed="N/mm")
    ct: float = quantity("N·s/m", "Tire damping per wheel", default=0.0, inclusive=True, maximum=1e5)
    track: float = quantity("m", "Track width (0: one wheel)", default=0.0, inclusive=True, maximum=10.0)
    karb: float = quantity("N/m", "Anti-roll bar (at the wheel)", default=0.0, inclusive=True, maximum=1e8,
                           typed="N/mm")
    damper: DamperCurve | None = None
    bump_stops: BumpStops | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise ValueError(f"axle name must be an identifier (letters, digits, _), got {self.name!r}")
        check_quantities(self, f"axles[{self.name}].")
        if self.karb > 0 and self.track == 0:
            raise ValueError(f"axles[{self.name}].karb needs two wheels (track > 0), got karb {self.karb!r} on a "
                             "single-wheel axle")
        object.__setattr__(self, "damper", _coerce_damper(self.damper, f"axles[{self.name}].damper"))
        object.__setattr__(self, "bump_stops", _coerce_stops(self.bump_stops, f"axles[{self.name}].bump_stops"))

    @property
    def sides(self) -> tuple[str, ...]:
        """The wheels' road tracks: ("center",) for one wheel, ("left", "right") for two."""
        return ("center",) if self.track == 0 else ("left", "right")


@dataclass(frozen=True)
class AxleVehicle:
    """A vehicle as a body plus axles (see the module docstring).

    Attributes
    ----------
    body : the sprung body
    axles : the axles, in corner order (conventionally front to rear)
    g : gravitational acceleration, m/s^2
    name : the vehicle's name, for display and file names ("truck_3axle")
    """

    body: Body
    axles: tuple[Axle, ...]
    g: float = quantity("m/s²", "Gravity g", default=G)
    name: str = "vehicle"

    def __post_init__(self) -> None:
        if isinstance(self.body, dict):
            object.__setattr__(self, "body", Body(**self.body))
        if not isinstance(self.body, Body):
            raise ValueError(f"body must be a Body, got {type(self.body).__name__}")
        axles = tuple(Axle(**a) if isinstance(a, dict) else a for a in self.axles)
        if not axles or any(not isinstance(a, Axle) for a in axles):
            raise ValueError(f"axles must be a non-empty list of Axle, got {self.axles!r}")
        names = [a.name for a in axles]
        if len(set(names)) != len(names):
            raise ValueError(f"axle names must differ, got {names}")
        object.__setattr__(self, "axles", axles)
        check_quantities(self)
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        dofs = self.body.dofs
        # the wheels carry each dof when the corners' levers over the dofs are independent: dof by dof, each adds a
        # rank to the corner rows (else the stiffness is singular in it)
        rows = np.array([point_row(dofs, c.x, c.y) for c in self.corners()])
        for j, dof in enumerate(dofs):
            if np.linalg.matrix_rank(rows[:, : j + 1]) < j + 1:
                raise ValueError(f"a body with a {dof} dof needs {BODY_DOFS[dof].support}")
        if "roll" not in dofs and any(a.track > 0 for a in axles):
            raise ValueError("an axle with two wheels (track > 0) needs a body with a roll dof")

    def corners(self, static_loads: np.ndarray | None = None) -> tuple[Corner, ...]:
        """The corners, axle by axle (left wheel first), with the given static loads (default: 0)."""
        out = []
        for a in self.axles:
            for side in a.sides:
                name = a.name if side == "center" else f"{a.name}_{side}"
                y = 0.0 if side == "center" else (0.5 * a.track if side == "left" else -0.5 * a.track)
                out.append(Corner(name, a.x, y, side, a.name, a.mass, a.k, a.c, a.kt, a.ct, 0.0, a.damper,
                                  a.bump_stops))
        if static_loads is not None:
            out = [replace(c, static_load=float(w)) for c, w in zip(out, static_loads, strict=True)]
        return tuple(out)

    def _model(self, corners: tuple[Corner, ...]) -> LinearModel:
        bars, i = [], 0
        for a in self.axles:
            if a.karb > 0:
                bars.append((i, i + 1, a.karb))
            i += len(a.sides)
        return LinearModel(body_dofs=self.body.dofs, body_mass=self.body.inertias, corners=corners, g=self.g,
                           couplings=tuple(bars))

    def static_loads(self) -> np.ndarray:
        """Static tire force of each corner, N, from the assembled stiffness (``K q = F_g``, every tire on the
        road; a tire carries ``kt * (-z_wheel)``)."""
        return self._static_loads

    @cached_property
    def _static_loads(self) -> np.ndarray:
        model = self._model(self.corners())
        K, _ = model.stiffness_damping(model.full_contact)
        nb = len(self.body.dofs)
        weights = -self.g * np.diag(model.mass_matrix)
        # the weight acts at the CG: its generalized force on a body dof is -m g times the dof's lever at (0, 0)
        weights[:nb] = -self.g * self.body.mass * point_row(self.body.dofs, 0.0, 0.0)
        try:
            q = np.linalg.solve(K, weights)
        except np.linalg.LinAlgError:
            raise ValueError("the vehicle's static equilibrium is undetermined (singular stiffness): check the "
                             "axles' positions and tracks against the body's dofs") from None
        loads = -model.kt * q[nb:]
        # the CG on the centre line and an axle's two identical wheels load both wheels alike: their mean makes
        # the symmetry exact (the solve leaves them an ulp apart)
        i = 0
        for a in self.axles:
            if len(a.sides) == 2:
                loads[i : i + 2] = 0.5 * (loads[i] + loads[i + 1])
            i += len(a.sides)
        loads.setflags(write=False)
        return loads

    def linear_model(self) -> LinearModel:
        """The :class:`~.linear.LinearModel` of the vehicle, with its static loads."""
        return self._model(self.corners(self.static_loads()))

    def override_keys(self, positions: bool = False) -> tuple[str, ...]:
        """The dotted keys of :meth:`with_overrides` that replace one field: ``g``, ``body.<field>`` and
        ``axles.<axle>.<field>`` for every axle by name (``positions``: also by its position, ``axles.0.k``)."""
        ids = [a.name for a in self.axles] + ([str(i) for i in range(len(self.axles))] if positions else [])
        return ("g", *(f"body.{f}" for f in _BODY_FIELDS), *(f"axles.{a}.{f}" for a in ids for f in _AXLE_FIELDS))

    def with_overrides(self, overrides: Mapping[str, Any], source: str = "vehicle overrides") -> AxleVehicle:
        """A copy with fields replaced, by dotted key (SI units):

        * ``"body.<field>"``: a field of the body (``body.mass``, ``body.iy``, ``body.dofs``);
        * ``"axles.<axle>.<field>"``: a field of one axle, named (``axles.front.k``) or by its position from 0
          (``axles.0.k``);
        * ``"g"``, ``"name"``, and ``"body"`` or ``"axles"`` whole (a mapping / a list of mappings), applied first.

        Errors are ValueErrors naming the key: an unknown key, axle or field (listing the valid ones), or a value
        its field refuses.
        """
        whole = {k: v for k, v in overrides.items() if k in ("g", "name", "body", "axles")}
        out = self
        if whole:
            try:
                out = replace(self, **whole)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{source} {sorted(whole)}: {exc}") from exc
        names = [a.name for a in out.axles]
        body: dict[str, Any] = {}
        axles: dict[int, dict[str, Any]] = {}
        keys: dict[str, str] = {}  # field path -> the key that set it, for the value errors
        for key, value in overrides.items():
            if key in whole:
                continue
            parts = key.split(".") if isinstance(key, str) else []
            if len(parts) == 2 and parts[0] == "body":
                if parts[1] not in _BODY_FIELDS:
                    raise ValueError(f"{source}: unknown body field {parts[1]!r} in {key!r}; valid fields: "
                                     f"{list(_BODY_FIELDS)}")
                body[parts[1]] = value
                keys[f"body.{parts[1]}"] = key
            elif len(parts) == 3 and parts[0] == "axles":
                which, name = parts[1], parts[2]
                if which in names:
                    i = names.index(which)
                elif which.isdigit() and int(which) < len(names):
                    i = int(which)
                else:
                    raise ValueError(f"{source}: unknown axle {which!r} in {key!r}; the axles are {names} (or their "
                                     f"positions 0 to {len(names) - 1})")
                if name not in _AXLE_FIELDS:
                    raise ValueError(f"{source}: unknown axle field {name!r} in {key!r}; valid fields: "
                                     f"{list(_AXLE_FIELDS)}")
                axles.setdefault(i, {})[name] = value
                keys[f"axles[{names[i]}].{name}"] = key
            else:
                raise ValueError(f"{source}: unknown key {key!r} for an axle vehicle; valid keys: g, name, body, axles, "
                                 f"body.<field> ({', '.join(_BODY_FIELDS)}) and axles.<axle>.<field> (axle: "
                                 f"{', '.join(names)} or 0 to {len(names) - 1}; field: {', '.join(_AXLE_FIELDS)})")

        def named(exc: Exception) -> str:  # the key whose value was refused, when the message names its field
            hits = [k for path, k in keys.items() if path in str(exc)]
            return f"{source} {hits[0]!r}" if len(hits) == 1 else source

        try:
            new_body = replace(out.body, **body) if body else out.body
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{named(exc)}: {exc}") from exc
        new_axles = list(out.axles)
        for i, fields in axles.items():
            try:
                new_axles[i] = replace(new_axles[i], **fields)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{named(exc)}: {exc}") from exc
        try:
            return replace(out, body=new_body, axles=tuple(new_axles))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{source}: {exc}") from exc


_BODY_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Body))
_AXLE_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Axle) if f.name != "name")


#: any vehicle's parameters: a flat parameter class or a body with axles
VehicleParams = FlatParams | AxleVehicle


def axle_vehicle_from_dict(data: dict[str, Any], source: str = "vehicle") -> AxleVehicle:
    """An :class:`AxleVehicle` from a mapping ``{body: {...}, axles: [{...}, ...], g?, name?}`` (unknown keys are
    errors naming the key)."""
    allowed = {"body", "axles", "g", "name"}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ValueError(f"{source}: unknown key(s) {unknown} for an axle vehicle; valid keys: {sorted(allowed)}")
    for need in ("body", "axles"):
        if need not in data:
            raise ValueError(f"{source}: missing key {need!r} for an axle vehicle")
    body = data["body"]
    if not isinstance(body, dict):
        raise ValueError(f"{source}: body must be a mapping, got {body!r}")
    body_keys = {d.inertia.field for d in BODY_DOF_TABLE} | {"dofs"}
    unknown = sorted(set(body) - body_keys)
    if unknown:
        raise ValueError(f"{source}: unknown body key(s) {unknown}; valid keys: {sorted(body_keys)}")
    axles = data["axles"]
    if not isinstance(axles, list) or not axles:
        raise ValueError(f"{source}: axles must be a non-empty list of mappings, got {axles!r}")
    axle_keys = {f for f in Axle.__dataclass_fields__}
    parsed: list[dict[str, Any]] = []
    for i, a in enumerate(axles):
        if not isinstance(a, dict):
            raise ValueError(f"{source}: axles[{i}] must be a mapping, got {a!r}")
        unknown = sorted(set(a) - axle_keys)
        if unknown:
            raise ValueError(f"{source}: unknown key(s) {unknown} in axles[{i}]; valid keys: {sorted(axle_keys)}")
        missing = sorted(k for k in ("name", "x", "mass", "k", "c", "kt") if k not in a)
        if missing:
            raise ValueError(f"{source}: axles[{i}] misses key(s) {missing}")
        parsed.append({k: _number(v, f"{source}: axles[{i}].{k}") if k not in ("name", "damper", "bump_stops")
                       else v for k, v in a.items()})
    try:
        body_args: dict[str, Any] = {k: (tuple(v) if isinstance(v, (list, tuple)) else v) if k == "dofs"
                                     else _number(v, f"{source}: body.{k}") for k, v in body.items()}
        extra: dict[str, Any] = {k: (_number(v, f"{source}: {k}") if k == "g" else v)
                                 for k, v in data.items() if k in ("g", "name")}
        return AxleVehicle(body=Body(**body_args), axles=tuple(Axle(**a) for a in parsed), **extra)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{source}: {exc}") from exc


def _number(value: Any, name: str) -> float:
    if isinstance(value, str):  # YAML 1.1 reads 2e4 (no dot) as a string
        try:
            value = float(value)
        except ValueError:
            raise ValueError(f"{name} must be a number, got {value!r}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    return float(value)


__all__ = ["DOF_INERTIA", "Axle", "AxleVehicle", "Body", "VehicleParams", "axle_vehicle_from_dict"]
