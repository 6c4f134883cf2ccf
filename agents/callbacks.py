"""Training callbacks: atomic checkpoints (model, normalization, replay buffer) recorded in the checkpoint
manifest, by steps and by wall time, saving on SIGINT or SIGTERM; a stop when the policy goes non-finite; and
the normalization statistics of each new best model."""

from __future__ import annotations

import math
import os
import signal
import threading
import time
from pathlib import Path
from typing import Any

from stable_baselines3.common.callbacks import BaseCallback, EvalCallback
from stable_baselines3.common.vec_env import VecFrameStack, VecNormalize

from suspension_env.controllers.residual import save_base
from suspension_env.evaluation.frames import save_frame_stack
from suspension_env.evaluation.policies import save_normalization

from . import manifest


class NonFiniteTraining(RuntimeError):
    """The policy's parameters (or what it computed from them) became NaN or infinite."""


def finite_parameters(model: Any) -> bool:
    """Whether every parameter of the model's policy is finite."""
    import torch

    return all(bool(torch.isfinite(p).all()) for p in model.policy.parameters())


def _atomic(path: Path, write: Any) -> None:
    tmp = path.with_name(path.name + ".tmp" + path.suffix)
    write(tmp)
    os.replace(tmp, path)


def policy_base(model: Any) -> str | None:
    """The base controller of a residual policy's training env (``None``: a plain policy)."""
    env = model.get_env()
    while env is not None:
        name = getattr(env, "base_name", None)
        if name is not None:
            return str(name)
        env = getattr(env, "venv", None)
    return None


def frame_stack(model: Any) -> int:
    """The observations stacked by the model's training env (SB3 ``VecFrameStack``; 1: none)."""
    env = model.get_env()
    while env is not None:
        if isinstance(env, VecFrameStack):
            return int(env.stacked_obs.n_stack)
        env = getattr(env, "venv", None)
    return 1


def save_records(model: Any, zip_path: Path) -> list[Path]:
    """Write beside ``zip_path`` what the evaluation must know to run the model as trained: the base controller
    of a residual policy, the frame stack of a policy observing several observations. Returns the files."""
    written = []
    base = policy_base(model)
    if base is not None:
        written.append(save_base(zip_path, base))
    frames = frame_stack(model)
    if frames > 1:
        written.append(save_frame_stack(zip_path, frames))
    return written


def save_checkpoint(model: Any, folder: Path, stem: str, replay_buffer: bool) -> Path:
    """Write ``<stem>.zip``, its VecNormalize state and observation statistics (and replay buffer, the base
    controller of a residual policy, the frame stack of a policy observing several observations), each
    atomically (a crash leaves the previous files intact), then record them with their sizes and SHA-256 in
    the folder's manifest (:mod:`agents.manifest`).

    A policy with a non-finite parameter is never saved: :class:`NonFiniteTraining` is raised instead, so
    the last checkpoint on disk stays the last good one."""
    if not finite_parameters(model):
        raise NonFiniteTraining(f"the policy has non-finite parameters at {model.num_timesteps} timesteps")
    folder.mkdir(parents=True, exist_ok=True)
    zip_path = folder / f"{stem}.zip"
    written = save_records(model, zip_path)
    venv = model.get_vec_normalize_env()
    if venv is not None:
        _atomic(folder / f"{stem}_vecnormalize.pkl", lambda p: venv.save(str(p)))
        stats = venv.obs_rms
        written += [folder / f"{stem}_vecnormalize.pkl",
                    save_normalization(zip_path, stats.mean, stats.var, venv.epsilon,  # type: ignore[union-attr,attr-defined]
                                       venv.clip_obs)]  # type: ignore[attr-defined]
    if replay_buffer:
        _atomic(folder / f"{stem}_replay_buffer.pkl", lambda p: model.save_replay_buffer(str(p)))
        written.append(folder / f"{stem}_replay_buffer.pkl")
    _atomic(zip_path, lambda p: model.save(str(p)))  # the model last: its presence marks a complete checkpoint
    manifest.record(folder, stem, model.num_timesteps, [zip_path, *written])
    return zip_path


class CheckpointCallback(BaseCallback):
    """Checkpoint every ``frequency`` timesteps and at least every ``minutes`` of wall time (a kill loses at
    most that much), and once more (then stop) on SIGINT or SIGTERM. After every rollout the policy's
    parameters are checked: a non-finite one raises :class:`NonFiniteTraining` before anything is saved."""

    def __init__(self, folder: Path, frequency: int, replay_buffer: bool, minutes: float = math.inf) -> None:
        super().__init__()
        self.folder = folder
        self.frequency = frequency
        self.seconds = 60.0 * minutes
        self.replay_buffer = replay_buffer
        self.interrupted: str | None = None
        self.saved: list[int] = []  # the timesteps of the checkpoints this run wrote
        self._next = 0
        self._last = 0.0
        self._old: dict[int, Any] = {}

    def _on_training_start(self) -> None:
        self._next = (self.num_timesteps // self.frequency + 1) * self.frequency
        self._last = time.monotonic()
        if threading.current_thread() is threading.main_thread():  # Python delivers signals to it only (a Ray
            for sig in (signal.SIGINT, signal.SIGTERM):              # trial runs in a thread: Ray stops it)
                self._old[sig] = signal.signal(sig, self._handle)

    def _handle(self, signum: int, frame: Any) -> None:
        self.interrupted = signal.Signals(signum).name

    def _save(self) -> None:
        save_checkpoint(self.model, self.folder, f"model_{self.num_timesteps}", self.replay_buffer)
        self.saved.append(self.num_timesteps)
        self._last = time.monotonic()

    def _on_step(self) -> bool:
        if self.interrupted:
            self._save()
            return False
        if self.num_timesteps >= self._next:
            self._save()
            self._next = (self.num_timesteps // self.frequency + 1) * self.frequency
        elif time.monotonic() - self._last >= self.seconds:
            self._save()
        return True

    def _on_rollout_end(self) -> None:
        if not finite_parameters(self.model):
            raise NonFiniteTraining(f"the policy's parameters became non-finite by {self.num_timesteps} timesteps")

    def _on_training_end(self) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)


class SaveBestNormalization(BaseCallback):
    """Called by SB3's ``EvalCallback`` on a new best model: store its normalization beside it."""

    def __init__(self, best_dir: Path) -> None:
        super().__init__()
        self.best_dir = best_dir

    def _on_step(self) -> bool:
        save_records(self.model, self.best_dir / "best_model.zip")
        venv = self.model.get_vec_normalize_env()
        if isinstance(venv, VecNormalize):
            _atomic(self.best_dir / "best_model_vecnormalize.pkl", lambda p: venv.save(str(p)))
            stats = venv.obs_rms
            save_normalization(self.best_dir / "best_model.zip", stats.mean, stats.var,  # type: ignore[union-attr,attr-defined]
                               venv.epsilon, venv.clip_obs)
        return True


class SeededEvalCallback(EvalCallback):
    """SB3's ``EvalCallback`` that re-seeds its env before every evaluation (``seed``, ``seed + 1``, ... per
    env): every point of the learning curve is measured on the same episodes, the ones the baselines'
    lines are measured on."""

    def __init__(self, *args: Any, seed: int, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.seed = seed

    def _on_step(self) -> bool:
        if self.eval_freq > 0 and self.n_calls % self.eval_freq == 0:
            self.eval_env.seed(self.seed)
        return super()._on_step()

    def evaluate_now(self) -> bool:
        """One evaluation at once, at the model's current ``num_timesteps``, outside ``learn`` (the imitation
        phase, :mod:`agents.imitation`): logged, recorded in the evaluations file and saved if a new best like
        the periodic ones (the callback must have been initialized with ``init_callback(model)``)."""
        calls, self.n_calls = self.n_calls, max(self.eval_freq, 1) - 1  # on_step counts the call: a multiple
        try:
            return self.on_step()
        finally:
            self.n_calls = calls


class CriticWarmup(BaseCallback):
    """Train only the critic in the updates on the first ``steps`` timesteps (PPO's value function, SAC's and
    TD3's Q networks): the policy's parameters are frozen until then, so a policy that starts at a good
    controller (a residual on its base) is not moved by a critic that has not learnt anything yet."""

    def __init__(self, steps: int) -> None:
        super().__init__()
        self.steps = int(steps)
        self.frozen = False

    def _actor_parameters(self) -> list[Any]:
        policy: Any = self.model.policy
        if getattr(policy, "actor", None) is not None:  # SAC, TD3: the actor network (its target follows it)
            return list(policy.actor.parameters())
        params = list(policy.mlp_extractor.policy_net.parameters()) + list(policy.action_net.parameters())
        log_std = getattr(policy, "log_std", None)
        return params + ([log_std] if log_std is not None else [])

    def _set(self, frozen: bool) -> None:
        for p in self._actor_parameters():
            p.requires_grad_(not frozen)
        self.frozen = frozen

    def _on_training_start(self) -> None:
        self._set(self.num_timesteps < self.steps)

    def _on_rollout_end(self) -> None:
        if self.frozen and self.num_timesteps > self.steps:
            self._set(False)

    def _on_step(self) -> bool:
        return True
