"""Designs side by side (suspension_env/benchmark/designs.py): each design's returns in a shared env are those of
its own rollout in an env of its own (the reference: evaluation.rollout, one design, as tune ran before)."""

from __future__ import annotations

import numpy as np
import pytest

from suspension_env.benchmark.designs import DesignBatch
from suspension_env.controllers import LQR, Skyhook
from suspension_env.evaluation.rollout import rollout
from suspension_env.tasks import get_task
from suspension_env.tasks.references import reference_env

SEED = 1_000_000  # training seeds (tune's default block)


def _alone(task, name, cls, kwargs, episodes):
    env = reference_env(get_task(task), name, num_envs=episodes, info_signals=True)
    try:
        return rollout(env, cls(env, **kwargs), episodes, SEED, record=0).returns
    finally:
        env.close()


@pytest.mark.parametrize("task, name, cls, designs", [
    ("quarter_class_c", "lqr", LQR, [{}, {"reward": {"travel": 40.0}}, {"reward": {"tire_load": 5.0}}]),
    ("quarter_severe", "skyhook", Skyhook, [{}, {"zeta_sky": 0.2}, {"zeta_sky": 1.5}]),
])
def test_designs_side_by_side_return_what_each_returns_alone(task, name, cls, designs):
    batch = DesignBatch(get_task(task), name, episodes=3, first_seed=SEED)
    try:
        assert batch.per_batch == 512 // 3
        got = batch.returns(designs)
    finally:
        batch.close()
    for kwargs, returns in zip(designs, got, strict=True):
        np.testing.assert_allclose(returns, _alone(task, name, cls, kwargs, 3), rtol=1e-9, atol=0)
    assert len({round(float(np.mean(r)), 6) for r in got}) == len(designs)  # the designs do differ


def test_a_design_that_cannot_be_built_keeps_its_error_and_the_others_their_returns():
    batch = DesignBatch(get_task("quarter_class_c"), "lqr", episodes=2, first_seed=SEED)
    try:
        good, bad, also = batch.returns([{}, {"reward": {"travel": -1.0}}, {"reward": {"travel": 40.0}}])
    finally:
        batch.close()
    assert isinstance(bad, ValueError) and "travel" in str(bad)
    np.testing.assert_allclose(good, _alone("quarter_class_c", "lqr", LQR, {}, 2), rtol=1e-9, atol=0)
    np.testing.assert_allclose(also, _alone("quarter_class_c", "lqr", LQR, {"reward": {"travel": 40.0}}, 2),
                               rtol=1e-9, atol=0)


def test_a_sampling_mpc_runs_its_designs_one_by_one():
    # its samples are drawn per car from one generator: beside other designs its draws would change
    batch = DesignBatch(get_task("quarter_class_c"), "mpc_rt", episodes=2, first_seed=SEED)
    try:
        assert batch.per_batch == 1
    finally:
        batch.close()


def test_rollout_takes_one_seed_per_episode_and_refuses_another_count():
    env = reference_env(get_task("quarter_class_c"), "lqr", num_envs=2, info_signals=True)
    try:
        policy = LQR(env)
        by_list = rollout(env, policy, 3, [SEED + 2, SEED, SEED + 1], record=0).returns
        by_int = rollout(env, policy, 3, SEED, record=0).returns
        np.testing.assert_allclose(by_list, by_int[[2, 0, 1]], rtol=1e-12, atol=0)
        with pytest.raises(ValueError, match="one seed per episode"):
            rollout(env, policy, 3, [SEED, SEED + 1], record=0)
    finally:
        env.close()
