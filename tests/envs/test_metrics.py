"""The episode records (:class:`suspension_env.envs.metrics.EpisodeRecorder`) start afresh at every reset.

The reference is a fresh env: a second episode's metrics, after a longer first episode in the same env, are those of
the same seed's first episode in a new env, to the bit. The reset leaves the first episode's later seat samples in
the buffer, and the metrics must read none of them.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)


def _run(env: gym.Env, steps: int) -> None:
    for k in range(steps):
        env.step(np.full(env.action_space.shape, 0.5 * np.sin(0.1 * k), dtype=np.float32))


@pytest.mark.parametrize("env_id", ["suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0"])
def test_a_second_episode_has_the_metrics_of_a_fresh_envs_first(env_id: str) -> None:
    used = gym.make(env_id).unwrapped
    used.reset(seed=3)
    _run(used, 80)  # a first episode longer than the second: its later seat samples stay in the buffer
    rec = used.core.recorder
    stale = rec.seat[0, rec.n_warm + 31 * used.core.K]
    assert stale != 0.0
    used.reset(seed=11)
    _run(used, 30)
    fresh = gym.make(env_id).unwrapped
    fresh.reset(seed=11)
    _run(fresh, 30)
    assert used.episode_metrics() == fresh.episode_metrics()
    assert rec.seat[0, rec.n_warm + 31 * used.core.K] == stale  # left as it was, and read by nothing above
