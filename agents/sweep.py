"""Sweeps on Ray Tune: each trial is one run of the package's training pipeline (:func:`suspension_env.agents.run.train`:
the same config schema, run folder, checkpoints and periodic evaluation), reporting the periodic
evaluation's return to Tune.

Output folder::

    tune/            Ray Tune's experiment (its state: what ``--resume`` restores)
    runs/<trial_id>/ each trial's run folder (suspension_env.agents.run), the checkpoints a retried trial resumes from
    results.csv, results.json, summary.txt    the trials sorted by the metric (spread over the grid's seeds)
    metric.png       the metric against each swept key
    best.yaml        the best configuration as a training config (``train.py --config best.yaml`` runs it)

By default Ray runs embedded on this machine (a local Ray of its own on its CPUs, never a cluster that
``ray start`` left running); ``address`` joins a running cluster (``docs/ray_cluster.md``). A trial whose
worker dies is retried from its last checkpoint (``FailureConfig(max_failures)``), with the evaluation it
lost at that step made again; an interrupted sweep (Ctrl-C, SIGTERM), even one stopped before any trial
reported, resumes with ``resume=OUT`` without rerunning finished trials. Every trial reports ``evaluations``
(its run's periodic evaluations so far, counted across retries): ASHA's clock.
"""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path
from typing import Any

import yaml

from .ray_session import prepare_environment, start_ray
from .sweep_config import SweepConfig
from .sweep_results import SweepResult, trial_rows, write_results
from .sweep_trial import CLOCK, RUNS, SPEC_KEY, run_trial

EXPERIMENT = "tune"


def _space(cfg: SweepConfig, out: Path, config_path: str) -> tuple[dict[str, Any], int]:
    """Tune's param_space and how many times each drawn configuration repeats (the grid's size: Tune's
    ``Repeater`` runs every configuration the searcher draws on each grid value)."""
    from ray import tune

    space: dict[str, Any] = {}
    choices: dict[str, dict[str, Any]] = {}  # key -> {label: value} of its non-scalar values
    grid = cfg.grid
    drawn = [d for d in cfg.dimensions if d.kind != "grid"]
    for d in drawn:
        if d.kind == "choice":  # Optuna's categories must be scalars: a list (net_arch) is drawn as its label
            labels = [choice_label(v) for v in d.values]
            choices[d.key] = {lab: _plain(v) for lab, v in zip(labels, d.values, strict=True) if lab is not v}
            space[d.key] = tune.choice(labels)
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


def _plain(value: Any) -> Any:
    return [_plain(v) for v in value] if isinstance(value, (list, tuple)) else value


def choice_label(value: Any) -> Any:
    """What Tune draws (and shows in its tables) for a choice value: a scalar itself, anything else its JSON."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return json.dumps(_plain(value))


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

        scheduler = ASHAScheduler(time_attr=CLOCK, max_t=cfg.scheduler.max_t,
                                  grace_period=cfg.scheduler.grace_period,
                                  reduction_factor=cfg.scheduler.reduction_factor)
    samples = cfg.num_samples * repeat if search_alg is not None else 1
    # the ConcurrencyLimiter above limits a searcher; max_concurrent_trials as well would only be ignored (warned)
    tune_config = tune.TuneConfig(metric=cfg.metric, mode=cfg.mode, search_alg=search_alg, scheduler=scheduler,
                                  num_samples=samples,
                                  # a trial's worker goes on to the next trial: its imports (torch, SB3, the env,
                                  # about 3 s) and Ray's start of an actor are paid once per worker, not per trial
                                  reuse_actors=True,
                                  max_concurrent_trials=cfg.max_concurrent if search_alg is None else None,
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
    prepare_environment(dedup_logs=False)  # before Ray is imported: it reads RAY_DEDUP_LOGS then
    from ray import tune

    from .sweep_config import sweep_config

    out = Path(out).resolve()
    spec_path = out / "sweep.yaml"  # the sweep config as resolved (what the trials and --resume read)
    if resume:
        if not spec_path.is_file() or not tune.Tuner.can_restore(str(out / EXPERIMENT)):
            raise ValueError(f"--resume: {str(out)!r} holds no sweep to resume (no sweep.yaml and Tune state)")
        cfg = sweep_config(spec_path)
        _check_cpus(cfg, address, num_cpus)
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
        _check_cpus(cfg, address, num_cpus)
        for note in cfg.notes:
            print(f"sweep: {note}", flush=True)
        out.mkdir(parents=True, exist_ok=True)
        spec_path.write_text(yaml.safe_dump(stored, sort_keys=False))
    started = start_ray(address, num_cpus, dedup_logs=False)
    try:
        _check_cluster_cpus(cfg)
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
    finally:
        if started:
            import ray

            ray.shutdown()
    rows = trial_rows(cfg, grid, out)
    expected = cfg.num_samples * repeats(cfg) if any(d.kind != "grid" for d in cfg.dimensions) else \
        len(cfg.grid.values if cfg.grid is not None else ())
    # every trial the sweep asks for exists, ended (completed, stopped early or errored), and ran
    finished = (len(grid) >= expected and grid.num_terminated + grid.num_errors == len(grid)
                and all(r["status"] != "no run" for r in rows) and _all_ended(out / EXPERIMENT))
    return write_results(cfg, rows, out, finished)


def _all_ended(experiment: Path) -> bool:
    """Whether every trial of the experiment's saved state ended (terminated or errored). With Ray's actors
    reused from trial to trial, an interrupted sweep's ``ResultGrid`` counts the trial it interrupted as
    terminated; the saved state, which ``--resume`` restores, has it still to run."""
    from ray.tune import ExperimentAnalysis

    try:
        trials = ExperimentAnalysis(str(experiment)).trials
    except (OSError, ValueError, RuntimeError):
        return False  # no saved state to read: nothing says the sweep ended
    return bool(trials) and all(t.status in ("TERMINATED", "ERROR") for t in trials)


def _check_cpus(cfg: SweepConfig, address: str | None, num_cpus: int | None) -> None:
    """A trial needing more CPUs than the embedded Ray has would wait forever: refused before Ray starts."""
    if address is not None or os.environ.get("RAY_ADDRESS"):
        return
    cpus = num_cpus or os.cpu_count() or 1
    if cfg.cpus_per_trial > cpus:
        where = f"--num-cpus {num_cpus}" if num_cpus else "all of this machine's"
        raise ValueError(f"cpus_per_trial {cfg.cpus_per_trial} is more than the {cpus} CPUs of the embedded Ray "
                         f"({where}): no trial could start")


def _check_cluster_cpus(cfg: SweepConfig) -> None:
    """A trial runs on one node: refuse ``cpus_per_trial`` above the largest live node's CPUs."""
    import ray

    largest = max((float(n.get("Resources", {}).get("CPU", 0)) for n in ray.nodes() if n.get("Alive")), default=0.0)
    if cfg.cpus_per_trial > largest:
        raise ValueError(f"cpus_per_trial {cfg.cpus_per_trial} is more than the CPUs of any node of the Ray cluster "
                         f"(at most {largest:g}): no trial could start")


def repeats(cfg: SweepConfig) -> int:
    """How many trials each drawn configuration gives (the grid's size, or 1)."""
    return len(cfg.grid.values) if cfg.grid is not None and any(d.kind != "grid" for d in cfg.dimensions) else 1
