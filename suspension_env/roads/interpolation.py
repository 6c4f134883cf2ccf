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
    (m/m, one fewer): :func:`_in_cells` at the position in cells ``(x - start) / dx``."""
    return _in_cells(h, slopes, dx, (x - start) / dx)


@_jit()
def _in_cells(h: np.ndarray, slopes: np.ndarray, dx: float, t: float) -> float:  # pragma: no cover
    """Height at ``t`` cells from the grid's start (``t = (x - start) / dx``): the cell's left height plus its
    slope times the distance into it (the last cell extends to the grid's end)."""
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
    ``[start, start + dx * (h.size - 1)]`` (nothing is clipped: the caller raises; ``out`` is then partly
    written). For each offset and extra distance the positions in cells are computed first, in one pass with
    the range check (a loop the compiler vectorizes: most of the time of the one-pass loop was its division),
    then the heights."""
    end = start + dx * (h.size - 1)
    n = times.size
    base = np.empty(n)
    cells = np.empty(n)
    for s in range(n):
        base[s] = x0 + speed * times[s]
    for c in range(offsets.size):
        for e in range(extra.size):
            oc, ex = offsets[c], extra[e]
            inside = True
            for s in range(n):
                x = base[s] + oc + ex
                inside &= (x >= start) & (x <= end)  # False for NaN too
                cells[s] = (x - start) / dx
            if not inside:  # the first time of any offset and extra distance
                for s in range(n):
                    for c2 in range(offsets.size):
                        for e2 in range(extra.size):
                            x = base[s] + offsets[c2] + extra[e2]
                            if not (start <= x <= end):
                                return s
            for s in range(n):
                out[s, c, e] = _in_cells(h, slopes, dx, cells[s])
    return -1
