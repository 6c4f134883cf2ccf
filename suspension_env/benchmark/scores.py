"""Normalized task scores and their aggregates over tasks and training seeds.

A policy's score on a task is ``100 (R - R_passive) / (R_ref - R_passive)`` from the mean returns on the task's
held-out episodes: 0 is passive, 100 the task's best classical reference of the policy's information class.
Its 95 % interval is a paired bootstrap over the episodes (the policy, passive and the reference drove the same
episodes; ``scipy.stats.bootstrap`` with ``paired=True``).

The aggregates follow rliable's definitions (Agarwal et al., 2021, "Deep RL at the edge of the statistical
precipice"): the interquartile mean (IQM, the mean of the middle 50 % of all runs' scores), the mean, the
probability of improvement of one policy over another, and performance profiles, with stratified bootstrap
95 % intervals (training seeds resampled within each task). rliable 1.2.0 itself does not import here: its
``arch`` dependency (< 8) fails against pandas 3 (``deprecate_kwarg() missing 1 required positional
argument``), so the definitions are computed with NumPy and ``scipy.stats.bootstrap``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import stats

#: bootstrap resamples for every interval
RESAMPLES = 2000
CONFIDENCE = 0.95


def normalized(value: float | np.ndarray, passive: float, reference: float) -> float | np.ndarray:
    """``100 (value - passive) / (reference - passive)``; the reference must differ from passive."""
    gap = reference - passive
    if not np.isfinite(gap) or gap == 0:
        raise ValueError(f"a score needs a reference return different from passive's (passive {passive}, "
                         f"reference {reference})")
    return 100.0 * (np.asarray(value) - passive) / gap


def task_score(policy: np.ndarray, passive: np.ndarray, reference: np.ndarray,
               seed: int = 0) -> tuple[float, tuple[float, float]]:
    """The score of the policy's episode returns, and its paired-bootstrap 95 % interval."""
    p, z, r = (np.asarray(a, dtype=float) for a in (policy, passive, reference))
    if not (p.shape == z.shape == r.shape and p.ndim == 1 and p.size >= 2):
        raise ValueError(f"task_score needs three 1-D arrays of the same episodes (>= 2), got shapes "
                         f"{p.shape}, {z.shape}, {r.shape}")

    def ratio(a: np.ndarray, b: np.ndarray, c: np.ndarray, axis: int = -1) -> np.ndarray:
        return 100.0 * (a.mean(axis) - b.mean(axis)) / (c.mean(axis) - b.mean(axis))

    score = float(normalized(p.mean(), z.mean(), r.mean()))
    res = stats.bootstrap((p, z, r), ratio, paired=True, vectorized=True, n_resamples=RESAMPLES,
                          confidence_level=CONFIDENCE, method="percentile", rng=np.random.default_rng(seed))
    return score, (float(res.confidence_interval.low), float(res.confidence_interval.high))


def iqm(scores: np.ndarray) -> float:
    """The interquartile mean of all scores (rliable's ``aggregate_iqm``: the 25 % trimmed mean)."""
    return float(stats.trim_mean(np.ravel(scores), 0.25))


def _stratified(per_task: Sequence[np.ndarray], statistic, seed: int) -> tuple[float, float]:
    """Stratified bootstrap interval of ``statistic`` over the tasks' run scores (runs resampled per task)."""
    samples = tuple(np.asarray(s, dtype=float) for s in per_task)
    res = stats.bootstrap(samples, lambda *xs: statistic(np.concatenate(xs)), vectorized=False,
                          n_resamples=RESAMPLES, confidence_level=CONFIDENCE, method="percentile",
                          rng=np.random.default_rng(seed))
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def _over_episodes(episodes: Sequence[tuple[np.ndarray, np.ndarray, np.ndarray]], seed: int) -> dict[str, tuple]:
    """Stratified bootstrap intervals of the IQM and the mean over the *episodes*: per task, one resample of its
    episode indices is shared by every run, passive and the reference (the paired design), every run's score is
    recomputed from the resampled means, and the statistics are taken over all runs' scores."""
    rng = np.random.default_rng(seed)
    draws = []
    for runs, passive, reference in episodes:
        runs = np.atleast_2d(np.asarray(runs, dtype=float))
        n = passive.size
        idx = rng.integers(0, n, size=(RESAMPLES, n))
        z, r = passive[idx].mean(axis=1), reference[idx].mean(axis=1)
        p = runs[:, idx].mean(axis=2)  # (runs, resamples)
        draws.append((100.0 * (p - z) / (r - z)).T)  # (resamples, runs)
    s = np.concatenate(draws, axis=1)
    a = (1 - CONFIDENCE) / 2 * 100

    def interval(values: np.ndarray) -> tuple[float, float]:
        lo, hi = np.percentile(values, [a, 100 - a])
        return float(lo), float(hi)

    return {"iqm_ci": interval(stats.trim_mean(s, 0.25, axis=1)), "mean_ci": interval(s.mean(axis=1))}


def aggregates(per_task: Sequence[np.ndarray], seed: int = 0,
               episodes: Sequence[tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None) -> dict[str, object]:
    """IQM and mean of the runs' scores (one array of training-seed scores per task) with stratified 95 %
    intervals, and the median.

    The intervals resample the training seeds within each task (rliable's stratified bootstrap) when every task
    has two runs or more. With one run on some task there is no spread of seeds to resample; then, given
    ``episodes`` (per task: the runs' episode returns ``(runs, n)``, passive's and the reference's ``(n,)``), they
    resample the episodes within each task instead, and ``ci_over`` says which; without ``episodes`` they are NaN.
    """
    allruns = np.concatenate([np.ravel(s) for s in per_task])
    out: dict[str, object] = {"iqm": iqm(allruns), "mean": float(allruns.mean()), "median": float(np.median(allruns)),
                              "runs": int(allruns.size), "tasks": len(per_task)}
    if min(np.size(s) for s in per_task) >= 2:
        out |= {"iqm_ci": _stratified(per_task, iqm, seed),
                "mean_ci": _stratified(per_task, lambda x: float(np.mean(x)), seed),
                "ci_over": "training seeds (stratified bootstrap within tasks)"}
    elif episodes is not None:
        if len(episodes) != len(per_task):
            raise ValueError(f"aggregates: episodes must give one entry per task ({len(per_task)}), got {len(episodes)}")
        out |= _over_episodes(episodes, seed) | {"ci_over": "episodes (one run on some task: stratified paired "
                                                            "bootstrap of the episodes within tasks)"}
    else:
        out |= {"iqm_ci": (math.nan, math.nan), "mean_ci": (math.nan, math.nan), "ci_over": "none (one run per task)"}
    return out


def probability_of_improvement(x: Sequence[np.ndarray], y: Sequence[np.ndarray]) -> float:
    """P(X > Y): per task, the probability that a run of X scores above a run of Y (ties count half; the
    Mann-Whitney U statistic over ``n m``), averaged over the tasks (rliable's definition)."""
    out = []
    for a, b in zip(x, y, strict=True):
        a, b = np.ravel(a)[:, None], np.ravel(b)[None, :]
        out.append(float(((a > b) + 0.5 * (a == b)).mean()))
    return float(np.mean(out))


def performance_profile(scores: np.ndarray, thresholds: np.ndarray) -> np.ndarray:
    """The fraction of runs whose score exceeds each threshold (rliable's run-score distribution)."""
    s = np.ravel(scores)[:, None]
    return (s > np.asarray(thresholds)[None, :]).mean(axis=0)
