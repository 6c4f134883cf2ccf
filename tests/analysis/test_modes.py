"""Modal analysis against closed-form hand calculations."""

import math
from dataclasses import replace

import numpy as np
import pytest

from suspension_env.analysis import approximate_frequencies, modes
from suspension_env.models import HalfCarParams, QuarterCarParams


def undamped_2dof(ms, mu, ks, kt):
    """Roots of ms mu w^4 - (ms (ks + kt) + mu ks) w^2 + ks kt = 0 (det(K - w^2 M) = 0), in Hz."""
    a, b, c = ms * mu, -(ms * (ks + kt) + mu * ks), ks * kt
    disc = math.sqrt(b * b - 4 * a * c)
    return [math.sqrt((-b - disc) / (2 * a)) / (2 * math.pi), math.sqrt((-b + disc) / (2 * a)) / (2 * math.pi)]


def test_undamped_quarter_car_frequencies(sedan):
    p = replace(sedan, cs=0.0)
    body, hop = modes(p)
    f1, f2 = undamped_2dof(350, 50, 20_000, 180_000)
    assert (body.name, hop.name) == ("body bounce", "wheel hop")
    assert body.natural_frequency == pytest.approx(f1, rel=1e-9)
    assert hop.natural_frequency == pytest.approx(f2, rel=1e-9)
    assert body.damping_ratio == pytest.approx(0.0, abs=1e-9)
    # by hand: w^2 = (7.1e7 -+ 6.920e7) / 35000 = 51.3, 4006 s^-2 -> 1.140 Hz, 10.07 Hz (the page: 2.1, 9.8)
    assert f1 == pytest.approx(1.140, abs=1e-3) and f2 == pytest.approx(10.07, abs=1e-2)


def test_one_dof_limit_gives_classic_damping_ratio():
    """A rigid, light wheel: the body mode is the 1-DOF oscillator sqrt(ks/ms), zeta = c / (2 sqrt(ks ms))."""
    p = QuarterCarParams(ms=350.0, mu=0.5, ks=20_000.0, kt=1e9, cs=1852.026)
    body = modes(p)[0]
    assert body.natural_frequency == pytest.approx(math.sqrt(20_000 / 350) / (2 * math.pi), rel=1e-4)
    assert body.damping_ratio == pytest.approx(0.35, rel=1e-4)
    assert body.damped_frequency == pytest.approx(body.natural_frequency * math.sqrt(1 - 0.35**2), rel=1e-4)


def test_overdamped_body_mode_reported():
    p = QuarterCarParams(ms=350.0, mu=0.5, ks=20_000.0, kt=1e9, cs=2 * 2.0 * math.sqrt(20_000 * 350))
    body = modes(p)[0]
    assert body.damping_ratio == pytest.approx(2.0, rel=1e-3)
    assert body.damped_frequency == 0.0


def test_symmetric_half_car_decouples_into_bounce_and_pitch():
    """lf = lr, identical axles: bounce is a quarter car with ms/2 per corner, pitch one with iy/(2 l^2)."""
    arm, ms, iy, mu, k, kt = 1.3, 1000.0, 1500.0, 40.0, 25_000.0, 200_000.0
    p = HalfCarParams(ms=ms, iy=iy, muf=mu, mur=mu, kf=k, kr=k, cf=0.0, cr=0.0, ktf=kt, ktr=kt, lf=arm, lr=arm)
    by_name = {m.name: m for m in modes(p)}
    fb = undamped_2dof(ms / 2, mu, k, kt)
    fp = undamped_2dof(iy / (2 * arm * arm), mu, k, kt)
    assert by_name["bounce"].natural_frequency == pytest.approx(fb[0], rel=1e-9)
    assert by_name["pitch"].natural_frequency == pytest.approx(fp[0], rel=1e-9)
    hops = sorted([by_name["front hop"].natural_frequency, by_name["rear hop"].natural_frequency])
    np.testing.assert_allclose(hops, sorted([fb[1], fp[1]]), rtol=1e-9)


def test_report_half_car_has_four_named_modes(report_half):
    names = sorted(m.name for m in modes(report_half))
    assert names == ["bounce", "front hop", "pitch", "rear hop"]


def test_approximations_are_the_one_line_formulas(sedan):
    a = approximate_frequencies(sedan)
    assert a["body_sqrt_ks_over_ms"] == pytest.approx(1.2031, abs=1e-4)  # sqrt(20000/350)/2pi
    assert a["wheel_hop_sqrt_ks_plus_kt_over_mu"] == pytest.approx(10.066, abs=1e-3)  # sqrt(200000/50)/2pi
    assert a["damping_ratio_1dof"] == pytest.approx(0.35, rel=1e-5)


def test_full_car_modes_are_named_from_its_dofs_and_axles():
    from suspension_env.analysis import mode_names
    from suspension_env.models import load_vehicle

    p = load_vehicle("sedan_full")
    assert mode_names(p) == ("bounce", "pitch", "roll", "front axle hop", "front axle tramp", "rear axle hop",
                             "rear axle tramp")
    assert sorted(m.name for m in modes(p)) == sorted(mode_names(p))
    q = QuarterCarParams(ms=350.0, mu=50.0, ks=20_000.0, kt=180_000.0, cs=0.0)
    assert mode_names(q) == ("body bounce", "wheel hop")


def test_roll_mode_one_dof_limit():
    """Rigid tires, light wheels, no damping: the roll mode is sqrt(K_roll / ix) with the hand roll stiffness
    K_roll = kf tf^2/2 + kr tr^2/2 + karb_f tf^2 + karb_r tr^2."""
    from suspension_env.models import FullCarParams

    p = FullCarParams(ms=1400.0, ix=550.0, iy=2537.5, muf=0.05, mur=0.05, kf=20_000.0, kr=22_000.0, cf=0.0, cr=0.0,
                      ktf=1e10, ktr=1e10, lf=1.25, lr=1.45, tf=1.55, tr=1.50, karb_f=10_000.0, karb_r=4_000.0)
    k_roll = 20_000 * 1.55**2 / 2 + 22_000 * 1.50**2 / 2 + 10_000 * 1.55**2 + 4_000 * 1.50**2
    by_name = {m.name: m for m in modes(p)}
    assert by_name["roll"].natural_frequency == pytest.approx(math.sqrt(k_roll / 550.0) / (2 * math.pi), rel=1e-5)
    assert by_name["roll"].damping_ratio == pytest.approx(0.0, abs=1e-9)


def test_full_car_approximations_by_hand():
    from suspension_env.models import load_vehicle

    a = approximate_frequencies(load_vehicle("sedan_full"))
    two_pi = 2 * math.pi
    assert a["front_hop"] == pytest.approx(math.sqrt((20_000 + 180_000) / 50) / two_pi, rel=1e-12)
    # antiphase wheels twist the bar: (k + kt + 2 karb) / mu per wheel
    assert a["front_tramp"] == pytest.approx(math.sqrt((20_000 + 180_000 + 2 * 10_000) / 50) / two_pi, rel=1e-12)
    assert a["rear_tramp"] == pytest.approx(math.sqrt((20_000 + 180_000 + 2 * 4_000) / 50) / two_pi, rel=1e-12)
    # the front corner carries 1400 * 1.45 / 2.70 / 2 kg of body
    msf = 1400 * 1.45 / 2.70 / 2
    assert a["front_body_ride_rate"] == pytest.approx(
        math.sqrt(20_000 * 180_000 / 200_000 / msf) / two_pi, rel=1e-12)
    assert a["front_damping_ratio_1dof"] == pytest.approx(1852 / (2 * math.sqrt(20_000 * msf)), rel=1e-12)
    t2 = 1.55**2
    k_front = (20_000 * t2 / 2 + 10_000 * t2) * (180_000 * t2 / 2) / (20_000 * t2 / 2 + 10_000 * t2 + 180_000 * t2 / 2)
    k_rear = (20_000 * t2 / 2 + 4_000 * t2) * (180_000 * t2 / 2) / (20_000 * t2 / 2 + 4_000 * t2 + 180_000 * t2 / 2)
    assert a["roll_ride_rate"] == pytest.approx(math.sqrt((k_front + k_rear) / 550) / two_pi, rel=1e-12)


def test_half_car_approximation_keys_are_unchanged(report_half):
    assert list(approximate_frequencies(report_half)) == [
        "front_body_ride_rate", "rear_body_ride_rate", "front_hop", "rear_hop", "front_damping_ratio_1dof",
        "rear_damping_ratio_1dof"]
