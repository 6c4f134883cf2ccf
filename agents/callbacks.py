"""Training callbacks: atomic checkpoints (model, normalization, replay buffer) recorded in the checkpoint
manifest, by steps and by wall time (at most one per rollout), saving once and stopping on SIGINT or SIGTERM
(:class:`Interrupts`); a stop when the policy goes non-finite or degenerate; and the best model by periodic
evaluation, written atomically with its normalization statistics."""

from __future__ import annotations

import contextlib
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
from .run_folder import atomic_write, temporary


class NonFiniteTraining(RuntimeError):
    """The policy's parameters (or what it computed from them) became NaN or infinite."""


class TrainingInterrupted(KeyboardInterrupt):  # noqa: N818 - a KeyboardInterrupt, as SIGINT's own
    """SIGINT or SIGTERM stopped the training (a ``KeyboardInterrupt``: no ``except Exception`` on the way
    swallows it, and a caller handling Ctrl-C handles it). ``checkpointed``: the first signal's checkpoint was
    written."""

    def __init__(self, signal_name: str, checkpointed: bool) -> None:
        super().__init__(f"interrupted by {signal_name}")
        self.signal_name = signal_name
        self.checkpointed = checkpointed


class Interrupts:
    """SIGINT and SIGTERM while a training holds its run folder (a context manager; in the main thread only, to
    which Python delivers signals: a Ray trial runs in a thread, and Ray stops it).

    With ``deferred`` true the first signal is recorded in ``signal``: the training checkpoints and stops at
    its next step (:class:`CheckpointCallback`, the imitation phase). Otherwise (nothing to save yet, or
    nothing left to save) it raises :class:`TrainingInterrupted` at once. A second signal always raises at
    once: it is never ignored."""

    def __init__(self, deferred: bool = True) -> None:
        self.deferred = deferred
        self.signal: str | None = None
        self._old: dict[int, Any] = {}

    def __enter__(self) -> Interrupts:
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)
        self._old = {}

    def _handle(self, signum: int, frame: Any) -> None:
        name = signal.Signals(signum).name
        if self.signal is not None or not self.deferred:
            self.signal = self.signal or name
            raise TrainingInterrupted(name, checkpointed=False)
        self.signal = name

    def stop(self) -> bool:
        """Whether a signal asks the training to stop (for loops outside SB3's ``learn``)."""
        return self.signal is not None


def policy_problem(model: Any) -> str | None:
    """What makes the model's policy unusable (``None``: nothing): a non-finite parameter, or a Gaussian
    policy's action std ``exp(log_std)`` that is 0 or infinite (a finite but collapsed ``log_std``, which makes
    torch refuse the action distribution)."""
    import torch

    if not all(bool(torch.isfinite(p).all()) for p in model.policy.parameters()):
        return "non-finite (NaN or inf) parameters"
    log_std = getattr(model.policy, "log_std", None)
    if isinstance(log_std, torch.Tensor):
        log_std = log_std.detach()
        std = torch.exp(log_std)
        if not bool(torch.isfinite(std).all() and (std > 0).all()):
            return (f"a degenerate action std (log_std from {float(log_std.min()):.3g} to {float(log_std.max()):.3g}: "
                    "exp(log_std) is 0 or infinite)")
    return None


def finite_parameters(model: Any) -> bool:
    """Whether the model's policy is usable: every parameter finite, and an action std neither 0 nor infinite."""
    return policy_problem(model) is None


_atomic = atomic_write


def policy_base(model: Any) -> tuple[str, dict[str, Any]] | None:
    """The base controller of a residual policy's training env and its keyword arguments (``None``: a plain
    policy)."""
    env = model.get_env()
    while env is not None:
        name = getattr(env, "base_name", None)
        if name is not None:
            return str(name), dict(getattr(env, "base_kwargs", {}))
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
        written.append(save_base(zip_path, *base))
    frames = frame_stack(model)
    if frames > 1:
        written.append(save_frame_stack(zip_path, frames))
    return written


def save_checkpoint(model: Any, folder: Path, stem: str, replay_buffer: bool,
                    companions: dict[str, Any] | None = None) -> Path:
    """Write ``<stem>.zip``, its VecNormalize state and observation statistics (and replay buffer, the base
    controller of a residual policy, the frame stack of a policy observing several observations), each
    atomically (a crash leaves the previous files intact), then record them with their sizes and SHA-256 in
    the folder's manifest (:mod:`suspension_env.agents.manifest`). ``companions``: more files, ``{suffix: write(path)}``
    (the imitation phase's state), written and recorded the same way.

    A policy with a non-finite parameter (or a degenerate action std) is never saved: :class:`NonFiniteTraining`
    is raised instead, so the last checkpoint on disk stays the last good one."""
    problem = policy_problem(model)
    if problem is not None:
        raise NonFiniteTraining(f"the policy has {problem} at {model.num_timesteps} timesteps")
    folder.mkdir(parents=True, exist_ok=True)
    zip_path = folder / f"{stem}.zip"
    written = save_records(model, zip_path)
    for suffix, write in (companions or {}).items():
        _atomic(folder / f"{stem}{suffix}", write)
        written.append(folder / f"{stem}{suffix}")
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
    most that much), at most once per rollout (a PPO rollout, an ARS iteration, an off-policy collection
    between updates: a tiny ``frequency`` or ``minutes`` cannot checkpoint every step of a rollout); and once
    more, then stop, on SIGINT or SIGTERM (``interrupts``: the run's :class:`Interrupts`; by default the
    callback installs its own during ``learn``). An algorithm that goes on after the stop (sb3-contrib's ARS
    ignores ``on_step``'s ``False``) gets :class:`TrainingInterrupted` at its next step, with no second
    checkpoint. After every rollout the policy is checked: a non-finite one raises :class:`NonFiniteTraining`
    before anything is saved."""

    def __init__(self, folder: Path, frequency: int, replay_buffer: bool, minutes: float = math.inf,
                 interrupts: Interrupts | None = None) -> None:
        super().__init__()
        self.folder = folder
        self.frequency = frequency
        self.seconds = 60.0 * minutes
        self.replay_buffer = replay_buffer
        self.interrupts = interrupts
        self._own = interrupts is None  # installed by the callback itself, for learn only
        self.interrupted: str | None = None
        self.saved: list[int] = []  # the timesteps of the checkpoints this run wrote
        self._next = 0
        self._last = 0.0
        self._rollout_saved = False

    def _on_training_start(self) -> None:
        self._next = (self.num_timesteps // self.frequency + 1) * self.frequency
        self._last = time.monotonic()
        if self._own:
            self.interrupts = Interrupts().__enter__()

    def _save(self) -> None:
        save_checkpoint(self.model, self.folder, f"model_{self.num_timesteps}", self.replay_buffer)
        self.saved.append(self.num_timesteps)
        self._last = time.monotonic()
        self._rollout_saved = True

    def _on_rollout_start(self) -> None:
        self._rollout_saved = False

    def _on_step(self) -> bool:
        signalled = self.interrupts.signal if self.interrupts is not None else None
        if signalled:
            if self.interrupted:  # the algorithm did not stop at the False of the step that saved
                self._on_training_end()
                raise TrainingInterrupted(self.interrupted, checkpointed=True)
            self.interrupted = signalled
            self._save()
            return False
        if self._rollout_saved:
            return True
        if self.num_timesteps >= self._next:
            self._save()
            self._next = (self.num_timesteps // self.frequency + 1) * self.frequency
        elif time.monotonic() - self._last >= self.seconds:
            self._save()
        return True

    def _on_rollout_end(self) -> None:
        problem = policy_problem(self.model)
        if problem is not None:
            raise NonFiniteTraining(f"the policy has {problem} by {self.num_timesteps} timesteps")

    def _on_training_end(self) -> None:
        if self._own and self.interrupts is not None:
            self.interrupts.__exit__()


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


class _SaveBest(BaseCallback):
    """The best model written atomically (SB3's ``EvalCallback`` writes it in place: a kill mid-write would
    leave a truncated ``best_model.zip``), then the caller's callback on a new best."""

    def __init__(self, path: Path, then: BaseCallback | None) -> None:
        super().__init__()
        self.path = path
        self.then = then

    def _init_callback(self) -> None:
        if self.then is not None:
            self.then.init_callback(self.model)
            self.then.parent = self.parent

    def _on_step(self) -> bool:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        _atomic(self.path, lambda p: self.model.save(str(p)))
        return self.then.on_step() if self.then is not None else True


class SeededEvalCallback(EvalCallback):
    """SB3's ``EvalCallback`` that re-seeds its env before every evaluation (``seed``, ``seed + 1``, ... per
    env): every point of the learning curve is measured on the same episodes, the ones the baselines'
    lines are measured on. ``best_model.zip`` and ``evaluations.npz`` are written atomically (a temporary
    file of this process, renamed), so a kill never leaves them truncated."""

    def __init__(self, *args: Any, seed: int, **kwargs: Any) -> None:
        best = kwargs.pop("best_model_save_path", None)
        if best is not None:
            kwargs["callback_on_new_best"] = _SaveBest(Path(best) / "best_model.zip",
                                                       kwargs.get("callback_on_new_best"))
        super().__init__(*args, **kwargs)
        self.seed = seed
        self.evaluations_path: Path | None = None
        if self.log_path is not None:  # SB3 writes log_path + ".npz": a temporary name, renamed after each write
            self.evaluations_path = Path(self.log_path + ".npz")
            self.log_path = str(temporary(self.evaluations_path))[:-len(".npz")]

    def _on_step(self) -> bool:
        if not (self.eval_freq > 0 and self.n_calls % self.eval_freq == 0):
            return True  # no evaluation at this step (SB3's own _on_step would do nothing either)
        self.eval_env.seed(self.seed)
        if self.evaluations_path is None or self.log_path is None:
            return super()._on_step()
        written = Path(self.log_path + ".npz")
        try:
            result = super()._on_step()
            if written.is_file():
                os.replace(written, self.evaluations_path)
        except OSError as exc:
            with contextlib.suppress(OSError):
                written.unlink()
            if exc.filename is not None and Path(exc.filename) in (written, written.parent):
                raise OSError(exc.errno, exc.strerror, str(self.evaluations_path)) from exc
            raise
        return result

    def evaluate_now(self) -> bool:
        """One evaluation at once, at the model's current ``num_timesteps``, outside ``learn`` (the imitation
        phase, :mod:`suspension_env.agents.imitation`): logged, recorded in the evaluations file and saved if a new best like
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
