"""Evaluate policies side by side on the same seeded scenarios in the native vector env."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from ..envs.config import EnvConfig, env_config
from ..envs.registration import ENV_IDS, env_id_for
from ..models import load_vehicle, params_from_dict, vehicle_kind
from ..roads import ROAD_CLASSES
from ..validation import check_memory, check_speed
from .policies import (
    TEXTBOOK_PREFIX,
    baseline_of,
    check_spec,
    fixed_speed,
    make_policy,
    observation_for,
    policy_names,
)
from .report import format_table, summarize, write_csv, write_json
from .rollout import Progress, RolloutResult, episode_steps, rollout

REFERENCE = "passive"
#: The most episodes one evaluation runs per policy: 10 000, far beyond what the table needs (the confidence
#: intervals of the shipped tables come from 32 episodes) and already some 28 hours of driving per policy at the
#: default 10 s episodes; a larger count is a typo, refused before anything runs.
MAX_EPISODES = 10_000
EPISODE_RECORD_VALUES = 200  # float64-equivalents (8 B) one episode's records take per policy (measured 1.4 kB)


@dataclass
class Evaluation:
    """Results of :func:`evaluate`: per-policy roll-outs, the summary rows and the files written."""

    env_id: str
    env_kwargs: dict[str, Any]
    episodes: int
    seed: int
    options: dict[str, Any]
    results: dict[str, RolloutResult]
    rows: list[dict[str, Any]]
    files: dict[str, Path]
    control_period: float
    #: the benchmark task whose env this is (its tuned references were used), or None
    task: str | None = None
    #: per baseline row, the arguments it was built with: tuned for the task, or its textbook design
    references: dict[str, dict[str, Any]] = dataclasses.field(default_factory=dict)

    def table(self) -> str:
        lines = [format_table(self.rows, REFERENCE)]
        for name, ref in self.references.items():
            how = "built around the tuned base LQR for" if ref.get("inherited") else "tuned for"
            lines.append(f"{name}: {how} {self.task} ({ref['file']}): {ref['kwargs']}" if ref.get("tuned")
                         else f"{name}: the textbook design (not tuned for {self.task})")
        for name, res in self.results.items():
            t = res.extras.get("timing")
            if t:
                lines.append(f"{name}: solve time per car and control period median {t['median_ms']:.2f} ms, p95 "
                             f"{t['p95_ms']:.2f} ms, max {t['max_ms']:.2f} ms (control period "
                             f"{1e3 * self.control_period:g} ms; {t['solves']} solves, {t['fallbacks']} fallbacks)")
        return "\n".join(lines)

    def row(self, policy: str) -> dict[str, Any]:
        for r in self.rows:
            if r["policy"] == policy:
                return r
        raise KeyError(policy)


def resolve_env(env: str | EnvConfig | Path, env_kwargs: dict[str, Any] | None = None) -> tuple[str, dict[str, Any]]:
    """``(env id, make kwargs)`` from a registered id, a shipped env config name, a YAML path or an EnvConfig."""
    kwargs = dict(env_kwargs or {})
    if isinstance(env, str) and env in gym.registry:
        return env, kwargs
    try:
        cfg = env_config(env, **kwargs)
    except (TypeError, ValueError) as exc:  # a wrong type in a config file is a config error too
        raise ValueError(f"--env: {str(env)!r} is neither a registered env id ({', '.join(ENV_IDS)}) nor a valid env "
                         f"config: {exc}") from None
    v = cfg.vehicle
    params = v if not isinstance(v, (str, Path, dict)) else (params_from_dict(v, "vehicle") if isinstance(v, dict)
                                                             else load_vehicle(v))
    env_id = env_id_for(vehicle_kind(params))
    return env_id, {**kwargs, "config": cfg if isinstance(env, EnvConfig) else str(env)}


def _one_torch_thread() -> Any:
    """Run the roll-outs with torch on one thread, and return what restores the previous count.

    A policy network here is a small MLP called on one batch per control step: torch's intra-op threads only
    add synchronization (measured on this 2-core machine under load: 200 predicts of a 64x64 MLP in 4.5 s with
    2 threads, 0.9 s with 1)."""
    import sys  # noqa: PLC0415

    torch: Any = sys.modules.get("torch")
    if torch is None:  # loaded later by a model: set it then (make_policy imports it) and restore after
        try:
            import torch  # noqa: PLC0415
        except ImportError:
            return lambda: None
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    return lambda: torch.set_num_threads(before)


def _make(env_id: str, num_envs: int, kwargs: dict[str, Any]) -> Any:
    # the rollouts record the per-step signals (histories, the seat acceleration at every physics sample)
    return gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point",
                        **{"info_signals": True, **kwargs})


def evaluate(
    env: str | EnvConfig | Path = "suspension_env/QuarterCar-v0",
    policies: tuple[str, ...] | list[str] = ("passive", "skyhook", "lqr"),
    episodes: int = 10,
    seed: int = 0,
    *,
    road_class: str | None = None,
    speed: float | None = None,
    num_envs: int | None = None,
    env_kwargs: dict[str, Any] | None = None,
    out_dir: str | Path | None = None,
    plots: bool = True,
    progress: bool = True,
    record: int = 1,
    create_parents: bool = False,
) -> Evaluation:
    """Roll out every policy on the same seeded episodes and tabulate the metrics.

    Parameters
    ----------
    env : registered env id, shipped env config name, YAML path or EnvConfig
    policies : policy specs (:mod:`~suspension_env.evaluation.policies`): baseline names (on an env of a benchmark
        task, tuned for it where shipped; ``textbook:<name>`` untuned), ``pretrained:<name>``, SB3 model ``.zip``
        paths, Python factories ``package.module:function``; ``passive`` (the reference of the changes in %) is
        added first when missing
    episodes : episodes per policy, 1 to :data:`MAX_EPISODES`; episode ``e`` is seeded ``seed + e`` for every policy
    road_class : ISO 8608 class for every episode (reset option), e.g. ``"C"``
    speed : speed for every episode, **m/s** (reset option; the CLI takes km/h)
    num_envs : vector env size (default ``min(episodes, 16)``)
    env_kwargs : keyword arguments for ``gym.make_vec`` (env config overrides)
    out_dir : where to write ``evaluation.csv``, ``evaluation.json`` and the plots (none when ``None``); created if
        missing, but its parent folder must exist (``ValueError`` naming ``--out``) unless ``create_parents``
    create_parents : create the missing parent folders of ``out_dir`` too (the CLI's default ``runs/evaluate``)
    plots : write the plots (time histories, PSD, metric bars) to ``out_dir``
    progress : show a progress bar (stderr)
    record : episodes of the first batch whose time histories are kept
    """
    if isinstance(episodes, bool) or not isinstance(episodes, (int, np.integer)):
        raise TypeError(f"--episodes must be an integer from 1 to {MAX_EPISODES}, got {type(episodes).__name__} "
                        f"{episodes!r}")
    if not 1 <= episodes <= MAX_EPISODES:
        raise ValueError(f"--episodes must be an integer from 1 to {MAX_EPISODES} (evaluate.MAX_EPISODES, some 28 "
                         f"hours of driving per policy at 10 s episodes), got {episodes!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"--seed must be an integer >= 0, got {seed!r}")
    if num_envs is None:
        num_envs = min(int(episodes), 16)
    if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
        raise ValueError(f"--num-envs must be an integer >= 1, got {num_envs!r}")
    num_envs = min(int(num_envs), int(episodes))
    options: dict[str, Any] = {}
    if road_class is not None:
        rc = str(road_class).strip().upper()
        if rc not in ROAD_CLASSES:
            raise ValueError(f"--road must be an ISO 8608 class letter {', '.join(ROAD_CLASSES)}, got {road_class!r}")
        options["road_class"] = rc
    if speed is not None:
        options["speed"] = check_speed("speed", speed)
    specs = [check_spec(p) for p in policies]
    if not specs:
        raise ValueError("--policy: give at least one policy")
    dup = sorted({s for s in specs if specs.count(s) > 1})
    if dup:
        raise ValueError(f"--policy: listed more than once: {dup}")
    if REFERENCE not in specs:
        specs.insert(0, REFERENCE)
    row = dict(zip(specs, policy_names(specs), strict=True))  # distinct rows: colliding model names get their folders
    # the per-episode records every policy keeps (the metrics dict, ~1.4 kB, the return and the table row)
    check_memory([(f"--episodes {int(episodes)} x {len(specs)} policies", int(episodes) * len(specs),
                   "episode records", EPISODE_RECORD_VALUES)], remedy="evaluate fewer episodes")
    out: Path | None = None
    if out_dir is not None:  # a mistyped folder fails now, not after the roll-outs
        out = Path(out_dir)
        if out.exists() and not out.is_dir():
            raise ValueError(f"--out: {str(out)!r} exists and is not a folder")
        if not create_parents and not out.parent.is_dir():
            raise ValueError(f"--out: the folder {str(out.parent)!r} of {str(out)!r} does not exist; create it first "
                             "(missing folders are not created)")
    env_id, kwargs = resolve_env(env, env_kwargs)
    base = _make(env_id, num_envs, kwargs)
    cfg = base.unwrapped.config
    if "road_class" in options and cfg.road.kind != "iso8608":
        raise ValueError("--road applies to ISO 8608 roads; this env's road.kind is 'events'")
    episode_speed = fixed_speed(cfg, options, specs)
    from ..tasks.references import reference_file, shipped_references, task_of_config  # noqa: PLC0415

    task = task_of_config(cfg)
    references: dict[str, dict[str, Any]] = {}
    if task is not None:
        for spec in specs:
            controller = baseline_of(spec)
            if controller is None or controller == REFERENCE:
                continue
            rec = None if spec.startswith(TEXTBOOK_PREFIX) else shipped_references(task).get(controller)
            references[row[spec]] = ({"tuned": True, "kwargs": dict(rec["kwargs"]), "file": reference_file(task).name,
                                      "inherited": bool(rec.get("inherited"))}
                                     if rec is not None else {"tuned": False})
    envs: dict[str, Any] = {repr(None): base}
    plan = []
    for spec in specs:
        obs = observation_for(spec, cfg.observation, episode_speed, cfg.control_period)
        key = repr(obs)
        if key not in envs:
            envs[key] = _make(env_id, num_envs, {**kwargs, "observation": obs})
        plan.append((spec, envs[key]))
    steps = episode_steps(base)
    # the first batch's seat acceleration at every physics sample, kept per policy for the PSD plot
    check_memory([(f"--num-envs {num_envs} x {steps} steps x {cfg.n_sub} samples x {len(plan)} policies",
                   num_envs * steps * cfg.n_sub * len(plan), "samples", 1)], remedy="use fewer --num-envs")
    batches = -(-int(episodes) // num_envs)
    bar = Progress(len(plan) * batches * steps, "evaluate", enabled=progress)
    results: dict[str, RolloutResult] = {}
    threads = _one_torch_thread() if any(baseline_of(s) is None for s in specs) else (lambda: None)
    try:
        for spec, venv in plan:
            policy = make_policy(spec, venv, episode_speed, task)
            name = row[spec]
            bar.set_description(name)
            results[name] = rollout(venv, policy, int(episodes), int(seed), options or None, record, bar)
            if callable(getattr(policy, "timing", None)):  # an optimizing controller: its solve times
                results[name].extras["timing"] = policy.timing()
    finally:
        threads()
        bar.close()
        for venv in envs.values():
            venv.close()
    rows = summarize(results, REFERENCE)
    meta = {"env_id": env_id, "env_kwargs": {k: (dataclasses.asdict(v) if dataclasses.is_dataclass(v)
                                                 and not isinstance(v, type) else v)
                                             for k, v in kwargs.items()},
            "episodes": int(episodes), "seed": int(seed), "options": options, "policies": list(results),
            "control_period": cfg.control_period, "episode_steps": steps,
            "timing": {n: r.extras["timing"] for n, r in results.items() if "timing" in r.extras},
            "task": None if task is None else task.id, "references": references}
    files: dict[str, Path] = {}
    if out is not None:
        out.mkdir(parents=create_parents, exist_ok=True)
        files["csv"] = write_csv(rows, out / "evaluation.csv")
        files["json"] = write_json(rows, results, meta, out / "evaluation.json")
        if plots:
            from .plots import plot_metric_bars, plot_psd, plot_time_histories  # noqa: PLC0415

            files["time_histories"] = plot_time_histories(results, out / "time_histories.png")
            files["psd"] = plot_psd(results, 1.0 / cfg.physics_dt, out / "psd.png")
            files["metrics"] = plot_metric_bars(rows, out / "metrics.png")
    return Evaluation(env_id, kwargs, int(episodes), int(seed), options, results, rows, files, float(cfg.control_period),
                      None if task is None else task.id, references)
