"""RLlib's PPO (new API stack) as a training engine: ``algorithm: rllib_ppo`` in a training config.

The same config schema and run folder as the SB3 runs (:mod:`suspension_env.agents.run`): the env is registered with
``ray.tune.registry.register_env`` from the config's env section, and each env runner steps the package's
native vector env (``gym_env_vectorize_mode="vector_entry_point"``, ``num_envs`` per runner);
``num_env_runners`` (0: sample in the driver) sets the parallelism. The SB3 names of the PPO
hyperparameters are mapped to RLlib's (:data:`HYPERPARAMETERS`) so that one config trains either engine.

Run folder: ``checkpoints/rllib_<steps>/`` (``Algorithm.save_to_path``, recorded file by file in the
checkpoint manifest), ``logs/progress.csv``, ``best/model.rllib`` and ``best/evaluations.npz`` from the
periodic evaluation (the package's own :func:`suspension_env.evaluation.evaluate` on the config's evaluation seeds),
``final/model.rllib``: the trained RLModule exported with ``rllib_policy.json``, which ``suspension-env
evaluate --policy run/final/model.rllib`` loads (:class:`suspension_env.evaluation.policies.RLlibPolicy`).
Observations and rewards are not normalized by this engine (RLlib has no VecNormalize), whatever the
config's ``normalize`` section says: the run says so when it starts. Ray: a local instance of the run's own
(:func:`suspension_env.agents.ray_session.start_ray`), or the cluster at ``RAY_ADDRESS`` (``train --address``). RLlib's
own refusals that would come only once its actors run are made before Ray starts (:func:`check_config`).
"""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import threading
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from . import manifest
from .algorithms import RLLIB_PPO_HYPERPARAMETERS
from .config import TrainConfig
from .logs import best_mean, progress_csv, read_evaluations
from .ray_session import start_ray
from .run_folder import RunFolder, RunResult, say
from .seeding import independent_seeds

ENV_NAME = "suspension_env_rllib"
STEP = "time/total_timesteps"
#: SB3 PPO hyperparameter -> RLlib PPOConfig.training() argument (the registry's entry for rllib_ppo)
HYPERPARAMETERS = RLLIB_PPO_HYPERPARAMETERS
_ACTIVATION = {"tanh": "tanh", "relu": "relu", "elu": "elu", "leaky_relu": "leaky_relu"}


def _creator(ctx: Any) -> Any:
    """RLlib's env creator: the package's env (``num_envs`` given: its native vector env), its streams independent
    per env and per env runner (:class:`IndependentSeeds`)."""
    import suspension_env  # noqa: F401 - registers the env ids in this (worker) process

    kwargs = dict(ctx)
    env_id = kwargs.pop("env_id")
    n = kwargs.pop("num_envs", None)
    stream = int(getattr(ctx, "worker_index", 0))
    if n is None:
        return IndependentSeed(gym.make(env_id, **kwargs), stream)
    return IndependentSeeds(gym.make_vec(env_id, num_envs=int(n), vectorization_mode="vector_entry_point", **kwargs),
                             stream)


class IndependentSeeds(gym.vector.VectorWrapper):
    """RLlib seeds env ``i`` of an env runner with ``seed + i`` (offsets that overlap between runs and runners):
    here a reset with an integer seed ``s`` seeds env ``i`` of runner ``w`` with the ``i``-th child of
    ``SeedSequence(s, spawn_key=(w,))`` (:func:`suspension_env.agents.seeding.independent_seeds` with
    ``stream=w``), as the SB3 engine seeds its training envs. Other seeds (``None``, a list) pass through."""

    def __init__(self, env: Any, stream: int) -> None:
        super().__init__(env)
        self.stream = int(stream)

    def reset(self, *, seed: Any = None, options: Any = None) -> Any:
        if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            seed = independent_seeds(int(seed), self.num_envs, self.stream)
        return self.env.reset(seed=seed, options=options)


class IndependentSeed(gym.Wrapper):
    """:class:`IndependentSeeds` for one env: an integer seed ``s`` becomes the first child of
    ``SeedSequence(s, spawn_key=(w,))``."""

    def __init__(self, env: Any, stream: int) -> None:
        super().__init__(env)
        self.stream = int(stream)

    def reset(self, *, seed: Any = None, options: Any = None) -> Any:
        if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            seed = independent_seeds(int(seed), 1, self.stream)[0]
        return self.env.reset(seed=seed, options=options)


def check_config(cfg: TrainConfig) -> None:
    """What RLlib would refuse only once its actors run, refused before Ray starts, naming the key."""
    runners = cfg.num_env_runners
    if runners and cfg.num_envs % runners:
        raise ValueError(f"num_env_runners {runners} must divide num_envs {cfg.num_envs}: each env runner steps "
                         f"num_envs / num_env_runners envs (use num_envs {max(1, cfg.num_envs // runners) * runners} "
                         f"or a divisor of {cfg.num_envs} runners)")


def algorithm_config(cfg: TrainConfig) -> Any:
    """RLlib's ``PPOConfig`` for ``cfg`` (the env registered under :data:`ENV_NAME`)."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig
    from ray.tune.registry import register_env

    check_config(cfg)
    register_env(ENV_NAME, _creator)
    h = dict(cfg.hyperparameters)
    n_steps = int(h.get("n_steps", 2048))
    runners = max(1, cfg.num_env_runners)
    training = {HYPERPARAMETERS[k]: v for k, v in h.items() if k in HYPERPARAMETERS and k != "n_steps"}
    # SB3 collects n_steps per env per update: the same batch, spread over the runners
    batch = n_steps * cfg.num_envs
    per_runner = cfg.num_envs // runners  # exact: check_config
    return (
        PPOConfig()
        .environment(ENV_NAME, env_config={"env_id": cfg.env_id, **dict(cfg.env)})
        .env_runners(num_env_runners=cfg.num_env_runners, num_envs_per_env_runner=per_runner,
                     gym_env_vectorize_mode="vector_entry_point", rollout_fragment_length=n_steps)
        .training(train_batch_size_per_learner=batch, **training)
        .rl_module(model_config=DefaultModelConfig(fcnet_hiddens=list(cfg.net_arch),
                                                   fcnet_activation=_ACTIVATION[cfg.activation]))
        .learners(num_learners=0)
        .debugging(seed=cfg.seed, log_level="ERROR")
    )


def export_module(algo: Any, folder: Path) -> Path:
    """Write the trained RLModule and the ``rllib_policy.json`` that tells the evaluation tool how to act."""
    folder = folder.resolve()  # RLlib's storage layer (pyarrow) takes absolute paths only
    tmp = folder.with_name(folder.name + ".tmp")
    if tmp.exists():
        shutil.rmtree(tmp)
    module = algo.get_module()
    module.save_to_path(str(tmp / "module"))
    space = module.action_space
    (tmp / "rllib_policy.json").write_text(json.dumps({
        "engine": "rllib", "algorithm": "PPO", "distribution": "diagonal Gaussian (mean, log std)",
        "normalize_actions": True, "action_low": np.asarray(space.low).tolist(),
        "action_high": np.asarray(space.high).tolist(), "observation_shape": list(module.observation_space.shape),
    }, indent=2))
    if folder.exists():
        shutil.rmtree(folder)
    os.replace(tmp, folder)
    return folder


def _checkpoint(algo: Any, folder: Path, steps: int) -> Path:
    path = (folder / f"rllib_{steps}").resolve()
    algo.save_to_path(str(path))
    files = [p for p in path.rglob("*") if p.is_file()]
    manifest.record(folder.resolve(), path.name, steps, files)
    return path


def newest_checkpoint(folder: Path) -> tuple[Path, int, list[str]]:
    """The newest RLlib checkpoint whose files match the manifest, and the newer ones skipped (why)."""
    skipped: list[str] = []
    found = manifest.newest_verified(folder, manifest.read_manifest(folder), "rllib_", (), skipped)
    if found is not None:
        return folder / found[0], found[1], skipped
    raise ValueError(f"--resume: no intact RLlib checkpoint in {str(folder)!r}" +
                     (": " + " | ".join(skipped) if skipped else ""))


def _remove_empty_logdir(logdir: Path, storage: Path, storage_existed: bool) -> None:
    """Remove the folder RLlib's Algorithm makes in ``~/ray_results`` for its logs, which this engine does not
    use (the run folder holds them): only if it is empty, and ``~/ray_results`` too if this run created it."""
    for folder, remove in ((logdir, logdir.parent == storage), (storage, not storage_existed)):
        if remove:
            try:
                folder.rmdir()  # only an empty folder
            except OSError:
                return


def train_rllib(cfg: TrainConfig, folder: RunFolder, resumed: bool, changes: dict[str, list[Any]],
                evaluate_at_end: bool, command: list[str], after_evaluation: Any = None) -> RunResult:
    """Train ``cfg`` with RLlib's PPO into the run folder (or continue it); see the module docstring."""
    from suspension_env.evaluation import evaluate
    from suspension_env.evaluation.policies import policy_name

    t0 = time.perf_counter()
    run = folder.path
    ckpt_dir, best_dir = folder.checkpoints, folder.best
    if resumed:
        ckpt, steps, skipped = newest_checkpoint(ckpt_dir)
        for line in skipped:
            say(f"skipped checkpoint {line}")
        say(f"resuming from {ckpt.name} ({steps} timesteps; its files match the run's manifest)")
    config = algorithm_config(cfg)
    if cfg.normalize.observation or cfg.normalize.reward:
        say("rllib_ppo does not normalize observations or rewards (the config's normalize section is not applied)")
    # RAY_ADDRESS (train --address sets it) joins a cluster; otherwise a local Ray of this process
    started = start_ray(num_cpus=max(2, cfg.num_env_runners + 1), log_to_driver=False)
    from ray.train.constants import DEFAULT_STORAGE_PATH  # ~/ray_results: where the Algorithm makes a log folder

    storage = Path(DEFAULT_STORAGE_PATH)
    storage_existed = storage.exists()
    algo = config.build_algo()
    try:
        if resumed:
            algo.restore_from_path(str(ckpt.resolve()))
        else:
            steps = 0
        folder.create()
        previous_status = folder.begin(cfg.to_dict(), command, write_config=not resumed or bool(changes))
        evals = read_evaluations(best_dir / "evaluations.npz", steps)
        best = best_mean(evals)
        if resumed:
            folder.record_resume({"checkpoint": ckpt.name, "timesteps": steps, "verified": True, "skipped": skipped,
                                  "changes": changes, "previous_status": previous_status})
        # continued across resumes, as the SB3 engine's
        writer = progress_csv(folder.logs / "progress.csv", steps if resumed else None)
        interrupted: list[str] = []
        old: dict[signal.Signals, Any] = {}
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                old[sig] = signal.signal(sig, lambda s, _f: interrupted.append(signal.Signals(s).name))
        next_ckpt = (steps // cfg.checkpoint_frequency + 1) * cfg.checkpoint_frequency
        next_eval = (steps // cfg.eval.frequency + 1) * cfg.eval.frequency
        last_save, iteration = time.monotonic(), 0
        try:
            while steps < cfg.timesteps and not interrupted:
                t_iter = time.perf_counter()
                result = algo.train()
                runners = result.get("env_runners", {})
                new_steps = int(runners.get("num_env_steps_sampled_lifetime", steps))
                iteration += 1
                fps = (new_steps - steps) / max(time.perf_counter() - t_iter, 1e-9)
                steps = new_steps
                writer.write({STEP: steps, "rollout/ep_rew_mean": runners.get("episode_return_mean", math.nan),
                              "time/iterations": iteration, "time/fps": round(fps, 1),
                              "time/time_elapsed": round(time.perf_counter() - t0, 2)}, {}, steps)
                if steps >= next_eval:
                    next_eval = (steps // cfg.eval.frequency + 1) * cfg.eval.frequency
                    candidate = export_module(algo, best_dir / "candidate.rllib")
                    ev = evaluate(cfg.env_id, [str(candidate)], episodes=cfg.eval.episodes, seed=cfg.eval.seed,
                                  env_kwargs=dict(cfg.env), progress=False)
                    # the candidate's own row (evaluate adds passive, the reference, first)
                    returns = [float(x) for x in ev.results[policy_name(str(candidate))].returns]
                    evals["timesteps"].append(steps)
                    evals["results"].append(returns)
                    evals["ep_lengths"].append([0] * len(returns))
                    np.savez(best_dir / "evaluations.npz", timesteps=np.asarray(evals["timesteps"]),
                             results=np.asarray(evals["results"]), ep_lengths=np.asarray(evals["ep_lengths"]))
                    if float(np.mean(returns)) > best:
                        best = float(np.mean(returns))
                        if (best_dir / "model.rllib").exists():
                            shutil.rmtree(best_dir / "model.rllib")
                        os.replace(candidate, best_dir / "model.rllib")
                    else:
                        shutil.rmtree(candidate)
                    if after_evaluation is not None:
                        after_evaluation(steps, float(np.mean(returns)), best)
                if steps >= next_ckpt or time.monotonic() - last_save >= 60 * cfg.checkpoint_minutes:
                    _checkpoint(algo, ckpt_dir, steps)
                    next_ckpt = (steps // cfg.checkpoint_frequency + 1) * cfg.checkpoint_frequency
                    last_save = time.monotonic()
            if interrupted:
                _checkpoint(algo, ckpt_dir, steps)
        finally:
            writer.close()
            for sig, handler in old.items():
                signal.signal(sig, handler)
        status = f"interrupted by {interrupted[0]}" if interrupted else "completed"
        final = export_module(algo, folder.final / "model.rllib")
    finally:
        algo.stop()
        _remove_empty_logdir(Path(algo.logdir), storage, storage_existed)
    result_ = RunResult(run, status, steps, final)
    if evaluate_at_end and not interrupted and cfg.eval.final_episodes > 0:
        chosen = best_dir / "model.rllib"
        chosen = chosen if chosen.is_dir() else final
        result_.evaluation = evaluate(
            cfg.env_id, [*cfg.eval.final_policies, str(chosen)], episodes=cfg.eval.final_episodes,
            seed=cfg.eval.final_seed, env_kwargs=dict(cfg.env), out_dir=folder.evaluation, progress=False,
        )
    if started:
        import ray

        ray.shutdown()
    result_.seconds = time.perf_counter() - t0
    folder.write_status(status, steps, result_.seconds, engine="rllib")
    return result_
