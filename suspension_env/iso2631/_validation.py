"""Input validation shared by the :mod:`suspension_env.iso2631` modules."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from suspension_env.validation import check_finite_array, check_real

__all__ = ["check_positive", "as_signal"]


def check_positive(value: float, name: str, unit: str = "") -> float:
    """Return ``value`` as a float, requiring a finite real number > 0 (:func:`~suspension_env.validation.check_real`:
    ``TypeError`` for a non-number, ``ValueError`` for a bad value)."""
    return check_real(name, value, 0.0, open_min=True, allowed=f"a finite positive real number{unit}")


def as_signal(signal: ArrayLike, axis: int = -1, name: str = "signal") -> NDArray[np.float64]:
    """Convert ``signal`` to a float64 array, requiring it finite and non-empty along ``axis``."""
    try:
        x = np.asarray(signal, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a real numeric array; got {type(signal).__name__}") from exc
    if x.ndim == 0:
        raise ValueError(f"{name} must be an array with a time axis, got a scalar")
    if not isinstance(axis, (int, np.integer)) or not -x.ndim <= axis < x.ndim:
        raise ValueError(f"axis must be an integer in [{-x.ndim}, {x.ndim - 1}] for a {x.ndim}-d {name}")
    if x.shape[axis] == 0:
        raise ValueError(f"{name} must contain at least one sample along axis {axis}")
    return check_finite_array(name, x)
