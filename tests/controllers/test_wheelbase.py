"""WheelbaseLQR: the leading wheels' recorded road as the trailing wheels' preview."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401
from suspension_env.controllers import LQR, WheelbaseLQR


def test_a_car_without_trailing_wheels_is_the_plain_lqr():
    env = gym.make("suspension_env/QuarterCar-v0", observation={"mode": "state"})
    wb, lqr = WheelbaseLQR(env), LQR(env)
    assert wb.steps == 0
    obs, _ = env.reset(seed=1)
    state = None
    for _ in range(50):
        a, state = wb.predict(obs, state)
        b, _ = lqr.predict(obs)
        np.testing.assert_array_equal(a, b)
        obs = env.step(a)[0]


def test_the_rear_wheels_preview_is_the_road_they_will_cross():
    """At 25 m/s the report's 2.5 m wheelbase is exactly 10 periods: the rear wheel's expected increments
    over the next 10 periods are the true ones, read from the episode's own road (core.zr); the front's
    are 0 (its future is unknown)."""
    env = gym.make("suspension_env/HalfCar-v0", observation={"mode": "state"}, road={"speed_range": [25.0, 25.0]})
    ctrl = WheelbaseLQR(env)
    assert ctrl.delay.tolist() == pytest.approx([0.0, 10.0]) and ctrl.steps == 10
    obs, _ = env.reset(seed=2)
    core = env.unwrapped.core
    state = None
    for k in range(30):
        a, state = ctrl.predict(obs, state)
        if k >= 12:  # the memory has been filled by real samples
            D = ctrl.road_increments(state).reshape(ctrl.steps, 2)
            base = core.n_warm + k * core.K
            rear = core.zr[0, base : base + (ctrl.steps + 1) * core.K : core.K, 1]
            # the observation is float32 (heights / 0.05 m): rounding of ~1e-9 m is all that may differ
            np.testing.assert_allclose(D[:, 1], np.diff(rear), atol=1e-9)
            assert np.all(D[:, 0] == 0.0)
        obs = env.step(a)[0]


def test_memory_is_reset_at_an_episode_start():
    env = gym.make_vec("suspension_env/HalfCar-v0", num_envs=2, vectorization_mode="vector_entry_point",
                       observation={"mode": "state"})
    ctrl = WheelbaseLQR(env)
    obs, _ = env.reset(seed=3)
    _, state = ctrl.predict(obs, None, np.ones(2, bool))
    for _ in range(5):
        _, state = ctrl.predict(obs, state, np.zeros(2, bool))
    _, fresh = ctrl.predict(obs, state, np.array([True, False]))
    np.testing.assert_array_equal(fresh[0], ctrl.initial_memory(ctrl.reader.state(ctrl.reader.physical(obs), "")[1])[0])
    assert not np.array_equal(fresh[1], fresh[0])


def test_the_wheelbase_information_is_worth_return_on_the_half_car():
    """The plain LQR is optimal for independent white road velocities; the rear road is the front's,
    delayed, so knowing it can only lower the cost (4 seeded episodes, the same roads)."""
    from suspension_env.evaluation import evaluate

    r = evaluate("half_class_c", ("lqr", "lqr_wheelbase"), episodes=4, seed=7, env_kwargs={"observation": {"mode": "state"}},
                 progress=False)
    lqr = r.results["lqr"].returns
    wb = r.results["lqr_wheelbase"].returns
    assert np.all(wb > lqr)
