"""Frame-stacking policies (suspension_env.evaluation.frames): the evaluation gives a model the stack SB3's
VecFrameStack gave it in training."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401 - registers the env ids
from suspension_env.evaluation.frames import (
    FrameStackPolicy,
    check_frame_stack,
    frames_path,
    load_frame_stack,
    save_frame_stack,
)

ENV = {"config": "quarter_class_c", "episode_duration": 0.3, "warmup": 0.1}


class Recorder:
    """A stateless policy that records what it is shown and acts with a fixed pseudo-random sequence."""

    def __init__(self, n_envs: int) -> None:
        self.seen: list[np.ndarray] = []
        self.rng = np.random.default_rng(4)
        self.n = n_envs

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        self.seen.append(np.array(obs))
        return self.rng.uniform(-1, 1, (self.n, 1)).astype(np.float32), None


def test_the_stack_is_the_one_sb3_vecframestack_builds_across_episode_ends():
    """SB3's VecFrameStack over the SB3 adapter (same-step autoreset: zeros, then the new episode's first
    observation) and FrameStackPolicy over the native env (its stack cleared at each episode start), driven
    by the same actions on the same seeds through three episodes: the same stacks, to the bit."""
    from stable_baselines3.common.vec_env import VecFrameStack
    from suspension_env.agents.vec_env import make_vec_env

    n_envs, n_stack, steps = 3, 4, 95  # 30-step episodes: three episode ends
    sb3 = VecFrameStack(make_vec_env("suspension_env/QuarterCar-v0", n_envs, seed=11, env_kwargs=ENV), n_stack)
    native = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=n_envs, vectorization_mode="vector_entry_point",
                          **ENV)
    rec = Recorder(n_envs)
    policy = FrameStackPolicy(rec, n_stack, native.single_observation_space.shape[0])
    reference = [np.asarray(sb3.reset())]
    obs, _ = native.reset(seed=[11 + i for i in range(n_envs)])
    state, start = None, np.ones(n_envs, dtype=bool)
    actions = []
    for _ in range(steps):
        action, state = policy.predict(obs, state=state, episode_start=start)
        actions.append(action)
        obs, _, term, trunc, _ = native.step(action)
        start = term | trunc
        if start.any():  # the native env resets on the next step: that step's observation starts the episode
            obs, _, _, _, _ = native.step(np.zeros((n_envs, 1), np.float32))
        reference.append(np.asarray(sb3.step(action)[0]))
    assert len(rec.seen) == steps
    for t in range(steps):
        np.testing.assert_array_equal(rec.seen[t], reference[t], err_msg=f"step {t}")
    assert np.any(rec.seen[31][:, :6] == 0) and np.all(rec.seen[29][:, :6] != 0)  # a fresh stack at the reset


def test_single_observations_and_a_bad_state_are_handled():
    rec = Recorder(1)
    policy = FrameStackPolicy(rec, 2, 3)
    a, s = policy.predict(np.array([1.0, 2.0, 3.0]))
    assert a.shape == (1,) and s.shape == (1, 6) and np.array_equal(rec.seen[-1], [[0, 0, 0, 1, 2, 3]])
    policy.predict(np.array([4.0, 5.0, 6.0]), state=s)
    assert np.array_equal(rec.seen[-1], [[1, 2, 3, 4, 5, 6]])
    with pytest.raises(ValueError, match="state must be the stack"):
        policy.predict(np.zeros(3), state=np.zeros((1, 5)))
    with pytest.raises(ValueError, match=r"observation must have shape \(3,\)"):
        policy.predict(np.zeros(4))
    with pytest.raises(ValueError, match=r"episode_start must have one flag per observation \(1\)"):
        policy.predict(np.zeros(3), state=s, episode_start=np.ones(2, dtype=bool))
    with pytest.raises(ValueError, match="n_obs must be"):
        FrameStackPolicy(rec, 2, 0)


def test_a_stacked_model_without_its_record_is_refused_naming_the_record(tmp_path):
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecFrameStack
    from suspension_env.agents.vec_env import make_vec_env

    from suspension_env.evaluation.policies import load_model

    stacked = VecFrameStack(make_vec_env("suspension_env/QuarterCar-v0", 1, seed=0, env_kwargs=ENV), 2)
    PPO("MlpPolicy", stacked, n_steps=8, batch_size=8, device="cpu").save(tmp_path / "m.zip")
    env = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=1, vectorization_mode="vector_entry_point", **ENV)
    with pytest.warns(UserWarning, match="pickled code"), \
            pytest.raises(ValueError, match=r"observes shape \(12,\), the env \(6,\).*m_frames\.json is missing"):
        load_model(str(tmp_path / "m.zip"), env)
    save_frame_stack(tmp_path / "m.zip", 2)
    with pytest.warns(UserWarning, match="pickled code"):
        assert load_model(str(tmp_path / "m.zip"), env, frame_stack=2).observation_space.shape == (12,)


def test_the_record_round_trips_and_bad_records_are_named(tmp_path):
    model = tmp_path / "m.zip"
    assert load_frame_stack(model) == 1  # no record: one observation
    save_frame_stack(model, 4)
    assert frames_path(model) == tmp_path / "m_frames.json" and load_frame_stack(model) == 4
    for text in ('{"frame_stack": 0}', '{"frame_stack": "4"}', '{"n": 4}', "not json"):
        frames_path(model).write_text(text)
        with pytest.raises(ValueError, match="m_frames.json"):
            load_frame_stack(model)
    with pytest.raises(TypeError, match="frame_stack must be an integer"):
        check_frame_stack(2.0)
    with pytest.raises(ValueError, match=r"frame_stack must be in \[1, 128\]"):
        check_frame_stack(129)
