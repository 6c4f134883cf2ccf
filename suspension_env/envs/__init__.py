"""Gymnasium environments: quarter car, half car, full car and any vehicle, single and native vector versions.

The names below load on first use (``suspension_env._lazy.attach`` reads these imports): ``import
suspension_env`` imports :mod:`.registration` through this package, and the env classes (with SciPy's signal
module and Numba behind them) load when an env is made or a name is read.
"""

from typing import TYPE_CHECKING

from .._lazy import attach

if TYPE_CHECKING:
    from .any_vehicle import VehicleEnv, VehicleVectorEnv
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
    "VehicleEnv",
    "VehicleVectorEnv",
    "env_config",
    "register_envs",
]
if not TYPE_CHECKING:  # type checkers read the imports above, not a __getattr__ that would accept any name
    __getattr__, __dir__ = attach(__name__)
