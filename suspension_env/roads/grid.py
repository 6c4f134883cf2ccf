"""Roads given by heights on a uniform grid, linearly interpolated in between.

:class:`GridRoad` is a road from given heights; ``_UniformGridRoad`` is the grid behaviour it shares with
the synthesised roads (:class:`~suspension_env.roads.ISO8608`, the tracks of
:class:`~suspension_env.roads.ISO8608Pair`, the road bank's windows): linear interpolation, the
piecewise-constant cell slope, the grid points as breakpoints and ``ValueError`` off the grid.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from suspension_env.roads._validation import as_positive, as_real
from suspension_env.roads.base import Road
from suspension_env.roads.interpolation import heights_at, heights_moving
from suspension_env.validation import check_finite_array


class _UniformGridRoad(Road):
    """A road linearly interpolated between heights on a uniform grid.

    Shared machinery of :class:`GridRoad` and :class:`~suspension_env.roads.ISO8608`, which are frozen
    dataclasses with the attributes below; they call :meth:`_store_grid` once at
    construction. The slope is the piecewise-constant cell slope (right-hand at grid
    points), the grid points are the breakpoints, and positions outside the grid raise
    ``ValueError``.
    """

    dx: float  # m, grid spacing
    _x_grid: np.ndarray  # m
    _heights: np.ndarray  # m
    _cell_slopes: np.ndarray  # m/m
    #: How the out-of-range error names the road, and what it suggests.
    _what: ClassVar[str] = "grid road"
    _remedy: ClassVar[str] = "give heights that cover the positions"

    def _store_grid(self, start: float, dx: float, heights: np.ndarray) -> None:
        """Set the read-only grid ``start + dx * arange(heights.size)``, the heights and the cell slopes."""
        x_grid = start + dx * np.arange(heights.size)
        cell_slopes = np.diff(heights) / np.diff(x_grid)
        for name, arr in (("_x_grid", x_grid), ("_heights", heights), ("_cell_slopes", cell_slopes)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @staticmethod
    def _store_grids(roads: Sequence[_UniformGridRoad], start: float, dx: float, heights: np.ndarray,
                     points: Sequence[int], cell_slopes: np.ndarray | None = None) -> None:
        """:meth:`_store_grid` of each road ``roads[r]`` from the first ``points[r]`` of ``heights[r]`` (one grid
        ``start + dx * arange``, its prefixes shared, read-only; the cell slopes as one array operation: the
        same values). ``cell_slopes``: the slopes already computed by that formula, ``diff(heights) / diff(x_grid)``
        of each row (shape ``(len(roads), heights.shape[1] - 1)``)."""
        x_grid = start + dx * np.arange(heights.shape[1])
        if cell_slopes is None:
            cell_slopes = np.diff(heights, axis=1) / np.diff(x_grid)
        for arr in (x_grid, heights, cell_slopes):
            arr.setflags(write=False)
        for road, h, slopes, n in zip(roads, heights, cell_slopes, points, strict=True):
            vars(road).update(_x_grid=x_grid[:n], _heights=h[:n], _cell_slopes=slopes[: n - 1])

    @property
    def x_grid(self) -> np.ndarray:
        """Grid positions (m), read-only, spacing ``dx``, from ``start`` to :attr:`x_end`."""
        return self._x_grid

    @property
    def heights(self) -> np.ndarray:
        """Heights at :attr:`x_grid` (m), read-only."""
        return self._heights

    @property
    def x_end(self) -> float:
        """Last covered position (m)."""
        return float(self._x_grid[-1])

    def _check_range(self, x: np.ndarray) -> None:
        if x.size == 0:
            return
        lo = float(x.min())
        hi = float(x.max())
        x0 = float(self._x_grid[0])
        x1 = float(self._x_grid[-1])
        if lo < x0 or hi > x1:
            bad = lo if lo < x0 else hi
            raise ValueError(
                f"position x={bad!r} m is outside the {self._what}, which covers "
                f"[{x0!r}, {x1!r}] m; {self._remedy}"
            )

    def _cell(self, x: np.ndarray) -> np.ndarray:
        """Cell index i with x_grid[i] <= x < x_grid[i + 1] for 1-d ``x`` (last cell at x_end)."""
        # The grid is uniform, so the cell follows from arithmetic (much faster than a
        # binary search for unsorted queries); one correction step fixes rounding.
        last = self._cell_slopes.size - 1
        cell = np.floor((x - self._x_grid[0]) / self.dx).astype(np.intp)
        np.clip(cell, 0, last, out=cell)
        cell += x >= self._x_grid[cell + 1]
        np.clip(cell, 0, last, out=cell)
        cell -= x < self._x_grid[cell]
        np.clip(cell, 0, last, out=cell)
        return cell

    def _height(self, x: np.ndarray) -> np.ndarray:
        self._check_range(x)
        # Linear interpolation on the uniform grid (same result as numpy.interp up to rounding, and much
        # faster for unsorted queries): the compiled formula that the env's reset samples the road with.
        flat = np.ascontiguousarray(x, dtype=np.float64).reshape(-1)
        out = np.empty(flat.size)
        heights_at(self._heights, self._cell_slopes, float(self._x_grid[0]), float(self.dx), flat, out)
        return out.reshape(x.shape)

    def sample_moving(self, x0: float, speed: float, times: np.ndarray, offsets: np.ndarray, extra: np.ndarray,
                      out: np.ndarray) -> bool:
        """Heights (m) at ``x0 + speed * times[s] + offsets[c] + extra[e]`` into ``out[s, c, e]`` (m, m/s, s) by
        the formula of :meth:`height`, without building the positions; False (nothing clipped, ``out`` partly
        written) if a position lies off the grid, which :meth:`height` would refuse."""
        return heights_moving(self._heights, self._cell_slopes, float(self._x_grid[0]), float(self.dx), x0, speed,
                              times, offsets, extra, out) < 0

    def _slope(self, x: np.ndarray) -> np.ndarray:
        self._check_range(x)
        return self._cell_slopes[self._cell(x.reshape(-1))].reshape(x.shape)

    def _breakpoints(self, x_min: float, x_max: float) -> np.ndarray:
        i0 = np.searchsorted(self._x_grid, x_min, side="left")
        i1 = np.searchsorted(self._x_grid, x_max, side="right")
        return self._x_grid[i0:i1]


@dataclass(frozen=True, eq=False, init=False)
class GridRoad(_UniformGridRoad):
    """A road given by its heights on a uniform grid, linearly interpolated in between.

    The grid is ``x_grid = start + dx * arange(len(heights))``; between grid points the
    height is interpolated linearly (as ``numpy.interp``), the slope is the
    piecewise-constant cell slope (right-hand at grid points, the last cell's at
    :attr:`x_end`) and the grid points are the breakpoints. Positions outside
    [start, x_end] raise ``ValueError`` (no extrapolation or clipping). This is how an
    :class:`~suspension_env.roads.ISO8608` road behaves; the tracks of
    :class:`~suspension_env.roads.ISO8608Pair` are grid roads.

    Equality is identity.

    Parameters
    ----------
    heights : array_like
        Heights at the grid points (m), 1-d, at least two, finite. Copied and stored
        read-only (the :attr:`heights` property).
    dx : float
        Grid spacing (m), > 0.
    start : float, default 0.0
        Position of the first grid point (m).
    """

    dx: float  # m
    start: float = 0.0  # m
    _x_grid: np.ndarray = field(init=False, repr=False)
    _heights: np.ndarray = field(init=False, repr=False)
    _cell_slopes: np.ndarray = field(init=False, repr=False)

    def __init__(self, heights: ArrayLike, dx: float, start: float = 0.0) -> None:
        try:
            arr = np.array(heights, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"heights must be real heights in metres, got {heights!r}") from exc
        if arr.ndim != 1 or arr.size < 2:
            raise ValueError(f"heights must be a 1-d array of at least 2 heights (m), got shape {arr.shape}")
        check_finite_array("heights", arr)
        dx_m = as_positive("dx", dx, "m")
        start_m = as_real("start", start)
        object.__setattr__(self, "dx", dx_m)
        object.__setattr__(self, "start", start_m)
        self._store_grid(start_m, dx_m, arr)
