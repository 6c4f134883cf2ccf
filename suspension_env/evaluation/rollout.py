"""Seeded roll-outs of a policy in a native vector environment.

Episode ``e`` (``e = 0 .. episodes-1``) is always driven by the env seeded ``seed + e`` (the vector env
seeds env ``i`` with ``seed + i`` at ``reset(seed=seed)``), so every policy meets the same roads,
speeds and vehicles. Episodes end by truncation at the env's time limit; the step that ends one
carries its metrics (``info["episode_metrics"]``). The roll-out adds ``rms_travel`` (m, per corner)
from the travel at the end of every control period when the env's metrics do not have it.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: the per-step signals kept for the recorded episodes (from ``info``)
HISTORY_KEYS: tuple[str, ...] = ("body_acceleration", "weighted_acceleration", "travel", "tire_force", "actuator_force")


@dataclass
class RolloutResult:
    """Episode metrics and returns of one policy, and the time histories of the first episodes.

    ``histories[key]`` has shape ``(n_recorded, steps)`` or ``(n_recorded, steps, nc)``, sampled at the
    end of every control period (``time``); ``body_acceleration_batch`` holds the body acceleration of
    every episode of the first batch at every physics sample (for spectra).
    """

    metrics: list[dict[str, Any]]
    returns: np.ndarray
    time: np.ndarray
    histories: dict[str, np.ndarray] = field(default_factory=dict)
    actions: np.ndarray | None = None
    body_acceleration_batch: np.ndarray | None = None
    #: what the policy reports of itself after the roll-out (e.g. the MPC's ``timing()``: solve times in ms)
    extras: dict[str, Any] = field(default_factory=dict)


class Progress:
    """A progress bar: :mod:`tqdm` when installed, otherwise a plain one on stderr; silent when disabled."""

    def __init__(self, total: int, desc: str = "", enabled: bool = True) -> None:
        self.total, self.desc, self.enabled, self.n = int(total), desc, enabled, 0
        self._bar: Any = None
        self._last = -1
        if enabled:
            try:
                from tqdm.auto import tqdm  # noqa: PLC0415

                self._bar = tqdm(total=self.total, desc=desc, unit="step", leave=False)
            except ImportError:
                self._bar = None

    def set_description(self, desc: str) -> None:
        self.desc = desc
        if self._bar is not None:
            self._bar.set_description(desc)

    def update(self, n: int = 1) -> None:
        if not self.enabled:
            return
        self.n += n
        if self._bar is not None:
            self._bar.update(n)
            return
        pct = int(100 * self.n / max(self.total, 1))
        if pct != self._last:
            self._last = pct
            width = 30
            done = width * pct // 100
            sys.stderr.write(f"\r{self.desc:<24.24} [{'#' * done}{'.' * (width - done)}] {pct:3d} %")
            sys.stderr.flush()

    def close(self) -> None:
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.close()
        else:
            sys.stderr.write("\r" + " " * 70 + "\r")
            sys.stderr.flush()


def episode_steps(env: Any) -> int:
    """Control steps per episode of a native vector env (its time limit)."""
    steps = getattr(getattr(env, "unwrapped", env), "max_episode_steps", None)
    if steps is None:
        raise ValueError("the env has no max_episode_steps; evaluate needs a suspension_env native vector env")
    return int(steps)


def rollout(
    env: Any,
    policy: Any,
    episodes: int,
    seed: int | Sequence[int] = 0,
    options: dict[str, Any] | None = None,
    record: int = 1,
    progress: Progress | None = None,
) -> RolloutResult:
    """Roll ``policy`` (anything with SB3's ``predict``) out for ``episodes`` episodes in the vector ``env``.

    Parameters
    ----------
    env : a native vector env (``gym.make_vec(..., vectorization_mode="vector_entry_point")``) made with
        ``info_signals=True`` (the rollout records the per-step signals)
    policy : ``predict(obs, state=None, episode_start=None, deterministic=True) -> (actions, state)``
    episodes : number of episodes (run in batches of ``env.num_envs``)
    seed : episode ``e`` is seeded ``seed + e``; a sequence of ``episodes`` seeds: ``seed[e]`` (several policies'
        episodes side by side in one env, :mod:`~suspension_env.benchmark.designs`)
    options : reset options (``road_class``, ``road_seed``, ``speed`` in m/s, ``vehicle``)
    record : number of episodes (from the first batch) whose time histories are kept
    progress : optional progress bar, advanced by one per control step of the batch
    """
    if isinstance(episodes, bool) or not isinstance(episodes, (int, np.integer)) or episodes < 1:
        raise ValueError(f"episodes must be an integer >= 1, got {episodes!r}")
    if not env.unwrapped.config.info_signals:
        raise ValueError("rollout records the per-step signals: make the env with info_signals=True, e.g. "
                         "gym.make_vec(env_id, num_envs, vectorization_mode='vector_entry_point', info_signals=True)")
    N = int(env.num_envs)
    seeds = None if isinstance(seed, (int, np.integer)) else [int(s) for s in seed]
    if seeds is not None and len(seeds) != int(episodes):
        raise ValueError(f"seed must be an integer or one seed per episode ({episodes}), got {len(seeds)} seeds")
    steps = episode_steps(env)
    dt = float(env.unwrapped.config.control_period)
    metrics: list[dict[str, Any]] = []
    returns: list[float] = []
    hist: dict[str, list[np.ndarray]] = {k: [] for k in HISTORY_KEYS}
    actions: list[np.ndarray] = []
    batch_acc: list[np.ndarray] = []
    for start in range(0, int(episodes), N):
        n_live = min(N, int(episodes) - start)
        if seeds is None:
            obs, _ = env.reset(seed=int(seed) + start, options=options)  # type: ignore[arg-type]
        else:  # the batch's seeds; the envs past the last episode (not counted) continue from its seed
            batch = seeds[start : start + N]
            obs, _ = env.reset(seed=batch + [batch[-1] + 1 + k for k in range(N - len(batch))], options=options)
        ret = np.zeros(N)
        done = np.zeros(N, dtype=bool)
        ep_metrics: list[dict[str, Any] | None] = [None] * N
        first = start == 0
        n_rec = min(record, n_live) if first else 0
        state = None
        episode_start = np.ones(N, dtype=bool)
        for _ in range(steps):
            action, state = policy.predict(obs, state=state, episode_start=episode_start, deterministic=True)
            episode_start[:] = False
            obs, reward, terminated, truncated, info = env.step(np.asarray(action, dtype=np.float32).reshape(N, -1))
            ret += np.where(done, 0.0, reward)
            if first:
                # the body acceleration at every physics sample of the control period
                acc = np.asarray(info["body_acceleration_samples"], dtype=float)[:n_live].copy()
                batch_acc.append(acc)
                if n_rec:
                    for k in HISTORY_KEYS:
                        hist[k].append(np.asarray(info[k], dtype=float)[:n_rec].copy())
                    actions.append(np.asarray(action, dtype=float).reshape(N, -1)[:n_rec].copy())
            if "episode_metrics" in info:
                for i in (int(j) for j in np.flatnonzero(info["_episode_metrics"])):
                    if not done[i]:
                        ep_metrics[i] = info["episode_metrics"][i]
            done |= np.asarray(terminated) | np.asarray(truncated)
            if progress is not None:
                progress.update(1)
            if done[:n_live].all():
                break
        missing = [start + i for i in range(n_live) if ep_metrics[i] is None]
        if missing:
            raise RuntimeError(f"episodes {missing} ended without info['episode_metrics']")
        for i in range(n_live):
            metrics.append(dict(ep_metrics[i]))  # type: ignore[arg-type]
        returns.extend(ret[:n_live].tolist())
    n_steps = len(batch_acc)
    histories = {k: np.stack(v, axis=1) for k, v in hist.items() if v}
    return RolloutResult(
        metrics=metrics,
        returns=np.asarray(returns),
        time=dt * np.arange(1, n_steps + 1),
        histories=histories,
        actions=np.stack(actions, axis=1) if actions else None,
        body_acceleration_batch=np.concatenate(batch_acc, axis=1) if batch_acc else None,
    )
