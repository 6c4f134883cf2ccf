"""Ship a trained run's best model as a pretrained policy (``suspension-env evaluate --policy pretrained:<name>``).

``python -m suspension_env.agents.pretrained runs/pretrain/<name> <name>`` copies the run's best model and its
observation statistics into ``suspension_env/pretrained/`` with a small YAML card (training config,
env, timesteps, the command that retrains it).
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import yaml

from suspension_env.config_files import safe_load
from suspension_env.controllers.residual import base_path, load_base
from suspension_env.evaluation.frames import frames_path, load_frame_stack
from suspension_env.evaluation.policies import PRETRAINED_DIR, normalization_path


def best_timesteps(run: Path) -> int | None:
    """Timesteps at which the periodic evaluation found the shipped best model (None without its log)."""
    log = run / "best" / "evaluations.npz"
    if not log.is_file():
        return None
    import numpy as np

    with np.load(log) as d:
        return int(d["timesteps"][int(np.argmax(d["results"].mean(axis=1)))])


def package(run_dir: str | Path, name: str, config_name: str | None = None) -> Path:
    run = Path(run_dir)
    model = run / "best" / "best_model.zip"
    if not model.is_file():
        raise ValueError(f"{str(run)!r} has no best/best_model.zip (train it first)")
    cfg = safe_load((run / "config.yaml").read_text(encoding="utf-8"))  # duplicate keys refused, by name
    if not isinstance(cfg, dict):
        raise ValueError(f"{str(run / 'config.yaml')!r} is not a run's config (a mapping)")
    status_file = run / "status.json"
    if status_file.is_file():
        status = json.loads(status_file.read_text())
    else:  # a run stopped from outside (killed): its newest checkpoint says how far it got
        from .run_folder import RunFolder

        status = {"status": "stopped", "timesteps": RunFolder(run).latest_checkpoint()[1], "seconds": None}
    PRETRAINED_DIR.mkdir(parents=True, exist_ok=True)
    dest = PRETRAINED_DIR / f"{name}.zip"
    shutil.copyfile(model, dest)
    stats = normalization_path(model)
    if stats.is_file():
        shutil.copyfile(stats, normalization_path(dest))
    for sidecar in (base_path, frames_path):  # a residual policy's base, a frame-stacking policy's stack
        if sidecar(model).is_file():
            shutil.copyfile(sidecar(model), sidecar(dest))
    curve = run / "best" / "evaluations.npz"  # the periodic evaluation: the learning curve
    if curve.is_file():
        shutil.copyfile(curve, PRETRAINED_DIR / f"{name}_evaluations.npz")
    config_name = config_name or name
    card = {
        "name": name,
        "env_id": cfg["env_id"],
        "env": cfg["env"],
        "train_env": cfg.get("train_env") or None,  # merged over env for the training envs only (cheap resets, say)
        "algorithm": cfg["algorithm"],
        "policy_base": cfg.get("policy_base"),
        "policy_base_kwargs": (load_base(model) or (None, None))[1] or None,  # its design; none: the textbook one
        "imitation": (cfg.get("imitation") or {}).get("teacher"),  # the controller a DAgger policy imitates
        # and its design: "tuned" (the task's shipped reference of that commit), a mapping, or none (textbook)
        "imitation_teacher_kwargs": (cfg.get("imitation") or {}).get("teacher_kwargs"),
        "frame_stack": load_frame_stack(model),  # the observations the policy sees at once
        "timesteps": status["timesteps"],
        "status": status.get("status", "completed"),
        "best_model_timesteps": best_timesteps(run),
        "training_seconds": status.get("seconds"),
        # how the training envs were seeded: children of SeedSequence(seed) (suspension_env.agents.seeding); cards written
        # before it say "offset" (env i seeded seed + i, shared by runs of neighbouring seeds)
        "seeding": "independent",
        "retrain": f"python train.py --config configs/train/{config_name}.yaml --seed {cfg['seed']} "
                   f"--run-dir runs/pretrain/{name} && "
                   f"python -m suspension_env.agents.pretrained runs/pretrain/{name} {name}"
                   + (f" {config_name}" if config_name != name else ""),
    }
    (PRETRAINED_DIR / f"{name}.yaml").write_text(yaml.safe_dump(card, sort_keys=False))
    return dest


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        print("usage: python -m suspension_env.agents.pretrained RUN_DIR NAME [TRAIN_CONFIG_NAME]", file=sys.stderr)
        raise SystemExit(2)
    print(package(*sys.argv[1:]))
