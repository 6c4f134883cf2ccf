"""Gymnasium environments: quarter car, half car and full car, single and native vector versions."""

from .base import SuspensionEnv
from .config import ActuatorConfig, EnvConfig, ObservationConfig, RewardConfig, RoadConfig, env_config
from .core import SuspensionCore
from .full_car import FullCarEnv, FullCarVectorEnv
from .half_car import HalfCarEnv
from .quarter_car import QuarterCarEnv
from .registration import ENV_IDS, MAX_EPISODE_STEPS, register_envs
from .reward import REWARD_TERMS
from .vector import HalfCarVectorEnv, QuarterCarVectorEnv, SuspensionVectorEnv

__all__ = [
    "ENV_IDS",
    "MAX_EPISODE_STEPS",
    "REWARD_TERMS",
    "ActuatorConfig",
    "EnvConfig",
    "FullCarEnv",
    "FullCarVectorEnv",
    "HalfCarEnv",
    "HalfCarVectorEnv",
    "ObservationConfig",
    "QuarterCarEnv",
    "QuarterCarVectorEnv",
    "RewardConfig",
    "RoadConfig",
    "SuspensionCore",
    "SuspensionEnv",
    "SuspensionVectorEnv",
    "env_config",
    "register_envs",
]
