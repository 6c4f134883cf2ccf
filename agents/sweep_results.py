"""A sweep's results: the trials table (CSV, JSON, a printed summary sorted by the metric, with the spread
over the grid's seeds), the metric against each swept key (a figure), and the best configuration as a
training config (``best.yaml``)."""

from __future__ import annotations

import copy
import csv
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .sweep_config import SweepConfig, set_dotted
from .sweep_trial import RUNS, SPEC_KEY, resolve, run_evaluations


@dataclass
class SweepResult:
    out: Path
    rows: list[dict[str, Any]]  # one per trial, sorted by the metric
    best: dict[str, Any]  # the best configuration's swept values ({} when no trial has reported)
    best_config: Path | None  # best.yaml (None when no trial has reported)
    finished: bool = True  # False: interrupted before every trial ended (resume it)


class SweepFailed(RuntimeError):
    """The sweep ended without any trial reporting the metric (the message says where the errors are)."""


def _plain(value: Any) -> Any:
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    return value


def metric_series(cfg: SweepConfig, run: Path, history: Any) -> tuple[list[float], int]:
    """The metric at each periodic evaluation of a trial and the last evaluation's step: from the run
    folder's ``evaluations.npz`` (all of them, across retries), else from what Tune recorded."""
    evals = run_evaluations(run)
    if evals["timesteps"]:
        means = [float(np.mean(r)) for r in evals["results"]]
        if cfg.metric == "best_eval_return":
            means = [max(means[: i + 1]) for i in range(len(means))]
        return means, int(evals["timesteps"][-1])
    series = history[cfg.metric].dropna().tolist() if history is not None and cfg.metric in history else []
    return [float(x) for x in series], 0


def trial_rows(cfg: SweepConfig, grid: Any, out: Path) -> list[dict[str, Any]]:
    """One row per trial of Tune's ``ResultGrid``: its swept values, last and best metric, steps, status."""
    keys = [d.key for d in cfg.dimensions]
    rows = []
    for result in grid:
        params = dict(result.config or {})
        resolved = resolve(params) if SPEC_KEY in params else {}
        values = {k: _plain(resolved[k]) for k in keys if k in resolved}
        metrics = result.metrics or {}
        trial_id = metrics.get("trial_id") or getattr(result, "path", "").rsplit("_", 1)[-1]
        run = out / RUNS / str(trial_id)
        series, evaluated = metric_series(cfg, run, result.metrics_dataframe)
        last = float(series[-1]) if series else math.nan
        best = (max(series) if cfg.mode == "max" else min(series)) if series else math.nan
        status_file = run / "status.json"
        steps = max(int(metrics.get("timesteps", 0) or 0), evaluated)
        if status_file.is_file():
            recorded = json.loads(status_file.read_text())
            status = recorded.get("status", "?")
            steps = max(steps, int(recorded.get("timesteps", 0) or 0))
        elif run.is_dir():  # Tune ended it before the training did: the scheduler's early stop (or a stop)
            status = "stopped early"
        else:
            status = "no run"
        if result.error is not None:
            status = f"error: {type(result.error).__name__}"
        resumes_file = run / "resumes.json"
        resumes = len(json.loads(resumes_file.read_text())) if resumes_file.is_file() else 0
        rows.append({"trial_id": str(trial_id), **values, cfg.metric: last, "best_seen": best,
                     "timesteps": steps, "evaluations": len(series),
                     "status": status, "resumes": resumes, "run": str(run)})
    sign = -1.0 if cfg.mode == "max" else 1.0
    rows.sort(key=lambda r: (math.isnan(r[cfg.metric]), sign * (r[cfg.metric] if not math.isnan(r[cfg.metric])
                                                                else 0.0)))
    return rows


def groups(cfg: SweepConfig, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The configurations (all swept keys but the grid's), each with the metric's mean, std and count over
    the grid's values; sorted best first."""
    g = cfg.grid
    others = [d.key for d in cfg.dimensions if g is None or d.key != g.key]
    table: dict[str, dict[str, Any]] = {}
    for r in rows:
        if math.isnan(r[cfg.metric]):
            continue
        values = {k: r.get(k) for k in others}
        key = json.dumps(values, sort_keys=True, default=str)
        entry = table.setdefault(key, {"values": values, "metrics": [], "trials": []})
        entry["metrics"].append(r[cfg.metric])
        entry["trials"].append(r["trial_id"])
    out = []
    for entry in table.values():
        m = np.asarray(entry["metrics"], float)
        out.append({**entry["values"], "mean": float(m.mean()), "std": float(m.std(ddof=1)) if m.size > 1 else 0.0,
                    "n": int(m.size), "trials": entry["trials"]})
    sign = -1.0 if cfg.mode == "max" else 1.0
    return sorted(out, key=lambda e: sign * e["mean"])


def summary(cfg: SweepConfig, rows: list[dict[str, Any]], configs: list[dict[str, Any]]) -> str:
    g = cfg.grid
    lines = [f"{len(rows)} trials; metric {cfg.metric} ({cfg.mode}), the last periodic evaluation of each trial"]
    others = [d.key for d in cfg.dimensions if g is None or d.key != g.key]
    over = f" over {g.key} in {list(g.values)}" if g is not None else ""
    lines.append(f"configurations, best first (mean ± std{over}):")
    for i, c in enumerate(configs, 1):
        vals = ", ".join(f"{k}={_fmt(c[k])}" for k in others)
        lines.append(f"  {i:2d}. {c['mean']:12.2f} ± {c['std']:8.2f} (n={c['n']})  {vals}")
    lines.append("trials:")
    for r in rows:
        vals = ", ".join(f"{d.key}={_fmt(r.get(d.key))}" for d in cfg.dimensions)
        again = f", resumed {r['resumes']}x" if r["resumes"] else ""
        lines.append(f"  {r['trial_id']}: {r[cfg.metric]:12.2f} at {r['timesteps']} steps, {r['status']}{again}  {vals}")
    return "\n".join(lines)


def _fmt(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def plot(cfg: SweepConfig, rows: list[dict[str, Any]], path: Path) -> None:
    """The metric against each swept key but the grid's (one panel each; points coloured by the grid value)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator, NullFormatter

    g = cfg.grid
    dims = [d for d in cfg.dimensions if g is None or d.key != g.key] or list(cfg.dimensions)
    fig, axes = plt.subplots(1, len(dims), figsize=(4.2 * len(dims), 3.4), squeeze=False)
    good = [r for r in rows if not math.isnan(r[cfg.metric])]
    colours = {str(v): f"C{i}" for i, v in enumerate(g.values)} if g is not None else {}
    for ax, d in zip(axes[0], dims, strict=True):
        if d.kind in ("choice", "grid"):
            labels = [str(list(v)) if isinstance(v, tuple) else str(v) for v in d.values]
            xs: list[float] = [float(labels.index(str(r.get(d.key)))) if str(r.get(d.key)) in labels else -1.0
                               for r in good]
            ax.set_xticks(range(len(labels)), labels, rotation=30, ha="right", rotation_mode="anchor")
        else:
            xs = [float(r.get(d.key, math.nan)) for r in good]
            low, high = (float(v) for v in d.values)
            if d.kind == "loguniform":  # the bounds, major ticks at 1, 2, 5 x 10^k, short labels, no minor labels
                ax.set_xscale("log")
                ax.set_xlim(low / 1.15, high * 1.15)
                ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0), numticks=12))
                ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:.0e}".replace("e-0", "e-")))
                ax.xaxis.set_minor_formatter(NullFormatter())
            else:
                pad = 0.05 * (high - low)
                ax.set_xlim(low - pad, high + pad)
                ax.xaxis.set_major_locator(MaxNLocator(nbins=4))
        cs = [colours.get(str(r.get(g.key)), "C0") if g is not None else "C0" for r in good]
        ax.scatter(xs, [r[cfg.metric] for r in good], c=cs, s=28)
        ax.set_xlabel(d.key)
        ax.set_ylabel(cfg.metric)
        ax.grid(alpha=0.3)
    if g is not None:
        for v, c in colours.items():
            axes[0][0].scatter([], [], c=c, label=f"{g.key}={v}")
        axes[0][0].legend(fontsize=7)
    fig.suptitle(f"sweep: {Path(cfg.base_name).stem}, {len(good)} trials")  # a path would not fit
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def best_config(cfg: SweepConfig, best: dict[str, Any]) -> dict[str, Any]:
    """The base training config with the best configuration's values (not the grid key's: the base's seed
    stays) and the sweep's budget."""
    data = copy.deepcopy(cfg.base)
    g = cfg.grid
    for d in cfg.dimensions:
        if (g is None or d.key != g.key) and d.key in best:
            set_dotted(data, d.key, best[d.key])
    if cfg.timesteps is not None:
        data["timesteps"] = cfg.timesteps
    return data


def write_results(cfg: SweepConfig, rows: list[dict[str, Any]], out: Path, finished: bool = True) -> SweepResult:
    """Write the tables, the figure and ``best.yaml`` of ``rows`` (:func:`trial_rows`). A sweep interrupted
    before any trial reported writes its tables only; one that ended so raises :class:`SweepFailed`."""
    configs = groups(cfg, rows)
    if not configs and finished:
        raise SweepFailed(f"no trial reported {cfg.metric}; see the trials' errors under {out / 'tune'}")
    columns = list(dict.fromkeys(k for r in rows for k in r))
    with open(out / "results.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, columns)
        w.writeheader()
        w.writerows({k: json.dumps(v) if isinstance(v, list) else v for k, v in r.items()} for r in rows)
    (out / "results.json").write_text(json.dumps({"metric": cfg.metric, "mode": cfg.mode, "trials": rows,
                                                  "configurations": configs, "finished": finished},
                                                 indent=2, default=str))
    text = summary(cfg, rows, configs)
    (out / "summary.txt").write_text(text + "\n")
    print(text, flush=True)
    if not configs:  # interrupted before any trial reported: nothing to plot or to choose yet
        return SweepResult(out, rows, {}, None, finished=False)
    plot(cfg, rows, out / "metric.png")
    best = configs[0]
    from .config import train_config

    data = best_config(cfg, best)
    train_config(data)  # what best.yaml holds is a valid training config
    header = (f"# The best configuration of the sweep in {out} ({cfg.metric} {best['mean']:.2f} over {best['n']} "
              f"trial(s)): {cfg.base_name}{f' with set {cfg.fixed}' if cfg.fixed else ''} with the swept values below.\n")
    (out / "best.yaml").write_text(header + yaml.safe_dump(data, sort_keys=False))
    return SweepResult(out, rows, {k: v for k, v in best.items() if k not in ("trials",)}, out / "best.yaml",
                       finished=finished)
