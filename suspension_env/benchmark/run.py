"""``benchmark``: a policy on the task suite's frozen protocol, scored against passive and the references.

For every task the policy (one or more training seeds of it), passive and the task's references of the
policy's information class drive the task's held-out episodes in one evaluation (the same episodes for all).
The bar of a task (score 100) is the reference with the highest mean return on those episodes, which is the
conservative choice for the policy. Each score's 95 % interval is a paired bootstrap over the episodes; the
aggregates over tasks and seeds follow rliable's definitions (:mod:`.scores`).

The references are the controllers tuned for each task on training episodes (``suspension-env tune``,
shipped in ``configs/references/<task>.yaml``); a reference not tuned for a task is its textbook design, and
the result says which (``references_tuned`` per task and overall).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..controllers import CONTROLLERS
from ..controllers.residual import load_base
from ..evaluation import evaluate
from ..evaluation.frames import load_frame_stack
from ..evaluation.policies import PRETRAINED_DIR, baseline_of, check_spec, is_factory, load_factory, policy_names
from ..evaluation.report import confidence_interval
from ..tasks import TaskSpec, get_task, task_names
from .scores import aggregates, performance_profile, task_score

#: the score thresholds of the performance profile
PROFILE_THRESHOLDS = np.linspace(-50.0, 150.0, 81)


@dataclass
class TaskResult:
    """One task's returns and scores (``policy`` holds one array of episode returns per training seed)."""

    task: str
    episodes: int
    seed: int
    frozen: bool
    information: str
    reference: str
    reference_returns: np.ndarray
    passive_returns: np.ndarray
    policy: dict[str, np.ndarray]
    references: dict[str, float] = field(default_factory=dict)
    tuned: dict[str, bool] = field(default_factory=dict)
    scores: dict[str, tuple[float, tuple[float, float]]] = field(default_factory=dict)


def information_of(spec: str, task: TaskSpec) -> str:
    """The information class of a policy on ``task``: memory for a recurrent controller, a frame-stacked
    model or a residual on a recurrent base, preview for one that reads the road ahead (a preview controller,
    a residual on one, or any model on a task whose env observes a preview), else no_preview."""
    base = baseline_of(spec)
    if base is not None or is_factory(spec):
        who: Any = CONTROLLERS[base] if base is not None else load_factory(spec)
        if getattr(who, "recurrent", False) or getattr(who, "memory", False):
            return "memory"
        return "preview" if getattr(who, "needs_preview", False) else "no_preview"
    path = str(PRETRAINED_DIR / f"{spec.split(':', 1)[1]}.zip") if spec.startswith("pretrained:") else spec
    base_record = load_base(path)
    base_class = CONTROLLERS[base_record[0]] if base_record is not None else None
    if load_frame_stack(path) > 1 or getattr(base_class, "recurrent", False):
        return "memory"
    preview = task.information == "preview" or getattr(base_class, "needs_preview", False)
    return "preview" if preview else "no_preview"


def run_task(task: TaskSpec, seeds_of_policy: list[str], episodes: int | None = None, seed: int | None = None,
             progress: bool = False) -> TaskResult:
    """Evaluate the policy's training seeds, passive and the references on ``task``'s episodes."""
    specs = [check_spec(s) for s in seeds_of_policy]
    classes = {information_of(s, task) for s in specs}
    if len(classes) != 1:
        raise ValueError(f"--policy: the training seeds of one policy must share an information class, got {classes}")
    information = classes.pop()
    refs = list(task.reference_names(information))
    n = task.episodes if episodes is None else int(episodes)
    first = task.heldout_seed if seed is None else int(seed)
    frozen = n == task.episodes and first == task.heldout_seed
    rows = ["passive", *refs, *[s for s in specs if s not in refs and s != "passive"]]  # a reference as the policy
    ev = evaluate(task.env_id, rows, episodes=n, seed=first,                         # is rolled out once
                  env_kwargs={"config": task.env_config}, plots=False, progress=progress)
    returns = {spec: np.asarray(ev.results[name].returns, dtype=float)
               for spec, name in zip(rows, policy_names(rows), strict=True)}
    passive = returns["passive"]
    ref_means = {r: float(returns[r].mean()) for r in refs}
    best = max(ref_means, key=lambda r: ref_means[r])
    policy = {spec: returns[spec] for spec in specs}
    tuned = {r: bool(ev.references.get(name, {}).get("tuned", False))
             for r, name in zip(rows, policy_names(rows), strict=True) if r in refs}
    result = TaskResult(task.id, n, first, frozen, information, best, returns[best], passive, policy, ref_means, tuned)
    for spec, r in policy.items():
        result.scores[spec] = task_score(r, passive, result.reference_returns)
    return result


def parse_policy(policy: str, tasks: list[str]) -> dict[str, list[str]]:
    """``--policy``: one policy for every task (``P`` or ``P1,P2,...``, its training seeds), or a mapping
    ``task=P[+P2...];task2=...``."""
    if not isinstance(policy, str) or not policy.strip():
        raise ValueError("--policy must name a policy: a baseline, pretrained:<name>, a model file, or "
                         "task=policy pairs separated by ';'")
    if "=" not in policy:
        seeds = [p.strip() for p in policy.split(",") if p.strip()]
        return {t: seeds for t in tasks}
    out: dict[str, list[str]] = {}
    for item in policy.split(";"):
        if not item.strip():
            continue
        if "=" not in item:
            raise ValueError(f"--policy: {item!r} is not task=policy (in a mapping every item names its task)")
        name, specs = (x.strip() for x in item.split("=", 1))
        out[get_task(name).id] = [p.strip() for p in specs.replace("+", ",").split(",") if p.strip()]
    missing = sorted(set(tasks) - set(out))
    if missing:
        raise ValueError(f"--policy: no policy given for task(s) {missing}")
    return {t: out[t] for t in tasks}


def benchmark(policy: str, tasks: list[str] | None = None, episodes: int | None = None, seed: int | None = None,
              out: str | Path | None = None, progress: bool = False) -> dict[str, Any]:
    """Run the suite's protocol for ``policy`` and return (and with ``out`` write) ``benchmark.json``'s data."""
    ids = [get_task(t).id for t in (tasks or task_names())]
    per_task = parse_policy(policy, ids)
    results = [run_task(get_task(t), per_task[t], episodes, seed, progress) for t in ids]
    data = _report(results)
    if out is not None:
        write(data, results, Path(out))
    return data


def _report(results: list[TaskResult]) -> dict[str, Any]:
    tasks = {}
    for r in results:
        means = [float(v.mean()) for v in r.policy.values()]
        scores = [s for s, _ in r.scores.values()]
        tasks[r.task] = {
            "protocol": "frozen" if r.frozen else f"exploration: {r.episodes} episodes from seed {r.seed}",
            "episodes": r.episodes, "seed": r.seed, "information": r.information,
            "policy_runs": list(r.policy), "return_mean": float(np.mean(means)),
            "return_ci": _seed_ci(r), "score": float(np.mean(scores)),
            "score_ci": _score_ci(r), "runs": {k: {"return_mean": float(v.mean()), "score": r.scores[k][0],
                                                   "score_ci": list(r.scores[k][1]), "returns": v.tolist()}
                                               for k, v in r.policy.items()},
            "reference": r.reference, "reference_return_mean": float(r.reference_returns.mean()),
            "references": r.references, "references_tuned": r.tuned,
            "passive_return_mean": float(r.passive_returns.mean()),
        }
    per_task_scores = [np.array([s for s, _ in r.scores.values()]) for r in results]
    agg = aggregates(per_task_scores, episodes=[(np.stack(list(r.policy.values())), r.passive_returns,
                                                  r.reference_returns) for r in results])
    profile = performance_profile(np.concatenate(per_task_scores), PROFILE_THRESHOLDS)
    all_tuned = all(all(r.tuned.values()) for r in results)
    return {"suite": "v1", "references_tuned": all_tuned, "tasks": tasks, "aggregate": agg,
            "performance_profile": {"thresholds": PROFILE_THRESHOLDS.tolist(), "fraction_above": profile.tolist()}}


def _seed_ci(r: TaskResult) -> list[float]:
    """The 95 % interval of the policy's mean return: over the episodes (one run), else over the runs' means."""
    v = next(iter(r.policy.values())) if len(r.policy) == 1 else np.array([x.mean() for x in r.policy.values()])
    return list(confidence_interval(v)[1:])


def _score_ci(r: TaskResult) -> list[float]:
    """One run: its paired-bootstrap interval; several: the interval over the runs' scores (Student t)."""
    if len(r.scores) == 1:
        return list(next(iter(r.scores.values()))[1])
    return list(confidence_interval([x for x, _ in r.scores.values()])[1:])


def markdown(data: dict[str, Any]) -> str:
    """The result as a Markdown table, a row per task and the aggregate."""
    lines = ["| task | protocol | runs | return | score [95 % CI] | bar (score 100) | passive |",
             "|---|---|---|---|---|---|---|"]
    for name, t in data["tasks"].items():
        lo, hi = t["score_ci"]
        lines.append(f"| {name} | {t['protocol']} | {len(t['policy_runs'])} | {t['return_mean']:.1f} | "
                     f"{t['score']:.1f} [{lo:.1f}, {hi:.1f}] | {t['reference']} ({t['reference_return_mean']:.1f}) | "
                     f"{t['passive_return_mean']:.1f} |")
    a = data["aggregate"]
    lines += ["", f"IQM {a['iqm']:.1f} [{a['iqm_ci'][0]:.1f}, {a['iqm_ci'][1]:.1f}], mean {a['mean']:.1f} "
              f"over {a['runs']} runs on {a['tasks']} tasks (intervals over {a['ci_over']})."]
    untuned = {n: sorted(k for k, v in t.get("references_tuned", {}).items() if not v) for n, t in data["tasks"].items()}
    untuned = {n: v for n, v in untuned.items() if v}
    if untuned:
        lines.append("Not tuned for their task (textbook designs): "
                     + "; ".join(f"{n}: {', '.join(v)}" for n, v in untuned.items()) + ".")
    return "\n".join(lines) + "\n"


def write(data: dict[str, Any], results: list[TaskResult], out: Path) -> list[Path]:
    """``benchmark.json``, ``benchmark.md`` and the plots (score per task with intervals, performance profile)."""
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "benchmark.json", out / "benchmark.md"]
    paths[0].write_text(json.dumps(data, indent=2), encoding="utf-8")
    paths[1].write_text(markdown(data), encoding="utf-8")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    names = list(data["tasks"])
    scores = [data["tasks"][n]["score"] for n in names]
    ci = np.array([data["tasks"][n]["score_ci"] for n in names])
    ax1.errorbar(scores, range(len(names)), xerr=[np.subtract(scores, ci[:, 0]), np.subtract(ci[:, 1], scores)],
                 fmt="o", capsize=3)
    ax1.set_yticks(range(len(names)), names)
    ax1.axvline(0, color="grey", lw=0.8)
    ax1.axvline(100, color="k", lw=0.8, ls="--")
    ax1.set_xlabel("score (0 = passive, 100 = best reference), 95 % CI")
    prof = data["performance_profile"]
    ax2.plot(prof["thresholds"], prof["fraction_above"])
    ax2.set_xlabel("score threshold")
    ax2.set_ylabel("fraction of runs above")
    fig.tight_layout()
    paths.append(out / "benchmark.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    return paths
