"""The run folder under faults (issue 28): owned by one process at a time; a damaged manifest, checkpoint or
run file is skipped or named before anything is written; a folder that cannot be written (read-only, a full
disk, a file, a missing parent) is one message naming the path, with status.json and a resumable run where a
checkpoint exists; a diverged policy is stopped with its cause; checkpoints at most once per rollout; the
timesteps PPO will really train said up front."""

from __future__ import annotations

import contextlib
import errno
import hashlib
import io
import json
import math
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from tests.support import wait_for

ROOT = Path(__file__).resolve().parents[2]
TINY_ENV = {"episode_duration": 0.5, "warmup": 0.1}
N_STEPS, NUM_ENVS = 16, 4
ROLLOUT = N_STEPS * NUM_ENVS  # PPO's timesteps per rollout in these configs


def tiny(tmp_path: Path, name: str = "cfg", **extra) -> Path:
    cfg = {
        "env_id": "suspension_env/QuarterCar-v0", "env": TINY_ENV, "algorithm": "PPO",
        "hyperparameters": {"n_steps": N_STEPS, "batch_size": 32, "n_epochs": 1}, "net_arch": [8],
        "num_envs": NUM_ENVS, "timesteps": 512, "seed": 3, "checkpoint_frequency": 128,
        "eval": {"frequency": 128, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 0,
                 "final_seed": 900},
    }
    for k, v in extra.items():
        cfg[k] = {**cfg[k], **v} if isinstance(v, dict) and isinstance(cfg.get(k), dict) else v
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def in_process(*args: str) -> SimpleNamespace:
    """``train.py``'s ``main`` in this process: its exit code and what it wrote to stderr."""
    from suspension_env.agents.cli import main

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = main([*args, "--no-progress"])
    return SimpleNamespace(returncode=code, stderr=err.getvalue())


def checkpoints(run: Path) -> list[int]:
    return sorted(int(p.stem.split("_")[1]) for p in (run / "checkpoints").glob("model_*.zip")
                  if p.stem.split("_")[1].isdigit())


def status(run: Path) -> dict:
    return json.loads((run / "status.json").read_text())


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """A completed run of 512 timesteps with a checkpoint every 128 (four), a best model and evaluations."""
    tmp = tmp_path_factory.mktemp("finished")
    run = tmp / "run"
    res = in_process("--config", str(tiny(tmp)), "--run-dir", str(run))
    assert res.returncode == 0, res.stderr
    assert len(checkpoints(run)) >= 3 and (run / "best" / "best_model.zip").is_file()
    return run


def copy(run: Path, tmp_path: Path) -> Path:
    out = tmp_path / "run"
    shutil.copytree(run, out)
    return out


def extend(run: Path, by: int = ROLLOUT) -> SimpleNamespace:
    return in_process("--resume", str(run), "--timesteps", str(checkpoints(run)[-1] + by), "--no-evaluation")


# --- 4: one process owns a run folder ------------------------------------------------------------------------

def test_a_second_training_or_resume_on_a_folder_in_use_is_refused_naming_the_holder(tmp_path):
    run = tmp_path / "run"
    long = tiny(tmp_path, "long", timesteps=200_000, checkpoint_frequency=10**7, checkpoint_minutes=60.0)
    proc = subprocess.Popen([sys.executable, str(ROOT / "train.py"), "--config", str(long), "--run-dir", str(run),
                             "--no-progress"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(lambda: (run / "best" / "evaluations.npz").is_file() or proc.poll() is not None)  # training
        assert proc.poll() is None
        before = (run / "command.txt").read_text()
        other = in_process("--config", str(tiny(tmp_path, "short", timesteps=256)), "--run-dir", str(run))
        again = in_process("--resume", str(run))
        assert proc.poll() is None  # the holder trains on
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    for res in (other, again):
        assert res.returncode == 2, res.stderr
        assert str(run) in res.stderr and f"pid {proc.pid}" in res.stderr and "Traceback" not in res.stderr
    assert (run / "command.txt").read_text() == before  # neither wrote anything
    assert proc.returncode == 128 + signal.SIGTERM.value, err


def test_temporary_files_are_the_processs_own(finished, tmp_path):
    """Another process's temporary file at the fixed name a writer could pick (here a folder squatting there)
    is not this process's to write: a resume (manifest, progress log, resumes) writes its own."""
    run = copy(finished, tmp_path)
    for name in ("checkpoints/manifest.json.tmp", "logs/progress.csv.tmp", "resumes.json.tmp"):
        (run / name).mkdir()
    res = extend(run)
    assert res.returncode == 0, res.stderr
    assert json.loads((run / "resumes.json").read_text())[-1]["checkpoint"] == f"model_{checkpoints(finished)[-1]}.zip"


# --- 5: no readable manifest --------------------------------------------------------------------------------

@pytest.mark.parametrize("text", [b"\xff\xfe garbage \x00", b"[1, 2]", b"{}"], ids=["garbage", "list", "empty"])
def test_without_a_readable_manifest_a_truncated_newest_checkpoint_falls_back_and_older_ones_are_kept(
        finished, tmp_path, text):
    run = copy(finished, tmp_path)
    steps = checkpoints(run)
    newest, older = steps[-1], steps[:-1]
    manifest = run / "checkpoints" / "manifest.json"
    manifest.write_bytes(text)
    zip_path = run / "checkpoints" / f"model_{newest}.zip"
    zip_path.write_bytes(zip_path.read_bytes()[:300])
    res = in_process("--resume", str(run), "--timesteps", str(newest + ROLLOUT), "--no-evaluation")
    assert res.returncode == 0, res.stderr
    assert f"model_{newest}.zip" in res.stderr and f"resuming from model_{older[-1]}.zip" in res.stderr
    assert "manifest.json" in res.stderr
    kept = json.loads(manifest.read_text())
    assert {f"model_{s}" for s in older} <= set(kept)  # the older checkpoints are still recorded
    for s in older:  # with their files as they are on disk
        for name, rec in kept[f"model_{s}"]["files"].items():
            data = (run / "checkpoints" / name).read_bytes()
            assert rec["sha256"] == hashlib.sha256(data).hexdigest()
    assert (run / "checkpoints" / "manifest.json.damaged").read_bytes() == text


# --- 6: damaged run files are named before anything is written -----------------------------------------------

def _garbage_npz(path: Path) -> None:
    path.write_bytes(b"PK\x03\x04 not really a zip")


def _truncate(path: Path) -> None:
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


DAMAGE = {
    "logs/progress.csv": lambda p: p.write_bytes(p.read_bytes()[:40] + b"\xff\xfe\xfa" + p.read_bytes()[40:]),
    "best/evaluations.npz": _garbage_npz,
    "best/best_model.zip": _truncate,
    "resumes.json": lambda p: p.write_bytes(b"{not json"),
}


@pytest.mark.parametrize("name", list(DAMAGE))
def test_a_damaged_run_file_is_named_before_the_resume_writes_anything(finished, tmp_path, name):
    run = copy(finished, tmp_path)
    DAMAGE[name](run / name)
    damaged = (run / name).read_bytes()
    command = (run / "command.txt").read_text()
    res = extend(run)
    assert res.returncode == 2, res.stderr
    assert str(run / name) in res.stderr and res.stderr.startswith("train.py: error:")
    assert "Traceback" not in res.stderr and len(res.stderr.splitlines()) == 1
    assert "move it aside" in res.stderr or "aside" in res.stderr  # what to do
    assert (run / name).read_bytes() == damaged and (run / "command.txt").read_text() == command
    assert status(run)["status"] == "completed"  # the run's own, untouched


# --- 7: folders that cannot be written -----------------------------------------------------------------------

@contextlib.contextmanager
def read_only(path: Path):
    """``path`` (a folder) made read-only: chmod, or for root (whom permissions do not stop) the immutable
    attribute; skipped when neither is possible here."""
    if os.geteuid() != 0:
        path.chmod(0o555)
        try:
            yield
        finally:
            path.chmod(0o755)
        return
    if shutil.which("chattr") is None or subprocess.run(["chattr", "+i", str(path)], capture_output=True).returncode:
        pytest.skip("running as root without chattr +i: a folder cannot be made read-only")
    try:
        yield
    finally:
        subprocess.run(["chattr", "-i", str(path)], check=True)


def test_a_read_only_run_folder_is_refused_naming_it(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    with read_only(run):
        res = in_process("--config", str(tiny(tmp_path)), "--run-dir", str(run))
    assert res.returncode == 2, res.stderr
    assert str(run) in res.stderr and "Traceback" not in res.stderr and "writ" in res.stderr
    assert list(run.iterdir()) == []


@pytest.mark.parametrize("folder", ["checkpoints", "best"])
def test_a_folder_made_read_only_mid_run_stops_it_naming_the_path_and_it_resumes(tmp_path, monkeypatch, folder):
    from suspension_env.agents import callbacks

    run = tmp_path / "run"
    save = callbacks.CheckpointCallback._save
    stack = contextlib.ExitStack()

    def save_then_lock(self):  # after the second checkpoint the folder becomes read-only
        save(self)
        if len(checkpoints(run)) == 2 and not stack._exit_callbacks:
            stack.enter_context(read_only(run / folder))

    monkeypatch.setattr(callbacks.CheckpointCallback, "_save", save_then_lock)
    with stack:
        res = in_process("--config", str(tiny(tmp_path, timesteps=4096)), "--run-dir", str(run))
    assert res.returncode == 1, res.stderr
    assert str(run / folder) in res.stderr and "Traceback" not in res.stderr and "writable" in res.stderr
    st = status(run)
    assert st["status"].startswith("stopped") and st["last_good_checkpoint"]
    monkeypatch.undo()
    assert extend(run).returncode == 0


def test_a_full_disk_stops_the_run_naming_the_path_and_it_resumes(tmp_path, monkeypatch):
    from stable_baselines3.common.base_class import BaseAlgorithm

    run = tmp_path / "run"
    save = BaseAlgorithm.save
    calls = []

    def full_after_three(self, path, *args, **kwargs):  # the disk fills up after three model files
        calls.append(path)
        if len(calls) > 3:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        return save(self, path, *args, **kwargs)

    monkeypatch.setattr(BaseAlgorithm, "save", full_after_three)
    res = in_process("--config", str(tiny(tmp_path, timesteps=4096)), "--run-dir", str(run))
    assert res.returncode == 1, res.stderr
    assert os.strerror(errno.ENOSPC) in res.stderr and "free disk space" in res.stderr
    assert str(run) in res.stderr and "Traceback" not in res.stderr
    assert not [p for p in run.rglob("*") if ".tmp" in p.name]  # nothing half-written left behind
    st = status(run)
    assert st["status"].startswith("stopped") and st["last_good_checkpoint"]
    monkeypatch.undo()
    assert extend(run).returncode == 0


def test_a_run_dir_that_is_a_file_is_refused_naming_it(tmp_path):
    path = tmp_path / "afile"
    path.write_text("mine")
    res = in_process("--config", str(tiny(tmp_path)), "--run-dir", str(path))
    assert res.returncode == 2 and str(path) in res.stderr and "Traceback" not in res.stderr
    assert path.read_text() == "mine"


def test_a_run_dir_under_a_missing_parent_is_refused_naming_the_parent(tmp_path):
    run = tmp_path / "a" / "b" / "c"
    res = in_process("--config", str(tiny(tmp_path)), "--run-dir", str(run))
    assert res.returncode == 2, res.stderr
    assert str(tmp_path / "a" / "b") in res.stderr and "does not exist" in res.stderr
    assert not (tmp_path / "a").exists()


def test_an_imitation_teacher_that_cannot_label_the_env_is_refused_before_anything_is_written(tmp_path):
    run = tmp_path / "run"
    cfg = tiny(tmp_path, env={"config": "quarter_class_c"}, timesteps=2048,  # the env observes no road preview
               imitation={"teacher": "lqr_preview", "iterations": 1, "samples": 1024})
    res = in_process("--config", str(cfg), "--run-dir", str(run))
    assert res.returncode == 2, res.stderr
    assert "imitation.teacher" in res.stderr and "Traceback" not in res.stderr
    assert not run.exists()


# --- 8: a collapse is stopped with its cause -----------------------------------------------------------------

def test_a_policy_collapsing_under_a_huge_learning_rate_stops_with_its_cause_and_last_good_checkpoint(tmp_path):
    run = tmp_path / "run"
    cfg = tiny(tmp_path, hyperparameters={"learning_rate": 10000}, normalize={"observation": False, "reward": False},
               checkpoint_frequency=64, timesteps=4096)
    res = in_process("--config", str(cfg), "--run-dir", str(run))
    assert res.returncode == 1, res.stderr
    assert "learning_rate: 10000" in res.stderr and "Traceback" not in res.stderr
    assert "tensor(" not in res.stderr and len(res.stderr.splitlines()) <= 3  # no tensor dump
    st = status(run)
    assert st["status"].startswith("stopped") and st["last_good_checkpoint"]
    import torch
    from stable_baselines3 import PPO

    model = PPO.load(st["last_good_checkpoint"], device="cpu")
    assert all(torch.isfinite(p).all() for p in model.policy.parameters())
    std = torch.exp(model.policy.log_std)
    assert bool(torch.isfinite(std).all() and (std > 0).all())  # a usable Gaussian policy


# --- 9: checkpoints and the total -----------------------------------------------------------------------------

def test_tiny_checkpoint_intervals_checkpoint_at_most_once_per_rollout(tmp_path):
    run = tmp_path / "run"
    total = 512
    res = in_process("--config", str(tiny(tmp_path, checkpoint_minutes=1e-9, checkpoint_frequency=1, timesteps=total)),
                     "--run-dir", str(run))
    assert res.returncode == 0, res.stderr
    assert 1 <= len(checkpoints(run)) <= total // ROLLOUT


def test_the_timesteps_ppo_will_really_train_are_said_up_front(tmp_path):
    run = tmp_path / "run"
    asked = 100
    really = math.ceil(asked / ROLLOUT) * ROLLOUT  # whole rollouts of n_steps x num_envs
    res = in_process("--config", str(tiny(tmp_path)), "--run-dir", str(run), "--timesteps", str(asked))
    assert res.returncode == 0, res.stderr
    note = [line for line in res.stderr.splitlines() if "note:" in line]
    assert note and str(really) in note[0] and str(asked) in note[0] and "n_steps" in note[0]
    assert status(run)["timesteps"] == really
