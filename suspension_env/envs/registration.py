"""Gymnasium registration of the suspension environments (one place)."""

from __future__ import annotations

import importlib

from gymnasium.envs.registration import register, registry

#: env id -> (single env class, native vector env class), in suspension_env.envs
ENV_CLASSES: dict[str, tuple[str, str]] = {
    "suspension_env/QuarterCar-v0": ("QuarterCarEnv", "QuarterCarVectorEnv"),
    "suspension_env/HalfCar-v0": ("HalfCarEnv", "HalfCarVectorEnv"),
    "suspension_env/FullCar-v0": ("FullCarEnv", "FullCarVectorEnv"),
}
ENV_IDS: tuple[str, ...] = tuple(ENV_CLASSES)
MAX_EPISODE_STEPS = 1000  # default episode_duration 10 s / control_period 10 ms


def register_envs() -> None:
    """Register every env with a time limit and a native vector entry point (idempotent)."""
    for env_id, (single, vector) in ENV_CLASSES.items():
        if env_id in registry:
            continue
        register(
            id=env_id,
            entry_point=f"suspension_env.envs:{single}",
            vector_entry_point=f"suspension_env.envs:{vector}",
            max_episode_steps=MAX_EPISODE_STEPS,
        )


def env_id_for(vehicle_kind: str) -> str:
    """The registered env id whose env drives vehicles of ``vehicle_kind`` ("quarter_car", ...)."""
    envs = importlib.import_module("suspension_env.envs")  # the env classes
    for env_id, (single, _) in ENV_CLASSES.items():
        if getattr(getattr(envs, single), "vehicle_kind", None) == vehicle_kind:
            return env_id
    raise ValueError(f"no registered env drives a {vehicle_kind!r} vehicle; registered: {', '.join(ENV_IDS)}")
