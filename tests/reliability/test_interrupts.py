"""SIGINT and SIGTERM stop every algorithm (PPO, SAC, TD3, sb3-contrib's ARS) and the DAgger imitation phase
within one iteration, after exactly one checkpoint, with the shell's exit code for the signal (130, 143),
``status.json`` saying so and the resume command printed; a second signal is never ignored; the run then
resumes (issue 28)."""

from __future__ import annotations

import csv
import json
import signal
import subprocess
from pathlib import Path

import pytest
import yaml

from tests.support import checkpoint_steps, start_training, wait_for

ROOT = Path(__file__).resolve().parents[2]
TINY_ENV = {"episode_duration": 0.5, "warmup": 0.1}
HYPER = {
    "PPO": {"n_steps": 16, "batch_size": 32, "n_epochs": 1},
    "SAC": {"buffer_size": 2000, "batch_size": 32, "learning_starts": 32},
    "TD3": {"buffer_size": 2000, "batch_size": 32, "learning_starts": 32},
    "ARS": {"n_delta": 4, "n_top": 2, "n_eval_episodes": 1},
}
NO_PERIODIC = {"checkpoint_frequency": 10**7, "checkpoint_minutes": 60.0}  # only the signal's checkpoint
EVAL = {"frequency": 128, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 0,
        "final_seed": 900}


def write(tmp_path: Path, cfg: dict) -> Path:
    path = tmp_path / "cfg.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def config(tmp_path: Path, algorithm: str) -> Path:
    cfg = {"env_id": "suspension_env/QuarterCar-v0", "env": TINY_ENV, "algorithm": algorithm,
           "hyperparameters": HYPER[algorithm], "num_envs": 2, "timesteps": 200_000, "seed": 3, "eval": EVAL,
           **NO_PERIODIC}
    if algorithm == "ARS":
        cfg["policy"] = "LinearPolicy"
    else:
        cfg["net_arch"] = [8]
    return write(tmp_path, cfg)


#: DAgger: four iterations of 2048 states (a few seconds each here), nothing after them
SAMPLES, ITERATIONS = 2048, 4
DAGGER = {
    "env_id": "suspension_env/QuarterCar-v0", "env": {"config": "quarter_semi_active", "episode_duration": 1.0,
                                                      "warmup": 0.1},
    "algorithm": "PPO", "hyperparameters": {"n_steps": 16, "batch_size": 64, "n_epochs": 1}, "net_arch": [16],
    "log_std_init": -3.0, "num_envs": 8, "timesteps": SAMPLES * ITERATIONS, "seed": 1, "eval": EVAL, **NO_PERIODIC,
    "imitation": {"teacher": "lookahead", "iterations": ITERATIONS, "samples": SAMPLES, "epochs": 1,
                  "batch_size": 1024, "learning_rate": 0.003, "beta": 0.5},
}


start, checkpoints = start_training, checkpoint_steps


def interrupt(proc: subprocess.Popen, ready, *signals: signal.Signals) -> str:
    """Wait for ``ready()``, send ``signals`` (one after the other), and return the process's stderr."""
    try:
        wait_for(lambda: ready() or proc.poll() is not None)
        assert proc.poll() is None, proc.communicate()[1]
        for sig in signals:
            proc.send_signal(sig)
        _, err = proc.communicate(timeout=180)  # a hang guard only: a stop takes seconds
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    return err


def in_process(*args: str) -> tuple[int, str]:
    import contextlib
    import io

    from suspension_env.agents.cli import main

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = main([*args, "--no-progress"])
    return code, err.getvalue()


def status(run: Path) -> dict:
    return json.loads((run / "status.json").read_text())


@pytest.mark.parametrize("algorithm, sig", [("PPO", signal.SIGINT), ("SAC", signal.SIGTERM), ("TD3", signal.SIGINT),
                                            ("ARS", signal.SIGTERM), ("ARS", signal.SIGINT)],
                         ids=["PPO-SIGINT", "SAC-SIGTERM", "TD3-SIGINT", "ARS-SIGTERM", "ARS-SIGINT"])
def test_a_signal_stops_every_algorithm_after_exactly_one_checkpoint(tmp_path, algorithm, sig):
    run = tmp_path / "run"
    proc = start("--config", str(config(tmp_path, algorithm)), "--run-dir", str(run))
    # training is under way once its first periodic evaluation is written; no checkpoint is due before the signal
    err = interrupt(proc, lambda: (run / "best" / "evaluations.npz").is_file(), sig)
    assert proc.returncode == 128 + sig.value, err  # 130 for SIGINT, 143 for SIGTERM: what a shell reports
    assert "Traceback" not in err
    steps = checkpoints(run)
    assert len(steps) == 1, steps
    assert status(run)["status"] == f"interrupted by {sig.name}" and status(run)["timesteps"] == steps[0]
    assert f"--resume {run}" in err  # the command that continues the run
    code, err = in_process("--resume", str(run), "--timesteps", str(steps[0] + 256), "--no-evaluation")
    assert code == 0, err
    assert status(run)["status"] == "completed" and status(run)["timesteps"] >= steps[0] + 256


def test_a_second_signal_is_never_ignored(tmp_path):
    """ARS does not stop at the first signal's ``False`` on its own; two signals in a row end it either way."""
    run = tmp_path / "run"
    proc = start("--config", str(config(tmp_path, "ARS")), "--run-dir", str(run))
    err = interrupt(proc, lambda: (run / "best" / "evaluations.npz").is_file(), signal.SIGTERM, signal.SIGTERM)
    assert proc.returncode == 128 + signal.SIGTERM.value, err
    assert "Traceback" not in err and status(run)["status"] == "interrupted by SIGTERM"
    assert len(checkpoints(run)) <= 1


def imitation_iterations(run: Path) -> list[int]:
    with open(run / "logs" / "progress.csv", newline="") as fh:
        return [int(float(r["imitation/iteration"])) for r in csv.DictReader(fh) if r.get("imitation/iteration")]


def test_a_signal_during_dagger_checkpoints_the_imitation_and_the_resume_continues_it(tmp_path):
    # SIGTERM (what a scheduler sends); both signals reach the one handler, which the algorithms' test drives with
    # each of them
    sig = signal.SIGTERM
    run = tmp_path / "run"
    proc = start("--config", str(write(tmp_path, DAGGER)), "--run-dir", str(run))
    # the first iteration is logged: the signal comes during a later one
    err = interrupt(proc, lambda: bool((run / "logs" / "progress.csv").is_file() and imitation_iterations(run)), sig)
    assert proc.returncode == 128 + sig.value, err
    assert "Traceback" not in err and f"--resume {run}" in err
    steps = checkpoints(run)
    assert len(steps) == 1, steps
    done = steps[0] // SAMPLES
    # a checkpoint of the completed iterations, inside the imitation phase, with what continues it
    assert steps[0] == done * SAMPLES and 1 <= done < ITERATIONS
    assert (run / "checkpoints" / f"model_{steps[0]}_imitation.npz").is_file()
    assert status(run)["status"] == f"interrupted by {sig.name}" and status(run)["timesteps"] == steps[0]

    code, err = in_process("--resume", str(run), "--no-evaluation")
    assert code == 0, err
    assert status(run) | {"seconds": 0} == {"status": "completed", "timesteps": SAMPLES * ITERATIONS, "seconds": 0}
    assert json.loads((run / "resumes.json").read_text())[-1]["imitation_iterations_kept"] == done
    # every iteration logged once, in order: those before the signal, then the resume's
    assert imitation_iterations(run) == list(range(ITERATIONS))
