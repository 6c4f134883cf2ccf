"""Residual policies: the base controller's action plus the policy's, clipped; the record beside a model."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401
from suspension_env.controllers import LQR, Skyhook
from suspension_env.controllers.residual import (
    ResidualPolicy,
    check_base,
    combine,
    load_base,
    residual_bases,
    save_base,
)


class Constant:
    """A stand-in policy with SB3's predict: always the same residual."""

    def __init__(self, value: float) -> None:
        self.value = value

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(observation)
        return np.full(obs.shape[:-1] + (1,), self.value, dtype=np.float32), state


def test_combine_adds_and_clips_to_the_action_space():
    np.testing.assert_allclose(combine(np.array([0.2, 0.9, -0.7]), np.array([0.3, 0.4, -0.5])), [0.5, 1.0, -1.0])


@pytest.mark.parametrize("residual", [0.0, 0.25, -2.0])
def test_residual_policy_is_base_plus_residual(residual):
    env = gym.make("suspension_env/QuarterCar-v0", observation={"mode": "state"})
    obs, _ = env.reset(seed=4)
    for _ in range(30):
        obs, *_ = env.step(np.array([0.1], dtype=np.float32))
    lqr = LQR(env)
    policy = ResidualPolicy(LQR(env), Constant(residual))
    batch = np.stack([obs, 0.5 * obs])
    got, _ = policy.predict(batch)
    want = np.clip(lqr.predict(batch)[0].astype(float) + residual, -1, 1)
    np.testing.assert_allclose(got, want, rtol=1e-6)
    assert got.shape == (2, 1) and policy.predict(obs)[0].shape == (1,)


def test_bases_are_the_controllers_cheap_enough_for_training():
    assert {"passive", "skyhook", "lqr", "lqr_preview", "lqr_wheelbase"} <= set(residual_bases())
    assert not {"mpc", "mpc_preview", "mpc_rt"} & set(residual_bases())
    with pytest.raises(ValueError, match="policy_base must be one of"):
        check_base("mpc")
    with pytest.raises(TypeError, match="policy_base must be a controller name"):
        check_base(3)


def test_a_recurrent_base_keeps_its_memory_beside_the_policys_state():
    """On the half car the wheelbase LQR's action depends on the front wheel's recorded road: with a zero
    residual the residual policy must act as the controller alone, its road memory threaded through
    ``predict``'s state and reset where ``episode_start`` says (a memoryless call would act differently)."""
    from suspension_env.controllers import WheelbaseLQR

    road = {"kind": "iso8608", "classes": ["C"], "speed_range": [20.0, 20.0]}
    env, ref_env = (gym.make_vec("suspension_env/HalfCar-v0", num_envs=2, vectorization_mode="vector_entry_point",
                                 observation={"mode": "state"}, road=road) for _ in range(2))
    alone = WheelbaseLQR(ref_env)
    policy = ResidualPolicy(WheelbaseLQR(env), Constant(0.0))
    obs, _ = env.reset(seed=3)
    ref_obs, _ = ref_env.reset(seed=3)
    state = ref_state = None
    starts = np.ones(2, dtype=bool)
    differs = 0.0
    for k in range(60):
        if k == 40:  # car 1 starts a new episode: its memory is rebuilt from the wheels' heights
            starts = np.array([False, True])
        action, state = policy.predict(obs, state=state, episode_start=starts)
        want, ref_state = alone.predict(ref_obs, state=ref_state, episode_start=starts)
        np.testing.assert_array_equal(action, want)
        differs = max(differs, float(np.abs(want - alone.predict(ref_obs)[0]).max()))
        obs, *_ = env.step(action)
        ref_obs, *_ = ref_env.step(want)
        starts = np.zeros(2, dtype=bool)
    assert differs > 1e-3  # the memory matters: without it the LQR acts otherwise
    base_state, policy_state = state
    assert base_state.shape == (2, alone.memory, 2) and policy_state is None


def test_the_base_is_recorded_beside_a_model_and_read_back(tmp_path):
    model = tmp_path / "m.zip"
    assert load_base(model) is None
    save_base(model, "skyhook")
    assert (tmp_path / "m_base.json").is_file() and load_base(model) == ("skyhook", {})
    save_base(model, "lqr", {"reward": {"travel": 40.0}})
    assert load_base(model) == ("lqr", {"reward": {"travel": 40.0}})
    (tmp_path / "m_base.json").write_text('{"policy_base": {"name": "lqr", "kwargs": 3}}')
    with pytest.raises(ValueError, match="policy_base must be <controller> or"):
        load_base(model)
    (tmp_path / "m_base.json").write_text('{"policy_base": {"name": "rm -rf", "kwargs": {}}}')
    with pytest.raises(ValueError, match="policy_base.name must be one of"):
        load_base(model)
    (tmp_path / "m_base.json").write_text('{"policy_base": "rm -rf"}')
    with pytest.raises(ValueError, match="policy_base must be one of"):
        load_base(model)
    (tmp_path / "m_base.json").write_text("not json")
    with pytest.raises(ValueError, match="not a residual-policy record"):
        load_base(model)


def test_skyhook_base_in_sensor_mode():
    env = gym.make("suspension_env/QuarterCar-v0")
    obs, _ = env.reset(seed=1)
    got, _ = ResidualPolicy(Skyhook(env), Constant(0.0)).predict(obs)
    np.testing.assert_allclose(got, Skyhook(env).predict(obs)[0], rtol=1e-6)


@pytest.mark.parametrize("env_id", ["suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0"])
def test_policy_input_does_not_see_the_roads_elevation(env_id):
    """Raising road, body and wheels together by h (a rigid motion on a raised road: no deflection, no force)
    leaves the policy's input unchanged; a real deflection changes it."""
    env = gym.make(env_id, observation={"mode": "state"})
    obs, _ = env.reset(seed=2)
    for _ in range(40):
        obs, *_ = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    u = env.unwrapped
    names, scales = list(u.observation_names), np.asarray(u.observation_scales)
    lqr = LQR(env)
    from suspension_env.controllers.residual import PolicyInput

    inp = PolicyInput(lqr.layout, lqr.reader)
    h = 0.3  # m
    raised = obs.astype(float) * scales
    for i, n in enumerate(names):
        if n.startswith(("z_road", "zs", "z_wheel")):
            raised[i] += h
    raised = (raised / scales).astype(np.float32)
    np.testing.assert_allclose(inp(raised), inp(obs), atol=1e-5)
    wheel = names.index("z_wheel" if "z_wheel" in names else "z_wheel_front")
    moved = obs.copy()
    moved[wheel] += 0.01 / scales[wheel]
    assert not np.allclose(inp(moved), inp(obs), atol=1e-5)
    assert np.all(inp(obs)[[i for i, n in enumerate(names) if n.startswith("z_road")]] == 0.0)
