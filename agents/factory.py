"""Algorithm and environment factory: SB3 models on the native vector env."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

from .algorithms import algorithm
from .config import TrainConfig, check_network_memory, merged_env

_ACTIVATION = {"tanh": "Tanh", "relu": "ReLU", "elu": "ELU", "leaky_relu": "LeakyReLU"}


def algorithm_class(name: str) -> type[BaseAlgorithm]:
    """The SB3 class of the registered algorithm ``name`` (:data:`~suspension_env.agents.algorithms.ALGORITHMS`)."""
    registered = algorithm(name)
    if registered.engine != "sb3":
        raise ValueError(f"algorithm {name} is trained by the {registered.engine} engine, not by Stable-Baselines3")
    cls: type[BaseAlgorithm] = registered.load()
    return cls


def make_env(config: TrainConfig, num_envs: int, seed: int, training: bool,
             normalize_from: Path | None = None) -> VecEnv:
    """The training (or evaluation) ``VecEnv``: the native vector env behind SB3's adapter, normalized.

    A training env's envs draw independent streams from ``seed`` (children of ``SeedSequence(seed)``,
    :mod:`suspension_env.agents.seeding`); an evaluation env's env ``i`` is seeded ``seed + i``, so its episodes are the
    evaluation tool's. A training env is ``env`` with the config's ``train_env`` merged over it
    (:func:`env_kwargs`); an evaluation env is ``env``. Evaluation envs do not update the statistics and report
    raw rewards. With ``policy_base`` the
    actions are residuals on that controller (:class:`suspension_env.agents.residual.ResidualVecEnv`, under the
    normalization, which sees the raw observations). With ``frame_stack > 1`` the policy observes the last
    ``frame_stack`` observations (SB3's ``VecFrameStack``, under the normalization, which normalizes each
    stacked channel).
    """
    from .vec_env import make_vec_env

    seeding = "independent" if training else "offset"
    # ARS's batched evaluator and FastPPO's rollout read no per-car info: their training cars build none (a dict
    # per car and step)
    keys: dict[str, Any] = {"info_keys": ()} if training and config.algorithm in ("ARS", "FastPPO") else {}
    kwargs = env_kwargs(config, training)
    venv: VecEnv = make_vec_env(config.env_id, num_envs, seed=seed, env_kwargs=kwargs, seeding=seeding, **keys)
    if config.policy_base is not None:
        from .residual import ResidualVecEnv

        shadow = (make_vec_env(config.env_id, num_envs, seed=seed, env_kwargs=kwargs, seeding=seeding, **keys)
                  if training and config.reward_over_base else None)
        venv = ResidualVecEnv(venv, config.policy_base, shadow=shadow,  # type: ignore[arg-type]
                              base_kwargs=base_kwargs(config))
    if config.frame_stack > 1:
        from stable_baselines3.common.vec_env import VecFrameStack

        venv = VecFrameStack(venv, config.frame_stack)
    n = config.normalize
    if not (n.observation or n.reward):
        return venv
    if normalize_from is not None:
        vn = VecNormalize.load(str(normalize_from), venv)
    else:
        vn = VecNormalize(venv, norm_obs=n.observation, norm_reward=n.reward, clip_obs=n.clip_obs,
                          clip_reward=n.clip_reward, gamma=float(config.hyperparameters.get("gamma", 0.99)))
    vn.training = training
    if not training:
        vn.norm_reward = False
    return vn


def env_kwargs(config: TrainConfig, training: bool) -> dict[str, Any]:
    """The env constructor's keyword arguments of the training envs (``env`` with ``train_env`` merged over it)
    or of the evaluation envs (``env``)."""
    return merged_env(config.env, config.train_env) if training else dict(config.env)


def base_kwargs(config: TrainConfig) -> dict[str, Any]:
    """The residual base's constructor arguments: the config's mapping, or with ``policy_base_kwargs: tuned``
    the design the env config's benchmark task ships for ``policy_base`` (a ValueError when the env is no
    task's or the task ships none); ``{}``: the textbook design."""
    return controller_kwargs(config, "policy_base_kwargs", str(config.policy_base), config.policy_base_kwargs)


def teacher_kwargs(config: TrainConfig) -> dict[str, Any]:
    """The imitation teacher's constructor arguments (``imitation.teacher_kwargs``), as :func:`base_kwargs`."""
    if config.imitation is None:
        raise ValueError("the config has no imitation section")
    im = config.imitation
    return controller_kwargs(config, "imitation.teacher_kwargs", im.teacher, im.teacher_kwargs)


def controller_kwargs(config: TrainConfig, key: str, name: str, kw: dict[str, Any] | str | None) -> dict[str, Any]:
    """Controller ``name``'s constructor arguments given under config key ``key``: ``None`` -> ``{}`` (its
    textbook design), a mapping as it is, ``"tuned"`` -> the design the env config's benchmark task ships for
    ``name`` (a ValueError naming ``key`` when the env is no task's or the task ships none)."""
    if kw is None:
        return {}
    if isinstance(kw, dict):
        return dict(kw)
    from suspension_env.tasks.references import made_config, task_of_config, tuned_kwargs

    task = task_of_config(made_config(config.env_id, dict(config.env)))
    if task is None:
        raise ValueError(f"{key}: tuned: the env ({config.env_id}, {dict(config.env)}) is no benchmark "
                         f"task's env; give {name}'s arguments as a mapping")
    tuned = tuned_kwargs(task, name)
    if tuned is None:
        raise ValueError(f"{key}: tuned: task {task.id} ships no tuned {name!r} "
                         f"(suspension-env tune --task {task.name} --controller {name} --ship)")
    return tuned


#: the most memory a replay buffer may take (a sixth of this 24 GiB machine: the envs and torch need the rest)
MAX_REPLAY_BYTES = 4 << 30


def check_replay_memory(config: TrainConfig, env: VecEnv) -> None:
    """Refuse a ``buffer_size`` whose replay buffer would not fit :data:`MAX_REPLAY_BYTES` (SB3 allocates it
    at once: observations, next observations, actions, rewards, dones and timeouts, float32)."""
    if not algorithm(config.algorithm).off_policy:
        return
    import numpy as np

    size = int(config.hyperparameters.get("buffer_size", 1_000_000))
    obs = int(np.prod(env.observation_space.shape or (1,)))
    act = int(np.prod(env.action_space.shape or (1,)))
    need = size * (2 * obs + act + 3) * 4
    if need > MAX_REPLAY_BYTES:
        raise ValueError(f"hyperparameters.buffer_size: {size} transitions x (2 x {obs} observations + {act} actions "
                         f"+ 3) x 4 B = {need / 2**30:.1f} GiB, more than the {MAX_REPLAY_BYTES / 2**30:.0f} GiB a "
                         f"replay buffer may take; at most {MAX_REPLAY_BYTES // ((2 * obs + act + 3) * 4)}")


def check_networks(config: TrainConfig, env: VecEnv) -> None:
    """Refuse networks whose training memory (weights, gradients, optimizer state of every network of the
    algorithm, float32) exceeds :data:`suspension_env.agents.config.MAX_NETWORK_BYTES`, with the env's observation and action
    sizes (the config checked the hidden layers alone)."""
    if config.algorithm == "ARS" and config.policy == "LinearPolicy":
        return
    import numpy as np

    obs = int(np.prod(env.observation_space.shape or (1,)))
    act = int(np.prod(env.action_space.shape or (1,)))
    check_network_memory(config.algorithm, config.net_arch, obs, act, config.hyperparameters,
                         f"on this env's {obs} observations and {act} actions")


def make_model(config: TrainConfig, env: VecEnv, tensorboard_log: str | None) -> BaseAlgorithm:
    import torch

    check_replay_memory(config, env)
    check_networks(config, env)

    cls = algorithm_class(config.algorithm)
    activation = getattr(torch.nn, _ACTIVATION[config.activation])
    policy_kwargs: dict[str, Any] = {"net_arch": list(config.net_arch), "activation_fn": activation}
    if config.algorithm == "ARS" and config.policy == "LinearPolicy":
        policy_kwargs = {}  # a linear map of the (normalized) observation: no layers
    if config.log_std_init is not None:
        policy_kwargs["log_std_init"] = config.log_std_init
    extra: dict[str, Any] = {}
    if config.action_noise is not None:
        import numpy as np
        from stable_baselines3.common.noise import NormalActionNoise

        n = int(np.prod(env.action_space.shape or (1,)))
        extra["action_noise"] = NormalActionNoise(np.zeros(n), np.full(n, config.action_noise))
    model = cls(config.policy, env, seed=config.seed, policy_kwargs=policy_kwargs, tensorboard_log=tensorboard_log,
                verbose=0, device="cpu", **extra, **config.hyperparameters)
    if config.policy_base is not None:
        start_at_base(model, config.log_std_init)
    return model


def start_at_base(model: BaseAlgorithm, log_std_init: float | None) -> None:
    """A residual policy starts as its base controller: zero residual mean (SB3's PPO does it already with its
    0.01-gain action layer; the SAC and TD3 actors' output layers are zeroed, with SAC's log std at
    ``log_std_init``)."""
    import torch

    policy: Any = model.policy
    actor = getattr(policy, "actor", None)
    if actor is None:
        return
    nets = [actor] + ([policy.actor_target] if getattr(policy, "actor_target", None) is not None else [])
    with torch.no_grad():
        for net in nets:
            mu = net.mu
            last = mu if isinstance(mu, torch.nn.Linear) else [m for m in mu if isinstance(m, torch.nn.Linear)][-1]
            last.weight.zero_()
            last.bias.zero_()
            log_std = getattr(net, "log_std", None)
            if isinstance(log_std, torch.nn.Linear):
                log_std.weight.zero_()
                log_std.bias.fill_(-3.0 if log_std_init is None else float(log_std_init))
