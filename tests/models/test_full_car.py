"""The 7-DOF full car against invariants that hold exactly and an independent solve_ivp reference.

* A left-right symmetric car on identical tracks cannot roll, and its symmetric motion is that of the
  half car with the axle-summed parameters (two corners per axle become one of twice the rates and
  masses): the same heave, pitch and wheel motions, the same bounce, pitch and axle-hop modes.
* A bump under the left wheels only (roll excited, a left wheel lifts off) agrees with scipy's
  solve_ivp on equations of motion written independently of the stepper.
* The static roll stiffness of the anti-roll-bar car is the hand value
  sum over axles of (k t^2/2 + karb t^2) in series with the tires' kt t^2/2.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from suspension_env.analysis import modes, simulate
from suspension_env.analysis.reference import reference_solution
from suspension_env.models import FullCarParams, HalfCarParams, build_model, describe, load_vehicle
from suspension_env.roads import Flat, HalfSineBump, RoadPair

SPEED = 36 / 3.6  # m/s
BUMP = HalfSineBump(height=0.10, length=1.0, start=2.0)  # 10 cm: every wheel leaves the road after it


@pytest.fixture(scope="module")
def full() -> FullCarParams:
    return load_vehicle("sedan_full")


def axle_summed_half_car(p: FullCarParams) -> HalfCarParams:
    """The half car whose axles are the full car's two corners of that axle, side by side."""
    return HalfCarParams(
        ms=p.ms, iy=p.iy, muf=2 * p.muf, mur=2 * p.mur, kf=2 * p.kf, kr=2 * p.kr, cf=2 * p.cf, cr=2 * p.cr,
        ktf=2 * p.ktf, ktr=2 * p.ktr, ctf=2 * p.ctf, ctr=2 * p.ctr, lf=p.lf, lr=p.lr, g=p.g,
    )


@pytest.fixture(scope="module")
def symmetric_runs(full):
    car = simulate(full, RoadPair(BUMP, BUMP), SPEED, 3.0)
    half = simulate(axle_summed_half_car(full), BUMP, SPEED, 3.0)
    return car, half


def test_the_preset_is_left_right_symmetric(full):
    v = describe(full)
    assert v.dofs == ("heave", "pitch", "roll")
    assert v.corner_names == ("front_left", "front_right", "rear_left", "rear_right")
    assert v.tracks == ("left", "right", "left", "right")
    loads = v.static_loads
    assert loads[0] == loads[1] and loads[2] == loads[3]
    # by hand: (1400 * 1.45 / 2.70 / 2 + 50) * 9.80665 = 4176.9 N front, (1400 * 1.25 / 2.70 / 2 + 50) * g rear
    assert loads[0] == pytest.approx((1400 * 1.45 / 2.70 / 2 + 50) * 9.80665, rel=1e-12)
    assert loads[2] == pytest.approx((1400 * 1.25 / 2.70 / 2 + 50) * 9.80665, rel=1e-12)


def test_symmetric_car_on_identical_tracks_does_not_roll(symmetric_runs):
    car, _ = symmetric_runs
    assert np.any(~car.contact_flags)  # the bump is high enough for the wheels to lift off
    assert np.max(np.abs(car.roll)) <= 1e-12
    assert np.max(np.abs(car.roll_rate)) <= 1e-12
    assert np.max(np.abs(car.roll_acceleration)) <= 1e-12
    # and the left and right wheels move together
    np.testing.assert_allclose(car.wheel_displacement[:, 0], car.wheel_displacement[:, 1], rtol=0, atol=1e-14)
    np.testing.assert_allclose(car.wheel_displacement[:, 2], car.wheel_displacement[:, 3], rtol=0, atol=1e-14)


def test_symmetric_car_is_the_axle_summed_half_car(symmetric_runs):
    car, half = symmetric_runs
    assert np.any(~half.contact_flags[:, 0]) and np.any(~half.contact_flags[:, 1])  # both axles lift off
    # the contact events happen at the same instants
    front = car.contact_flags[:, 0] & car.contact_flags[:, 1]
    rear = car.contact_flags[:, 2] & car.contact_flags[:, 3]
    np.testing.assert_array_equal(front, half.contact_flags[:, 0])
    np.testing.assert_array_equal(rear, half.contact_flags[:, 1])

    def close(a: np.ndarray, b: np.ndarray) -> None:
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(b))

    close(car.heave, half.heave)
    close(car.pitch, half.pitch)
    close(car.heave_acceleration, half.heave_acceleration)
    close(car.pitch_acceleration, half.pitch_acceleration)
    for corner, axle in ((0, 0), (1, 0), (2, 1), (3, 1)):
        close(car.wheel_displacement[:, corner], half.wheel_displacement[:, axle])
        close(car.travel[:, corner], half.travel[:, axle])
        # each of the two tires carries half of the axle's force
        close(2 * car.tire_force[:, corner], half.tire_force[:, axle])


def test_full_car_modes_contain_the_half_car_modes(full):
    by_name = {m.name: m for m in modes(full)}
    assert set(by_name) == {"bounce", "pitch", "roll", "front axle hop", "front axle tramp", "rear axle hop",
                            "rear axle tramp"}
    half = {m.name: m for m in modes(axle_summed_half_car(full))}
    for half_name, full_name in (("bounce", "bounce"), ("pitch", "pitch"), ("front hop", "front axle hop"),
                                 ("rear hop", "rear axle hop")):
        assert by_name[full_name].natural_frequency == pytest.approx(half[half_name].natural_frequency, rel=1e-9)
        assert by_name[full_name].damping_ratio == pytest.approx(half[half_name].damping_ratio, rel=1e-9)
        # the symmetric modes hold no roll and no antiphase wheel motion
        assert by_name[full_name].shape[2] < 1e-20
    # the antisymmetric ones are roll, and the wheels in antiphase stiffened by the anti-roll bars
    assert by_name["roll"].shape[2] > 0.9
    for axle in ("front", "rear"):
        assert by_name[f"{axle} axle tramp"].natural_frequency > by_name[f"{axle} axle hop"].natural_frequency


def test_one_sided_bump_agrees_with_solve_ivp(full):
    """Bump under the left wheels only; the measures of benchmarks/accuracy.py, plus roll, within 0.2 %."""
    road = RoadPair(HalfSineBump(height=0.08, length=1.0, start=2.0), Flat())
    r = simulate(full, road, SPEED, 3.0, dt=1e-3, contact="one_sided")
    ref = reference_solution(full, road, SPEED, r.t, contact="one_sided")
    off = ~r.contact_flags
    assert off[:, 0].any() and not off[:, 1].any()  # the front left wheel lifts off, the right ones do not
    n = r.x.shape[1] // 2
    roll = describe(full).dof_index("roll")

    def rel(a: float, b: float) -> float:
        return abs(a - b) / abs(b)

    errors = {
        "peak body acceleration (CG)": rel(np.abs(r.xdot[:, n]).max(), np.abs(ref.xdot[:, n]).max()),
        "peak tire force (worst corner)": float(np.max(np.abs(r.tire_force.max(0) - ref.tire_force.max(0))
                                                       / ref.tire_force.max(0))),
        "rms body displacement": rel(np.sqrt(np.mean(r.x[:, 0] ** 2)), np.sqrt(np.mean(ref.x[:, 0] ** 2))),
        "peak roll acceleration": rel(np.abs(r.xdot[:, n + roll]).max(), np.abs(ref.xdot[:, n + roll]).max()),
        "rms roll": rel(np.sqrt(np.mean(r.x[:, roll] ** 2)), np.sqrt(np.mean(ref.x[:, roll] ** 2))),
    }
    assert max(errors.values()) <= 2e-3, errors
    assert np.sum(r.pattern != ref.pattern) <= 8  # switch times agree to a couple of samples each


def roll_stiffness(p: FullCarParams) -> float:
    """M / phi for a static roll moment M on the body (every tire on the road), N*m/rad."""
    model = build_model(p)
    K, _ = model.stiffness_damping(model.full_contact)
    f = np.zeros(model.n_dof)
    roll = model.body_dofs.index("roll")
    f[roll] = 1000.0  # N*m
    q = np.linalg.solve(K, f)
    return f[roll] / q[roll]


def test_anti_roll_bar_sign_convention(full):
    """params.py: the bar's force karb*(s_left - s_right) compresses the left corner, extends the right."""
    model = build_model(full)
    K, _ = model.stiffness_damping(model.full_contact)
    d = 0.01  # m: the front left wheel 1 cm down, all else at rest, so s_left = +d, s_right = 0
    q = np.zeros(model.n_dof)
    q[3] = -d
    force = -K @ q  # generalized forces
    # right wheel: the bar extends its corner, pushing the wheel down with karb_f * d
    assert force[4] == pytest.approx(-full.karb_f * d, rel=1e-12)
    # left wheel: its spring and the bar pull it up, and the compressed tire pushes it up
    assert force[3] == pytest.approx((full.kf + full.karb_f + full.ktf) * d, rel=1e-12)
    # body roll moment: left corner pulled down at +tf/2, right corner pushed up at -tf/2
    assert force[2] == pytest.approx(-(full.tf / 2) * (full.kf + 2 * full.karb_f) * d, rel=1e-12)


def test_static_roll_stiffness_is_the_hand_value(full):
    p = full
    # stiff tires: springs and bars alone, kf tf^2/2 + kr tr^2/2 + karb_f tf^2 + karb_r tr^2
    hand = p.kf * p.tf**2 / 2 + p.kr * p.tr**2 / 2 + p.karb_f * p.tf**2 + p.karb_r * p.tr**2
    assert hand == pytest.approx(81_685.0, rel=1e-12)  # by hand: 24 025 + 24 025 + 24 025 + 9 610 N*m/rad
    stiff = FullCarParams(**{**vars(p), "ktf": 1e13, "ktr": 1e13})
    assert roll_stiffness(stiff) == pytest.approx(hand, rel=1e-7)
    # real tires: each axle's springs and bar in series with its tires, kt t^2 / 2
    total = 0.0
    for k, karb, kt, t in ((p.kf, p.karb_f, p.ktf, p.tf), (p.kr, p.karb_r, p.ktr, p.tr)):
        springs, tires = k * t**2 / 2 + karb * t**2, kt * t**2 / 2
        total += springs * tires / (springs + tires)
    assert roll_stiffness(p) == pytest.approx(total, rel=1e-12)
    # and without bars the roll stiffness is the springs' alone (in series with the tires)
    bare = FullCarParams(**{**vars(p), "karb_f": 0.0, "karb_r": 0.0})
    springs_only = sum(k * t**2 / 2 * (kt * t**2 / 2) / (k * t**2 / 2 + kt * t**2 / 2)
                       for k, kt, t in ((p.kf, p.ktf, p.tf), (p.kr, p.ktr, p.tr)))
    assert roll_stiffness(bare) == pytest.approx(springs_only, rel=1e-12)
    assert math.isfinite(total)
