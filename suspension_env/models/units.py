"""Physical quantities as field metadata: the unit, label and bounds of every numeric vehicle parameter.

A parameter field is declared with :func:`quantity`, which stores its SI unit, a label, its lower bound and a
plausible upper bound in ``dataclasses.field(metadata=...)``. The parameter classes' validator
(:func:`check_quantities`) reads the lower bound; the app (``suspension_env.app.inputs.FIELD_UNITS``), the CLI
and the docs read the unit, the label and both bounds, so a new field is described once, where it is declared.
The upper bound is a plausibility limit for typed input (a number far beyond it is a typo, not a vehicle): the
app refuses beyond it, the parameter classes do not.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from ..validation import check_real

#: the metadata key of a field's :class:`Quantity`
QUANTITY = "quantity"


@dataclass(frozen=True)
class Quantity:
    """The description of a numeric parameter.

    Attributes
    ----------
    unit : SI unit ("kg", "N/m", ...)
    label : a short human label ("Sprung mass ms")
    minimum : lower bound, SI; the value must be > minimum, or >= when ``inclusive``
    inclusive : whether ``minimum`` itself is allowed
    maximum : plausible upper bound, SI (read by input forms, not enforced by the parameter classes)
    typed : the unit people type the value in ("N/mm" for a spring rate), default the SI unit
    """

    unit: str
    label: str
    minimum: float = 0.0
    inclusive: bool = False
    maximum: float | None = None
    typed: str | None = None

    def check(self, name: str, value: Any) -> None:
        """:func:`~suspension_env.validation.check_real` of ``value`` against the lower bound: ``TypeError`` naming
        ``name`` unless it is a real number, ``ValueError`` unless it is finite and within the bound."""
        check_real(name, value, self.minimum, open_min=not self.inclusive)


def quantity(unit: str, label: str, *, default: Any = dataclasses.MISSING, minimum: float = 0.0,
             inclusive: bool = False, maximum: float | None = None, typed: str | None = None) -> Any:
    """A dataclass field holding a physical quantity (see :class:`Quantity`); ``inclusive`` allows ``minimum``."""
    meta = {QUANTITY: Quantity(unit, label, minimum, inclusive, maximum, typed)}
    return dataclasses.field(default=default, metadata=meta)


def quantities(cls_or_obj: Any) -> dict[str, Quantity]:
    """The :class:`Quantity` of each quantity field of a dataclass, by field name, in declaration order."""
    return {f.name: f.metadata[QUANTITY] for f in dataclasses.fields(cls_or_obj) if QUANTITY in f.metadata}


def check_quantities(obj: Any, prefix: str = "") -> None:
    """Check every quantity field of the dataclass instance ``obj`` (messages name ``prefix + field``)."""
    for name, q in quantities(obj).items():
        q.check(prefix + name, getattr(obj, name))
