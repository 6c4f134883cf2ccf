"""Native vector environments: N cars in one :class:`~suspension_env.envs.core.SuspensionCore`.

Same physics, roads, reward and observations as the single envs (the single env is a core of one).
Env ``i`` draws its randomness from its own generator seeded ``seed + i``, as
:class:`gymnasium.vector.SyncVectorEnv` seeds its sub-envs, so a vector env matches N single envs
step for step, to the bit, a vehicle randomization included (each car's outputs are computed as in a batch of
its parameter set alone, :func:`~suspension_env.envs.kernels.column_basis`); only cars whose parameters mix a
structural value, such as a tire damping of 0, with other values differ by rounding in some outputs.
Episodes are truncated after ``max_episode_steps`` and reset on the next step (Gymnasium's next-step autoreset).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..validation import check_int
from .base import ObservationLayout, scalar_info
from .config import EnvConfig, env_config
from .core import SuspensionCore, check_action_type
from .half_car import HALF_CAR_DEFAULTS


class SuspensionVectorEnv(ObservationLayout, VectorEnv):
    """Batched suspension env; see :class:`~suspension_env.envs.QuarterCarEnv` for spaces and reward.

    ``num_threads`` (default 1, at most Numba's pool, ``NUMBA_NUM_THREADS``): the threads of a wide step and reset.
    With 2 or more, a call on :data:`~suspension_env.envs.core.PARTS_MIN` or more cars (a step, a reset's warm-up)
    runs in parts on that many threads (:func:`~suspension_env.envs.kernels.run_parts`), and a reset of
    :data:`~suspension_env.envs.core.REALIZE_PARTS_MIN` or more episodes makes their roads in parts
    (:mod:`~suspension_env.envs.threads`); each car's results are the same to the bit. On a machine whose other
    cores are busy a part waits for its thread (measured with a busy loop on the other core of two: half the
    one-thread rate). The parts run on Numba's threading layer (OpenMP or TBB where available; with its built-in
    ``workqueue`` layer, which is not thread-safe, two Python threads must not step such envs at the same time).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    default_vehicle = "sedan_quarter"
    vehicle_kind: str | None = "quarter_car"  # None: any vehicle
    default_config: dict[str, Any] = {}  # top-level config defaults of this env (where a config does not set them)

    def __init__(self, num_envs: int = 1, config: EnvConfig | str | dict[str, Any] | None = None,
                 max_episode_steps: int | None = None, render_mode: str | None = None, num_threads: int = 1,
                 **kwargs: Any) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode must be None for the vector env, got {render_mode!r}")
        num_envs = check_int("num_envs", num_envs, minimum=1)
        self.config = env_config(config, defaults={"vehicle": self.default_vehicle, **self.default_config}, **kwargs)
        self.core = SuspensionCore(self.config, num_envs, num_threads)
        if self.vehicle_kind is not None and self.core.vehicle.kind != self.vehicle_kind:
            raise ValueError(f"{type(self).__name__} needs a {self.vehicle_kind.replace('_', ' ')} vehicle, "
                             f"got a {self.core.vehicle.kind.replace('_', ' ')}")
        self.num_envs = self.core.num_envs
        if max_episode_steps is None:
            max_episode_steps = self.core.n_ctrl
        max_episode_steps = check_int("max_episode_steps", max_episode_steps, minimum=1)
        # an episode ends at the time limit or where its road ends (episode_duration), whichever is first
        max_episode_steps = min(int(max_episode_steps), self.core.n_ctrl)
        self.max_episode_steps = int(max_episode_steps)
        nc = self.core.nc
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(nc,), dtype=np.float32)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, shape=(self.core.obs.size,), dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.render_mode = None
        self._rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self._done = np.zeros(self.num_envs, dtype=bool)
        self._any_done = False
        self._all = np.arange(self.num_envs)
        self._ready = False

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        if seed is not None:
            self._rngs = [seeding.np_random(s)[0] for s in self._seeds(seed)]
        self.core.reset(self._all, self._rngs, options)
        self._done[:] = False
        self._any_done = False
        self._ready = True
        info: dict[str, Any] = {"speed": self.core.speed.copy()}
        if self.config.road.events:  # each env's events, fixed or drawn (road.events' layout)
            info["road_events"] = np.empty(self.num_envs, dtype=object)
            info["road_events"][:] = [tuple(dict(e) for e in ev) for ev in self.core.road_events]
            info["_road_events"] = np.ones(self.num_envs, dtype=bool)
        return self.core.observations.copy(), info

    def road_events(self, i: int) -> tuple[dict[str, Any], ...]:
        """The events of env ``i``'s current episode (fixed, or drawn by ``road.events``' layout; also after an
        autoreset), as event mappings with positions from the leading wheel at the start of the episode."""
        i = check_int("i", i, minimum=0)
        if i >= self.num_envs:
            raise ValueError(f"i must be an env index from 0 to {self.num_envs - 1}, got {i}")
        return tuple(dict(e) for e in self.core.road_events[i])

    def _seeds(self, seed: Any) -> list[int]:
        """One seed per env from ``seed``: an int ``s`` (env ``i`` gets ``s + i``) or a list/array of
        ``num_envs`` ints, each >= 0."""
        allowed = f"an integer >= 0 or a list of {self.num_envs} integers >= 0"
        if isinstance(seed, (list, tuple, np.ndarray)):
            items = np.asarray(seed, dtype=object).ravel().tolist() if isinstance(seed, np.ndarray) else list(seed)
            if isinstance(seed, np.ndarray) and seed.ndim != 1:
                raise ValueError(f"seed must be {allowed}, got an array of shape {seed.shape}")
            if len(items) != self.num_envs:
                raise ValueError(f"seed must be {allowed}, got {len(items)} seeds: {seed!r}")
            try:
                return [check_int(f"seed[{i}]", s, minimum=0) for i, s in enumerate(items)]
            except TypeError:
                raise TypeError(f"seed must be {allowed}, got {seed!r}") from None
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
            raise TypeError(f"seed must be {allowed} or None, got {type(seed).__name__} {seed!r}")
        first = check_int("seed", seed, minimum=0)
        return [first + i for i in range(self.num_envs)]

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if not self._ready:
            raise RuntimeError("call reset() before step()")
        a = check_action_type(actions, "actions")
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions must have shape {self.action_space.shape}, got {a.shape}")
        N = self.num_envs
        terminated = np.zeros(N, dtype=bool)
        if not self._any_done:  # every env steps (the common case: no autoreset due)
            _, reward, info = self.core.step(a, None)
            assert info is not None
            truncated = self.core.k >= self.max_episode_steps
            if truncated.any():
                self._episode_ends(info, np.flatnonzero(truncated), truncated)
            self._done = truncated.copy()
            self._any_done = bool(truncated.any())
            return self.core.observations.copy(), reward, terminated, truncated, info
        reward = np.zeros(N)
        truncated = np.zeros(N, dtype=bool)
        live = np.flatnonzero(~self._done)
        info = {}
        if live.size:
            _, r, arrays = self.core.step(a, None) if live.size == N else self.core.step(a[live], live)
            reward[live] = r
            assert arrays is not None
            info = arrays if live.size == N else _scatter(arrays, live, N)
            ended = live[self.core.k[live] >= self.max_episode_steps]
            truncated[ended] = True
            if ended.size:
                self._episode_ends(info, ended, truncated)
        resetting = np.flatnonzero(self._done)
        if resetting.size:
            self.core.reset(resetting, [self._rngs[i] for i in resetting])
        self._done = truncated | terminated
        self._any_done = bool(self._done.any())
        return self.core.observations.copy(), reward, terminated, truncated, info

    def _episode_ends(self, info: dict[str, Any], ended: np.ndarray, truncated: np.ndarray) -> None:
        """The episode metrics of the envs ``ended`` on this step, in ``info`` (Gymnasium's ``_key`` mask)."""
        metrics = np.full(self.num_envs, None, dtype=object)
        for i in ended:
            metrics[i] = self.core.episode_metrics(int(i))
        info["episode_metrics"] = metrics
        info["_episode_metrics"] = truncated.copy()

    def reset_now(self, idx: np.ndarray) -> np.ndarray:
        """Reset envs ``idx`` at once (same-step autoreset, as SB3's ``VecEnv`` expects) instead of on the
        next step; each draws from its own generator. Returns the observations of all envs."""
        idx = np.asarray(idx, dtype=np.int64)
        if idx.size:
            self.core.reset(idx, [self._rngs[i] for i in idx])
            self._done[idx] = False
            self._any_done = bool(self._done.any())
        return self.core.observations.copy()

    def episode_metrics(self, i: int) -> dict[str, Any]:
        return self.core.episode_metrics(i)

    def env_info(self, info: dict[str, Any], i: int) -> dict[str, Any]:
        """The info dict of env ``i`` as the single env would give it."""
        return scalar_info({k: v for k, v in info.items() if k not in ("episode_metrics", "_episode_metrics")}, i)


def _scatter(arrays: dict[str, Any], rows: np.ndarray, n: int) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, val in arrays.items():
        if isinstance(val, dict):
            out[key] = _scatter(val, rows, n)
        else:
            full = np.zeros((n,) + val.shape[1:], dtype=val.dtype)
            full[rows] = val
            out[key] = full
    return out


class QuarterCarVectorEnv(SuspensionVectorEnv):
    """Native vector version of :class:`~suspension_env.envs.QuarterCarEnv`."""

    default_vehicle = "sedan_quarter"
    vehicle_kind = "quarter_car"


class HalfCarVectorEnv(SuspensionVectorEnv):
    """Native vector version of :class:`~suspension_env.envs.HalfCarEnv`."""

    default_vehicle = "service_vehicle_half"
    vehicle_kind = "half_car"
    default_config = HALF_CAR_DEFAULTS
