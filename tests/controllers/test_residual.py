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


def test_bases_are_the_stateless_controllers_without_a_speed():
    assert {"passive", "skyhook", "lqr"} <= set(residual_bases())
    assert not {"lqr_preview", "lqr_wheelbase", "mpc", "mpc_preview"} & set(residual_bases())
    with pytest.raises(ValueError, match="policy_base must be one of"):
        check_base("lqr_wheelbase")
    with pytest.raises(TypeError, match="policy_base must be a controller name"):
        check_base(3)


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
