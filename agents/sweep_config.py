"""A sweep's configuration (``configs/sweeps/*.yaml``): a base training config, a search space over any of
its keys, the metric, the search algorithm and scheduler, and the resources of a trial.

Example::

    base: quarter_active                  # a training config: a name in configs/train or a YAML path
    set: {eval.frequency: 20000}          # optional: dotted keys fixed on the base for every trial
    timesteps: 200000                     # every trial's budget (optional: the base config's)
    search_space:                         # dotted training-config keys
      hyperparameters.learning_rate: {loguniform: [1.0e-4, 1.0e-3]}
      hyperparameters.ent_coef: {uniform: [0.0, 0.01]}
      net_arch: {choice: [[64, 64], [128, 128]]}
      seed: {grid: [0, 1, 2]}             # every configuration is trained on each seed
    metric: eval_return                   # the periodic evaluation's mean return (the config's evaluation seeds)
    mode: max
    search: optuna                        # random | optuna (ray.tune.search.optuna.OptunaSearch)
    scheduler: {asha: {grace_period: 2, reduction_factor: 2}}   # optional early stopping, in evaluations
    num_samples: 8                        # configurations drawn (x the grid's size in trials)
    max_concurrent: 2
    cpus_per_trial: 1
    max_failures: 2                       # retries of a trial whose worker died, from its last checkpoint

Validated before anything runs: an unknown key, a malformed dimension or a search-space key that the
training config does not have is an error that names it, and every point of the space is validated as a
training config and its env (:func:`check_space`): each ``choice`` and ``grid`` value, both ends of
``randint``, and for ``uniform``/``loguniform`` both bounds and a value between them, as the real numbers
Tune draws (an integer key refuses them: sweep it with ``randint`` or ``choice``); then every combination
of those points, when there are at most :data:`MAX_COMBINATIONS`.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from suspension_env.config_files import load_mapping
from suspension_env.resources import data_dir
from suspension_env.validation import check_int, check_real

from .config import CONFIG_DIR, TrainConfig, merged_env, train_config

SWEEP_DIR = data_dir("configs", "sweeps")
DISTRIBUTIONS: tuple[str, ...] = ("choice", "uniform", "loguniform", "randint", "grid")
METRICS: tuple[str, ...] = ("eval_return", "best_eval_return")
SEARCHES: tuple[str, ...] = ("random", "optuna")
SECTIONS: frozenset[str] = frozenset({"hyperparameters", "env", "normalize", "eval"})  # keys taking a sub-key


@dataclass(frozen=True)
class Dimension:
    """One swept key: its distribution and arguments (``grid``/``choice``: the values; others: [low, high])."""

    key: str
    kind: str
    values: tuple[Any, ...]

    def points(self) -> list[Any]:
        """The values validation tries: every ``choice``/``grid`` value; ``randint``'s two ends; the bounds of
        ``uniform``/``loguniform`` and a value between them, as the floats Tune draws."""
        if self.kind in ("choice", "grid"):
            return list(self.values)
        low, high = self.values
        if self.kind == "randint":
            return [int(low), int(high)]
        if self.kind == "uniform":
            inner = low + 0.382 * (high - low)
        else:
            inner = math.exp(math.log(low) + 0.382 * (math.log(high) - math.log(low)))
        return [float(low), float(high), float(inner)]

    def first(self) -> Any:
        """A value the dimension can draw (as Tune draws it: a float for ``uniform``/``loguniform``)."""
        return self.points()[0]


@dataclass(frozen=True)
class Scheduler:
    """ASHA early stopping (``ray.tune.schedulers.ASHAScheduler``); time is counted in periodic evaluations."""

    grace_period: int = 1
    reduction_factor: float = 2.0
    max_t: int = 100


@dataclass(frozen=True)
class SweepConfig:
    base: dict[str, Any]  # the base training config, as a mapping
    base_name: str  # where it came from (a name or a path)
    dimensions: tuple[Dimension, ...]
    metric: str = "eval_return"
    mode: str = "max"
    search: str = "random"
    scheduler: Scheduler | None = None
    num_samples: int = 1
    max_concurrent: int = 1
    cpus_per_trial: int = 1
    max_failures: int = 2
    timesteps: int | None = None
    fixed: dict[str, Any] | None = None  # the ``set`` keys, already applied to ``base`` (None: no set)
    notes: tuple[str, ...] = field(default=())  # what the loader adjusted, said to the user

    @property
    def grid(self) -> Dimension | None:
        grids = [d for d in self.dimensions if d.kind == "grid"]
        return grids[0] if grids else None

    def trial_config(self, values: dict[str, Any]) -> TrainConfig:
        """The training config of one trial: the base with ``values`` (dotted keys) applied."""
        data = copy.deepcopy(self.base)
        for key, value in values.items():
            set_dotted(data, key, value)
        if self.timesteps is not None:
            data["timesteps"] = self.timesteps
        return train_config(data)


def set_dotted(data: dict[str, Any], key: str, value: Any) -> None:
    """``data[a][b] = value`` for ``key`` "a.b" (sections are created as needed)."""
    *path, last = key.split(".")
    node = data
    for part in path:
        nxt = node.setdefault(part, {})
        if not isinstance(nxt, dict):
            raise ValueError(f"search_space.{key}: {part!r} is not a section of the training config")
        node = nxt
    node[last] = list(value) if isinstance(value, tuple) else value


def check_key(name: str, key: str) -> None:
    """A dotted training-config key of ``search_space`` or ``set`` (``name``: how the error names it): a field
    of the training config, one key deep in a section (``hyperparameters.learning_rate``), else ``ValueError``."""
    top = key.split(".")[0]
    valid = [f.name for f in dataclasses.fields(TrainConfig)]
    if top not in valid:
        raise ValueError(f"{name}: {top!r} is not a training config key; valid keys: {valid}")
    if top in SECTIONS and "." not in key:
        raise ValueError(f"{name}: {top!r} is a section; give one of its keys ({top}.<key>)")
    if top not in SECTIONS and "." in key:
        raise ValueError(f"{name}: {top!r} has no sub-keys")


def dimension(key: str, spec: Any) -> Dimension:
    """A search-space entry ``{kind: args}``, checked."""
    name = f"search_space.{key}"
    check_key(name, key)
    if not isinstance(spec, dict) or len(spec) != 1:
        raise ValueError(f"{name} must be a mapping with one of {list(DISTRIBUTIONS)}, got {spec!r}")
    (kind, args), = spec.items()
    if kind not in DISTRIBUTIONS:
        raise ValueError(f"{name}: unknown distribution {kind!r}; allowed: {list(DISTRIBUTIONS)}")
    if not isinstance(args, list) or not args:
        raise ValueError(f"{name}.{kind} must be a non-empty list, got {args!r}")
    if kind in ("uniform", "loguniform", "randint"):
        shape = f"{name}.{kind} must be [low, high] with low < high, got {args!r}"
        if len(args) != 2:
            raise ValueError(shape)
        for i, end in enumerate(("low", "high")):
            check_real(f"{name}.{kind}[{i}]", args[i], allowed=f"a finite number (the {end} bound)")
        if not args[0] < args[1]:
            raise ValueError(shape)
        if kind == "loguniform" and args[0] <= 0:
            raise ValueError(f"{name}.loguniform needs low > 0, got {args!r}")
        if kind == "randint" and not all(isinstance(a, int) for a in args):
            raise ValueError(f"{name}.randint needs integer bounds, got {args!r}")
    values = tuple(tuple(v) if isinstance(v, list) else v for v in args)
    return Dimension(key, kind, values)


_KEYS = ("base", "set", "timesteps", "search_space", "metric", "mode", "search", "scheduler", "num_samples",
         "max_concurrent", "cpus_per_trial", "max_failures")


def sweep_config(source: str | Path | dict[str, Any], timesteps: int | None = None,
                 num_samples: int | None = None, max_concurrent: int | None = None) -> SweepConfig:
    """A validated :class:`SweepConfig` from a YAML path, a name in ``configs/sweeps`` or a mapping; the
    flags of ``suspension-env sweep`` override their keys."""
    data = dict(source) if isinstance(source, dict) else load_mapping(source, SWEEP_DIR, "sweep config")
    unknown = sorted(set(data) - set(_KEYS))
    if unknown:
        raise ValueError(f"unknown sweep config key(s) {unknown}; valid keys: {list(_KEYS)}")
    if "base" not in data or not isinstance(data["base"], str):
        raise ValueError(f"base must name a training config (a name in configs/train or a YAML path), got "
                         f"{data.get('base')!r}")
    base_name = data["base"]
    base = load_mapping(base_name, CONFIG_DIR, "training config (sweep base)")
    space = data.get("search_space")
    if not isinstance(space, dict) or not space:
        raise ValueError(f"search_space must be a mapping of training-config keys to distributions, got {space!r}")
    dims = tuple(dimension(str(k), v) for k, v in space.items())
    fixed = data.get("set")
    if fixed is not None:
        if not isinstance(fixed, dict):
            raise TypeError(f"set must be a mapping of dotted training-config keys to values, got "
                            f"{type(fixed).__name__} {fixed!r}")
        for key, value in fixed.items():
            check_key(f"set.{key}", str(key))
            if str(key) in space:
                raise ValueError(f"set.{key}: the key is also in search_space; fix it or sweep it, not both")
            set_dotted(base, str(key), value)
    grids = [d.key for d in dims if d.kind == "grid"]
    search = data.get("search", "random")
    if search not in SEARCHES:
        raise ValueError(f"search must be one of {list(SEARCHES)}, got {search!r}")
    if len(grids) > 1:
        raise ValueError(f"search_space: one grid dimension at most (the seeds, say), got {grids}")
    metric = data.get("metric", "eval_return")
    if metric not in METRICS:
        raise ValueError(f"metric must be one of {list(METRICS)}, got {metric!r}")
    mode = data.get("mode", "max")
    if mode not in ("max", "min"):
        raise ValueError(f"mode must be max or min, got {mode!r}")
    scheduler = None
    if data.get("scheduler") is not None:
        sch = data["scheduler"]
        if not isinstance(sch, dict) or set(sch) != {"asha"} or not isinstance(sch["asha"], (dict, type(None))):
            raise ValueError(f"scheduler must be {{asha: {{grace_period, reduction_factor, max_t}}}} or absent, "
                             f"got {sch!r}")
        args = sch["asha"] or {}
        bad = sorted(set(args) - {"grace_period", "reduction_factor", "max_t"})
        if bad:
            raise ValueError(f"unknown key(s) {['scheduler.asha.' + b for b in bad]}; valid: grace_period, "
                             "reduction_factor, max_t")
        scheduler = Scheduler(**args)
        check_int("scheduler.asha.grace_period", scheduler.grace_period, 1)
        check_int("scheduler.asha.max_t", scheduler.max_t, scheduler.grace_period)
        check_real("scheduler.asha.reduction_factor", scheduler.reduction_factor, 1.0, open_min=True)
    given = {"timesteps": timesteps, "num_samples": num_samples, "max_concurrent": max_concurrent}
    merged = {k: (given[k] if given.get(k) is not None else data.get(k)) for k in given}
    cfg = SweepConfig(
        base=base, base_name=base_name, fixed=dict(fixed) if fixed else None, dimensions=dims, metric=metric,
        mode=mode, search=search,
        scheduler=scheduler,
        num_samples=check_int("num_samples", merged["num_samples"] if merged["num_samples"] is not None else 1, 1),
        max_concurrent=check_int("max_concurrent", merged["max_concurrent"] if merged["max_concurrent"] is not None
                            else 1, 1),
        cpus_per_trial=check_int("cpus_per_trial", data.get("cpus_per_trial", 1), 1),
        max_failures=check_int("max_failures", data.get("max_failures", 2), 0),
        timesteps=None if merged["timesteps"] is None else check_int("timesteps", merged["timesteps"], 1),
    )
    trial = check_space(cfg)
    notes = []
    if cfg.timesteps is not None and trial.eval.frequency > cfg.timesteps:
        # a trial reports to Tune at its periodic evaluations: at least one must happen within the budget
        base = copy.deepcopy(cfg.base)
        base.setdefault("eval", {})["frequency"] = cfg.timesteps
        base["checkpoint_frequency"] = min(trial.checkpoint_frequency, cfg.timesteps)
        notes.append(f"eval.frequency {trial.eval.frequency} and checkpoint_frequency {trial.checkpoint_frequency} "
                     f"are above --timesteps {cfg.timesteps}: both set to at most {cfg.timesteps} for this sweep")
        cfg = dataclasses.replace(cfg, base=base)
    return dataclasses.replace(cfg, notes=tuple(notes))


#: the most combinations of the points :func:`check_space` tries (beyond: each dimension with the others first)
MAX_COMBINATIONS = 256


def _env_checker() -> Any:
    """``check(cfg)``: the config's env is built once per distinct (env id, env section) and closed."""
    seen: set[str] = set()

    def check(cfg: TrainConfig) -> None:
        import json

        import gymnasium as gym

        key = json.dumps([cfg.env_id, cfg.env, cfg.train_env], sort_keys=True, default=str)
        if key in seen:
            return
        for name, kwargs in (("env", cfg.env), ("train_env", merged_env(cfg.env, cfg.train_env) if cfg.train_env else None)):
            if kwargs is None:
                continue
            try:
                gym.make(cfg.env_id, **kwargs).close()
            except TypeError as exc:  # a wrong type the env config's checks did not name
                raise ValueError(f"{name}: {exc}") from None
        seen.add(key)

    return check


def _point(cfg: SweepConfig, values: dict[str, Any], check_env: Any) -> TrainConfig:
    trial = cfg.trial_config(values)
    check_env(trial)
    if trial.algorithm == "rllib_ppo":
        raise ValueError("sweeps run the SB3 engine; rllib_ppo is not supported (RLlib's own Tune integration "
                         "would be the way)")
    return trial


def check_space(cfg: SweepConfig) -> TrainConfig:
    """Validate the base, then every point of each dimension (:meth:`Dimension.points`) on the base, then the
    combinations of the points (each dimension's points with the others at their first, when there are
    more than :data:`MAX_COMBINATIONS`), each as a training config and its env; an error names the key and
    the value. Returns the training config of the space's first point."""
    import itertools

    check_env = _env_checker()
    try:
        _point(cfg, {}, check_env)
    except ValueError as exc:
        raise ValueError(f"base ({cfg.base_name}{f' with set {cfg.fixed}' if cfg.fixed else ''}): {exc}") from None
    for d in cfg.dimensions:
        for value in d.points():
            try:
                _point(cfg, {d.key: value}, check_env)
            except ValueError as exc:
                raise ValueError(_refusal(cfg, d, value, exc, check_env)) from None
    first = {d.key: d.first() for d in cfg.dimensions}
    grid = [d.points() for d in cfg.dimensions]
    if math.prod(len(g) for g in grid) <= MAX_COMBINATIONS:
        combos = [dict(zip(first, c, strict=True)) for c in itertools.product(*grid)]
    else:
        combos = [{**first, d.key: v} for d in cfg.dimensions for v in d.points()]
    trial = None
    for values in combos:
        try:
            point = _point(cfg, values, check_env)
        except ValueError as exc:
            shown = ", ".join(f"search_space.{k}={v!r}" for k, v in values.items())
            raise ValueError(f"the combination {shown} is refused: {exc}") from None
        if values == first:
            trial = point
    return trial if trial is not None else _point(cfg, first, check_env)


def _refusal(cfg: SweepConfig, d: Dimension, value: Any, exc: ValueError, check_env: Any) -> str:
    name = f"search_space.{d.key}"
    shown = list(value) if isinstance(value, tuple) else value
    if d.kind in ("uniform", "loguniform"):
        try:
            if not float(value).is_integer():
                raise ValueError
            _point(cfg, {d.key: int(value)}, check_env)
        except ValueError:
            pass
        else:  # the integer passes, the same number as a float does not: the key takes integers
            return (f"{name}: {d.kind} draws real numbers (here {value!r}), which {d.key} refuses ({exc}); sweep "
                    f"an integer key with randint or choice")
        which = {0: "low bound", 1: "high bound"}.get(d.points().index(value), "value")
        return f"{name}: {d.kind} {which} {value!r} is refused: {exc}"
    return f"{name}: {d.kind} value {shown!r} is refused: {exc}"
