"""Training a residual policy: the env applies the base controller's action plus the policy's.

:class:`ResidualVecEnv` sits between the SB3 adapter of the native vector env and ``VecNormalize``:
it keeps the raw observation of every env, asks the base controller (built once from the native env)
for its action, and steps the env with :func:`suspension_env.controllers.residual.combine` of the two.
The policy sees the observations through :class:`~suspension_env.controllers.residual.PolicyInput`
(then normalized), as the evaluation tool shows them to it, and its actions are residuals.

**Reward relative to the base on the same road** (``shadow``, the train config's
``reward_over_base: true``): a second set of N cars, seeded like the first and driven by the base
controller alone, drives the same roads (the road and the speed are drawn from each env's generator
at reset and do not depend on the actions, so equal seeds and synchronous resets give equal roads),
and the policy is trained on ``r - r_shadow``. The shadow's reward is a function of the road alone,
independent of the policy's actions, so subtracting it changes no optimal policy and biases no policy
gradient; it removes from the returns the road-driven part common to both cars, which on these tasks
dwarfs the effect of a residual (the critic explains almost none of the raw return's variance). The
per-episode returns reported to the logger (``rollout/ep_rew_mean``) remain the env's own.

A recurrent base (the wheelbase LQR's road memory) keeps one state for the policy's cars and one for the
shadow cars, reset car by car where an episode ended (the native env resets a car the step it ends).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnvWrapper
from stable_baselines3.common.vec_env.base_vec_env import VecEnvObs, VecEnvStepReturn

from suspension_env.controllers import make_controller
from suspension_env.controllers.residual import PolicyInput, check_base, combine

from .vec_env import SuspensionVecEnv


class ResidualVecEnv(VecEnvWrapper):
    """Apply ``combine(base(obs), action)`` to a :class:`SuspensionVecEnv` (raw, unnormalized observations)."""

    def __init__(self, venv: SuspensionVecEnv, base: str, shadow: SuspensionVecEnv | None = None,
                 base_kwargs: dict[str, Any] | None = None) -> None:
        if not isinstance(venv, SuspensionVecEnv):
            raise TypeError(f"ResidualVecEnv wraps a SuspensionVecEnv, got {type(venv).__name__}")
        if shadow is not None and (not isinstance(shadow, SuspensionVecEnv) or shadow.num_envs != venv.num_envs):
            raise TypeError(f"shadow must be a SuspensionVecEnv of {venv.num_envs} envs like venv, got {shadow!r}")
        super().__init__(venv)
        self.base_name = check_base(base)
        self.base_kwargs = dict(base_kwargs or {})  # the base's design (a tuned LQR's weights); {}: textbook
        self.base = make_controller(self.base_name, venv.venv, **self.base_kwargs)
        self.policy_input = PolicyInput(self.base.layout, self.base.reader)
        self.shadow = shadow
        self._obs: np.ndarray | None = None
        self._shadow_obs: np.ndarray | None = None
        self._state: Any = None  # the base's recurrent state for the policy's cars (None: new episodes or none)
        self._shadow_state: Any = None
        self._starts = np.ones(venv.num_envs, dtype=bool)  # the cars whose episode starts at the next step

    def seed(self, seed: int | None = None) -> Any:
        if self.shadow is not None:
            self.shadow.seed(seed)
        return self.venv.seed(seed)

    def reset(self) -> VecEnvObs:
        obs = self.venv.reset()
        self._obs = np.asarray(obs)
        self._state = self._shadow_state = None
        self._starts[:] = True
        if self.shadow is not None:
            self._shadow_obs = np.asarray(self.shadow.reset())
        return self.policy_input(self._obs)

    def step_async(self, actions: np.ndarray) -> None:
        if self._obs is None:
            raise RuntimeError("ResidualVecEnv: call reset() before step()")
        base_action, self._state = self.base.predict(self._obs, state=self._state, episode_start=self._starts)
        self.venv.step_async(combine(base_action, actions))
        if self.shadow is not None:
            assert self._shadow_obs is not None
            shadow_action, self._shadow_state = self.base.predict(self._shadow_obs, state=self._shadow_state,
                                                                  episode_start=self._starts)
            self.shadow.step_async(shadow_action)

    def step_wait(self) -> VecEnvStepReturn:
        obs, reward, done, infos = self.venv.step_wait()
        if self.shadow is not None:
            shadow_obs, shadow_reward, shadow_done, _ = self.shadow.step_wait()
            self._shadow_obs = np.asarray(shadow_obs)
            if not np.array_equal(done, shadow_done):
                raise RuntimeError("ResidualVecEnv: the shadow cars' episodes went out of step with the policy's")
            reward = reward - shadow_reward
        self._obs = np.asarray(obs)  # after an autoreset: the new episode's first observation
        self._starts = np.asarray(done, dtype=bool).copy()
        for info in infos:
            if "terminal_observation" in info:
                info["terminal_observation"] = self.policy_input(info["terminal_observation"])
        return self.policy_input(self._obs), reward, done, infos

    def close(self) -> None:
        if self.shadow is not None:
            self.shadow.close()
        self.venv.close()
