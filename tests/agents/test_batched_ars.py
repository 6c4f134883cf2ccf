"""The batched ARS evaluator (``suspension_env.agents.batched_ars``): against sb3-contrib's own one-candidate-at-a-time path.

The references are sb3-contrib's and SB3's code: each candidate's policy loaded into sb3-contrib's ARS policy
(``load_from_vector``) and run by SB3's ``predict`` / ``evaluate_policy`` on a one-car env seeded as the
batched car that ran it."""

from __future__ import annotations

import numpy as np
import pytest
import torch as th
from suspension_env.agents.batched_ars import BatchedARS, BatchedPolicy
from suspension_env.agents.config import train_config
from suspension_env.agents.vec_env import make_vec_env

ENV = {"config": "quarter_severe", "episode_duration": 0.5, "warmup": 0.0}


def model(num_envs: int, policy: str = "LinearPolicy", n_delta: int = 2, episodes: int = 1,
          seed: int = 40) -> BatchedARS:
    env = make_vec_env("suspension_env/QuarterCar-v0", num_envs, env_kwargs=ENV)  # seeded by the model: seed + i
    kwargs = {"net_arch": [5, 3]} if policy == "MlpPolicy" else {}
    return BatchedARS(policy, env, n_delta=n_delta, n_top=n_delta, n_eval_episodes=episodes, seed=seed,
                      policy_kwargs=kwargs, device="cpu")


def candidates(m: BatchedARS, scale: float) -> th.Tensor:
    gen = th.Generator().manual_seed(7)
    return scale * th.randn(m.pop_size, m.n_params, generator=gen)


@pytest.mark.parametrize("policy", ["LinearPolicy", "MlpPolicy"])
def test_the_batched_forward_pass_is_each_candidates_own_predict(policy):
    m = model(4, policy)
    weights = candidates(m, 300.0)  # large: some actions saturate, so the clipping is tested too
    obs = np.random.default_rng(1).normal(size=(m.pop_size, m.observation_space.shape[0])).astype(np.float32)
    batched = BatchedPolicy(m.policy, weights)(obs)
    for c in range(m.pop_size):
        m.policy.load_from_vector(weights[c].numpy())
        own, _ = m.policy.predict(obs[c:c + 1], deterministic=True)
        np.testing.assert_allclose(batched[c:c + 1], own, rtol=1e-5, atol=1e-4)
    assert np.any(np.abs(batched) == m.action_space.high[0])  # some clipped at the bound


@pytest.mark.parametrize("width", [4, 2, 1])
def test_each_candidates_return_is_sb3s_evaluation_of_it_on_the_car_that_ran_it(width):
    """Round r's car j runs candidate r * width + j on its (r + 1)-th episode (offset seeding: car j's stream
    is seeded 40 + j; a round goes on from the autoreset of the last): SB3's evaluate_policy of that candidate
    on a one-car env seeded 40 + j must give it as that env's (r + 1)-th episode return."""
    from stable_baselines3.common.evaluation import evaluate_policy

    m = model(width)
    weights = candidates(m, 0.5)
    returns = m.evaluate_candidates(weights, callback_stub(m), None).numpy()
    assert m.num_timesteps == m.pop_size * 50  # 0.5 s at 100 Hz per candidate episode
    for c in range(m.pop_size):
        r, j = divmod(c, width)
        one = make_vec_env("suspension_env/QuarterCar-v0", 1, seed=40 + j, env_kwargs=ENV)
        m.policy.load_from_vector(weights[c].numpy())
        rets, _ = evaluate_policy(m.policy, one, n_eval_episodes=r + 1, return_episode_rewards=True, warn=False)
        assert returns[c] == pytest.approx(rets[r], rel=1e-6)
        one.close()


def test_episodes_per_candidate_are_summed_over_consecutive_cars():
    m = model(4, n_delta=1, episodes=2)  # candidate 0 on cars 0-1, candidate 1 on cars 2-3
    weights = th.zeros(2, m.n_params)
    returns = m.evaluate_candidates(weights, callback_stub(m), None).numpy()
    from stable_baselines3.common.evaluation import evaluate_policy

    m.policy.load_from_vector(weights[0].numpy())
    per_car = []
    for j in range(4):
        one = make_vec_env("suspension_env/QuarterCar-v0", 1, seed=40 + j, env_kwargs=ENV)
        (ret,), _ = evaluate_policy(m.policy, one, n_eval_episodes=1, return_episode_rewards=True, warn=False)
        per_car.append(ret)
    np.testing.assert_allclose(returns, [per_car[0] + per_car[1], per_car[2] + per_car[3]], rtol=1e-6)


def test_a_width_that_does_not_divide_the_candidate_episodes_is_refused_by_name():
    with pytest.raises(ValueError, match=r"num_envs: .* = 32 candidate episodes .* must divide 32 .*got 5"):
        train_config("quarter_severe_ars", num_envs=5)


def callback_stub(m: BatchedARS):
    from stable_baselines3.common.callbacks import BaseCallback

    class Count(BaseCallback):
        def _on_step(self) -> bool:
            return True

    cb = Count()
    m._setup_learn(10**6, None)  # what learn does first: the info buffers, the env's first reset
    cb.init_callback(m)
    return cb
