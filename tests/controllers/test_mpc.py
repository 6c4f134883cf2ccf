"""The sampling MPC: the LQR without noise, its rollouts the env's own steps, its cost the env's reward, the
base's cost-to-go, the road model, batches, the rate limit, errors.

The expected values come from outside the MPC: the LQR (its Riccati solution and its actions), the env's own
step and reward, a brute-force sum of the discretized cost, the parameters of a generated random road and
ISO 8608's formula for the increments of a road of waviness 2."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import scipy.linalg

import suspension_env  # noqa: F401
from suspension_env.controllers import (
    CONTROLLERS,
    LQR,
    MPC,
    MissingSignalError,
    PreviewLQR,
    PreviewMPC,
    RealTimeMPC,
    discretize,
    make_controller,
)
from suspension_env.controllers.mpc import RoadModel, ar1_paths, closed_loop_value

QC, HC = "suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0"
STATE = {"mode": "state"}
STOPS = {"bump_stops": {"compression": 0.06, "extension": 0.06, "stiffness": 2e5}}  # +-60 mm, as quarter_severe
PREVIEW = [0.25 * i for i in range(1, 9)]  # m
SMALL = {"horizon": 8, "samples": 6, "road_samples": 2}  # a quick MPC for the tests


def batch_obs(env_id, n=4, seed=0, **kw):
    env = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)
    obs, _ = env.reset(seed=seed)
    return env, obs


def bump_env(height=0.08, length=1.0, speed=10.0, preview=False, **kw):
    road = {"kind": "events", "events": [{"type": "half_sine_bump", "height": height, "length": length, "start": 3.0}],
            "speed_range": [speed, speed]}
    obs = {"mode": "state", "preview": PREVIEW} if preview else STATE
    return gym.make(QC, info_signals=True, road=road, observation=obs, warmup=0.5, episode_duration=1.2, **kw)


def episode_return(env, ctrl, seed=0):
    obs, _ = env.reset(seed=seed)
    total, state, done, k = 0.0, None, False, 0
    while not done:
        action, state = ctrl.predict(obs, state=state, episode_start=np.array([k == 0]))
        obs, r, term, trunc, _ = env.step(action)
        total, done, k = total + r, term or trunc, k + 1
    return total


# ---- without noise: the LQR ---------------------------------------------------------------------------------


@pytest.mark.parametrize("env_id", [QC, HC])
def test_without_noise_the_action_is_the_lqrs(env_id):
    env, obs = batch_obs(env_id, observation=STATE, road={"classes": ["E"]}, vehicle_overrides=STOPS
                         if env_id == QC else {})
    for kw in ({}, {"lqr_reward": {"travel": 40.0}}):
        want = LQR(env, reward=kw.get("lqr_reward")).predict(obs)[0]
        mpc = MPC(env, noise=0.0, **SMALL, **kw)
        for _ in range(3):  # and again: the plan stays the base policy
            np.testing.assert_array_equal(mpc.predict(obs)[0], want)


def test_without_noise_the_preview_mpc_is_the_preview_lqr():
    env, obs = batch_obs(QC, observation={"mode": "state", "preview": [0.4, 1.0, 2.0]})
    want = PreviewLQR(env).predict(obs)[0]
    np.testing.assert_array_equal(PreviewMPC(env, noise=0.0, **SMALL).predict(obs)[0], want)
    assert not np.allclose(want, LQR(env).predict(obs)[0], atol=1e-3)  # the preview matters here


def test_semi_active_without_noise_is_the_clipped_lqr():
    env, obs = batch_obs(QC, n=8, observation=STATE, actuator={"mode": "semi_active"}, road={"classes": ["E"]})
    np.testing.assert_allclose(MPC(env, noise=0.0, **SMALL).predict(obs)[0], LQR(env).predict(obs)[0], atol=1e-6)


# ---- the terminal cost: the base policy's cost-to-go, priced by the env's reward ------------------------------


def test_the_cost_to_go_of_the_envs_own_lqr_is_its_riccati_solution():
    env = gym.make(QC, observation={"mode": "state", "preview": [0.4, 1.0, 2.0]})
    lqr, prev = LQR(env), PreviewLQR(env)
    np.testing.assert_allclose(MPC(env, **SMALL).value, lqr.design.P, rtol=1e-8, atol=1e-8 * np.abs(lqr.design.P).max())
    P = prev.design.P
    np.testing.assert_allclose(PreviewMPC(env, **SMALL).value, P, rtol=1e-8, atol=1e-8 * np.abs(P).max())


def test_the_cost_to_go_of_another_lqr_is_the_sum_of_the_envs_cost_along_its_closed_loop():
    env = gym.make(QC, observation=STATE)
    base = LQR(env, reward={"travel": 40.0}).design
    priced = LQR(env).design  # the env's own weights
    P = closed_loop_value(base, priced)
    out = priced.outputs
    W = np.diag(out.weights)
    Ad, Bd, Q, R, N = discretize(priced.A, priced.Bf, out.C.T @ W @ out.C, out.D.T @ W @ out.D, out.C.T @ W @ out.D,
                                 priced.period)
    x0 = np.random.default_rng(3).normal(scale=0.01, size=Ad.shape[0])
    x, J = x0.copy(), 0.0
    for _ in range(5000):  # 50 s: the closed loop has settled to round-off
        f = -base.K @ x
        J += x @ Q @ x + 2 * x @ N @ f + f @ R @ f
        x = Ad @ x + Bd @ f
    assert x0 @ P @ x0 == pytest.approx(J, rel=1e-9)
    assert x0 @ P @ x0 > x0 @ priced.P @ x0  # the env's own LQR is the optimum of this cost


def test_the_design_priced_terminal_cost_is_the_base_lqrs_own_riccati_solution():
    # scipy's Riccati solution of the base's design weights, independently of the MPC's Lyapunov equation
    env = gym.make(QC, observation=STATE)
    base = LQR(env, reward={"travel": 40.0}).design
    out = base.outputs
    W = np.diag(out.weights)
    Ad, Bd, Q, R, N = discretize(base.A, base.Bf, out.C.T @ W @ out.C, out.D.T @ W @ out.D, out.C.T @ W @ out.D,
                                 base.period)
    P = scipy.linalg.solve_discrete_are(Ad, Bd, Q, R, s=N)
    got = MPC(env, **SMALL, lqr_reward={"travel": 40.0}, terminal_cost="design").value
    np.testing.assert_allclose(got, P, rtol=1e-7, atol=1e-9 * np.abs(P).max())
    # priced by the env's reward it is another matrix (the env's own LQR is not this base)
    assert not np.allclose(MPC(env, **SMALL, lqr_reward={"travel": 40.0}).value, P, rtol=1e-3)


# ---- the rollouts are the env's own steps, their cost the env's reward ---------------------------------------


def test_a_rollout_is_the_envs_own_steps_and_rewards_over_bump_stops_and_lift_off():
    env = bump_env(0.10, 0.6, 15.0, vehicle_overrides=STOPS)  # a 10 cm bump at 54 km/h: stops and lift-off
    mpc = MPC(env, **SMALL)
    core = env.unwrapped.core
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(0)
    H, K = mpc.horizon, mpc.K
    stops = airborne = 0
    for k0 in range(0, 64, H):
        # the road the env will drive over the next H periods, read from the env (the test knows it)
        start = core.n_warm + int(core.k[0]) * K
        road = core.zr[0, start : start + H * K + 1].copy()
        v = rng.uniform(-0.5, 0.5, size=(1, 1, H, 1))
        phys = mpc.reader.physical(obs[None])
        rewards, final, term = mpc.rollout(phys, road[None, None], v)
        got = []
        for k in range(H):
            p = mpc.reader.physical(obs[None])
            x, zr = mpc.reader.state(p, "test")
            action = np.clip(mpc.base_action(x, zr) + v[0, :, k], -1.0, 1.0)[0]
            obs, r, _, _, info = env.step(action.astype(np.float32))
            got.append(r)
            stops += info["cost"]["bump_stop"] > 0
            airborne += info["cost"]["airborne"] > 0
        # observations are float32: the rollout starts from the state rounded to float32
        np.testing.assert_allclose(rewards[0, 0, 0], got, rtol=2e-3, err_msg=f"from step {k0}")
        np.testing.assert_allclose(final[0, 0, 0], core.z[0], rtol=2e-3, atol=1e-5)
        X = mpc.design.reduced(core.z[:1], core.zr[0, start + H * K][None])[0]
        assert term[0, 0, 0] == pytest.approx(X @ mpc.value @ X / mpc.period, rel=1e-2)
    assert stops > 0 and airborne > 0  # the nonlinearities were exercised


def test_the_mpc_beats_the_lqr_where_the_bump_stops_bind():
    env = bump_env(0.08, 1.0, 10.0, preview=True, vehicle_overrides=STOPS)  # an 80 mm bump at 36 km/h
    lqr = episode_return(env, PreviewLQR(env))
    mpc = PreviewMPC(env, horizon=15, samples=16, road_samples=1)
    assert episode_return(env, mpc) > lqr
    assert mpc.solves > 0 and mpc.fallbacks == 0


# ---- the road model ---------------------------------------------------------------------------------------------


def test_the_road_model_recovers_the_parameters_of_a_generated_road():
    rng = np.random.default_rng(5)
    sigma, rho, T = 2e-3, 0.5, 0.01  # m per period
    e = sigma * rng.standard_normal((20000, 2))
    d = np.zeros_like(e)
    for k in range(1, len(e)):
        d[k] = rho * d[k - 1] + e[k]
    heights = np.cumsum(d, axis=0)
    road = RoadModel(T, memory=1e3)  # 1e5 periods: the plain averages
    for h in heights:
        road.update(h[None, :])
    np.testing.assert_allclose(road.variance, sigma**2 / (1 - rho**2), rtol=0.05)
    np.testing.assert_allclose(road.rho, rho, atol=0.03)
    np.testing.assert_allclose(road.innovation_std, sigma, rtol=0.05)
    mean = road.mean_increments(3)[0]
    np.testing.assert_allclose(mean, road.d[0] * road.rho[0] ** np.arange(1, 4)[:, None])


def test_the_road_model_estimates_the_iso_8608_increments_of_the_episodes_road():
    # waviness 2: the slope is white with one-sided PSD (2 pi n0)^2 Gd(n0), so an increment over dx has the
    # variance 2 pi^2 n0^2 Gd(n0) dx; class D (Gd(n0) = 1024e-6 m^3 at n0 = 0.1 cycles/m) at 20 m/s, dx = 0.2 m
    env = gym.make(QC, observation=STATE, road={"classes": ["D"], "speed_range": [20.0, 20.0]}, episode_duration=10.0)
    mpc = MPC(env, **SMALL)
    road = RoadModel(mpc.period, memory=1e3)
    want = 2 * np.pi**2 * 0.1**2 * 1024e-6 * 0.2
    estimates = []
    for seed in range(4):
        obs, _ = env.reset(seed=seed)
        zr = env.unwrapped.core.zr[0, env.unwrapped.core.n_warm :: mpc.K]
        road.update(zr[:1], np.ones(1, dtype=bool))
        for h in zr[1:]:
            road.update(h[None])
        estimates.append(float(road.variance[0, 0]))
    assert np.mean(estimates) == pytest.approx(want, rel=0.3)


def test_antithetic_ar1_paths():
    p = ar1_paths(np.random.default_rng(0), 4000, 50, 1, 0.8)
    np.testing.assert_array_equal(p[:2000], -p[2000:])
    assert np.var(p[:, -1]) == pytest.approx(1.0, rel=0.1)
    assert np.mean(p[:, 1:] * p[:, :-1]) == pytest.approx(0.8, abs=0.05)


def test_without_preview_the_rollouts_do_not_read_the_road_ahead():
    env, obs = batch_obs(QC, n=2, observation=STATE, road={"classes": ["D"]})
    mpc = MPC(env, **SMALL)
    mpc.predict(obs)  # the road model has seen the heights under the wheels
    phys = mpc.reader.physical(obs)
    mean, known = mpc.road_mean(phys)
    assert known == 0
    np.testing.assert_allclose(mean[:, 0], mpc.reader.state(phys, "t")[1])  # starts at the height under the wheel


# ---- batches, the rate limit, semi-active ----------------------------------------------------------------------


def test_a_batch_of_envs_equals_one_controller_per_env():
    kw = {"observation": STATE, "vehicle_overrides": STOPS, "road": {"classes": ["E"], "speed_range": [30.0, 30.0]},
          "warmup": 0.5, "episode_duration": 1.0}
    env = gym.make_vec(QC, num_envs=3, vectorization_mode="vector_entry_point", **kw)
    batch = MPC(env, **SMALL)
    singles = [MPC(env, **SMALL) for _ in range(3)]
    obs, _ = env.reset(seed=4)
    for k in range(20):
        start = np.array([k == 0] * 3)
        action, _ = batch.predict(obs, episode_start=start)
        for i, c in enumerate(singles):
            a, _ = c.predict(obs[i], episode_start=start[i : i + 1])
            np.testing.assert_allclose(action[i], a, atol=1e-6)
        obs, *_ = env.step(action)
    assert batch.solves == 60


def test_rate_limit_is_kept_through_the_recurrent_state():
    step = 20_000.0 * 0.01  # N per control period
    env = gym.make_vec(QC, num_envs=2, vectorization_mode="vector_entry_point", observation=STATE,
                       actuator={"rate_limit": 20_000.0}, road={"classes": ["D"]}, warmup=0.5, episode_duration=1.0)
    mpc = MPC(env, **SMALL)
    assert mpc.recurrent and not MPC(gym.make(QC, observation=STATE), **SMALL).recurrent
    obs, _ = env.reset(seed=0)
    state, prev = None, np.zeros((2, 1))
    for k in range(30):
        action, state = mpc.predict(obs, state=state, episode_start=np.array([k == 0] * 2))
        assert np.all(np.abs(state - prev) <= step + 1e-6)
        np.testing.assert_allclose(action * 2500.0, state, rtol=1e-6, atol=1e-3)
        prev = state
        obs, *_ = env.step(action)
    _, restart = mpc.predict(obs, state=state, episode_start=np.array([True, False]))
    assert abs(restart[0, 0]) <= step + 1e-6  # a new episode starts from the env's zero force


def test_semi_active_mpc_acts_within_the_dampers_range():
    env, obs = batch_obs(QC, n=4, observation=STATE, actuator={"mode": "semi_active"}, road={"classes": ["E"]},
                         info_signals=True)
    mpc = MPC(env, **SMALL)
    for _ in range(20):
        action, _ = mpc.predict(obs)
        assert np.all(np.abs(action) <= 1.0)
        obs, _, _, _, info = env.step(action)
        assert np.all(info["actuator_force"] * info["travel_rate"] <= 1e-9)  # a damper only dissipates
    assert mpc.solves == 80


# ---- registration, timing, errors -------------------------------------------------------------------------


def test_registered_names_and_the_real_time_defaults():
    assert CONTROLLERS["mpc"] is MPC and CONTROLLERS["mpc_preview"] is PreviewMPC
    env = gym.make(QC, observation=STATE)
    rt = make_controller("mpc_rt", env)
    assert isinstance(rt, RealTimeMPC) and (rt.horizon, rt.samples, rt.road_samples) == (5, 8, 1)
    obs, _ = env.reset(seed=0)
    rt.predict(obs)
    t = rt.timing()
    assert t["steps"] == 1 and t["median_ms"] <= t["p95_ms"] <= t["max_ms"] and t["fallbacks"] == 0


@pytest.mark.parametrize(("kw", "error", "needle"), [
    ({"horizon": 0}, ValueError, "horizon must be an integer >= 1"),
    ({"horizon": 2.5}, TypeError, "horizon"),
    ({"horizon": True}, TypeError, "horizon"),
    ({"samples": 0}, ValueError, "samples must be an integer from 1 to 4096"),
    ({"samples": 5000}, ValueError, "samples must be an integer from 1 to 4096"),
    ({"iterations": 0}, ValueError, "iterations must be an integer from 1 to 20"),
    ({"noise": -0.1}, ValueError, "noise must be a real number in [0, 2]"),
    ({"noise": "big"}, TypeError, "noise must be a real number"),
    ({"noise_correlation": 1.0}, ValueError, "noise_correlation must be a real number in [0, 1)"),
    ({"temperature": 0.0}, ValueError, "temperature must be a real number in (0, 100]"),
    ({"temperature": float("nan")}, ValueError, "temperature"),
    ({"road_samples": 0}, ValueError, "road_samples must be an integer from 1 to 256"),
    ({"road_memory": 0.0}, ValueError, "road_memory must be a real number in (0, 3600]"),
    ({"terminal": -1.0}, ValueError, "terminal must be a real number in [0, 100]"),
    ({"seed": -1}, ValueError, "seed must be an integer >= 0"),
    ({"terminal_cost": "riccati"}, ValueError, "terminal_cost must be one of ['reward', 'design']"),
    ({"terminal_cost": 1}, TypeError, "terminal_cost must be a string"),
    ({"lqr_reward": {"travle": 40.0}}, ValueError, "travle"),
])
def test_bad_arguments_name_the_parameter_and_the_allowed_range(kw, error, needle):
    with pytest.raises(error) as exc:
        MPC(gym.make(QC, observation=STATE), **kw)
    assert needle in str(exc.value)


def test_what_the_mpc_cannot_do_is_refused_by_name():
    with pytest.raises(MissingSignalError, match="MPC needs the full model state"):
        MPC(gym.make(QC))
    env = gym.make(QC, observation=STATE)
    with pytest.raises(MissingSignalError, match="preview"):
        PreviewMPC(env)
    with pytest.raises(ValueError, match="speed"):
        PreviewMPC(gym.make(QC, observation={"mode": "state", "preview": [1.0]}, road={"speed_range": [10.0, 20.0]}))
    with pytest.raises(ValueError, match=r"actuator\.lag = 0\.02 s"):
        MPC(gym.make(QC, observation=STATE, actuator={"lag": 0.02}))
    with pytest.raises(ValueError, match=r"horizon must be at most \d+ periods .*validation\.MAX_BYTES"):
        MPC(env, horizon=10**7)
    rated = MPC(gym.make(QC, observation=STATE, actuator={"rate_limit": 1e4}), **SMALL)
    with pytest.raises(ValueError, match="state must be None"):
        rated.predict(np.zeros(rated.reader.n_obs), state="previous")
    obs, _ = env.reset(seed=0)
    bad = obs.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match="observation must be finite"):
        MPC(env, **SMALL).predict(bad)
