"""The linear QP MPC (OSQP, :mod:`suspension_env.controllers.mpc_qp`; the package's ``mpc`` before the sampling MPC):
the LQR where nothing binds, its limits in the env's own physics, batches, errors."""

from __future__ import annotations

import sys

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401
from suspension_env.controllers import LQR, MissingSignalError, Passive, PreviewLQR, discretize
from suspension_env.controllers.mpc_qp import FORMULATIONS, prediction
from suspension_env.controllers.mpc_qp import LinearMPC as MPC
from suspension_env.controllers.mpc_qp import PreviewLinearMPC as PreviewMPC

QC, HC, FC = "suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0", "suspension_env/FullCar-v0"
STOPS = {"bump_stops": {"compression": 0.06, "extension": 0.06, "stiffness": 2e5}}  # +-60 mm, as quarter_severe
PREVIEW = [0.25 * i for i in range(1, 9)]  # m


def batch_obs(env_id, n=4, seed=0, **kw):
    """Observations of ``n`` envs on class C roads after their warm-up (small states: nothing binds)."""
    env = gym.make_vec(env_id, info_signals=True, num_envs=n, vectorization_mode="vector_entry_point", **kw)
    obs, _ = env.reset(seed=seed)
    return env, obs


def bump_env(height, length, speed, preview=True, **kw):
    road = {"kind": "events", "events": [{"type": "half_sine_bump", "height": height, "length": length, "start": 3.0}],
            "speed_range": [speed, speed]}
    obs = {"mode": "state", "preview": PREVIEW} if preview else {"mode": "state"}
    return gym.make(QC, info_signals=True, road=road, observation=obs, warmup=0.5, episode_duration=1.2, **kw)


def drive(env, ctrl, steps=100):
    """Run one episode with the env's own physics; per step: travel hit, all tires on the road, info."""
    obs, _ = env.reset(seed=0)
    state, hits, contact = None, [], []
    for k in range(steps):
        action, state = ctrl.predict(obs, state=state, episode_start=np.array([k == 0]))
        obs, _, _, _, info = env.step(action)
        hits.append(float(np.max(info["cost"]["bump_stop"])))
        contact.append(bool(np.all(info["contact"])))
    return np.array(hits), np.array(contact)


# ---- (a) no active constraint: the LQR ---------------------------------------------------------------------


@pytest.mark.parametrize(("env_id", "horizons"), [(QC, (1, 7, 50, 200)), (HC, (1, 30, 120)), (FC, (20,))])
def test_without_an_active_constraint_the_first_move_is_the_lqrs(env_id, horizons):
    env, obs = batch_obs(env_id, observation={"mode": "state"})
    want = LQR(env).predict(obs)[0]
    for H in horizons:
        solved = MPC(env, horizon=H, screen=False)  # every step through OSQP
        np.testing.assert_allclose(solved.predict(obs)[0], want, atol=1e-6, err_msg=f"H = {H}")
        assert solved.solves == len(obs) and solved.fallbacks == 0
        screened = MPC(env, horizon=H)
        np.testing.assert_allclose(screened.predict(obs)[0], want, atol=1e-6, err_msg=f"H = {H}")
        assert screened.solves == 0  # recognized as unconstrained: the LQR's action exactly


@pytest.mark.parametrize("H", [3, 40])  # shorter and longer than the 10 periods of preview
def test_preview_mpc_without_an_active_constraint_is_the_preview_lqr(H):
    env, obs = batch_obs(QC, observation={"mode": "state", "preview": [0.4, 1.0, 2.0]})
    want = PreviewLQR(env).predict(obs)[0]
    mpc = PreviewMPC(env, horizon=H, screen=False)
    assert mpc.design.preview_steps == 10  # 2 m at 20 m/s and 10 ms
    np.testing.assert_allclose(mpc.predict(obs)[0], want, atol=1e-6)
    assert not np.allclose(want, LQR(env).predict(obs)[0], atol=1e-3)  # the preview matters here


@pytest.mark.parametrize("env_id", [QC, HC])
def test_prediction_and_horizon_cost_match_a_rollout_of_the_discretized_cost(env_id):
    # the MPC's condensing: Z_k = Phi[k] Z_0 + Gam[k] v with f_k = v_k - K x_k, and the horizon cost
    # sum x'Qx + 2x'Nf + f'Rf + x_H' P x_H = x_0' P x_0 + sum v' (R + B'PB) v, from discretize()'s matrices
    env = gym.make(env_id, observation={"mode": "state"})
    d = LQR(env).design
    H, n, nc = 12, d.A.shape[0], d.Bf.shape[1]
    out = d.outputs
    W = np.diag(out.weights)
    Ad, Bd, Q, R, N = discretize(d.A, d.Bf, out.C.T @ W @ out.C, out.D.T @ W @ out.D, out.C.T @ W @ out.D, d.period)
    pr = prediction(d, H)
    rng = np.random.default_rng(1)
    x0 = rng.normal(scale=0.01, size=n)
    v = rng.normal(scale=300.0, size=(H, nc))
    Z0 = np.concatenate([x0, np.zeros(nc)])  # no preview: Z = [x~, z_r]
    x, J = x0, 0.0
    for k in range(H):
        np.testing.assert_allclose((pr["Phi"][k] @ Z0 + pr["Gam"][k] @ v.ravel())[:n], x, rtol=1e-9, atol=1e-12)
        f = v[k] - d.K @ x
        J += x @ Q @ x + 2 * x @ N @ f + f @ R @ f
        x = Ad @ x + Bd @ f
    J += x @ d.P @ x
    assert J == pytest.approx(x0 @ d.P @ x0 + sum(vk @ pr["Rbar"] @ vk for vk in v), rel=1e-7)


# ---- (b) the actuator's limits --------------------------------------------------------------------------------


def test_a_tight_force_bound_holds_and_the_plan_beats_the_clipped_lqr():
    fmax = 200.0
    env, obs = batch_obs(QC, n=8, seed=3, observation={"mode": "state"}, actuator={"max_force": fmax})
    lqr, mpc = LQR(env), MPC(env, horizon=30)
    phys = mpc.reader.physical(obs)
    f_lqr = lqr.desired_force(phys)
    sat = np.abs(f_lqr[:, 0]) > fmax
    assert sat.any() and (~sat).any()
    f = mpc.forces(phys)
    assert np.all(np.abs(mpc.last_plan) <= fmax + 1e-6)
    np.testing.assert_allclose(f[~sat], f_lqr[~sat], atol=1e-3)  # where nothing binds: the LQR
    # where the LQR saturates: the plan's cost over the horizon (model and cost from discretize) is no higher
    # than that of the clipped LQR's closed loop, which respects the same bound
    d = lqr.design
    out = d.outputs
    W = np.diag(out.weights)
    Ad, Bd, Q, R, N = discretize(d.A, d.Bf, out.C.T @ W @ out.C, out.D.T @ W @ out.D, out.C.T @ W @ out.D, d.period)
    x_all, zr = mpc.reader.state(phys, "test")
    for i in np.flatnonzero(sat):
        costs = []
        for plan in (mpc.last_plan[i], None):
            x, J = d.reduced(x_all[i : i + 1], zr[i : i + 1])[0], 0.0
            for k in range(mpc.horizon):
                fk = plan[k] if plan is not None else np.clip(-d.K @ x, -fmax, fmax)
                J += x @ Q @ x + 2 * x @ N @ fk + fk @ R @ fk
                x = Ad @ x + Bd @ fk
            costs.append(J + x @ d.P @ x)
        assert costs[0] <= costs[1] * (1 + 1e-6)


def test_rate_limit_is_kept_through_the_recurrent_state():
    step = 20_000.0 * 0.01  # N per control period
    env = gym.make_vec(QC, num_envs=2, vectorization_mode="vector_entry_point", observation={"mode": "state"},
                       actuator={"rate_limit": 20_000.0}, road={"classes": ["D"]}, warmup=0.5, episode_duration=1.0)
    mpc = MPC(env, horizon=20)
    assert mpc.recurrent and not MPC(gym.make(QC, observation={"mode": "state"})).recurrent
    obs, _ = env.reset(seed=0)
    state, prev = None, np.zeros((2, 1))
    for k in range(60):
        action, state = mpc.predict(obs, state=state, episode_start=np.array([k == 0] * 2))
        assert np.all(np.abs(state - prev) <= step + 1e-6)
        np.testing.assert_allclose(action * 2500.0, state, rtol=1e-6, atol=1e-3)
        prev = state
        obs, *_ = env.step(action)
    assert np.abs(np.diff([0.0, *state[:, 0]])).max() > 0  # it moved
    _, restart = mpc.predict(obs, state=state, episode_start=np.array([True, False]))
    assert abs(restart[0, 0]) <= step + 1e-6  # a new episode starts from the env's zero force


# ---- (c, d) bump stops and tire lift-off, in the env's own physics ---------------------------------------------


def test_bump_stops_hold_where_passive_and_the_lqr_bottom_out():
    env = bump_env(0.08, 1.0, 10.0, vehicle_overrides=STOPS)  # an 80 mm bump at 36 km/h
    for ctrl in (Passive(env), LQR(env)):
        hits, _ = drive(env, ctrl)
        assert hits.max() > 0, type(ctrl).__name__
    mpc = PreviewMPC(env)
    hits, _ = drive(env, mpc)
    assert hits.max() == 0 and mpc.solves > 0 and mpc.fallbacks == 0


@pytest.mark.parametrize(("preview", "height", "length"), [(False, 0.05, 0.3), (True, 0.04, 0.6)])
def test_the_tire_stays_on_the_road_where_the_lqr_lifts_it(preview, height, length):
    # a small tire-load weight: the LQR trades road holding for comfort; the MPC's lift-off constraint does not
    env = bump_env(height, length, 20.0, preview=preview, reward={"tire_load": 5.0})
    lqr, mpc = (PreviewLQR(env), PreviewMPC(env)) if preview else (LQR(env), MPC(env))
    _, contact = drive(env, lqr)
    assert not contact.all()
    _, contact = drive(env, mpc)
    assert contact.all() and mpc.solves > 0


def test_the_formulations_solve_the_same_qp():
    env = bump_env(0.08, 1.0, 10.0, preview=False, vehicle_overrides=STOPS)
    ctrls = {f: MPC(env, horizon=30, formulation=f, screen=False, eps=1e-6) for f in FORMULATIONS}
    obs, _ = env.reset(seed=0)
    passive = Passive(env)
    checked = 0
    for _ in range(60):
        acts = {f: c.predict(obs)[0] for f, c in ctrls.items()}
        for f in FORMULATIONS[1:]:
            np.testing.assert_allclose(acts[f], acts[FORMULATIONS[0]], atol=2e-3, err_msg=f)
        checked += int(np.abs(acts[FORMULATIONS[0]] - LQR(env).predict(obs)[0]).max() > 1e-3)
        obs, *_ = env.step(passive.predict(obs)[0])
    assert checked > 5  # states where a constraint binds were compared


# ---- (e) semi-active ------------------------------------------------------------------------------------------


def test_semi_active_mpc_requests_dissipative_forces_only():
    kw = {"actuator": {"mode": "semi_active"}, "observation": {"mode": "state"}}
    env, obs = batch_obs(QC, n=16, seed=2, road={"classes": ["E"]}, **kw)
    mpc = MPC(env, horizon=20)
    phys = mpc.reader.physical(obs)
    action, _ = mpc.predict(obs)
    rate = mpc.reader.travel_rate(phys)
    device = mpc.forces(phys) - mpc.layout.c_nominal * rate  # the damper replaces the nominal one
    harder = action > -1.0 + 1e-6  # above c_min only where the wanted device force dissipates
    assert np.all(device[harder] * rate[harder] < 0.0)
    np.testing.assert_allclose(action, mpc.coefficient_action(mpc.dissipative_coefficient(device, rate)), atol=1e-6)
    for _ in range(100):
        obs, _, _, _, info = env.step(mpc.predict(obs)[0])
        assert np.all(info["actuator_force"] * info["travel_rate"] <= 1e-9)


# ---- (f) batches ------------------------------------------------------------------------------------------------


def test_a_batch_of_envs_equals_one_controller_per_env():
    kw = {"observation": {"mode": "state"}, "vehicle_overrides": STOPS, "actuator": {"rate_limit": 100_000.0},
          "road": {"classes": ["E"], "speed_range": [30.0, 30.0]}, "warmup": 0.5, "episode_duration": 1.0}
    env = gym.make_vec(QC, num_envs=3, vectorization_mode="vector_entry_point", **kw)
    batch = MPC(env, horizon=30)
    singles = [MPC(env, horizon=30) for _ in range(3)]
    obs, _ = env.reset(seed=4)
    state, states = None, [None] * 3
    for k in range(60):
        start = np.array([k == 0] * 3)
        action, state = batch.predict(obs, state=state, episode_start=start)
        for i, c in enumerate(singles):
            a, states[i] = c.predict(obs[i], state=states[i], episode_start=start[i : i + 1])
            np.testing.assert_allclose(action[i], a, atol=1e-6)
        obs, *_ = env.step(action)
    assert batch.solves > 10 and batch.solves == sum(c.solves for c in singles)


# ---- (g, h) errors, fallbacks, never NaN -----------------------------------------------------------------------


def test_bad_arguments_name_the_parameter():
    env = gym.make(QC, observation={"mode": "state"})
    for kw, match in [({"horizon": 0}, "horizon must be an integer >= 1"), ({"horizon": 2.5}, "horizon"),
                      ({"horizon": True}, "horizon"), ({"penalty": -1.0}, "penalty"), ({"margin": 1.0}, "margin"),
                      ({"eps": 0.0}, "eps"), ({"max_iter": 0}, "max_iter"), ({"screen": "yes"}, "screen"),
                      ({"refine": 1}, "refine"), ({"formulation": "dense"}, "formulation must be one of"),
                      ({"solver_settings": [1]}, "solver_settings")]:
        with pytest.raises((TypeError, ValueError), match=match):
            MPC(env, **kw)
    with pytest.raises(MissingSignalError, match="MPC needs the full model state"):
        MPC(gym.make(QC))
    with pytest.raises(MissingSignalError, match="preview"):
        PreviewMPC(env)
    with pytest.raises(ValueError, match="speed"):
        PreviewMPC(gym.make(QC, observation={"mode": "state", "preview": [1.0]}, road={"speed_range": [10.0, 20.0]}))
    rated = MPC(gym.make(QC, observation={"mode": "state"}, actuator={"rate_limit": 1e4}), horizon=5)
    with pytest.raises(ValueError, match="state must be None"):
        rated.predict(np.zeros(rated.reader.n_obs), state="previous")


def test_without_osqp_the_error_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "osqp", None)
    with pytest.raises(ImportError, match="pip install osqp"):
        MPC(gym.make(QC, observation={"mode": "state"}))


def test_never_nan_and_unsolved_steps_fall_back_to_the_saturated_lqr():
    env = gym.make(QC, observation={"mode": "state"}, vehicle_overrides=STOPS)
    rng = np.random.default_rng(0)
    obs = (rng.normal(size=(40, env.observation_space.shape[0])) * 20.0).astype(np.float32)
    action, _ = MPC(env, horizon=20).predict(obs)
    assert np.all(np.isfinite(action)) and np.all(np.abs(action) <= 1.0)
    starved = MPC(env, horizon=20, max_iter=1, refine=False)
    action, _ = starved.predict(obs)
    t = starved.timing()
    assert starved.fallbacks == t["fallbacks"] == t["solves"] > 0 and t["steps"] == len(obs)
    assert t["median_ms"] <= t["p95_ms"] <= t["max_ms"]
    np.testing.assert_allclose(action, LQR(env).predict(obs)[0], atol=1e-6)  # the saturated LQR's, where unsolved
