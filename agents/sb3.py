"""The Stable-Baselines3 engine: a run's SB3 learning loop with checkpoints, periodic evaluation and resume.

It trains every algorithm of the ``sb3`` engine (:data:`~suspension_env.agents.algorithms.ALGORITHMS`: PPO,
FastPPO, SAC, TD3, ARS) into the run folder (:class:`~suspension_env.agents.run_folder.RunFolder`, which
writes the run's own files). Nothing is written before the config, the env and the algorithm (and an
imitation's teacher) have accepted the config; the folder's lock is taken before anything is written. A
resume reads the newest checkpoint whose files match the manifest, checks the run's other files
(``progress.csv``, ``evaluations.npz``, the best model, ``resumes.json``) before writing, and continues
``progress.csv`` and the periodic evaluations instead of starting them over.

SIGINT or SIGTERM (:class:`~suspension_env.agents.callbacks.Interrupts`) stops every algorithm, and the imitation
phase, at its next step after exactly one checkpoint (``RunResult.interrupted``; the command exits 130 or 143);
a second signal stops at once. A folder that cannot be written (read-only, a full disk) stops the run with
:class:`~suspension_env.agents.run_folder.TrainingStopped` naming the path, with ``status.json`` written when it
can be and the run resumable from its last checkpoint.
"""

from __future__ import annotations

import contextlib
import math
import time
import warnings
from typing import Any

from stable_baselines3.common.callbacks import CallbackList, ProgressBarCallback

from . import manifest
from .algorithms import algorithm
from .callbacks import (
    CheckpointCallback,
    CriticWarmup,
    Interrupts,
    NonFiniteTraining,
    SaveBestNormalization,
    SeededEvalCallback,
    TrainingInterrupted,
    policy_problem,
    save_checkpoint,
)
from .config import TrainConfig
from .factory import algorithm_class, make_env, make_model
from .logs import check_evaluations, check_progress, configure_logger, restore_evaluations
from .run_folder import RunFolder, RunResult, TrainingStopped, say


def needed_companions(cfg: TrainConfig) -> tuple[str, ...]:
    """The files beside ``model_<steps>.zip`` without which a resume would silently lose state."""
    needs = ("_vecnormalize.pkl",) if (cfg.normalize.observation or cfg.normalize.reward) else ()
    return needs + (("_replay_buffer.pkl",) if algorithm(cfg.algorithm).off_policy else ())


def likely_causes(cfg: TrainConfig) -> str:
    """The settings that most often make a training go non-finite, as they are in ``cfg``."""
    causes = []
    if cfg.log_std_init is not None and cfg.log_std_init > 2.0:
        causes.append(f"log_std_init: {cfg.log_std_init} (an initial action std of e^{cfg.log_std_init:g} = "
                      f"{math.exp(min(cfg.log_std_init, 700.0)):.3g} in normalized action units; 0 or below is usual)")
    lr = cfg.hyperparameters.get("learning_rate")
    if isinstance(lr, (int, float)) and lr > 1e-2:
        causes.append(f"hyperparameters.learning_rate: {lr} (1e-4 to 1e-3 is usual)")
    if not cfg.normalize.reward:
        causes.append("normalize.reward: false (unscaled returns)")
    return "; ".join(causes) or "a learning rate too large for the reward scale (lower hyperparameters.learning_rate)"


def check_run_files(folder: RunFolder) -> None:
    """Before a resume writes anything: ``ValueError`` naming the first of the run's files it would read or
    continue that is damaged (``progress.csv``, ``evaluations.npz``, the best model and its companions,
    ``resumes.json``), and what to do."""
    check_progress(folder.logs / "progress.csv")
    check_evaluations(folder.best / "evaluations.npz")
    best = folder.best
    for path in sorted(best.glob("best_model*")) if best.is_dir() else []:
        problem = manifest.damage(path) if ".tmp" not in path.name else None
        if problem is not None:
            raise ValueError(f"--resume: {str(path)!r} is damaged ({problem}); restore it, or move best/best_model* "
                             "aside to resume without it (the first evaluation that beats the best so far writes a "
                             "new one; until then the final evaluation takes final/model.zip)")
    folder.read_resumes()


def actual_total(model: Any, start: int, total: int) -> int:
    """The timesteps ``model.learn`` will have taken from ``start`` for a requested ``total``: PPO collects
    whole rollouts of ``n_steps x num_envs``, SAC and TD3 ``train_freq x num_envs`` steps between updates
    (``total`` itself when it cannot be told beforehand: ARS, or ``train_freq`` in episodes)."""
    remaining = total - start
    if remaining <= 0:
        return start
    per = 0
    if hasattr(model, "n_steps"):
        per = int(model.n_steps) * int(model.n_envs)
    elif getattr(model, "train_freq", None) is not None and getattr(model.train_freq.unit, "value", "") == "step":
        per = int(model.train_freq.frequency) * int(model.n_envs)
    return start + -(-remaining // per) * per if per > 0 else total


def _say_total(cfg: TrainConfig, model: Any, start: int) -> None:
    """Say up front when the algorithm will train more than the configured total (whole rollouts)."""
    total = actual_total(model, start, cfg.timesteps)
    if total == cfg.timesteps:
        return
    per = (f"rollouts of hyperparameters.n_steps x num_envs = {model.n_steps} x {model.n_envs} = "
           f"{model.n_steps * model.n_envs} timesteps" if hasattr(model, "n_steps") else
           f"train_freq x num_envs = {model.train_freq.frequency} x {model.n_envs} timesteps between updates")
    say(f"note: {cfg.algorithm} collects whole {per}: this run will train {total} timesteps, not the "
        f"{cfg.timesteps} of its timesteps (--timesteps)")


def collapsed(model: Any, exc: BaseException) -> bool:
    """Whether ``exc``, raised by ``learn``, comes from a policy that diverged: non-finite parameters, a
    degenerate action std, or torch.distributions refusing the parameters the policy computed."""
    if isinstance(exc, NonFiniteTraining) or policy_problem(model) is not None:
        return True
    return isinstance(exc, ValueError) and str(exc).startswith("Expected parameter")


def non_finite_stop(folder: RunFolder, cfg: TrainConfig, model: Any, exc: BaseException,
                    seconds: float) -> TrainingStopped:
    """Record a training that went non-finite in ``status.json`` and say where its last good checkpoint is."""
    good, steps = folder.last_good()
    detail = (str(exc).splitlines() or [""])[0][:300]  # a torch.distributions error dumps the tensor after it
    problem = policy_problem(model) or "an action distribution torch refused"
    with contextlib.suppress(OSError):
        folder.stopped("stopped: the training went non-finite", (good, steps), seconds,
                       at_timesteps=int(model.num_timesteps), problem=problem, error=detail)
    kept = (f"the last good checkpoint is {str(good)!r} ({steps} timesteps; resume it with a corrected config)"
            if good is not None else "no checkpoint had been written yet")
    return TrainingStopped(f"the training went non-finite or degenerate by {int(model.num_timesteps)} timesteps: "
                           f"the policy has {problem} ({type(exc).__name__}: {detail}); {kept}. Likely cause: "
                           f"{likely_causes(cfg)}")


class _Resume:
    """What a resume read before anything is written: the checkpoint, the newer ones skipped, an interrupted
    imitation phase's state, and what was wrong with the manifest."""

    def __init__(self, folder: RunFolder, cfg: TrainConfig, changes: dict[str, list[Any]]) -> None:
        self.note: str | None = None
        _, manifest_problem = manifest.load(folder.checkpoints)
        if manifest_problem is not None:
            self.note = f"checkpoints/{manifest.MANIFEST} {manifest_problem}"
            say(f"{self.note}: each checkpoint's files were checked on their own (the older intact checkpoints are "
                f"kept in the manifest, unverified; the damaged one is kept as {manifest.MANIFEST}.damaged)")
        self.ckpt, self.skipped = manifest.newest_intact(folder.checkpoints, needed_companions(cfg))
        for line in self.skipped:
            say(f"skipped checkpoint {line}")
        ckpt = self.ckpt
        self.progress = None  # an interrupted imitation phase's state, continued by this resume
        if cfg.imitation is not None and ckpt.timesteps < cfg.imitation.total_samples:
            from .imitation import load_progress

            saved = ckpt.model.with_name(f"{ckpt.model.stem}_imitation.npz")
            if not saved.is_file():
                raise ValueError(f"--resume: checkpoint {ckpt.model.name} is from before the end of the imitation "
                                 f"phase ({cfg.imitation.total_samples} timesteps) and has no {saved.name} to "
                                 "continue it from; train it again")
            self.progress = load_progress(saved)
        if "timesteps" in changes and cfg.timesteps <= ckpt.timesteps:
            raise ValueError(f"--timesteps {cfg.timesteps}: the run already has {ckpt.timesteps} timesteps "
                             f"(checkpoint {ckpt.model.name}); give a larger total")
        check_run_files(folder)
        if ckpt.verified:
            say(f"resuming from {ckpt.model.name} ({ckpt.timesteps} timesteps; its files match the run's manifest)")
        else:
            say(f"resuming from {ckpt.model.name}: no checkpoint manifest vouches for it (there is none, or none "
                "usable), so nothing could be verified; loading its .zip and .pkl files runs pickled code stored in "
                "them: resume only runs you trust")


def train_sb3(cfg: TrainConfig, folder: RunFolder, resumed: bool, changes: dict[str, list[Any]],
              interrupts: Interrupts, held: contextlib.ExitStack, t0: float, progress_bar: bool,
              evaluate_at_end: bool, command: list[str], after_evaluation: Any) -> RunResult:
    """Train ``cfg`` into ``folder`` (or continue its run: ``resumed``, its lock already held in ``held``);
    see the module docstring. ``interrupts``: the run's :class:`Interrupts`, deferred once writing starts."""
    import torch

    resume = _Resume(folder, cfg, changes) if resumed else None
    torch.set_num_threads(cfg.torch_threads)
    # everything is built before anything is written: a config the env or the algorithm refuses leaves no folder
    envs: list[Any] = []

    def close_envs() -> None:
        while envs:
            envs.pop().close()

    held.callback(close_envs)
    if resume is not None:
        ckpt = resume.ckpt
        env = make_env(cfg, cfg.num_envs, cfg.seed, training=True, normalize_from=ckpt.vecnormalize)
        envs.append(env)
        try:
            model = algorithm_class(cfg.algorithm).load(str(ckpt.model), env=env, device="cpu")
            if ckpt.replay_buffer is not None:
                model.load_replay_buffer(str(ckpt.replay_buffer))  # type: ignore[attr-defined]
        except Exception as exc:  # noqa: BLE001 - a damaged file of an unverified run: name it
            raise ValueError(f"--resume: checkpoint {str(ckpt.model)!r} could not be loaded "
                             f"({type(exc).__name__}: {exc})") from None
    else:
        env = make_env(cfg, cfg.num_envs, cfg.seed, training=True)
        envs.append(env)
        try:
            model = make_model(cfg, env, tensorboard_log=None)
        except (AssertionError, TypeError) as exc:  # SB3's own checks of combinations the config cannot see
            raise ValueError(f"hyperparameters: {cfg.algorithm} refused this config: {exc or type(exc).__name__}") \
                from None
    if cfg.imitation is not None and model.num_timesteps < cfg.imitation.total_samples:
        from .factory import teacher_kwargs
        from .imitation import check_teacher

        check_teacher(model, cfg.imitation, teacher_kwargs(cfg))
    eval_env = make_env(cfg, min(cfg.eval.episodes, 16), cfg.eval.seed, training=False)
    envs.append(eval_env)
    learn_from = max(model.num_timesteps, cfg.imitation.total_samples if cfg.imitation is not None else 0)
    _say_total(cfg, model, learn_from)

    if resume is None:  # the folder and its lock: the first writes
        folder.create()
        held.enter_context(folder.lock("--run-dir"))
        folder.check_new()  # again, under the lock: another process may have started it meanwhile
    interrupts.deferred = True  # from here a first signal is saved in a checkpoint before the run stops
    try:
        return _run(folder, cfg, resume, changes, model, env, eval_env, close_envs, interrupts, t0, progress_bar,
                    evaluate_at_end, command, after_evaluation)
    except OSError as exc:
        close_envs()
        raise folder.folder_stop(exc, time.perf_counter() - t0) from None


def _run(folder: RunFolder, cfg: TrainConfig, resume: _Resume | None, changes: dict[str, list[Any]], model: Any,
         env: Any, eval_env: Any, close_envs: Any, interrupts: Interrupts, t0: float, progress_bar: bool,
         evaluate_at_end: bool, command: list[str], after_evaluation: Any) -> RunResult:
    """The writing part of :func:`train_sb3`, on the locked run folder."""
    ckpt = resume.ckpt if resume is not None else None
    previous_status = folder.begin(cfg.to_dict(), command, write_config=resume is None or bool(changes))
    logger, dropped = configure_logger(folder.logs, ckpt.timesteps if ckpt is not None else None)
    model.set_logger(logger)
    # the adapter reports episodes itself (Monitor-style "episode" infos), evaluation rewards are raw
    warnings.filterwarnings("ignore", message="Evaluation environment is not wrapped with a ``Monitor``")
    ckpt_dir, best_dir = folder.checkpoints, folder.best
    checkpoint = CheckpointCallback(ckpt_dir, cfg.checkpoint_frequency, replay_buffer=algorithm(cfg.algorithm).off_policy,
                                    minutes=cfg.checkpoint_minutes, interrupts=interrupts)
    evaluation_cb = SeededEvalCallback(
        eval_env, seed=cfg.eval.seed, n_eval_episodes=cfg.eval.episodes,
        eval_freq=max(1, cfg.eval.frequency // cfg.num_envs),
        best_model_save_path=str(best_dir), log_path=str(best_dir), deterministic=True, verbose=0,
        callback_on_new_best=SaveBestNormalization(best_dir), callback_after_eval=after_evaluation,
    )
    progress = resume.progress if resume is not None else None
    if resume is not None and ckpt is not None:
        # the evaluation schedule counts env steps from the run's start, not the resume's: evaluations stay at
        # multiples of eval.frequency after a resume from a checkpoint between two of them
        evaluation_cb.n_calls = ckpt.timesteps // cfg.num_envs
        restored = restore_evaluations(evaluation_cb, best_dir / "evaluations.npz", ckpt.timesteps)
        entry: dict[str, Any] = {"checkpoint": ckpt.model.name, "timesteps": ckpt.timesteps, "verified": ckpt.verified,
                                 "skipped": resume.skipped, "changes": changes, "progress_rows_dropped": dropped,
                                 "evaluations_kept": restored, "previous_status": previous_status}
        if resume.note is not None:
            entry["manifest"] = resume.note
        if progress is not None:
            entry["imitation_iterations_kept"] = progress.iterations
        folder.record_resume(entry)
    imitated = False
    if cfg.imitation is not None and model.num_timesteps < cfg.imitation.total_samples:
        from .factory import teacher_kwargs
        from .imitation import imitate, save_progress

        evaluation_cb.init_callback(model)
        done = imitate(model, cfg.imitation, evaluate=evaluation_cb.evaluate_now, say=say, seed=cfg.seed,
                       stop=interrupts.stop, progress=progress, teacher_kwargs=teacher_kwargs(cfg))
        companions = {}
        if done.interrupted and done.progress is not None:
            kept = done.progress
            companions["_imitation.npz"] = lambda p: save_progress(p, kept)
        save_checkpoint(model, ckpt_dir, f"model_{model.num_timesteps}", replay_buffer=False, companions=companions)
        if interrupts.signal:  # that checkpoint is the one the signal asked for
            checkpoint.interrupted = interrupts.signal
        imitated = True
    remaining = max(0, cfg.timesteps - model.num_timesteps)
    if remaining and not checkpoint.interrupted:
        callbacks = [checkpoint, evaluation_cb] + ([CriticWarmup(cfg.critic_warmup)] if cfg.critic_warmup else [])
        bar = ProgressBarCallback() if progress_bar else None  # SB3's own, held to be closed however learn ends
        try:
            model.learn(total_timesteps=remaining, callback=CallbackList(callbacks + ([bar] if bar else [])),
                        reset_num_timesteps=resume is None and not imitated)
        except TrainingInterrupted as stop:  # an algorithm that went on after the checkpoint's stop (ARS)
            if not stop.checkpointed:
                raise
            model.num_timesteps = checkpoint.saved[-1]  # the steps the checkpoint holds
        except OSError:
            raise
        except Exception as exc:
            if collapsed(model, exc):
                close_envs()
                raise non_finite_stop(folder, cfg, model, exc, time.perf_counter() - t0) from None
            raise
        finally:
            if bar is not None and getattr(bar, "pbar", None) is not None:
                bar.pbar.close()
    if not remaining and resume is not None and ckpt is not None and not checkpoint.interrupted:
        # resumed at its last step from a checkpoint written before that step's evaluation (a stop between the two):
        # the evaluation the schedule owes, once, so the run's record (and a sweep's report) has no gap
        every = max(1, cfg.eval.frequency // cfg.num_envs) * cfg.num_envs
        due = model.num_timesteps // every * every
        evaluated = list(evaluation_cb.evaluations_timesteps)
        if due > 0 and (not evaluated or evaluated[-1] < due):
            evaluation_cb.init_callback(model)
            evaluation_cb.evaluate_now()
    interrupts.deferred = False  # nothing is left to checkpoint: a signal from here stops the run at once
    final = save_checkpoint(model, folder.final, "model", replay_buffer=False)
    close_envs()
    if checkpoint.interrupted:
        return folder.interrupted(checkpoint.interrupted, time.perf_counter() - t0,
                                  ckpt_dir / f"model_{checkpoint.saved[-1]}.zip" if checkpoint.saved else None)
    result = RunResult(folder.path, "completed", int(model.num_timesteps), final)
    if evaluate_at_end and cfg.eval.final_episodes > 0:
        from suspension_env.evaluation import evaluate

        chosen = best_dir / "best_model.zip"
        chosen = chosen if chosen.is_file() else final
        result.evaluation = evaluate(
            cfg.env_id, [*cfg.eval.final_policies, str(chosen)], episodes=cfg.eval.final_episodes,
            seed=cfg.eval.final_seed, env_kwargs=dict(cfg.env), out_dir=folder.evaluation, progress=progress_bar,
        )
    result.seconds = time.perf_counter() - t0
    folder.write_status(result.status, result.timesteps, result.seconds)
    return result


__all__ = ["actual_total", "check_run_files", "collapsed", "likely_causes", "needed_companions", "non_finite_stop",
           "train_sb3"]
