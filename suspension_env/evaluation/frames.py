"""Policies that observe the last few observations: frame stacking, as SB3's ``VecFrameStack`` does it in training.

A model trained with ``frame_stack: n`` in its train config (:mod:`suspension_env.agents.factory` wraps the training env in
:class:`stable_baselines3.common.vec_env.VecFrameStack`) observes the concatenation of the env's last ``n``
observations, the oldest first, with zeros before an episode's first observation. Its file has a
``<stem>_frames.json`` beside it, ``{"frame_stack": n}``; :class:`FrameStackPolicy` gives it the same stack
from the env's single observations at evaluation, keeping the stack in ``predict``'s recurrent ``state`` (an
``episode_start`` clears an env's stack). Frame stacking is the memory of a policy on the sensors: one
observation does not hold the comfort filter's states, the last few carry most of them.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from ..config_files import read_record

FRAMES_SUFFIX = "_frames.json"
#: the most observations a policy may stack (1.28 s at the default 10 ms control period)
MAX_FRAME_STACK = 128


def check_frame_stack(value: Any, where: str = "frame_stack") -> int:
    """``value`` if it is a number of stacked observations, 1 to :data:`MAX_FRAME_STACK`."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{where} must be an integer (observations stacked, 1 = none), got "
                        f"{type(value).__name__} {value!r}")
    if not 1 <= int(value) <= MAX_FRAME_STACK:
        raise ValueError(f"{where} must be in [1, {MAX_FRAME_STACK}] (observations stacked, 1 = none), got {value!r}")
    return int(value)


def frames_path(model_path: str | Path) -> Path:
    """Where the frame stack of a model file is recorded."""
    p = Path(model_path)
    return p.with_name(p.stem + FRAMES_SUFFIX)


def save_frame_stack(model_path: str | Path, n_stack: int) -> Path:
    """Record beside a model file that it observes the last ``n_stack`` observations."""
    path = frames_path(model_path)
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")  # one writer's own temp file
    tmp.write_text(json.dumps({"frame_stack": check_frame_stack(n_stack)}) + "\n")
    tmp.replace(path)
    return path


def load_frame_stack(model_path: str | Path) -> int:
    """The frame stack recorded beside a model file (1 when there is no record: one observation)."""
    path = frames_path(model_path)
    if not path.is_file():
        return 1
    value = read_record(path, "frame_stack", "frame-stack", "<observations>")
    try:
        return check_frame_stack(value, f"{path}: frame_stack")
    except TypeError as exc:
        raise ValueError(str(exc)) from None


class FrameStackPolicy:
    """``policy`` (SB3's ``predict``, stateless) fed the last ``n_stack`` observations of ``n_obs`` channels.

    ``predict``'s ``state`` is the stack, ``(N, n_stack * n_obs)``; pass it back at every step. A ``None``
    state, or ``episode_start`` true for an env, starts that env's stack from zeros, as ``VecFrameStack`` does
    at a reset."""

    recurrent = True

    def __init__(self, policy: Any, n_stack: int, n_obs: int) -> None:
        self.policy = policy
        self.n_stack = check_frame_stack(n_stack)
        if isinstance(n_obs, bool) or not isinstance(n_obs, (int, np.integer)) or n_obs < 1:
            raise ValueError(f"n_obs must be the number of observation channels (an integer >= 1), got {n_obs!r}")
        self.n_obs = int(n_obs)

    def stack(self, batch: np.ndarray, state: Any = None, episode_start: np.ndarray | None = None) -> np.ndarray:
        """The new stack ``(N, n_stack * n_obs)``: ``state`` shifted by one observation, the envs starting an
        episode cleared, the observations ``batch`` ``(N, n_obs)`` last."""
        n = self.n_obs
        if state is None:
            stack = np.zeros((len(batch), self.n_stack * n), dtype=np.float32)
        elif np.shape(state) != (len(batch), self.n_stack * n):
            raise ValueError(f"state must be the stack predict returned, shape ({len(batch)}, {self.n_stack * n}), "
                             f"got {np.shape(state)}; pass None to start every env's stack")
        else:
            stack = np.roll(np.asarray(state, dtype=np.float32), -n, axis=1)
            if episode_start is not None:
                starts = np.asarray(episode_start, dtype=bool).reshape(-1)
                if starts.shape != (len(batch),):
                    raise ValueError(f"episode_start must have one flag per observation ({len(batch)}), got shape "
                                     f"{np.shape(episode_start)}")
                stack[starts] = 0.0
        stack[:, -n:] = batch
        return stack

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: np.ndarray | None = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        obs = np.asarray(observation, dtype=np.float32)
        single = obs.ndim == 1
        batch = obs[None] if single else obs
        if batch.ndim != 2 or batch.shape[1] != self.n_obs:
            raise ValueError(f"observation must have shape ({self.n_obs},) or (N, {self.n_obs}), got {obs.shape}")
        stack = self.stack(batch, state, episode_start)
        action, _ = self.policy.predict(stack, deterministic=deterministic)
        return (action[0] if single else action), stack


__all__ = ["FRAMES_SUFFIX", "MAX_FRAME_STACK", "FrameStackPolicy", "check_frame_stack", "frames_path",
           "load_frame_stack", "save_frame_stack"]
