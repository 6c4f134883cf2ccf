"""The one-step lookahead: Bellman consistency with the LQR, its prediction against the env, the semi-active task."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401
from suspension_env.controllers import CONTROLLERS, LQR, Lookahead, MissingSignalError, make_controller
from suspension_env.controllers.residual import residual_bases
from suspension_env.evaluation import rollout

QC = "suspension_env/QuarterCar-v0"
STATE = {"mode": "state"}


def _lqr_states(env, seed, steps):
    """Observations of an LQR-driven episode at the given control steps (and the LQR's actions there)."""
    lqr = LQR(env)
    obs, _ = env.reset(seed=seed)
    out = []
    for k in range(max(steps) + 1):
        a, _ = lqr.predict(obs)
        if k in steps:
            out.append((obs.copy(), a.copy()))
        obs, *_ = env.step(a)
    return out


def test_registered_and_usable_as_a_residual_base():
    assert CONTROLLERS["lookahead"] is Lookahead
    assert "lookahead" in residual_bases()


def test_active_lookahead_over_a_fine_grid_chooses_the_lqr_action():
    # Bellman: the discrete LQR's action minimizes the period's cost plus x~' P x~ of the same Riccati solution.
    # The env's reward is the mean over its physics samples, the design's the exact integral: the minimizer
    # differs by O(1 / n_sub) (2.6e-2 in action at the default 10 samples, 2.6e-3 at 100), so 100 samples per
    # period and a grid of spacing 0.01.
    env = gym.make(QC, observation=STATE, physics_dt=1e-4)
    ctrl = Lookahead(env, candidates=201)
    spacing = 2.0 / 200
    states = _lqr_states(env, seed=3, steps=list(range(10, 200, 20)))
    for obs, a_lqr in states:
        assert abs(a_lqr[0]) < 0.9  # not saturated: the unconstrained optimum is inside the grid
        cand, J = ctrl.scores(ctrl.reader.physical(obs[None]))
        grid_best = cand[0, 1 + np.argmin(J[0, 1:]), 0]  # the grid alone, without the LQR's own candidate
        assert abs(grid_best - a_lqr[0]) <= spacing
        assert cand[0, 0, 0] == pytest.approx(a_lqr[0], abs=1e-6)  # the LQR's action is the first candidate


def test_probe_dynamics_with_the_designs_cost_give_the_lqr_action_exactly():
    # Replace the env's sampled reward by the design's stage cost (Van Loan integral) on the probe's predicted
    # end states: the minimizer of the quadratic in the force is then the LQR's action (to round-off).
    env = gym.make(QC, observation=STATE)
    ctrl = Lookahead(env)
    pc = ctrl.design.period_cost()
    F = env.unwrapped.core.config.actuator.max_force
    off = np.linspace(-0.05, 0.05, 5)
    for obs, a_lqr in _lqr_states(env, seed=5, steps=[30, 90, 150]):
        phys = ctrl.reader.physical(obs[None])
        x, zr = ctrl.reader.state(phys, "test")
        x0 = ctrl.design.reduced(x, zr)[0]
        _, x1 = ctrl.simulate(phys, (a_lqr[0] + off)[None, :, None])
        x1t = x1[0] - (zr @ ctrl.G.T)
        f = (a_lqr[0] + off) * F
        J = x0 @ pc.Qxx @ x0 + 2 * (x0 @ pc.Qxf[:, 0]) * f + pc.Qff[0, 0] * f**2 + np.einsum("mi,ij,mj->m", x1t,
                                                                                              ctrl.P, x1t)
        c = np.polyfit(off, J, 2)
        assert -c[1] / (2 * c[0]) == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("actuator", [{"mode": "active"}, {"mode": "semi_active"}])
def test_prediction_equals_the_env_step_where_the_road_is_flat(actuator):
    # a bump (5 cm, 1 m at 10 m/s) sets the car moving; from 0.3 s on the road is flat (0) under the wheel, so
    # the held road is the true one and the prediction of every candidate is what the env does with it
    road = {"kind": "events", "speed_range": [10.0, 10.0],
            "events": [{"type": "half_sine_bump", "height": 0.05, "length": 1.0, "start": 1.0}]}
    env = gym.make(QC, observation=STATE, road=road, warmup=0.0, episode_duration=1.0, actuator=actuator)
    ctrl = Lookahead(env)
    obs, _ = env.reset(seed=0)
    M = ctrl.n_candidates
    moved = 0.0
    for k in range(60):
        phys = ctrl.reader.physical(obs[None])
        cand, _ = ctrl.scores(phys)
        reward, x1 = ctrl.simulate(phys, cand)
        j = k % M  # every candidate in turn
        obs, r, *_ = env.step(cand[0, j].astype(np.float32))
        if k >= 30:
            x_env, zr_env = ctrl.reader.state(ctrl.reader.physical(obs[None]), "test")
            assert np.all(phys[0, ctrl.reader.state_columns[1]] == 0.0) and np.all(zr_env == 0.0)
            # the prediction starts from the observation, rounded to float32: agreement to ~1e-7
            assert r == pytest.approx(reward[0, j], rel=1e-6)
            scale = ctrl.layout.scales[ctrl.reader.state_columns[0] + ctrl.reader.state_columns[2]]
            np.testing.assert_allclose(x1[0, j], x_env[0], rtol=1e-6, atol=1e-6 * scale.max())
            moved = max(moved, float(np.abs(x_env).max()))
    assert moved > 1e-4  # the car was still moving: the comparison is not of a car at rest


@pytest.fixture(scope="module")
def semi_active_returns():
    """The lookahead and the clipped LQR on the same 4 held-out episodes of quarter_semi_active."""
    out = {}
    for name in ("lookahead", "lqr"):
        env = gym.make_vec(QC, num_envs=4, vectorization_mode="vector_entry_point", info_signals=True,
                           config="quarter_semi_active")
        ctrl = make_controller(name, env)
        out[name] = rollout(env, ctrl, 4, seed=200000).returns
        env.close()
    return out


def test_semi_active_lookahead_beats_the_clipped_lqr(semi_active_returns):
    # a scratch study over seeds 200000..200031 found +21 [95 % CI +18, +25]; on these four +5 .. +24 each
    r = semi_active_returns
    assert np.mean(r["lookahead"]) > np.mean(r["lqr"]) + 5.0
    assert np.all(r["lookahead"] > r["lqr"])


def test_semi_active_actions_inside_the_action_space():
    env = gym.make_vec(QC, num_envs=3, vectorization_mode="vector_entry_point", config="quarter_semi_active")
    ctrl = Lookahead(env)
    obs, _ = env.reset(seed=1)
    for _ in range(50):
        a, state = ctrl.predict(obs, state="s")
        assert state == "s" and a.shape == (3, 1) and a.dtype == np.float32
        assert np.all((a >= -1.0) & (a <= 1.0))
        obs, *_ = env.step(a)


def test_bad_arguments_name_the_parameter():
    env = gym.make(QC, observation=STATE)
    for bad in ("9", 9.0, True, None):
        with pytest.raises(TypeError, match="candidates"):
            Lookahead(env, candidates=bad)
    for bad in (1, 0, -3, 10**6):
        with pytest.raises(ValueError, match="candidates"):
            Lookahead(env, candidates=bad)


def test_sensors_observation_raises_like_the_lqr():
    sensors = gym.make(QC)
    with pytest.raises(MissingSignalError, match="observation mode 'state'") as lqr_err:
        LQR(sensors)
    with pytest.raises(MissingSignalError, match="observation mode 'state'") as err:
        Lookahead(sensors)
    assert str(err.value).replace("lookahead control", "LQR") == str(lqr_err.value)


@pytest.mark.parametrize("actuator", [{"lag": 0.01}, {"rate_limit": 20000.0}])
def test_an_actuator_lag_or_rate_limit_is_refused_by_name(actuator):
    """The prediction starts from the last commanded force, which a lag or a rate limit would make wrong."""
    env = gym.make("suspension_env/QuarterCar-v0", observation={"mode": "state"}, actuator=actuator)
    with pytest.raises(ValueError, match="actuator.lag .* actuator.rate_limit"):
        Lookahead(env)
