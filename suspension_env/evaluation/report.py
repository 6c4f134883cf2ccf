"""The evaluation table: per-policy means over episodes, 95 % confidence intervals, change vs passive.

Metrics (SI) per episode, from ``info["episode_metrics"]`` (the analysis tools' functions):

==================  ===================================================================  ========
column              meaning                                                              unit
==================  ===================================================================  ========
weighted_rms        ISO 2631-1 Wk-weighted RMS seat acceleration                         m/s^2
pitch_weighted_rms  We-weighted RMS pitch acceleration (NaN for a car without pitch)     rad/s^2
roll_weighted_rms   We-weighted RMS roll acceleration (NaN for a car without roll)       rad/s^2
mtvv                maximum transient vibration value (1 s running RMS)                  m/s^2
vdv                 vibration dose value                                                 m/s^1.75
tire_load           RMS dynamic tire load / static load (worst corner)                   -
max_travel          largest suspension travel (worst corner)                             m
rms_travel          RMS suspension travel (worst corner; control-period samples)         m
airborne            share of time with any tire off the road                             %
power               mean actuator power (> 0: delivered by the actuator)                 W
return              episode return (sum of rewards: the env's own cost, negated)         -
==================  ===================================================================  ========

For each: ``<metric>_mean`` over episodes, ``<metric>_ci_low`` / ``<metric>_ci_high`` (95 %,
Student t over episodes; NaN for one episode) and ``<metric>_change_pct`` = 100 (x - x_passive) /
|x_passive| (negative is lower than passive).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..models.dofs import BODY_DOF_TABLE

#: (key, label, unit, per-episode extractor from (metrics, return))
METRICS: tuple[tuple[str, str, str, Callable[[dict[str, Any], float], float]], ...] = (
    ("weighted_rms", "a_w RMS", "m/s^2", lambda m, r: m["weighted_rms"]),
    # the comfort channel of each body dof that has one (pitch, roll: the dof table's), NaN where the vehicle has
    # not that dof (the episode metrics carry the vehicle's)
    *((f"{d.name}_weighted_rms", f"{d.comfort.weighting} {d.name} RMS", f"{d.unit}/s^2",
       lambda m, r, key=f"weighted_rms_{d.name}": m.get(key, math.nan))
      for d in BODY_DOF_TABLE if d.comfort is not None),
    ("mtvv", "MTVV", "m/s^2", lambda m, r: m["mtvv"]),
    ("vdv", "VDV", "m/s^1.75", lambda m, r: m["vdv"]),
    ("tire_load", "RMS tire load", "-", lambda m, r: float(np.max(m["rms_dynamic_tire_load_ratio"]))),
    ("max_travel", "max travel", "m", lambda m, r: float(np.max(m["max_travel"]))),
    ("rms_travel", "RMS travel", "m", lambda m, r: float(np.max(m["rms_travel"]))),
    ("airborne", "airborne", "%", lambda m, r: 100.0 * m["airborne_fraction"]),
    ("power", "power", "W", lambda m, r: m["mean_actuator_power"]),
    ("return", "return", "-", lambda m, r: r),
)
METRIC_KEYS: tuple[str, ...] = tuple(k for k, *_ in METRICS)


def confidence_interval(x: Sequence[float] | np.ndarray, level: float = 0.95) -> tuple[float, float, float]:
    """``(mean, low, high)``: Student t interval of the mean (NaN bounds for fewer than 2 values)."""
    import scipy.stats  # noqa: PLC0415

    a = np.asarray(x, dtype=float)
    mean = float(np.mean(a))
    if len(a) < 2:
        return mean, float("nan"), float("nan")
    sem = float(scipy.stats.sem(a))
    if sem == 0.0:
        return mean, mean, mean
    lo, hi = scipy.stats.t.interval(level, len(a) - 1, loc=mean, scale=sem)
    return mean, float(lo), float(hi)


def episode_values(metrics: list[dict[str, Any]], returns: np.ndarray) -> dict[str, np.ndarray]:
    """Each metric per episode."""
    return {key: np.array([f(m, float(r)) for m, r in zip(metrics, returns, strict=True)], dtype=float)
            for key, _, _, f in METRICS}


def summarize(results: dict[str, Any], reference: str = "passive") -> list[dict[str, Any]]:
    """One row per policy (in order): means, 95 % CIs and changes against ``reference``, SI units."""
    values = {name: episode_values(res.metrics, res.returns) for name, res in results.items()}
    ref = values.get(reference)
    rows = []
    for name, vals in values.items():
        row: dict[str, Any] = {"policy": name, "episodes": len(vals["weighted_rms"])}
        for key in METRIC_KEYS:
            mean, lo, hi = confidence_interval(vals[key])
            row[f"{key}_mean"] = mean
            row[f"{key}_ci_low"] = lo
            row[f"{key}_ci_high"] = hi
            base = float(np.mean(ref[key])) if ref is not None else float("nan")
            row[f"{key}_change_pct"] = 100.0 * (mean - base) / abs(base) if base and math.isfinite(base) else float("nan")
        rows.append(row)
    return rows


def columns() -> list[str]:
    cols = ["policy", "episodes"]
    for key in METRIC_KEYS:
        cols += [f"{key}_mean", f"{key}_ci_low", f"{key}_ci_high", f"{key}_change_pct"]
    return cols


def _pct(v: float) -> str:
    return "-" if not math.isfinite(v) else f"{v:+.1f}"


def format_table(rows: list[dict[str, Any]], reference: str = "passive") -> str:
    """The printed table (travel in mm; changes in % against ``reference``); the rotational comfort
    columns appear where the vehicle has those dofs."""
    dofs = [d for d in BODY_DOF_TABLE if d.comfort is not None
            and any(math.isfinite(r.get(f"{d.name}_weighted_rms_mean", math.nan)) for r in rows)]
    rot = [f"{d.name}_weighted_rms" for d in dofs]
    head = ["policy", "a_w RMS m/s^2 [95% CI]", "d%"]
    for d in dofs:
        head += [f"{d.name} {d.comfort.weighting if d.comfort else ''} {d.unit}/s^2", "d%"]
    head += ["MTVV", "VDV", "tire load", "d%", "RMS travel mm", "d%",
             "max travel mm", "d%", "airborne %", "power W", "return [95% CI]", "d%"]
    body = []
    for r in rows:
        ci = (f" [{r['weighted_rms_ci_low']:.3f}, {r['weighted_rms_ci_high']:.3f}]"
              if math.isfinite(r["weighted_rms_ci_low"]) else "")
        rci = (f" [{r['return_ci_low']:.0f}, {r['return_ci_high']:.0f}]" if math.isfinite(r["return_ci_low"]) else "")
        body.append([
            r["policy"], f"{r['weighted_rms_mean']:.3f}{ci}", _pct(r["weighted_rms_change_pct"]),
            *[c for k in rot for c in (f"{r[f'{k}_mean']:.3f}", _pct(r[f"{k}_change_pct"]))],
            f"{r['mtvv_mean']:.3f}", f"{r['vdv_mean']:.3f}", f"{r['tire_load_mean']:.4f}", _pct(r["tire_load_change_pct"]),
            f"{1e3 * r['rms_travel_mean']:.2f}", _pct(r["rms_travel_change_pct"]),
            f"{1e3 * r['max_travel_mean']:.1f}", _pct(r["max_travel_change_pct"]), f"{r['airborne_mean']:.2f}",
            f"{r['power_mean']:.1f}", f"{r['return_mean']:.1f}{rci}", _pct(r["return_change_pct"]),
        ])
    widths = [max(len(h), *(len(b[i]) for b in body)) for i, h in enumerate(head)]
    lines = ["  ".join(h.ljust(w) if i == 0 else h.rjust(w) for i, (h, w) in enumerate(zip(head, widths, strict=True)))]
    lines.append("  ".join("-" * w for w in widths))
    for b in body:
        lines.append("  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(b, widths, strict=True))))
    n = rows[0]["episodes"] if rows else 0
    lines.append(f"({n} episodes per policy; d% = change against {reference}; tire load = RMS dynamic tire load / "
                 "static load, worst corner; return = sum of rewards)")
    return "\n".join(lines)


def _clean(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (str, int, bool)) or obj is None:
        return obj
    return repr(obj)


def write_csv(rows: list[dict[str, Any]], path: Path) -> Path:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=columns())
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in columns()})
    return path


def write_json(rows: list[dict[str, Any]], results: dict[str, Any], meta: dict[str, Any], path: Path) -> Path:
    data = {
        **meta,
        "units": {key: unit for key, _, unit, _ in METRICS},
        "summary": rows,
        "episodes": {name: [{**m, "return": float(r)} for m, r in zip(res.metrics, res.returns, strict=True)]
                     for name, res in results.items()},
    }
    path.write_text(json.dumps(_clean(data), indent=2), encoding="utf-8")
    return path
