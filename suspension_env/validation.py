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

# The physical bounds of a road event built from a mapping (env config, CLI flags, the app: roads.check_event_size):
# its height, depth or amplitude at most 0.5 m, above any kerb, speed hump or pothole a road vehicle drives over
# (0.1 to 0.3 m) and several times the suspension travel of every preset;
MAX_ROAD_HEIGHT = 0.5  # m
# its length (a bump, a pothole, a ramp, a sweep) and a sine's wavelength at most 100 m, above ISO 8608's longest
# wavelength (its band ends at 0.011 cycles/m, 91 m): a longer undulation is the road's grade, not its unevenness.
MAX_EVENT_LENGTH = 100.0  # m


def check_real(name: str, value: Any, minimum: float | None = None, maximum: float | None = None, *,
               open_min: bool = False, open_max: bool = False, allowed: str | None = None) -> float:
    """``value`` as a finite float (bools are refused), ``>= minimum`` and ``<= maximum`` when given (``>`` with
    ``open_min``, ``<`` with ``open_max``): the package's one check of a real number.

    ``TypeError`` if ``value`` is not a real number, ``ValueError`` if it is NaN, infinite or out of bounds; both
    name ``name`` and say what is allowed: ``allowed`` (a phrase such as ``"a finite positive real number in Hz"``)
    or, by default, the bounds (``"a finite number > 0"``; ``"finite"`` without bounds).
    """
    if allowed is None and (minimum is not None or maximum is not None):
        allowed = "a finite number " + _bounds(minimum, maximum, open_min, open_max)
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise TypeError(f"{name} must be {allowed or 'a real number'}, got {type(value).__name__} {value!r}")
    out = float(value)
    if not (math.isfinite(out) and (minimum is None or (out > minimum if open_min else out >= minimum))
            and (maximum is None or (out < maximum if open_max else out <= maximum))):
        raise ValueError(f"{name} must be {allowed or 'finite'}, got {value!r}")
    return out


def _bounds(minimum: float | None, maximum: float | None, open_min: bool, open_max: bool) -> str:
    """``"> 0"``, ``"<= 1"`` or ``"in (0, 1]"``: the bounds of :func:`check_real` in words."""
    if minimum is not None and maximum is not None:
        return f"in {'(' if open_min else '['}{minimum:g}, {maximum:g}{')' if open_max else ']'}"
    if minimum is not None:
        return f"{'>' if open_min else '>='} {minimum:g}"
    return f"{'<' if open_max else '<='} {maximum:g}"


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

# The memory one input may make the package allocate at once (an episode's arrays, an analysis run, a road):
# 1 GB, well inside any machine this package runs on, so that a mistyped size is refused before it allocates
# instead of filling the machine's memory.
MAX_BYTES = 1e9  # B
FLOAT_BYTES = 8  # B per float64 value
# The farthest any episode drives: its road under each wheel and the seat at every sample take at least 2 values
# per sample (one corner), so MAX_BYTES allows at most 6.25e7 samples; at the largest physics step (1/260 s, the
# Wk filter's rate) and MAX_SPEED that is 2.0e7 m (20 000 km). A road event placed farther is never met.
MAX_REACH = MAX_SPEED * (MAX_BYTES / (2 * FLOAT_BYTES)) / 260.0  # m


def check_int(name: str, value: Any, minimum: int | None = None, maximum: int | None = None) -> int:
    """``value`` as an int (bools and floats are refused), ``>= minimum`` and ``<= maximum`` when given."""
    if minimum is not None and maximum is not None:
        allowed = f"an integer from {minimum} to {maximum}"
    elif maximum is not None:
        allowed = f"an integer <= {maximum}"
    else:
        allowed = "an integer" if minimum is None else f"an integer >= {minimum}"
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be {allowed}, got {type(value).__name__} {value!r}")
    out = int(value)
    if (minimum is not None and out < minimum) or (maximum is not None and out > maximum):
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    return out


def check_threads(num_threads: Any, name: str = "num_threads") -> int:
    """``num_threads`` as an int from 1 to the threads of Numba's pool (``NUMBA_NUM_THREADS``, by default the
    machine's cores), which run the compiled kernels' parts."""
    import numba  # here: the validation module is imported where Numba is not needed

    most = int(numba.config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]  # set at import from the environment
    try:
        return check_int(name, num_threads, minimum=1, maximum=most)
    except ValueError as exc:
        raise ValueError(f"{exc} (the threads of Numba's pool, NUMBA_NUM_THREADS = {most})") from None


def check_choice(name: str, value: Any, allowed: Sequence[str]) -> str:
    """``value``, a string that is one of ``allowed`` (``TypeError`` for another type, ``ValueError`` otherwise)."""
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a string, one of {list(allowed)}, got {type(value).__name__} {value!r}")
    if value not in allowed:
        raise ValueError(f"{name} must be one of {list(allowed)}, got {value!r}")
    return value


def check_speed(name: str, value: Any, unit: str = "m/s") -> float:
    """A speed > 0 and at most :data:`MAX_SPEED`; ``unit`` is ``"m/s"`` (the API) or ``"km/h"`` (the CLI flags),
    the unit ``value`` is in and the message speaks."""
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise TypeError(f"{name} must be a real number (a speed in {unit}), got {type(value).__name__} {value!r}")
    v = float(value)
    limit = MAX_SPEED if unit == "m/s" else MAX_SPEED * 3.6
    if not 0 < v <= limit * (1 + 1e-12):  # NaN fails too
        other = f" ({MAX_SPEED * 3.6:g} km/h)" if unit == "m/s" else ""
        raise ValueError(f"{name} must be a speed > 0 and <= {limit:.4g} {unit}{other} (validation.MAX_SPEED, above "
                         f"any road vehicle), got {value!r}")
    return v


def _gb(nbytes: float) -> str:
    return f"{nbytes / 1e9:.3g} GB"


def check_memory(terms: Sequence[tuple[str, float, str, float]], remedy: str = "") -> float:
    """Refuse, before anything is allocated, a size whose float64 arrays would exceed :data:`MAX_BYTES`.

    ``terms`` are ``(expression, count, items, values per item)``: e.g. ``("duration / dt", 4e6, "samples", 30)``
    reads "duration / dt = 4,000,000 samples x 30 values"; the message gives each term, the total in GB and
    the bound. Returns the bytes the terms imply.
    """
    parts, total = [], 0.0
    for expression, count, items, per in terms:
        count, per = float(count), float(per)
        total += count * per * FLOAT_BYTES
        parts.append(f"{expression} = {count:,.0f} {items} x {per:g} values")
    if not math.isfinite(total) or total > MAX_BYTES:
        what = parts[0] if len(parts) == 1 else "(" + ") + (".join(parts) + ")"
        raise ValueError(f"{what} x {FLOAT_BYTES} B = {_gb(total)} > the {_gb(MAX_BYTES)} bound on the memory one "
                         f"input may take (validation.MAX_BYTES)" + (f"; {remedy}" if remedy else ""))
    return total


def check_overrides(name: str, value: Any, structured: Sequence[str] = ()) -> dict[str, Any]:
    """A mapping of vehicle field overrides in SI units: every value a finite real number (strings and bools are
    refused, as in every other section), except the fields named in ``structured`` (a damper curve, bump stops:
    a mapping, an object or ``None``, which the parameter classes check). A dotted key (an axle vehicle's
    ``axles.front.bump_stops``) is structured when its last part is."""
    if not isinstance(value, dict):
        raise TypeError(f"{name} must be a mapping of vehicle field -> value (SI), e.g. {{'ks': 18000.0}}, got "
                        f"{type(value).__name__} {value!r}")
    out: dict[str, Any] = {}
    for key, v in value.items():
        if not isinstance(key, str):
            raise TypeError(f"{name} keys must be vehicle field names (strings), got {type(key).__name__} {key!r}")
        if key.rsplit(".", 1)[-1] in structured:
            out[key] = v
            continue
        if isinstance(v, str):
            raise TypeError(f"{name}.{key} must be a real number, got the string {v!r} (numbers are not read from "
                            f"strings; in YAML write 2.0e4, not 2e4, which YAML 1.1 reads as a string)")
        out[key] = check_real(f"{name}.{key}", v)
    return out


def check_finite_array(name: str, value: np.ndarray) -> np.ndarray:
    """``value`` unchanged if every entry is finite, else a ValueError naming ``name`` and the first bad entry (a
    0-d array: its value)."""
    finite = np.isfinite(value)
    if finite.all():
        return value
    if value.ndim == 0:
        raise ValueError(f"{name} must be finite, got {float(value)!r}")
    bad = ~finite
    where = tuple(int(i) for i in np.argwhere(bad)[0])
    index = where[0] if len(where) == 1 else where
    raise ValueError(f"{name} must be finite: {int(bad.sum())} of its {value.size} entries are NaN or infinite "
                     f"(the first at index {index}: {float(value[where])!r})")
