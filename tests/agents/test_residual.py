"""Residual training: the env steps with the base controller's action plus the policy's."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
import yaml

import suspension_env  # noqa: F401
from agents.config import train_config
from agents.residual import ResidualVecEnv
from agents.vec_env import make_vec_env
from suspension_env.controllers import LQR

from .test_train import TINY_ENV, run_train, tiny_config

STATE = {"observation": {"mode": "state"}}


def test_zero_residual_steps_the_env_as_the_base_controller_does():
    """Rewards of the wrapper with zero residual == the native vector env driven by the LQR on its own obs."""
    wrapped = ResidualVecEnv(make_vec_env("suspension_env/QuarterCar-v0", 3, seed=5, env_kwargs=STATE), "lqr")
    native = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=3, vectorization_mode="vector_entry_point", **STATE)
    lqr = LQR(native)
    wrapped.reset()
    obs, _ = native.reset(seed=[5, 6, 7])
    for _ in range(50):
        _, r_w, _, _ = wrapped.step(np.zeros((3, 1), dtype=np.float32))
        obs, r_n, *_ = native.step(lqr.predict(obs)[0])
        np.testing.assert_allclose(r_w, r_n.astype(np.float32), rtol=1e-6)
    wrapped.close()
    native.close()


def test_policy_base_is_validated_in_the_config():
    with pytest.raises(ValueError, match="policy_base must be one of"):
        train_config({"policy_base": "lqr_wheelbase"})
    assert train_config({"policy_base": "lqr"}).policy_base == "lqr"


def test_a_residual_run_records_its_base_and_is_evaluated_as_a_residual(tmp_path):
    env = {**TINY_ENV, **STATE}
    path = tiny_config(tmp_path, policy_base="lqr")
    cfg = yaml.safe_load(path.read_text())
    cfg["env"] = env
    cfg["eval"]["final_episodes"] = 0
    path.write_text(yaml.safe_dump(cfg))
    run = tmp_path / "run"
    res = run_train("--config", str(path), "--run-dir", str(run))
    assert res.returncode == 0, res.stderr
    for name in ("final/model_base.json", "best/best_model_base.json"):
        assert json.loads((run / name).read_text()) == {"policy_base": "lqr"}, name
    assert any((run / "checkpoints").glob("model_*_base.json"))
    from suspension_env.controllers.residual import ResidualPolicy
    from suspension_env.evaluation.policies import make_policy

    venv = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=2, vectorization_mode="vector_entry_point", **env)
    policy = make_policy(str(run / "final" / "model.zip"), venv)
    assert isinstance(policy, ResidualPolicy) and policy.base.name == "lqr"
    venv.close()
