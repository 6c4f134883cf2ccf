"""One trial of a sweep: Ray Tune's function trainable, a run of the package's training pipeline
(:func:`suspension_env.agents.run.train`) that reports its periodic evaluations to Tune, and the names of the
parameters a sweep hands its trials (:mod:`suspension_env.agents.sweep`)."""

from __future__ import annotations

import dataclasses
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

from .sweep_config import SweepConfig

RUNS = "runs"
SPEC_KEY = "__sweep__"  # the constant part of every trial's parameters
INDEX_KEY = "__trial_index__"  # set by Tune's Repeater: which grid value a repeated configuration takes
CLOCK = "evaluations"  # ASHA's time: the periodic evaluations of the trial's run (training_iteration restarts
# at 1 when a trial is retried)


def _report(metrics: dict[str, Any]) -> None:
    """``tune.report`` with a checkpoint marker (the run folder's own checkpoints are what a retry resumes
    from; Tune's records the step)."""
    from ray import tune

    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "marker.json").write_text(json.dumps({"timesteps": int(metrics["timesteps"])}))
        tune.report(metrics, checkpoint=tune.Checkpoint.from_directory(tmp))


def _reporter() -> Any:
    """An SB3 callback, run after every periodic evaluation, reporting it to Tune. On a resumed run whose
    checkpoint is at or past an evaluation step that the evaluations file lacks (the worker died between
    the checkpoint and the evaluation), it evaluates once when training starts, so no step goes missing."""
    from stable_baselines3.common.callbacks import BaseCallback

    class TuneReport(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.reports = 0

        def _on_training_start(self) -> None:
            parent: Any = self.parent
            every = int(parent.eval_freq) * int(self.model.n_envs)  # steps between evaluations
            steps = int(self.model.num_timesteps)
            due = steps // every * every if every > 0 else 0
            done = list(parent.evaluations_timesteps)
            if due > 0 and (not done or done[-1] < due) and hasattr(parent, "evaluate_now"):
                parent.evaluate_now()

        def _on_step(self) -> bool:
            parent: Any = self.parent
            _report({"eval_return": float(parent.last_mean_reward), "best_eval_return": float(parent.best_mean_reward),
                     "timesteps": int(self.num_timesteps), CLOCK: len(parent.evaluations_timesteps)})
            self.reports += 1
            return True

    return TuneReport()


def run_evaluations(run: Path) -> dict[str, list[Any]]:
    """The periodic evaluations of a trial's run folder (``best/evaluations.npz``)."""
    from .logs import read_evaluations

    return read_evaluations(run / "best" / "evaluations.npz", sys.maxsize)


def _report_run(run: Path) -> bool:
    """Report the run folder's last periodic evaluation (a run with nothing left to train); False if none."""
    import numpy as np

    evals = run_evaluations(run)
    if not evals["timesteps"]:
        return False
    means = [float(np.mean(r)) for r in evals["results"]]
    _report({"eval_return": means[-1], "best_eval_return": max(means), "timesteps": evals["timesteps"][-1],
             CLOCK: len(means)})
    return True


def _completed(run: Path, timesteps: int) -> bool:
    try:
        status = json.loads((run / "status.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return status.get("status") == "completed" and int(status.get("timesteps", 0)) >= timesteps


def run_trial(params: dict[str, Any]) -> None:
    """Tune's function trainable: train one configuration, or resume its run folder if a worker died (a run
    that had already completed, when the sweep was interrupted just as it ended, only reports again)."""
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
    if _completed(run, cfg.timesteps) and _report_run(run):
        return  # its files are left as they are
    resumable = (run / "checkpoints").is_dir() and any((run / "checkpoints").glob("model_*.zip"))
    if resumable:
        result = train(str(run / "config.yaml"), resume=run, progress_bar=False, evaluate_at_end=False,
                       after_evaluation=reporter, command=["sweep-trial", str(trial_id), "--resume"])
    else:
        result = train(cfg, run_dir=run, progress_bar=False, evaluate_at_end=False, after_evaluation=reporter,
                       command=["sweep-trial", str(trial_id)])
    if reporter.reports == 0 and not _report_run(run):
        raise RuntimeError(f"trial {trial_id}: no periodic evaluation within {result.timesteps} timesteps")


def resolve(params: dict[str, Any]) -> dict[str, Any]:
    """A trial's swept values (dotted keys) from Tune's parameters: choices drawn by index mapped to their
    values, and the grid value a repeated configuration takes from its repeat index."""
    spec = params[SPEC_KEY]
    values = {k: v for k, v in params.items() if not k.startswith("__")}
    for key, options in spec["choices"].items():
        if key not in values:
            continue
        if isinstance(options, dict):  # a label (a list's JSON) -> the value; scalars are their own label
            values[key] = options.get(values[key], values[key]) if isinstance(values[key], str) else values[key]
        else:  # sweeps started before labels drew the index
            values[key] = options[int(values[key])]
    if spec["grid_key"] is not None and INDEX_KEY in params:
        values[spec["grid_key"]] = spec["grid"][int(params[INDEX_KEY]) % len(spec["grid"])]
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in values.items()}
