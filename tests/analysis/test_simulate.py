"""simulate() and its metrics against hand calculations and the tabulated ISO weighting."""

import math

import numpy as np
import pytest

from suspension_env.analysis import simulate
from suspension_env.models import QuarterCarParams, load_vehicle
from suspension_env.roads import Flat, HalfSineBump, RoadPair, Sine, Step


def test_flat_road_metrics_are_static(sedan, report_half):
    r = simulate(sedan, Flat(), 20.0, 2.0)
    m = r.metrics()
    assert m["weighted_rms"] == 0.0 and m["max_stroke"] == 0.0
    assert m["min_tire_force"][0] == pytest.approx((350 + 50) * 9.80665)  # full share of both masses
    assert m["time_airborne"] == [0.0]
    h = simulate(report_half, Flat(), 5.0, 1.0).metrics()
    # CG at mid-wheelbase: each tire carries half the body plus its wheel
    assert h["min_tire_force"] == pytest.approx([(515.45 / 2 + 23.61) * 9.80665, (515.45 / 2 + 28) * 9.80665])


def test_steady_sine_weighted_rms_matches_textbook_times_iso_table():
    """1-DOF limit (rigid tire, light wheel) on a 4 Hz sine road.

    Body acceleration amplitude = w^2 A T(r) with the textbook base-excitation transmissibility, and
    ISO 2631-1 Table 3 gives Wk(4 Hz) = 0.967, so aw = 0.967 * w^2 A T / sqrt(2).
    """
    zeta, ks, ms = 0.3, 20_000.0, 350.0
    p = QuarterCarParams(ms=ms, mu=0.5, ks=ks, kt=1e10, cs=2 * zeta * math.sqrt(ks * ms))
    f, speed, amp = 4.0, 10.0, 0.005
    r = simulate(p, Sine(amplitude=amp, wavelength=speed / f), speed, 14.0, contact="linear")
    ratio = f / (math.sqrt(ks / ms) / (2 * math.pi))
    T = math.sqrt((1 + (2 * zeta * ratio) ** 2) / ((1 - ratio**2) ** 2 + (2 * zeta * ratio) ** 2))
    w = 2 * math.pi * f
    expected = 0.967 * w**2 * amp * T / math.sqrt(2)
    assert r.metrics(settle=6.0)["weighted_rms"] == pytest.approx(expected, rel=0.01)
    steady = r.body_acceleration[r.t >= 6.0]
    assert np.max(np.abs(steady)) == pytest.approx(w**2 * amp * T, rel=2e-3)


def test_body_point_acceleration_includes_pitch(report_half):
    road = HalfSineBump(height=0.05, length=1.0, start=2.0)
    cg = simulate(report_half, road, 5.0, 2.0)
    seat = simulate(report_half, road, 5.0, 2.0, point=0.8)
    np.testing.assert_allclose(seat.body_acceleration, cg.body_acceleration - 0.8 * cg.pitch_acceleration, atol=1e-9)
    # rear axle point: zs + lr*theta
    rear = simulate(report_half, road, 5.0, 2.0, point=-1.25)
    np.testing.assert_allclose(rear.body_displacement, cg.x[:, 0] + 1.25 * cg.pitch, atol=1e-12)


def test_rear_wheel_follows_front_by_the_wheelbase(report_half):
    road = HalfSineBump(height=0.05, length=1.0, start=2.0)
    r = simulate(report_half, road, 5.0, 2.0)
    delay = int(round(2.5 / 5.0 / r.dt))
    np.testing.assert_allclose(r.zr[delay:, 1], r.zr[:-delay, 0], atol=1e-12)


def test_bad_arguments_are_named(sedan):
    with pytest.raises(ValueError, match="speed"):
        simulate(sedan, Flat(), -1.0, 1.0)
    with pytest.raises(ValueError, match="duration"):
        simulate(sedan, Flat(), 1.0, float("nan"))
    with pytest.raises(ValueError, match=r"point .*within the quarter car's corners"):
        simulate(sedan, Flat(), 1.0, 1.0, point=0.5)
    with pytest.raises(TypeError, match="road must be a suspension_env.roads.Road or RoadPair"):
        simulate(sedan, "bump", 1.0, 1.0)
    with pytest.raises(TypeError, match="speed must be a real number"):
        simulate(sedan, Flat(), "fast", 1.0)


def test_settle_measures_every_run_metric_from_then_on(sedan):
    # a 50 mm road step at 0.5 s; 6 s later the car stands still on the raised road again
    from suspension_env.roads import Step

    r = simulate(sedan, Step(0.05, start=5.0), 10.0, 8.0)
    whole, tail = r.metrics(), r.metrics(settle=6.5)
    assert whole["max_stroke"] > 0.02  # the step compresses the suspension by centimetres
    assert tail["max_stroke"] < 1e-4 and tail["peak_body_acceleration"] < 1e-2
    static = (sedan.ms + sedan.mu) * sedan.g  # N on the tire at rest, by hand
    assert tail["min_tire_force"][0] == pytest.approx(static, rel=1e-4)
    assert tail["max_tire_force"][0] == pytest.approx(static, rel=1e-4)
    with pytest.raises(ValueError, match=r"settle must be a time in s within the run \[0, 8\)"):
        r.metrics(settle=9.0)


def test_dofs_are_read_by_name_and_missing_ones_say_so(sedan, report_half):
    q = simulate(sedan, Flat(), 5.0, 0.1)
    np.testing.assert_array_equal(q.heave, q.x[:, 0])
    with pytest.raises(AttributeError, match=r"this quarter car has no 'pitch' dof; its dofs are \('heave',\)"):
        q.pitch  # noqa: B018
    assert not hasattr(q, "roll_rate")
    h = simulate(report_half, Flat(), 5.0, 0.1)
    assert h.dofs == ("heave", "pitch") and h.corner_names == ("front", "rear")
    np.testing.assert_array_equal(h.pitch_rate, h.x[:, 5])  # states: zs, theta, two wheels, then the rates
    with pytest.raises(AttributeError, match="this half car has no 'roll' dof"):
        h.roll_acceleration  # noqa: B018
    with pytest.raises(ValueError, match="has no 'roll' dof"):
        h.dof("roll")


def test_full_car_wheels_read_their_own_track_at_their_own_position():
    """A bump on the left track only: the left wheels meet it, the front first, the rear a wheelbase later."""
    p = load_vehicle("sedan_full")  # lf + lr = 1.25 + 1.45 = 2.70 m
    bump = HalfSineBump(height=0.03, length=0.5, start=1.0)
    r = simulate(p, RoadPair(bump, Flat()), 5.0, 1.5)
    assert r.corner_names == ("front_left", "front_right", "rear_left", "rear_right")
    np.testing.assert_array_equal(r.zr[:, 1], 0.0)
    np.testing.assert_array_equal(r.zr[:, 3], 0.0)
    t = r.t
    np.testing.assert_allclose(r.zr[:, 0], bump.height(5.0 * t), rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.zr[:, 2], bump.height(5.0 * t - 2.70), rtol=0, atol=1e-15)
    # left side up: roll is positive right side down, so the body rolls positive
    assert r.roll.max() > 0 and r.roll.max() > -r.roll.min()
    assert "max_roll" in r.metrics() and "max_roll_rate" in r.metrics()
    cols = r.to_columns()
    assert {"roll_rad", "roll_rate_rad_s", "tire_force_front_left_N", "travel_rear_right_m"} <= set(cols)


def test_full_car_body_point_off_the_centre_line():
    """The body point (x, y) moves by zs - x*theta + y*phi (params.py's conventions)."""
    p = load_vehicle("sedan_full")
    road = RoadPair(HalfSineBump(height=0.03, length=0.5, start=1.0), Step(0.01, start=2.0))
    cg = simulate(p, road, 5.0, 1.5)
    seat = simulate(p, road, 5.0, 1.5, point=(0.4, 0.35))
    np.testing.assert_allclose(seat.body_displacement, cg.heave - 0.4 * cg.pitch + 0.35 * cg.roll, rtol=0, atol=1e-15)
    np.testing.assert_allclose(seat.body_acceleration,
                               cg.heave_acceleration - 0.4 * cg.pitch_acceleration + 0.35 * cg.roll_acceleration,
                               rtol=0, atol=1e-12)
    assert (seat.point.x, seat.point.y) == (0.4, 0.35)
    with pytest.raises(ValueError, match=r"point .*y \(m left of the CG\) in \[-0.775, 0.775\]"):
        simulate(p, road, 5.0, 0.1, point=(0.0, 0.8))  # outside the 1.55 m track
