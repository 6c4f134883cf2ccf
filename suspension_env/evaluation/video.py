"""Videos of policies: one episode per policy, recorded with Gymnasium's ``RecordVideo``.

Each policy drives a single env made with ``render_mode="rgb_array"`` (the side view of
:mod:`suspension_env.envs.rendering`), wrapped in :class:`gymnasium.wrappers.RecordVideo`, on the
episode seeded ``seed``: the same road, speed and vehicle as episode 0 of
:func:`~suspension_env.evaluation.evaluate` with the same seed and reset options. The policy is
built from a one-env native vector env, exactly as the evaluation builds it, and is fed the
observation as a batch of one, so the recorded episode is evaluation's episode 0 step for step.

``RecordVideo`` captures one frame at the reset and one after every control step, so a video of
``n`` control steps has ``n + 1`` frames, played at ``1 / control_period`` frames per second (real
time). It keeps every frame in memory until the episode ends (640 x 360 x 3 bytes, 0.7 MB, each) and
drawing one takes some 10-13 ms with matplotlib, so the command line records the first
:data:`DEFAULT_SECONDS` of driving unless told otherwise. Writing the MP4 needs moviepy (the
``video`` extra).
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from ..envs.config import EnvConfig
from ..extras import require_extra
from ..validation import check_real
from .evaluate import resolve_env
from .policies import check_spec, fixed_speed, make_policy, observation_for, policy_names

#: seconds of driving recorded per policy by ``suspension-env evaluate --video`` (``--video-seconds``)
DEFAULT_SECONDS = 5.0


def require_moviepy() -> None:
    """Raise :class:`~suspension_env.extras.MissingExtra` naming ``--video`` and the extra to install when moviepy
    is missing."""
    require_extra("--video (MP4 files written with moviepy)", "video")


def check_video_dir(out_dir: str | Path) -> Path:
    """The folder for the videos, as a Path; a ``ValueError`` naming ``--video`` when it cannot be one."""
    if out_dir is None or not str(out_dir).strip():
        raise ValueError("--video needs a folder for the videos, got an empty path")
    path = Path(out_dir)
    if path.exists() and not path.is_dir():
        raise ValueError(f"--video: {str(path)!r} exists and is not a folder; give a folder for the videos")
    return path


def check_seconds(seconds: float | None) -> float | None:
    """``seconds`` of driving to record: ``None`` (the whole episode) or a finite number > 0."""
    if seconds is None:
        return None
    return check_real("--video-seconds", seconds, 0.0, open_min=True, allowed="a number of seconds > 0")


def file_prefix(name: str) -> str:
    """A filesystem-safe video name prefix for a policy name (``pretrained:x`` -> ``pretrained_x``)."""
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "policy"
    return safe


def steps_for(seconds: float | None, control_period: float) -> int | None:
    """Control steps covering ``seconds`` of driving (``None``: no cap, the episode's time limit)."""
    if seconds is None:
        return None
    return max(1, math.ceil(seconds / control_period - 1e-9))


def run_episode(env: Any, policy: Any, seed: int, options: dict[str, Any] | None = None,
                max_steps: int | None = None) -> tuple[int, float]:
    """Drive one episode of a single env seeded ``seed`` with ``policy``; ``(control steps, return)``.

    The observation goes to ``policy.predict`` as a batch of one (as in the evaluation's roll-out);
    the episode ends at termination, truncation (the time limit) or after ``max_steps`` steps.
    """
    obs, _ = env.reset(seed=int(seed), options=options)
    shape = env.action_space.shape
    state = None
    episode_start = np.ones(1, dtype=bool)
    ret, steps = 0.0, 0
    while max_steps is None or steps < max_steps:
        action, state = policy.predict(np.asarray(obs)[None], state=state, episode_start=episode_start,
                                       deterministic=True)
        episode_start[:] = False
        obs, reward, terminated, truncated, _ = env.step(np.asarray(action, dtype=np.float32).reshape(shape))
        ret += float(reward)
        steps += 1
        if terminated or truncated:
            break
    return steps, ret


def record_videos(
    env: str | EnvConfig | Path,
    policies: Iterable[str],
    out_dir: str | Path,
    seed: int = 0,
    options: dict[str, Any] | None = None,
    seconds: float | None = None,
    *,
    env_kwargs: dict[str, Any] | None = None,
) -> dict[str, Path]:
    """Record one episode per policy as MP4 in ``out_dir``; returns ``{policy name: video path}``.

    Parameters
    ----------
    env : registered env id, shipped env config name, YAML path or EnvConfig (as :func:`evaluate`)
    policies : policy specs as :func:`evaluate` takes them (baselines, ``pretrained:<name>``, model ``.zip``)
    out_dir : folder for the videos (created); a policy's video is ``<name>-episode-0.mp4``
    seed : the episode's seed (evaluation's episode 0 with the same seed)
    options : reset options (``road_class``, ``speed`` in m/s, ...), as given to :func:`evaluate`
    seconds : seconds of driving to record (``None``: the whole episode, to its time limit)
    env_kwargs : keyword arguments for ``gym.make`` (env config overrides)
    """
    require_moviepy()
    from gymnasium.wrappers import RecordVideo  # noqa: PLC0415

    seconds = check_seconds(seconds)
    folder = check_video_dir(out_dir)
    specs = [check_spec(p) for p in policies]
    if not specs:
        raise ValueError("--policy: give at least one policy")
    names = policy_names(specs)  # a run's final/model and best/model are told apart by their folders
    prefixes = [file_prefix(n) for n in names]
    clash = sorted({p for p in prefixes if prefixes.count(p) > 1})
    if clash:
        raise ValueError(f"--video: policies {[n for n, p in zip(names, prefixes, strict=True) if p in clash]} "
                         f"would write the same video name(s) {clash}")
    env_id, kwargs = resolve_env(env, env_kwargs)
    options = dict(options or {})
    probe: Any = gym.make_vec(env_id, num_envs=1, vectorization_mode="vector_entry_point", **kwargs)
    try:
        cfg = probe.unwrapped.config
    finally:
        probe.close()
    episode_speed = fixed_speed(cfg, options, specs)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"--video: cannot create the folder {str(folder)!r}: {exc}") from None
    max_steps = steps_for(seconds, float(cfg.control_period))
    fps: float = 1.0 / float(cfg.control_period)
    if abs(fps - round(fps)) < 1e-9:
        fps = round(fps)
    written: dict[str, Path] = {}
    for spec, name, prefix in zip(specs, names, prefixes, strict=True):
        obs = observation_for(spec, cfg.observation, episode_speed, cfg.control_period)
        kw = kwargs if obs is None else {**kwargs, "observation": obs}
        # the policy is built as the evaluation builds it: from the native vector env
        venv = gym.make_vec(env_id, num_envs=1, vectorization_mode="vector_entry_point", **kw)
        try:
            policy = make_policy(spec, venv, episode_speed)
        finally:
            venv.close()
        single = gym.make(env_id, render_mode="rgb_array", **kw)
        with warnings.catch_warnings():  # the folder is shared by the policies: that is intended
            warnings.filterwarnings("ignore", message=".*Overwriting existing videos")
            rec: Any = RecordVideo(single, video_folder=str(folder), episode_trigger=lambda e: e == 0,
                                   name_prefix=prefix, fps=fps, disable_logger=True)  # type: ignore[arg-type,unused-ignore]
        try:
            run_episode(rec, policy, seed, options or None, max_steps)
        finally:
            rec.close()  # writes the video
        path = folder / f"{prefix}-episode-0.mp4"
        if not path.is_file():
            raise RuntimeError(f"RecordVideo did not write {path}")
        written[name] = path
    return written
