"""The compiled grid interpolation: numpy.interp's values, and the moving-wheel sampling of a reset.

Against ``numpy.interp`` the heights (of order 1e-2 m) agree to 1e-14 m: both round the position in cells."""

import numpy as np
import pytest

from suspension_env.roads import ISO8608, GridRoad
from suspension_env.roads.interpolation import heights_at, heights_moving


def _road() -> GridRoad:
    return GridRoad(np.random.default_rng(1).normal(0.0, 0.01, 400), dx=0.05, start=-1.3)


def test_heights_at_is_numpy_interp():
    road = _road()
    x = np.random.default_rng(2).uniform(road.x_grid[0], road.x_end, 5000)
    x[:3] = road.x_grid[0], road.x_end, road.x_grid[7]  # both ends and a grid point
    out = np.empty(x.size)
    heights_at(road.heights, road._cell_slopes, float(road.x_grid[0]), road.dx, x, out)
    np.testing.assert_allclose(out, np.interp(x, road.x_grid, road.heights), rtol=0, atol=1e-14)


def test_heights_moving_reads_the_road_at_x0_plus_vt_plus_offsets():
    road = ISO8608("D", 200.0, seed=3)
    times = np.arange(3001) * 1e-3  # s
    offsets = np.array([2.7, 0.0])  # m, front and rear wheel
    extra = np.array([0.0, 0.5, 2.0])  # m, preview distances
    out = np.empty((times.size, 2, 3))
    bad = heights_moving(road.heights, road._cell_slopes, 0.0, road.dx, 1.5, 23.0, times, offsets, extra, out)
    assert bad == -1
    x = 1.5 + 23.0 * times[:, None, None] + offsets[None, :, None] + extra[None, None, :]
    np.testing.assert_array_equal(out, road.height(x))  # the same formula: equal to the bit
    np.testing.assert_allclose(out, np.interp(x, road.x_grid, road.heights), rtol=0, atol=1e-14)


def test_heights_moving_names_the_first_time_off_the_grid():
    road = ISO8608("C", 50.0, seed=0)  # grid [0, 50] m
    times = np.arange(101) * 0.1  # s: the wheel at 10 m/s from 1 m reaches 50 m after 4.9 s
    out = np.zeros((times.size, 1, 1))
    bad = heights_moving(road.heights, road._cell_slopes, 0.0, road.dx, 1.0, 10.0, times, np.zeros(1),
                         np.zeros(1), out)
    assert bad == 50  # t = 5.0 s is the first time past the end (x = 51 m); nothing is clipped
    assert np.all(out[bad:] == 0.0)


def test_heights_moving_names_the_first_time_of_any_wheel_off_the_grid():
    """The first time at which any offset's or extra distance's position is off the grid, whichever of them it is;
    on the grid, every offset and distance as the one-position formula gives it."""
    road = ISO8608("C", 50.0, seed=0)  # grid [0, 50] m
    times = np.arange(101) * 0.1
    offsets, extra = np.array([0.0, -2.5]), np.array([0.0, 0.5, 3.0])
    out = np.zeros((times.size, 2, 3))
    # the leading wheel's farthest distance (3 m ahead) leaves the grid first: x = 3.05 + 10 t + 3 > 50 from 4.4 s
    bad = heights_moving(road.heights, road._cell_slopes, 0.0, road.dx, 3.05, 10.0, times, offsets, extra, out)
    assert bad == 44
    x = 3.05 + 10.0 * times[:40, None, None] + offsets[None, :, None] + extra[None, None, :]
    bad = heights_moving(road.heights, road._cell_slopes, 0.0, road.dx, 3.05, 10.0, times[:40], offsets, extra,
                         out[:40])
    assert bad == -1
    np.testing.assert_array_equal(out[:40], road.height(x))


@pytest.mark.parametrize("x", [np.nan, -np.inf])
def test_a_non_finite_position_is_off_the_grid(x):
    road = _road()
    out = np.zeros((1, 1, 1))
    assert heights_moving(road.heights, road._cell_slopes, -1.3, road.dx, x, 1.0, np.zeros(1), np.zeros(1),
                          np.zeros(1), out) == 0
