"""Training a residual policy: the env applies the base controller's action plus the policy's.

:class:`ResidualVecEnv` sits between the SB3 adapter of the native vector env and ``VecNormalize``:
it keeps the raw observation of every env, asks the base controller (built once from the native env)
for its action, and steps the env with :func:`suspension_env.controllers.residual.combine` of the two.
The policy sees the observations through :class:`~suspension_env.controllers.residual.PolicyInput`
(then normalized), as the evaluation tool shows them to it, and its actions are residuals.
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

    def __init__(self, venv: SuspensionVecEnv, base: str) -> None:
        if not isinstance(venv, SuspensionVecEnv):
            raise TypeError(f"ResidualVecEnv wraps a SuspensionVecEnv, got {type(venv).__name__}")
        super().__init__(venv)
        self.base_name = check_base(base)
        self.base = make_controller(self.base_name, venv.venv)
        self.policy_input = PolicyInput(self.base.layout, self.base.reader)
        self._obs: np.ndarray | None = None

    def reset(self) -> VecEnvObs:
        obs = self.venv.reset()
        self._obs = np.asarray(obs)
        return self.policy_input(self._obs)

    def step_async(self, actions: np.ndarray) -> None:
        if self._obs is None:
            raise RuntimeError("ResidualVecEnv: call reset() before step()")
        base_action, _ = self.base.predict(self._obs)
        self.venv.step_async(combine(base_action, actions))

    def step_wait(self) -> VecEnvStepReturn:
        obs, reward, done, infos = self.venv.step_wait()
        self._obs = np.asarray(obs)  # after an autoreset: the new episode's first observation
        for info in infos:
            if "terminal_observation" in info:
                info["terminal_observation"] = self.policy_input(info["terminal_observation"])
        return self.policy_input(self._obs), reward, done, infos

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        return self.venv.env_method(method_name, *method_args, indices=indices, **method_kwargs)
