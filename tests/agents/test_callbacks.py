"""The periodic evaluation measures every point of the learning curve on the evaluation tool's episodes."""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.evaluation import evaluate_policy

from agents.callbacks import SeededEvalCallback
from agents.config import train_config
from agents.factory import make_env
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
