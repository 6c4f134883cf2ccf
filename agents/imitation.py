"""Behaviour cloning of a controller with DAgger (Ross et al. 2011): the PPO policy as an amortised teacher.

The train config's ``imitation`` section (:class:`suspension_env.agents.config.ImitationConfig`) runs before PPO's ``learn``:

* iteration 0 drives the training envs with the teacher (a controller of :mod:`suspension_env.controllers`,
  built on the training env) for ``samples`` states; the observation statistics of ``VecNormalize`` are set
  from them (mean and variance of these states, then left to VecNormalize as usual);
* iteration ``i >= 1`` drives them with the student (the policy's deterministic action), the teacher's action
  applied instead, per env and step, with probability ``beta / 2 ** (i - 1)``;
* every visited state is labelled with the teacher's action; the data are aggregated, and after every
  iteration the policy's mean (PPO's actor network and action layer; not the value function, not the log std,
  which stays at ``log_std_init``) is fitted to the labels by MSE (Adam, ``epochs`` passes over all data);
* after every iteration the run's periodic evaluation (best model, ``best/evaluations.npz``, ``eval/`` in the
  logs) records the student at ``num_timesteps`` = the states collected so far.

The student observes what the training env gives it (the env's observation, or its last few with
``frame_stack``); the teacher reads its own input: the student's newest observation, or, for a teacher that
needs the model state on an env that observes the sensors (the LQR), the state from the simulator
(privileged information: the teacher's input only, never the student's; "learning by cheating", Chen et al.
2019). A recurrent teacher (the wheelbase LQR's road memory) keeps its memory through the episodes and
starts it at each new one; a memory of its own last command (the MPC under a rate limit) is of the command
it would have given, not of the action applied when the student drives. The training envs keep stepping
across iterations (episodes run on with the envs' own autoreset), and their rewards are not used. The
imitation's environment steps count in the run's ``timesteps``; what is left of them afterwards is
ordinary PPO from the imitated policy.

A stop (SIGINT or SIGTERM: ``imitate``'s ``stop``) ends the phase at the next environment step; what the
completed iterations made (their data, the Adam state, the random generators: :class:`ImitationProgress`) is
returned, saved beside the checkpoint as ``model_<steps>_imitation.npz`` (arrays only, read without pickle),
and a resume continues DAgger from the next iteration. The envs start again from a reset, as after any resume.
"""

from __future__ import annotations

import copy
import dataclasses
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv, VecFrameStack, VecNormalize

from .config import ImitationConfig
from .vec_env import SuspensionVecEnv


@dataclass
class ImitationProgress:
    """What the completed iterations of DAgger made, all a resume needs to go on from the next one: the
    aggregated data, the fit's errors, the Adam state and the random generators' states after the last one."""

    iterations: int = 0  # iterations completed
    observations: list[np.ndarray] = field(default_factory=list)  # each iteration's states (as collected)
    actions: list[np.ndarray] = field(default_factory=list)  # and the teacher's labels of them
    losses: list[float] = field(default_factory=list)
    student_mse: list[float] = field(default_factory=list)
    rng: dict[str, Any] | None = None  # the beta mixture's NumPy bit generator state
    generator: np.ndarray | None = None  # the minibatch order's torch.Generator state (uint8)
    adam: list[dict[str, np.ndarray]] = field(default_factory=list)  # per parameter: step, exp_avg, exp_avg_sq

    @property
    def samples(self) -> int:
        return int(sum(len(o) for o in self.observations))


@dataclass
class ImitationResult:
    """What :func:`imitate` did: the states it collected and the fit's errors after every iteration."""

    samples: int  # states collected (environment steps)
    losses: list[float]  # the fit's last-epoch MSE after every iteration
    student_mse: list[float]  # the student's MSE to the teacher on each iteration's newly visited states (i >= 1)
    interrupted: bool = False  # a stop ended the phase before its last iteration
    progress: ImitationProgress | None = None  # after the last completed iteration (what a resume continues)


def save_progress(path: Path, progress: ImitationProgress) -> None:
    """Write ``progress`` to ``path`` (an ``.npz`` of arrays and one JSON string: nothing pickled)."""
    arrays: dict[str, np.ndarray] = {}
    for i, (o, a) in enumerate(zip(progress.observations, progress.actions, strict=True)):
        arrays[f"observations_{i}"], arrays[f"actions_{i}"] = o, a
    for i, state in enumerate(progress.adam):
        for key, value in state.items():
            arrays[f"adam_{i}_{key}"] = value
    if progress.generator is not None:
        arrays["generator"] = progress.generator
    meta = {"iterations": progress.iterations, "losses": progress.losses, "student_mse": progress.student_mse,
            "rng": progress.rng, "adam": len(progress.adam)}
    arrays["meta"] = np.array(json.dumps(meta))
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)  # type: ignore[arg-type]


def load_progress(path: Path) -> ImitationProgress:
    """The :class:`ImitationProgress` in ``path``; ``ValueError`` naming it when it is not one."""
    try:
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            n = int(meta["iterations"])
            return ImitationProgress(
                n, [data[f"observations_{i}"] for i in range(n)], [data[f"actions_{i}"] for i in range(n)],
                [float(x) for x in meta["losses"]], [float(x) for x in meta["student_mse"]], meta["rng"],
                data["generator"] if "generator" in data.files else None,
                [{k: data[f"adam_{i}_{k}"] for k in ("step", "exp_avg", "exp_avg_sq")} for i in range(int(meta["adam"]))])
    except Exception as exc:  # noqa: BLE001 - a damaged file: name it
        raise ValueError(f"--resume: {str(path)!r} is not the imitation phase's state ({type(exc).__name__}: "
                         f"{exc}); the imitation cannot be continued from this checkpoint: train the run again") from None


def _unwrap(env: VecEnv) -> tuple[VecNormalize | None, VecEnv, SuspensionVecEnv]:
    """The training env's VecNormalize (or None), the env the student steps (its VecFrameStack, or the package's
    vector env) and the package's vector env."""
    norm = env if isinstance(env, VecNormalize) else None
    student: Any = norm.venv if norm is not None else env
    inner: Any = student.venv if isinstance(student, VecFrameStack) else student
    if not isinstance(inner, SuspensionVecEnv):
        raise TypeError(f"imitation needs the training env SuspensionVecEnv (optionally under VecFrameStack and "
                        f"VecNormalize), got {type(inner).__name__}")
    return norm, student, inner


def teacher_input(name: str, venv: SuspensionVecEnv, kwargs: dict[str, Any] | None = None
                  ) -> tuple[Any, Callable[[np.ndarray], np.ndarray]]:
    """The teacher controller ``name`` (built with the constructor arguments ``kwargs``; ``None``: its textbook
    design) and the function giving its observations from the student's.

    A teacher that needs the model state the env does not observe (an LQR for a student on the sensors) is
    built for the env's config in observation mode ``"state"`` and reads the state from the simulator
    (:meth:`~suspension_env.envs.core.SuspensionCore.state_observation`): privileged information, used for
    the labels only. Otherwise it reads the student's newest observation."""
    from suspension_env.controllers import CONTROLLERS, MissingSignalError, make_controller

    native = venv.venv
    config = native.core.config
    try:
        if CONTROLLERS[name].needs_state and config.observation.mode != "state":
            obs = dataclasses.replace(config.observation, mode="state", noise=0.0)
            twin = type(native)(num_envs=1, config=dataclasses.replace(config, observation=obs))
            try:
                teacher = make_controller(name, twin, **(kwargs or {}))
            finally:
                twin.close()
            return teacher, lambda _: native.core.state_observation()
        n = int(venv.observation_space.shape[0])  # type: ignore[index]
        # the newest observation is last
        return make_controller(name, native, **(kwargs or {})), lambda stacked: stacked[:, -n:]
    except MissingSignalError as exc:
        raise ValueError(f"imitation.teacher {name!r} cannot label this env: {exc}. The model state is read from "
                         "the simulator when the env does not observe it; a road preview must be in the env's own "
                         "observation (env: observation.preview)") from None


def check_teacher(model: Any, cfg: ImitationConfig, kwargs: dict[str, Any] | None = None) -> None:
    """Refuse (``ValueError`` naming ``imitation.teacher``) a teacher that cannot label ``model``'s training env,
    or (naming ``imitation.teacher_kwargs``) arguments its constructor refuses, before a run writes anything."""
    _, _, venv = _unwrap(model.get_env())
    try:
        teacher_input(cfg.teacher, venv, kwargs)
    except TypeError as exc:  # a constructor's unknown argument
        raise ValueError(f"imitation.teacher_kwargs: {cfg.teacher} refused {kwargs!r}: {exc}") from None


def _adam_state(optimizer: Any, params: list[Any]) -> list[dict[str, np.ndarray]]:
    out = []
    for p in params:
        st = optimizer.state.get(p)
        if not st:
            return []  # no step taken yet
        out.append({"step": np.asarray(float(st["step"])), "exp_avg": st["exp_avg"].detach().cpu().numpy().copy(),
                    "exp_avg_sq": st["exp_avg_sq"].detach().cpu().numpy().copy()})
    return out


def _restore_adam(optimizer: Any, params: list[Any], states: list[dict[str, np.ndarray]]) -> None:
    import torch

    if not states:
        return
    if len(states) != len(params) or any(s["exp_avg"].shape != tuple(p.shape) for s, p in zip(states, params, strict=True)):
        raise ValueError("--resume: the imitation phase's Adam state does not fit the policy's network; train the run "
                         "again")
    sd = optimizer.state_dict()
    sd["state"] = {i: {"step": torch.tensor(float(s["step"])), "exp_avg": torch.as_tensor(s["exp_avg"]),
                       "exp_avg_sq": torch.as_tensor(s["exp_avg_sq"])} for i, s in enumerate(states)}
    optimizer.load_state_dict(sd)


def actor_mean(policy: Any, x: Any) -> Any:
    """The mean action of an SB3 ``ActorCriticPolicy`` for (normalized) observations ``x`` (a tensor)."""
    features = policy.extract_features(x, policy.pi_features_extractor)
    return policy.action_net(policy.mlp_extractor.forward_actor(features))


def imitate(model: Any, cfg: ImitationConfig, evaluate: Callable[[], Any] | None = None,
            say: Callable[[str], None] | None = None, seed: int = 0, stop: Callable[[], bool] | None = None,
            progress: ImitationProgress | None = None, teacher_kwargs: dict[str, Any] | None = None) -> ImitationResult:
    """Fit ``model``'s policy (SB3 PPO on the package's training env) to ``cfg.teacher`` by DAgger.

    ``evaluate`` is called after every iteration, with ``model.num_timesteps`` set to the states collected so
    far (the run's ``SeededEvalCallback.evaluate_now``); ``seed`` seeds the beta-mixture's draws and the
    minibatch order. ``stop`` is asked at every environment step: when true the phase ends there, the
    iteration under way discarded, and the result holds the ``progress`` of the completed ones (``interrupted``).
    ``progress`` (a resume): continue from the iteration after those it holds, with their data and states.
    ``teacher_kwargs``: the teacher's constructor arguments (:func:`suspension_env.agents.factory.teacher_kwargs`
    resolves the config's ``imitation.teacher_kwargs``); ``None``: its textbook design."""
    import torch

    norm, stepped, venv = _unwrap(model.get_env())
    teacher, teacher_obs = teacher_input(cfg.teacher, venv, teacher_kwargs)
    policy = model.policy
    params = list(policy.mlp_extractor.policy_net.parameters()) + list(policy.action_net.parameters())
    optimizer = torch.optim.Adam(params, lr=cfg.learning_rate)
    rng = np.random.default_rng(seed)
    gen = torch.Generator().manual_seed(seed)
    N = venv.num_envs
    steps = cfg.samples // N
    space: Any = venv.action_space
    low, high = space.low, space.high
    act_shape = tuple(space.shape)

    def normalize(obs: np.ndarray) -> np.ndarray:
        return np.asarray(norm.normalize_obs(obs) if norm is not None and norm.norm_obs else obs, dtype=np.float32)

    def student(obs: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            out = actor_mean(policy, torch.as_tensor(normalize(obs), device=policy.device)).cpu().numpy()
        return np.clip(out, low, high)

    done = progress if progress is not None else ImitationProgress()
    if progress is not None:
        if progress.rng is not None:
            rng.bit_generator.state = progress.rng
        if progress.generator is not None:
            gen.set_state(torch.as_tensor(progress.generator, dtype=torch.uint8))
        _restore_adam(optimizer, params, progress.adam)
    obs_data: list[np.ndarray] = list(done.observations)
    act_data: list[np.ndarray] = list(done.actions)
    result = ImitationResult(done.samples, list(done.losses), list(done.student_mse))

    def snapshot(iterations: int) -> ImitationProgress:
        return ImitationProgress(iterations, list(obs_data), list(act_data), list(result.losses),
                                 list(result.student_mse), copy.deepcopy(dict(rng.bit_generator.state)),
                                 gen.get_state().numpy().copy(), _adam_state(optimizer, params))

    result.progress = snapshot(done.iterations)
    obs = np.asarray(stepped.reset())
    memory: Any = None  # a recurrent teacher's state (predict's), its episodes started where the envs' end
    start = np.ones(N, dtype=bool)
    for it in range(done.iterations, cfg.iterations):
        beta = 1.0 if it == 0 else cfg.beta / 2.0 ** (it - 1)
        states = np.empty((steps, *obs.shape), dtype=np.float32)
        labels = np.empty((steps, N, *act_shape), dtype=np.float32)
        own = np.empty_like(labels) if it > 0 else None  # the student's actions on the states it visits
        for t in range(steps):
            if stop is not None and stop():
                result.interrupted = True
                model.num_timesteps = result.samples
                return result
            out, memory = teacher.predict(teacher_obs(obs), state=memory, episode_start=start, deterministic=True)
            label = np.asarray(out, dtype=np.float32).reshape(labels[t].shape)
            states[t], labels[t] = obs, np.clip(label, low, high)
            action = labels[t]
            if own is not None:
                own[t] = student(obs)
                applied = rng.random(N) < beta
                action = np.where(applied[:, None], labels[t], own[t])
            step = stepped.step(action)
            obs, start = np.asarray(step[0]), np.asarray(step[2], dtype=bool)
        new_states, new_labels = states.reshape(steps * N, -1), labels.reshape(steps * N, -1)
        if own is not None:
            result.student_mse.append(float(np.mean((own.reshape(steps * N, -1) - new_labels) ** 2)))
        obs_data.append(new_states)
        act_data.append(new_labels)
        result.samples += steps * N
        if it == 0 and norm is not None and norm.norm_obs:
            rms: Any = norm.obs_rms
            rms.mean = new_states.mean(axis=0).astype(np.float64)
            rms.var = new_states.var(axis=0).astype(np.float64)
            rms.count = float(len(new_states))
        X = torch.as_tensor(normalize(np.concatenate(obs_data)), device=policy.device)
        Y = torch.as_tensor(np.concatenate(act_data), device=policy.device)
        loss_sum = 0.0
        for _ in range(cfg.epochs):
            loss_sum = 0.0
            for idx in torch.randperm(len(X), generator=gen).split(cfg.batch_size):
                loss = torch.nn.functional.mse_loss(actor_mean(policy, X[idx]), Y[idx])
                optimizer.zero_grad()
                loss.backward()
                optimizer.step()
                loss_sum += loss.item() * len(idx)
        result.losses.append(loss_sum / len(X))
        model.num_timesteps = result.samples
        model.logger.record("imitation/iteration", it)
        model.logger.record("imitation/beta", beta)
        model.logger.record("imitation/samples", len(X))
        model.logger.record("imitation/loss", result.losses[-1])
        if result.student_mse:
            model.logger.record("imitation/student_mse", result.student_mse[-1])
        if say is not None:
            on_policy = f", student MSE on its states {result.student_mse[-1]:.3g}" if result.student_mse else ""
            say(f"imitation iteration {it}: {len(X)} states, fit MSE {result.losses[-1]:.3g}{on_policy}")
        result.progress = snapshot(it + 1)
        if evaluate is not None:
            evaluate()
        else:
            model.logger.dump(model.num_timesteps)
    return result


__all__ = ["ImitationProgress", "ImitationResult", "actor_mean", "check_teacher", "imitate", "load_progress",
           "save_progress"]
