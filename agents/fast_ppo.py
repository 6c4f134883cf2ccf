"""SB3's PPO with a batched rollout on the native vector env: the same algorithm, at the env's speed.

SB3's :meth:`~stable_baselines3.common.on_policy_algorithm.OnPolicyAlgorithm.collect_rollouts` is written for
any ``VecEnv``: after every vector step it walks the ``N`` per-env info dicts twice in Python (the episode
records for the logger, then the truncated episodes to bootstrap one at a time, each with its own value
forward pass). At ``N = 1024`` cars that walk and the dicts the adapter builds for it took 22 ms a step, the
batched physics 6 ms (profiled on 2 shared cores): SB3's rollout ran at 38 k steps/s, this one at 57 k.
:class:`FastPPO` keeps everything else of SB3's PPO (the ``ActorCriticPolicy``, the rollout buffer and its
GAE, the clipped-surrogate update, the schedules, the callbacks, the logger, the saved ``.zip``, which SB3's
``PPO.load`` and the evaluation tool read as a PPO model) and replaces only :meth:`collect_rollouts` by one
that treats the cars as one batch:

- one policy forward pass per vector step (as SB3's), the actions clipped to the action space;
- the episodes that ended at that step, found with one ``flatnonzero``; only their info dicts are read;
- the truncated ones bootstrapped as SB3 does (``r += gamma V(terminal obs)``, SB3 issue #633), their
  terminal observations stacked into one value forward pass.

What it computes is SB3's, step for step: the same actions from the same random stream, the same buffer
(the bootstrapped rewards equal to float32 rounding: one batched matrix product instead of one per car).
The training env it is given should build no per-car infos beyond what the adapter always adds
(``info_keys=()``, as :func:`suspension_env.agents.factory.make_env` does for it).
"""

from __future__ import annotations

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecEnv


class FastPPO(PPO):
    """SB3's PPO, its rollout collected as one batch of cars (module docstring). Takes PPO's arguments."""

    def collect_rollouts(self, env: VecEnv, callback: BaseCallback, rollout_buffer: RolloutBuffer,
                         n_rollout_steps: int) -> bool:
        if self.use_sde:  # gSDE's per-step noise resampling is SB3's own loop's business
            return super().collect_rollouts(env, callback, rollout_buffer, n_rollout_steps)
        assert self._last_obs is not None, "no previous observation: learn() resets the env first"
        if not isinstance(self.action_space, spaces.Box):
            raise TypeError(f"FastPPO: a Box action space, got {self.action_space}")
        policy = self.policy
        policy.set_training_mode(False)
        low, high = self.action_space.low, self.action_space.high
        rollout_buffer.reset()
        callback.on_rollout_start()
        for _ in range(n_rollout_steps):
            with th.no_grad():
                actions_t, values, log_probs = policy(th.as_tensor(self._last_obs, device=self.device))
            actions = actions_t.numpy()
            applied = policy.unscale_action(actions) if policy.squash_output else np.clip(actions, low, high)
            new_obs, rewards, dones, infos = env.step(applied)
            self.num_timesteps += env.num_envs
            callback.update_locals(locals())
            if not callback.on_step():
                return False
            ended = np.flatnonzero(dones)
            if ended.size:
                self._end_episodes(ended, infos, dones, rewards)
            rollout_buffer.add(self._last_obs, actions, rewards, self._last_episode_starts,  # type: ignore[arg-type]
                               values, log_probs)
            self._last_obs = new_obs  # type: ignore[assignment]
            self._last_episode_starts = dones
        with th.no_grad():
            values = policy.predict_values(th.as_tensor(new_obs, device=self.device))
        rollout_buffer.compute_returns_and_advantage(last_values=values, dones=dones)
        callback.update_locals(locals())
        callback.on_rollout_end()
        return True

    def _end_episodes(self, ended: np.ndarray, infos: list[dict], dones: np.ndarray, rewards: np.ndarray) -> None:
        """The episodes that ended at this step (``ended``: their env indices): their records to the logger's
        buffer, and each truncated one's reward bootstrapped with the value of its terminal observation, all in
        one forward pass (``rewards`` is changed in place)."""
        done_infos = [infos[i] for i in ended.tolist()]
        self._update_info_buffer(done_infos, dones[ended])
        cut = [(i, d["terminal_observation"]) for i, d in zip(ended.tolist(), done_infos, strict=True)
               if d.get("terminal_observation") is not None and d.get("TimeLimit.truncated", False)]
        if not cut:
            return
        idx = np.fromiter((i for i, _ in cut), dtype=np.int64, count=len(cut))
        terminal = th.as_tensor(np.stack([o for _, o in cut]), device=self.device)
        with th.no_grad():
            terminal_values = self.policy.predict_values(terminal).flatten().numpy()
        rewards[idx] += self.gamma * terminal_values
