"""A wide reset's roads in parts on several threads (suspension_env/envs/threads.py, ``num_threads`` > 1).

``at_once`` runs its calls at the same time (two calls that each wait for the other both return), gives their
results in order, and raises a call's exception only after every call has ended. A vector env's reset with two
threads draws the same episodes as with one, to the bit: each episode's road comes from its own generator,
whichever part makes it (the FFT roads, the bank's windows, two-track pairs). A reset refused for its options
writes no road on any thread: the env steps on as an env that never saw it.
"""

from __future__ import annotations

import threading

import gymnasium as gym
import numba
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.envs.core import REALIZE_PARTS_MIN
from suspension_env.envs.threads import at_once

needs_two = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="Numba's pool has one thread")


@needs_two
def test_the_calls_run_at_the_same_time_and_their_results_come_in_order():
    meet = threading.Barrier(2, timeout=120.0)  # each call waits for the other: only calls run at once both return

    def call(x: int) -> int:
        meet.wait()
        return x * 10

    assert at_once([lambda: call(1), lambda: call(2)]) == [10, 20]
    assert at_once([lambda: 7]) == [7]


@needs_two
@pytest.mark.parametrize("which", [0, 1])
def test_an_exception_comes_after_every_call_has_ended(which):
    ended = []

    def call(i: int) -> int:
        if i == which:
            raise KeyError(f"call {i}")
        ended.append(i)
        return i

    with pytest.raises(KeyError, match=f"call {which}"):
        at_once([lambda: call(0), lambda: call(1)])
    assert ended == [1 - which]


def _vec(env_id: str, n: int, threads: int, **kw: object) -> gym.vector.VectorEnv:
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", num_threads=threads, **kw)


@needs_two
@pytest.mark.parametrize(("env_id", "kw"), [
    ("suspension_env/QuarterCar-v0", {"road": {"classes": ["B", "E"], "speed_range": [10.0, 30.0]}}),
    ("suspension_env/QuarterCar-v0", {"road": {"synthesis": "bank"}}),
    ("suspension_env/FullCar-v0", {"road": {"synthesis": "bank"}}),
    ("suspension_env/FullCar-v0", {}),
], ids=["fft", "bank", "pairs-bank", "pairs-fft"])
def test_a_reset_in_parts_draws_the_episodes_of_one_thread(env_id, kw):
    n = REALIZE_PARTS_MIN + 3  # two parts of 9 and 10 episodes
    one, two = _vec(env_id, n, 1, **kw), _vec(env_id, n, 2, **kw)
    for seed in (5, 6):
        o1, i1 = one.reset(seed=seed)
        o2, i2 = two.reset(seed=seed)
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_array_equal(i1["speed"], i2["speed"])
        c1, c2 = one.unwrapped.core, two.unwrapped.core
        np.testing.assert_array_equal(c1.zr, c2.zr)
        np.testing.assert_array_equal(c1.z, c2.z)
        assert c1.road_class == c2.road_class


@needs_two
def test_a_refused_reset_in_parts_writes_no_road():
    """A speed above the bound (``options['speed']``) is refused before any part writes a road: the env steps on its
    episodes as its twin does."""
    n = REALIZE_PARTS_MIN + 4
    env, twin = _vec("suspension_env/QuarterCar-v0", n, 2), _vec("suspension_env/QuarterCar-v0", n, 1)
    for e in (env, twin):
        e.reset(seed=9)
        e.step(np.zeros(e.action_space.shape, dtype=np.float32))
    zr = env.unwrapped.core.zr.copy()
    with pytest.raises(ValueError, match=r"options\['speed'\]"):
        env.reset(options={"speed": 1e6})
    np.testing.assert_array_equal(env.unwrapped.core.zr, zr)
    a = np.full(env.action_space.shape, 0.3, dtype=np.float32)
    for _ in range(3):
        np.testing.assert_array_equal(env.step(a)[0], twin.step(a)[0])
