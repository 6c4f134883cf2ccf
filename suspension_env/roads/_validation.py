"""Private argument-checking helpers shared by the road modules.

Every helper raises :class:`ValueError` with a message that names the offending
parameter and states what is allowed.
"""

from __future__ import annotations

import math
from numbers import Real

import numpy as np
from numpy.typing import ArrayLike

from suspension_env.validation import MAX_EVENT_LENGTH, MAX_ROAD_HEIGHT


def as_real(name: str, value: object) -> float:
    """Return ``value`` as a finite float, or raise ``ValueError`` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    return out


def as_positive(name: str, value: object, unit: str = "") -> float:
    """Return ``value`` as a finite float > 0, or raise ``ValueError`` naming ``name``."""
    out = as_real(name, value)
    if out <= 0.0:
        suffix = f" {unit}" if unit else ""
        raise ValueError(f"{name} must be positive (> 0{suffix}), got {value!r}")
    return out


def as_nonnegative(name: str, value: object, unit: str = "") -> float:
    """Return ``value`` as a finite float >= 0, or raise ``ValueError`` naming ``name``."""
    out = as_real(name, value)
    if out < 0.0:
        suffix = f" {unit}" if unit else ""
        raise ValueError(f"{name} must be non-negative (>= 0{suffix}), got {value!r}")
    return out


def as_nonzero(name: str, value: object) -> float:
    """Return ``value`` as a finite, non-zero float, or raise ``ValueError`` naming ``name``."""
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
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must contain only finite positions (m); got NaN or infinity")
    return arr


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
