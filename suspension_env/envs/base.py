"""The Gymnasium shell shared by every vehicle's environment (a core of one)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .config import EnvConfig, env_config
from .core import SuspensionCore


def scalar_info(signals: dict[str, Any], row: int = 0) -> dict[str, Any]:
    """Per-env info from batched info arrays: floats, and small arrays per corner."""
    out: dict[str, Any] = {}
    for key, val in signals.items():
        if isinstance(val, dict):
            out[key] = {k: float(v[row]) for k, v in val.items()}
        elif val.ndim == 1:
            out[key] = bool(val[row]) if val.dtype == bool else float(val[row])
        else:
            out[key] = val[row].copy()
    return out


class ObservationLayout:
    """Observation channel names and scales of an env holding a ``core`` (single or vector)."""

    core: SuspensionCore

    @property
    def observation_names(self) -> tuple[str, ...]:
        """Channel names of one env's observation vector (see the scales table)."""
        return self.core.obs.names

    @property
    def observation_scales(self) -> np.ndarray:
        """Physical value = observation * scale."""
        return self.core.obs.scales


class SuspensionEnv(ObservationLayout, gym.Env[np.ndarray, np.ndarray]):
    """Common implementation; see :class:`QuarterCarEnv` and :class:`HalfCarEnv` for the documentation."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 100}
    default_vehicle = "sedan_quarter"
    vehicle_kind: str | None = "quarter_car"  # None: any vehicle
    default_config: dict[str, Any] = {}  # top-level config defaults of this env (where a config does not set them)

    def __init__(self, config: EnvConfig | str | dict[str, Any] | None = None, render_mode: str | None = None,
                 **kwargs: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.render_mode = render_mode
        self.config = env_config(config, defaults={"vehicle": self.default_vehicle, **self.default_config}, **kwargs)
        self.core = SuspensionCore(self.config, 1)
        # one rendered frame per control step plays in real time
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / self.config.control_period}
        if self.vehicle_kind is not None and self.core.vehicle.kind != self.vehicle_kind:
            raise ValueError(f"{type(self).__name__} needs a {self.vehicle_kind.replace('_', ' ')} vehicle, "
                             f"got a {self.core.vehicle.kind.replace('_', ' ')} ({type(self.core.base_params).__name__})")
        nc = self.core.nc
        self.action_space = spaces.Box(-1.0, 1.0, shape=(nc,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(self.core.obs.size,), dtype=np.float32)
        self._idx = np.zeros(1, dtype=np.int64)
        self._ready = False
        self._view: Any = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self.core.reset(self._idx, [self.np_random], options)
        self._ready = True
        info: dict[str, Any] = {"speed": float(self.core.speed[0]), "road_class": self.core.road_class[0],
                                "params": self.core.params[0]}
        if self.config.road.events:  # the episode's events, fixed or drawn (road.events' layout)
            info["road_events"] = tuple(dict(e) for e in self.core.road_events[0])
        return self.core.observations[0].copy(), info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if not self._ready:
            raise RuntimeError("call reset() before step()")
        obs, reward, truncated, info = self.core.step_one(action)
        # the episode's own time limit: its road ends after episode_duration (config.n_steps control steps)
        if truncated:
            info["episode_metrics"] = self.core.episode_metrics(0)
        return obs, reward, False, truncated, info

    def render(self) -> np.ndarray | None:  # type: ignore[override,unused-ignore]  # gymnasium 1.2 types it RenderFrame
        """A side view of the car on the road (``rgb_array``: an (H, W, 3) uint8 frame; ``human``: a window)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; give render_mode='rgb_array' or 'human'")
            return None
        if not self._ready:
            raise RuntimeError("call reset() before render()")
        if self._view is None:
            from .rendering import SideView

            self._view = SideView(self.core, self.render_mode, self.metadata["render_fps"])
        return self._view.frame()

    def close(self) -> None:
        if self._view is not None:
            self._view.close()
            self._view = None

    def episode_metrics(self) -> dict[str, Any]:
        """Metrics of the episode so far (the same functions as the analysis tools)."""
        return self.core.episode_metrics(0)
