"""The periodic evaluation measures every point of the learning curve on the evaluation tool's episodes."""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.evaluation import evaluate_policy
from suspension_env.agents.callbacks import SeededEvalCallback
from suspension_env.agents.config import train_config
from suspension_env.agents.factory import make_env

from suspension_env.evaluation import evaluate

from .test_train import TINY_ENV


class Zero:
    """Zero action: the passive car."""

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return np.zeros((len(observation), 1), dtype=np.float32), state


def test_seeded_evaluations_repeat_the_evaluation_tools_episodes():
    cfg = train_config({"env": TINY_ENV, "eval": {"episodes": 3, "seed": 40}})
    env = make_env(cfg, 3, cfg.eval.seed, training=False)
    cb = SeededEvalCallback(env, seed=cfg.eval.seed, n_eval_episodes=3, eval_freq=1)
    runs = []
    for _ in range(2):  # what the callback does before each evaluation, then SB3's own evaluation
        cb.eval_env.seed(cb.seed)
        returns, _ = evaluate_policy(Zero(), cb.eval_env, n_eval_episodes=3, return_episode_rewards=True)
        runs.append(sorted(returns))
    ev = evaluate("suspension_env/QuarterCar-v0", ["passive"], episodes=3, seed=40, env_kwargs=TINY_ENV,
                  progress=False)
    want = sorted(ev.results["passive"].returns.tolist())
    np.testing.assert_allclose(runs[0], want, rtol=1e-5)
    np.testing.assert_allclose(runs[1], want, rtol=1e-5)
    env.close()


def test_critic_warmup_freezes_the_policy_and_trains_the_value_function():
    import torch
    from suspension_env.agents.callbacks import CriticWarmup
    from suspension_env.agents.factory import make_model

    cfg = train_config({"env": TINY_ENV, "hyperparameters": {"n_steps": 16, "batch_size": 32, "n_epochs": 2},
                        "net_arch": [8], "num_envs": 2, "critic_warmup": 64})
    env = make_env(cfg, 2, 3, training=True)
    model = make_model(cfg, env, tensorboard_log=None)
    pi = lambda: torch.cat([p.detach().flatten().clone() for p in  # noqa: E731
                            [*model.policy.mlp_extractor.policy_net.parameters(), *model.policy.action_net.parameters(),
                             model.policy.log_std]])
    vf = lambda: torch.cat([p.detach().flatten().clone() for p in model.policy.value_net.parameters()])  # noqa: E731
    pi0, vf0 = pi(), vf()
    model.learn(total_timesteps=64, callback=CriticWarmup(64))  # two updates, both inside the warm-up
    assert torch.equal(pi(), pi0) and not torch.equal(vf(), vf0)
    model.learn(total_timesteps=64, callback=CriticWarmup(64), reset_num_timesteps=False)  # past it
    assert not torch.equal(pi(), pi0)
    env.close()


def test_action_noise_is_for_td3():
    import pytest

    with pytest.raises(ValueError, match="action_noise .* applies to TD3"):
        train_config({"algorithm": "SAC", "action_noise": 0.1, "hyperparameters": {}})
    assert train_config({"algorithm": "TD3", "action_noise": 0.1, "hyperparameters": {}}).action_noise == 0.1
