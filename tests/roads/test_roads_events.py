"""Geometry of the deterministic road events, checked against hand calculations."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from suspension_env.roads import CosineBump, HalfSineBump, Pothole, Sine, Step, SweptSine

EPS = 1e-9


def central_difference(road, x, h=1e-6):
    return (road.height(x + h) - road.height(x - h)) / (2.0 * h)


def away_from(x, points, margin):
    keep = np.ones_like(x, dtype=bool)
    for p in points:
        keep &= np.abs(x - p) > margin
    return x[keep]


# --------------------------------------------------------------------------- half-sine bump
class TestHalfSineBump:
    road = HalfSineBump(0.08, 2.0, start=5.0)

    def test_peak_value_and_position(self):
        assert float(self.road.height(6.0)) == pytest.approx(0.08, rel=1e-15)
        x = np.linspace(4.0, 8.0, 40001)
        h = self.road.height(x)
        assert h.max() == pytest.approx(0.08, rel=1e-12)
        assert x[np.argmax(h)] == pytest.approx(6.0, abs=1e-4)

    def test_quarter_point(self):
        # sin(pi/4) = 1/sqrt(2)
        assert float(self.road.height(5.5)) == pytest.approx(0.08 / math.sqrt(2.0))

    def test_zero_outside(self):
        x = np.concatenate([np.linspace(-100.0, 5.0, 101), np.linspace(7.0, 100.0, 101)])
        assert np.all(self.road.height(x) == 0.0)
        assert np.all(self.road.slope(np.concatenate([np.linspace(-10, 5.0 - EPS, 11), [7.0, 9.0]])) == 0.0)

    def test_continuous(self):
        x = np.linspace(4.0, 8.0, 400001)
        assert np.max(np.abs(np.diff(self.road.height(x)))) < 0.08 * math.pi / 2.0 * 1e-5 * 1.01

    def test_slope_right_hand_at_kinks(self):
        k = math.pi / 2.0
        assert float(self.road.slope(5.0)) == pytest.approx(0.08 * k)
        assert float(self.road.slope(5.0 - EPS)) == 0.0
        assert float(self.road.slope(6.0)) == pytest.approx(0.0, abs=1e-15)
        assert float(self.road.slope(7.0 - EPS)) == pytest.approx(-0.08 * k, rel=1e-6)
        assert float(self.road.slope(7.0)) == 0.0

    def test_slope_matches_finite_difference(self):
        x = away_from(np.linspace(3.0, 9.0, 601), [5.0, 7.0], 1e-4)
        np.testing.assert_allclose(self.road.slope(x), central_difference(self.road, x), atol=1e-7)

    def test_breakpoints(self):
        np.testing.assert_array_equal(self.road.breakpoints(0.0, 10.0), [5.0, 7.0])
        np.testing.assert_array_equal(self.road.breakpoints(6.0, 10.0), [7.0])

    def test_attributes(self):
        assert self.road.peak_height == 0.08
        assert self.road.end == 7.0

    @pytest.mark.parametrize(
        ("kwargs", "name"),
        [
            ({"height": 0.0, "length": 1.0}, "height"),
            ({"height": -0.1, "length": 1.0}, "height"),
            ({"height": np.nan, "length": 1.0}, "height"),
            ({"height": 0.1, "length": 0.0}, "length"),
            ({"height": 0.1, "length": -1.0}, "length"),
            ({"height": 0.1, "length": np.inf}, "length"),
            ({"height": 0.1, "length": 1.0, "start": np.nan}, "start"),
            ({"height": "0.1", "length": 1.0}, "height"),
            ({"height": True, "length": 1.0}, "height"),
        ],
    )
    def test_validation(self, kwargs, name):
        wrong_type = any(isinstance(v, (str, bool)) for v in kwargs.values())  # TypeError, as validation.check_real
        with pytest.raises(TypeError if wrong_type else ValueError, match=name):
            HalfSineBump(**kwargs)


# --------------------------------------------------------------------------- cosine bump
class TestCosineBump:
    road = CosineBump(0.1, 4.0, start=1.0)

    def test_peak_and_quarter(self):
        assert float(self.road.height(3.0)) == pytest.approx(0.1, rel=1e-15)
        # 1 - cos(pi/2) = 1  ->  h = height / 2 at a quarter of the length
        assert float(self.road.height(2.0)) == pytest.approx(0.05)
        x = np.linspace(0.0, 6.0, 60001)
        assert x[np.argmax(self.road.height(x))] == pytest.approx(3.0, abs=1e-4)

    def test_zero_outside_and_smooth_at_ends(self):
        assert np.all(self.road.height(np.array([-10.0, 0.0, 1.0, 5.0, 50.0])) == 0.0)
        # slope is continuous: zero at both ends, from both sides
        for x in (1.0 - EPS, 1.0, 1.0 + EPS, 5.0 - EPS, 5.0):
            assert float(self.road.slope(x)) == pytest.approx(0.0, abs=1e-9)

    def test_max_slope(self):
        # dh/dx = height * pi / length * sin(2 pi u / length), maximal at u = length / 4
        assert float(self.road.slope(2.0)) == pytest.approx(0.1 * math.pi / 4.0)
        assert float(self.road.slope(4.0)) == pytest.approx(-0.1 * math.pi / 4.0)

    def test_slope_matches_finite_difference(self):
        x = np.linspace(-1.0, 7.0, 801)
        np.testing.assert_allclose(self.road.slope(x), central_difference(self.road, x), atol=1e-7)

    def test_no_breakpoints(self):
        assert self.road.breakpoints(-100.0, 100.0).size == 0

    def test_validation(self):
        with pytest.raises(ValueError, match="height"):
            CosineBump(-0.1, 1.0)
        with pytest.raises(ValueError, match="length"):
            CosineBump(0.1, 0.0)


# --------------------------------------------------------------------------- step
class TestStep:
    def test_sharp_step_up_and_down(self):
        up = Step(0.05, start=2.0)
        assert float(up.height(2.0 - EPS)) == 0.0
        assert float(up.height(2.0)) == 0.05  # right-continuous
        assert float(up.height(1000.0)) == 0.05
        assert np.all(up.slope(np.linspace(-5, 5, 101)) == 0.0)
        np.testing.assert_array_equal(up.breakpoints(0.0, 10.0), [2.0])
        down = Step(-0.03)
        assert float(down.height(1.0)) == -0.03
        assert float(down.height(-1.0)) == 0.0
        assert down.step_height == -0.03

    def test_ramped_step(self):
        road = Step(0.1, start=1.0, ramp_length=0.5)
        assert float(road.height(1.0)) == 0.0
        assert float(road.height(1.25)) == pytest.approx(0.05)
        assert float(road.height(1.5)) == pytest.approx(0.1)
        assert float(road.height(3.0)) == pytest.approx(0.1)
        assert float(road.slope(1.0)) == pytest.approx(0.2)  # 0.1 m over 0.5 m, right-hand
        assert float(road.slope(1.0 - EPS)) == 0.0
        assert float(road.slope(1.5)) == 0.0
        np.testing.assert_array_equal(road.breakpoints(0.0, 2.0), [1.0, 1.5])
        x = away_from(np.linspace(0.0, 2.0, 201), [1.0, 1.5], 1e-4)
        np.testing.assert_allclose(road.slope(x), central_difference(road, x), atol=1e-7)

    @pytest.mark.parametrize(
        ("args", "kwargs", "name"),
        [
            ((0.0,), {}, "height"),
            ((np.nan,), {}, "height"),
            ((0.1,), {"ramp_length": -0.1}, "ramp_length"),
            ((0.1,), {"start": np.inf}, "start"),
        ],
    )
    def test_validation(self, args, kwargs, name):
        with pytest.raises(ValueError, match=name):
            Step(*args, **kwargs)


# --------------------------------------------------------------------------- pothole
class TestPothole:
    def test_cosine_pothole(self):
        road = Pothole(0.04, 0.6, start=3.0)
        assert float(road.height(3.3)) == pytest.approx(-0.04)
        assert float(road.height(3.15)) == pytest.approx(-0.02)
        x = np.linspace(0.0, 6.0, 6001)
        h = road.height(x)
        assert np.all(h <= 0.0)
        assert h.min() == pytest.approx(-0.04, rel=1e-9)
        assert np.all(h[(x < 3.0) | (x >= 3.6)] == 0.0)
        # the curvature jumps at the edges, so the difference quotient is O(step) off there
        np.testing.assert_allclose(road.slope(x), central_difference(road, x), atol=1e-6)
        assert road.breakpoints(0.0, 10.0).size == 0

    def test_rectangular_pothole(self):
        road = Pothole(0.04, 0.6, start=3.0, shape="rectangular")
        assert float(road.height(3.0 - EPS)) == 0.0
        assert float(road.height(3.0)) == -0.04
        assert float(road.height(3.6 - EPS)) == -0.04
        assert float(road.height(3.6)) == 0.0
        assert np.all(road.slope(np.linspace(0, 6, 61)) == 0.0)
        np.testing.assert_allclose(road.breakpoints(0.0, 10.0), [3.0, 3.6])

    @pytest.mark.parametrize(
        ("kwargs", "name"),
        [
            ({"depth": -0.04, "length": 0.5}, "depth"),
            ({"depth": 0.0, "length": 0.5}, "depth"),
            ({"depth": 0.04, "length": -0.5}, "length"),
            ({"depth": 0.04, "length": 0.5, "shape": "square"}, "shape"),
        ],
    )
    def test_validation(self, kwargs, name):
        with pytest.raises(ValueError, match=name):
            Pothole(**kwargs)

    def test_unknown_shape_lists_allowed(self):
        with pytest.raises(ValueError, match="rectangular"):
            Pothole(0.04, 0.5, shape="triangle")


# --------------------------------------------------------------------------- sine
class TestSine:
    def test_geometry(self):
        road = Sine(0.01, wavelength=2.0, start=1.0)
        assert float(road.height(1.5)) == pytest.approx(0.01)  # quarter wavelength
        assert float(road.height(2.5)) == pytest.approx(-0.01)
        assert float(road.height(3.0)) == pytest.approx(0.0, abs=1e-15)
        assert np.all(road.height(np.linspace(-10.0, 1.0 - EPS, 11)) == 0.0)
        assert float(road.slope(1.0)) == pytest.approx(0.01 * math.pi)  # A * 2 pi / wavelength
        x = away_from(np.linspace(-1.0, 10.0, 1101), [1.0], 1e-4)
        np.testing.assert_allclose(road.slope(x), central_difference(road, x), atol=1e-7)
        np.testing.assert_array_equal(road.breakpoints(0.0, 10.0), [1.0])

    def test_phase(self):
        road = Sine(0.01, wavelength=2.0, phase=math.pi / 2.0)
        assert float(road.height(0.0)) == pytest.approx(0.01)
        assert float(road.height(-EPS)) == 0.0  # a height jump at the start

    def test_frequency_and_speed_give_wavelength(self):
        road = Sine(0.01, frequency=2.0, speed=10.0)  # 10 m/s / 2 Hz = 5 m
        assert road.effective_wavelength == pytest.approx(5.0)
        assert road.spatial_frequency == pytest.approx(0.2)
        x = np.linspace(0.0, 20.0, 201)
        np.testing.assert_allclose(road.height(x), Sine(0.01, wavelength=5.0).height(x), atol=1e-16)

    @pytest.mark.parametrize(
        "kwargs",
        [
            {},
            {"wavelength": 2.0, "frequency": 1.0, "speed": 2.0},
            {"wavelength": 2.0, "frequency": 1.0},
            {"wavelength": 2.0, "speed": 2.0},
            {"frequency": 1.0},
            {"speed": 10.0},
        ],
    )
    def test_exactly_one_way_to_give_the_wavelength(self, kwargs):
        with pytest.raises(ValueError, match="wavelength.*frequency.*speed"):
            Sine(0.01, **kwargs)

    @pytest.mark.parametrize(
        ("kwargs", "name"),
        [
            ({"wavelength": -1.0}, "wavelength"),
            ({"wavelength": 0.0}, "wavelength"),
            ({"frequency": 0.0, "speed": 10.0}, "frequency"),
            ({"frequency": 1.0, "speed": -10.0}, "speed"),
            ({"wavelength": 1.0, "phase": np.nan}, "phase"),
        ],
    )
    def test_validation(self, kwargs, name):
        with pytest.raises(ValueError, match=name):
            Sine(0.01, **kwargs)
        with pytest.raises(ValueError, match="amplitude"):
            Sine(-0.01, wavelength=1.0)


# --------------------------------------------------------------------------- swept sine
class TestSweptSine:
    # n goes from 1/10 to 1/1 cycles/m over 50 m: 50 * (0.1 + 1) / 2 = 27.5 cycles
    road = SweptSine(0.02, wavelength_start=10.0, wavelength_end=1.0, length=50.0, start=2.0)

    def test_zero_outside_and_starts_at_zero(self):
        assert np.all(self.road.height(np.array([-5.0, 2.0 - EPS, 52.0, 100.0])) == 0.0)
        assert float(self.road.height(2.0)) == 0.0
        np.testing.assert_array_equal(self.road.breakpoints(0.0, 60.0), [2.0, 52.0])

    def test_first_crest_from_the_phase_integral(self):
        # phase = 2 pi (0.1 u + 0.9 u^2 / 100) = pi / 2  ->  0.009 u^2 + 0.1 u - 0.25 = 0
        u = (-0.1 + math.sqrt(0.1**2 + 4 * 0.009 * 0.25)) / (2 * 0.009)
        assert float(self.road.height(2.0 + u)) == pytest.approx(0.02, rel=1e-12)
        assert float(self.road.slope(2.0 + u)) == pytest.approx(0.0, abs=1e-12)

    def test_number_of_half_cycles(self):
        # 27.5 cycles = 55 half cycles -> 54 sign changes strictly inside the sweep
        x = np.linspace(2.0 + 1e-6, 52.0 - 1e-6, 200001)
        signs = np.sign(self.road.height(x))
        assert np.count_nonzero(np.diff(signs) != 0) == 54

    def test_local_wavelength(self):
        assert float(self.road.instantaneous_spatial_frequency(2.0)) == pytest.approx(0.1)
        assert float(self.road.instantaneous_spatial_frequency(52.0)) == pytest.approx(1.0)
        assert float(self.road.slope(2.0)) == pytest.approx(0.02 * 2 * math.pi * 0.1)

    def test_slope_matches_finite_difference(self):
        x = away_from(np.linspace(0.0, 55.0, 2201), [2.0, 52.0], 1e-4)
        np.testing.assert_allclose(self.road.slope(x), central_difference(self.road, x), atol=1e-6)

    def test_constant_wavelength_equals_sine(self):
        sweep = SweptSine(0.01, 3.0, 3.0, 30.0, start=1.0)
        x = np.linspace(1.0, 31.0 - 1e-9, 1001)
        np.testing.assert_allclose(
            sweep.height(x), Sine(0.01, wavelength=3.0, start=1.0).height(x), atol=1e-14
        )

    @pytest.mark.parametrize(
        ("args", "name"),
        [
            ((0.0, 1.0, 2.0, 10.0), "amplitude"),
            ((0.01, -1.0, 2.0, 10.0), "wavelength_start"),
            ((0.01, 1.0, 0.0, 10.0), "wavelength_end"),
            ((0.01, 1.0, 2.0, 0.0), "length"),
        ],
    )
    def test_validation(self, args, name):
        with pytest.raises(ValueError, match=name):
            SweptSine(*args)


# --------------------------------------------------------------------------- properties
positive = st.floats(min_value=1e-3, max_value=10.0, allow_nan=False)
position = st.floats(min_value=-100.0, max_value=100.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(height=positive, length=positive, start=position, x=st.lists(position, min_size=1, max_size=20))
def test_bumps_bounded_and_zero_outside(height, length, start, x):
    x = np.asarray(x)
    outside = (x < start) | (x >= start + length)
    for road in (HalfSineBump(height, length, start), CosineBump(height, length, start)):
        h = road.height(x)
        assert np.all(h >= 0.0)
        assert np.all(h <= height * (1 + 1e-12))
        assert np.all(h[outside] == 0.0)
    hole = Pothole(height, length, start)
    assert np.all(hole.height(x) <= 0.0)
    assert np.all(hole.height(x) >= -height * (1 + 1e-12))


@settings(max_examples=60, deadline=None)
@given(height=positive, length=positive, start=position, u=st.floats(min_value=0.01, max_value=0.99))
def test_bump_slope_matches_finite_difference(height, length, start, u):
    x = np.array([start + u * length])
    step = 1e-5 * length
    for road in (HalfSineBump(height, length, start), CosineBump(height, length, start)):
        fd = (road.height(x + step) - road.height(x - step)) / (2 * step)
        scale = height / length
        np.testing.assert_allclose(road.slope(x), fd, atol=1e-4 * scale)


@settings(max_examples=40, deadline=None)
@given(height=positive, start=position, offset=position)
def test_bump_symmetry(height, start, offset):
    # Both bumps are symmetric about their midpoint.
    length = 2.0
    d = np.array([0.1, 0.35, 0.77])
    for road in (HalfSineBump(height, length, start), CosineBump(height, length, start)):
        mid = start + 1.0
        np.testing.assert_allclose(road.height(mid - d), road.height(mid + d), rtol=1e-9, atol=1e-15)
