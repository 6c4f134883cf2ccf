"""The package's argument checks: ``TypeError`` for a wrong type, ``ValueError`` for a bad value.

Every check names the parameter and says what is allowed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from numbers import Real
from typing import Any

import numpy as np

# The one physical speed limit of every input (env config, reset options, CLI flags, the app): 300 km/h, above
# any road vehicle this package models; it also bounds the road lengths an episode synthesises.
MAX_SPEED = 300.0 / 3.6  # m/s


def check_real(name: str, value: Any) -> float:
    """``value`` as a finite float (bools are refused)."""
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return out


def check_sequence(name: str, value: Any, length: tuple[int, int]) -> Sequence[Any]:
    """A list, tuple or 1-D array of ``length[0]``..``length[1]`` items."""
    if isinstance(value, np.ndarray):
        if value.ndim != 1:
            raise ValueError(f"{name} must be one-dimensional, got shape {value.shape}")
        value = value.tolist()
    if not isinstance(value, (list, tuple)):
        raise TypeError(f"{name} must be a list, got {type(value).__name__} {value!r}")
    lo, hi = length
    if not lo <= len(value) <= hi:
        allowed = f"{lo}" if lo == hi else f"{lo} to {hi}"
        raise ValueError(f"{name} must have {allowed} items, got {len(value)}: {value!r}")
    return value
