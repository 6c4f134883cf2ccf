"""A training run: its folder, the SB3 learning loop with checkpoints and evaluation, resume.

Run folder::

    config.yaml          the resolved config (what ``--resume`` and reproductions read)
    command.txt          the command line
    versions.json        Python and package versions, git commit
    checkpoints/         model_<steps>.zip (+ _vecnormalize.pkl, _normalization.npz, _replay_buffer.pkl)
    best/                best_model.zip by periodic evaluation (+ its normalization), evaluations.npz
    final/               model.zip at the end (+ normalization)
    logs/                progress.csv and TensorBoard events (SB3's logger)
    evaluation/          the table against the baselines (evaluation tool): CSV, JSON, plots
    status.json          completed or interrupted, timesteps
"""

from __future__ import annotations

import json
import platform
import re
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

from .callbacks import CheckpointCallback, CriticWarmup, SaveBestNormalization, SeededEvalCallback, save_checkpoint
from .config import OFF_POLICY, TrainConfig, train_config
from .factory import algorithm_class, make_env, make_model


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
    for pkg in ("suspension-env", "numpy", "scipy", "gymnasium", "stable-baselines3", "torch"):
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
    """The most advanced complete checkpoint of a run (its model file is written last)."""
    best: tuple[Path, int] | None = None
    for p in (run_dir / "checkpoints").glob("model_*.zip"):
        m = re.fullmatch(r"model_(\d+)\.zip", p.name)
        if m and (best is None or int(m.group(1)) > best[1]):
            best = (p, int(m.group(1)))
    if best is None:
        raise ValueError(f"--resume: no checkpoint in {str(run_dir / 'checkpoints')!r}")
    return best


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
    **overrides: Any,
) -> RunResult:
    """Train (or resume) a policy; see the module docstring for what the run folder holds.

    ``overrides`` (``timesteps``, ``seed``) replace config keys; with ``resume`` the run's own
    ``config.yaml`` is used and training continues from its last checkpoint to the configured total.
    """
    import torch

    t0 = time.perf_counter()
    if resume is not None:
        run = Path(resume)
        if not (run / "config.yaml").is_file():
            raise ValueError(f"--resume: {str(run)!r} is not a run folder (no config.yaml)")
        cfg = train_config(run / "config.yaml", **overrides)
    else:
        cfg = train_config(config, **overrides)
        run = Path(run_dir) if run_dir is not None else default_run_dir(cfg)
        if (run / "checkpoints").exists() and any((run / "checkpoints").iterdir()):
            raise ValueError(f"--run-dir: {str(run)!r} already holds a run; use --resume to continue it")
    run.mkdir(parents=True, exist_ok=True)
    (run / "config.yaml").write_text(yaml.safe_dump(cfg.to_dict(), sort_keys=False))
    cmd = command if command is not None else sys.argv
    with open(run / "command.txt", "a", encoding="utf-8") as fh:
        fh.write(shlex.join(cmd) + "\n")
    (run / "versions.json").write_text(json.dumps(versions(), indent=2))
    torch.set_num_threads(cfg.torch_threads)
    off_policy = cfg.algorithm in OFF_POLICY
    ckpt_dir, best_dir = run / "checkpoints", run / "best"
    if resume is not None:
        ckpt, _ = latest_checkpoint(run)
        stem = ckpt.with_suffix("")
        vn = Path(f"{stem}_vecnormalize.pkl")
        env = make_env(cfg, cfg.num_envs, cfg.seed, training=True, normalize_from=vn if vn.is_file() else None)
        model = algorithm_class(cfg.algorithm).load(str(ckpt), env=env, device="cpu",
                                                   tensorboard_log=str(run / "logs"))
        rb = Path(f"{stem}_replay_buffer.pkl")
        if off_policy and rb.is_file():
            model.load_replay_buffer(str(rb))  # type: ignore[attr-defined]
    else:
        env = make_env(cfg, cfg.num_envs, cfg.seed, training=True)
        model = make_model(cfg, env, tensorboard_log=str(run / "logs"))
    from stable_baselines3.common.callbacks import CallbackList
    from stable_baselines3.common.logger import configure

    model.set_logger(configure(str(run / "logs"), ["csv", "tensorboard"]))
    # the adapter reports episodes itself (Monitor-style "episode" infos), evaluation rewards are raw
    warnings.filterwarnings("ignore", message="Evaluation environment is not wrapped with a ``Monitor``")
    eval_env = make_env(cfg, min(cfg.eval.episodes, 16), cfg.eval.seed, training=False)
    checkpoint = CheckpointCallback(ckpt_dir, cfg.checkpoint_frequency, replay_buffer=off_policy)
    best_dir.mkdir(parents=True, exist_ok=True)
    evaluation_cb = SeededEvalCallback(
        eval_env, seed=cfg.eval.seed, n_eval_episodes=cfg.eval.episodes,
        eval_freq=max(1, cfg.eval.frequency // cfg.num_envs),
        best_model_save_path=str(best_dir), log_path=str(best_dir), deterministic=True, verbose=0,
        callback_on_new_best=SaveBestNormalization(best_dir),
    )
    remaining = max(0, cfg.timesteps - model.num_timesteps)
    if remaining:
        callbacks = [checkpoint, evaluation_cb] + ([CriticWarmup(cfg.critic_warmup)] if cfg.critic_warmup else [])
        model.learn(total_timesteps=remaining, callback=CallbackList(callbacks),
                    reset_num_timesteps=resume is None, progress_bar=progress_bar)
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
