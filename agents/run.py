"""A training run: its folder, the SB3 learning loop with checkpoints and evaluation, resume.

Run folder::

    config.yaml          the resolved config (what ``--resume`` and reproductions read)
    command.txt          the command line
    versions.json        Python and package versions, git commit
    checkpoints/         model_<steps>.zip (+ _vecnormalize.pkl, _normalization.npz, _replay_buffer.pkl), and
                         manifest.json: each checkpoint's files with sizes and SHA-256 (agents.manifest)
    best/                best_model.zip by periodic evaluation (+ its normalization), evaluations.npz
    final/               model.zip at the end (+ normalization)
    logs/                progress.csv (continued across resumes) and TensorBoard events (SB3's logger)
    evaluation/          the table against the baselines (evaluation tool): CSV, JSON, plots
    status.json          completed, interrupted by SIGINT/SIGTERM, or stopped (diverged, a folder not writable, a
                         full disk), timesteps; a resume removes the previous one (kept in resumes.json)
    resumes.json         each resume: the checkpoint read, those skipped and why, the changes it made
    train.lock           held (fcntl.flock) by the process training in the folder, with its pid

Nothing is written before the config, the env and the algorithm (and an imitation's teacher) have accepted
the config. One process at a time owns a run folder: the lock is taken before anything is written, and a
second ``train`` or ``--resume`` on the folder is refused naming the holder's pid. A resume reads the newest
checkpoint whose files match the manifest, checks the run's other files (``progress.csv``,
``evaluations.npz``, the best model, ``resumes.json``) before writing, keeps the run's identity (only
``--timesteps`` may change, recorded), and continues ``progress.csv`` and the periodic evaluations instead
of starting them over.

SIGINT or SIGTERM (:class:`~agents.callbacks.Interrupts`) stops every algorithm, and the imitation phase, at
its next step after exactly one checkpoint (``RunResult.interrupted``; the command exits 130 or 143); a second
signal stops at once. A folder that cannot be written (read-only, a full disk) stops the run with
:class:`TrainingStopped` naming the path, with ``status.json`` written when it can be and the run resumable
from its last checkpoint.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import platform
import shlex
import subprocess
import sys
import time
import warnings
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import yaml
from stable_baselines3.common.callbacks import CallbackList, ProgressBarCallback

from . import manifest
from .callbacks import (
    CheckpointCallback,
    CriticWarmup,
    Interrupts,
    NonFiniteTraining,
    SaveBestNormalization,
    SeededEvalCallback,
    TrainingInterrupted,
    atomic_write,
    policy_problem,
    save_checkpoint,
)
from .config import OFF_POLICY, RLLIB_ALGORITHMS, TrainConfig, train_config
from .factory import algorithm_class, make_env, make_model
from .logs import check_evaluations, check_progress, configure_logger, restore_evaluations

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: no lock
    fcntl = None  # type: ignore[assignment]


@dataclass
class RunResult:
    run_dir: Path
    status: str  # "completed" or "interrupted by SIGINT/SIGTERM"
    timesteps: int
    model_path: Path
    evaluation: Any = None  # suspension_env.evaluation.Evaluation, when run
    seconds: float = 0.0
    interrupted: str | None = None  # the signal that stopped the run ("SIGINT", "SIGTERM"), None: it ran to its end


def versions() -> dict[str, Any]:
    out: dict[str, Any] = {"python": platform.python_version(), "platform": platform.platform()}
    for pkg in ("suspension-env", "numpy", "scipy", "numba", "gymnasium", "stable-baselines3", "torch", "ray"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    try:
        root = Path(__file__).resolve().parents[1]
        out["git_commit"] = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True,
                                           timeout=10).stdout.strip() or None
        dirty = subprocess.run(["git", "status", "--porcelain"], cwd=root, capture_output=True, text=True, timeout=10)
        out["git_dirty"] = bool(dirty.stdout.strip())
    except (OSError, subprocess.SubprocessError):
        out["git_commit"] = None
    return out


def latest_checkpoint(run_dir: Path) -> tuple[Path, int]:
    """The most advanced intact checkpoint of a run (checked against its manifest when it has one)."""
    ckpt, _ = manifest.newest_intact(run_dir / "checkpoints", ())
    return ckpt.model, ckpt.timesteps


def needed_companions(cfg: TrainConfig) -> tuple[str, ...]:
    """The files beside ``model_<steps>.zip`` without which a resume would silently lose state."""
    needs = ("_vecnormalize.pkl",) if (cfg.normalize.observation or cfg.normalize.reward) else ()
    return needs + (("_replay_buffer.pkl",) if cfg.algorithm in OFF_POLICY else ())


#: the overrides a resume may take (each recorded in resumes.json); anything else would change the run's identity
RESUMABLE_OVERRIDES = ("timesteps",)


def resume_config(run: Path, overrides: dict[str, Any]) -> tuple[TrainConfig, dict[str, list[Any]]]:
    """The run's own config with the overrides a resume allows, and the changes they make ({key: [old, new]}).

    An override that would change what the run is (its seed, say) is refused, naming it."""
    if not (run / "config.yaml").is_file():
        raise ValueError(f"--resume: {str(run)!r} is not a run folder (no config.yaml)")
    stored = train_config(run / "config.yaml")
    given = {k: v for k, v in overrides.items() if v is not None}
    changes: dict[str, list[Any]] = {}
    for key, value in given.items():
        old = getattr(stored, key)
        if value == old:
            continue
        if key not in RESUMABLE_OVERRIDES:
            raise ValueError(f"--resume: --{key} {value} would change the run's {key} ({old}); a resumed run keeps "
                             f"its identity (only {', '.join('--' + k for k in RESUMABLE_OVERRIDES)} may change)")
        changes[key] = [old, value]
    return (train_config(stored, **{k: v for k, v in given.items() if k in changes}) if changes else stored), changes


def likely_causes(cfg: TrainConfig) -> str:
    """The settings that most often make a training go non-finite, as they are in ``cfg``."""
    causes = []
    if cfg.log_std_init is not None and cfg.log_std_init > 2.0:
        causes.append(f"log_std_init: {cfg.log_std_init} (an initial action std of e^{cfg.log_std_init:g} = "
                      f"{math.exp(min(cfg.log_std_init, 700.0)):.3g} in normalized action units; 0 or below is usual)")
    lr = cfg.hyperparameters.get("learning_rate")
    if isinstance(lr, (int, float)) and lr > 1e-2:
        causes.append(f"hyperparameters.learning_rate: {lr} (1e-4 to 1e-3 is usual)")
    if not cfg.normalize.reward:
        causes.append("normalize.reward: false (unscaled returns)")
    return "; ".join(causes) or "a learning rate too large for the reward scale (lower hyperparameters.learning_rate)"


def _say(message: str) -> None:
    print(f"train: {message}", file=sys.stderr, flush=True)


def default_run_dir(config: TrainConfig) -> Path:
    name = config.env_id.split("/")[-1].replace("-v0", "").lower()
    mode = str(config.env.get("actuator", {}).get("mode", "active"))
    return Path("runs") / f"{name}-{mode}-{config.algorithm.lower()}-{time.strftime('%Y%m%d-%H%M%S')}"


LOCK = "train.lock"


class RunLock:
    """The exclusive lock of a run folder (``fcntl.flock`` on its ``train.lock``, which holds the holder's pid),
    held from before the first write to the end of :func:`train`: a second process is refused naming the
    folder and the pid. The kernel drops the lock when the process ends, however it ends."""

    def __init__(self, run: Path, flag: str) -> None:
        self.run, self.flag = run, flag
        self.fd: int | None = None

    def __enter__(self) -> RunLock:
        path = self.run / LOCK
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise ValueError(f"{self.flag}: cannot write in the run folder {str(self.run)!r} ({exc.strerror}); "
                             "give a folder you can write to") from None
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "unknown"
                os.close(fd)
                raise ValueError(f"{self.flag}: the run folder {str(self.run)!r} is in use by another training "
                                 f"(pid {holder}, holding {LOCK}); wait for it to end, or give another folder") \
                    from None
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        except OSError as exc:
            os.close(fd)
            raise ValueError(f"{self.flag}: cannot write in the run folder {str(self.run)!r} ({exc.strerror}); "
                             "give a folder you can write to") from None
        self.fd = fd
        return self

    def __exit__(self, *exc: object) -> None:
        if self.fd is not None:
            os.close(self.fd)  # the file stays: removing it would let a third process lock a new file meanwhile
            self.fd = None


def _holds_a_run(run: Path) -> bool:
    return (run / "checkpoints").is_dir() and any((run / "checkpoints").iterdir())


def write_json(path: Path, data: Any) -> None:
    """``data`` as JSON in ``path``, atomically."""
    atomic_write(path, lambda p: p.write_text(json.dumps(data, indent=2), encoding="utf-8"))


def check_run_files(run: Path) -> None:
    """Before a resume writes anything: ``ValueError`` naming the first of the run's files it would read or
    continue that is damaged (``progress.csv``, ``evaluations.npz``, the best model and its companions,
    ``resumes.json``), and what to do."""
    check_progress(run / "logs" / "progress.csv")
    check_evaluations(run / "best" / "evaluations.npz")
    best = run / "best"
    for path in sorted(best.glob("best_model*")) if best.is_dir() else []:
        problem = manifest.damage(path) if ".tmp" not in path.name else None
        if problem is not None:
            raise ValueError(f"--resume: {str(path)!r} is damaged ({problem}); restore it, or move best/best_model* "
                             "aside to resume without it (the first evaluation that beats the best so far writes a "
                             "new one; until then the final evaluation takes final/model.zip)")
    read_resumes(run / "resumes.json")


def read_resumes(path: Path) -> list[Any]:
    """The resumes recorded in ``path`` (none when it does not exist); ``ValueError`` naming it when it is not a
    JSON list (it is never silently replaced)."""
    if not path.exists():
        return []
    try:
        history = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        history, why = None, f"{type(exc).__name__}: {str(exc)[:120]}"
    else:
        why = f"a JSON {type(history).__name__}"
    if not isinstance(history, list):
        raise ValueError(f"--resume: {str(path)!r} is not the run's list of resumes ({why}); restore it, or move it "
                         "aside to resume with a new one")
    return history


def actual_total(model: Any, start: int, total: int) -> int:
    """The timesteps ``model.learn`` will have taken from ``start`` for a requested ``total``: PPO collects
    whole rollouts of ``n_steps x num_envs``, SAC and TD3 ``train_freq x num_envs`` steps between updates
    (``total`` itself when it cannot be told beforehand: ARS, or ``train_freq`` in episodes)."""
    remaining = total - start
    if remaining <= 0:
        return start
    per = 0
    if hasattr(model, "n_steps"):
        per = int(model.n_steps) * int(model.n_envs)
    elif getattr(model, "train_freq", None) is not None and getattr(model.train_freq.unit, "value", "") == "step":
        per = int(model.train_freq.frequency) * int(model.n_envs)
    return start + -(-remaining // per) * per if per > 0 else total


def _say_total(cfg: TrainConfig, model: Any, start: int) -> None:
    """Say up front when the algorithm will train more than the configured total (whole rollouts)."""
    total = actual_total(model, start, cfg.timesteps)
    if total == cfg.timesteps:
        return
    per = (f"rollouts of hyperparameters.n_steps x num_envs = {model.n_steps} x {model.n_envs} = "
           f"{model.n_steps * model.n_envs} timesteps" if hasattr(model, "n_steps") else
           f"train_freq x num_envs = {model.train_freq.frequency} x {model.n_envs} timesteps between updates")
    _say(f"note: {cfg.algorithm} collects whole {per}: this run will train {total} timesteps, not the "
         f"{cfg.timesteps} of its timesteps (--timesteps)")


def collapsed(model: Any, exc: BaseException) -> bool:
    """Whether ``exc``, raised by ``learn``, comes from a policy that diverged: non-finite parameters, a
    degenerate action std, or torch.distributions refusing the parameters the policy computed."""
    if isinstance(exc, NonFiniteTraining) or policy_problem(model) is not None:
        return True
    return isinstance(exc, ValueError) and str(exc).startswith("Expected parameter")


@dataclass
class _Progress:
    """How far :func:`train` got: what its exception handlers need."""

    t0: float
    interrupts: Interrupts
    run: Path | None = None
    cfg: TrainConfig | None = None
    writing: bool = False  # the run folder is locked and being written


def train(
    config: TrainConfig | str | Path | dict[str, Any],
    run_dir: str | Path | None = None,
    resume: str | Path | None = None,
    progress_bar: bool = True,
    evaluate_at_end: bool = True,
    command: list[str] | None = None,
    after_evaluation: Any = None,
    **overrides: Any,
) -> RunResult:
    """Train (or resume) a policy; see the module docstring for what the run folder holds.

    ``overrides`` (``timesteps``, ``seed``) replace config keys; with ``resume`` the run's own
    ``config.yaml`` is used and training continues from its last checkpoint to the configured total.
    ``after_evaluation``: an SB3 callback run after every periodic evaluation (its ``parent`` is SB3's
    ``EvalCallback``, holding ``last_mean_reward``): how a sweep reports to Ray Tune.

    SIGINT or SIGTERM returns a result with ``interrupted`` set, after a checkpoint; one before anything is
    written raises :class:`~agents.callbacks.TrainingInterrupted`. :class:`TrainingStopped`: the training
    diverged, or the run folder could not be written (the message names the path and what was kept).
    """
    with Interrupts(deferred=False) as interrupts, contextlib.ExitStack() as held:
        state = _Progress(time.perf_counter(), interrupts)
        try:
            return _train(state, held, config, run_dir, resume, progress_bar, evaluate_at_end, command,
                          after_evaluation, overrides)
        except TrainingInterrupted as stop:
            if not state.writing or state.run is None:
                raise
            return _interrupted(state.run, stop.signal_name, time.perf_counter() - state.t0)


def _interrupted(run: Path, signal_name: str, seconds: float, model_path: Path | None = None) -> RunResult:
    """Record a run stopped by ``signal_name`` in ``status.json`` (when it can be written), at its newest
    checkpoint."""
    try:
        ckpt: Path | None
        ckpt, steps = latest_checkpoint(run)
    except ValueError:
        ckpt, steps = None, 0
    status = f"interrupted by {signal_name}"
    with contextlib.suppress(OSError):
        write_json(run / "status.json", {"status": status, "timesteps": steps,
                                         "checkpoint": None if ckpt is None else str(ckpt),
                                         "seconds": round(seconds, 1)})
    return RunResult(run, status, steps, model_path or ckpt or run, seconds=seconds, interrupted=signal_name)


def _train(state: _Progress, held: contextlib.ExitStack, config: Any, run_dir: str | Path | None,
           resume: str | Path | None, progress_bar: bool, evaluate_at_end: bool, command: list[str] | None,
           after_evaluation: Any, overrides: dict[str, Any]) -> RunResult:
    import torch

    t0 = state.t0
    changes: dict[str, list[Any]] = {}
    progress = None  # an interrupted imitation phase's state, continued by this resume
    manifest_note: str | None = None
    if resume is not None:
        run = Path(resume)
        cfg, changes = resume_config(run, overrides)
        held.enter_context(RunLock(run, "--resume"))  # before reading: another process may be writing them
        if cfg.algorithm in RLLIB_ALGORITHMS:
            return _rllib(cfg, run, True, changes, evaluate_at_end, command, after_evaluation)
        _, manifest_problem = manifest.load(run / "checkpoints")
        if manifest_problem is not None:
            manifest_note = f"checkpoints/{manifest.MANIFEST} {manifest_problem}"
            _say(f"{manifest_note}: each checkpoint's files were checked on their own (the older intact "
                 f"checkpoints are kept in the manifest, unverified; the damaged one is kept as "
                 f"{manifest.MANIFEST}.damaged)")
        ckpt, skipped = manifest.newest_intact(run / "checkpoints", needed_companions(cfg))
        for line in skipped:
            _say(f"skipped checkpoint {line}")
        if cfg.imitation is not None and ckpt.timesteps < cfg.imitation.total_samples:
            from .imitation import load_progress

            saved = ckpt.model.with_name(f"{ckpt.model.stem}_imitation.npz")
            if not saved.is_file():
                raise ValueError(f"--resume: checkpoint {ckpt.model.name} is from before the end of the imitation "
                                 f"phase ({cfg.imitation.total_samples} timesteps) and has no {saved.name} to "
                                 "continue it from; train it again")
            progress = load_progress(saved)
        if "timesteps" in changes and cfg.timesteps <= ckpt.timesteps:
            raise ValueError(f"--timesteps {cfg.timesteps}: the run already has {ckpt.timesteps} timesteps "
                             f"(checkpoint {ckpt.model.name}); give a larger total")
        check_run_files(run)
        if ckpt.verified:
            _say(f"resuming from {ckpt.model.name} ({ckpt.timesteps} timesteps; its files match the run's manifest)")
        else:
            _say(f"resuming from {ckpt.model.name}: no checkpoint manifest vouches for it (there is none, or none "
                 "usable), so nothing could be verified; loading its .zip and .pkl files runs pickled code stored in "
                 "them: resume only runs you trust")
    else:
        cfg = train_config(config, **overrides)
        run = Path(run_dir) if run_dir is not None else default_run_dir(cfg)
        if run.exists() and not run.is_dir():
            raise ValueError(f"--run-dir: {str(run)!r} exists and is not a folder; give a folder")
        if _holds_a_run(run):
            raise ValueError(f"--run-dir: {str(run)!r} already holds a run; use --resume to continue it")
        if cfg.algorithm in RLLIB_ALGORITHMS:
            return _rllib(cfg, run, False, changes, evaluate_at_end, command, after_evaluation)
    state.run, state.cfg = run, cfg
    torch.set_num_threads(cfg.torch_threads)
    off_policy = cfg.algorithm in OFF_POLICY
    ckpt_dir, best_dir = run / "checkpoints", run / "best"
    # everything is built before anything is written: a config the env or the algorithm refuses leaves no folder
    envs: list[Any] = []

    def close_envs() -> None:
        while envs:
            envs.pop().close()

    held.callback(close_envs)
    if resume is not None:
        env = make_env(cfg, cfg.num_envs, cfg.seed, training=True, normalize_from=ckpt.vecnormalize)
        envs.append(env)
        try:
            model = algorithm_class(cfg.algorithm).load(str(ckpt.model), env=env, device="cpu")
            if ckpt.replay_buffer is not None:
                model.load_replay_buffer(str(ckpt.replay_buffer))  # type: ignore[attr-defined]
        except Exception as exc:  # noqa: BLE001 - a damaged file of an unverified run: name it
            raise ValueError(f"--resume: checkpoint {str(ckpt.model)!r} could not be loaded "
                             f"({type(exc).__name__}: {exc})") from None
    else:
        env = make_env(cfg, cfg.num_envs, cfg.seed, training=True)
        envs.append(env)
        try:
            model = make_model(cfg, env, tensorboard_log=None)
        except (AssertionError, TypeError) as exc:  # SB3's own checks of combinations the config cannot see
            raise ValueError(f"hyperparameters: {cfg.algorithm} refused this config: {exc or type(exc).__name__}") \
                from None
    if cfg.imitation is not None and model.num_timesteps < cfg.imitation.total_samples:
        from .imitation import check_teacher

        check_teacher(model, cfg.imitation)
    eval_env = make_env(cfg, min(cfg.eval.episodes, 16), cfg.eval.seed, training=False)
    envs.append(eval_env)
    learn_from = max(model.num_timesteps, cfg.imitation.total_samples if cfg.imitation is not None else 0)
    _say_total(cfg, model, learn_from)

    if resume is None:  # the folder and its lock: the first writes
        try:
            run.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ValueError(f"--run-dir: cannot create the run folder {str(run)!r} ({exc.strerror}); give a "
                             "folder you can write to") from None
        held.enter_context(RunLock(run, "--run-dir"))
        if _holds_a_run(run):  # again, under the lock: another process may have started it meanwhile
            raise ValueError(f"--run-dir: {str(run)!r} already holds a run; use --resume to continue it")
    state.writing = True
    state.interrupts.deferred = True  # from here a first signal is saved in a checkpoint before the run stops
    try:
        return _run(state, cfg, run, resume, changes, model, env, eval_env, close_envs, progress, manifest_note,
                    ckpt if resume is not None else None, skipped if resume is not None else [], off_policy,
                    ckpt_dir, best_dir, progress_bar, evaluate_at_end, command, after_evaluation)
    except OSError as exc:
        close_envs()
        raise folder_stop(run, exc, time.perf_counter() - t0) from None


def _run(state: _Progress, cfg: TrainConfig, run: Path, resume: Any, changes: dict[str, list[Any]], model: Any,
         env: Any, eval_env: Any, close_envs: Any, progress: Any, manifest_note: str | None,
         ckpt: manifest.Checkpoint | None, skipped: list[str], off_policy: bool, ckpt_dir: Path, best_dir: Path,
         progress_bar: bool, evaluate_at_end: bool, command: list[str] | None, after_evaluation: Any) -> RunResult:
    """The writing part of :func:`train`, on the locked run folder."""
    t0, interrupts = state.t0, state.interrupts
    previous_status = None
    if resume is not None and (run / "status.json").exists():  # it describes the run before this resume
        with contextlib.suppress(OSError, ValueError):
            previous_status = json.loads((run / "status.json").read_text(encoding="utf-8")).get("status")
        (run / "status.json").unlink()
    if resume is None or changes:
        atomic_write(run / "config.yaml",
                     lambda p: p.write_text(yaml.safe_dump(cfg.to_dict(), sort_keys=False), encoding="utf-8"))
    cmd = command if command is not None else sys.argv
    with open(run / "command.txt", "a", encoding="utf-8") as fh:
        fh.write(shlex.join(cmd) + "\n")
    write_json(run / "versions.json", versions())
    logger, dropped = configure_logger(run / "logs", ckpt.timesteps if ckpt is not None else None)
    model.set_logger(logger)
    # the adapter reports episodes itself (Monitor-style "episode" infos), evaluation rewards are raw
    warnings.filterwarnings("ignore", message="Evaluation environment is not wrapped with a ``Monitor``")
    checkpoint = CheckpointCallback(ckpt_dir, cfg.checkpoint_frequency, replay_buffer=off_policy,
                                    minutes=cfg.checkpoint_minutes, interrupts=interrupts)
    best_dir.mkdir(parents=True, exist_ok=True)
    evaluation_cb = SeededEvalCallback(
        eval_env, seed=cfg.eval.seed, n_eval_episodes=cfg.eval.episodes,
        eval_freq=max(1, cfg.eval.frequency // cfg.num_envs),
        best_model_save_path=str(best_dir), log_path=str(best_dir), deterministic=True, verbose=0,
        callback_on_new_best=SaveBestNormalization(best_dir), callback_after_eval=after_evaluation,
    )
    if ckpt is not None:
        # the evaluation schedule counts env steps from the run's start, not the resume's: evaluations stay at
        # multiples of eval.frequency after a resume from a checkpoint between two of them
        evaluation_cb.n_calls = ckpt.timesteps // cfg.num_envs
        restored = restore_evaluations(evaluation_cb, best_dir / "evaluations.npz", ckpt.timesteps)
        entry: dict[str, Any] = {"time": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "checkpoint": ckpt.model.name,
                                 "timesteps": ckpt.timesteps, "verified": ckpt.verified, "skipped": skipped,
                                 "changes": changes, "progress_rows_dropped": dropped, "evaluations_kept": restored,
                                 "previous_status": previous_status}
        if manifest_note is not None:
            entry["manifest"] = manifest_note
        if progress is not None:
            entry["imitation_iterations_kept"] = progress.iterations
        record_resume(run, entry)
    imitated = False
    if cfg.imitation is not None and model.num_timesteps < cfg.imitation.total_samples:
        from .imitation import imitate, save_progress

        evaluation_cb.init_callback(model)
        done = imitate(model, cfg.imitation, evaluate=evaluation_cb.evaluate_now, say=_say, seed=cfg.seed,
                       stop=interrupts.stop, progress=progress)
        companions = {}
        if done.interrupted and done.progress is not None:
            kept = done.progress
            companions["_imitation.npz"] = lambda p: save_progress(p, kept)
        save_checkpoint(model, ckpt_dir, f"model_{model.num_timesteps}", replay_buffer=False, companions=companions)
        if interrupts.signal:  # that checkpoint is the one the signal asked for
            checkpoint.interrupted = interrupts.signal
        imitated = True
    remaining = max(0, cfg.timesteps - model.num_timesteps)
    if remaining and not checkpoint.interrupted:
        callbacks = [checkpoint, evaluation_cb] + ([CriticWarmup(cfg.critic_warmup)] if cfg.critic_warmup else [])
        bar = ProgressBarCallback() if progress_bar else None  # SB3's own, held to be closed however learn ends
        try:
            model.learn(total_timesteps=remaining, callback=CallbackList(callbacks + ([bar] if bar else [])),
                        reset_num_timesteps=resume is None and not imitated)
        except TrainingInterrupted as stop:  # an algorithm that went on after the checkpoint's stop (ARS)
            if not stop.checkpointed:
                raise
            model.num_timesteps = checkpoint.saved[-1]  # the steps the checkpoint holds
        except OSError:
            raise
        except Exception as exc:
            if collapsed(model, exc):
                close_envs()
                raise non_finite_stop(run, cfg, model, exc, time.perf_counter() - t0) from None
            raise
        finally:
            if bar is not None and getattr(bar, "pbar", None) is not None:
                bar.pbar.close()
    interrupts.deferred = False  # nothing is left to checkpoint: a signal from here stops the run at once
    final = save_checkpoint(model, run / "final", "model", replay_buffer=False)
    close_envs()
    if checkpoint.interrupted:
        return _interrupted(run, checkpoint.interrupted, time.perf_counter() - t0,
                            ckpt_dir / f"model_{checkpoint.saved[-1]}.zip" if checkpoint.saved else None)
    result = RunResult(run, "completed", int(model.num_timesteps), final)
    if evaluate_at_end and cfg.eval.final_episodes > 0:
        from suspension_env.evaluation import evaluate

        chosen = best_dir / "best_model.zip"
        chosen = chosen if chosen.is_file() else final
        result.evaluation = evaluate(
            cfg.env_id, [*cfg.eval.final_policies, str(chosen)], episodes=cfg.eval.final_episodes,
            seed=cfg.eval.final_seed, env_kwargs=dict(cfg.env), out_dir=run / "evaluation", progress=progress_bar,
        )
    result.seconds = time.perf_counter() - t0
    write_json(run / "status.json", {"status": result.status, "timesteps": result.timesteps,
                                     "seconds": round(result.seconds, 1)})
    return result


def _rllib(cfg: TrainConfig, run: Path, resumed: bool, changes: dict[str, list[Any]], evaluate_at_end: bool,
           command: list[str] | None, after_evaluation: Any) -> RunResult:
    """The RLlib engine (``algorithm: rllib_ppo``) on the same run folder (:mod:`agents.rllib`)."""
    try:
        from .rllib import train_rllib
    except ImportError as exc:  # pragma: no cover - the ray extra missing
        raise ValueError(f"algorithm {cfg.algorithm} needs RLlib (pip install 'suspension-env[ray]'): {exc}") from None
    if after_evaluation is not None:
        raise ValueError(f"after_evaluation is an SB3 callback; {cfg.algorithm} runs do not take one")
    if resumed and "timesteps" in changes:
        _say(f"the run's total becomes {cfg.timesteps} timesteps")
    result: RunResult = train_rllib(cfg, run, resumed, changes, evaluate_at_end,
                                    command if command is not None else sys.argv)
    return result


def record_resume(run: Path, entry: dict[str, Any]) -> None:
    """Append one resume (the checkpoint it read, what it skipped, the changes it made) to ``resumes.json``
    (``ValueError`` naming it when it is not a JSON list: never silently replaced)."""
    history = read_resumes(run / "resumes.json")
    history.append(entry)
    write_json(run / "resumes.json", history)


#: what to do about an OSError of the run folder, by errno
_ADVICE = {errno.ENOSPC: "free disk space", errno.EDQUOT: "free disk space (the disk quota is reached)",
           errno.EACCES: "make {folder!r} writable", errno.EPERM: "make {folder!r} writable",
           errno.EROFS: "give a run folder on a writable file system"}


def folder_stop(run: Path, exc: OSError, seconds: float) -> TrainingStopped:
    """A run stopped by an ``OSError`` writing its folder (read-only, a full disk): recorded in ``status.json``
    when that can still be written; the message names the path, what to do, and the checkpoint to resume."""
    path = Path(exc.filename) if exc.filename else run
    folder = path.parent if path != run else run
    advice = _ADVICE.get(exc.errno or 0, "check {folder!r}").format(folder=str(folder))
    try:
        good: Path | None
        good, steps = latest_checkpoint(run)
    except (ValueError, OSError):
        good, steps = None, 0
    why = exc.strerror or type(exc).__name__
    try:
        write_json(run / "status.json", {"status": f"stopped: could not write {path}", "error": why,
                                         "timesteps": steps, "last_good_checkpoint": None if good is None else str(good),
                                         "seconds": round(seconds, 1)})
        recorded = ""
    except OSError:
        recorded = " (status.json could not be written either)"
    then = (f"then resume it (--resume {str(run)!r}) from {good.name} ({steps} timesteps)" if good is not None else
            "then start it again (no checkpoint had been written)")
    return TrainingStopped(f"could not write {str(path)!r} ({why}){recorded}: {advice}, {then}")


def non_finite_stop(run: Path, cfg: TrainConfig, model: Any, exc: BaseException, seconds: float) -> TrainingStopped:
    """Record a training that went non-finite in ``status.json`` and say where its last good checkpoint is."""
    try:
        good: Path | None
        good, steps = latest_checkpoint(run)
    except ValueError:
        good, steps = None, 0
    detail = (str(exc).splitlines() or [""])[0][:300]  # a torch.distributions error dumps the tensor after it
    problem = policy_problem(model) or "an action distribution torch refused"
    with contextlib.suppress(OSError):
        write_json(run / "status.json", {
            "status": "stopped: the training went non-finite", "timesteps": steps,
            "at_timesteps": int(model.num_timesteps), "last_good_checkpoint": None if good is None else str(good),
            "problem": problem, "error": detail, "seconds": round(seconds, 1)})
    kept = (f"the last good checkpoint is {str(good)!r} ({steps} timesteps; resume it with a corrected config)"
            if good is not None else "no checkpoint had been written yet")
    return TrainingStopped(f"the training went non-finite or degenerate by {int(model.num_timesteps)} timesteps: "
                           f"the policy has {problem} ({type(exc).__name__}: {detail}); {kept}. Likely cause: "
                           f"{likely_causes(cfg)}")


class TrainingStopped(RuntimeError):
    """A training that could not go on (its policy diverged, its folder could not be written); the message
    says what was kept and what to do."""
