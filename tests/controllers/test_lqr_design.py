"""The LQR tools against closed forms, and the design model against the environment itself."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401
from suspension_env.controllers import LQR, PreviewLQR, discretize, lqr_continuous, lqr_design, lqr_discrete, van_loan
from suspension_env.envs.config import RewardConfig
from suspension_env.models import load_vehicle


def test_van_loan_cost_of_an_integrator_matches_the_hand_integral():
    # x' = u held over T: x(t) = x0 + t u; int_0^T q x^2 + r u^2 dt = qT x0^2 + qT^2 x0 u + (qT^3/3 + rT) u^2
    q, r, T = 3.0, 0.5, 0.2
    Ad, Bd, Qd, Rd, Nd = discretize(np.zeros((1, 1)), np.ones((1, 1)), np.array([[q]]), np.array([[r]]), None, T)
    assert Ad[0, 0] == pytest.approx(1.0)
    assert Bd[0, 0] == pytest.approx(T)
    assert Qd[0, 0] == pytest.approx(q * T)
    assert Nd[0, 0] == pytest.approx(q * T**2 / 2)
    assert Rd[0, 0] == pytest.approx(q * T**3 / 3 + r * T)


def test_van_loan_of_a_decaying_state():
    # x' = -a x: int_0^T e^{-2at} dt = (1 - e^{-2aT}) / (2a)
    a, T = 2.0, 0.7
    phi, Qd = van_loan(np.array([[-a]]), np.array([[1.0]]), T)
    assert phi[0, 0] == pytest.approx(math.exp(-a * T))
    assert Qd[0, 0] == pytest.approx((1 - math.exp(-2 * a * T)) / (2 * a))


def test_scalar_discrete_lqr_is_the_golden_ratio():
    # x+ = x + u, cost x^2 + u^2: p^2 - p - 1 = 0, p = (1 + sqrt 5)/2, K = p / (1 + p) = 1/p
    K, P = lqr_discrete(np.eye(1), np.eye(1), np.eye(1), np.eye(1))
    phi = (1 + math.sqrt(5)) / 2
    assert P[0, 0] == pytest.approx(phi)
    assert K[0, 0] == pytest.approx(1 / phi)


def test_double_integrator_continuous_lqr_closed_form():
    # x'' = u, cost x^2 + u^2: K = [1, sqrt 2]
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    K, _ = lqr_continuous(A, B, np.diag([1.0, 0.0]), np.eye(1))
    np.testing.assert_allclose(K, [[1.0, math.sqrt(2.0)]], rtol=1e-9)


@pytest.mark.parametrize("vehicle", ["sedan_quarter", "service_vehicle_half"])
def test_discrete_design_tends_to_the_continuous_one(vehicle):
    params = load_vehicle(vehicle)
    reward = RewardConfig(effort=0.1)
    Kc = lqr_design(params, reward, discrete=False).K
    Kd = lqr_design(params, reward, period=1e-5).K
    assert np.abs(Kd - Kc).max() < 0.01 * np.abs(Kc).max()


def test_continuous_design_needs_an_effort_weight():
    with pytest.raises(ValueError, match="effort"):
        lqr_design(load_vehicle("sedan_quarter"), RewardConfig(effort=0.0), discrete=False)


def test_a_design_that_overflows_says_so():
    # a 1 g sprung mass on a 20 N/mm spring: body mode sqrt(2e7)/(2 pi) = 712 Hz, 7 periods per 10 ms step;
    # the cost integrated over the period overflows and the design says why instead of a solver's NaN error
    tiny = load_vehicle(load_vehicle("sedan_quarter"), {"ms": 1e-3})
    with pytest.raises(ValueError, match=r"LQR design: .* overflows for this vehicle \(fastest mode"):
        lqr_design(tiny, RewardConfig(), period=0.01)


def test_the_road_height_gain_moves_the_car_rigidly():
    # a raised road with the car raised with it (static equilibrium) needs no force
    d = lqr_design(load_vehicle("service_vehicle_half"))
    zr = np.array([[0.03, -0.02]])
    x = zr @ d.G.T
    np.testing.assert_allclose(d.force(x, zr), 0.0, atol=1e-9)
    K_road = d.gain_with_road
    xr = np.concatenate([x + 0.01, zr], axis=1)
    np.testing.assert_allclose(-xr @ K_road.T, d.force(x + 0.01, zr), rtol=1e-12)


def test_comfort_weight_only_changes_the_comfort_rows():
    out = lqr_design(load_vehicle("sedan_quarter"), RewardConfig(comfort=2.0, tire_load=3.0, travel=5.0, effort=7.0)).outputs
    assert dict(zip(out.names, out.weights, strict=True)) == {"comfort": 2.0, "tire_load": 3.0, "travel": 5.0,
                                                               "effort": 7.0}
    # tire load per unit wheel displacement: -kt / static load
    p = load_vehicle("sedan_quarter")
    assert out.C[1, 1] == pytest.approx(-p.kt / ((p.ms + p.mu) * p.g))


@pytest.mark.parametrize("env_id", ["suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0"])
def test_state_reconstruction_and_design_model_match_the_env(env_id):
    # at control period = physics step the road is linear over a period, so the design's discrete model is exact
    env = gym.make(env_id, observation={"mode": "state"}, control_period=0.001, warmup=0.3, episode_duration=0.3)
    ctrl = LQR(env)
    d = ctrl.design
    core = env.unwrapped.core
    Ad, Bd, Ed = d.discrete_model()
    obs, _ = env.reset(seed=3)
    rng = np.random.default_rng(0)
    x_prev = zr_prev = f_prev = None
    scale = env.unwrapped.config.actuator.max_force
    for _ in range(150):
        x, zr = ctrl.reader.state(ctrl.reader.physical(obs[None]), "test")
        np.testing.assert_allclose(  # car + filter states, in the env's order
            x[0], core.z[0], rtol=1e-6, atol=1e-7,
            err_msg="the state read by observation_names differs from core.z: are the 'state' channels in the order "
                    f"of observation_names {env.unwrapped.observation_names}?")
        if x_prev is not None:
            pred = Ad @ d.reduced(x_prev, zr_prev)[0] + Bd @ f_prev + Ed @ (zr - zr_prev)[0]
            np.testing.assert_allclose(pred, d.reduced(x, zr)[0], rtol=1e-5, atol=1e-6)
        a = rng.uniform(-0.3, 0.3, size=core.nc)
        x_prev, zr_prev, f_prev = x, zr, a * scale
        obs, *_ = env.step(a.astype(np.float32))


def test_preview_lqr_reads_the_road_increments_ahead():
    T, V = 0.01, 20.0
    env = gym.make("suspension_env/QuarterCar-v0", observation={"mode": "state", "preview": [0.2, 0.4, 0.6]},
                   warmup=0.2, episode_duration=0.5)
    ctrl = PreviewLQR(env)
    assert ctrl.design.preview_steps == 3  # 0.6 m / (20 m/s * 10 ms)
    obs, _ = env.reset(seed=1)
    phys = ctrl.reader.physical(obs[None])
    _, zr = ctrl.reader.state(phys, "test")
    ahead = ctrl.reader.preview(phys, "test")[0, 0]
    heights = np.concatenate([zr[0], ahead])
    np.testing.assert_allclose(ctrl.road_increments(phys)[0], np.diff(heights), atol=1e-12)
    assert V * T == pytest.approx(0.2)
