"""The vector env's reset (issue 25, cheap resets) starts the episodes the single env starts.

The single env ``gym.make(env_id)`` reset with seed ``s + i`` is the reference (the evaluation's env): env ``i`` of a
native vector env reset with seed ``s`` gives the same observations and rewards over the first 50 steps, at the
first reset and at an autoreset (``reset_now``), for the quarter, half and full car and the generic env's 3-axle
truck, with more envs than a block of
the warm-up's lean periods (:data:`suspension_env.envs.core._WARM_BLOCK`). The lean warm-up leaves the state, the
seat records and the observations of a warm-up that computes the whole output row at every period, to the bit.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.envs import core as core_module
from suspension_env.envs.registration import ALL_ENV_IDS, GENERIC_ENV_ID

#: the quarter and full car's ids, and the generic one (its default vehicle, the 3-axle truck: six corners)
Q, F, V = "suspension_env/QuarterCar-v0", "suspension_env/FullCar-v0", GENERIC_ENV_ID
#: a rough road with bump stops: some warm-up periods take the exact physics steps
ROUGH = {"road": {"classes": ["G", "H"], "speed_range": [15.0, 30.0]}, "contact": "one_sided",
         "vehicle_overrides": {"bump_stops": {"compression": 0.03, "extension": 0.03, "stiffness": 200000.0}}}
STEPS = 50


def _actions(shape: tuple[int, ...]) -> np.ndarray:
    """The actions of the compared steps: a sine of each env's own phase (some beyond [-1, 1])."""
    k = np.arange(STEPS)[:, None, None]
    return (1.2 * np.sin(0.3 * k + np.arange(shape[0])[None, :, None])).repeat(shape[1], axis=2)


def _single_episode(env_id: str, seed: int | None, actions: np.ndarray, env: gym.Env | None = None,
                    config: dict | None = None) -> tuple[gym.Env, np.ndarray, np.ndarray]:
    """The single env's observations (reset and ``STEPS`` steps) and rewards with ``actions`` (STEPS, nc)."""
    if env is None:
        env = gym.make(env_id, **({"config": config} if config else {}))
    obs, _ = env.reset(seed=seed)
    return env, *_steps(env, obs, actions)


def _steps(env: gym.Env | gym.vector.VectorEnv, obs: np.ndarray, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The observations (``obs`` first) and rewards of stepping ``env`` with each of ``actions`` in turn."""
    observations, rewards = [obs], []
    for a in actions:
        obs, reward, *_ = env.step(a.astype(np.float32))
        observations.append(obs)
        rewards.append(reward)
    return np.stack(observations), np.asarray(rewards)


@pytest.mark.parametrize("env_id", ALL_ENV_IDS)
@pytest.mark.parametrize("seed", [0, 1234])
def test_vector_reset_starts_the_single_envs_episodes(env_id, seed):
    n = core_module._WARM_BLOCK + 3
    rows = [0, core_module._WARM_BLOCK - 1, core_module._WARM_BLOCK + 2]  # the first and the last block
    vec = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point")
    actions = _actions(vec.action_space.shape)
    obs, _ = vec.reset(seed=seed)
    vec_obs, vec_rewards = _steps(vec, obs, actions)
    # an autoreset of the compared envs: each starts its next episode from its own generator, as the single env
    # does at its next reset without a seed
    again = vec.reset_now(np.array(rows))
    for i in rows:
        single, obs_i, rewards_i = _single_episode(env_id, seed + i, actions[:, i])
        np.testing.assert_array_equal(vec_obs[:, i], obs_i)  # to the bit: each row is computed as on its own
        np.testing.assert_array_equal(vec_rewards[:, i], rewards_i)
        np.testing.assert_array_equal(again[i], single.reset()[0])


@pytest.mark.parametrize(("env_id", "config"), [(Q, None), (F, None), (Q, ROUGH), (V, None)],
                         ids=["quarter", "full", "rough", "truck"])
def test_the_lean_warm_up_leaves_what_the_whole_rows_leave(env_id, config, monkeypatch):
    """Warm-ups of the lean periods (in blocks of envs) and of whole output rows (all envs together, every period
    one call) give the same states, seat records, observations and first rewards, to the bit."""
    n = core_module._WARM_BLOCK + 5
    kw = {"config": config} if config else {}

    def whole_rows(self: core_module.SuspensionCore, idx: np.ndarray) -> None:
        passive = self._passive_action(idx)
        for _ in range(self.n_warm // self.K):
            self._advance(idx, passive)

    results = []
    for lean in (True, False):
        if not lean:
            monkeypatch.setattr(core_module.SuspensionCore, "_warm_up", whole_rows)
        vec = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)
        obs, _ = vec.reset(seed=7)
        core = vec.unwrapped.core
        out = [obs, core.z.copy(), core.force.copy(), core.pattern.copy(), core.recorder.seat.copy()]
        obs, reward, *_ = vec.step(np.full(vec.action_space.shape, 0.4, dtype=np.float32))
        results.append([*out, obs, reward, core.kernel_rows])
    lean, whole = results
    for a, b in zip(lean, whole, strict=True):
        np.testing.assert_array_equal(a, b)
    if config is ROUGH:  # some warm-up periods took the exact steps
        assert lean[-1] < n * (core.n_warm // core.K + 1)
