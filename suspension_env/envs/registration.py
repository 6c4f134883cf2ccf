"""Gymnasium registration of the suspension environments (one place).

The envs are registered without a fixed ``max_episode_steps``: an episode's length is part of its config
(``episode_duration / control_period`` control steps, :attr:`~suspension_env.envs.EnvConfig.n_steps`), and
the env truncates it there itself, with ``info["episode_metrics"]``. A fixed registered limit would cut
every episode that is longer than it (``control_period=0.005``, ``episode_duration=20``) without its
metrics. ``gym.make(..., max_episode_steps=N)`` still adds Gymnasium's ``TimeLimit``, which knows nothing of
the metrics: to end episodes earlier with their metrics, set ``episode_duration`` instead (for the native
vector env, ``max_episode_steps`` is the env's own argument and its truncations carry the metrics).
"""

from __future__ import annotations

import importlib
from typing import Any

from gymnasium.envs.registration import register, registry

#: env id -> (single env class, native vector env class), in suspension_env.envs
ENV_CLASSES: dict[str, tuple[str, str]] = {
    "suspension_env/QuarterCar-v0": ("QuarterCarEnv", "QuarterCarVectorEnv"),
    "suspension_env/HalfCar-v0": ("HalfCarEnv", "HalfCarVectorEnv"),
    "suspension_env/FullCar-v0": ("FullCarEnv", "FullCarVectorEnv"),
    # any vehicle as data: gym.make("suspension_env/Vehicle-v0", vehicle="truck_3axle")
    "suspension_env/Vehicle-v0": ("VehicleEnv", "VehicleVectorEnv"),
}
#: the env of a vehicle no kind-specific env drives
GENERIC_ENV_ID = "suspension_env/Vehicle-v0"
#: the envs of the three classic vehicles, each with its own default vehicle and reward weights
ENV_IDS: tuple[str, ...] = tuple(e for e in ENV_CLASSES if e != GENERIC_ENV_ID)
#: every registered id (:data:`ENV_IDS` and :data:`GENERIC_ENV_ID`)
ALL_ENV_IDS: tuple[str, ...] = tuple(ENV_CLASSES)
MAX_EPISODE_STEPS: int  # computed on first use (__getattr__): the config module is not imported to register


def __getattr__(name: str) -> Any:
    """``MAX_EPISODE_STEPS``: control steps of an episode of the default config (episode_duration 10 s /
    control_period 10 ms = 1000); an env's own episode length is its config's ``n_steps``. Computed when first
    read, so that registering (``import suspension_env``) does not import the config and what it imports."""
    if name == "MAX_EPISODE_STEPS":
        from .config import EnvConfig

        globals()[name] = value = EnvConfig().n_steps
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def register_envs() -> None:
    """Register every env, with a native vector entry point and its episode's own time limit (idempotent)."""
    for env_id, (single, vector) in ENV_CLASSES.items():
        if env_id in registry:
            continue
        register(
            id=env_id,
            entry_point=f"suspension_env.envs:{single}",
            vector_entry_point=f"suspension_env.envs:{vector}",
            max_episode_steps=None,  # the env truncates at the end of its episode (episode_duration)
        )


def env_id_for(vehicle_kind: str) -> str:
    """The registered env id whose env drives vehicles of ``vehicle_kind`` ("quarter_car", ...); for any other
    vehicle (an axle vehicle such as ``truck_3axle``), :data:`GENERIC_ENV_ID`."""
    envs = importlib.import_module("suspension_env.envs")  # the env classes
    for env_id, (single, _) in ENV_CLASSES.items():
        if getattr(getattr(envs, single), "vehicle_kind", None) == vehicle_kind:
            return env_id
    return GENERIC_ENV_ID
