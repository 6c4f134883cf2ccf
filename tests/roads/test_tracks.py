"""Two-track roads: RoadPair, the isotropic coherence model and the correlated ISO 8608 synthesis.

Every reference value comes from outside the code under test: the ISO 8608 class PSD
Gd(n0) (n / n0)^-w typed in from the standard, the isotropic coherence from
scipy.special.k1 or from quadrature of the 2-D spectrum, elementary closed forms derived
by hand, and spectra measured with scipy.signal.welch / coherence.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.signal import coherence, get_window, welch
from scipy.special import k1

from suspension_env.roads import (
    ISO8608,
    TRACKS,
    Flat,
    GridRoad,
    HalfSineBump,
    ISO8608Pair,
    Pothole,
    Road,
    RoadPair,
    Step,
    iso8608_pairs,
    iso8608_profiles,
    iso8608_track_pair,
    isotropic_coherence,
    isotropic_rho,
    track_height,
    track_road,
    track_slope,
)

N0 = 0.1  # cycles/m, ISO 8608 reference spatial frequency
GD_C = 256e-6  # m^3, ISO 8608 class C geometric mean
B = 1.5  # m, track width of a passenger car
DX = 0.05  # m


def iso_psd(n, gd=GD_C, w=2.0):
    """ISO 8608 one-sided displacement PSD (m^3), typed from the standard."""
    return gd * (n / N0) ** (-w)


def coherence_w2(n, width=B):
    """gamma^2 of the isotropic model for w = 2: (x K1(x))^2, x = 2 pi n B (scipy.special.k1)."""
    x = 2.0 * np.pi * np.asarray(n, dtype=float) * width
    return (x * k1(x)) ** 2


def coherence_by_quadrature(n, w, width=B):
    """gamma^2 from the 2-D isotropic spectrum S ∝ (n^2 + m^2)^-(w+1)/2, integrated over m by quad."""
    spectrum = lambda m: (n * n + m * m) ** (-(w + 1.0) / 2.0)  # noqa: E731
    wvar = 2.0 * np.pi * width  # rad/(cycles/m)
    # [0, 1] (the peak of width n) and the oscillatory tail [1, inf) separately
    cross = quad(spectrum, 0.0, 1.0, weight="cos", wvar=wvar, limit=200)[0]
    cross += quad(spectrum, 1.0, np.inf, weight="cos", wvar=wvar)[0]
    auto = quad(spectrum, 0.0, 1.0, limit=200)[0] + quad(spectrum, 1.0, np.inf)[0]
    return (cross / auto) ** 2


# --------------------------------------------------------------------------- RoadPair
def test_pair_reads_each_track_and_center_is_left():
    left = HalfSineBump(0.05, 1.0, start=2.0)
    right = Pothole(0.03, 0.5, start=2.2)
    pair = RoadPair(left, right)
    x = np.linspace(0.0, 4.0, 400).reshape(4, -1)
    np.testing.assert_array_equal(pair.height_on("left", x), left.height(x))
    np.testing.assert_array_equal(pair.height_on("right", x), right.height(x))
    np.testing.assert_array_equal(pair.height_on("center", x), left.height(x))
    np.testing.assert_array_equal(pair.slope_on("right", x), right.slope(x))
    np.testing.assert_array_equal(pair.slope_on("center", x), left.slope(x))
    assert pair.track("right") is right
    assert pair.height_on("left", 2.5).shape == ()


def test_identical_pair():
    road = Step(0.1, start=1.0, ramp_length=0.5)
    pair = RoadPair.identical(road)
    assert pair.left is road and pair.right is road
    x = np.linspace(0.0, 3.0, 31)
    for track in TRACKS:
        np.testing.assert_array_equal(pair.height_on(track, x), road.height(x))


def test_breakpoints_are_the_union_of_both_tracks():
    pair = RoadPair(HalfSineBump(0.05, 1.0, start=2.0), Step(0.02, start=2.5, ramp_length=0.5))
    np.testing.assert_allclose(pair.breakpoints(0.0, 10.0), [2.0, 2.5, 3.0])
    np.testing.assert_allclose(pair.breakpoints(2.6, 10.0), [3.0])  # both tracks end at 3 m: once
    assert pair.breakpoints(4.0, 5.0).size == 0


def test_track_helpers_treat_a_plain_road_as_every_track():
    road = HalfSineBump(0.05, 1.0, start=0.0)
    pair = RoadPair(road, Flat())
    x = np.array([0.25, 0.5])
    for track in TRACKS:
        np.testing.assert_array_equal(track_height(road, track, x), road.height(x))
        np.testing.assert_array_equal(track_slope(road, track, x), road.slope(x))
        assert track_road(road, track) is road
    np.testing.assert_array_equal(track_height(pair, "right", x), [0.0, 0.0])
    np.testing.assert_array_equal(track_height(pair, "center", x), road.height(x))


def test_pairs_add_track_by_track_and_roads_add_to_both():
    a, b, c = HalfSineBump(0.05, 1.0, 1.0), Pothole(0.02, 0.5, 1.5), Step(0.01, 0.5)
    x = np.linspace(0.0, 3.0, 61)
    pair = RoadPair(a, b) + c
    np.testing.assert_allclose(pair.height_on("left", x), a.height(x) + c.height(x))
    np.testing.assert_allclose(pair.height_on("right", x), b.height(x) + c.height(x))
    flipped = c + RoadPair(a, b)
    np.testing.assert_allclose(flipped.height_on("right", x), b.height(x) + c.height(x))
    total = sum([RoadPair(a, b), RoadPair(b, a)])
    np.testing.assert_allclose(total.height_on("left", x), a.height(x) + b.height(x))
    np.testing.assert_allclose(total.height_on("right", x), a.height(x) + b.height(x))


def test_pair_and_track_validation():
    road = Flat()
    with pytest.raises(TypeError, match="left"):
        RoadPair("flat", road)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="right"):
        RoadPair(road, None)  # type: ignore[arg-type]
    pair = RoadPair(road, road)
    for bad in ("middle", "Left", ""):
        with pytest.raises(ValueError, match=r"track.*'left', 'right', 'center'"):
            pair.height_on(bad, 0.0)
        with pytest.raises(ValueError, match="track"):
            track_height(road, bad, 0.0)
    with pytest.raises(TypeError, match="track"):
        pair.slope_on(0, 0.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="road"):
        track_height("flat", "left", 0.0)  # type: ignore[arg-type]
    assert not isinstance(pair, Road)


# --------------------------------------------------------------------------- coherence model
def test_coherence_w2_matches_bessel_k1():
    n = np.array([0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0])
    np.testing.assert_allclose(isotropic_coherence(n, B), coherence_w2(n), rtol=1e-10, atol=1e-300)
    np.testing.assert_allclose(isotropic_coherence(n, 1.8, 2.0), coherence_w2(n, 1.8), rtol=1e-10, atol=1e-300)


@pytest.mark.parametrize("w", [1.0, 1.5, 2.0, 2.5, 3.0])
def test_coherence_matches_quadrature_of_the_2d_isotropic_spectrum(w):
    for n in (0.01, 0.03, 0.1, 0.3):
        expected = coherence_by_quadrature(n, w)
        assert float(isotropic_coherence(n, B, w)) == pytest.approx(expected, rel=1e-6, abs=1e-12), n


def test_rho_closed_forms_for_half_integer_order():
    # nu = 1/2 and 3/2: K_nu is elementary, so rho is e^-x (w = 1) and (1 + x) e^-x (w = 3).
    n = np.array([0.01, 0.1, 0.4, 1.0])
    x = 2.0 * np.pi * n * B
    np.testing.assert_allclose(isotropic_rho(n, B, 1.0), np.exp(-x), rtol=1e-12)
    np.testing.assert_allclose(isotropic_rho(n, B, 3.0), (1.0 + x) * np.exp(-x), rtol=1e-12)


@pytest.mark.parametrize("w", [0.5, 1.0, 2.0, 3.0, 6.0])
def test_rho_tends_to_one_at_zero_frequency_without_nan(w):
    n = np.array([0.0, 1e-320, 1e-300, 1e-100, 1e-12])
    rho = isotropic_rho(n, B, w)
    assert np.all(np.isfinite(rho))
    assert rho[0] == 1.0
    np.testing.assert_allclose(rho, 1.0, rtol=0, atol=1e-5)
    assert float(isotropic_coherence(0.0, B, w)) == 1.0


def test_coherence_decreases_to_zero():
    n = np.linspace(0.0, 20.0, 2001)
    for w in (1.0, 2.0, 3.0):
        g = isotropic_coherence(n, B, w)
        assert np.all(np.isfinite(g))
        assert np.all(np.diff(g) <= 0.0)
        assert 0.0 <= g[-1] < 1e-100
    assert isotropic_coherence(n.reshape(3, -1)[:, :5], B).shape == (3, 5)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"n": -0.1}, "n"),
        ({"n": [0.1, np.nan]}, "n"),
        ({"track_width": 0.0}, "track_width"),
        ({"track_width": -1.5}, "track_width"),
        ({"waviness": 0.0}, "waviness"),
    ],
)
def test_coherence_validation(kwargs, name):
    args = {"n": 0.1, "track_width": B, "waviness": 2.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        isotropic_coherence(**args)


# --------------------------------------------------------------------------- synthesis statistics
LONG = 5000.0  # m, long roads for the PSD test
SEEDS = range(6)
NPERSEG = 4096  # Welch segment: 204.8 m, 0.0049 cycles/m resolution


def welch_dof_per_segment(nperseg):
    """Equivalent number of independent averages per segment of Welch's method, 50 % overlap.

    Welch (1967): the variance of the averaged estimate is (1 + 2 c^2) / K times that of one
    segment, c the correlation of the windowed overlapping halves (1/6 for Hann).
    """
    w = get_window("hann", nperseg)
    c = np.sum(w[: nperseg // 2] * w[nperseg // 2 :]) / np.sum(w * w)
    return 1.0 / (1.0 + 2.0 * c * c)


@pytest.fixture(scope="module")
def long_pairs():
    return [iso8608_track_pair(np.random.default_rng(s), LONG, B, dx=DX, gd_n0=GD_C, fade_in=0.0) for s in SEEDS]


def test_each_track_has_the_iso_class_psd(long_pairs):
    # Welch's estimate of a Gaussian process at one frequency has relative standard deviation
    # 1 / sqrt(K_eff), K_eff = K / (1 + 2 c^2) segments. The band mean over M bins (adjacent
    # Hann bins are correlated: count M / 2 independent ones) and S seeds has
    # sigma = 1 / sqrt(K_eff S M / 2). The synthesis has exact harmonic amplitudes, so its
    # scatter is smaller than this Gaussian bound. Tolerance: 4 sigma plus 1.5 % for the window's
    # smoothing of the steep n^-2 slope (its curvature bias at 0.05 cycles/m is about 1 %).
    n_points = long_pairs[0][0].size
    k_eff = ((n_points - NPERSEG) // (NPERSEG // 2) + 1) * welch_dof_per_segment(NPERSEG)
    bands = [(0.05, 0.1), (0.1, 0.2), (0.2, 0.4), (0.4, 0.8), (0.8, 1.6), (1.6, 2.6)]
    for side in (0, 1):
        ratios = {band: [] for band in bands}
        for pair in long_pairs:
            freq, psd = welch(pair[side], fs=1.0 / DX, nperseg=NPERSEG)  # m^3
            for lo, hi in bands:
                sel = (freq >= lo) & (freq < hi)
                ratios[(lo, hi)].append(np.mean(psd[sel] / iso_psd(freq[sel])))
        for lo, hi in bands:
            m = np.count_nonzero((freq >= lo) & (freq < hi))
            sigma = 1.0 / math.sqrt(k_eff * len(SEEDS) * m / 2.0)
            assert np.mean(ratios[(lo, hi)]) == pytest.approx(1.0, abs=4.0 * sigma + 0.015), (side, lo, hi)
        above = (freq > 4.0) & (freq < 9.0)  # nothing synthesised above n_max = 2.83
        assert np.all(psd[above] < 1e-3 * iso_psd(4.0))


def test_each_track_has_the_single_track_variance(long_pairs):
    # Every harmonic keeps the class amplitude on both tracks, so each track's variance is the
    # PSD integral, by hand: Gd(n0) n0^2 (1/n_min - 1/n_max), as for a single-track road.
    expected = GD_C * N0**2 * (1.0 / 0.011 - 1.0 / 2.83)
    for left, right in long_pairs:
        assert left.var() == pytest.approx(expected, rel=0.10)
        assert right.var() == pytest.approx(expected, rel=0.10)


def measured_coherence(waviness, coherence_model="isotropic", seeds=range(3), length=40000.0, nperseg=8192):
    estimates = []
    for s in seeds:
        left, right = iso8608_track_pair(
            np.random.default_rng(100 + s), length, B, dx=DX, gd_n0=GD_C, waviness=waviness, fade_in=0.0,
            coherence=coherence_model,
        )
        freq, c = coherence(left, right, fs=1.0 / DX, nperseg=nperseg)
        estimates.append(c)
    n_segments = (left.size - nperseg) // (nperseg // 2) + 1
    n_d = n_segments * welch_dof_per_segment(nperseg)
    return freq, np.array(estimates), n_d


@pytest.mark.parametrize("w", [2.0, 3.0])
def test_measured_coherence_matches_the_isotropic_model(w):
    # The magnitude-squared coherence estimate from n_d independent averages has
    # (Carter, Knapp & Nuttall 1973) bias (1 - g2)^2 / n_d and standard deviation
    # sqrt(2 g2 / n_d) (1 - g2), about 1 / n_d as g2 -> 0; both are used below (the sd
    # summed with 1 / n_d), averaged over the M bins of +-10 % around n (M / 2 independent)
    # and over the seeds. Tolerance: 4 standard deviations of that mean.
    freq, estimates, n_d = measured_coherence(w)
    for n in (0.02, 0.03, 0.05, 0.1, 0.2, 0.5):
        sel = (freq >= 0.9 * n) & (freq <= 1.1 * n)
        if w == 2.0:
            g2 = coherence_w2(freq[sel])
        else:
            g2 = np.array([coherence_by_quadrature(f, w) for f in freq[sel]])
        expected = np.mean(g2 + (1.0 - g2) ** 2 / n_d)
        sd_bin = np.sqrt(2.0 * g2 / n_d) * (1.0 - g2) + 1.0 / n_d
        sigma = np.mean(sd_bin) / math.sqrt(estimates.shape[0] * np.count_nonzero(sel) / 2.0)
        assert estimates[:, sel].mean() == pytest.approx(expected, abs=4.0 * sigma), (n, g2.mean())


def test_independent_tracks_have_only_the_estimator_bias():
    # Unrelated tracks: the estimate is pure bias, about 1 / n_d (= 0.005 here) at every frequency.
    freq, estimates, n_d = measured_coherence(2.0, "independent", seeds=range(2))
    sel = (freq >= 0.02) & (freq <= 2.5)
    assert estimates[:, sel].mean() == pytest.approx(1.0 / n_d, rel=0.25)
    low = (freq >= 0.02) & (freq <= 0.05)  # where the isotropic model is > 0.7
    assert estimates[:, low].mean() < 0.05


def test_identical_tracks_are_equal_and_left_is_the_single_track_profile():
    args = {"dx": 0.1, "gd_n0": 1e-3, "waviness": 2.5, "n_min": 0.02, "n_max": 4.0, "fade_in": 3.0}
    left, right = iso8608_track_pair(np.random.default_rng(8), 200.0, B, coherence="identical", **args)
    np.testing.assert_array_equal(left, right)
    single = iso8608_profiles(np.random.default_rng(8), 1, 200.0, **args)[0]
    for model in ("isotropic", "identical", "independent"):
        left, right = iso8608_track_pair(np.random.default_rng(8), 200.0, B, coherence=model, **args)
        np.testing.assert_array_equal(left, single)
        assert left.shape == right.shape == (2001,)
        assert left[0] == right[0] == 0.0  # both tracks faded in
    # isotropic: correlated but not equal
    assert not np.allclose(left, right)


def test_synthesis_is_reproducible_and_advances_the_generator():
    a = iso8608_track_pair(np.random.default_rng(1), 100.0, B)
    b = iso8608_track_pair(np.random.default_rng(1), 100.0, B)
    np.testing.assert_array_equal(a[1], b[1])
    gen = np.random.default_rng(1)
    first = iso8608_track_pair(gen, 100.0, B)
    second = iso8608_track_pair(gen, 100.0, B)
    assert not np.allclose(first[0], second[0])


@pytest.mark.parametrize(
    ("kwargs", "name", "error"),
    [
        ({"track_width": 0.0}, "track_width", ValueError),
        ({"track_width": -1.0}, "track_width", ValueError),
        ({"track_width": np.nan}, "track_width", ValueError),
        ({"coherence": "partial"}, r"coherence.*isotropic", ValueError),
        ({"coherence": None}, "coherence", TypeError),
        ({"length": 0.0}, "length", ValueError),
        ({"dx": 0.5}, "n_max", ValueError),
        ({"gd_n0": -1e-4}, "gd_n0", ValueError),
        ({"waviness": 0.0}, "waviness", ValueError),
        ({"fade_in": 500.0}, "fade_in", ValueError),
        ({"rng": 3}, "rng", ValueError),
    ],
)
def test_synthesis_validation(kwargs, name, error):
    args = {"rng": np.random.default_rng(0), "length": 100.0, "track_width": B}
    args.update(kwargs)
    with pytest.raises(error, match=name):
        iso8608_track_pair(**args)


# --------------------------------------------------------------------------- ISO8608Pair
def test_iso_pair_tracks_behave_like_an_iso8608_road():
    pair = ISO8608Pair("d", 60.0, track_width=B, seed=4, dx=0.1, start=-5.0, fade_in=2.0)
    single = ISO8608("D", 60.0, seed=4, dx=0.1, start=-5.0, fade_in=2.0)
    assert pair.road_class == "D"
    assert pair.variance == single.variance
    assert isinstance(pair.left, GridRoad) and isinstance(pair.right, GridRoad)
    np.testing.assert_array_equal(pair.left.heights, single.heights)
    np.testing.assert_array_equal(pair.left.x_grid, single.x_grid)
    assert pair.x_end == single.x_end
    x = np.random.default_rng(0).uniform(-5.0, single.x_end, (30, 7))
    np.testing.assert_array_equal(pair.height_on("left", x), single.height(x))
    np.testing.assert_array_equal(pair.slope_on("center", x), single.slope(x))
    np.testing.assert_array_equal(pair.breakpoints(0.0, 1.0), single.breakpoints(0.0, 1.0))
    right = pair.right
    np.testing.assert_allclose(pair.height_on("right", x), np.interp(x, right.x_grid, right.heights), atol=1e-15)
    cell = np.diff(right.heights) / 0.1
    np.testing.assert_allclose(right.slope(right.x_grid[:-1]), cell, rtol=1e-9)  # right-hand at nodes
    with pytest.raises(ValueError, match=r"outside.*\[-5\.0"):
        pair.height_on("right", -6.0)
    with pytest.raises(ValueError, match="outside"):
        pair.slope_on("left", single.x_end + 1.0)


def test_iso_pair_coherence_models_and_rng():
    same = ISO8608Pair("C", 100.0, track_width=B, seed=2, coherence="identical")
    np.testing.assert_array_equal(same.left.heights, same.right.heights)
    assert float(same.coherence_at(0.5)) == 1.0
    iso = ISO8608Pair("C", 100.0, track_width=B, rng=np.random.default_rng(2))
    assert float(iso.coherence_at(0.1)) == pytest.approx(float(coherence_w2(0.1)), rel=1e-10)
    assert float(ISO8608Pair("C", 100.0, track_width=B, coherence="independent").coherence_at(0.0)) == 0.0
    np.testing.assert_array_equal(iso.left.heights, same.left.heights)  # the same left track for seed 2
    assert iso.effective_gd_n0 == GD_C
    assert ISO8608Pair("C", 50.0, track_width=B, seed=0, gd_n0=1e-3).effective_gd_n0 == 1e-3
    assert iso == iso and iso != ISO8608Pair("C", 100.0, track_width=B, seed=2)  # equality is identity


@pytest.mark.parametrize(
    ("kwargs", "name", "error"),
    [
        ({"track_width": 0.0}, "track_width", ValueError),
        ({"track_width": -1.6}, "track_width", ValueError),
        ({"coherence": "coherent"}, "coherence", ValueError),
        ({"road_class": "Z"}, "road_class", ValueError),
        ({"length": -1.0}, "length", ValueError),
        ({"seed": -1}, "seed", ValueError),
        ({"rng": 7}, "rng", ValueError),
    ],
)
def test_iso_pair_validation(kwargs, name, error):
    args = {"road_class": "C", "length": 100.0, "track_width": B, "seed": 0}
    args.update(kwargs)
    with pytest.raises(error, match=name):
        ISO8608Pair(**args)


def test_iso_pair_needs_a_track_width():
    with pytest.raises(TypeError, match="track_width"):
        ISO8608Pair("C", 100.0)  # type: ignore[call-arg]


@pytest.mark.parametrize("model", ["isotropic", "identical", "independent"])
def test_pairs_made_together_are_the_pairs_made_alone(model):
    """iso8608_pairs: 36 pairs (two chunks of the FFT batch) of several classes, lengths and track widths, one of
    them longer than 16 periods of the longest wavelength (another FFT length), each the same to the bit as
    ISO8608Pair(...) with the same generator makes it, and each generator advanced as far."""
    n = 36
    classes = [("A", "C", "E")[j % 3] for j in range(n)]
    lengths = [20.0 + 9.5 * j for j in range(n)]
    lengths[5] = 1600.0
    widths = [1.2 + 0.1 * (j % 4) for j in range(n)]
    rngs = [np.random.default_rng(300 + j) for j in range(n)]
    pairs = iso8608_pairs(classes, lengths, widths, rngs, start=-1.5, coherence=model)
    for j, pair in enumerate(pairs):
        alone_rng = np.random.default_rng(300 + j)
        alone = ISO8608Pair(classes[j], lengths[j], track_width=widths[j], rng=alone_rng, start=-1.5, coherence=model)
        for track in ("left", "right"):
            got, want = getattr(pair, track), getattr(alone, track)
            np.testing.assert_array_equal(got.heights, want.heights)
            np.testing.assert_array_equal(got.x_grid, want.x_grid)
            np.testing.assert_array_equal(got._cell_slopes, want._cell_slopes)
            assert (got.dx, got.start) == (want.dx, want.start)
        fields = ("road_class", "length", "track_width", "dx", "gd_n0", "start", "coherence")
        assert [getattr(pair, f) for f in fields] == [getattr(alone, f) for f in fields]
        assert rngs[j].random() == alone_rng.random()
    explicit = iso8608_pairs(["C"], [50.0], [B], [np.random.default_rng(1)], gd_n0=1e-3)[0]
    np.testing.assert_array_equal(explicit.right.heights, ISO8608Pair("C", 50.0, track_width=B, seed=1,
                                                                      gd_n0=1e-3).right.heights)
    assert iso8608_pairs([], [], [], []) == []


@pytest.mark.parametrize(
    ("args", "kwargs", "error", "message"),
    [
        ((["C", "D"], [50.0], [B, B], [np.random.default_rng(0)] * 2), {}, ValueError, "one entry per road"),
        ((["C"], [50.0], [B], [0]), {}, TypeError, "rngs"),
        (("C", [50.0], [B], [np.random.default_rng(0)]), {}, TypeError, "road_classes"),
        ((["Q"], [50.0], [B], [np.random.default_rng(0)]), {}, ValueError, "road_class"),
        ((["C"], [50.0], [0.0], [np.random.default_rng(0)]), {}, ValueError, "track_width"),
        ((["C", "C"], [5.0, 500.0], [B, B], [np.random.default_rng(0)] * 2), {}, ValueError, "fade_in"),
        ((["C"], [50.0], [B], [np.random.default_rng(0)]), {"coherence": "coherent"}, ValueError, "coherence"),
    ],
)
def test_pairs_made_together_refuse_bad_input_by_name(args, kwargs, error, message):
    with pytest.raises(error, match=message):
        iso8608_pairs(*args, **kwargs)


def test_grid_road_from_heights():
    road = GridRoad([0.0, 0.1, 0.0, -0.1], 0.5, start=2.0)
    np.testing.assert_allclose(road.height([2.0, 2.25, 3.0, 3.5]), [0.0, 0.05, 0.0, -0.1])
    np.testing.assert_allclose(road.slope([2.0, 2.5, 3.5]), [0.2, -0.2, -0.2])
    np.testing.assert_allclose(road.breakpoints(0.0, 10.0), [2.0, 2.5, 3.0, 3.5])
    assert road.x_end == 3.5
    with pytest.raises(ValueError):
        road.heights[0] = 1.0
    with pytest.raises(ValueError, match="outside"):
        road.height(1.9)
    for bad, name in (([0.0], "heights"), ([[0.0, 1.0]], "heights"), ([0.0, np.nan], "heights")):
        with pytest.raises(ValueError, match=name):
            GridRoad(bad, 0.5)
    with pytest.raises(ValueError, match="dx"):
        GridRoad([0.0, 1.0], 0.0)
