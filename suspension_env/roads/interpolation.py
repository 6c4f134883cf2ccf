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

#: The files this module's compiled code inlines, with their digests (Numba's cache: suspension_env.jit)
_COMPILED_WITH = {"jit.py": "8e02e8a4bc298033"}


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
    base, cells = _moving(x0, speed, times)
    for c in range(offsets.size):
        for e in range(extra.size):
            if not _in_range(base, offsets[c], extra[e], start, end, dx, cells):
                return _first_outside(base, offsets, extra, start, end)
            for s in range(times.size):
                out[s, c, e] = _in_cells(h, slopes, dx, cells[s])
    return -1


@_jit()
def window_moving(row: np.ndarray, row_slopes: np.ndarray, offset: int, points: int, reverse: bool, scale: float,
                  taper: np.ndarray, start: float, dx: float, x0: float, speed: float, times: np.ndarray,
                  offsets: np.ndarray, extra: np.ndarray, out: np.ndarray) -> int:  # pragma: no cover - compiled
    """:func:`heights_moving` of a window of a road bank's row without making the window's arrays: the grid road
    ``x[i] = start + dx * i``, ``i < points``, with the heights ``h[i] = (scale * row[offset + i]) * taper[i]``
    (``row[offset + points - 1 - i]`` if ``reverse``; ``taper`` is 1 beyond its values) and the cell slopes
    ``(h[i + 1] - h[i]) / (x[i + 1] - x[i])`` in the fade-in's cells (``i < taper.size - 1``), beyond them
    ``scale * row_slopes[offset + i]``, or ``-(scale * row_slopes[offset + points - 2 - i])`` backwards
    (:class:`~suspension_env.roads.bank.BankWindow` makes its arrays by these formulas, so its ``height`` gives
    the same values)."""
    end = start + dx * (points - 1)
    base, cells = _moving(x0, speed, times)
    heights, slopes = row[offset : offset + points], row_slopes[offset : offset + points - 1]
    for c in range(offsets.size):
        for e in range(extra.size):
            if not _in_range(base, offsets[c], extra[e], start, end, dx, cells):
                return _first_outside(base, offsets, extra, start, end)
            if reverse:  # height k is row[offset + points - 1 - k], slope k -(scale * row_slopes[offset + points - 2 - k])
                _window_pass(heights[::-1], slopes[::-1], -1.0, scale, taper, start, dx, cells, out[:, c, e])
            else:
                _window_pass(heights, slopes, 1.0, scale, taper, start, dx, cells, out[:, c, e])
    return -1


@_jit()
def _window_pass(heights: np.ndarray, slopes: np.ndarray, sign: float, scale: float, taper: np.ndarray, start: float,
                 dx: float, cells: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover - compiled
    """``out[s]`` = the window's height at ``cells[s]`` cells from its start (:func:`window_moving`'s formulas;
    ``heights``, ``slopes`` the bank's, in the window's direction, ``sign`` -1 backwards). Compiled once for the
    forward and once for the backward stride."""
    n_fade, last = taper.size - 1, heights.size - 2
    for s in range(cells.size):
        t = cells[s]
        k = min(max(int(t), 0), last)
        h = scale * heights[k]
        if k < n_fade:
            h *= taper[k]
            slope = (scale * heights[k + 1] * taper[k + 1] - h) / ((start + dx * (k + 1)) - (start + dx * k))
        else:
            slope = sign * (scale * slopes[k])
        out[s] = slope * (t - k) * dx + h


@_jit()
def _moving(x0: float, speed: float, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover
    """The positions ``x0 + speed * times`` (m) and a buffer of as many positions in cells."""
    base = np.empty(times.size)
    for s in range(times.size):
        base[s] = x0 + speed * times[s]
    return base, np.empty(times.size)


@_jit()
def _in_range(base: np.ndarray, oc: float, ex: float, start: float, end: float, dx: float,
              cells: np.ndarray) -> bool:  # pragma: no cover - compiled
    """``cells[s]`` = the position ``base[s] + oc + ex`` in cells from ``start``; whether every position lies in
    ``[start, end]`` (False for NaN too)."""
    inside = True
    for s in range(base.size):
        x = base[s] + oc + ex
        inside &= (x >= start) & (x <= end)
        cells[s] = (x - start) / dx
    return inside


@_jit()
def _first_outside(base: np.ndarray, offsets: np.ndarray, extra: np.ndarray, start: float,
                   end: float) -> int:  # pragma: no cover - compiled
    """The first time ``s`` at which a position ``base[s] + offsets[c] + extra[e]`` lies outside ``[start, end]``."""
    for s in range(base.size):
        for c in range(offsets.size):
            for e in range(extra.size):
                x = base[s] + offsets[c] + extra[e]
                if not (start <= x <= end):
                    return s
    return base.size
