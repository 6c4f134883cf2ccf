"""The road bank (``road.synthesis: bank``): episode roads drawn as windows of roads synthesised once.

The references come from outside the code under test, as in test_roads_iso8608 and test_tracks: the ISO 8608
class PSD Gd(n0) (n / n0)^-w and its integral by hand, the isotropic coherence (x K1(x))^2 from
scipy.special.k1, spectra measured with scipy.signal.welch / coherence with the tolerances of
test_tracks (Welch's and Carter, Knapp & Nuttall's statistics), today's synthesis function for the bank's
rows, and, for the tasks, the roads of their first held-out episodes pinned before the bank existed
(:mod:`tests.roads.pinned`).
"""

import copy
import math
import pickle

import gymnasium as gym
import numpy as np
import pytest
from scipy.signal import coherence, get_window, welch
from scipy.special import k1

from suspension_env.envs.config import RoadConfig, env_config
from suspension_env.roads import GridRoad, RoadPair, iso8608_profiles, iso8608_track_pair
from suspension_env.roads.bank import (
    BANK_PAIRS,
    BANK_ROWS,
    BANK_SEED,
    GD_UNIT,
    BankWindow,
    bank_pairs,
    bank_roads,
    road_bank,
)
from suspension_env.roads.iso8608 import _taper
from suspension_env.roads.registry import SYNTHESES, synthesis
from suspension_env.tasks import get_task

from .pinned import HELDOUT_PINS, assert_same, heldout_road_fingerprints, load

N0 = 0.1  # cycles/m, ISO 8608 reference spatial frequency
GD = {"C": 256e-6, "E": 4096e-6}  # m^3, ISO 8608 class geometric means
B = 1.5  # m, track width
DX = 0.05  # m
N_MIN, N_MAX = 0.011, 2.83  # cycles/m, the default synthesis band
WINDOW = 1400.0  # m, long windows (the bank's period is 1458 m) for the spectra
FADE = 201  # grid points of the 10 m fade-in (skipped by the spectra)
NPERSEG = 4096  # Welch segment: 204.8 m, 0.0049 cycles/m resolution


def iso_psd(n, gd=GD["C"], w=2.0):
    """ISO 8608 one-sided displacement PSD (m^3), typed from the standard."""
    return gd * (n / N0) ** (-w)


def hand_variance(gd):
    """The integral of Gd(n0) (n / n0)^-2 over [n_min, n_max], by hand: Gd(n0) n0^2 (1/n_min - 1/n_max)."""
    return gd * N0**2 * (1.0 / N_MIN - 1.0 / N_MAX)


def coherence_w2(n, width=B):
    """gamma^2 of the isotropic model for w = 2: (x K1(x))^2, x = 2 pi n B (scipy.special.k1)."""
    x = 2.0 * np.pi * np.asarray(n, dtype=float) * width
    return (x * k1(x)) ** 2


def welch_dof_per_segment(nperseg):
    """Independent averages per segment of Welch's method with 50 % Hann overlap (Welch 1967)."""
    w = get_window("hann", nperseg)
    c = np.sum(w[: nperseg // 2] * w[nperseg // 2 :]) / np.sum(w * w)
    return 1.0 / (1.0 + 2.0 * c * c)


def gens(seeds):
    return [np.random.default_rng(s) for s in seeds]


def drawn(seed, points, rows, period):
    """The (row, offset, reverse) that ``seed``'s generator picks: its first draw, decoded as the bank decodes it."""
    choice = int(np.random.default_rng(seed).random() * (rows * (period - points + 1) * 2))
    rest = choice // 2
    return rest // (period - points + 1), rest % (period - points + 1), bool(choice % 2)


@pytest.fixture(scope="module")
def long_roads():
    return bank_roads(["C"] * 48, [WINDOW] * 48, gens(range(48)))


@pytest.fixture(scope="module")
def long_pairs():
    return bank_pairs(["C"] * 32, [WINDOW] * 32, [B] * 32, gens(range(100, 132)))


# --------------------------------------------------------------------------- the bank is today's synthesis
def test_bank_rows_are_todays_synthesis_of_one_period():
    bank = road_bank()
    assert bank.tracks == 1 and bank.rows == BANK_ROWS and bank.period == 29160  # today's n_fft at dx 0.05 m
    assert not bank.heights.flags.writeable
    seeds = np.random.SeedSequence([BANK_SEED, 1]).spawn(BANK_ROWS)
    for r in (0, 77, BANK_ROWS - 1):
        today = iso8608_profiles(np.random.default_rng(seeds[r]), 1, (bank.period - 1) * DX, DX, GD_UNIT,
                                 fade_in=0.0)[0]
        np.testing.assert_array_equal(bank.heights[r], today)
    pair = road_bank(track_width=B)
    assert pair.tracks == 2 and pair.rows == BANK_PAIRS
    seeds = np.random.SeedSequence([BANK_SEED, 2]).spawn(BANK_PAIRS)
    left, right = iso8608_track_pair(np.random.default_rng(seeds[5]), (pair.period - 1) * DX, B, DX, GD_UNIT,
                                     fade_in=0.0)
    np.testing.assert_array_equal(pair.heights[10], left)
    np.testing.assert_array_equal(pair.heights[11], right)


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4, 5])
def test_an_episode_is_the_drawn_window_scaled_and_faded_in(seed):
    bank = road_bank()
    length = 245.0
    (road,) = bank_roads(["E"], [length], gens([seed]))
    assert isinstance(road, BankWindow) and road.start == 0.0 and road.dx == DX
    points = math.ceil(length / DX) + 1
    assert road.heights.size == points and road.x_end == pytest.approx(length)
    row, offset, reverse = drawn(seed, points, bank.rows, bank.period)
    window = bank.heights[row, offset : offset + points]
    expected = math.sqrt(GD["E"] / GD_UNIT) * (window[::-1] if reverse else window)
    taper = _taper(points, DX, 10.0)
    expected[: taper.size] *= taper
    np.testing.assert_allclose(road.heights, expected, rtol=1e-15, atol=0.0)
    slopes = road.slope(road.x_grid[:-1])  # the fade-in's from its heights, then the bank's, scaled
    diff = np.diff(road.heights) / np.diff(road.x_grid)
    np.testing.assert_array_equal(slopes[:200], diff[:200])
    np.testing.assert_allclose(slopes, diff, rtol=1e-9, atol=1e-12 * np.abs(diff).max())
    grid = GridRoad(road.heights, DX)
    np.testing.assert_array_equal(grid.x_grid, road.x_grid)
    assert road.x_end == grid.x_end
    assert road.height(0.0) == 0.0 and abs(road.slope(0.0)) < 1e-3  # starts at zero height and slope, as ISO8608


@pytest.mark.parametrize("reverse_seed", [0, 1])
def test_sampled_from_the_bank_as_the_grid_road_of_its_heights(reverse_seed):
    # the reset reads a window under the wheels straight from the bank: the same float64 values as the window's own
    # height() (its arrays made when first read), the grid road of its heights to rounding, the same end
    seeds = [s for s in range(20) if drawn(s, 4901, BANK_ROWS, road_bank().period)[2] == bool(reverse_seed)]
    (road,) = bank_roads(["D"], [245.0], gens(seeds[:1]))
    times = np.arange(12001) * 1e-3  # s
    offsets, extra = np.array([0.0, -2.7]), np.array([0.0, 0.5, 1.0])
    a, b = np.empty((times.size, 2, 3)), np.empty((times.size, 2, 3))
    assert road.sample_moving(3.7, 19.0, times, offsets, extra, a)
    grid = GridRoad(road.heights, DX)
    assert grid.sample_moving(3.7, 19.0, times, offsets, extra, b)
    np.testing.assert_allclose(a, b, rtol=0.0, atol=1e-12)  # m: the bank's slopes are of its own grid
    np.testing.assert_array_equal(a[:, 0, 0], road.height(3.7 + 19.0 * times))
    np.testing.assert_array_equal(a[:, 1, 2], road.height(3.7 + 19.0 * times - 2.7 + 1.0))
    assert not road.sample_moving(3.7, 21.0, times, offsets, extra, a)  # beyond its end, as the grid road
    assert not grid.sample_moving(3.7, 21.0, times, offsets, extra, b)
    with pytest.raises(ValueError, match=r"outside the ISO 8608 road of the road bank, which covers \[0.0, 245.0\] m"):
        road.height(245.1)


def test_a_bank_is_made_once_and_pickles_as_its_call():
    assert road_bank() is road_bank(0.05, 2.0, 0.011, 2.83)
    assert road_bank(track_width=B) is road_bank(track_width=1.5, coherence="isotropic")
    (road,) = bank_roads(["C"], [245.0], gens([1]))
    again = pickle.loads(pickle.dumps(road))
    assert again.bank is road.bank and len(pickle.dumps(road)) < 10_000  # not the bank's 120 MB
    np.testing.assert_array_equal(again.heights, road.heights)
    assert copy.deepcopy(road).bank is road.bank


def test_a_bank_refuses_a_bad_grid_by_name():
    with pytest.raises(ValueError, match=r"n_max must not exceed the grid's Nyquist frequency"):
        road_bank(dx=0.5)
    with pytest.raises(ValueError, match=r"n_max must be greater than n_min"):
        road_bank(n_min=3.0)
    with pytest.raises(ValueError, match=r"track_width must be positive"):
        road_bank(track_width=-1.0)


def test_both_directions_and_many_rows_are_drawn():
    bank = road_bank()
    picks = [drawn(s, 4901, bank.rows, bank.period) for s in range(400)]
    assert 0.4 < np.mean([rev for _, _, rev in picks]) < 0.6
    assert len({row for row, _, _ in picks}) > 0.6 * bank.rows


# --------------------------------------------------------------------------- statistics
def check_psd(profiles):
    """test_tracks' method: the band means of Welch's estimate of ``profiles`` (equal lengths, m) against the class
    PSD, within 4 sigma of a Gaussian estimate (K_eff averages per profile, M / 2 independent bins per band) plus
    1.5 % for the window's smoothing of the n^-2 slope; nothing above n_max."""
    k_eff = ((len(profiles[0]) - NPERSEG) // (NPERSEG // 2) + 1) * welch_dof_per_segment(NPERSEG)
    bands = [(0.05, 0.1), (0.1, 0.2), (0.2, 0.4), (0.4, 0.8), (0.8, 1.6), (1.6, 2.6)]
    spectra = [welch(h, fs=1.0 / DX, nperseg=NPERSEG) for h in profiles]  # (cycles/m, m^3)
    freq = spectra[0][0]
    for lo, hi in bands:
        sel = (freq >= lo) & (freq < hi)
        ratio = np.mean([np.mean(psd[sel] / iso_psd(freq[sel])) for _, psd in spectra])
        sigma = 1.0 / math.sqrt(k_eff * len(profiles) * np.count_nonzero(sel) / 2.0)
        assert ratio == pytest.approx(1.0, abs=4.0 * sigma + 0.015), (lo, hi)
    above = (freq > 4.0) & (freq < 9.0)  # nothing synthesised above n_max = 2.83
    assert all(np.all(psd[above] < 1e-3 * iso_psd(4.0)) for _, psd in spectra)


def test_windows_have_the_iso_class_psd(long_roads):
    check_psd([road.heights[FADE:] for road in long_roads])  # the windows after their fade-in


@pytest.mark.parametrize("road_class", ["C", "E"])
def test_windows_have_the_class_variance(road_class):
    # The mean square of a window of the periodic profile is, in expectation, the variance over a period: the PSD
    # integral by hand. A 1400 m window holds most of the longest wave's cycles (91 m): +-10 % per window, 5 % for
    # the mean of 48 (test_roads_iso8608 allows the same for today's roads of 2000 m).
    roads = bank_roads([road_class] * 48, [WINDOW] * 48, gens(range(500, 548)))
    squares = [float(np.mean(r.heights[FADE:] ** 2)) for r in roads]
    expected = hand_variance(GD[road_class])
    assert np.mean(squares) == pytest.approx(expected, rel=0.05)
    assert np.median(squares) == pytest.approx(expected, rel=0.10)


def test_a_class_scales_the_same_window():
    (c,) = bank_roads(["C"], [300.0], gens([9]))
    (e,) = bank_roads(["E"], [300.0], gens([9]))
    (g,) = bank_roads(["C"], [300.0], gens([9]), gd_n0=1e-3)
    np.testing.assert_allclose(e.heights, 4.0 * c.heights, rtol=1e-14, atol=0.0)  # sqrt(4096e-6 / 256e-6)
    np.testing.assert_allclose(g.heights, math.sqrt(1e-3 / 256e-6) * c.heights, rtol=1e-14, atol=0.0)


def test_pair_tracks_each_have_the_class_psd_and_variance(long_pairs):
    expected = hand_variance(GD["C"])
    for side in ("left", "right"):
        tracks = [getattr(p, side).heights[FADE:] for p in long_pairs]
        assert np.mean([np.mean(t**2) for t in tracks]) == pytest.approx(expected, rel=0.05)
        check_psd(tracks)


def check_coherence(tracks):
    """test_tracks' method: the magnitude-squared coherence from n_d averages has bias (1 - g2)^2 / n_d and standard
    deviation sqrt(2 g2 / n_d) (1 - g2) (+ 1 / n_d as g2 -> 0) (Carter, Knapp & Nuttall 1973); averaged over the
    bins within +-10 % of n (M / 2 independent) and the pairs ``tracks`` (left, right); tolerance 4 standard
    deviations of that mean."""
    estimates = []
    for left, right in tracks:
        freq, c = coherence(left, right, fs=1.0 / DX, nperseg=NPERSEG)
        estimates.append(c)
    estimates = np.array(estimates)
    n_d = ((len(tracks[0][0]) - NPERSEG) // (NPERSEG // 2) + 1) * welch_dof_per_segment(NPERSEG)
    for n in (0.03, 0.05, 0.1, 0.2, 0.5):
        sel = (freq >= 0.9 * n) & (freq <= 1.1 * n)
        g2 = coherence_w2(freq[sel])
        expected = np.mean(g2 + (1.0 - g2) ** 2 / n_d)
        sd_bin = np.sqrt(2.0 * g2 / n_d) * (1.0 - g2) + 1.0 / n_d
        sigma = np.mean(sd_bin) / math.sqrt(estimates.shape[0] * max(np.count_nonzero(sel) / 2.0, 1.0))
        assert estimates[:, sel].mean() == pytest.approx(expected, abs=4.0 * sigma), (n, g2.mean())


def test_episode_pairs_have_the_isotropic_coherence(long_pairs):
    check_coherence([(p.left.heights[FADE:], p.right.heights[FADE:]) for p in long_pairs])


def test_the_pair_bank_has_the_isotropic_coherence():
    # the whole bank the windows are cut from: 128 periods of 1458 m, a tighter test of the same model
    bank = road_bank(track_width=B)
    check_coherence([(bank.heights[2 * r], bank.heights[2 * r + 1]) for r in range(bank.rows)])


def test_pair_tracks_share_the_window():
    bank = road_bank(track_width=B)
    (pair,) = bank_pairs(["C"], [245.0], [B], gens([3]))
    assert isinstance(pair, RoadPair)
    row, offset, reverse = drawn(3, pair.left.heights.size, bank.rows, bank.period)
    for t, track in enumerate((pair.left, pair.right)):
        window = bank.heights[2 * row + t, offset : offset + track.heights.size]
        np.testing.assert_allclose(track.heights[FADE:], math.sqrt(GD["C"]) * (window[::-1] if reverse else window)[FADE:],
                                   rtol=1e-15, atol=0.0)


# --------------------------------------------------------------------------- seeds
def test_same_seed_same_road_different_seeds_different_roads():
    a = bank_roads(["C", "C"], [245.0, 300.0], gens([1, 2]))
    b = bank_roads(["C", "C"], [245.0, 300.0], gens([1, 2]))
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.heights, y.heights)
    roads = bank_roads(["C"] * 64, [245.0] * 64, gens(range(64)))
    h = np.array([r.heights[FADE:] for r in roads])
    corr = np.corrcoef(h)[np.triu_indices(64, 1)]
    assert np.median(np.abs(corr)) < 0.2  # 64 windows of 240 m: unrelated but for chance overlaps
    assert np.mean(np.abs(corr) > 0.9) < 0.01


def test_one_draw_per_episode_and_the_generator_advanced():
    rng = np.random.default_rng(4)
    bank_roads(["C"], [245.0], [rng])
    ref = np.random.default_rng(4)
    ref.random()
    assert rng.random() == ref.random()


# --------------------------------------------------------------------------- bad values named
def test_synthesis_registry_names_the_key_and_the_choices():
    assert list(SYNTHESES) == ["fft", "bank"]
    assert synthesis("bank").roads is bank_roads and synthesis("bank").pairs is bank_pairs
    with pytest.raises(TypeError, match=r"road\.synthesis must be a str, one of \['fft', 'bank'\]"):
        synthesis(1)
    with pytest.raises(ValueError, match=r"road\.synthesis must be one of \['fft', 'bank'\].*got 'banks'"):
        synthesis("banks")


@pytest.mark.parametrize(("road", "error", "message"), [
    ({"synthesis": "fast"}, ValueError, r"road\.synthesis must be one of \['fft', 'bank'\]"),
    ({"synthesis": None}, ValueError, r"road: road\.synthesis must be a str, one of \['fft', 'bank'\]"),
    ({"kind": "events", "events": [{"type": "step", "height": 0.02, "start": 5.0}], "synthesis": "bank"},
     ValueError, r"road\.synthesis .* road\.kind 'events' has none"),
])
def test_config_refuses_bad_synthesis_by_name(road, error, message):
    with pytest.raises(error, match=message):
        env_config({"road": road})


def test_config_default_is_todays_synthesis():
    assert RoadConfig().synthesis == "fft"
    assert env_config({"road": {"synthesis": "bank"}}).road.synthesis == "bank"


@pytest.mark.parametrize(("args", "kwargs", "error", "message"), [
    ((["C"], [2000.0]), {}, ValueError, r"length 2000 m is longer than the road bank's period 1457.95 m"),
    ((["C"], [-1.0]), {}, ValueError, r"length must be positive"),
    ((["Q"], [245.0]), {}, ValueError, r"road_class must be one of A, B"),
    (("C", [245.0]), {}, TypeError, r"road_classes must be a list"),
    ((["C", "C"], [245.0]), {}, ValueError, r"road_classes, lengths and rngs must have one entry per road"),
    ((["C"], [245.0]), {"gd_n0": 0.0}, ValueError, r"gd_n0 must be positive"),
])
def test_bank_roads_refuse_bad_input_by_name(args, kwargs, error, message):
    rngs = gens(range(len(args[1])))
    with pytest.raises(error, match=message):
        bank_roads(*args, rngs, **kwargs)


def test_bank_pairs_refuse_bad_input_by_name():
    with pytest.raises(ValueError, match=r"track_width must be positive"):
        bank_pairs(["C"], [245.0], [0.0], gens([0]))
    with pytest.raises(ValueError, match=r"coherence must be one of"):
        bank_pairs(["C"], [245.0], [B], gens([0]), coherence="mirror")
    with pytest.raises(ValueError, match=r"at most 4; got 5 track widths in one reset.*road\.synthesis 'fft'"):
        bank_pairs(["C"] * 5, [245.0] * 5, [1.4, 1.5, 1.6, 1.7, 1.8], gens(range(5)))


def test_env_with_a_road_beyond_the_bank_names_the_remedy():
    env = gym.make("suspension_env/QuarterCar-v0", config={"road": {"synthesis": "bank"}, "episode_duration": 80.0})
    with pytest.raises(ValueError, match=r"longer than the road bank's period.*use road\.synthesis 'fft'"):
        env.reset(seed=0)


# --------------------------------------------------------------------------- the envs
@pytest.mark.parametrize("env_id", ["suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0",
                                    "suspension_env/FullCar-v0"])
def test_env_with_the_bank_is_seeded(env_id):
    cfg = {"road": {"synthesis": "bank", "classes": ["C", "D"], "speed_range": [15.0, 25.0]}}
    env = gym.make(env_id, config=cfg)
    env.reset(seed=11)
    first = env.unwrapped.core.zr[0].copy()
    env.reset(seed=12)
    assert not np.array_equal(env.unwrapped.core.zr[0], first)
    env.reset(seed=11)
    np.testing.assert_array_equal(env.unwrapped.core.zr[0], first)
    road = env.unwrapped.core.roads[0]
    assert isinstance(road, RoadPair if "Full" in env_id else BankWindow)


def test_events_on_a_bank_road():
    # an event course on top of the random road: the window's own height() (its arrays made when first read)
    bump = {"type": "half_sine_bump", "height": 0.05, "length": 1.0, "start": 30.0}
    cfg = {"road": {"synthesis": "bank", "events": [bump]}}
    env = gym.make("suspension_env/QuarterCar-v0", config=cfg)
    env.reset(seed=5)
    with_bump = env.unwrapped.core.zr[0, :, 0].copy()
    plain = gym.make("suspension_env/QuarterCar-v0", config={"road": {"synthesis": "bank"}})
    plain.reset(seed=5)
    added = with_bump - plain.unwrapped.core.zr[0, :, 0]
    assert added.max() == pytest.approx(0.05, abs=1e-3) and abs(added.min()) < 1e-12
    assert np.count_nonzero(np.abs(added) > 1e-12) == pytest.approx(1.0 / 20.0 / 1e-3, abs=2)  # 1 m at 20 m/s


def test_vector_env_with_the_bank_matches_single_envs():
    cfg = {"road": {"synthesis": "bank"}}
    vec = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=3, vectorization_mode="vector_entry_point", config=cfg)
    obs, _ = vec.reset(seed=40)
    for i in range(3):
        single = gym.make("suspension_env/QuarterCar-v0", config=cfg)
        o, _ = single.reset(seed=40 + i)
        np.testing.assert_array_equal(o, obs[i])
        np.testing.assert_array_equal(single.unwrapped.core.zr[0], vec.unwrapped.core.zr[i])


# pinned at 91161e4^ (before road.synthesis existed): each task's first held-out road and the road under its wheels
@pytest.mark.parametrize("name", HELDOUT_PINS)
def test_task_envs_keep_todays_roads(name):
    task = get_task(name)
    assert gym.make(task.env_id, config=task.env_config).unwrapped.config.road.synthesis == "fft"
    assert_same(heldout_road_fingerprints(name), load("heldout/" + name))
