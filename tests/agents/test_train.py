"""Training runs through train.py: a run folder, a loadable model, resume, interruption, config errors."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
TINY_ENV = {"episode_duration": 0.5, "warmup": 0.1}


def tiny_config(tmp_path: Path, algorithm: str = "PPO", timesteps: int = 256, **extra) -> Path:
    hyper = {"n_steps": 16, "batch_size": 32, "n_epochs": 1} if algorithm == "PPO" else \
        {"buffer_size": 2000, "batch_size": 32, "learning_starts": 32}
    cfg = {
        "env_id": "suspension_env/QuarterCar-v0", "env": TINY_ENV, "algorithm": algorithm, "hyperparameters": hyper,
        "net_arch": [16, 16], "num_envs": 4, "timesteps": timesteps, "seed": 3,
        "eval": {"frequency": 128, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 2,
                 "final_seed": 900},
        "checkpoint_frequency": 64, **extra,
    }
    path = tmp_path / f"{algorithm.lower()}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def run_train(*args: str, timeout: float = 900) -> subprocess.CompletedProcess:  # against a hang only
    return subprocess.run([sys.executable, str(ROOT / "train.py"), *args, "--no-progress"], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout)


#: the periodic evaluations of the shared PPO run: every 192 steps, so that its end at 320 (its newest checkpoint)
#: falls between two of them
SHARED_EVAL = {"frequency": 192, "episodes": 1, "seed": 50, "final_policies": ["passive"], "final_episodes": 2,
               "final_seed": 900}


@pytest.fixture(scope="module")
def ppo_run(tmp_path_factory) -> Path:
    """One PPO run through train.py, 320 steps with its final evaluation, shared by the run-folder test and the
    resume tests (each resumes a copy of it)."""
    tmp = tmp_path_factory.mktemp("ppo")
    run = tmp / "run"
    res = run_train("--config", str(tiny_config(tmp, timesteps=320, eval=SHARED_EVAL)), "--run-dir", str(run))
    assert res.returncode == 0, res.stderr
    return run


def check_run_folder(run: Path, algorithm: str) -> None:
    for name in ("config.yaml", "command.txt", "versions.json", "status.json", "final/model.zip",
                 "final/model_normalization.npz", "logs/progress.csv", "evaluation/evaluation.csv"):
        assert (run / name).is_file(), name
    assert json.loads((run / "status.json").read_text())["status"] == "completed"
    assert json.loads((run / "versions.json").read_text())["stable-baselines3"]
    assert any((run / "logs").glob("events.out.tfevents*"))
    assert (run / "best" / "best_model.zip").is_file()
    if algorithm == "SAC":
        assert any((run / "checkpoints").glob("model_*_replay_buffer.pkl"))
    # the trained model is loadable and evaluated by the evaluation tool with its normalization
    from suspension_env.evaluation import evaluate

    ev = evaluate("suspension_env/QuarterCar-v0", ["passive", str(run / "final" / "model.zip")], episodes=2, seed=7,
                  env_kwargs=TINY_ENV, progress=False)
    assert len(ev.rows) == 2


def test_short_ppo_run_leaves_a_complete_run_folder(ppo_run):
    check_run_folder(ppo_run, "PPO")


def test_short_sac_run_leaves_a_complete_run_folder(tmp_path):
    """128 steps: past learning_starts (32), a checkpoint with its replay buffer (every 64) and an evaluation
    (at 128, which writes the best model)."""
    run = tmp_path / "run"
    res = run_train("--config", str(tiny_config(tmp_path, "SAC", timesteps=128)), "--run-dir", str(run))
    assert res.returncode == 0, res.stderr
    check_run_folder(run, "SAC")


def resume_to(run: Path, timesteps: int) -> None:
    """Raise the run's total to ``timesteps`` in its config.yaml and ``--resume`` it (which must succeed)."""
    data = yaml.safe_load((run / "config.yaml").read_text())
    data["timesteps"] = timesteps
    (run / "config.yaml").write_text(yaml.safe_dump(data))
    res = run_train("--resume", str(run), "--no-evaluation")
    assert res.returncode == 0, res.stderr


@pytest.fixture(scope="module")
def resumed(ppo_run, tmp_path_factory) -> tuple[Path, int]:
    """A copy of the shared PPO run (320 steps) resumed to 768, and the lines its progress log had before."""
    import shutil

    run = tmp_path_factory.mktemp("resumed") / "run"
    shutil.copytree(ppo_run, run)
    lines = len((run / "logs" / "progress.csv").read_text().splitlines())
    resume_to(run, 768)
    return run, lines


def test_resume_continues_the_step_count(resumed):
    run, lines_before = resumed
    # the total raised and resumed: training continues from the last checkpoint to the new total
    status = json.loads((run / "status.json").read_text())
    assert status["timesteps"] >= 768
    from stable_baselines3 import PPO

    assert PPO.load(run / "final" / "model.zip").num_timesteps == status["timesteps"]
    progress = (run / "logs" / "progress.csv").read_text().splitlines()
    assert len(progress) > lines_before  # the log continues in the same file
    assert len((run / "command.txt").read_text().splitlines()) == 2


def test_a_resume_keeps_the_periodic_evaluations_on_their_timestep_grid(resumed):
    """Evaluations every 192 steps; the run stopped at 320 (its newest checkpoint, between two evaluations) and is
    resumed to 768: the evaluations fall at 192, 384, 576 and 768 (multiples of the frequency), not at 512 and 704
    (the frequency counted from the resume)."""
    run, _ = resumed
    assert json.loads((run / "resumes.json").read_text())[-1]["timesteps"] == 320
    import numpy as np

    with np.load(run / "best" / "evaluations.npz") as d:
        assert d["timesteps"].tolist() == [192, 384, 576, 768]


def test_a_run_resumed_at_its_last_step_owes_the_evaluation_of_that_step(ppo_run, tmp_path):
    """A stop between the last checkpoint and the evaluation of the same step (the shared run: 320 steps, its last
    checkpoint at 320, evaluations at 192): here the evaluation grid is changed to every 160 steps, so the one at
    320 is owed. ``--resume`` with no step left to train evaluates once at 320 (trains nothing)."""
    import shutil

    import numpy as np

    run = tmp_path / "run"
    shutil.copytree(ppo_run, run)
    data = yaml.safe_load((run / "config.yaml").read_text())
    data["eval"]["frequency"] = 160
    (run / "config.yaml").write_text(yaml.safe_dump(data))
    res = run_train("--resume", str(run), "--no-evaluation")
    assert res.returncode == 0, res.stderr
    with np.load(run / "best" / "evaluations.npz") as d:
        assert d["timesteps"].tolist() == [192, 320]
    assert json.loads((run / "status.json").read_text())["timesteps"] == 320


def test_sigint_saves_a_usable_checkpoint(tmp_path):
    run = tmp_path / "run"
    cfg = tiny_config(tmp_path, timesteps=200_000)
    proc = subprocess.Popen([sys.executable, str(ROOT / "train.py"), "--config", str(cfg), "--run-dir", str(run),
                             "--no-progress"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 900  # against a hang only: at load 9 the first checkpoint took over 120 s
        while time.time() < deadline and not list((run / "checkpoints").glob("model_*.zip")) and proc.poll() is None:
            time.sleep(0.2)
        if not list((run / "checkpoints").glob("model_*.zip")):
            proc.kill()
            raise AssertionError(f"no checkpoint appeared:\n{proc.communicate()[1][-3000:]}")
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 128 + signal.SIGINT.value, err  # 130: the shell's code for a death by SIGINT
    status = json.loads((run / "status.json").read_text())
    assert status["status"] == "interrupted by SIGINT"
    from stable_baselines3 import PPO
    from suspension_env.agents.run_folder import RunFolder

    ckpt, steps = RunFolder(run).latest_checkpoint()
    assert steps == status["timesteps"] and steps < 200_000
    assert PPO.load(ckpt).num_timesteps == steps
    assert (ckpt.parent / f"model_{steps}_vecnormalize.pkl").is_file()
    assert not list((run / "checkpoints").glob("*.tmp*"))  # checkpoints are written atomically


@pytest.mark.parametrize(
    "change, needle",
    [
        ({"algorithm": "DQN"}, "algorithm"),
        ({"hyperparameters": {"n_stepz": 5}}, "n_stepz"),
        ({"learning_rate": 0.1}, "learning_rate"),
        ({"num_envs": 0}, "num_envs"),
        ({"normalize": {"obs": True}}, "normalize.obs"),
        ({"hyperparameters": {"learning_rate": "lambda x: x"}}, "learning_rate"),
    ],
)
def test_config_errors_name_the_key(tmp_path, change, needle):
    from suspension_env.agents.config import train_config

    data = yaml.safe_load(tiny_config(tmp_path).read_text())
    data.update(change)
    with pytest.raises(ValueError, match=needle):
        train_config(data)


def test_train_py_reports_config_errors(tmp_path):
    data = yaml.safe_load(tiny_config(tmp_path).read_text())
    data["unknown_key"] = 1
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    res = run_train("--config", str(path), "--run-dir", str(tmp_path / "r"))
    assert res.returncode == 2 and "unknown_key" in res.stderr
    res = run_train("--config", str(tmp_path / "missing.yaml"))
    assert res.returncode == 2 and "does not exist" in res.stderr


def test_shipped_configs_are_valid():
    from suspension_env.agents.config import CONFIG_DIR, train_config

    names = sorted(p.stem for p in CONFIG_DIR.glob("*.yaml"))
    assert "quarter_active" in names
    for name in names:
        train_config(name)
