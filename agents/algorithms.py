"""The training algorithms: one registry of name -> class and engine (as the RL Zoo's ``ALGOS``).

A training config's ``algorithm`` is a key of :data:`ALGORITHMS`. Its :class:`Algorithm` says which engine
trains it (``sb3``: :mod:`suspension_env.agents.sb3`, Stable-Baselines3's learning loop; ``rllib``:
:mod:`suspension_env.agents.rllib`, RLlib's), where its class is (a ``module:attribute`` entry point,
imported only when the class is needed, so reading the registry needs neither torch nor Ray), the policies
it takes on the envs' Box observations, whether it learns off-policy (a replay buffer in every checkpoint),
and, when its hyperparameters are not its class's constructor arguments, the names it takes. The config's
validation, the model factory, the ``train`` command's help and the API docs read this table; a new
algorithm is one entry here.

This module imports nothing of the package: every other training module may import it.
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

#: the training engines, each one module of the package
ENGINES: tuple[str, ...] = ("sb3", "rllib")

#: the constructor arguments a config never sets through ``hyperparameters`` (it sets them itself)
RESERVED: frozenset[str] = frozenset({"policy", "env", "seed", "policy_kwargs", "tensorboard_log", "verbose", "device",
                                      "_init_setup_model"})


@dataclass(frozen=True)
class Algorithm:
    """One trainable algorithm: its engine, its class and what it takes."""

    name: str
    engine: str  # one of ENGINES
    #: ``module:attribute`` of its class; a module starting with "." is relative to this package
    entry_point: str
    policies: tuple[str, ...]  # the policy classes it takes for the envs' Box observations
    off_policy: bool = False  # a replay buffer, saved with every checkpoint
    #: the hyperparameters it takes when they are not its class's constructor arguments: the SB3 name -> the
    #: engine's own (None: the constructor's parameters, less :data:`RESERVED`)
    hyperparameters: Mapping[str, str] | None = None
    summary: str = ""  # one line for the docs and the command's help

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise TypeError(f"Algorithm.name must be a non-empty string, got {self.name!r}")
        if self.engine not in ENGINES:
            raise ValueError(f"Algorithm {self.name}: engine must be one of {ENGINES}, got {self.engine!r}")
        module, _, attribute = self.entry_point.partition(":")
        if not module or not attribute:
            raise ValueError(f"Algorithm {self.name}: entry_point must be 'module:attribute', got {self.entry_point!r}")
        if not self.policies or not all(isinstance(p, str) for p in self.policies):
            raise ValueError(f"Algorithm {self.name}: policies must be a non-empty tuple of names, got {self.policies!r}")
        if self.hyperparameters is not None:
            object.__setattr__(self, "hyperparameters", MappingProxyType(dict(self.hyperparameters)))

    def load(self) -> Any:
        """The algorithm's class (imports its engine's libraries: torch and SB3, or Ray)."""
        module, _, attribute = self.entry_point.partition(":")
        return getattr(importlib.import_module(module, package=__package__), attribute)

    def hyperparameter_names(self) -> frozenset[str]:
        """The keys a config's ``hyperparameters`` may hold for this algorithm."""
        if self.hyperparameters is not None:
            return frozenset(self.hyperparameters)
        return frozenset(inspect.signature(self.load()).parameters) - RESERVED


#: SB3's PPO hyperparameter -> RLlib's ``PPOConfig.training()`` argument (one config trains either engine)
RLLIB_PPO_HYPERPARAMETERS: Mapping[str, str] = MappingProxyType({
    "learning_rate": "lr", "gamma": "gamma", "gae_lambda": "lambda_", "clip_range": "clip_param",
    "ent_coef": "entropy_coeff", "vf_coef": "vf_loss_coeff", "max_grad_norm": "grad_clip", "n_epochs": "num_epochs",
    "batch_size": "minibatch_size", "n_steps": "rollout_fragment_length",
})

_ENTRIES = (
    Algorithm("PPO", "sb3", "stable_baselines3:PPO", ("MlpPolicy",), summary="Stable-Baselines3's PPO"),
    Algorithm("FastPPO", "sb3", ".fast_ppo:FastPPO", ("MlpPolicy",),
              summary="SB3's PPO, its rollout collected as one batch of cars (saves an SB3 PPO zip)"),
    Algorithm("SAC", "sb3", "stable_baselines3:SAC", ("MlpPolicy",), off_policy=True, summary="Stable-Baselines3's SAC"),
    Algorithm("TD3", "sb3", "stable_baselines3:TD3", ("MlpPolicy",), off_policy=True, summary="Stable-Baselines3's TD3"),
    Algorithm("ARS", "sb3", ".batched_ars:BatchedARS", ("LinearPolicy", "MlpPolicy"),
              summary="sb3-contrib's augmented random search, its candidates evaluated as one batch of cars"),
    Algorithm("rllib_ppo", "rllib", "ray.rllib.algorithms.ppo:PPO", ("MlpPolicy",),
              hyperparameters=RLLIB_PPO_HYPERPARAMETERS, summary="RLlib's PPO on the new API stack (the ray extra)"),
)

#: every algorithm a training config may name, by name
ALGORITHMS: Mapping[str, Algorithm] = MappingProxyType({a.name: a for a in _ENTRIES})


def algorithm(name: Any) -> Algorithm:
    """The registered algorithm ``name`` (``TypeError`` for a non-string, ``ValueError`` for an unknown name,
    both naming the ``algorithm`` key)."""
    if not isinstance(name, str):
        raise TypeError(f"algorithm must be one of {list(ALGORITHMS)}, got {type(name).__name__} {name!r}")
    if name not in ALGORITHMS:
        raise ValueError(f"algorithm must be one of {list(ALGORITHMS)}, got {name!r}")
    return ALGORITHMS[name]


def engine_algorithms(engine: str) -> tuple[str, ...]:
    """The names of the algorithms ``engine`` trains."""
    return tuple(name for name, a in ALGORITHMS.items() if a.engine == engine)


__all__ = ["ALGORITHMS", "ENGINES", "RESERVED", "RLLIB_PPO_HYPERPARAMETERS", "Algorithm", "algorithm",
           "engine_algorithms"]
