"""Scores and aggregates against hand calculations and rliable's definitions."""

from __future__ import annotations

import numpy as np
import pytest

from suspension_env.benchmark.scores import (
    aggregates,
    iqm,
    normalized,
    performance_profile,
    probability_of_improvement,
    task_score,
)


def test_normalized_puts_passive_at_0_and_the_reference_at_100():
    assert normalized(-100.0, -100.0, -80.0) == 0.0
    assert normalized(-80.0, -100.0, -80.0) == 100.0
    assert normalized(-90.0, -100.0, -80.0) == 50.0
    assert normalized(-70.0, -100.0, -80.0) == 150.0
    with pytest.raises(ValueError, match="reference return different from passive"):
        normalized(-1.0, -2.0, -2.0)


def test_a_task_score_is_exact_at_both_ends_and_its_interval_holds_a_paired_shift():
    rng = np.random.default_rng(0)
    passive = rng.normal(-1000.0, 50.0, 32)  # the road makes the returns vary far more than the policies differ
    reference = passive + 40.0
    assert task_score(reference, passive, reference)[0] == pytest.approx(100.0)
    score, (lo, hi) = task_score(passive.copy(), passive, reference)
    assert score == 0.0 and lo == 0.0 and hi == 0.0
    policy = passive + 10.0 + rng.normal(0.0, 1.0, 32)  # a quarter of the reference's gain, per episode
    score, (lo, hi) = task_score(policy, passive, reference)
    assert lo < score < hi and lo < 25.0 + 1.0 and hi > 25.0 - 1.0 and hi - lo < 10.0  # paired: the road cancels
    with pytest.raises(ValueError, match="same episodes"):
        task_score(policy[:5], passive, reference)


def test_iqm_is_the_mean_of_the_middle_half():
    assert iqm(np.arange(1.0, 9.0)) == 4.5  # 1..8: the middle half is 3, 4, 5, 6
    assert iqm(np.array([[0.0, 10.0], [10.0, 1000.0]])) == 10.0  # the outliers 0 and 1000 dropped


def test_probability_of_improvement_counts_pairs_and_ties_half():
    assert probability_of_improvement([np.array([1.0, 2.0])], [np.array([0.0, 5.0])]) == 0.5
    assert probability_of_improvement([np.array([1.0])], [np.array([1.0])]) == 0.5
    assert probability_of_improvement([np.array([3.0]), np.array([0.0])], [np.array([1.0]), np.array([1.0])]) == 0.5


def test_performance_profile_is_the_fraction_above_each_threshold():
    np.testing.assert_allclose(performance_profile(np.array([0.0, 50.0, 100.0]), np.array([25.0, 75.0, 100.0])),
                               [2 / 3, 1 / 3, 0.0])


def test_stratified_intervals_hold_the_estimate_and_collapse_without_spread():
    agg = aggregates([np.array([40.0, 50.0, 60.0]), np.array([70.0, 80.0, 90.0])])
    assert agg["iqm"] == 65.0 and agg["mean"] == 65.0 and agg["runs"] == 6
    assert agg["iqm_ci"][0] < 65.0 < agg["iqm_ci"][1]
    flat = aggregates([np.array([20.0, 20.0]), np.array([30.0, 30.0])])
    assert flat["mean_ci"] == pytest.approx((25.0, 25.0))


def test_one_run_per_task_takes_its_intervals_from_the_episodes():
    rng = np.random.default_rng(3)
    passive = rng.normal(-100.0, 10.0, 64)
    reference = passive + rng.normal(20.0, 4.0, 64)
    policy = passive + rng.normal(15.0, 4.0, 64)
    score, (lo, hi) = task_score(policy, passive, reference)  # scipy.stats.bootstrap's paired percentile interval
    agg = aggregates([np.array([score])], episodes=[(policy[None], passive, reference)])
    assert agg["ci_over"].startswith("episodes")
    width = hi - lo
    assert agg["mean_ci"] == pytest.approx((lo, hi), abs=0.1 * width)  # one task, one run: the same interval
    assert agg["iqm_ci"] == pytest.approx(agg["mean_ci"])  # the IQM of one score is the score
    # no spread over the episodes: the interval is the point (passive and reference +-1 around fixed means)
    flat = aggregates([np.array([50.0]), np.array([25.0])],
                      episodes=[(np.full((1, 4), 5.0), np.zeros(4), np.full(4, 10.0)),
                                (np.full((1, 4), 1.0), np.zeros(4), np.full(4, 4.0))])
    assert flat["mean_ci"] == pytest.approx((37.5, 37.5))


def test_one_run_without_episodes_has_no_interval_and_says_so():
    agg = aggregates([np.array([40.0]), np.array([60.0, 70.0])])
    assert np.isnan(agg["iqm_ci"]).all() and agg["ci_over"].startswith("none")
    with pytest.raises(ValueError, match="one entry per task"):
        aggregates([np.array([40.0])], episodes=[])
