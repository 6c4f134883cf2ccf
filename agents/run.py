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
    status.json          completed, interrupted, or stopped (non-finite), timesteps
    resumes.json         each resume: the checkpoint read, those skipped and why, the changes it made

Nothing is written before the config, the env and the algorithm have accepted the config. A resume reads
the newest checkpoint whose files match the manifest, keeps the run's identity (only ``--timesteps`` may
change, recorded), and continues ``progress.csv`` and the periodic evaluations instead of starting them over.
"""

from __future__ import annotations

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
from stable_baselines3.common.callbacks import CallbackList

from . import manifest
from .callbacks import (
    CheckpointCallback,
    CriticWarmup,
    NonFiniteTraining,
    SaveBestNormalization,
    SeededEvalCallback,
    finite_parameters,
    save_checkpoint,
)
from .config import OFF_POLICY, RLLIB_ALGORITHMS, TrainConfig, train_config
from .factory import algorithm_class, make_env, make_model
from .logs import configure_logger, restore_evaluations


@dataclass
class RunResult:
    run_dir: Path
    status: str  # "completed" or "interrupted by SIGINT/SIGTERM"
    timesteps: int
    model_path: Path
    evaluation: Any = None  # suspension_env.evaluation.Evaluation, when run
    seconds: float = 0.0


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
    """
    import torch

    t0 = time.perf_counter()
    changes: dict[str, list[Any]] = {}
    if resume is not None:
        run = Path(resume)
        cfg, changes = resume_config(run, overrides)
        if cfg.algorithm in RLLIB_ALGORITHMS:
            return _rllib(cfg, run, True, changes, evaluate_at_end, command, after_evaluation)
        ckpt, skipped = manifest.newest_intact(run / "checkpoints", needed_companions(cfg))
        for line in skipped:
            _say(f"skipped checkpoint {line}")
        if cfg.imitation is not None and ckpt.timesteps < cfg.imitation.total_samples:
            raise ValueError(f"--resume: checkpoint {ckpt.model.name} is from before the end of the imitation phase "
                             f"({cfg.imitation.total_samples} timesteps), which cannot be resumed; train it again")
        if "timesteps" in changes and cfg.timesteps <= ckpt.timesteps:
            raise ValueError(f"--timesteps {cfg.timesteps}: the run already has {ckpt.timesteps} timesteps "
                             f"(checkpoint {ckpt.model.name}); give a larger total")
        if ckpt.verified:
            _say(f"resuming from {ckpt.model.name} ({ckpt.timesteps} timesteps; its files match the run's manifest)")
        else:
            _say(f"resuming from {ckpt.model.name}: this run folder has no checkpoint manifest, so nothing could be "
                 "verified; loading its .zip and .pkl files runs pickled code stored in them: resume only runs "
                 "you trust")
    else:
        cfg = train_config(config, **overrides)
        run = Path(run_dir) if run_dir is not None else default_run_dir(cfg)
        if (run / "checkpoints").exists() and any((run / "checkpoints").iterdir()):
            raise ValueError(f"--run-dir: {str(run)!r} already holds a run; use --resume to continue it")
        if cfg.algorithm in RLLIB_ALGORITHMS:
            return _rllib(cfg, run, False, changes, evaluate_at_end, command, after_evaluation)
    torch.set_num_threads(cfg.torch_threads)
    off_policy = cfg.algorithm in OFF_POLICY
    ckpt_dir, best_dir = run / "checkpoints", run / "best"
    # everything is built before anything is written: a config the env or the algorithm refuses leaves no folder
    if resume is not None:
        env = make_env(cfg, cfg.num_envs, cfg.seed, training=True, normalize_from=ckpt.vecnormalize)
        try:
            model = algorithm_class(cfg.algorithm).load(str(ckpt.model), env=env, device="cpu")
            if ckpt.replay_buffer is not None:
                model.load_replay_buffer(str(ckpt.replay_buffer))  # type: ignore[attr-defined]
        except Exception as exc:  # noqa: BLE001 - a damaged file of an unverified run: name it
            raise ValueError(f"--resume: checkpoint {str(ckpt.model)!r} could not be loaded "
                             f"({type(exc).__name__}: {exc})") from None
    else:
        env = make_env(cfg, cfg.num_envs, cfg.seed, training=True)
        try:
            model = make_model(cfg, env, tensorboard_log=None)
        except (AssertionError, TypeError) as exc:  # SB3's own checks of combinations the config cannot see
            env.close()
            raise ValueError(f"hyperparameters: {cfg.algorithm} refused this config: {exc or type(exc).__name__}") \
                from None
    eval_env = make_env(cfg, min(cfg.eval.episodes, 16), cfg.eval.seed, training=False)

    run.mkdir(parents=True, exist_ok=True)
    if resume is None or changes:
        (run / "config.yaml").write_text(yaml.safe_dump(cfg.to_dict(), sort_keys=False))
    cmd = command if command is not None else sys.argv
    with open(run / "command.txt", "a", encoding="utf-8") as fh:
        fh.write(shlex.join(cmd) + "\n")
    (run / "versions.json").write_text(json.dumps(versions(), indent=2))
    logger, dropped = configure_logger(run / "logs", ckpt.timesteps if resume is not None else None)
    model.set_logger(logger)
    # the adapter reports episodes itself (Monitor-style "episode" infos), evaluation rewards are raw
    warnings.filterwarnings("ignore", message="Evaluation environment is not wrapped with a ``Monitor``")
    checkpoint = CheckpointCallback(ckpt_dir, cfg.checkpoint_frequency, replay_buffer=off_policy,
                                    minutes=cfg.checkpoint_minutes)
    best_dir.mkdir(parents=True, exist_ok=True)
    evaluation_cb = SeededEvalCallback(
        eval_env, seed=cfg.eval.seed, n_eval_episodes=cfg.eval.episodes,
        eval_freq=max(1, cfg.eval.frequency // cfg.num_envs),
        best_model_save_path=str(best_dir), log_path=str(best_dir), deterministic=True, verbose=0,
        callback_on_new_best=SaveBestNormalization(best_dir), callback_after_eval=after_evaluation,
    )
    if resume is not None:
        restored = restore_evaluations(evaluation_cb, best_dir / "evaluations.npz", ckpt.timesteps)
        record_resume(run, {"time": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "checkpoint": ckpt.model.name,
                            "timesteps": ckpt.timesteps, "verified": ckpt.verified, "skipped": skipped,
                            "changes": changes, "progress_rows_dropped": dropped, "evaluations_kept": restored})
    imitated = False
    if cfg.imitation is not None and resume is None:
        from .imitation import imitate

        evaluation_cb.init_callback(model)
        imitate(model, cfg.imitation, evaluate=evaluation_cb.evaluate_now, say=_say, seed=cfg.seed)
        save_checkpoint(model, ckpt_dir, f"model_{model.num_timesteps}", replay_buffer=False)
        imitated = True
    remaining = max(0, cfg.timesteps - model.num_timesteps)
    if remaining:
        callbacks = [checkpoint, evaluation_cb] + ([CriticWarmup(cfg.critic_warmup)] if cfg.critic_warmup else [])
        try:
            model.learn(total_timesteps=remaining, callback=CallbackList(callbacks),
                        reset_num_timesteps=resume is None and not imitated, progress_bar=progress_bar)
        except Exception as exc:
            if isinstance(exc, NonFiniteTraining) or not finite_parameters(model):
                env.close()
                eval_env.close()
                raise non_finite_stop(run, cfg, model, exc, time.perf_counter() - t0) from None
            raise
    status = f"interrupted by {checkpoint.interrupted}" if checkpoint.interrupted else "completed"
    final = save_checkpoint(model, run / "final", "model", replay_buffer=False)
    result = RunResult(run, status, int(model.num_timesteps), final)
    env.close()
    eval_env.close()
    if evaluate_at_end and not checkpoint.interrupted and cfg.eval.final_episodes > 0:
        from suspension_env.evaluation import evaluate

        chosen = best_dir / "best_model.zip"
        chosen = chosen if chosen.is_file() else final
        result.evaluation = evaluate(
            cfg.env_id, [*cfg.eval.final_policies, str(chosen)], episodes=cfg.eval.final_episodes,
            seed=cfg.eval.final_seed, env_kwargs=dict(cfg.env), out_dir=run / "evaluation", progress=progress_bar,
        )
    result.seconds = time.perf_counter() - t0
    (run / "status.json").write_text(json.dumps(
        {"status": status, "timesteps": result.timesteps, "seconds": round(result.seconds, 1)}, indent=2))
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
    """Append one resume (the checkpoint it read, what it skipped, the changes it made) to ``resumes.json``."""
    path = run / "resumes.json"
    try:
        history = json.loads(path.read_text(encoding="utf-8")) if path.is_file() else []
    except ValueError:
        history = []
    history = history if isinstance(history, list) else []
    history.append(entry)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(history, indent=2), encoding="utf-8")
    os.replace(tmp, path)


def non_finite_stop(run: Path, cfg: TrainConfig, model: Any, exc: BaseException, seconds: float) -> TrainingStopped:
    """Record a training that went non-finite in ``status.json`` and say where its last good checkpoint is."""
    try:
        good: Path | None
        good, steps = latest_checkpoint(run)
    except ValueError:
        good, steps = None, 0
    detail = str(exc).splitlines()[0][:300]
    (run / "status.json").write_text(json.dumps(
        {"status": "stopped: the training went non-finite", "timesteps": steps, "at_timesteps": int(model.num_timesteps),
         "last_good_checkpoint": None if good is None else str(good), "error": detail,
         "seconds": round(seconds, 1)}, indent=2))
    kept = (f"the last good checkpoint is {str(good)!r} ({steps} timesteps; resume it with a corrected config)"
            if good is not None else "no checkpoint had been written yet")
    return TrainingStopped(f"the training went non-finite (NaN or inf) by {int(model.num_timesteps)} timesteps "
                           f"({type(exc).__name__}: {detail}); {kept}. Likely cause: {likely_causes(cfg)}")


class TrainingStopped(RuntimeError):
    """A training that could not go on (its parameters went non-finite); the message says what was kept."""
