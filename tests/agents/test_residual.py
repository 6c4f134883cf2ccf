"""Residual training: the env steps with the base controller's action plus the policy's."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
import yaml
from suspension_env.agents.config import train_config
from suspension_env.agents.residual import ResidualVecEnv
from suspension_env.agents.vec_env import make_vec_env

import suspension_env  # noqa: F401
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


def test_a_recurrent_base_drives_every_car_with_its_own_memory_across_autoresets():
    """The wheelbase LQR as base (half car, 0.3 s episodes: two autoresets in 70 steps) with zero residual,
    and its shadow cars: rewards equal the native env driven by the controller alone, its road memory kept by
    hand and reset where an episode ended; the reward over the base is exactly zero. (The native env resets
    an ended car at the next step, Gymnasium's next-step autoreset; SB3's adapter in the same step.)"""
    from suspension_env.controllers import WheelbaseLQR

    kw = {**STATE, "episode_duration": 0.3, "warmup": 0.1,
          "road": {"kind": "iso8608", "classes": ["C"], "speed_range": [20.0, 20.0]}}
    a, b, c = (make_vec_env("suspension_env/HalfCar-v0", 2, seed=11, env_kwargs=kw) for _ in range(3))
    wrapped = ResidualVecEnv(a, "lqr_wheelbase")
    over_base = ResidualVecEnv(b, "lqr_wheelbase", shadow=c)
    native = gym.make_vec("suspension_env/HalfCar-v0", num_envs=2, vectorization_mode="vector_entry_point", **kw)
    alone = WheelbaseLQR(native)
    wrapped.reset()
    over_base.reset()
    obs, _ = native.reset(seed=[11, 12])
    state, starts, ends = None, np.ones(2, dtype=bool), 0
    for _ in range(70):
        _, r_w, done_w, _ = wrapped.step(np.zeros((2, 2), dtype=np.float32))
        _, r_o, _, _ = over_base.step(np.zeros((2, 2), dtype=np.float32))
        action, state = alone.predict(obs, state=state, episode_start=starts)
        obs, r_n, term, trunc, _ = native.step(action)
        starts = np.asarray(term) | np.asarray(trunc)
        if starts.any():  # both cars end together (equal lengths): the reset step gives the new first obs
            assert starts.all()
            obs, *_ = native.step(action)
        ends += int(starts.sum())
        np.testing.assert_array_equal(done_w, starts)
        np.testing.assert_allclose(r_w, r_n.astype(np.float32), rtol=1e-6)
        np.testing.assert_array_equal(r_o, 0.0)
    assert ends >= 4
    for e in (wrapped, over_base, native):
        e.close()


def test_policy_base_is_validated_in_the_config():
    with pytest.raises(ValueError, match="policy_base must be one of"):
        train_config({"policy_base": "mpc"})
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


def test_reward_over_base_is_zero_for_a_zero_residual_and_the_difference_otherwise():
    """The shadow cars drive the same roads under the base alone: a zero residual earns exactly zero on every
    step and across the autoreset; a nonzero one earns its reward minus the base's on the same road."""
    kw = {**TINY_ENV, **STATE}
    cfg = train_config({"env": kw, "policy_base": "lqr", "reward_over_base": True, "normalize": {"observation": False,
                                                                                                 "reward": False}})
    from suspension_env.agents.factory import make_env

    env = make_env(cfg, 2, 21, training=True)
    env.reset()
    steps = 2 * int(round(TINY_ENV["episode_duration"] / 0.01)) + 3  # across an autoreset
    for _ in range(steps):
        _, r, _, _ = env.step(np.zeros((2, 1), dtype=np.float32))
        assert np.all(r == 0.0)
    env.close()
    push = np.full((2, 1), 0.3, dtype=np.float32)
    env = make_env(cfg, 2, 21, training=True)
    # the training env's cars draw the run's independent streams (suspension_env.agents.seeding): drive the same ones
    plain = ResidualVecEnv(make_vec_env("suspension_env/QuarterCar-v0", 2, seed=21, env_kwargs=kw,
                                        seeding="independent"), "lqr")
    base = ResidualVecEnv(make_vec_env("suspension_env/QuarterCar-v0", 2, seed=21, env_kwargs=kw,
                                       seeding="independent"), "lqr")
    env.reset(), plain.reset(), base.reset()
    for _ in range(20):
        _, r, _, _ = env.step(push)
        _, r_plain, _, _ = plain.step(push)
        _, r_base, _, _ = base.step(np.zeros((2, 1), dtype=np.float32))
        np.testing.assert_allclose(r, r_plain - r_base, rtol=1e-5, atol=1e-6)
    for e in (env, plain, base):
        e.close()


def test_reward_over_base_needs_a_base():
    with pytest.raises(ValueError, match="reward_over_base needs a policy_base"):
        train_config({"reward_over_base": True})


def test_an_ars_linear_residual_starts_at_its_base_trains_and_is_evaluated(tmp_path):
    """sb3-contrib's ARS with a linear policy (zero_policy: the residual starts at exactly zero) on the LQR."""
    env = {**TINY_ENV, **STATE}
    cfg = {"env_id": "suspension_env/QuarterCar-v0", "env": env, "algorithm": "ARS", "policy": "LinearPolicy",
           "policy_base": "lqr", "policy_base_kwargs": {"reward": {"travel": 40.0}}, "reward_over_base": True,
           "hyperparameters": {"n_delta": 2, "n_top": 2, "n_eval_episodes": 1, "zero_policy": True},
           "num_envs": 1, "timesteps": 600, "seed": 2, "normalize": {"observation": True, "reward": False},
           "eval": {"frequency": 200, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 0},
           "checkpoint_frequency": 200}
    path = tmp_path / "ars.yaml"
    path.write_text(yaml.safe_dump(cfg))
    run = tmp_path / "run"
    res = run_train("--config", str(path), "--run-dir", str(run))
    assert res.returncode == 0, res.stderr
    from sb3_contrib import ARS

    weights = ARS.load(str(run / "final" / "model.zip"), device="cpu").policy.parameters_to_vector()
    assert np.any(weights != 0.0)  # it learnt something: the candidates' returns differ
    from suspension_env.controllers.residual import ResidualPolicy
    from suspension_env.evaluation import evaluate
    from suspension_env.evaluation.policies import make_policy

    venv = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=2, vectorization_mode="vector_entry_point", **env)
    policy = make_policy(str(run / "final" / "model.zip"), venv)
    assert isinstance(policy, ResidualPolicy)
    # the base it was trained on, travel weight 40: not the textbook LQR
    assert json.loads((run / "final" / "model_base.json").read_text()) == {
        "policy_base": {"name": "lqr", "kwargs": {"reward": {"travel": 40.0}}}}
    np.testing.assert_allclose(policy.base.design.K, LQR(venv, reward={"travel": 40.0}).design.K)
    assert not np.allclose(policy.base.design.K, LQR(venv).design.K)
    venv.close()
    ev = evaluate("suspension_env/QuarterCar-v0", ["lqr", str(run / "final" / "model.zip")], episodes=2, seed=9,
                  env_kwargs=env, progress=False)
    assert len(ev.rows) == 3  # passive, lqr and the ARS residual


def test_a_tuned_base_is_the_design_its_task_ships_and_is_refused_off_task():
    from suspension_env.agents.factory import base_kwargs

    from suspension_env.resources import data_dir

    shipped = yaml.safe_load((data_dir("configs", "references") / "quarter_severe-v1.yaml").read_text())
    cfg = train_config({"env": {"config": "quarter_severe"}, "policy_base": "lqr", "policy_base_kwargs": "tuned"})
    assert base_kwargs(cfg) == shipped["references"]["lqr"]["kwargs"]
    off = train_config({"env": {"config": "quarter_severe", "episode_duration": 2.0}, "policy_base": "lqr",
                        "policy_base_kwargs": "tuned"})
    with pytest.raises(ValueError, match="policy_base_kwargs: tuned: the env .* is no benchmark task's env"):
        base_kwargs(off)
    with pytest.raises(ValueError, match="policy_base_kwargs must be a mapping of lqr's arguments or 'tuned'"):
        train_config({"policy_base": "lqr", "policy_base_kwargs": "best"})
    with pytest.raises(ValueError, match="policy_base_kwargs needs a policy_base"):
        train_config({"policy_base_kwargs": {"reward": {}}})
