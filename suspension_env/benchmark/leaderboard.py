"""The leaderboard: every reference and every shipped learned policy on every task of the suite, generated.

Per task, one evaluation drives passive, every classical reference of the task (tuned for it where shipped,
``configs/references``) and every shipped policy family that was trained on the task's env (a family is a
model and its further training seeds, ``<name>``, ``<name>_seed1``, ``<name>_seed2``; its task is read from
its card's env config) over the task's held-out episodes: the same episodes for every entry. Each entry is
scored against passive (0) and the best reference of its own information class (100), as ``benchmark`` scores
a policy; a family's score is the mean of its runs' scores, with the interval over the runs (Student t) when
it has several, else the paired bootstrap over the episodes.

``suspension-env benchmark --leaderboard --out DIR`` writes ``leaderboard.json``, ``leaderboard.md`` and
``leaderboard.png``; ``benchmarks/leaderboard.py --readme`` puts the Markdown into the README.
"""

from __future__ import annotations

import json
import warnings
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from ..evaluation import evaluate
from ..evaluation.policies import SEED_SUFFIXES, policy_names, pretrained_card, pretrained_names
from ..evaluation.report import confidence_interval
from ..tasks import TaskSpec, get_task, task_names
from ..tasks.references import made_config, task_of_config
from .run import information_of
from .scores import task_score


def families(task: TaskSpec) -> dict[str, list[str]]:
    """The shipped policy families trained on ``task``'s env: family name -> its ``pretrained:`` specs."""
    names = set(pretrained_names())
    out: dict[str, list[str]] = defaultdict(list)
    for name in sorted(names):
        family = next((name[: -len(s)] for s in SEED_SUFFIXES if s and name.endswith(s)), name)
        if family != name and family not in names:
            family = name
        card = pretrained_card(name)
        found = task_of_config(made_config(str(card.get("env_id")), card.get("env") or {}))
        if found is not None and found.id == task.id:
            out[family].append(f"pretrained:{name}")
    return {f: sorted(v, key=lambda s: (len(s), s)) for f, v in sorted(out.items())}


def task_board(task: TaskSpec, episodes: int | None = None, seed: int | None = None,
               progress: bool = False) -> dict[str, Any]:
    """One task's entries (references and families), each with its returns, score and interval."""
    refs = list(task.all_references)
    fams = families(task)
    rows = ["passive", *refs, *[s for specs in fams.values() for s in specs]]
    n = task.episodes if episodes is None else int(episodes)
    first = task.heldout_seed if seed is None else int(seed)
    with warnings.catch_warnings():  # the shipped models are the package's own
        warnings.filterwarnings("ignore", message="loading .* runs pickled code")
        ev = evaluate(task.env_id, rows, episodes=n, seed=first, env_kwargs={"config": task.env_config},
                      plots=False, progress=progress)
    returns = {spec: np.asarray(ev.results[name].returns, dtype=float)
               for spec, name in zip(rows, policy_names(rows), strict=True)}
    passive = returns["passive"]
    means = {r: float(returns[r].mean()) for r in refs}

    def bar(information: str) -> str:
        names = task.reference_names(information)
        return max(names, key=lambda r: means[r])

    entries: list[dict[str, Any]] = []
    for name in refs:
        info = information_of(name, task)
        b = bar(info)
        s, ci = task_score(returns[name], passive, returns[b])
        ref = ev.references.get(name, {})
        kind = ("reference (its base LQR tuned)" if ref.get("inherited") else "reference") if ref.get("tuned") \
            else "reference (textbook)"
        entries.append({"name": name, "kind": kind, "information": info,
                        "runs": 1, "return_mean": means[name], "return_ci": list(confidence_interval(returns[name])[1:]),
                        "score": s, "score_ci": list(ci), "bar": b, "kwargs": ev.references.get(name, {}).get("kwargs")})
    for family, specs in fams.items():
        info = information_of(specs[0], task)
        b = bar(info)
        run_scores = [task_score(returns[s], passive, returns[b]) for s in specs]
        run_means = [float(returns[s].mean()) for s in specs]
        if len(specs) > 1:
            score_ci = list(confidence_interval([x for x, _ in run_scores])[1:])
            return_ci = list(confidence_interval(run_means)[1:])
        else:
            score_ci = list(run_scores[0][1])
            return_ci = list(confidence_interval(returns[specs[0]])[1:])
        card = pretrained_card(specs[0].split(":", 1)[1])
        how = str(card.get("algorithm", "?")) + (f", DAgger of {card['imitation']}" if card.get("imitation") else "")
        entries.append({"name": family, "kind": f"learned ({how})", "information": info,
                        "runs": len(specs), "return_mean": float(np.mean(run_means)), "return_ci": return_ci,
                        "score": float(np.mean([x for x, _ in run_scores])), "score_ci": score_ci, "bar": b,
                        "run_scores": [x for x, _ in run_scores], "run_returns": run_means,
                        "seeding": sorted({str(pretrained_card(s.split(':', 1)[1]).get("seeding")) for s in specs})})
    entries.sort(key=lambda e: (-e["score"], e["name"]))  # ties (each bar scores 100 exactly) by name
    frozen = n == task.episodes and first == task.heldout_seed
    return {"task": task.id, "tests": task.tests, "protocol": "frozen" if frozen else
            f"exploration: {n} episodes from seed {first}", "episodes": n, "seed": first,
            "passive_return_mean": float(passive.mean()), "entries": entries}


def leaderboard(tasks: list[str] | None = None, episodes: int | None = None, seed: int | None = None,
                out: str | Path | None = None, progress: bool = False) -> dict[str, Any]:
    """Every task's board; with ``out``, ``leaderboard.json``, ``leaderboard.md`` and ``leaderboard.png``."""
    ids = [get_task(t).id for t in (tasks or task_names())]
    data = {"suite": "v1", "tasks": {t: task_board(get_task(t), episodes, seed, progress) for t in ids}}
    if out is not None:
        write(data, Path(out))
    return data


def _fmt_ci(ci: list[float], digits: int = 1) -> str:
    lo, hi = ci
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return ""
    return f" [{lo:.{digits}f}, {hi:.{digits}f}]"


def markdown(data: dict[str, Any]) -> str:
    """A table per task: every entry by score, with its kind, information class, runs, return and score."""
    lines: list[str] = []
    for t in data["tasks"].values():
        protocol = (f"the frozen protocol, {t['episodes']} held-out episodes from seed {t['seed']}"
                    if t["protocol"] == "frozen" else t["protocol"])
        lines += [f"**{t['task']}**: {t['tests']} ({protocol}; passive {t['passive_return_mean']:.1f})", "",
                  "| entry | kind | information | runs | return [95 % CI] | score [95 % CI] | score 100 = |",
                  "|---|---|---|---|---|---|---|"]
        for e in t["entries"]:
            lines.append(f"| {e['name']} | {e['kind']} | {e['information']} | {e['runs']} | "
                         f"{e['return_mean']:.1f}{_fmt_ci(e['return_ci'])} | {e['score']:.1f}{_fmt_ci(e['score_ci'])} | "
                         f"{e['bar']} |")
        lines.append("")
    return "\n".join(lines)


def _kwargs(kwargs: dict[str, Any] | None) -> str:
    """``reward={tire_load: 18.1, travel: 58.2}, zeta_sky=0.57`` for a table cell."""
    if not kwargs:
        return "-"
    parts = []
    for k, v in kwargs.items():
        if isinstance(v, dict):
            parts.append(f"{k}: " + ", ".join(f"{kk} {vv:.4g}" if isinstance(vv, float) else f"{kk} {vv}"
                                              for kk, vv in v.items()))
        else:
            parts.append(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}")
    return "; ".join(parts)


def task_card(task: TaskSpec, board: dict[str, Any] | None = None) -> str:
    """The task's card, generated from its definition (and, with its ``board``, its reference scores)."""
    from ..envs.config import env_config  # noqa: PLC0415

    cfg = env_config(task.env_config)
    act = cfg.actuator
    actuator = (f"active, +-{act.max_force:g} N" if act.mode == "active" else
                f"semi-active damper, {act.c_min:g}-{act.c_max:g} N s/m")
    if act.lag:
        actuator += f", lag {act.lag:g} s"
    road = cfg.road
    lo, hi = road.speed_range
    speed = f"{3.6 * lo:g} km/h" if lo == hi else f"{3.6 * lo:g}-{3.6 * hi:g} km/h, drawn per episode"
    surface = (f"ISO 8608 class {'/'.join(road.classes)}" if road.kind == "iso8608" else road.kind)
    if road.events:
        surface += f", with {'a layout of events drawn per episode' if isinstance(road.events, dict) else 'events'}"
    obs = cfg.observation
    observation = obs.mode + (f", road preview {obs.preview[0]:g}-{obs.preview[-1]:g} m ahead" if obs.preview else "")
    lines = [f"### {task.id}", "", task.tests + ".", "",
             "| | |", "|---|---|",
             f"| env | `{task.env_id}`, config `{task.env_config}` (SHA-256 `{task.config_sha256[:12]}...`) |",
             f"| vehicle | `{cfg.vehicle}`" + (f", overrides {cfg.vehicle_overrides}" if cfg.vehicle_overrides else "")
             + f", tire contact {cfg.contact} |",
             f"| actuator | {actuator} |",
             f"| observation | {observation} |",
             f"| road | {surface}, {speed} |",
             f"| episode | {cfg.episode_duration:g} s at {1e3 * cfg.control_period:g} ms control periods, after "
             f"{cfg.warmup:g} s of passive warm-up |",
             f"| held-out episodes | {task.episodes}, seeds {task.heldout.start}-{task.heldout.stop - 1} |",
             f"| information class | {task.information} |",
             "| references (score 100 per class) | " + "; ".join(f"{c}: {', '.join(n)}" for c, n in
                                                         task.references.items()) + " |"]
    if board is not None:
        refs = [e for e in board["entries"] if e["kind"].startswith("reference")]
        lines += ["", "Reference scores on the held-out episodes (tuned on training episodes: "
                  f"`configs/references/{task.id}.yaml`):", "",
                  "| reference | tuned parameters | return | score |", "|---|---|---|---|"]
        lines += [f"| {e['name']} | {_kwargs(e['kwargs']) if e['kwargs'] else 'textbook design'} | "
                  f"{e['return_mean']:.1f} | {e['score']:.1f} |" for e in refs]
    return "\n".join(lines) + "\n"


def write(data: dict[str, Any], out: Path) -> list[Path]:
    """``leaderboard.json``, ``leaderboard.md`` and ``leaderboard.png`` (the scores per task with intervals)."""
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "leaderboard.json", out / "leaderboard.md", out / "leaderboard.png", out / "tasks.md"]
    paths[0].write_text(json.dumps(data, indent=2), encoding="utf-8")
    paths[1].write_text(markdown(data), encoding="utf-8")
    paths[3].write_text("# The tasks of suite v1\n\nGenerated from the task definitions (`suspension_env/tasks`) by "
                        "`suspension-env benchmark --leaderboard`.\n\n" + "\n".join(
                            task_card(get_task(t), b) for t, b in data["tasks"].items()), encoding="utf-8")
    boards = list(data["tasks"].values())
    fig, axes = plt.subplots(len(boards), 1, figsize=(8, 1.2 + 0.32 * sum(len(b["entries"]) for b in boards)),
                             squeeze=False)
    for ax, b in zip(axes[:, 0], boards, strict=True):
        es = b["entries"][::-1]
        y = np.arange(len(es))
        s = np.array([e["score"] for e in es])
        ci = np.array([e["score_ci"] if np.all(np.isfinite(e["score_ci"])) else [e["score"]] * 2 for e in es])
        colors = ["tab:blue" if e["kind"].startswith("learned") else "tab:grey" for e in es]
        ax.errorbar(s, y, xerr=[s - ci[:, 0], ci[:, 1] - s], fmt="none", ecolor="k", capsize=2, lw=0.8)
        ax.scatter(s, y, c=colors, zorder=3)
        ax.set_yticks(y, [e["name"] for e in es], fontsize=8)
        ax.axvline(0, color="grey", lw=0.8)
        ax.axvline(100, color="k", lw=0.8, ls="--")
        ax.set_title(b["task"], fontsize=9, loc="left")
    axes[-1, 0].set_xlabel("score: 0 = passive, 100 = the best tuned reference of the entry's information class "
                           "(95 % CI); blue: learned")
    fig.tight_layout()
    fig.savefig(paths[2], dpi=110)  # paths[3], the task cards, is written above
    plt.close(fig)
    return paths


__all__ = ["families", "leaderboard", "markdown", "task_board", "task_card", "write"]
