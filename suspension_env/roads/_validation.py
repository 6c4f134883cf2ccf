"""Private argument-checking helpers shared by the road modules.

Every helper raises :class:`TypeError` for a wrong type and :class:`ValueError` for a bad value (the numbers
through :func:`suspension_env.validation.check_real`), with a message that names the offending parameter and
states what is allowed.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from suspension_env.validation import MAX_EVENT_LENGTH, MAX_ROAD_HEIGHT, check_finite_array, check_real


def as_real(name: str, value: object) -> float:
    """``value`` as a finite float: ``TypeError`` for a non-number, ``ValueError`` for NaN or an infinity (naming
    ``name``)."""
    return check_real(name, value, allowed="a finite real number")


def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""


def as_positive(name: str, value: object, unit: str = "") -> float:
    """``value`` as a finite float > 0 (``TypeError`` / ``ValueError`` naming ``name``)."""
    return check_real(name, value, 0.0, open_min=True, allowed=f"positive (> 0{_unit(unit)})")


def as_nonnegative(name: str, value: object, unit: str = "") -> float:
    """``value`` as a finite float >= 0 (``TypeError`` / ``ValueError`` naming ``name``)."""
    return check_real(name, value, 0.0, allowed=f"non-negative (>= 0{_unit(unit)})")


def as_nonzero(name: str, value: object) -> float:
    """``value`` as a finite, non-zero float (``TypeError`` / ``ValueError`` naming ``name``)."""
    out = as_real(name, value)
    if out == 0.0:
        raise ValueError(f"{name} must be non-zero (positive or negative), got {value!r}")
    return out


def as_positions(x: ArrayLike, name: str = "x") -> np.ndarray:
    """Convert longitudinal positions to a float64 array and check they are finite."""
    try:
        arr = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be real positions in metres, got {x!r}") from exc
    return check_finite_array(name, arr)


def as_event_height(name: str, value: object, nonzero: bool = False) -> float:
    """A road event's height, depth or amplitude (m): > 0 (or non-zero, either sign, with ``nonzero``) and of
    magnitude at most ``validation.MAX_ROAD_HEIGHT``; ``ValueError`` naming ``name`` otherwise."""
    out = as_nonzero(name, value) if nonzero else as_positive(name, value, "m")
    if abs(out) > MAX_ROAD_HEIGHT:
        allowed = f"from -{MAX_ROAD_HEIGHT:g} to {MAX_ROAD_HEIGHT:g} m" if nonzero else f"> 0 and <= {MAX_ROAD_HEIGHT:g} m"
        raise ValueError(f"{name} must be {allowed} (validation.MAX_ROAD_HEIGHT, above any kerb, hump or pothole a "
                         f"road vehicle drives over), got {value!r}")
    return out


def as_event_length(name: str, value: object, zero_allowed: bool = False) -> float:
    """A road event's length or wavelength (m): > 0 (>= 0 with ``zero_allowed``) and at most
    ``validation.MAX_EVENT_LENGTH``; ``ValueError`` naming ``name`` otherwise."""
    out = as_nonnegative(name, value, "m") if zero_allowed else as_positive(name, value, "m")
    if out > MAX_EVENT_LENGTH:
        raise ValueError(f"{name} must be {'>=' if zero_allowed else '>'} 0 and <= {MAX_EVENT_LENGTH:g} m "
                         f"(validation.MAX_EVENT_LENGTH, above ISO 8608's longest wavelength, 91 m: a longer "
                         f"undulation is the road's grade), got {value!r}")
    return out
