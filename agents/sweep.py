"""Sweeps on Ray Tune: each trial is one run of the package's training pipeline (:func:`agents.run.train`:
the same config schema, run folder, checkpoints and periodic evaluation), reporting the periodic
evaluation's return to Tune.

Output folder::

    tune/            Ray Tune's experiment (its state: what ``--resume`` restores)
    runs/<trial_id>/ each trial's run folder (agents.run), the checkpoints a retried trial resumes from
    results.csv, results.json, summary.txt    the trials sorted by the metric (spread over the grid's seeds)
    metric.png       the metric against each swept key
    best.yaml        the best configuration as a training config (``train.py --config best.yaml`` runs it)

By default Ray runs embedded on this machine (``ray.init()`` on its CPUs); ``address="auto"`` joins a
running cluster (``ray start --head`` on one machine, ``ray start --address=HEAD:6379`` on the others).
A trial whose worker dies is retried from its last checkpoint (``FailureConfig(max_failures)``), and an
interrupted sweep (Ctrl-C, SIGTERM) resumes with ``resume=OUT`` without rerunning finished trials.
"""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from .ray_session import start_ray
from .sweep_config import SweepConfig

EXPERIMENT = "tune"
RUNS = "runs"
SPEC_KEY = "__sweep__"  # the constant part of every trial's parameters
INDEX_KEY = "__trial_index__"  # set by Tune's Repeater: which grid value a repeated configuration takes


@dataclass
class SweepResult:
    out: Path
    rows: list[dict[str, Any]]  # one per trial, sorted by the metric
    best: dict[str, Any]  # the best configuration's swept values
    best_config: Path  # best.yaml
    finished: bool = True  # False: interrupted before every trial ended (resume it)


def _reporter() -> Any:
    """An SB3 callback, run after every periodic evaluation, reporting it to Tune with a checkpoint marker."""
    from ray import tune
    from stable_baselines3.common.callbacks import BaseCallback

    class TuneReport(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.reports = 0

        def _on_step(self) -> bool:
            parent: Any = self.parent
            metrics = {"eval_return": float(parent.last_mean_reward), "best_eval_return": float(parent.best_mean_reward),
                       "timesteps": int(self.num_timesteps)}
            with tempfile.TemporaryDirectory() as tmp:
                # the run folder's own checkpoints are what a retry resumes from; Tune's records the step
                (Path(tmp) / "marker.json").write_text(json.dumps({"timesteps": int(self.num_timesteps)}))
                tune.report(metrics, checkpoint=tune.Checkpoint.from_directory(tmp))
            self.reports += 1
            return True

    return TuneReport()


def run_trial(params: dict[str, Any]) -> None:
    """Tune's function trainable: train one configuration, or resume its run folder if a worker died."""
    from ray import tune

    from .run import train
    from .sweep_config import sweep_config

    spec = params[SPEC_KEY]
    values = resolve(params)
    sweep: SweepConfig = sweep_config(spec["config"])
    trial_id = tune.get_context().get_trial_id()
    run = Path(spec["runs"]) / str(trial_id)
    Path(spec["runs"]).mkdir(parents=True, exist_ok=True)
    (Path(spec["runs"]) / f"{trial_id}.pid").write_text(str(os.getpid()))  # the worker (tests kill it)
    reporter = _reporter()
    cfg = dataclasses.replace(sweep.trial_config(values), torch_threads=int(spec["cpus"]))
    resumable = (run / "checkpoints").is_dir() and any((run / "checkpoints").glob("model_*.zip"))
    if resumable:
        result = train(str(run / "config.yaml"), resume=run, progress_bar=False, evaluate_at_end=False,
                       after_evaluation=reporter, command=["sweep-trial", str(trial_id), "--resume"])
    else:
        result = train(cfg, run_dir=run, progress_bar=False, evaluate_at_end=False, after_evaluation=reporter,
                       command=["sweep-trial", str(trial_id)])
    if reporter.reports == 0:
        raise RuntimeError(f"trial {trial_id}: no periodic evaluation within {result.timesteps} timesteps")


def resolve(params: dict[str, Any]) -> dict[str, Any]:
    """A trial's swept values (dotted keys) from Tune's parameters: choices drawn by index mapped to their
    values, and the grid value a repeated configuration takes from its repeat index."""
    spec = params[SPEC_KEY]
    values = {k: v for k, v in params.items() if not k.startswith("__")}
    for key, options in spec["choices"].items():
        if key in values:
            values[key] = options[int(values[key])]
    if spec["grid_key"] is not None and INDEX_KEY in params:
        values[spec["grid_key"]] = spec["grid"][int(params[INDEX_KEY]) % len(spec["grid"])]
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in values.items()}


def _space(cfg: SweepConfig, out: Path, config_path: str) -> tuple[dict[str, Any], int]:
    """Tune's param_space and how many times each drawn configuration repeats (the grid's size: Tune's
    ``Repeater`` runs every configuration the searcher draws on each grid value)."""
    from ray import tune

    space: dict[str, Any] = {}
    choices: dict[str, list[Any]] = {}
    grid = cfg.grid
    drawn = [d for d in cfg.dimensions if d.kind != "grid"]
    for d in drawn:
        if d.kind == "choice":  # by index: Optuna's categories must be plain scalars (net_arch is a list)
            choices[d.key] = [list(v) if isinstance(v, tuple) else v for v in d.values]
            space[d.key] = tune.choice(list(range(len(d.values))))
        elif d.kind == "uniform":
            space[d.key] = tune.uniform(*d.values)
        elif d.kind == "loguniform":
            space[d.key] = tune.loguniform(*d.values)
        else:  # randint: both ends included, as the YAML reads
            space[d.key] = tune.randint(int(d.values[0]), int(d.values[1]) + 1)
    repeat = 1
    if grid is not None:
        if drawn:
            repeat = len(grid.values)
        else:  # nothing to draw: the grid alone
            space[grid.key] = tune.grid_search(list(grid.values))
    space[SPEC_KEY] = {"config": config_path, "runs": str(out / RUNS), "cpus": cfg.cpus_per_trial,
                       "choices": choices, "grid_key": grid.key if repeat > 1 and grid is not None else None,
                       "grid": [list(v) if isinstance(v, tuple) else v for v in grid.values] if grid else None}
    return space, repeat


def _tuner_parts(cfg: SweepConfig, config_path: str, out: Path) -> tuple[Any, dict[str, Any], Any, Any]:
    from ray import tune

    space, repeat = _space(cfg, out, config_path)
    search_alg: Any = None
    if any(d.kind != "grid" for d in cfg.dimensions):
        import optuna
        from ray.tune.search import ConcurrencyLimiter, Repeater
        from ray.tune.search.optuna import OptunaSearch

        # random: Optuna's independent uniform sampler; optuna: its TPE (both seeded, so a sweep repeats)
        sampler = optuna.samplers.RandomSampler(seed=0) if cfg.search == "random" else \
            optuna.samplers.TPESampler(seed=0)
        search_alg = OptunaSearch(metric=cfg.metric, mode=cfg.mode, sampler=sampler)
        if repeat > 1:
            search_alg = Repeater(search_alg, repeat=repeat)
        search_alg = ConcurrencyLimiter(search_alg, max_concurrent=cfg.max_concurrent)
    scheduler = None
    if cfg.scheduler is not None:
        from ray.tune.schedulers import ASHAScheduler

        scheduler = ASHAScheduler(time_attr="training_iteration", max_t=cfg.scheduler.max_t,
                                  grace_period=cfg.scheduler.grace_period,
                                  reduction_factor=cfg.scheduler.reduction_factor)
    samples = cfg.num_samples * repeat if search_alg is not None else 1
    tune_config = tune.TuneConfig(metric=cfg.metric, mode=cfg.mode, search_alg=search_alg, scheduler=scheduler,
                                  num_samples=samples, max_concurrent_trials=cfg.max_concurrent,
                                  trial_dirname_creator=lambda trial: f"trial_{trial.trial_id}")
    run_config = tune.RunConfig(
        name=EXPERIMENT, storage_path=str(out), verbose=1,
        failure_config=tune.FailureConfig(max_failures=cfg.max_failures),
        checkpoint_config=tune.CheckpointConfig(num_to_keep=2),
    )
    trainable = tune.with_resources(run_trial, {"cpu": cfg.cpus_per_trial})
    return trainable, space, tune_config, run_config


def sweep(config: str | Path, out: str | Path, *, resume: bool = False, address: str | None = None,
          num_cpus: int | None = None, timesteps: int | None = None, num_samples: int | None = None,
          max_concurrent: int | None = None) -> SweepResult:
    """Run (or with ``resume``, continue) the sweep of ``config`` into ``out``; see the module docstring."""
    from ray import tune

    from .sweep_config import sweep_config
    from .sweep_results import write_results

    out = Path(out).resolve()
    spec_path = out / "sweep.yaml"  # the sweep config as resolved (what the trials and --resume read)
    if resume:
        if not spec_path.is_file() or not tune.Tuner.can_restore(str(out / EXPERIMENT)):
            raise ValueError(f"--resume: {str(out)!r} holds no sweep to resume (no sweep.yaml and Tune state)")
        cfg = sweep_config(spec_path)
    else:
        if spec_path.exists():
            raise ValueError(f"--out: {str(out)!r} already holds a sweep; use --resume to continue it")
        from suspension_env.config_files import load_mapping

        from .sweep_config import SWEEP_DIR

        stored = load_mapping(config, SWEEP_DIR, "sweep config")
        stored["base"] = str(Path(stored["base"]).resolve()) if str(stored.get("base", "")).endswith(
            (".yaml", ".yml")) else stored.get("base")
        for key, value in (("timesteps", timesteps), ("num_samples", num_samples), ("max_concurrent", max_concurrent)):
            if value is not None:
                stored[key] = value
        cfg = sweep_config(stored)  # validated before Ray starts or anything is written
        for note in cfg.notes:
            print(f"sweep: {note}", flush=True)
        out.mkdir(parents=True, exist_ok=True)
        spec_path.write_text(yaml.safe_dump(stored, sort_keys=False))
    os.environ.setdefault("RAY_DEDUP_LOGS", "0")
    start_ray(address, num_cpus)
    trainable, space, tune_config, run_config = _tuner_parts(cfg, str(spec_path), out)
    old_term = signal.getsignal(signal.SIGTERM)
    signal.signal(signal.SIGTERM, lambda *_: os.kill(os.getpid(), signal.SIGINT))  # SIGTERM stops like Ctrl-C
    try:
        if resume:
            tuner = tune.Tuner.restore(str(out / EXPERIMENT), trainable=trainable, resume_unfinished=True,
                                       resume_errored=True, param_space=space)
        else:
            tuner = tune.Tuner(trainable, param_space=space, tune_config=tune_config, run_config=run_config)
        grid = tuner.fit()
    finally:
        signal.signal(signal.SIGTERM, old_term)
    result = write_results(cfg, grid, out)
    expected = cfg.num_samples * repeats(cfg) if any(d.kind != "grid" for d in cfg.dimensions) else \
        len(cfg.grid.values if cfg.grid is not None else ())
    # every trial the sweep asks for exists, ended (completed, stopped early or errored), and ran
    result.finished = (len(grid) >= expected and grid.num_terminated + grid.num_errors == len(grid)
                       and all(r["status"] != "no run" for r in result.rows))  # ended: completed, stopped, error
    return result


def repeats(cfg: SweepConfig) -> int:
    """How many trials each drawn configuration gives (the grid's size, or 1)."""
    return len(cfg.grid.values) if cfg.grid is not None and any(d.kind != "grid" for d in cfg.dimensions) else 1
