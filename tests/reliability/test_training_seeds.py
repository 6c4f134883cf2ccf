"""Training runs of different seeds draw independent env streams (issue 28): env ``i`` of a run is seeded by the
``i``-th child of ``SeedSequence(run seed)``, not ``run seed + i``, and no training env draws an evaluation
episode's stream.

The fingerprint of an env's stream is its episode's first observation (a random road and speed under the car:
two streams that share it share the episode). On the old seeding (``seed + i``) runs 0 and 1 shared 15 of their
16 streams, and run 0's env 0 drove evaluation episode 0.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from suspension_env.agents.config import train_config  # noqa: E402
from suspension_env.agents.factory import make_env  # noqa: E402

N = 16
STEPS = 50  # one episode of 0.5 s at the 10 ms control period: the next observation starts the second episode
ENV = {"config": "quarter_class_c", "episode_duration": 0.5, "warmup": 0.1}


def _config(seed: int):
    return train_config({"env_id": "suspension_env/QuarterCar-v0", "env": ENV, "num_envs": N, "seed": seed,
                         "normalize": {"observation": False, "reward": False}})


def _episode_starts(seed: int) -> np.ndarray:
    """The first observations of every env's first two episodes in a training env of run ``seed``."""
    cfg = _config(seed)
    env = make_env(cfg, N, cfg.seed, training=True)
    env.seed(cfg.seed)  # what SB3 does when the model is built (set_random_seed)
    first = env.reset()
    zero = np.zeros((N, *env.action_space.shape), dtype=np.float32)
    for _ in range(STEPS):
        obs, _, dones, _ = env.step(zero)
    env.close()
    assert dones.all(), "the episodes should all have ended together"
    return np.concatenate([first, obs])  # after the same-step autoreset, obs are the second episodes' first


def _shared(a: np.ndarray, b: np.ndarray) -> int:
    """How many rows of ``a`` equal some row of ``b``."""
    return sum(bool((np.abs(b - row).max(axis=1) == 0).any()) for row in a)


def test_runs_of_neighbouring_seeds_share_no_env_stream():
    runs = [_episode_starts(seed) for seed in (0, 1, 2)]
    for i in range(3):
        assert _shared(runs[i], runs[i]) == 2 * N  # a row equals itself: the fingerprint is exact
        assert len({row.tobytes() for row in runs[i]}) == 2 * N  # the 32 episodes of a run all differ
        for j in range(i + 1, 3):
            assert _shared(runs[i], runs[j]) == 0, f"runs seeded {i} and {j} share episodes"


def test_no_training_env_drives_an_evaluation_episode():
    """Evaluation episode ``e`` is the single env reset with ``seed=e`` (the evaluation tool's convention); the
    README's held-out episodes start at 200000. No training env of runs 0..3 starts any of them."""
    env = gym.make("suspension_env/QuarterCar-v0", **ENV)
    seeds = [*range(0, 64), *range(200000, 200032)]
    episodes = np.array([env.reset(seed=s)[0] for s in seeds])
    env.close()
    for run in range(4):
        assert _shared(_episode_starts(run)[:N], episodes) == 0, f"run {run} trains on evaluation episodes"


def test_evaluation_envs_keep_the_episode_seeds():
    """The periodic evaluation's env ``i`` is still the episode seeded ``seed + i``, as the evaluation tool's."""
    cfg = _config(0)
    env = make_env(cfg, 4, 300, training=False)
    env.seed(300)
    obs = env.reset()
    env.close()
    single = gym.make("suspension_env/QuarterCar-v0", **ENV)
    expected = np.array([single.reset(seed=300 + i)[0] for i in range(4)])
    single.close()
    np.testing.assert_array_equal(obs, expected)


class _Context(dict):
    """RLlib's EnvContext as the creator reads it: the env config and the env runner's index."""

    def __init__(self, config: dict, worker_index: int) -> None:
        super().__init__(config)
        self.worker_index = worker_index


def _rllib_starts(seed: int, worker: int, n: int = 4) -> np.ndarray:
    from suspension_env.agents.rllib import _creator

    env = _creator(_Context({"env_id": "suspension_env/QuarterCar-v0", "num_envs": n, **ENV}, worker))
    obs, _ = env.reset(seed=seed)  # RLlib's first reset of an env runner: one integer seed
    env.close()
    return obs


def test_rllib_env_runners_draw_independent_streams():
    from suspension_env.agents.seeding import independent_seeds

    # env runner w, seeded s, draws the children of SeedSequence(s, spawn_key=(w,)) ...
    direct = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=4, vectorization_mode="vector_entry_point", **ENV)
    want, _ = direct.reset(seed=independent_seeds(7, 4, stream=1))
    direct.close()
    one = _rllib_starts(7, 1)
    np.testing.assert_array_equal(one, want)
    # ... so two runners, and runs seeded s and s + 1 (RLlib's offsets), share no stream
    starts = np.concatenate([one, _rllib_starts(7, 2), _rllib_starts(8, 1)])
    assert len({row.tobytes() for row in starts}) == len(starts)
    plain = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=4, vectorization_mode="vector_entry_point", **ENV)
    offset, _ = plain.reset(seed=7)  # the old seeding: env i of seed 7 is episode 7 + i of an evaluation
    plain.close()
    assert not any((offset == row).all(axis=1).any() for row in starts)
