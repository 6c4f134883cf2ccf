"""The solve_ivp reference (its own equations of motion) against invariants and the frequency response."""

import math

import numpy as np
import pytest

from suspension_env.analysis import frequency_response
from suspension_env.analysis.reference import reference_solution
from suspension_env.models import HalfCarParams, load_vehicle
from suspension_env.roads import HalfSineBump, RoadPair, Sine


def test_symmetric_full_car_reference_is_the_axle_summed_half_car():
    """Both axles lift off; the two wheels of an axle leave and land together (simultaneous events)."""
    p = load_vehicle("sedan_full")
    half = HalfCarParams(ms=p.ms, iy=p.iy, muf=2 * p.muf, mur=2 * p.mur, kf=2 * p.kf, kr=2 * p.kr, cf=2 * p.cf,
                         cr=2 * p.cr, ktf=2 * p.ktf, ktr=2 * p.ktr, lf=p.lf, lr=p.lr)
    bump = HalfSineBump(height=0.10, length=1.0, start=2.0)
    t = np.arange(0.0, 2.0, 1e-3)
    full_ref = reference_solution(p, RoadPair(bump, bump), 10.0, t)
    half_ref = reference_solution(half, bump, 10.0, t)
    on = ((full_ref.pattern[:, None] >> np.arange(4)) & 1).astype(bool)
    np.testing.assert_array_equal(on[:, 0], on[:, 1])
    np.testing.assert_array_equal(on[:, 2], on[:, 3])
    assert not on.all()
    half_on = ((half_ref.pattern[:, None] >> np.arange(2)) & 1).astype(bool)
    np.testing.assert_array_equal(on[:, [0, 2]], half_on)
    x, xh = full_ref.x, half_ref.x
    assert np.max(np.abs(x[:, 2])) < 1e-12  # no roll
    for full_col, half_col in ((0, 0), (1, 1), (3, 2), (4, 2), (5, 3), (6, 3)):  # zs, theta, wheels
        scale = np.max(np.abs(xh[:, half_col]))
        assert np.max(np.abs(x[:, full_col] - xh[:, half_col])) < 1e-7 * scale


def test_full_car_reference_steady_roll_matches_the_frequency_response():
    """A 2 Hz sine, in antiphase on the two tracks (linear contact): after the transient the roll angle is
    Im(A H e^{j w t}) with H the roll response to a roll-like road input."""
    p = load_vehicle("sedan_full")
    speed, f, amp = 10.0, 2.0, 0.01
    left = Sine(amplitude=amp, wavelength=speed / f)
    right = Sine(amplitude=amp, wavelength=speed / f, phase=math.pi)
    t = np.arange(0.0, 6.0, 2e-3)
    ref = reference_solution(p, RoadPair(left, right), speed, t, contact="linear")
    H = frequency_response(p, np.array([f]), "roll", speed=speed, road_input="roll")[0]
    late = t >= 5.0
    expected = np.imag(amp * H * np.exp(2j * math.pi * f * t[late]))
    np.testing.assert_allclose(ref.x[late, 2], expected, rtol=0, atol=1e-5 * amp * abs(H))  # measured 1.6e-6


def test_reference_refuses_what_it_does_not_model(sedan):
    from dataclasses import replace

    from suspension_env.models import BumpStops

    with pytest.raises(ValueError, match="linear suspensions only"):
        reference_solution(replace(sedan, bump_stops=BumpStops(0.05, 0.05, 1e6)), HalfSineBump(0.05, 1.0), 5.0,
                           np.arange(0, 1, 1e-3))
    with pytest.raises(TypeError, match="road must be"):
        reference_solution(sedan, "bump", 5.0, np.arange(0, 1, 1e-3))
