"""Stable-Baselines3 ``VecEnv`` over the native suspension vector env (no per-env Python physics).

:class:`SuspensionVecEnv` exposes a :class:`~suspension_env.envs.vector.SuspensionVectorEnv` (N cars in one
batched core) to SB3. One ``step`` is one batched physics step of all N cars; the adapter adds what SB3's
``VecEnv`` contract needs on top:

- **Same-step autoreset.** The native env resets on the *next* step (Gymnasium); SB3 expects the env to be
  reset in the step that ends the episode. The adapter calls ``reset_now`` on the envs that are done, returns
  the new episodes' first observations, and puts the finished episode's last observation in
  ``infos[i]["terminal_observation"]`` (what the native env returns on that step). PPO/A2C/SAC bootstrap
  truncated episodes from it (every suspension episode ends by truncation).
- **Rewards** as float32 (the env's are float64), ``dones = terminated | truncated``.
- **Per-env info dicts**, kept small because they are built on every step: ``info_keys`` (default
  ``("reward_terms", "cost")``, each a dict of floats) and ``"TimeLimit.truncated"`` on every step, as
  :class:`~stable_baselines3.common.vec_env.DummyVecEnv` does. The step that ends an episode adds
  ``"terminal_observation"``, ``"episode_metrics"`` (the env's end-of-episode metrics) and the
  Monitor-style ``"episode": {"r": return, "l": length, "t": seconds since the adapter was built}``,
  which SB3's logger turns into ``rollout/ep_rew_mean`` and ``ep_len_mean``. The adapter is its own
  monitor: do not wrap it in :class:`~stable_baselines3.common.vec_env.VecMonitor` (that would only
  recompute the same ``"episode"``). Every other signal of the step (tire force, travel, accelerations,
  ...) is in :attr:`SuspensionVecEnv.batched_info` as batched arrays, unchanged from the native env, or
  can be added to the per-env dicts with ``info_keys``. The dicts are built from one ``tolist`` per array
  and a generated dict display per env: the default ones cost about 0.5 us per env and step (about 35 us
  at N = 64, against 120-190 us for the batched physics step); ``info_keys=()`` leaves
  ``"TimeLimit.truncated"`` only.
- **Seeding.** ``seed(s)`` stores one seed per env, used at the next ``reset()``. With ``seeding="offset"``
  (the default, SB3's convention) env ``i`` gets ``s + i``, as the native env seeds env ``i`` at
  ``reset(seed=s)``: episode ``e`` of an evaluation is the env seeded ``seed + e``. With
  ``seeding="independent"`` (every training env, :func:`suspension_env.agents.factory.make_env`) env ``i`` gets the ``i``-th
  child of ``SeedSequence(s)`` (:mod:`suspension_env.agents.seeding`), so runs of different seeds share no env stream.
  ``reset()`` returns the observations only (the reset infos are in ``reset_infos``).

Spaces are the single-env spaces, as SB3 expects. ``render`` is not supported (the envs have no render
modes).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnvIndices, VecEnvObs, VecEnvStepReturn

import suspension_env  # noqa: F401  (registers the env ids)
from suspension_env.envs.vector import SuspensionVectorEnv
from suspension_env.validation import check_int

from .seeding import independent_seeds

DEFAULT_INFO_KEYS: tuple[str, ...] = ("reward_terms", "cost")
#: how ``SuspensionVecEnv.seed(s)`` seeds env ``i``: ``s + i``, or the children of ``SeedSequence(s)``
SEEDINGS: tuple[str, ...] = ("offset", "independent")
_Layout = tuple[tuple[str, tuple[str, ...] | None], ...]  # per-env info layout: (key, its sub-keys or None)

# SB3 asks a VecEnv for these under their single-env names
_SINGLE_ATTRS = {"observation_space": "single_observation_space", "action_space": "single_action_space"}
# methods of the native env that take the env index as their first argument
_PER_ENV_METHODS = frozenset({"episode_metrics"})
# single-env methods that have no per-env meaning on the batched env
_UNSUPPORTED_METHODS = {
    "reset": "use SuspensionVecEnv.reset() (all envs) or let the adapter autoreset",
    "step": "use SuspensionVecEnv.step(actions) with a batch of actions",
    "render": "the suspension envs have no render modes",
    "close": "use SuspensionVecEnv.close()",
    "seed": "use SuspensionVecEnv.seed(seed) before reset()",
}


class SuspensionVecEnv(VecEnv):
    """SB3 ``VecEnv`` adapter of a :class:`~suspension_env.envs.vector.SuspensionVectorEnv`.

    :param venv: the native vector env (as built by ``gym.make_vec(..., vectorization_mode="vector_entry_point")``;
        not wrapped: Gymnasium vector wrappers would be bypassed by the same-step reset).
    :param info_keys: keys of the native step info copied into every per-env info dict (see the module doc).
    :param seeding: how ``seed(s)`` seeds the envs: ``"offset"`` (env ``i`` gets ``s + i``, SB3's convention) or
        ``"independent"`` (children of ``numpy.random.SeedSequence(s)``, :mod:`suspension_env.agents.seeding`).
    """

    def __init__(self, venv: SuspensionVectorEnv, info_keys: Sequence[str] = DEFAULT_INFO_KEYS,
                 seeding: str = "offset") -> None:
        if seeding not in SEEDINGS:
            raise ValueError(f"seeding must be one of {list(SEEDINGS)}, got {seeding!r}")
        self.seeding = seeding
        if not isinstance(venv, SuspensionVectorEnv):
            raise TypeError(
                f"SuspensionVecEnv needs a native SuspensionVectorEnv (unwrapped), got {type(venv).__name__}; "
                "build it with gym.make_vec(env_id, num_envs=N, vectorization_mode='vector_entry_point')"
            )
        if isinstance(info_keys, str):
            raise TypeError(f"info_keys must be a sequence of key names, got the string {info_keys!r}")
        self.venv = venv
        self.info_keys = tuple(info_keys)
        n = venv.num_envs
        self._actions: np.ndarray | None = None
        self._returns = np.zeros(n)
        self._lengths = np.zeros(n, dtype=np.int64)
        self._t_start = time.time()
        self._ready = False
        #: the native env's batched info of the last step (every signal, arrays of shape (N, ...))
        self.batched_info: dict[str, Any] = {}
        super().__init__(n, venv.single_observation_space, venv.single_action_space)
        self.metadata = {"render_modes": []}

    @property
    def spec(self) -> Any:
        return self.venv.spec

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Store one seed per env for the next ``reset()`` (see ``seeding``); ``None`` draws a random ``s``."""
        if seed is None:
            seed = int(np.random.default_rng().integers(np.iinfo(np.uint32).max))
        seed = check_int("seed", seed, minimum=0)
        if self.seeding == "independent":
            self._seeds = list(independent_seeds(seed, self.num_envs))
        else:
            self._seeds = [seed + i for i in range(self.num_envs)]
        return self._seeds

    # ---- reset and step ----------------------------------------------------------------------
    def reset(self) -> VecEnvObs:
        # all None: keep the generators (SB3: an env reset with seed=None keeps its generator); a mix of None
        # and ints only arises when _seeds is edited by hand: those envs get a fresh random seed
        seeds: list[int] | None = None
        if any(s is not None for s in self._seeds):
            fresh = np.random.default_rng()
            seeds = [int(fresh.integers(np.iinfo(np.uint32).max)) if s is None else int(s) for s in self._seeds]
        obs, info = self.venv.reset(seed=seeds, options=self._common_options())
        self._reset_seeds()
        self._reset_options()
        self._returns[:] = 0.0
        self._lengths[:] = 0
        self._ready = True
        speed = info["speed"].tolist()
        self.reset_infos = [{"speed": s} for s in speed]
        return obs

    def _common_options(self) -> dict[str, Any] | None:
        opts = self._options
        if all(not o for o in opts):
            return None
        if any(o != opts[0] for o in opts[1:]):
            raise NotImplementedError(
                "SuspensionVecEnv.reset: different reset options per env are not supported by the native vector "
                "env (one options dict for all envs); pass the same options to every env with set_options(dict)"
            )
        return dict(opts[0])

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        if not self._ready:
            raise RuntimeError("SuspensionVecEnv: call reset() before step()")
        if self._actions is None:
            raise RuntimeError("SuspensionVecEnv: step_wait() without step_async(actions)")
        actions, self._actions = self._actions, None
        obs, reward, terminated, truncated, info = self.venv.step(actions)
        self.batched_info = info
        dones = terminated | truncated
        self._returns += reward
        self._lengths += 1
        infos = self._infos(info, terminated, truncated)
        if dones.any():
            idx = np.flatnonzero(dones)
            terminal = obs[idx]  # the native env's obs on this step are the finished episodes' last obs
            obs = self.venv.reset_now(idx)
            metrics = info.get("episode_metrics")
            t = round(time.time() - self._t_start, 6)
            speed = self.venv.core.speed
            for j, i in enumerate(idx.tolist()):
                d = infos[i]
                d["terminal_observation"] = terminal[j]
                if metrics is not None and metrics[i] is not None:
                    d["episode_metrics"] = metrics[i]
                d["episode"] = {"r": float(self._returns[i]), "l": int(self._lengths[i]), "t": t}
                self.reset_infos[i] = {"speed": float(speed[i])}
            self._returns[idx] = 0.0
            self._lengths[idx] = 0
        return obs, reward.astype(np.float32), dones, infos

    def _infos(self, info: dict[str, Any], terminated: np.ndarray, truncated: np.ndarray) -> list[dict[str, Any]]:
        """Per-env info dicts of ``info_keys`` plus ``TimeLimit.truncated``: one ``tolist`` per array, then one
        generated dict display per env (no per-env numpy indexing, no per-key Python calls)."""
        if not self.info_keys:  # the one key: a comprehension, a fifth of the generic builder's cost
            return [{"TimeLimit.truncated": t} for t in (truncated & ~terminated).tolist()]
        layout: list[tuple[str, tuple[str, ...] | None]] = []
        columns: list[list[Any]] = []
        for key in self.info_keys:
            if key not in info:
                raise KeyError(f"SuspensionVecEnv: info key {key!r} not in the env's step info; available: {sorted(info)}")
            val = info[key]
            if isinstance(val, dict):
                sub = tuple(val)
                layout.append((key, sub))
                columns.extend(val[s].tolist() for s in sub)
            else:
                layout.append((key, None))
                # 1-D: floats / bools; n-D: rows of one copy (the env may reuse its buffers)
                columns.append(val.tolist() if val.ndim == 1 else list(val.copy()))
        layout.append(("TimeLimit.truncated", None))
        columns.append((truncated & ~terminated).tolist())
        return _row_builder(tuple(layout))(columns)

    # ---- VecEnv plumbing -----------------------------------------------------------------------
    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The native env's attribute, once per index (one object shared by all envs; the single-env spaces for
        ``observation_space`` and ``action_space``). Raises ``AttributeError`` if the env has none."""
        value = getattr(self.venv, _SINGLE_ATTRS.get(attr_name, attr_name))
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set an attribute of the native env: all envs at once (the env holds one attribute for all of them)."""
        if not self._all_indices(indices):
            raise NotImplementedError(
                f"SuspensionVecEnv.set_attr({attr_name!r}) on a subset of envs: the native vector env holds one "
                "attribute for all envs; call it with indices=None"
            )
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: VecEnvIndices = None,
                   **method_kwargs: Any) -> list[Any]:
        """Call a method of the native env: per env (``episode_metrics(i)``) or, for other methods, once for all
        envs (``indices`` must then be all envs) with the result repeated per env."""
        if method_name in _UNSUPPORTED_METHODS:
            raise NotImplementedError(
                f"SuspensionVecEnv.env_method({method_name!r}) is not supported: {_UNSUPPORTED_METHODS[method_name]}"
            )
        method = getattr(self.venv, method_name, None)
        if not callable(method):
            raise NotImplementedError(
                f"SuspensionVecEnv.env_method({method_name!r}): the native vector env "
                f"{type(self.venv).__name__} has no method {method_name!r}"
            )
        idx = list(self._get_indices(indices))
        if method_name in _PER_ENV_METHODS:
            return [method(int(i), *method_args, **method_kwargs) for i in idx]
        if not self._all_indices(indices):
            raise NotImplementedError(
                f"SuspensionVecEnv.env_method({method_name!r}) on a subset of envs: the native vector env runs it "
                "once for all envs; call it with indices=None"
            )
        result = method(*method_args, **method_kwargs)
        return [result for _ in idx]

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        """No per-env Gymnasium wrappers (the adapter does the Monitor's job itself)."""
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        raise NotImplementedError("SuspensionVecEnv.get_images: the suspension envs have no render modes")

    def render(self, mode: str | None = None) -> np.ndarray | None:
        raise NotImplementedError(
            "SuspensionVecEnv.render: the suspension envs have no render modes; plot info signals or use "
            "suspension_env.analysis instead"
        )

    def _all_indices(self, indices: VecEnvIndices) -> bool:
        if indices is None:
            return True
        return sorted({int(i) for i in self._get_indices(indices)}) == list(range(self.num_envs))


def _row_builder(layout: _Layout) -> Callable[[list[list[Any]]], list[dict[str, Any]]]:
    """A function turning per-value columns into per-env dicts of ``layout`` (key, sub-keys or None)."""

    def build(columns: list[list[Any]]) -> list[dict[str, Any]]:
        rows = []
        for values in zip(*columns, strict=True):
            it = iter(values)
            rows.append({key: next(it) if sub is None else {s: next(it) for s in sub} for key, sub in layout})
        return rows

    return build


def make_vec_env(env_id: str, num_envs: int, seed: int | None = None, env_kwargs: dict[str, Any] | None = None,
                 *, info_keys: Sequence[str] = DEFAULT_INFO_KEYS, seeding: str = "offset") -> SuspensionVecEnv:
    """The native vector env of ``env_id`` with ``num_envs`` cars as an SB3 ``VecEnv``.

    ``env_kwargs`` go to the env constructor (``config``, ``road``, ``max_episode_steps``, ...). With ``seed``,
    env ``i`` is seeded at the first ``reset()`` by ``seeding`` (see :class:`SuspensionVecEnv`): ``seed + i``
    (``"offset"``, as SB3's own ``make_vec_env``) or the ``i``-th child of ``SeedSequence(seed)``.
    """
    venv = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **(env_kwargs or {}))
    if not isinstance(venv, SuspensionVectorEnv):
        venv.close()
        raise TypeError(f"{env_id!r} does not build a native SuspensionVectorEnv (got {type(venv).__name__})")
    env = SuspensionVecEnv(venv, info_keys=info_keys, seeding=seeding)
    if seed is not None:
        env.seed(seed)
    return env
