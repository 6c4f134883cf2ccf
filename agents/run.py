"""A training run: its config (a new run's, or a resume's own), its folder, and the engine that trains it.

:func:`train` validates the config (:func:`~suspension_env.agents.config.train_config`), or for a resume reads
the run's own ``config.yaml`` with the overrides a resume allows (:func:`resume_config`: only ``--timesteps``
may change, recorded), and hands the run folder (:class:`~suspension_env.agents.run_folder.RunFolder`, whose
docstring lists its files) to the engine of the config's algorithm
(:data:`~suspension_env.agents.algorithms.ALGORITHMS`): :func:`suspension_env.agents.sb3.train_sb3` or
:func:`suspension_env.agents.rllib.train_rllib`.

One process at a time owns a run folder: the lock is taken before anything is written (before anything is
read, for a resume), and a second ``train`` or ``--resume`` on the folder is refused naming the holder's pid.
A SIGINT or SIGTERM before anything is written raises
:class:`~suspension_env.agents.callbacks.TrainingInterrupted`; after, the run records it in ``status.json``.
"""

from __future__ import annotations

import contextlib
import sys
import time
from pathlib import Path
from typing import Any

from .algorithms import algorithm
from .callbacks import Interrupts, TrainingInterrupted
from .config import TrainConfig, train_config
from .run_folder import RunFolder, RunResult, say

#: the overrides a resume may take (each recorded in resumes.json); anything else would change the run's identity
RESUMABLE_OVERRIDES = ("timesteps",)


def resume_config(run: Path, overrides: dict[str, Any]) -> tuple[TrainConfig, dict[str, list[Any]]]:
    """The run's own config with the overrides a resume allows, and the changes they make ({key: [old, new]}).

    An override that would change what the run is (its seed, say) is refused, naming it."""
    if not (run / "config.yaml").is_file():
        raise ValueError(f"--resume: {str(run)!r} is not a run folder (no config.yaml)")
    stored = train_config(run / "config.yaml")
    given = {k: v for k, v in overrides.items() if v is not None}
    changes: dict[str, list[Any]] = {}
    for key, value in given.items():
        old = getattr(stored, key)
        if value == old:
            continue
        if key not in RESUMABLE_OVERRIDES:
            raise ValueError(f"--resume: --{key} {value} would change the run's {key} ({old}); a resumed run keeps "
                             f"its identity (only {', '.join('--' + k for k in RESUMABLE_OVERRIDES)} may change)")
        changes[key] = [old, value]
    return (train_config(stored, **{k: v for k, v in given.items() if k in changes}) if changes else stored), changes


def default_run_dir(config: TrainConfig) -> Path:
    name = config.env_id.split("/")[-1].replace("-v0", "").lower()
    mode = str(config.env.get("actuator", {}).get("mode", "active"))
    return Path("runs") / f"{name}-{mode}-{config.algorithm.lower()}-{time.strftime('%Y%m%d-%H%M%S')}"


def train(
    config: TrainConfig | str | Path | dict[str, Any],
    run_dir: str | Path | None = None,
    resume: str | Path | None = None,
    progress_bar: bool = True,
    evaluate_at_end: bool = True,
    command: list[str] | None = None,
    after_evaluation: Any = None,
    **overrides: Any,
) -> RunResult:
    """Train (or resume) a policy; see the module docstring and :mod:`~suspension_env.agents.run_folder`.

    ``overrides`` (``timesteps``, ``seed``) replace config keys; with ``resume`` the run's own
    ``config.yaml`` is used and training continues from its last checkpoint to the configured total.
    ``after_evaluation``: an SB3 callback run after every periodic evaluation (its ``parent`` is SB3's
    ``EvalCallback``, holding ``last_mean_reward``): how a sweep reports to Ray Tune.

    SIGINT or SIGTERM returns a result with ``interrupted`` set, after a checkpoint; one before anything is
    written raises :class:`~suspension_env.agents.callbacks.TrainingInterrupted`.
    :class:`~suspension_env.agents.run_folder.TrainingStopped`: the training diverged, or the run folder could
    not be written (the message names the path and what was kept).
    """
    with Interrupts(deferred=False) as interrupts, contextlib.ExitStack() as held:
        t0 = time.perf_counter()
        folder: RunFolder | None = None
        try:
            changes: dict[str, list[Any]] = {}
            if resume is not None:
                folder = RunFolder(resume)
                cfg, changes = resume_config(folder.path, overrides)
                held.enter_context(folder.lock("--resume"))  # before reading: another process may be writing them
            else:
                cfg = train_config(config, **overrides)
                folder = RunFolder(run_dir if run_dir is not None else default_run_dir(cfg))
                folder.check_new()
            cmd = list(command) if command is not None else sys.argv
            if algorithm(cfg.algorithm).engine == "rllib":
                return _rllib(cfg, folder, resume is not None, changes, evaluate_at_end, cmd, after_evaluation)
            from .sb3 import train_sb3

            return train_sb3(cfg, folder, resume is not None, changes, interrupts, held, t0, progress_bar,
                             evaluate_at_end, cmd, after_evaluation)
        except TrainingInterrupted as stop:
            if folder is None or not folder.writing:
                raise
            return folder.interrupted(stop.signal_name, time.perf_counter() - t0)


def _rllib(cfg: TrainConfig, folder: RunFolder, resumed: bool, changes: dict[str, list[Any]], evaluate_at_end: bool,
           command: list[str], after_evaluation: Any) -> RunResult:
    """The RLlib engine (``algorithm: rllib_ppo``) on the same run folder (:mod:`suspension_env.agents.rllib`)."""
    try:
        from .rllib import train_rllib
    except ImportError as exc:  # pragma: no cover - the ray extra missing
        raise ValueError(f"algorithm {cfg.algorithm} needs RLlib (pip install 'suspension-env[ray]'): {exc}") from None
    if after_evaluation is not None:
        raise ValueError(f"after_evaluation is an SB3 callback; {cfg.algorithm} runs do not take one")
    if resumed and "timesteps" in changes:
        say(f"the run's total becomes {cfg.timesteps} timesteps")
    result: RunResult = train_rllib(cfg, folder, resumed, changes, evaluate_at_end, command)
    return result
