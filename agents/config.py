"""Training configuration: YAML (``yaml.safe_load``) validated against frozen dataclasses.

An unknown key or a wrong type is an error that names the key; algorithm hyperparameters are checked
against the algorithm's own constructor, and nothing in a config is ever evaluated as code (activation
functions and schedules are chosen by name).
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from suspension_env.config_files import build_section, load_mapping
from suspension_env.resources import data_dir
from suspension_env.tasks import check_not_heldout
from suspension_env.validation import check_int, check_real

from .algorithms import algorithm

ACTIVATIONS: tuple[str, ...] = ("tanh", "relu", "elu", "leaky_relu")
CONFIG_DIR = data_dir("configs", "train")


def usable_cpus() -> int:
    """The CPUs this process may run on (its affinity where the platform tells, else ``os.cpu_count()``)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def check_net_arch(value: Any) -> tuple[int, ...]:
    """``net_arch`` as a tuple of layer sizes: a non-empty list of integers >= 1 (``TypeError`` for another
    type, ``ValueError`` for a bad size, both naming ``net_arch``)."""
    if isinstance(value, (str, bytes, dict)) or not isinstance(value, (list, tuple)):
        raise TypeError(f"net_arch must be a list of hidden layer sizes (positive integers), e.g. [64, 64], got "
                        f"{type(value).__name__} {value!r}")
    bad = [n for n in value if isinstance(n, bool) or not isinstance(n, int)]
    if bad:
        raise TypeError(f"net_arch must be a list of hidden layer sizes (positive integers), got {value!r} "
                        f"({type(bad[0]).__name__} {bad[0]!r})")
    if not value or any(n < 1 for n in value):
        raise ValueError(f"net_arch must be a non-empty list of hidden layer sizes (positive integers), got {value!r}")
    return tuple(value)


#: The most memory the networks of a training run may take (float32 weights, their gradients and the optimizer's
#: two Adam moments, of every network the algorithm builds): 1 GiB, beside the replay buffer's
#: :data:`suspension_env.agents.factory.MAX_REPLAY_BYTES`; the shipped [64, 64] networks take well under 1 MB.
MAX_NETWORK_BYTES = 1 << 30
#: per algorithm: the networks it builds, as (input, output) in units of (observation, action) sizes with the
#: number of such networks, and the float32 copies each parameter has (weights, gradients, Adam's two moments;
#: a target network is weights only; ARS keeps 2 n_delta perturbed copies)
_NETWORKS: dict[str, tuple[tuple[str, str, int, int], ...]] = {
    "PPO": (("obs", "act", 1, 4), ("obs", "one", 1, 4)),  # policy and value networks
    "rllib_ppo": (("obs", "act", 1, 4), ("obs", "one", 1, 4)),
    "SAC": (("obs", "2act", 1, 4), ("obs+act", "one", 2, 4), ("obs+act", "one", 2, 1)),  # actor, 2 critics, targets
    "TD3": (("obs", "act", 1, 4), ("obs", "act", 1, 1), ("obs+act", "one", 2, 4), ("obs+act", "one", 2, 1)),
    "ARS": (("obs", "act", 1, 0),),  # copies: 2 x n_delta + 1, below
}


def network_parameters(arch: tuple[int, ...], n_in: int, n_out: int) -> int:
    """Weights and biases of a fully connected network ``n_in -> arch -> n_out``."""
    sizes = (n_in, *arch, n_out)
    return sum((a + 1) * b for a, b in zip(sizes[:-1], sizes[1:], strict=False))


def check_network_memory(algorithm: str, arch: tuple[int, ...], n_obs: int, n_act: int,
                         hyperparameters: dict[str, Any], what: str) -> int:
    """Refuse networks whose training memory would exceed :data:`MAX_NETWORK_BYTES` (``what`` says which sizes
    were counted: with ``n_obs = n_act = 1`` the hidden layers alone, a bound below the real one). Returns the
    bytes."""
    dims = {"obs": n_obs, "act": n_act, "2act": 2 * n_act, "obs+act": n_obs + n_act, "one": 1}
    delta = hyperparameters.get("n_delta", 8) if algorithm == "ARS" else 0
    delta = delta if isinstance(delta, int) and not isinstance(delta, bool) and delta > 0 else 8
    total = 0
    for a, b, count, copies in _NETWORKS.get(algorithm, _NETWORKS["PPO"]):
        copies = copies or 2 * delta + 1
        total += count * copies * network_parameters(arch, dims[a], dims[b])
    need = 4 * total
    if need > MAX_NETWORK_BYTES:
        raise ValueError(f"net_arch {list(arch)}: {algorithm}'s networks ({what}) hold {total:,} float32 values "
                         f"(weights, gradients and optimizer state) = {need / 2**30:.3g} GiB, more than the "
                         f"{MAX_NETWORK_BYTES / 2**30:g} GiB the networks may take "
                         f"(suspension_env.agents.config.MAX_NETWORK_BYTES); "
                         f"use smaller layers")
    return need


@dataclass(frozen=True)
class NormalizeConfig:
    """Running normalization of observations and rewards (SB3's ``VecNormalize``)."""

    observation: bool = True
    reward: bool = True
    clip_obs: float = 10.0
    clip_reward: float = 10.0

    def __post_init__(self) -> None:
        for name in ("observation", "reward"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"normalize.{name} must be true or false, got {getattr(self, name)!r}")
        check_real("normalize.clip_obs", self.clip_obs, 0.0, open_min=True)
        check_real("normalize.clip_reward", self.clip_reward, 0.0, open_min=True)


@dataclass(frozen=True)
class EvalConfig:
    """Periodic evaluation (best model) and the final comparison against the baselines."""

    frequency: int = 20_000  # timesteps between evaluations
    episodes: int = 8
    seed: int = 10_000  # evaluation episodes are seeded seed, seed + 1, ... (held out from training)
    final_policies: tuple[str, ...] = ("passive", "skyhook", "lqr")
    final_episodes: int = 16
    final_seed: int = 100_000

    def __post_init__(self) -> None:
        check_int("eval.frequency", self.frequency, 1)
        check_int("eval.episodes", self.episodes, 1)
        check_int("eval.seed", self.seed, 0)
        check_int("eval.final_episodes", self.final_episodes, 0)
        check_int("eval.final_seed", self.final_seed, 0)
        # model selection never sees a task's held-out episodes
        check_not_heldout("eval.seed", self.seed, self.episodes)
        if self.final_episodes:
            check_not_heldout("eval.final_seed", self.final_seed, self.final_episodes)
        if not all(isinstance(p, str) for p in self.final_policies):
            raise ValueError(f"eval.final_policies must be a list of policy names, got {self.final_policies!r}")
        from suspension_env.evaluation.policies import check_spec

        for spec in self.final_policies:
            try:
                check_spec(spec)
            except ValueError as exc:
                raise ValueError(f"eval.final_policies: {str(exc).removeprefix('--policy: ')}") from None


def check_controller_kwargs(key: str, name: str, kw: Any) -> None:
    """A controller's constructor arguments under config key ``key``: ``None``, a mapping or ``"tuned"``."""
    if kw is not None and not (isinstance(kw, dict) or kw == "tuned"):
        raise ValueError(f"{key} must be a mapping of {name}'s arguments or 'tuned' (the env's benchmark task's "
                         f"tuned design), got {kw!r}")


@dataclass(frozen=True)
class ImitationConfig:
    """Behaviour cloning of a controller with DAgger (Ross et al. 2011) before PPO's ``learn``
    (:mod:`suspension_env.agents.imitation`).

    Iteration 0 drives the envs with the teacher; iteration ``i >= 1`` with the student (the PPO policy's
    deterministic action), the teacher's action applied instead with probability ``beta / 2 ** (i - 1)``. Every
    visited state is labelled with the teacher's action, the data are aggregated, and the policy's mean is
    refitted (MSE) on all of them after every iteration; then it is evaluated like PPO's periodic evaluation.
    """

    teacher: str = "lookahead"  # a controller name of suspension_env.controllers.CONTROLLERS
    #: the teacher's constructor arguments: a mapping, or "tuned" (the design the env config's benchmark task
    #: ships for it, suspension_env/configs/references/); None: its textbook design
    teacher_kwargs: dict[str, Any] | str | None = None
    iterations: int = 5  # collect-and-fit rounds (the first one with the teacher driving)
    samples: int = 65_536  # states collected per iteration (a multiple of num_envs)
    epochs: int = 20  # passes over the aggregated data after each iteration
    batch_size: int = 512
    learning_rate: float = 0.001  # Adam on the policy's mean (its own optimizer, not PPO's)
    beta: float = 0.5  # probability of applying the teacher's action in iteration 1, halved every iteration after

    def __post_init__(self) -> None:
        from suspension_env.controllers import CONTROLLERS

        if not isinstance(self.teacher, str):
            raise TypeError(f"imitation.teacher must be a controller name (one of {sorted(CONTROLLERS)}), got "
                            f"{type(self.teacher).__name__} {self.teacher!r}")
        if self.teacher not in CONTROLLERS:
            raise ValueError(f"imitation.teacher must be one of {sorted(CONTROLLERS)}, got {self.teacher!r}")
        check_controller_kwargs("imitation.teacher_kwargs", self.teacher, self.teacher_kwargs)
        check_int("imitation.iterations", self.iterations, 1)
        check_int("imitation.samples", self.samples, 1)
        check_int("imitation.epochs", self.epochs, 1)
        check_int("imitation.batch_size", self.batch_size, 1)
        check_real("imitation.learning_rate", self.learning_rate, 0.0, open_min=True)
        check_real("imitation.beta", self.beta, 0.0, 1.0)

    @property
    def total_samples(self) -> int:
        """The environment steps of the imitation phase."""
        return self.iterations * self.samples


@dataclass(frozen=True)
class TrainConfig:
    """Everything a training run needs; written back, resolved, into every run folder."""

    env_id: str = "suspension_env/QuarterCar-v0"
    env: dict[str, Any] = field(default_factory=dict)  # env config keys (see suspension_env.envs.EnvConfig)
    #: env config keys merged over ``env`` for the training envs only (a section key by key): the periodic and
    #: final evaluations keep ``env`` (e.g. ``{"road": {"synthesis": "bank"}}``, cheap training resets)
    train_env: dict[str, Any] = field(default_factory=dict)
    algorithm: str = "PPO"
    policy: str = "MlpPolicy"
    hyperparameters: dict[str, Any] = field(default_factory=dict)  # passed to the algorithm's constructor
    net_arch: tuple[int, ...] = (64, 64)
    activation: str = "tanh"
    log_std_init: float | None = None  # PPO/SAC: initial log standard deviation of the Gaussian policy
    num_envs: int = 16
    timesteps: int = 200_000
    seed: int = 0
    normalize: NormalizeConfig = field(default_factory=NormalizeConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    checkpoint_frequency: int = 20_000  # timesteps between checkpoints
    checkpoint_minutes: float = 5.0  # and at most this much wall time between checkpoints, min
    torch_threads: int = 1
    policy_base: str | None = None  # residual policy on this controller: action = base + policy (None: plain)
    #: the base's constructor arguments: a mapping, or "tuned" (the design the env config's benchmark task
    #: ships for it, suspension_env/configs/references/); None: its textbook design
    policy_base_kwargs: dict[str, Any] | str | None = None
    reward_over_base: bool = False  # train on reward minus the base's on the same road (suspension_env.agents.residual)
    critic_warmup: int = 0  # timesteps during which only the critic learns (the policy is frozen)
    action_noise: float | None = None  # TD3: std of the Gaussian exploration noise, in action units
    num_env_runners: int = 0  # rllib_ppo: RLlib env runners (processes) stepping num_envs / runners envs each
    imitation: ImitationConfig | None = None  # PPO: DAgger on a controller first (its steps count in timesteps)
    frame_stack: int = 1  # the policy observes the env's last frame_stack observations (SB3 VecFrameStack; 1: one)

    def __post_init__(self) -> None:
        from gymnasium import registry

        import suspension_env.envs  # noqa: F401 - registers the env ids

        ids = sorted(k for k in registry if k.startswith("suspension_env/"))
        if not isinstance(self.env_id, str) or self.env_id not in ids:
            raise ValueError(f"env_id must be one of the package's env ids {ids}, got {self.env_id!r}")
        registered = algorithm(self.algorithm)
        if self.policy not in registered.policies:
            raise ValueError(f"policy: {self.algorithm} on these envs takes {list(registered.policies)}, "
                             f"got {self.policy!r}")
        if not isinstance(self.env, dict):
            raise ValueError(f"env must be a mapping of env config keys, got {self.env!r}")
        if not isinstance(self.hyperparameters, dict):
            raise ValueError(f"hyperparameters must be a mapping, got {self.hyperparameters!r}")
        check_train_env(self.env, self.train_env)
        if self.activation not in ACTIVATIONS:
            raise ValueError(f"activation must be one of {ACTIVATIONS}, got {self.activation!r}")
        object.__setattr__(self, "net_arch", check_net_arch(self.net_arch))
        if self.log_std_init is not None:
            check_real("log_std_init", self.log_std_init, allowed="a finite number")
            if self.algorithm in ("TD3", "ARS"):
                raise ValueError(f"log_std_init applies to the stochastic policies of PPO and SAC, not {self.algorithm}")
        check_int("num_envs", self.num_envs, 1)
        check_int("timesteps", self.timesteps, 1)
        check_int("seed", self.seed, 0)
        check_int("checkpoint_frequency", self.checkpoint_frequency, 1)
        check_real("checkpoint_minutes", self.checkpoint_minutes, 0.0, open_min=True)
        check_int("torch_threads", self.torch_threads, 1)
        cpus = usable_cpus()
        if self.torch_threads > cpus:
            raise ValueError(f"torch_threads must be an integer from 1 to the {cpus} CPUs this process may use "
                             f"(more threads than CPUs only contend for them), got {self.torch_threads}")
        if not (self.algorithm == "ARS" and self.policy == "LinearPolicy"):  # a linear policy has no layers
            check_network_memory(self.algorithm, self.net_arch, 1, 1, self.hyperparameters,
                                 "counting the hidden layers alone")
        check_hyperparameters(self.algorithm, self.hyperparameters)
        if self.algorithm == "ARS":
            h = self.hyperparameters
            check_ars_width(self.num_envs, int(h.get("n_delta", 8)), int(h.get("n_eval_episodes", 1)))
        if self.policy_base is not None:
            from suspension_env.controllers.residual import check_base

            check_base(self.policy_base)
        if self.policy_base_kwargs is not None:
            if self.policy_base is None:
                raise ValueError("policy_base_kwargs needs a policy_base (the controller they build)")
            check_controller_kwargs("policy_base_kwargs", self.policy_base, self.policy_base_kwargs)
        if not isinstance(self.reward_over_base, bool):
            raise ValueError(f"reward_over_base must be true or false, got {self.reward_over_base!r}")
        check_int("critic_warmup", self.critic_warmup, 0)
        if self.action_noise is not None:
            check_real("action_noise", self.action_noise, 0.0, open_min=True)
            if self.algorithm != "TD3":
                raise ValueError(f"action_noise (Gaussian exploration std) applies to TD3, not {self.algorithm}")
        check_int("num_env_runners", self.num_env_runners, 0)
        from suspension_env.evaluation.frames import check_frame_stack

        check_frame_stack(self.frame_stack)
        if self.frame_stack > 1 and self.policy_base is not None:
            raise ValueError(f"frame_stack: a residual policy (policy_base {self.policy_base!r}) observes one "
                             f"observation; frame_stack must be 1 with a policy_base, got {self.frame_stack}")
        if registered.engine == "rllib":
            unsupported = [k for k, v in (("policy_base", self.policy_base), ("log_std_init", self.log_std_init),
                                          ("train_env", self.train_env or None),
                                          ("critic_warmup", self.critic_warmup or None),
                                          ("frame_stack", self.frame_stack if self.frame_stack > 1 else None))
                           if v is not None]
            if unsupported:
                raise ValueError(f"{unsupported[0]} is an SB3 option; {self.algorithm} does not take it")
        elif self.num_env_runners:
            raise ValueError(f"num_env_runners applies to the RLlib engine (rllib_ppo), not {self.algorithm}")
        if self.reward_over_base and self.policy_base is None:
            raise ValueError("reward_over_base needs a policy_base (the controller whose reward is subtracted)")
        if self.imitation is not None:
            self._check_imitation(self.imitation)

    def _check_imitation(self, im: ImitationConfig) -> None:
        if not isinstance(im, ImitationConfig):
            raise ValueError(f"imitation must be a mapping of imitation keys, got {im!r}")
        if self.algorithm != "PPO":
            raise ValueError(f"imitation: the student is PPO's policy; algorithm must be PPO, got {self.algorithm!r}")
        if self.policy_base is not None:
            raise ValueError(f"imitation: the student is a plain policy; policy_base must be null, got "
                             f"{self.policy_base!r}")
        if im.samples % self.num_envs:
            raise ValueError(f"imitation.samples must be a multiple of num_envs ({self.num_envs}), got {im.samples}")
        if self.timesteps < im.total_samples:
            raise ValueError(f"timesteps counts the imitation's environment steps too: it must be at least "
                             f"imitation.iterations x imitation.samples = {im.total_samples} (more is PPO "
                             f"fine-tuning), got {self.timesteps}")

    def to_dict(self) -> dict[str, Any]:
        out = dataclasses.asdict(self)
        out["net_arch"] = list(self.net_arch)
        out["eval"]["final_policies"] = list(self.eval.final_policies)
        return out


#: the env keys (``gym.make``'s) that are not env config keys
_ENV_ARGUMENTS = ("config", "max_episode_steps")
#: env config keys a ``train_env`` may not set, and why
_TRAIN_ENV_FIXED = {"observation": "the policy observes in training what the evaluations show it (set it in env:)"}


def merged_env(env: dict[str, Any], train_env: dict[str, Any]) -> dict[str, Any]:
    """The training envs' keyword arguments: ``env`` with ``train_env`` merged over it (a section given as a
    mapping on both sides, such as ``road``, key by key; anything else replaced)."""
    out = dict(env)
    for key, value in train_env.items():
        base = out.get(key)
        out[key] = {**base, **value} if isinstance(base, dict) and isinstance(value, dict) else value
    return out


def check_train_env(env: dict[str, Any], train_env: Any) -> dict[str, Any]:
    """``train_env``: a mapping of env config keys (not ``observation``) whose merge over ``env``
    (:func:`merged_env`) is a valid env config. ``TypeError`` / ``ValueError`` naming ``train_env`` and the key;
    an error of ``env`` itself names ``env``."""
    from suspension_env.envs.config import EnvConfig, env_config
    from suspension_env.validation import check_choice

    if not isinstance(train_env, dict):
        raise TypeError(f"train_env must be a mapping of env config keys merged over env: for the training envs "
                        f"only, e.g. {{road: {{synthesis: bank}}}}, got {type(train_env).__name__} {train_env!r}")
    if not train_env:
        return train_env
    allowed = [f.name for f in dataclasses.fields(EnvConfig) if f.name not in _TRAIN_ENV_FIXED]
    for key in train_env:
        if key in _TRAIN_ENV_FIXED:
            raise ValueError(f"train_env.{key}: a training-only {key} is refused: {_TRAIN_ENV_FIXED[key]}")
        check_choice(f"train_env: the key {key!r}", key, allowed)

    def build(kwargs: dict[str, Any], name: str) -> None:
        rest = {k: v for k, v in kwargs.items() if k not in _ENV_ARGUMENTS}
        try:
            env_config(kwargs.get("config"), **rest)
        except (TypeError, ValueError) as exc:
            raise type(exc)(f"{name}: {exc}") from None

    build(env, "env")
    build(merged_env(env, train_env), "train_env (merged over env)")
    return train_env


def check_hyperparameters(name: str, hyper: dict[str, Any]) -> None:
    """Reject hyperparameters the algorithm does not take (:meth:`Algorithm.hyperparameter_names`), or that the
    config sets elsewhere (:data:`~suspension_env.agents.algorithms.RESERVED`)."""
    valid = algorithm(name).hyperparameter_names()
    bad = sorted(set(hyper) - valid)
    if bad:
        raise ValueError(f"hyperparameters: unknown key(s) {bad} for {name}; valid: {sorted(valid)}")
    for k, v in hyper.items():
        if isinstance(v, str) and k not in ("target_policy_noise", "train_freq"):
            raise ValueError(f"hyperparameters.{k} must be a number, list or bool (no strings are evaluated), got {v!r}")
        if k in _INTEGERS:
            check_int(f"hyperparameters.{k}", v, _INTEGERS[k])
        elif k in _REALS and not (v is None and k in ("target_kl", "clip_range_vf")):
            lo, hi, closed_low = _REALS[k]
            check_real(f"hyperparameters.{k}", v, lo, hi, open_min=not closed_low)


#: integer hyperparameters and their least value (SB3 asserts these deep inside the constructor otherwise)
_INTEGERS: dict[str, int] = {"n_steps": 2, "batch_size": 2, "n_epochs": 1, "buffer_size": 1, "learning_starts": 0,
                             "policy_delay": 1, "target_update_interval": 1, "n_delta": 1, "n_top": 1,
                             "n_eval_episodes": 1, "stats_window_size": 1}
#: real hyperparameters: (low, high (None: unbounded), low included)
_REALS: dict[str, tuple[float, float | None, bool]] = {
    "learning_rate": (0.0, None, False), "gamma": (0.0, 1.0, False), "gae_lambda": (0.0, 1.0, True),
    "clip_range": (0.0, None, False), "clip_range_vf": (0.0, None, False), "vf_coef": (0.0, None, True),
    "max_grad_norm": (0.0, None, False), "target_kl": (0.0, None, False), "tau": (0.0, 1.0, False),
    "delta_std": (0.0, None, False), "target_noise_clip": (0.0, None, True),
}


def check_ars_width(num_envs: int, n_delta: int, n_eval_episodes: int) -> None:
    """``num_envs`` must divide the jobs of an iteration, ``2 n_delta n_eval_episodes`` (one round each)."""
    jobs = 2 * n_delta * n_eval_episodes
    if jobs % num_envs:
        divisors = [d for d in range(1, jobs + 1) if jobs % d == 0]
        raise ValueError(f"num_envs: ARS runs its 2 x n_delta x n_eval_episodes = {jobs} candidate episodes "
                         f"num_envs at a time; num_envs must divide {jobs} (one of {divisors}), got {num_envs}")


def train_config(source: str | Path | dict[str, Any] | TrainConfig | None = None, **overrides: Any) -> TrainConfig:
    """A validated :class:`TrainConfig` from a YAML path, a shipped config name, a mapping or a config."""
    if source is None:
        data: dict[str, Any] = {}
    elif isinstance(source, TrainConfig):
        data = source.to_dict()
    elif isinstance(source, dict):
        data = dict(source)
    else:
        data = load_mapping(source, CONFIG_DIR, "training config")
    data.update({k: v for k, v in overrides.items() if v is not None})
    valid = [f.name for f in dataclasses.fields(TrainConfig)]
    bad = sorted(set(data) - set(valid))
    if bad:
        raise ValueError(f"unknown training config key(s) {bad}; valid keys: {valid}")
    if "normalize" in data:
        data["normalize"] = build_section(NormalizeConfig, data["normalize"], "normalize")
    if "eval" in data:
        data["eval"] = build_section(EvalConfig, data["eval"], "eval")
    if data.get("imitation") is not None:
        data["imitation"] = build_section(ImitationConfig, data["imitation"], "imitation")
    if "net_arch" in data and isinstance(data["net_arch"], list):
        data["net_arch"] = tuple(data["net_arch"])
    try:
        return TrainConfig(**data)
    except TypeError as exc:
        raise ValueError(f"training config: {exc}") from None
