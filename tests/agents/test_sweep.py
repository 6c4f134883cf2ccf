"""Sweeps on Ray Tune (embedded, 2 CPUs): the config is validated before Ray starts, a trial whose worker is
killed is retried from its last checkpoint, an interrupted sweep resumes without rerunning its finished trials,
and the finished sweep writes its table and a best.yaml that train.py runs (one 2-trial sweep for both faults and
the results, to keep the suite short)."""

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
from suspension_env.agents.sweep_config import sweep_config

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
    return [sys.executable, "-m", "suspension_env.agents.sweep_cli", *args, "--num-cpus", "2"]


def run_sweep(*args: str, timeout: float = 1800) -> subprocess.CompletedProcess:  # against a hang only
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


@pytest.mark.parametrize("fixed, error, needle", [
    ([1, 2], TypeError, r"set must be a mapping"),
    ({"hyperparameters.n_stepz": 32}, ValueError, r"n_stepz"),
    ({"learning_rate": 1e-3}, ValueError, r"set\.learning_rate: 'learning_rate' is not a training config key"),
    ({"eval": {"frequency": 64}}, ValueError, r"set\.eval: 'eval' is a section"),
    ({"hyperparameters.learning_rate": 1e-3}, ValueError, r"set\.hyperparameters\.learning_rate: .*also in search_space"),
    ({"hyperparameters.n_steps": 0}, ValueError, r"base \(.*with set .*n_steps"),
])
def test_a_bad_set_is_refused_by_name(tmp_path, fixed, error, needle):
    with pytest.raises(error, match=needle):
        sweep_config(write_sweep(tmp_path, set=fixed))


def test_set_fixes_base_keys_for_every_trial(tmp_path):
    cfg = sweep_config(write_sweep(tmp_path, set={"hyperparameters.n_steps": 32, "eval.frequency": 256}))
    trial = cfg.trial_config({"hyperparameters.learning_rate": 5e-4})
    assert (trial.hyperparameters["n_steps"], trial.eval.frequency) == (32, 256)  # BASE: 16 and 128
    assert trial.hyperparameters["batch_size"] == 32 and trial.eval.episodes == 2  # the rest of BASE kept


@pytest.mark.parametrize("space, needle", [
    # a value past the first: every choice and grid value, both bounds of a range, and the type it draws
    ({"hyperparameters.n_steps": {"uniform": [16, 64]}}, r"search_space\.hyperparameters\.n_steps: uniform draws real"),
    ({"hyperparameters.gamma": {"uniform": [0.9, 1.5]}}, r"search_space\.hyperparameters\.gamma: uniform high bound 1\.5"),
    ({"hyperparameters.gae_lambda": {"loguniform": [0.9, 1.2]}}, r"hyperparameters\.gae_lambda: loguniform high"),
    ({"hyperparameters.n_epochs": {"randint": [1, 0]}}, r"search_space\.hyperparameters\.n_epochs\.randint"),
    ({"hyperparameters.gamma": {"randint": [1, 2]}}, r"search_space\.hyperparameters\.gamma: randint value 2"),
    ({"algorithm": {"choice": ["PPO", "DQN"]}}, r"search_space\.algorithm: choice value 'DQN'"),
    ({"algorithm": {"choice": ["PPO", "rllib_ppo"]}}, r"search_space\.algorithm: .*rllib_ppo"),
    ({"net_arch": {"choice": [[8], [0]]}}, r"search_space\.net_arch: choice value \[0\]"),
    ({"env.foo": {"choice": [1]}}, r"search_space\.env\.foo: .*unknown env config key.*foo"),
    ({"env.episode_duration": {"choice": [0.5, -1]}}, r"search_space\.env\.episode_duration: choice value -1"),
    ({"seed": {"grid": [0, -1]}}, r"search_space\.seed: grid value -1"),
    ({"hyperparameters.batch_size": {"choice": [32, 64]}, "hyperparameters.n_steps": {"choice": [16, 1]}},
     r"search_space\.hyperparameters\.n_steps: choice value 1"),
])
def test_every_point_of_the_space_is_validated_before_ray_starts(tmp_path, space, needle):
    # each of these passed when only the first value of each dimension was validated
    with pytest.raises(ValueError, match=needle):
        sweep_config(write_sweep(tmp_path, search_space=space))


def test_a_trial_needing_more_cpus_than_ray_has_is_refused_before_ray_starts(tmp_path):
    out = tmp_path / "out"
    res = run_sweep("--config", str(write_sweep(tmp_path, cpus_per_trial=64)), "--out", str(out), timeout=600)
    assert res.returncode == 2, res.stdout[-2000:] + res.stderr[-2000:]
    assert "cpus_per_trial 64 is more than the 2 CPUs" in res.stderr
    assert not out.exists()  # refused before anything was written (or Ray started)


def test_tune_draws_and_shows_choice_values_not_their_index(tmp_path):
    from suspension_env.agents.sweep import _space
    from suspension_env.agents.sweep_trial import SPEC_KEY, resolve

    cfg = sweep_config(write_sweep(tmp_path, search_space={"net_arch": {"choice": [[8], [16, 16]]},
                                                           "activation": {"choice": ["tanh", "relu"]}}))
    space, _ = _space(cfg, tmp_path / "out", "sweep.yaml")
    assert space["net_arch"].categories == ["[8]", "[16, 16]"]  # what Tune's tables show
    assert space["activation"].categories == ["tanh", "relu"]
    params = {"net_arch": "[16, 16]", "activation": "relu", SPEC_KEY: space[SPEC_KEY]}
    assert resolve(params) == {"net_arch": [16, 16], "activation": "relu"}
    assert cfg.trial_config(resolve(params)).net_arch == (16, 16)


def test_ray_log_deduplication_is_off_before_ray_reads_it(tmp_path):
    code = ("import sys\nfrom suspension_env.agents.sweep import sweep\ntry:\n    sweep(sys.argv[1], sys.argv[2])\n"
            "except ValueError:\n    pass\nimport ray._private.ray_logging as logging\nprint(logging.RAY_DEDUP_LOGS)")
    env = {k: v for k, v in os.environ.items() if k != "RAY_DEDUP_LOGS"}
    res = subprocess.run([sys.executable, "-c", code, str(tmp_path / "missing.yaml"), str(tmp_path / "out")], cwd=ROOT,
                         capture_output=True, text=True, timeout=600, env=env)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.split() == ["False"]


def test_the_metric_figure_has_no_overlapping_tick_labels(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from suspension_env.agents.sweep_results import plot

    cfg = sweep_config(write_sweep(tmp_path, search_space={
        "hyperparameters.learning_rate": {"loguniform": [1e-4, 1e-3]}, "hyperparameters.ent_coef": {"uniform": [0, 0.01]},
        "net_arch": {"choice": [[32, 32], [64, 64], [128, 128]]}, "seed": {"grid": [0, 1, 2]}}))
    rng = np.random.default_rng(0)
    rows = [{"hyperparameters.learning_rate": float(lr), "hyperparameters.ent_coef": float(e), "net_arch": arch,
             "seed": i % 3, "eval_return": float(-3000 - 100 * i)}
            for i, (lr, e, arch) in enumerate(zip(np.exp(rng.uniform(np.log(1e-4), np.log(1e-3), 12)),
                                                  rng.uniform(0, 0.01, 12), [[32, 32], [64, 64], [128, 128]] * 4,
                                                  strict=True))]
    figures: list = []
    save = Figure.savefig
    monkeypatch.setattr(Figure, "savefig", lambda fig, *a, **k: (figures.append(fig), save(fig, *a, **k))[1])
    plot(cfg, rows, tmp_path / "metric.png")
    (fig,) = figures
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    for ax in fig.axes:
        boxes = [t.get_window_extent(renderer) for t in ax.get_xticklabels(which="both")
                 if t.get_visible() and t.get_text() and ax.get_xlim()[0] <= t.get_position()[0] <= ax.get_xlim()[1]]
        assert len(boxes) >= 2, ax.get_xlabel()
        for i, a in enumerate(boxes):
            for b in boxes[i + 1:]:
                assert not a.overlaps(b), (ax.get_xlabel(), [t.get_text() for t in ax.get_xticklabels(which="both")])


def test_the_shipped_sweep_config_is_valid():
    cfg = sweep_config("quarter_active_ppo")
    assert cfg.grid is not None and cfg.grid.key == "seed" and len(cfg.grid.values) == 3
    assert {d.key for d in cfg.dimensions} >= {"hyperparameters.learning_rate", "hyperparameters.ent_coef",
                                                "net_arch"}
    trial = cfg.trial_config({})
    # its header's promise: 12 periodic evaluations a trial (ASHA's clock: rungs after the 4th and the 8th)
    assert cfg.timesteps == 12 * trial.eval.frequency and cfg.scheduler.grace_period == 4


@pytest.mark.extended  # the SIGINT races the trial's first evaluation: it failed once here (make test-extended runs it)
def test_a_sweep_interrupted_before_any_trial_reported_exits_130_and_resumes(tmp_path):
    """SIGINT while the first trial trains towards its first evaluation (at its last step, 2048): exit 130
    with the resume command, and the resume runs the sweep to its end."""
    out = tmp_path / "out"
    path = write_sweep(tmp_path, timesteps=2048)
    base = yaml.safe_load((tmp_path / "base.yaml").read_text())
    base["eval"]["frequency"] = base["checkpoint_frequency"] = 2048
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(base))
    proc = subprocess.Popen(sweep_cmd("--config", str(path), "--out", str(out)), cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        wait_for(lambda: list(out.glob("runs/*.pid")), timeout=1800)  # against a hang only
        proc.send_signal(signal.SIGINT)
        log, _ = proc.communicate(timeout=900)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, log[-3000:]
    assert not list(out.glob("runs/*/best/evaluations.npz"))  # no trial had reported
    assert f"--resume {out}" in log and "Traceback" not in log, log[-3000:]
    assert json.loads((out / "results.json").read_text())["finished"] is False
    res = run_sweep("--config", str(path), "--resume", str(out))
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    (trial,) = json.loads((out / "results.json").read_text())["trials"]
    assert trial["status"] == "completed" and trial["evaluations"] == 1 and trial["timesteps"] == 2048


def test_the_resume_command_keeps_the_cluster_address_and_cpus():
    import argparse

    from suspension_env.agents.sweep_cli import resume_command

    args = argparse.Namespace(config="quarter_active_ppo", address="10.0.0.1:6379", num_cpus=None)
    assert resume_command(args, Path("/s/out")) == ("suspension-env sweep --config quarter_active_ppo --resume /s/out "
                                                    "--address 10.0.0.1:6379")
    args = argparse.Namespace(config="my sweep.yaml", address=None, num_cpus=2)
    assert resume_command(args, Path("/s/out")) == "suspension-env sweep --config 'my sweep.yaml' --resume /s/out " \
                                                   "--num-cpus 2"


def test_a_sweep_whose_trials_errored_does_not_exit_0(monkeypatch, tmp_path, capsys):
    import argparse

    import suspension_env.agents.sweep
    from suspension_env.agents.sweep_cli import cmd_sweep
    from suspension_env.agents.sweep_results import SweepResult

    rows = [{"trial_id": "a", "status": "completed"}, {"trial_id": "b", "status": "error: RuntimeError"}]
    monkeypatch.setattr(suspension_env.agents.sweep, "sweep",
                        lambda *a, **k: SweepResult(tmp_path, rows, {}, tmp_path / "best.yaml"))
    args = argparse.Namespace(config="c.yaml", out=str(tmp_path), resume=None, address=None, num_cpus=None,
                              timesteps=None, num_samples=None, max_concurrent=None)
    assert cmd_sweep(args) == 1
    assert "1 of 2 trial(s) ended in an error after their retries (b)" in capsys.readouterr().err


def test_a_sweep_survives_a_killed_worker_and_an_interruption_and_writes_its_table_and_a_best_config_that_trains(
        tmp_path):
    """One sweep of 2 trials, one at a time: one configuration drawn and trained on the grid's 2 seeds. The first
    trial's worker is killed (SIGKILL) after its third checkpoint, and retried from it; once a trial has finished
    the sweep gets SIGTERM; ``--resume`` then runs the rest without running the finished trials again (2 trials are
    enough: the killed one finishes, the other is left to the resume). Then the finished sweep's table, its
    per-configuration summary and its files, and its best.yaml, which train.py runs. One sweep for all of it: its
    start (Ray's and each trial's) is most of its cost."""
    out = tmp_path / "out"
    path = write_sweep(tmp_path, timesteps=768, max_concurrent=1,
                       search_space={"hyperparameters.learning_rate": {"loguniform": [1e-4, 1e-3]},
                                     "seed": {"grid": [0, 1]}})
    proc = subprocess.Popen(sweep_cmd("--config", str(path), "--out", str(out)), cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)

    def finished() -> list[Path]:
        return [p.parent for p in out.glob("runs/*/status.json")
                if json.loads(p.read_text())["status"] == "completed"]

    def running(condition):  # the condition, but a sweep that ended early (Ray did not start?) fails at once
        def check() -> bool:
            if proc.poll() is not None:
                raise AssertionError(f"the sweep exited {proc.returncode}:\n{proc.stdout.read()[-3000:]}")
            return bool(condition())
        return check

    try:
        # generous limits, against a hang only: starting Ray and the first trial takes minutes on a loaded machine
        wait_for(running(lambda: len(list(out.glob("runs/*/checkpoints/model_*.zip"))) >= 3
                         and list(out.glob("runs/*.pid"))), timeout=1800)
        (pid_file,) = out.glob("runs/*.pid")
        killed = pid_file.stem
        os.kill(int(pid_file.read_text()), signal.SIGKILL)
        wait_for(running(lambda: len(finished()) >= 1), timeout=1800)
        proc.send_signal(signal.SIGTERM)
        log, _ = proc.communicate(timeout=900)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, log[-3000:]
    assert "--resume" in log
    assert "ConcurrencyLimiter" not in log  # Tune's warning that one limit is ignored
    done = finished()
    stamps = {p.name: (p / "status.json").stat().st_mtime_ns for p in done}
    commands = {p.name: (p / "command.txt").read_text() for p in done}
    res = run_sweep("--config", str(path), "--resume", str(out))
    assert res.returncode == 0, res.stderr[-3000:]
    assert "ConcurrencyLimiter" not in res.stdout + res.stderr
    data = json.loads((out / "results.json").read_text())
    trials = {t["trial_id"]: t for t in data["trials"]}
    assert len(trials) == 2 and all(t["status"] == "completed" and t["timesteps"] >= 768 for t in trials.values())
    # the killed trial was retried from its own verified checkpoint, not started over
    resumes = json.loads((out / "runs" / killed / "resumes.json").read_text())
    assert resumes[0]["timesteps"] > 0 and resumes[0]["verified"] and trials[killed]["resumes"] >= 1
    # no gap in its records: an evaluation at every 128 steps (the one at the retried step too), all of them
    # counted in the table, and ASHA's clock (Tune's records of the trial) going on across the retry
    assert evaluation_steps(out / "runs" / killed) == list(range(128, 769, 128))
    for t in trials.values():
        assert t["evaluations"] == len(evaluation_steps(Path(t["run"]))), t
    records = [json.loads(line) for line in (out / "tune" / f"trial_{killed}" / "result.json").read_text().splitlines()]
    clock = [r["evaluations"] for r in records]
    assert clock == sorted(clock) and clock[-1] == 6, clock  # Tune's training_iteration restarts at 1 on a retry
    for p in done:  # the trials finished before the interruption were not run again
        assert (p / "status.json").stat().st_mtime_ns == stamps[p.name]
        assert (p / "command.txt").read_text() == commands[p.name]
    # the table: one configuration drawn, trained on both seeds (the same learning rate twice), and the metric Tune
    # saw for each trial is its run folder's own last periodic evaluation (SB3's evaluations.npz)
    rows = list(trials.values())
    assert sorted(t["seed"] for t in rows) == [0, 1]
    assert rows[0]["hyperparameters.learning_rate"] == rows[1]["hyperparameters.learning_rate"]
    for t in rows:
        with np.load(Path(t["run"]) / "best" / "evaluations.npz") as evals:
            assert t["eval_return"] == pytest.approx(float(np.mean(evals["results"][-1])))
    (config,) = data["configurations"]
    assert config["n"] == 2 and config["mean"] == pytest.approx(np.mean([t["eval_return"] for t in rows]))
    assert config["std"] == pytest.approx(np.std([t["eval_return"] for t in rows], ddof=1))
    for name in ("results.csv", "summary.txt", "metric.png", "best.yaml"):
        assert (out / name).is_file(), name
    best = yaml.safe_load((out / "best.yaml").read_text())
    assert best["hyperparameters"]["learning_rate"] == rows[0]["hyperparameters.learning_rate"]
    run = tmp_path / "best_run"
    trained = subprocess.run([sys.executable, str(ROOT / "train.py"), "--config", str(out / "best.yaml"), "--run-dir",
                              str(run), "--timesteps", "128", "--no-progress", "--no-evaluation"], cwd=ROOT,
                             capture_output=True, text=True, timeout=900)  # against a hang only
    assert trained.returncode == 0, trained.stderr
    assert json.loads((run / "status.json").read_text())["status"] == "completed"


@pytest.fixture(scope="module")
def trained_trial(tmp_path_factory) -> tuple[Path, dict]:
    """A sweep's one trial run to its end (384 timesteps: checkpoints and evaluations at 128, 256 and 384), in
    this process: the sweep's folder, and the trial's Tune parameters."""
    from suspension_env.agents.run import train
    from suspension_env.agents.sweep_trial import SPEC_KEY

    tmp = tmp_path_factory.mktemp("trial")
    path = write_sweep(tmp, timesteps=384)
    cfg = sweep_config(path)
    values = {"hyperparameters.learning_rate": 3e-4}
    runs = tmp / "runs"
    train(cfg.trial_config(values), run_dir=runs / "t1", progress_bar=False, evaluate_at_end=False,
          command=["sweep-trial", "t1"])
    spec = {"config": str(path), "runs": str(runs), "cpus": 1, "choices": {}, "grid_key": None, "grid": None}
    return tmp, {**values, SPEC_KEY: spec}


def fake_tune(monkeypatch, trial_id: str) -> list[dict]:
    """``ray.tune.report`` and the trial's context, recorded instead of sent to a running Tune."""
    from ray import tune

    reports: list[dict] = []
    monkeypatch.setattr(tune, "report", lambda metrics, checkpoint=None: reports.append(dict(metrics)))
    monkeypatch.setattr(tune, "get_context", lambda: type("Context", (), {"get_trial_id": lambda self: trial_id})())
    return reports


def evaluation_steps(run: Path) -> list[int]:
    with np.load(run / "best" / "evaluations.npz") as d:
        return d["timesteps"].tolist()


def test_a_trial_restarted_after_its_run_completed_reports_it_and_trains_nothing(trained_trial, monkeypatch):
    """The sweep interrupted just as a trial's run completed: Tune restarts the trial on --resume; it reports
    the run's last evaluation instead of failing for want of one (and of being retried until it errors)."""
    from suspension_env.agents.sweep_trial import run_trial

    tmp, params = trained_trial
    run = tmp / "runs" / "t1"
    before = {p.name: p.stat().st_mtime_ns for p in (run / "status.json", run / "command.txt", run / "best" /
                                                     "evaluations.npz")}
    reports = fake_tune(monkeypatch, "t1")
    run_trial(params)
    with np.load(run / "best" / "evaluations.npz") as d:
        last = float(np.mean(d["results"][-1]))
    assert [(r["timesteps"], r["evaluations"]) for r in reports] == [(384, 3)]
    assert reports[0]["eval_return"] == pytest.approx(last)
    assert {p.name: p.stat().st_mtime_ns for p in (run / "status.json", run / "command.txt", run / "best" /
                                                   "evaluations.npz")} == before


def test_a_retried_trial_evaluates_the_step_its_worker_died_before_evaluating(trained_trial, monkeypatch, tmp_path):
    """The worker killed between the checkpoint at 256 and the evaluation at 256: the retry resumes from the
    checkpoint, evaluates at 256 first, then goes on (384); the reports carry the run's evaluation count."""
    import shutil

    from suspension_env.agents.sweep_trial import SPEC_KEY, run_trial

    src, params = trained_trial
    runs = tmp_path / "runs"
    shutil.copytree(src / "runs" / "t1", runs / "t2")
    run = runs / "t2"
    with np.load(run / "best" / "evaluations.npz") as d:  # the evaluation at 256 (and what followed) never written
        np.savez(run / "best" / "evaluations.npz", **{k: d[k][:1] for k in ("timesteps", "results", "ep_lengths")})
    for p in [*run.glob("checkpoints/model_384*"), run / "status.json"]:  # nor the checkpoint at 384, nor the end
        p.unlink()
    shutil.rmtree(run / "final")
    reports = fake_tune(monkeypatch, "t2")
    run_trial({**params, SPEC_KEY: dict(params[SPEC_KEY], runs=str(runs))})
    assert evaluation_steps(run) == [128, 256, 384]
    assert [(r["timesteps"], r["evaluations"]) for r in reports] == [(256, 2), (384, 3)]
    assert json.loads((run / "resumes.json").read_text())[-1]["timesteps"] == 256
