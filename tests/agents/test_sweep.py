"""Sweeps on Ray Tune (embedded, 2 CPUs): the config is validated before Ray starts, a 2-trial sweep writes
its table and a best.yaml that train.py runs, a trial whose worker is killed is retried from its last
checkpoint, and an interrupted sweep resumes without rerunning its finished trials (one sweep for both
faults, to keep the suite short)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from agents.sweep_config import sweep_config
from tests.support import wait_for

ROOT = Path(__file__).resolve().parents[2]
BASE = {
    "env_id": "suspension_env/QuarterCar-v0", "env": {"episode_duration": 0.5, "warmup": 0.1}, "algorithm": "PPO",
    "hyperparameters": {"n_steps": 16, "batch_size": 32, "n_epochs": 1}, "net_arch": [8], "num_envs": 4,
    "timesteps": 512, "checkpoint_frequency": 128,
    "eval": {"frequency": 128, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 2,
             "final_seed": 900},
}


def write_sweep(tmp_path: Path, **sweep) -> Path:
    base = tmp_path / "base.yaml"
    base.write_text(yaml.safe_dump(BASE))
    data = {"base": str(base), "search_space": {"hyperparameters.learning_rate": {"loguniform": [1e-4, 1e-3]}},
            "metric": "eval_return", "mode": "max", "search": "random", "num_samples": 1, "max_concurrent": 2,
            "cpus_per_trial": 1, "max_failures": 2, **sweep}
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def sweep_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "agents.sweep_cli", *args, "--num-cpus", "2"]


def run_sweep(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(sweep_cmd(*args), cwd=ROOT, capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize("change, needle", [
    ({"serch": "random"}, "serch"),
    ({"search_space": {"hyperparameters.n_stepz": {"choice": [16]}}}, "n_stepz"),
    ({"search_space": {"learning_rate": {"choice": [1e-3]}}}, "search_space.learning_rate"),
    ({"search_space": {"seed": {"normal": [0, 1]}}}, "normal"),
    ({"search_space": {"hyperparameters.learning_rate": {"loguniform": [0.0, 1e-3]}}}, "loguniform"),
    ({"search_space": {"seed": {"grid": [0, 1]}, "torch_threads": {"grid": [1, 2]}}}, "one grid"),
    ({"search": "hyperopt"}, "search"),
    ({"scheduler": {"asha": {"grace": 1}}}, "scheduler.asha.grace"),
    ({"search_space": {"hyperparameters.batch_size": {"choice": [0]}}}, "hyperparameters.batch_size"),
])
def test_a_bad_sweep_config_is_refused_by_name(tmp_path, change, needle):
    with pytest.raises(ValueError, match=needle):
        sweep_config(write_sweep(tmp_path, **change))


def test_the_shipped_sweep_config_is_valid():
    cfg = sweep_config("quarter_active_ppo")
    assert cfg.grid is not None and cfg.grid.key == "seed" and len(cfg.grid.values) == 3
    assert {d.key for d in cfg.dimensions} >= {"hyperparameters.learning_rate", "hyperparameters.ent_coef",
                                                "net_arch"}


def test_a_two_trial_sweep_writes_its_table_and_a_best_config_that_trains(tmp_path):
    out = tmp_path / "out"
    path = write_sweep(tmp_path, search_space={"hyperparameters.learning_rate": {"loguniform": [1e-4, 1e-3]},
                                               "seed": {"grid": [0, 1]}})
    res = run_sweep("--config", str(path), "--out", str(out))
    assert res.returncode == 0, res.stderr[-3000:]
    data = json.loads((out / "results.json").read_text())
    trials = data["trials"]
    assert len(trials) == 2 and sorted(t["seed"] for t in trials) == [0, 1]
    # one configuration drawn, trained on both seeds: the same learning rate twice
    assert trials[0]["hyperparameters.learning_rate"] == trials[1]["hyperparameters.learning_rate"]
    for t in trials:
        # the metric Tune saw is the run folder's own last periodic evaluation (SB3's evaluations.npz)
        evals = np.load(Path(t["run"]) / "best" / "evaluations.npz")
        assert t["eval_return"] == pytest.approx(float(np.mean(evals["results"][-1])))
        assert t["status"] == "completed" and t["timesteps"] >= 512
    (config,) = data["configurations"]
    assert config["n"] == 2 and config["mean"] == pytest.approx(np.mean([t["eval_return"] for t in trials]))
    assert config["std"] == pytest.approx(np.std([t["eval_return"] for t in trials], ddof=1))
    for name in ("results.csv", "summary.txt", "metric.png", "best.yaml"):
        assert (out / name).is_file(), name
    best = yaml.safe_load((out / "best.yaml").read_text())
    assert best["hyperparameters"]["learning_rate"] == trials[0]["hyperparameters.learning_rate"]
    run = tmp_path / "best_run"
    trained = subprocess.run([sys.executable, str(ROOT / "train.py"), "--config", str(out / "best.yaml"), "--run-dir",
                              str(run), "--no-progress", "--no-evaluation"], cwd=ROOT, capture_output=True, text=True,
                             timeout=240)
    assert trained.returncode == 0, trained.stderr
    assert json.loads((run / "status.json").read_text())["status"] == "completed"


def test_a_killed_worker_is_retried_and_an_interrupted_sweep_resumes_without_rerunning_finished_trials(tmp_path):
    """One sweep of 3 trials, one at a time: the first trial's worker is killed (SIGKILL) after its third
    checkpoint, and retried from it; once a trial has finished the sweep gets SIGTERM; ``--resume`` then
    runs the rest without running the finished trials again."""
    out = tmp_path / "out"
    path = write_sweep(tmp_path, timesteps=1536, num_samples=3, max_concurrent=1)
    proc = subprocess.Popen(sweep_cmd("--config", str(path), "--out", str(out)), cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)

    def finished() -> list[Path]:
        return [p.parent for p in out.glob("runs/*/status.json")
                if json.loads(p.read_text())["status"] == "completed"]

    try:
        wait_for(lambda: len(list(out.glob("runs/*/checkpoints/model_*.zip"))) >= 3 and list(out.glob("runs/*.pid")))
        (pid_file,) = out.glob("runs/*.pid")
        killed = pid_file.stem
        os.kill(int(pid_file.read_text()), signal.SIGKILL)
        wait_for(lambda: len(finished()) >= 1)
        proc.send_signal(signal.SIGTERM)
        log, _ = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, log[-3000:]
    assert "--resume" in log
    done = finished()
    stamps = {p.name: (p / "status.json").stat().st_mtime_ns for p in done}
    commands = {p.name: (p / "command.txt").read_text() for p in done}
    res = run_sweep("--config", str(path), "--resume", str(out))
    assert res.returncode == 0, res.stderr[-3000:]
    trials = {t["trial_id"]: t for t in json.loads((out / "results.json").read_text())["trials"]}
    assert len(trials) == 3 and all(t["status"] == "completed" and t["timesteps"] >= 1536 for t in trials.values())
    # the killed trial was retried from its own verified checkpoint, not started over
    resumes = json.loads((out / "runs" / killed / "resumes.json").read_text())
    assert resumes[0]["timesteps"] > 0 and resumes[0]["verified"] and trials[killed]["resumes"] >= 1
    for p in done:  # the trials finished before the interruption were not run again
        assert (p / "status.json").stat().st_mtime_ns == stamps[p.name]
        assert (p / "command.txt").read_text() == commands[p.name]
