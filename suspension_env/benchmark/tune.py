"""``tune``: a classical controller tuned for a task's own return on training episodes, with Optuna.

The objective is the task's return (the env's reward, summed over the episode), averaged over ``episodes``
training episodes seeded ``first_seed, first_seed + 1, ...``: the same episodes for every trial (common random
numbers, so the objective is deterministic and two designs differ by their own merit, not by their roads).
The tuning seeds must stay out of every task's held-out episodes (:func:`~suspension_env.tasks.check_not_heldout`);
the default block starts at :data:`TUNING_SEED`. The sampler is Optuna's TPE, seeded, multivariate; the first
trial is the textbook design (the constructor's defaults), so the tuned design is never worse than it on the
tuning episodes; a controller built around a base LQR (:data:`INHERITS`) tries next its textbook design around
the task's shipped tuned base. The space of each controller is :data:`~.spaces.TUNING_SPACES`.

Why Optuna: the field's standard for hyperparameter search (RL Zoo and Ray Tune use it), seeded and
reproducible, with categorical and log-scale parameters in one space; TPE needs no gradient and tolerates the
few failed designs (an LQR whose weights admit no stabilizing solution is a failed trial, not a crash).
"""

from __future__ import annotations

import csv
import datetime as _dt
import fcntl
import hashlib
import inspect
import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..config_files import safe_load
from ..controllers import CONTROLLERS
from ..extras import require_extra
from ..tasks import TaskSpec, check_not_heldout, get_task
from ..tasks.references import reference_file, tuned_kwargs
from ..validation import check_choice, check_int, check_real
from .designs import DesignBatch
from .spaces import Param, space_for, textbook_point, to_kwargs

#: the first seed of the default tuning episodes (training seeds: far from every held-out block, 9 000 000 on)
TUNING_SEED = 1_000_000
TUNING_EPISODES = 64
TUNING_TRIALS = 60
MAX_TRIALS = 2000
#: the most rounds of coordinate steps after the TPE trials (:func:`tune`'s ``polish``); the polish stops before,
#: when a round at the smallest step finds nothing better
POLISH_ROUNDS = 80
#: the first and the smallest polish step (a factor 1.2 and 1.025 on a log scale; 5 % and 0.6 % of a linear range)
POLISH_STEP = 0.2
POLISH_MIN_STEP = 0.025
#: what a polish round keeps (:func:`tune`'s ``polish_moves``): the round's best step, or every parameter's in turn
POLISH_MOVES = ("best", "every")
#: the largest gain tolerance of a polish round (:func:`tune`'s ``polish_tol``, relative to the return)
POLISH_TOL_MAX = 0.01


@dataclass
class TuneResult:
    """One controller tuned for one task."""

    task: TaskSpec
    controller: str
    kwargs: dict[str, Any]
    tuned_return: float
    textbook_return: float
    values: list[float]
    params: list[dict[str, Any]]
    episodes: int
    first_seed: int
    seed: int
    trials: int
    tuned_returns: np.ndarray = field(default_factory=lambda: np.zeros(0))
    textbook_returns: np.ndarray = field(default_factory=lambda: np.zeros(0))
    files: dict[str, Path] = field(default_factory=dict)
    #: the base controller whose tuned design weights this one took, searching nothing itself (:func:`inherit`)
    inherited: str | None = None
    #: the most polish rounds allowed, the rounds run, and whether the polish ended at its smallest step (converged)
    polish: int = POLISH_ROUNDS
    polish_rounds: int = 0
    converged: bool = False
    #: what each polish round kept (:data:`POLISH_MOVES`), and the relative gain a round had to exceed to pay
    polish_moves: str = "best"
    polish_tol: float = 0.0
    #: ``--from-shipped``: the design shipped before, enqueued as a trial (the command regenerates this record from it)
    started_from: dict[str, Any] | None = None
    #: ``--fix``: parameters held at these values, not searched
    fixed: dict[str, Any] = field(default_factory=dict)

    @property
    def best_so_far(self) -> list[float]:
        out, best = [], -math.inf
        for v in self.values:
            best = max(best, v) if math.isfinite(v) else best
            out.append(best)
        return out

    def command(self) -> str:
        if self.inherited:
            return (f"suspension-env tune --task {self.task.id} --controller {self.controller} --inherit "
                    f"--episodes {self.episodes} --tuning-seed {self.first_seed} --ship")
        polish = f" --polish {self.polish}" if self.polish != POLISH_ROUNDS else ""
        polish += f" --polish-moves {self.polish_moves}" if self.polish_moves != "best" else ""
        polish += f" --polish-tol {self.polish_tol:g}" if self.polish_tol else ""
        polish += " --from-shipped" if self.started_from is not None else ""
        polish += "".join(f" --fix {k}={v}" for k, v in self.fixed.items())
        return (f"suspension-env tune --task {self.task.id} --controller {self.controller} --trials {self.trials} "
                f"--episodes {self.episodes} --tuning-seed {self.first_seed} --seed {self.seed}{polish} --ship")

    def record(self) -> dict[str, Any]:
        """What the reference file keeps of it."""
        return {
            "kwargs": _plain(self.kwargs),
            "tuning_return": round(self.tuned_return, 3),
            "textbook_return": round(self.textbook_return, 3),
            "tuning_episodes": {"first_seed": self.first_seed, "episodes": self.episodes},
            "sampler": {"name": "optuna.samplers.TPESampler", "seed": self.seed, "multivariate": True},
            "trials": self.trials,
            **({} if self.inherited else {"polish": {"rounds": self.polish_rounds, "converged": self.converged,
                                                    "moves": self.polish_moves, "tol": self.polish_tol}}),
            **({"inherited": f"the base {self.inherited}'s tuned design weights; the other parameters are the "
                             "defaults, not searched"} if self.inherited else {}),
            **({"started_from": _plain(self.started_from)} if self.started_from is not None else {}),
            **({"fixed": _plain(self.fixed)} if self.fixed else {}),
            "command": self.command(),
            "date": _dt.date.today().isoformat(),
        }


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (float, np.floating)):
        return float(f"{float(value):.6g}")
    if isinstance(value, np.integer):
        return int(value)
    return value


def _defaults(name: str) -> dict[str, Any]:
    """The constructor's defaults, those a subclass passes on through ``**kwargs`` (its parents') included."""
    cls = CONTROLLERS[name]
    out: dict[str, Any] = {}
    for c in reversed(cls.__mro__):
        if "__init__" in vars(c):
            out |= {k: p.default for k, p in inspect.signature(vars(c)["__init__"]).parameters.items()
                    if p.default is not inspect.Parameter.empty}
    if "passive_share" in out and out["passive_share"] is None:
        out["passive_share"] = getattr(cls, "passive_share", None)
    return out


def _suggest(trial: Any, p: Param) -> Any:
    if p.choices is not None:
        return trial.suggest_categorical(p.name, list(p.choices))
    if p.integer:
        return trial.suggest_int(p.name, int(p.low), int(p.high), log=p.log)  # type: ignore[arg-type]
    return trial.suggest_float(p.name, float(p.low), float(p.high), log=p.log)  # type: ignore[arg-type]


def _neighbours(point: dict[str, Any], space: tuple[Param, ...], step: float) -> list[dict[str, Any]]:
    """The coordinate variants of ``point`` inside ``space``: each number up and down by ``step`` (a factor
    ``1 + step`` on a log scale, at least 1 for an integer there; ``step / 4`` of the range on a linear one, 1 for
    an integer), stopped at the parameter's bounds (so a bound itself is tried; below the lower bound of a
    parameter that may be off, ``Param.zero``, zero), and each other choice."""
    out: list[dict[str, Any]] = []
    for p in space:
        if p.name not in point:
            continue
        v = point[p.name]
        if p.choices is not None:
            cands = [c for c in p.choices if c != v]
        elif p.integer and p.log:  # a factor 1 + step, at least one either way (samples: 9 -> 8, 11)
            cands = [min(v - 1, round(v / (1 + step))), max(v + 1, round(v * (1 + step)))] if step >= 0.2 else []
        elif p.integer:
            cands = [v - 1, v + 1] if step >= 0.2 else []
        elif p.log and v == 0:  # off: back into the range at its lower bound
            cands = [p.low]
        elif p.log:
            cands = [v * (1 + step), v / (1 + step)]
            if p.zero and v == p.low:
                cands[1] = 0.0  # below the range's lower bound: off
        else:
            d = step / 4 * (float(p.high) - float(p.low))  # type: ignore[arg-type]
            cands = [v + d, v - d]
        for c in cands:
            if p.choices is None:
                c = c if (p.zero and c == 0) else min(max(c, p.low), p.high)  # type: ignore[type-var]
                if c == v:
                    continue
            out.append({**point, p.name: c})
    return out


def tune(task: str | TaskSpec, controller: str, trials: int = TUNING_TRIALS, episodes: int = TUNING_EPISODES,
         first_seed: int = TUNING_SEED, seed: int = 0, out: str | Path | None = None,
         progress: bool = False, polish: int = POLISH_ROUNDS, polish_moves: str = "best",
         polish_tol: float = 0.0, from_shipped: bool = False, fixed: dict[str, Any] | None = None) -> TuneResult:
    """Tune ``controller`` for ``task`` (see the module docstring); with ``out``, write ``tuning.csv``,
    ``convergence.png`` and ``reference.yaml`` there. After the TPE trials, at most ``polish`` rounds of
    coordinate steps around the best point (each parameter up and down by ``step``, stopping at its bounds: 20 %
    of a log-scale value, 5 % of a linear range, the next integer; the step halves when a round finds nothing
    better and doubles, up to its first size, when one does; the polish ends when a round at
    :data:`POLISH_MIN_STEP` finds nothing) settle it where no coordinate step does better on the tuning episodes.
    ``polish_moves`` says what a round keeps: ``"best"``, the best of the steps from the round's start (one move a
    round); ``"every"``, each parameter's best step in turn, the next parameter stepping from there (a coordinate
    sweep: as many moves a round as parameters, so fewer rounds where several parameters still gain).
    ``polish_tol`` is the gain a round must exceed, relative to the return's size, to count as paying (default 0:
    any gain); a round gaining less keeps its moves but halves the step, so the polish ends where the gains are
    below it rather than where they are zero (a sampling MPC's return keeps small gains at every step size).
    ``from_shipped``: the design the task ships for ``controller`` is an enqueued trial too (after the textbook
    and the inherited ones), so that a search with few trials polishes on from where the shipped one ended (a
    ValueError when none is shipped). ``fixed``: parameters of the space held at the given values, neither
    searched nor polished (a compute budget such as the sampling MPC's ``samples``: in expectation more is better,
    and a search over its noise cannot see by how much)."""
    step = POLISH_STEP
    polish = check_int("polish", polish, 0, 100)
    polish_moves = check_choice("polish_moves", polish_moves, POLISH_MOVES)
    polish_tol = check_real("polish_tol", polish_tol, minimum=0.0, maximum=POLISH_TOL_MAX)
    spec = task if isinstance(task, TaskSpec) else get_task(task)
    if controller not in CONTROLLERS:
        raise ValueError(f"--controller: unknown controller {controller!r}; the controllers are {sorted(CONTROLLERS)}")
    trials = check_int("--trials", trials, 1, MAX_TRIALS)
    episodes = check_int("--episodes", episodes, 2, 10_000)
    first_seed = check_int("--tuning-seed", first_seed, 0, 2**63 - 1)
    seed = check_int("--seed", seed, 0, 2**32 - 1)
    check_not_heldout("--tuning-seed", first_seed, episodes)
    require_extra("tune", "tune")
    import optuna  # noqa: PLC0415

    # the same episodes for every design; the designs of a polish round side by side in one env where the
    # controller allows it (benchmark.designs: each design's returns are those of its own rollout)
    batch = DesignBatch(spec, controller, episodes, first_seed)
    cfg = batch.env.unwrapped.config
    full_space = space_for(controller, cfg.actuator.mode == "semi_active")
    fixed = check_fixed(fixed or {}, full_space, controller)
    space = tuple(p for p in full_space if p.name not in fixed)  # what is searched

    def values_of(points: list[dict[str, Any]]) -> list[float | Exception]:
        """The mean tuning return of each design point, or what building or driving it raised."""
        out: list[float | Exception] = []
        for res in batch.returns([to_kwargs({**v, **fixed}, full_space, cfg.reward) for v in points]):
            value = res if isinstance(res, Exception) else float(np.mean(res))
            out.append(value if isinstance(value, Exception) or math.isfinite(value)
                       else ValueError(f"a non-finite return {value}"))
        return out

    def objective(trial: Any) -> float:
        (value,) = values_of([{p.name: _suggest(trial, p) for p in space}])
        if isinstance(value, Exception):
            raise value
        return value

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    sampler = optuna.samplers.TPESampler(seed=seed, multivariate=True, n_startup_trials=min(10, trials))
    study = optuna.create_study(direction="maximize", sampler=sampler)
    study.enqueue_trial(textbook_point(space, _defaults(controller)))
    start = _inherited_point(spec, controller, space, cfg.reward)
    if start is not None:  # the second trial: around the task's tuned base (its design weights)
        study.enqueue_trial(start)
    started_from = None
    if from_shipped:
        study.enqueue_trial(shipped_point(spec, controller, space, cfg.reward))
        started_from = tuned_kwargs(spec, controller)
    catch = (ValueError, np.linalg.LinAlgError)
    try:
        study.optimize(objective, n_trials=trials, catch=catch, show_progress_bar=progress)
        done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
        if not done:
            raise RuntimeError(f"tune: no trial of {controller} on {spec.id} completed (every design failed)")
        history = [(dict(t.params), float(t.value) if t.value is not None else math.nan) for t in study.trials]
        # the polish runs outside Optuna: it may try a parameter's "off" value (zero), which a log scale cannot hold
        best_params, best_value = dict(study.best_trial.params), float(study.best_value)
        rounds, converged = 0, False
        for _ in range(polish):  # coordinate steps around the best point (see the docstring)
            if not _neighbours(best_params, space, step):
                converged = True
                break
            rounds += 1
            before = best_value
            # "best": every variant is a step from the round's start, the best one is kept; "every": the parameters
            # in turn, each step from the point the previous parameters' kept moves reached (a coordinate sweep)
            groups = [space] if polish_moves == "best" else [(p,) for p in space]
            for group in groups:
                variants = _neighbours(best_params, group, step)
                for v, res in zip(variants, values_of(variants), strict=True):  # in order, as one by one
                    value = math.nan if isinstance(res, Exception) else res  # a failed design (catch's errors)
                    history.append((v, value))
                    if value > best_value:
                        best_params, best_value = v, value
            if best_value - before > polish_tol * abs(before):  # a step that pays is tried again, up to twice as far
                step = min(2 * step, POLISH_STEP)
            elif step <= POLISH_MIN_STEP:
                converged = True
                break
            else:
                step /= 2
        kwargs = _plain(to_kwargs({**best_params, **fixed}, full_space, cfg.reward))
        pair = batch.returns([kwargs, {}])
        for design in pair:
            if isinstance(design, Exception):
                raise design
        tuned, textbook = (np.asarray(design) for design in pair)
    finally:
        batch.close()
    result = TuneResult(spec, controller, kwargs, float(tuned.mean()), float(textbook.mean()), [v for _, v in history],
                        [p for p, _ in history], episodes, first_seed, seed, trials, tuned, textbook,
                        polish=polish, polish_rounds=rounds, converged=converged, polish_moves=polish_moves,
                        polish_tol=polish_tol, started_from=started_from, fixed=dict(fixed))
    if out is not None:
        result.files = write_tuning(result, Path(out))
    return result


#: controllers built around a base LQR whose searched design weights they inherit (``tune --inherit``)
INHERITS: dict[str, tuple[str, str]] = {"mpc": ("lqr", "lqr_reward"), "mpc_rt": ("lqr", "lqr_reward"),
                                         "mpc_preview": ("lqr_preview", "lqr_reward")}


def _tuned_base(spec: TaskSpec, controller: str) -> tuple[str, dict[str, float] | None]:
    """The keyword argument that takes the base LQR's design weights (:data:`INHERITS`), and the weights of the
    task's shipped tuned base (None when it is not shipped)."""
    from ..tasks.references import tuned_kwargs  # noqa: PLC0415

    base, key = INHERITS[controller]
    tuned = tuned_kwargs(spec, base)
    return key, (dict(tuned["reward"]) if tuned is not None and "reward" in tuned else None)


def check_fixed(fixed: dict[str, Any], space: tuple[Param, ...], controller: str) -> dict[str, Any]:
    """``--fix NAME=VALUE``: each name a parameter of ``controller``'s space, each value inside it (an integer
    for an integer parameter, one of the choices of a categorical one), else a ValueError naming the flag; at least
    one parameter must be left to search."""
    params = {p.name: p for p in space}
    out: dict[str, Any] = {}
    for name, value in fixed.items():
        p = params.get(name)
        if p is None:
            raise ValueError(f"--fix: {controller} has no tuning parameter {name!r}; its parameters: {sorted(params)}")
        if p.choices is not None:
            if value not in p.choices:
                raise ValueError(f"--fix {name}: must be one of {list(p.choices)}, got {value!r}")
        else:
            if isinstance(value, bool) or not isinstance(value, (int, float)) or (p.integer and not isinstance(value, int)):
                kind = "an integer" if p.integer else "a number"
                raise ValueError(f"--fix {name}: must be {kind} in [{p.low:g}, {p.high:g}], got {value!r}")
            if not float(p.low) <= value <= float(p.high):  # type: ignore[arg-type]
                raise ValueError(f"--fix {name}: must be in [{p.low:g}, {p.high:g}] (its tuning space), got {value!r}")
        out[name] = value
    if len(out) == len(params):
        raise ValueError(f"--fix: every parameter of {controller} is fixed; nothing is left to tune")
    return out


def shipped_point(spec: TaskSpec, controller: str, space: tuple[Param, ...], env_weights: Any) -> dict[str, Any]:
    """The design ``spec`` ships for ``controller`` as a point of ``space`` (the inverse of
    :func:`~.spaces.to_kwargs`: absolute reward weights back to multiples of the env's own); a ValueError naming
    ``--from-shipped`` when none is shipped or the design lies outside the space (a parameter it lacks, a value
    out of range that is not a parameter's "off")."""
    kwargs = tuned_kwargs(spec, controller)
    if kwargs is None:
        raise ValueError(f"--from-shipped: task {spec.id} ships no tuned {controller!r} to start from")
    point: dict[str, Any] = {}
    for p in space:
        head, _, key = p.name.partition(".")
        value = kwargs.get(head, {}).get(key) if key else kwargs.get(head)
        if value is None:
            raise ValueError(f"--from-shipped: the shipped {controller} of {spec.id} has no {p.name}")
        if p.relative:
            value = float(value) / float(getattr(env_weights, key))
        inside = value in p.choices if p.choices is not None else (
            (p.zero and value == 0) or float(p.low) <= value <= float(p.high))  # type: ignore[arg-type]
        if not inside:
            raise ValueError(f"--from-shipped: the shipped {controller} of {spec.id} has {p.name} = {value!r}, "
                             f"outside its tuning space ({p.choices or (p.low, p.high)})")
        point[p.name] = value
    return point


def _inherited_point(spec: TaskSpec, controller: str, space: tuple[Param, ...], env_weights: Any) -> dict | None:
    """The textbook point of a controller built around a base LQR (:data:`INHERITS`) with the base's shipped tuned
    design weights, relative to the env's (a weight of 0, off, enters at its range's lower bound: a log-scale trial
    cannot hold 0; the polish may step to 0 again); None without a shipped tuned base."""
    if controller not in INHERITS:
        return None
    key, weights = _tuned_base(spec, controller)
    if weights is None:
        return None
    point = textbook_point(space, _defaults(controller))
    for p in space:
        head, _, term = p.name.partition(".")
        if head == key and p.relative and term in weights:
            rel = float(weights[term]) / float(getattr(env_weights, term))
            point[p.name] = min(max(rel, float(p.low)), float(p.high))  # type: ignore[arg-type]
    return point


def inherit(task: str | TaskSpec, controller: str, episodes: int = 16, first_seed: int = TUNING_SEED) -> TuneResult:
    """The sampling MPC built around the task's tuned LQR: its base LQR's design weights (``lqr_reward``) are the
    shipped tuned LQR's, its other parameters (horizon, samples, noise, temperature) the defaults. Nothing is
    searched (a trial of ``mpc_rt`` on 48 episodes takes minutes, of ``mpc`` most of an hour); the record says so
    (``trials: 0``, ``inherited``) and gives both designs' mean return on ``episodes`` tuning episodes."""
    spec = task if isinstance(task, TaskSpec) else get_task(task)
    if controller not in INHERITS:
        raise ValueError(f"--inherit: {controller!r} has no base to inherit from; inheriting: {sorted(INHERITS)}")
    base = INHERITS[controller][0]
    key, weights = _tuned_base(spec, controller)
    if weights is None:
        raise ValueError(f"--inherit: {controller} on {spec.id} inherits the tuned {base}, which is not shipped yet "
                         f"(suspension-env tune --task {spec.name} --controller {base} --ship)")
    episodes = check_int("--episodes", episodes, 2, 10_000)
    check_not_heldout("--tuning-seed", first_seed, episodes)
    batch = DesignBatch(spec, controller, episodes, first_seed)
    kwargs = {key: weights}
    try:
        tuned, textbook = batch.one(kwargs), batch.one({})
    finally:
        batch.close()
    return TuneResult(spec, controller, kwargs, float(tuned.mean()), float(textbook.mean()), [], [], episodes,
                      first_seed, 0, 0, tuned, textbook, inherited=base)


def write_tuning(result: TuneResult, out: Path) -> dict[str, Path]:
    """``tuning.csv`` (every trial, its return and the best so far), ``convergence.png`` and ``reference.yaml``."""
    import yaml  # noqa: PLC0415

    out.mkdir(parents=True, exist_ok=True)
    files = {"csv": out / "tuning.csv", "plot": out / "convergence.png", "reference": out / "reference.yaml"}
    names = sorted({k for p in result.params for k in p})
    with open(files["csv"], "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["trial", "return", "best_so_far", *names])
        for i, (v, b, p) in enumerate(zip(result.values, result.best_so_far, result.params, strict=True)):
            w.writerow([i, v, b, *[p.get(n, "") for n in names]])
    plot_convergence([result], files["plot"])
    files["reference"].write_text(yaml.safe_dump({result.controller: result.record()}, sort_keys=False),
                                  encoding="utf-8")
    return files


def plot_convergence(results: list[TuneResult], path: Path) -> Path:
    """The best tuning return so far against the trial, one line per result, the textbook design dashed."""
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for r in results:
        line, = ax.plot(np.arange(len(r.values)), r.best_so_far, label=f"{r.controller} (tuned {r.tuned_return:.0f})")
        ax.axhline(r.textbook_return, color=line.get_color(), ls="--", lw=0.8)
    ax.set_xlabel("trial (Optuna TPE; trial 0 is the textbook design, dashed)")
    ax.set_ylabel("mean tuning return")
    ax.set_title(f"{results[0].task.id}: tuning on {results[0].episodes} training episodes")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def ship(result: TuneResult, path: Path | None = None) -> Path:
    """Merge ``result`` into the task's shipped reference file (the package's, in a checkout), under a lock."""
    target = reference_file(result.task) if path is None else Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    # the lock lives in the temp folder, not beside the package data (an installed wheel ships that folder as is)
    key = hashlib.sha256(str(target.resolve()).encode()).hexdigest()[:16]
    with open(Path(tempfile.gettempdir()) / f"suspension-env-references-{key}.lock", "w", encoding="utf-8") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # two tuning runs shipping to one task's file: neither entry is lost
        _merge(result, target)
    from ..tasks.references import _load  # noqa: PLC0415

    _load.cache_clear()
    return target


def _merge(result: TuneResult, target: Path) -> None:
    import yaml  # noqa: PLC0415

    data: dict[str, Any] = {}
    if target.is_file():
        with open(target, encoding="utf-8") as fh:
            data = safe_load(fh) or {}
    refs = dict(data.get("references") or {})
    refs[result.controller] = result.record()
    header = (f"# The classical references tuned for task {result.task.id} (configs/envs/{result.task.env_config}.yaml)\n"
              "# on training episodes, never the held-out ones. Written by `suspension-env tune ... --ship`: each entry's\n"
              "# command regenerates it; do not edit by hand. `evaluate` and `benchmark` build these controllers on the\n"
              "# task's env; `textbook:<name>` is the untuned design.\n")
    body = yaml.safe_dump({"task": result.task.id, "config_sha256": result.task.config_sha256,
                           "references": dict(sorted(refs.items()))}, sort_keys=False)
    tmp = target.with_name(target.name + ".tmp")
    tmp.write_text(header + body, encoding="utf-8")
    tmp.replace(target)


__all__ = [
    "INHERITS", "POLISH_ROUNDS", "TUNING_EPISODES", "TUNING_SEED", "TUNING_TRIALS", "TuneResult", "inherit",
    "plot_convergence", "ship", "tune", "write_tuning"
]
