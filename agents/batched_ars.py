"""sb3-contrib's ARS with a batched evaluator: every candidate's episodes at once, one car each.

sb3-contrib's :class:`~sb3_contrib.ARS` evaluates its ``2 n_delta`` candidates one after another, each on
``n_eval_episodes`` episodes of its env, one ``predict`` per step and candidate: on one car the Python of a
step costs more than the car (1.7 k steps/s measured). :class:`BatchedARS` keeps everything of sb3-contrib's
ARS (the sampling of the directions, the top-``n_top`` update scaled by the returns' spread, the schedules, the
saved model, the callbacks, the logger) and replaces only :meth:`evaluate_candidates`: the training env holds
``num_envs`` cars; candidate ``c``'s episode ``e`` is job ``c n_eval_episodes + e``, and the jobs run
``num_envs`` at a time (one round when ``num_envs`` is ``2 n_delta n_eval_episodes``, as the shipped configs
set it), the candidates' policies applied as one batched matrix product per layer (:class:`BatchedPolicy`).

What is the same: each job is one whole episode of the training env (the normalization's statistics update on
every car's observation, as sb3-contrib's single env would over its episodes), its return the sum of its
rewards (plus ``alive_bonus_offset`` per step), ``num_timesteps`` grows by the cars stepped, and the callbacks
see one ``on_step`` per vector step. What differs: the jobs of one round drive the roads of the round's cars,
not one road after another, and a round runs until its longest episode ends (a car whose episode ended early,
by termination, is stepped on but counts no more reward or steps).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from sb3_contrib import ARS
from stable_baselines3.common.callbacks import BaseCallback
from torch import nn

from .config import check_ars_width


class BatchedPolicy:
    """The forward pass of ``P`` weight vectors of one ARS policy (a ``Sequential`` of ``Linear`` layers and
    element-wise activations after the SB3 ``Flatten``), as batched matrix products: ``P`` groups of cars, the
    cars of group ``g`` driven by weight vector ``g``.

    The weights are sliced from each vector in ``policy.parameters()`` order, the order of
    ``parameters_to_vector``, which is how sb3-contrib's ARS stores its candidates. ``__call__`` maps the
    observations of ``P`` groups of ``k`` cars, shape ``(P * k, n_obs)``, to their actions ``(P * k, n_act)``,
    post-processed as SB3's ``predict`` does (``unscale_action`` of a squashed output, else clipped to the
    action space's bounds)."""

    def __init__(self, policy: nn.Module, weights: th.Tensor) -> None:
        if weights.ndim != 2:
            raise ValueError(f"weights must be (candidates, parameters), got shape {tuple(weights.shape)}")
        layers = list(policy.action_net)  # type: ignore[attr-defined, arg-type]
        self.steps: list[Any] = []
        offset = 0
        p = weights.shape[0]
        for layer in layers:
            if isinstance(layer, nn.Linear):
                n_w = layer.out_features * layer.in_features
                w = weights[:, offset:offset + n_w].reshape(p, layer.out_features, layer.in_features)
                offset += n_w
                b = None
                if layer.bias is not None:
                    b = weights[:, offset:offset + layer.out_features].reshape(p, 1, layer.out_features)
                    offset += layer.out_features
                self.steps.append((w.transpose(1, 2).contiguous(), b))
            elif sum(1 for _ in layer.parameters()) == 0:
                self.steps.append(layer)  # an element-wise activation: it takes any shape
            else:
                raise TypeError(f"BatchedPolicy: a {type(layer).__name__} layer with weights is not a Linear layer")
        if offset != weights.shape[1]:
            raise ValueError(f"BatchedPolicy: the policy has {offset} weights, the candidates {weights.shape[1]}")
        self.candidates = p
        self.policy = policy
        space = policy.action_space  # type: ignore[attr-defined]
        if not isinstance(space, spaces.Box):
            raise TypeError(f"BatchedPolicy: a Box action space, got {space}")
        self.low, self.high = space.low, space.high
        self.squash = bool(policy.squash_output)  # type: ignore[attr-defined]

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = th.as_tensor(obs, dtype=th.float32).reshape(self.candidates, -1, obs.shape[-1])
        with th.no_grad():
            for step in self.steps:
                if isinstance(step, tuple):
                    w, b = step
                    x = th.bmm(x, w) if b is None else th.baddbmm(b, x, w)
                else:
                    x = step(x)
        actions = x.reshape(obs.shape[0], -1).numpy()
        if self.squash:
            return self.policy.unscale_action(actions)  # type: ignore[attr-defined, no-any-return, operator]
        return np.clip(actions, self.low, self.high)


class BatchedARS(ARS):
    """sb3-contrib's ARS, its candidates evaluated in batches of ``env.num_envs`` cars (module docstring)."""

    def evaluate_candidates(self, candidate_weights: th.Tensor, callback: BaseCallback,
                            async_eval: Any = None) -> th.Tensor:
        if async_eval is not None:
            return super().evaluate_candidates(candidate_weights, callback, async_eval)
        env = self.env
        assert env is not None
        n = env.num_envs
        episodes = self.n_eval_episodes
        check_ars_width(n, self.n_delta, episodes)
        jobs = self.pop_size * episodes
        returns = np.zeros(jobs)
        lengths = np.zeros(jobs, dtype=np.int64)
        self.ep_info_buffer = []  # type: ignore[assignment]  # SB3 declares deque | None; _mimic_monitor_wrapper appends
        callback.on_rollout_start()
        for start in range(0, jobs, n):
            owner = th.arange(start, start + n) // episodes  # jobs are candidate-major: car j runs job start + j
            policy = BatchedPolicy(self.policy, candidate_weights[owner])
            # every car at an episode's start: learn's own reset (_setup_learn), or the autoresets of a round
            # whose cars all ended at one step; else (a car ended early) a reset
            obs = self._last_obs if self._last_obs is not None else env.reset()
            self._last_obs = None
            running = np.ones(n, dtype=bool)
            total = np.zeros(n)
            steps = np.zeros(n, dtype=np.int64)
            while running.any():
                obs, reward, done, _ = env.step(policy(np.asarray(obs)))
                total += np.where(running, reward, 0.0)
                steps += running
                self.num_timesteps += n
                callback.on_step()
                running &= ~np.asarray(done, dtype=bool)
            returns[start:start + n] = total
            lengths[start:start + n] = steps
            if np.all(steps == steps[0]):  # every car ended at the same step: the autoreset obs start the next
                self._last_obs = obs  # type: ignore[assignment]  # VecEnv's obs: the tuple case never occurs (a Box)
        per_candidate = (returns + self.alive_bonus_offset * lengths).reshape(self.pop_size, episodes).sum(axis=1)
        self._mimic_monitor_wrapper(returns, lengths)
        callback.on_rollout_end()
        return th.as_tensor(per_candidate, dtype=th.float32, device=self.device)
