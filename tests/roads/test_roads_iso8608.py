"""ISO 8608 random roads: class table, spectrum, variance, reproducibility, validation."""

import math
import time

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.signal import welch

from suspension_env.roads import (
    ISO8608,
    ROAD_CLASSES,
    HalfSineBump,
    class_bounds,
    gd_n0_for_class,
    iso8608_profiles,
    iso8608_psd,
    iso8608_roads,
    iso8608_variance,
)

N0 = 0.1  # cycles/m, ISO 8608 reference spatial frequency
N_MIN, N_MAX = 0.011, 2.83  # cycles/m


def hand_variance_w2(gd_n0, n_min=N_MIN, n_max=N_MAX):
    """Integral of Gd(n0) (n/n0)^-2 over [n_min, n_max], by hand."""
    return gd_n0 * N0**2 * (1.0 / n_min - 1.0 / n_max)


# --------------------------------------------------------------------------- class table
def test_class_geometric_means_from_the_standard():
    expected = {
        "A": 16e-6,
        "B": 64e-6,
        "C": 256e-6,
        "D": 1024e-6,
        "E": 4096e-6,
        "F": 16384e-6,
        "G": 65536e-6,
        "H": 262144e-6,
    }
    assert tuple(ROAD_CLASSES) == tuple(expected)
    for cls, value in expected.items():
        assert gd_n0_for_class(cls) == pytest.approx(value, rel=1e-15)


def test_class_bounds():
    assert class_bounds("C") == pytest.approx((128e-6, 512e-6))
    assert class_bounds("A") == (0.0, pytest.approx(32e-6))  # no lower limit for A
    assert class_bounds("H") == pytest.approx((131072e-6, 524288e-6))
    for lower_cls, upper_cls in zip(ROAD_CLASSES[:-1], ROAD_CLASSES[1:], strict=True):
        assert class_bounds(lower_cls)[1] == pytest.approx(class_bounds(upper_cls)[0])
    for cls in ROAD_CLASSES[1:]:
        lo, hi = class_bounds(cls)
        assert math.sqrt(lo * hi) == pytest.approx(gd_n0_for_class(cls))


def test_lower_case_class_accepted():
    assert gd_n0_for_class("c") == gd_n0_for_class("C")
    assert class_bounds("d") == class_bounds("D")
    road = ISO8608("b", 20.0, seed=1)
    assert road.road_class == "B"


@pytest.mark.parametrize("bad", ["I", "", "CC", "Z", 3, None])
def test_unknown_class_lists_allowed(bad):
    with pytest.raises(ValueError, match="road_class.*A, B, C, D, E, F, G, H"):
        gd_n0_for_class(bad)
    with pytest.raises(ValueError, match="road_class"):
        ISO8608(bad, 20.0, seed=1)


def test_psd_formula():
    gd = 256e-6
    assert float(iso8608_psd(0.1, gd)) == pytest.approx(gd)
    assert float(iso8608_psd(0.2, gd)) == pytest.approx(gd / 4.0)  # octave up, w = 2
    assert float(iso8608_psd(0.05, gd)) == pytest.approx(gd * 4.0)
    assert float(iso8608_psd(0.2, gd, waviness=3.0)) == pytest.approx(gd / 8.0)
    with pytest.raises(ValueError, match="n"):
        iso8608_psd([0.1, 0.0], gd)


@pytest.mark.parametrize("w", [1.0, 1.5, 2.0, 2.5, 3.0])
def test_variance_formula_against_quadrature(w):
    gd = 1024e-6
    expected, _ = quad(lambda n: gd * (n / N0) ** (-w), N_MIN, N_MAX, limit=200)
    assert iso8608_variance(gd, w, N_MIN, N_MAX) == pytest.approx(expected, rel=1e-9)


def test_variance_closed_form_w2():
    # 256e-6 * 0.01 * (1/0.011 - 1/2.83) = 2.3182e-4 m^2  (std ~ 15.2 mm for class C)
    assert iso8608_variance(256e-6) == pytest.approx(2.3182e-4, rel=1e-4)


# --------------------------------------------------------------------------- statistics
def test_default_class_is_c():
    road = ISO8608(length=50.0, seed=0)
    assert road.road_class == "C"
    assert road.gd_n0 is None
    assert road.effective_gd_n0 == 256e-6


@pytest.mark.parametrize("road_class", ["C", "E"])
def test_variance_of_long_road_matches_psd_integral(road_class):
    gd = 256e-6 if road_class == "C" else 4096e-6
    expected = hand_variance_w2(gd)
    variances = [ISO8608(road_class, 2000.0, seed=s, fade_in=0.0).heights.var() for s in range(8)]
    for v in variances:
        assert v == pytest.approx(expected, rel=0.10)
    assert np.mean(variances) == pytest.approx(expected, rel=0.05)


def test_variance_with_explicit_band_and_gd():
    gd, n_min, n_max = 5e-4, 0.05, 1.0
    road = ISO8608("A", 1500.0, seed=3, gd_n0=gd, n_min=n_min, n_max=n_max, fade_in=0.0)
    assert road.effective_gd_n0 == gd
    assert road.heights.var() == pytest.approx(hand_variance_w2(gd, n_min, n_max), rel=0.05)


def test_welch_psd_follows_iso_slope():
    gd, dx = 256e-6, 0.05
    road = ISO8608("C", 4000.0, seed=11, dx=dx, fade_in=0.0)
    freq, psd = welch(road.heights, fs=1.0 / dx, nperseg=4096, return_onesided=True)  # m^3
    bands = [(0.05, 0.1), (0.1, 0.2), (0.2, 0.4), (0.4, 0.8), (0.8, 1.6), (1.4, 2.8)]
    for lo, hi in bands:
        sel = (freq >= lo) & (freq < hi)
        ratio = np.exp(np.mean(np.log(psd[sel] / (gd * (freq[sel] / N0) ** -2))))
        assert ratio == pytest.approx(1.0, abs=0.2), (lo, hi, ratio)
    # no content well above n_max
    above = (freq > 4.0) & (freq < 9.0)
    assert np.all(psd[above] < 1e-3 * gd * (4.0 / N0) ** -2)


def test_gd_n0_scales_amplitude_for_the_same_phases():
    # C is 16 x A in Gd(n0): with identical phases the heights are 4 x larger.
    a = ISO8608("A", 100.0, seed=5)
    c = ISO8608("C", 100.0, seed=5)
    np.testing.assert_allclose(c.heights, 4.0 * a.heights, rtol=1e-12, atol=1e-18)
    d = ISO8608("A", 100.0, seed=5, gd_n0=1024e-6)
    np.testing.assert_allclose(d.heights, 8.0 * a.heights, rtol=1e-12, atol=1e-18)


# --------------------------------------------------------------------------- randomness
def test_same_seed_identical_different_seed_different():
    a = ISO8608("C", 200.0, seed=42)
    b = ISO8608("C", 200.0, seed=42)
    c = ISO8608("C", 200.0, seed=43)
    np.testing.assert_array_equal(a.heights, b.heights)
    assert not np.allclose(a.heights, c.heights)


def test_rng_wins_over_seed_and_is_advanced():
    by_seed = ISO8608("C", 100.0, seed=7)
    by_rng = ISO8608("C", 100.0, rng=np.random.default_rng(7))
    both = ISO8608("C", 100.0, seed=1, rng=np.random.default_rng(7))
    np.testing.assert_array_equal(by_seed.heights, by_rng.heights)
    np.testing.assert_array_equal(by_seed.heights, both.heights)
    gen = np.random.default_rng(0)
    first = ISO8608("C", 100.0, rng=gen)
    second = ISO8608("C", 100.0, rng=gen)
    assert not np.allclose(first.heights, second.heights)


def test_global_numpy_rng_untouched():
    # The legacy global state is used on purpose: the roads must not touch it.
    np.random.seed(123)  # noqa: NPY002
    state = np.random.get_state()  # noqa: NPY002
    ISO8608("C", 100.0)
    ISO8608("C", 100.0, seed=1)
    iso8608_profiles(np.random.default_rng(1), 3, 50.0)
    after = np.random.get_state()  # noqa: NPY002
    assert state[0] == after[0]
    np.testing.assert_array_equal(state[1], after[1])
    assert state[2:] == after[2:]


def test_unseeded_roads_differ():
    assert not np.allclose(ISO8608("C", 100.0).heights, ISO8608("C", 100.0).heights)


# --------------------------------------------------------------------------- grid & interpolation
def test_grid():
    road = ISO8608("C", 1000.0, seed=0, start=-5.0)
    assert road.x_grid.size == 20001  # 1000 m / 0.05 m + 1
    assert road.x_grid[0] == -5.0
    assert road.x_end == pytest.approx(995.0)
    np.testing.assert_allclose(np.diff(road.x_grid), 0.05, rtol=1e-9)
    assert road.heights.shape == road.x_grid.shape
    # length not a multiple of dx: the grid covers at least the requested length
    odd = ISO8608("C", 1.01, seed=0, fade_in=0.0)
    assert odd.x_grid.size == 22
    assert odd.x_end == pytest.approx(1.05)
    odd.height(1.01)


def test_grid_arrays_read_only():
    road = ISO8608("C", 10.0, seed=0)
    with pytest.raises(ValueError):
        road.heights[0] = 1.0
    with pytest.raises(ValueError):
        road.x_grid[0] = 1.0


def test_linear_interpolation():
    road = ISO8608("D", 30.0, seed=2, dx=0.1, fade_in=0.0)
    xg, hg = road.x_grid, road.heights
    np.testing.assert_allclose(road.height(xg), hg, atol=1e-15)
    mid = 0.5 * (xg[:-1] + xg[1:])
    np.testing.assert_allclose(road.height(mid), 0.5 * (hg[:-1] + hg[1:]), atol=1e-15)
    quarter = xg[:-1] + 0.025
    np.testing.assert_allclose(road.height(quarter), 0.75 * hg[:-1] + 0.25 * hg[1:], atol=1e-15)
    x = np.random.default_rng(0).uniform(xg[0], xg[-1], (50, 20))
    np.testing.assert_allclose(road.height(x), np.interp(x, xg, hg), atol=1e-15)


def test_slope_is_cell_slope_right_hand():
    road = ISO8608("D", 30.0, seed=2, dx=0.1, fade_in=0.0)
    xg, hg = road.x_grid, road.heights
    cell = (hg[1:] - hg[:-1]) / 0.1
    np.testing.assert_allclose(road.slope(xg[:-1] + 0.03), cell, rtol=1e-9)
    np.testing.assert_allclose(road.slope(xg[:-1]), cell, rtol=1e-9)  # right-hand at nodes
    assert float(road.slope(xg[-1])) == pytest.approx(cell[-1])  # last node: last cell


def test_breakpoints_are_grid_points():
    road = ISO8608("C", 10.0, seed=0, dx=0.05)
    bp = road.breakpoints(1.0, 2.0)
    np.testing.assert_allclose(bp, 1.0 + 0.05 * np.arange(21), atol=1e-12)
    assert road.breakpoints(1.01, 1.04).size == 0
    combined = road + HalfSineBump(0.05, 0.5, start=1.02)
    assert np.any(np.isclose(combined.breakpoints(1.0, 2.0), 1.02, rtol=0, atol=1e-15))


def test_fade_in():
    raw = ISO8608("E", 100.0, seed=9, fade_in=0.0)
    faded = ISO8608("E", 100.0, seed=9, fade_in=10.0)
    assert faded.heights[0] == 0.0
    assert float(faded.height(0.0)) == 0.0
    x = faded.x_grid
    # half way through the raised-cosine taper the factor is (1 - cos(pi/2)) / 2 = 1/2
    i_half = int(round(5.0 / 0.05))
    assert faded.heights[i_half] == pytest.approx(0.5 * raw.heights[i_half], rel=1e-9)
    after = x >= 10.0 - 1e-9
    np.testing.assert_array_equal(faded.heights[after], raw.heights[after])
    # near the start the profile is much smaller than the road's rms
    assert np.max(np.abs(faded.heights[x < 0.5])) < 0.05 * math.sqrt(faded.variance)


def test_outside_range_raises_with_position_and_range():
    road = ISO8608("C", 100.0, seed=0, start=10.0)
    with pytest.raises(ValueError, match=r"x=9\.5.*\[10\.0, 110\.0"):
        road.height(9.5)
    with pytest.raises(ValueError, match=r"x=200\.0"):
        road.height([20.0, 200.0])
    with pytest.raises(ValueError, match="outside"):
        road.slope(110.5)
    with pytest.raises(ValueError, match="outside"):
        (road + HalfSineBump(0.1, 1.0)).height(0.0)
    road.height([10.0, 110.0])  # both ends included


def test_height_of_a_million_positions_is_fast():
    road = ISO8608("C", 1000.0, seed=0)
    x = np.random.default_rng(0).uniform(0.0, 1000.0, 1_000_000)
    road.height(x[:10])
    t0 = time.perf_counter()
    road.height(x)
    road.slope(x)
    assert time.perf_counter() - t0 < 1.0  # a Python loop would take seconds


# --------------------------------------------------------------------------- batch function
def test_batch_shapes_and_per_road_gd():
    rng = np.random.default_rng(4)
    gd = np.array([64e-6, 256e-6, 1024e-6, 4096e-6])
    profiles = iso8608_profiles(rng, 4, 2000.0, 0.05, gd, 2.0, N_MIN, N_MAX, fade_in=0.0)
    assert profiles.shape == (4, 40001)
    assert profiles.dtype == np.float64
    for row, g in zip(profiles, gd, strict=True):
        assert row.var() == pytest.approx(hand_variance_w2(g), rel=0.10)
    scalar = iso8608_profiles(np.random.default_rng(4), 3, 20.0, gd_n0=256e-6)
    assert scalar.shape == (3, 401)
    assert not np.allclose(scalar[0], scalar[1])
    assert np.all(scalar[:, 0] == 0.0)  # default fade-in


def test_iso8608_uses_the_batch_function():
    road = ISO8608("F", 50.0, seed=8, dx=0.1, n_min=0.02, n_max=4.0, waviness=2.5, fade_in=3.0)
    batch = iso8608_profiles(np.random.default_rng(8), 1, 50.0, 0.1, 16384e-6, 2.5, 0.02, 4.0, fade_in=3.0)
    np.testing.assert_array_equal(road.heights, batch[0])


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"n_roads": 0}, "n_roads"),
        ({"n_roads": 2.0}, "n_roads"),
        ({"length": 0.0}, "length"),
        ({"dx": -0.05}, "dx"),
        ({"gd_n0": np.array([1e-4, 2e-4, 3e-4])}, "gd_n0"),
        ({"gd_n0": np.array([1e-4, -2e-4])}, "gd_n0"),
        ({"waviness": 0.0}, "waviness"),
        ({"n_min": 0.0}, "n_min"),
        ({"n_min": 3.0, "n_max": 2.0}, "n_max"),
        ({"fade_in": -1.0}, "fade_in"),
    ],
)
def test_batch_validation(kwargs, name):
    args = {"n_roads": 2, "length": 100.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        iso8608_profiles(np.random.default_rng(0), **args)


def test_batch_requires_generator():
    with pytest.raises(ValueError, match="rng"):
        iso8608_profiles(1, 2, 100.0)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- validation
@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"length": 0.0}, "length"),
        ({"length": -10.0}, "length"),
        ({"length": np.nan}, "length"),
        ({"dx": -0.05}, "dx"),
        ({"dx": 0.0}, "dx"),
        ({"dx": np.nan}, "dx"),
        ({"dx": 200.0}, "dx"),
        ({"dx": 0.5}, "n_max"),  # Nyquist 1 cycle/m < 2.83
        ({"gd_n0": np.nan}, "gd_n0"),
        ({"gd_n0": -1e-4}, "gd_n0"),
        ({"waviness": 0.0}, "waviness"),
        ({"waviness": np.inf}, "waviness"),
        ({"n_min": -0.01}, "n_min"),
        ({"n_min": 0.5, "n_max": 0.4}, "n_max"),
        ({"n_max": np.nan}, "n_max"),
        ({"start": np.nan}, "start"),
        ({"fade_in": -1.0}, "fade_in"),
        ({"fade_in": 200.0}, "fade_in"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"rng": 42}, "rng"),
    ],
)
def test_validation(kwargs, name):
    args = {"road_class": "C", "length": 100.0, "seed": 0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        ISO8608(**args)


def test_batch_with_one_generator_per_road_is_each_road_alone():
    rngs = [np.random.default_rng(s) for s in (5, 6, 7)]
    batch = iso8608_profiles(rngs, 3, 80.0, gd_n0=np.array([1e-4, 2e-4, 4e-4]))
    for s, gd, row in zip((5, 6, 7), (1e-4, 2e-4, 4e-4), batch, strict=True):
        np.testing.assert_array_equal(row, iso8608_profiles(np.random.default_rng(s), 1, 80.0, gd_n0=gd)[0])
    with pytest.raises(ValueError, match="n_roads = 3"):
        iso8608_profiles(rngs[:2], 3, 80.0)


def test_roads_made_together_are_the_roads_made_alone():
    """iso8608_roads: 70 roads (two chunks of the FFT batch), of several classes and lengths, two of them longer
    than 16 periods of the longest wavelength (1455 m: another FFT length), each the same to the bit as
    ISO8608(...) with the same generator makes it, and each generator advanced as far."""
    n = 70
    classes = [ROAD_CLASSES[j % 5] for j in range(n)]
    lengths = [30.0 + 17.5 * j for j in range(n)]
    lengths[4], lengths[41] = 1600.0, 2100.0
    rngs = [np.random.default_rng(100 + j) for j in range(n)]
    roads = iso8608_roads(classes, lengths, rngs, start=-2.0)
    for j, road in enumerate(roads):
        alone_rng = np.random.default_rng(100 + j)
        alone = ISO8608(classes[j], lengths[j], rng=alone_rng, start=-2.0)
        np.testing.assert_array_equal(road.heights, alone.heights)
        np.testing.assert_array_equal(road.x_grid, alone.x_grid)
        assert (road.road_class, road.length, road.start) == (alone.road_class, alone.length, alone.start)
        assert rngs[j].random() == alone_rng.random()
    assert float(roads[0].height(10.0)) == float(ISO8608("A", 30.0, seed=100, start=-2.0).height(10.0))
    explicit = iso8608_roads(["C"], [50.0], [np.random.default_rng(1)], gd_n0=1e-3)[0]
    np.testing.assert_array_equal(explicit.heights, ISO8608("C", 50.0, seed=1, gd_n0=1e-3).heights)


@pytest.mark.parametrize(
    ("args", "error", "message"),
    [
        ((["C", "D"], [50.0], [np.random.default_rng(0)] * 2), ValueError, "one entry per road"),
        ((["C"], [50.0], [0]), TypeError, "rngs"),
        (("CD", [50.0, 60.0], [np.random.default_rng(0)] * 2), TypeError, "road_classes"),
        ((["Q"], [50.0], [np.random.default_rng(0)]), ValueError, "road_class"),
        ((["C"], [-5.0], [np.random.default_rng(0)]), ValueError, "length"),
        # a road shorter than its fade-in is refused as ISO8608 refuses it, even beside a long one
        ((["C", "C"], [5.0, 500.0], [np.random.default_rng(0)] * 2), ValueError, "fade_in"),
    ],
)
def test_roads_made_together_refuse_bad_input_by_name(args, error, message):
    with pytest.raises(error, match=message):
        iso8608_roads(*args)
    with pytest.raises(ValueError, match="fade_in"):
        ISO8608("C", 5.0, seed=0)


def test_roads_made_together_fit_the_memory_one_road_fits(monkeypatch):
    """With a memory limit that holds two 20 km roads' synthesis but not four, four of them are still made
    (in smaller batches), each the road made alone; one road beyond the limit is refused by name."""
    from suspension_env import validation

    per_road = 8 * 5 * (20_000.0 / 0.05 + 1)  # B: float64 x synthesis values x grid points
    monkeypatch.setattr(validation, "MAX_BYTES", 2.5 * per_road)
    rngs = [np.random.default_rng(s) for s in range(4)]
    roads = iso8608_roads(["C"] * 4, [20_000.0] * 4, rngs)
    np.testing.assert_array_equal(roads[3].heights, ISO8608("C", 20_000.0, seed=3).heights)
    with pytest.raises(ValueError, match="length / dx"):
        iso8608_roads(["C"], [60_000.0], [np.random.default_rng(0)])
