"""Linear interpolation on a uniform grid, compiled: the one formula of a grid road's height.

:class:`~suspension_env.roads.GridRoad` and :class:`~suspension_env.roads.ISO8608` answer
:meth:`~suspension_env.roads.Road.height` with :func:`heights_at`; an episode's reset samples its road
under every wheel of a car moving at constant speed with :func:`heights_moving`, which evaluates the
same formula at the positions ``x0 + speed * t + offset`` without building them as an array. Both
return the same float64 values to the bit as the cell-slope interpolation they replace
(``numpy.interp`` up to rounding).

Compiled once per machine with the package's Numba settings (:func:`suspension_env.jit.jit`).
"""

from __future__ import annotations

import numpy as np

from ..jit import jit as _jit


@_jit()
def _at(h: np.ndarray, slopes: np.ndarray, start: float, dx: float, x: float) -> float:  # pragma: no cover
    """Height at ``x`` (m) on the grid ``start + dx * i`` with heights ``h`` (m) and cell slopes ``slopes``
    (m/m, one fewer): the cell's left height plus its slope times the distance into it (the last cell
    extends to the grid's end)."""
    t = (x - start) / dx  # position in cells
    c = int(t)
    if c > slopes.size - 1:
        c = slopes.size - 1
    if c < 0:
        c = 0
    return slopes[c] * (t - c) * dx + h[c]


@_jit()
def heights_at(h: np.ndarray, slopes: np.ndarray, start: float, dx: float, x: np.ndarray, out: np.ndarray
               ) -> None:  # pragma: no cover - compiled
    """``out[i]`` = the height at ``x[i]`` (1-d arrays; the positions are checked by the caller)."""
    for i in range(x.size):
        out[i] = _at(h, slopes, start, dx, x[i])


@_jit()
def heights_moving(h: np.ndarray, slopes: np.ndarray, start: float, dx: float, x0: float, speed: float, times: np.ndarray,
                   offsets: np.ndarray, extra: np.ndarray, out: np.ndarray) -> int:  # pragma: no cover - compiled
    """``out[s, c, e]`` = the height at ``x0 + speed * times[s] + offsets[c] + extra[e]`` (m, m/s, s; the sums
    in that order, as NumPy broadcasts them).

    Returns -1, or the index ``s`` of the first time at which a position lies outside the grid
    ``[start, start + dx * (h.size - 1)]`` (nothing is clipped: the caller raises)."""
    end = start + dx * (h.size - 1)
    for s in range(times.size):
        base = x0 + speed * times[s]
        for c in range(offsets.size):
            xc = base + offsets[c]
            for e in range(extra.size):
                x = xc + extra[e]
                if not (start <= x <= end):
                    return s
                out[s, c, e] = _at(h, slopes, start, dx, x)
    return -1
