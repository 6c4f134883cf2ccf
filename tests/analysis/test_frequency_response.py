"""Frequency responses against invariants and closed forms."""

import math
from dataclasses import replace

import numpy as np
import pytest

from suspension_env.analysis import frequency_response
from suspension_env.models import QuarterCarParams


@pytest.mark.parametrize("cs", [0.0, 500.0, 1852.0, 6000.0])
@pytest.mark.parametrize("ks", [12_000.0, 20_000.0, 40_000.0])
def test_wheel_hop_invariant_point(sedan, cs, ks):
    """At w^2 = kt/mu (ct = 0): ms xs'' = kt zr whatever the suspension force, so |a_s / z_r| = kt / ms."""
    p = replace(sedan, cs=cs, ks=ks)
    f_inv = math.sqrt(p.kt / p.mu) / (2 * math.pi)
    h = frequency_response(p, np.array([f_inv]), "body_acceleration")
    assert abs(h[0]) == pytest.approx(p.kt / p.ms, rel=1e-9)


def test_static_transmissibility_is_one(report_half, sedan):
    assert abs(frequency_response(sedan, np.array([1e-4]))[0]) == pytest.approx(1.0, abs=1e-6)
    assert abs(frequency_response(report_half, np.array([1e-4]), speed=5.0)[0]) == pytest.approx(1.0, abs=1e-5)


def test_one_dof_limit_matches_textbook_transmissibility():
    zeta, fn = 0.3, math.sqrt(20_000 / 350) / (2 * math.pi)
    p = QuarterCarParams(ms=350.0, mu=0.2, ks=20_000.0, kt=1e10, cs=2 * zeta * math.sqrt(20_000 * 350))
    f = np.array([0.3, 1.0, fn, 2.0, 5.0])
    r = f / fn
    textbook = np.sqrt((1 + (2 * zeta * r) ** 2) / ((1 - r**2) ** 2 + (2 * zeta * r) ** 2))
    np.testing.assert_allclose(np.abs(frequency_response(p, f)), textbook, rtol=1e-4)


def test_tire_force_and_travel_shapes(report_half):
    f = np.linspace(0.5, 20, 5)
    assert frequency_response(report_half, f, "tire_force", speed=5.0).shape == (5, 2)
    assert frequency_response(report_half, f, "suspension_travel", speed=5.0).shape == (5, 2)


def test_errors_are_named(report_half, sedan):
    with pytest.raises(ValueError, match="speed"):
        frequency_response(report_half, np.array([1.0]))
    with pytest.raises(ValueError, match="output"):
        frequency_response(sedan, np.array([1.0]), "pitch")
    with pytest.raises(ValueError, match="f_hz"):
        frequency_response(sedan, np.array([-1.0]))


def _axle_summed(p):
    from suspension_env.models import HalfCarParams

    return HalfCarParams(ms=p.ms, iy=p.iy, muf=2 * p.muf, mur=2 * p.mur, kf=2 * p.kf, kr=2 * p.kr, cf=2 * p.cf,
                         cr=2 * p.cr, ktf=2 * p.ktf, ktr=2 * p.ktr, ctf=2 * p.ctf, ctr=2 * p.ctr, lf=p.lf, lr=p.lr)


def test_full_car_heave_input_is_the_axle_summed_half_car():
    from suspension_env.models import load_vehicle

    full = load_vehicle("sedan_full")
    half = _axle_summed(full)
    f = np.linspace(0.2, 25.0, 60)
    for out in ("body_displacement", "body_acceleration", "pitch"):
        np.testing.assert_allclose(frequency_response(full, f, out, speed=10.0),
                                   frequency_response(half, f, out, speed=10.0), rtol=1e-9)
    w_full = frequency_response(full, f, "wheel_displacement", speed=10.0)
    np.testing.assert_allclose(w_full[:, [0, 2]], frequency_response(half, f, "wheel_displacement", speed=10.0),
                               rtol=1e-9)
    # identical tracks do not roll the symmetric car
    assert np.max(np.abs(frequency_response(full, f, "roll", speed=10.0))) < 1e-12


def test_full_car_roll_input():
    """Left track +Z, right -Z: at low frequency the body follows the twist rigidly, phi = Z / (t/2)."""
    from suspension_env.models import load_vehicle

    full = load_vehicle("sedan_full")  # tf = tr = 1.55 m
    low = frequency_response(full, np.array([1e-4]), "roll", speed=10.0, road_input="roll")
    assert abs(low[0]) == pytest.approx(2 / 1.55, rel=1e-6)
    f = np.linspace(0.2, 25.0, 40)
    # no heave at the CG and antisymmetric wheels
    assert np.max(np.abs(frequency_response(full, f, speed=10.0, road_input="roll"))) < 1e-12
    w = frequency_response(full, f, "wheel_displacement", speed=10.0, road_input="roll")
    np.testing.assert_allclose(w[:, 1], -w[:, 0], rtol=1e-9)
    # a seat 0.4 m left of the centre line sees y * phi
    seat = frequency_response(full, f, speed=10.0, road_input="roll", point=(0.0, 0.4))
    np.testing.assert_allclose(seat, 0.4 * frequency_response(full, f, "roll", speed=10.0, road_input="roll"),
                               rtol=1e-9)


def test_full_car_frequency_response_errors(report_half):
    from suspension_env.models import load_vehicle

    full = load_vehicle("sedan_full")
    with pytest.raises(ValueError, match="speed"):
        frequency_response(full, np.array([1.0]))
    with pytest.raises(ValueError, match="road_input 'roll' needs left and right road tracks"):
        frequency_response(report_half, np.array([1.0]), speed=5.0, road_input="roll")
    with pytest.raises(ValueError, match="output 'roll': this half car has no 'roll' dof"):
        frequency_response(report_half, np.array([1.0]), "roll", speed=5.0)
    with pytest.raises(ValueError, match="road_input must be one of"):
        frequency_response(full, np.array([1.0]), speed=5.0, road_input="twist")
