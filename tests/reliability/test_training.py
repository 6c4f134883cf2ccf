"""Training runs under faults: resume keeps every log row and the run's identity, a damaged newest checkpoint
falls back to an intact one, wall-time checkpoints, a non-finite training stops with its last good checkpoint,
and a bad config is refused before a run folder exists (issue 14)."""

from __future__ import annotations

import contextlib
import csv
import hashlib
import io
import json
import shutil
import signal
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from tests.support import checkpoint_steps, start_training, wait_for

ROOT = Path(__file__).resolve().parents[2]
TINY_ENV = {"episode_duration": 0.5, "warmup": 0.1}
STEP = "time/total_timesteps"


def tiny(tmp_path: Path, name: str = "cfg", **extra) -> Path:
    cfg = {
        "env_id": "suspension_env/QuarterCar-v0", "env": TINY_ENV, "algorithm": "PPO",
        "hyperparameters": {"n_steps": 16, "batch_size": 32, "n_epochs": 1}, "net_arch": [8], "num_envs": 4,
        "timesteps": 200_000, "seed": 3, "checkpoint_frequency": 128,
        "eval": {"frequency": 128, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 2,
                 "final_seed": 900},
    }
    for k, v in extra.items():
        if isinstance(v, dict) and isinstance(cfg.get(k), dict):
            cfg[k] = {**cfg[k], **v}  # type: ignore[dict-item]
        else:
            cfg[k] = v
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


start, checkpoints = start_training, checkpoint_steps


def progress_steps(run: Path) -> list[int]:
    with open(run / "logs" / "progress.csv", newline="") as fh:
        return [int(float(r[STEP])) for r in csv.DictReader(fh)]


@pytest.fixture(scope="module")
def interrupted(tmp_path_factory) -> Path:
    """A run stopped by SIGTERM after at least four checkpoints and two periodic evaluations."""
    tmp = tmp_path_factory.mktemp("interrupted")
    run = tmp / "run"
    proc = start("--config", str(tiny(tmp)), "--run-dir", str(run))
    try:
        wait_for(lambda: len(checkpoints(run)) >= 4 and (run / "best" / "evaluations.npz").is_file()
                 and len(np.load(run / "best" / "evaluations.npz")["timesteps"]) >= 2)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 128 + signal.SIGTERM.value, err  # 143: the shell's code for a death by SIGTERM
    assert json.loads((run / "status.json").read_text())["status"] == "interrupted by SIGTERM"
    return run


def copy(run: Path, tmp_path: Path) -> Path:
    out = tmp_path / "run"
    shutil.copytree(run, out)
    return out


def in_process(*args: str) -> SimpleNamespace:
    """``train.py``'s ``main`` run in this process (its exit code and what it wrote to stderr): the same code
    path as the command, without the seconds a new Python takes to import torch and SB3."""
    from suspension_env.agents.cli import main

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = main([*args, "--no-progress"])
    return SimpleNamespace(returncode=code, stderr=err.getvalue())


def extend(run: Path, total: int) -> SimpleNamespace:
    return in_process("--resume", str(run), "--timesteps", str(total), "--no-evaluation")


def test_the_manifest_records_each_checkpoint_file_with_its_size_and_sha256(interrupted):
    manifest = json.loads((interrupted / "checkpoints" / "manifest.json").read_text())
    assert sorted(int(e["timesteps"]) for e in manifest.values()) == checkpoints(interrupted)
    for stem, entry in manifest.items():
        assert set(entry["files"]) >= {f"{stem}.zip", f"{stem}_vecnormalize.pkl", f"{stem}_normalization.npz"}
        for name, rec in entry["files"].items():
            data = (interrupted / "checkpoints" / name).read_bytes()
            assert rec == {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def test_resume_keeps_every_progress_row_and_evaluation_and_continues_them(interrupted, tmp_path):
    run = copy(interrupted, tmp_path)
    before = progress_steps(run)
    last = checkpoints(run)[-1]
    evals_before = np.load(run / "best" / "evaluations.npz")["timesteps"].tolist()
    total = last + 512
    res = extend(run, total)
    assert res.returncode == 0, res.stderr
    after = progress_steps(run)
    # the rows written before the interruption (all at or before its SIGTERM checkpoint) are still there, first
    assert after[:len(before)] == [s for s in before if s <= last]
    # then the resumed training's, in order (SB3 writes an evaluation's row and a rollout's row at the same step)
    assert len(after) > len(before) and after == sorted(after) and min(after[len(before):]) > last
    assert after[-1] >= total
    evals_after = np.load(run / "best" / "evaluations.npz")["timesteps"].tolist()
    assert evals_after[:len(evals_before)] == evals_before and len(evals_after) > len(evals_before)
    resumes = json.loads((run / "resumes.json").read_text())
    assert resumes[-1]["checkpoint"] == f"model_{last}.zip" and resumes[-1]["changes"] == {
        "timesteps": [200_000, total]}
    assert yaml.safe_load((run / "config.yaml").read_text())["timesteps"] == total


def test_a_resume_that_would_change_the_seed_is_refused_and_changes_nothing(interrupted, tmp_path):
    run = copy(interrupted, tmp_path)
    config = (run / "config.yaml").read_bytes()
    res = in_process("--resume", str(run), "--seed", "5")
    assert res.returncode == 2 and "--seed" in res.stderr and "Traceback" not in res.stderr
    res = in_process("--resume", str(run), "--timesteps", str(checkpoints(run)[-1] - 64))
    assert res.returncode == 2 and "--timesteps" in res.stderr
    assert (run / "config.yaml").read_bytes() == config
    assert not (run / "resumes.json").exists()
    assert len((run / "command.txt").read_text().splitlines()) == 1


@pytest.mark.parametrize("damage", ["truncate the zip", "truncate the vecnormalize", "delete the vecnormalize"])
def test_a_damaged_newest_checkpoint_falls_back_to_the_previous_intact_one(interrupted, tmp_path, damage):
    run = copy(interrupted, tmp_path)
    steps = checkpoints(run)
    newest, previous = steps[-1], steps[-2]
    zip_path = run / "checkpoints" / f"model_{newest}.zip"
    vn = run / "checkpoints" / f"model_{newest}_vecnormalize.pkl"
    if damage == "truncate the zip":
        zip_path.write_bytes(zip_path.read_bytes()[:100])
    elif damage == "truncate the vecnormalize":
        vn.write_bytes(vn.read_bytes()[:20])
    else:
        vn.unlink()
    res = extend(run, newest + 256)
    assert res.returncode == 0, res.stderr
    assert f"skipped checkpoint model_{newest}" in res.stderr and f"resuming from model_{previous}.zip" in res.stderr
    assert json.loads((run / "resumes.json").read_text())[-1]["timesteps"] == previous
    # the rows logged past the checkpoint read describe discarded training: dropped, then logged again once
    # (a step logged twice over would make the steps go backwards)
    after = progress_steps(run)
    assert after == sorted(after) and after[-1] >= newest + 256


def test_a_run_folder_without_manifest_resumes_with_the_pickle_warning(interrupted, tmp_path):
    run = copy(interrupted, tmp_path)
    (run / "checkpoints" / "manifest.json").unlink()
    res = extend(run, checkpoints(run)[-1] + 128)
    assert res.returncode == 0, res.stderr
    assert "no checkpoint manifest" in res.stderr and "pickled code" in res.stderr


def test_no_intact_checkpoint_is_an_error_naming_each_problem(interrupted, tmp_path):
    run = copy(interrupted, tmp_path)
    for p in (run / "checkpoints").glob("model_*.zip"):
        p.write_bytes(b"")
    res = extend(run, 10**6)
    assert res.returncode == 2 and "no intact checkpoint" in res.stderr and "Traceback" not in res.stderr
    assert all(f"model_{s}.zip has 0 bytes" in res.stderr for s in checkpoints(run))


def test_wall_time_checkpoints_save_a_run_whose_step_checkpoints_never_come(tmp_path):
    run = tmp_path / "run"
    cfg = tiny(tmp_path, checkpoint_frequency=10**7, checkpoint_minutes=0.02)  # every 1.2 s of wall time
    proc = start("--config", str(cfg), "--run-dir", str(run))
    try:
        wait_for(lambda: len(checkpoints(run)) >= 2)
        proc.kill()  # SIGKILL: no checkpoint on the way out
        proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    res = extend(run, checkpoints(run)[-1] + 128)
    assert res.returncode == 0, res.stderr


def test_a_training_that_goes_non_finite_stops_with_its_last_good_checkpoint(tmp_path):
    run = tmp_path / "run"
    res = in_process("--config", str(tiny(tmp_path, log_std_init=50.0, checkpoint_frequency=64, timesteps=4000)),
                   "--run-dir", str(run))
    assert res.returncode == 1, res.stderr
    assert "non-finite" in res.stderr and "log_std_init: 50" in res.stderr and "Traceback" not in res.stderr
    status = json.loads((run / "status.json").read_text())
    assert status["status"].startswith("stopped") and status["last_good_checkpoint"]
    import torch
    from stable_baselines3 import PPO

    model = PPO.load(status["last_good_checkpoint"], device="cpu")
    assert model.num_timesteps == status["timesteps"] > 0
    assert all(torch.isfinite(p).all() for p in model.policy.parameters())
    assert not (run / "final").exists()


BAD_CONFIGS = [
    ({"eval": {"final_policies": ["nope"]}}, "eval.final_policies"),
    ({"env_id": "suspension_env/NoSuchCar-v0"}, "env_id"),
    ({"policy": "CnnPolicy"}, "policy"),
    ({"hyperparameters": {"n_steps": -5}}, "hyperparameters.n_steps"),
    ({"hyperparameters": {"batch_size": 0}}, "hyperparameters.batch_size"),
    ({"hyperparameters": {"gamma": 1.5}}, "hyperparameters.gamma"),
    ({"env": {"episode_duration": -1.0}}, "episode_duration"),
    ({"env": {"no_such_key": 1}}, "no_such_key"),
    ({"algorithm": "SAC", "hyperparameters": {"buffer_size": 10**10}}, "buffer_size"),
    ({"checkpoint_minutes": 0}, "checkpoint_minutes"),
]


def train_main(capsys, *args: str) -> tuple[int, str]:
    """``train.py``'s own ``main`` in this process (what the command runs, without starting Python again)."""
    from suspension_env.agents.cli import main

    code = main([*args, "--no-progress"])
    return code, capsys.readouterr().err


@pytest.mark.parametrize("change, needle", BAD_CONFIGS, ids=[n for _, n in BAD_CONFIGS])
def test_a_bad_config_is_refused_by_name_before_a_run_folder_exists(tmp_path, capsys, change, needle):
    run = tmp_path / "run"
    code, err = train_main(capsys, "--config", str(tiny(tmp_path, **change)), "--run-dir", str(run))
    assert code == 2, err
    assert needle in err and err.startswith("train.py: error:")
    assert not run.exists()


@pytest.mark.parametrize("text", ["env_id: [unclosed\n", "env: !!python/object/apply:os.system ['true']\n"],
                         ids=["malformed", "yaml tag"])
def test_malformed_yaml_is_refused_naming_the_file(tmp_path, capsys, text):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    run = tmp_path / "run"
    code, err = train_main(capsys, "--config", str(path), "--run-dir", str(run))
    assert code == 2 and str(path) in err and err.startswith("train.py: error:")
    assert not run.exists()
