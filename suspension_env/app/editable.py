"""The vehicle parameters the page edits: every scalar quantity of a vehicle's parameters and of its parts, by key.

The keys are the vehicle's own override keys (:func:`~suspension_env.models.override_keys`, what
``load_vehicle(params, overrides)`` replaces one field with): a flat parameter class's field names (``ks``); a
vehicle built from parts, ``body.<field>`` and ``axles.<axle>.<field>`` (``body.mass``, ``axles.front.k``). Of
them the page edits the scalar (float) fields, each with the unit, label and bounds of its field metadata
(:func:`~suspension_env.models.quantities` of the part that holds it), the label naming the part ("front: Spring
rate per wheel"). Nothing here asks the vehicle's kind: the parts are read as dataclasses.

Not typed on the page (they stay at the preset's values): gravity (:data:`NOT_EDITED`, not a vehicle property),
text, lists and optional settings (a name, the dof list, a damper curve, bump stops). Of a part with a dof list
(the body), only the inertias of its dofs (each dof's ``inertia``,
:data:`~suspension_env.models.BODY_DOF_TABLE`) are edited, and each must then be > 0 (the part needs it).
"""

from __future__ import annotations

import dataclasses
import typing
from typing import Any

from ..models import BODY_DOF_TABLE, Quantity, override_keys, quantities

#: scalar parameters the page leaves at the preset's value (gravity is not a vehicle property)
NOT_EDITED: frozenset[str] = frozenset({"g"})
#: the field of the inertia of each body dof (the body's mass is the heave dof's), by dof
INERTIA_FIELDS: dict[str, str] = {d.name: d.inertia.field for d in BODY_DOF_TABLE}
KEY_SEPARATOR = "."  # between the parts of a key (``axles.front.k``)


def scalar_quantities(cls: type) -> dict[str, Quantity]:
    """The :class:`~suspension_env.models.Quantity` of each scalar (float) field of the dataclass ``cls`` but
    those of :data:`NOT_EDITED`, by field name, in declaration order.

    Raises
    ------
    KeyError
        If a scalar field is not declared as a quantity (no unit and label; the message names it).
    """
    hints = typing.get_type_hints(cls)
    declared = quantities(cls)
    out = {}
    for f in dataclasses.fields(cls):
        if hints[f.name] is not float or f.name in NOT_EDITED:
            continue
        if f.name not in declared:
            raise KeyError(f"{cls.__name__}.{f.name} has no label and unit: declare it with "
                           "suspension_env.models.quantity(unit, label, ...)")
        out[f.name] = declared[f.name]
    return out


def _part_quantities(part: Any) -> dict[str, Quantity]:
    """The scalar quantities of one part (or of flat parameters); of a part with a dof list, only the inertias
    of its dofs, each required > 0."""
    found = scalar_quantities(type(part))
    dofs = getattr(part, "dofs", None)
    if dofs is None:
        return found
    unused = {f for d, f in INERTIA_FIELDS.items() if d not in dofs}
    used = {INERTIA_FIELDS[d] for d in dofs}
    return {k: dataclasses.replace(q, inclusive=False) if k in used else q for k, q in found.items() if k not in unused}


def editable_quantities(params: Any) -> dict[str, Quantity]:
    """Key -> :class:`~suspension_env.models.Quantity` of every scalar quantity the page edits of the vehicle
    parameters ``params`` and of their parts (see the module docstring), in the order of the override keys; the
    label of a part's field starts with the part's name ("body: ", "front: ")."""
    parts: dict[str, dict[str, Quantity]] = {}  # path of a part ("" for the parameters) -> its quantities
    out: dict[str, Quantity] = {}
    for key in override_keys(params):
        path, _, name = key.rpartition(KEY_SEPARATOR)
        if path not in parts:
            parts[path] = _part_quantities(parameter_value(params, path) if path else params)
        q = parts[path].get(name)
        if q is not None:
            out[key] = dataclasses.replace(q, label=f"{path.rpartition(KEY_SEPARATOR)[2]}: {q.label}") if path else q
    return out


def parameter_value(params: Any, key: str) -> Any:
    """The value of ``key`` (an override key, or the path of a part: ``axles.front``) in ``params``: a part of a
    tuple of parts is found by its ``name``."""
    value = params
    for name in key.split(KEY_SEPARATOR):
        if isinstance(value, tuple):
            value = next(item for item in value if item.name == name)
        else:
            value = getattr(value, name)
    return value
