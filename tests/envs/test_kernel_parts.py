"""A wide call in parts on Numba's threads (``num_threads`` > 1, :func:`suspension_env.envs.kernels.run_parts`).

Each car's control period is the same computation whichever part, and so whichever thread, takes it: the parts
share no row, no work space and no counter. So a vector env with ``num_threads=2`` steps, resets (the warm-up's
lean periods run in parts too) and records its episodes as the same env with one thread, to the bit, also where
some rows of a part take the exact physics steps (a rough road with bump stops), where the rows' parameter sets
differ (randomization), and where a part is shorter than a chunk. Its rows at the parts' edges step as the single
envs seeded ``seed + i`` (to rounding, as in ``test_kernel_lanes.py``), an independent check of the rows' places;
on the rough road, where a call's rows take both paths (the kernel finishes the one-matrix rows, the exact rows are
finished alone afterwards), every row does, with one thread and with two.
A bad action or a step past the road is refused before any part runs: no env changes. ``num_threads`` is checked.
"""

from __future__ import annotations

import gymnasium as gym
import numba
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.envs import kernels

Q, H = "suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0"
STEPS = 30
ROUGH = {"road": {"classes": ["G", "H"], "speed_range": [15.0, 30.0]}, "contact": "one_sided",
         "vehicle_overrides": {"bump_stops": {"compression": 0.03, "extension": 0.03, "stiffness": 200000.0}}}
RANDOM = {"randomization": {"ms": [300.0, 400.0], "cs": [1000.0, 3000.0]}}
#: a whole chunk and 7 rows in the second part (the parts' rows are rounded up to whole chunks)
N = 2 * kernels.CHUNK + 7
needs_two = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="Numba's pool has one thread")


def _vec(env_id: str, threads: int, n: int = N, **kw: object) -> gym.vector.VectorEnv:
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", num_threads=threads, **kw)


def _episode(env: gym.vector.VectorEnv, actions: np.ndarray) -> list[np.ndarray]:
    """Observations, rewards, every numeric info array of each step, and env 0's and the last env's metrics."""
    obs, _ = env.reset(seed=21)
    out = [obs]
    for a in actions:
        obs, reward, _, _, info = env.step(a.astype(np.float32))
        out += [obs, reward] + [np.asarray(v, dtype=float) for _, v in sorted(_flat(info).items())]
    for i in (0, env.num_envs - 1):  # the metrics, their ratings as words
        m = _flat(env.unwrapped.episode_metrics(i))
        out += [np.asarray(v, dtype=float) for k, v in sorted(m.items()) if k != "comfort"]
        out.append(np.array([len(w) for w in m["comfort"]]))
    return out


def _flat(d: dict, pre: str = "") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, pre + k + "."))
        elif not (isinstance(v, np.ndarray) and v.dtype == object):
            out[pre + k] = v
    return out


@needs_two
@pytest.mark.parametrize(("env_id", "kw"), [(Q, {}), (H, {"info_signals": True}), (Q, RANDOM), (Q, {"config": ROUGH})],
                         ids=["quarter", "half-signals", "randomized", "rough"])
def test_two_threads_step_and_reset_as_one(env_id, kw):
    rng = np.random.default_rng(4)
    one, two = _vec(env_id, 1, **kw), _vec(env_id, 2, **kw)
    actions = rng.uniform(-1.2, 1.2, (STEPS, *one.action_space.shape))
    want, got = _episode(one, actions), _episode(two, actions)
    assert len(got) == len(want)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)
    core = two.unwrapped.core
    # the last step ran in parts of a chunk each (the rows over the parts, rounded up to whole chunks): the third
    # part from row 2 * CHUNK, its 7 rows; the parts after it took none
    heads = [core._kb.I[(t + 1) * kernels.N_IP :][: kernels.N_IP] for t in range(core._kb.parts)]
    assert [(h[kernels.Ip.ROW0], h[kernels.Ip.NIDX]) for h in heads[:3]] == [
        (0, kernels.CHUNK), (kernels.CHUNK, kernels.CHUNK), (2 * kernels.CHUNK, N - 2 * kernels.CHUNK)]
    assert all(h[kernels.Ip.NIDX] == 0 for h in heads[3:])
    assert core.kernel_rows == one.unwrapped.core.kernel_rows
    if kw.get("config") is ROUGH:  # some periods took the exact steps
        assert core.kernel_rows < N * (STEPS + core.n_warm // core.K)


@needs_two
def test_the_rows_at_the_parts_edges_step_as_the_single_envs():
    vec = _vec(Q, 2)
    vec.reset(seed=11)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.2, 1.2, (STEPS, *vec.action_space.shape))
    got = [vec.step(a.astype(np.float32))[:2] for a in actions]
    for i in (0, 2 * kernels.CHUNK - 1, 2 * kernels.CHUNK, N - 1):
        single = gym.make(Q)
        single.reset(seed=11 + i)
        for (obs, reward), a in zip(got, actions[:, i], strict=True):
            o, r, *_ = single.step(a.astype(np.float32))
            np.testing.assert_array_equal(obs[i], o)  # to the bit
            assert reward[i] == r


@pytest.mark.parametrize("threads", [1, pytest.param(2, marks=needs_two)])
def test_rows_of_the_exact_steps_and_of_the_one_matrix_path_step_as_the_single_envs(threads):
    """On the rough road, periods where some rows of a call (or part) take the exact steps: the kernel finishes the
    others, the exact rows are finished alone afterwards; every row's observation, reward and info as the single
    env's."""
    vec = _vec(Q, threads, config=ROUGH)
    vec.reset(seed=11)
    core = vec.unwrapped.core
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1.0, 1.0, (STEPS, *vec.action_space.shape))
    rows0, got, mixed = core.kernel_rows, [], 0
    for a in actions:
        before = core.kernel_rows
        obs, reward, _, _, info = vec.step(a.astype(np.float32))
        mixed += 0 < core.kernel_rows - before < N
        got.append((obs, reward, info["body_acceleration"], info["reward_terms"]["comfort"]))
    assert mixed > 0 and core.kernel_rows - rows0 < N * STEPS  # some steps had rows of both kinds
    for i in range(N):
        single = gym.make(Q, config=ROUGH)
        single.reset(seed=11 + i)
        for (obs, reward, acc, comfort), a in zip(got, actions[:, i], strict=True):
            o, r, _, _, inf = single.step(a.astype(np.float32))
            np.testing.assert_array_equal(obs[i], o)  # to the bit
            assert [reward[i], acc[i], comfort[i]] == [r, inf["body_acceleration"], inf["reward_terms"]["comfort"]]


@needs_two
@pytest.mark.parametrize("bad", ["nan", "past_road"])
def test_a_refused_step_changes_no_env(bad):
    env = _vec(Q, 2, episode_duration=0.5)
    env.reset(seed=3)
    core = env.unwrapped.core
    a = np.zeros(env.action_space.shape, dtype=np.float32)
    if bad == "past_road":  # the last env at the end of its road; autoreset would reset it, so step the core
        core.k[N - 1] = core.n_ctrl
        before = (core.z.copy(), core.k.copy(), core.force.copy())
        with pytest.raises(RuntimeError, match=rf"env\(s\) \[{N - 1}\] stepped past the episode's road"):
            core.step(a)
    else:
        a[N - 1, 0] = np.nan  # in the second part
        before = (core.z.copy(), core.k.copy(), core.force.copy())
        with pytest.raises(ValueError, match="action must be finite"):
            env.step(a)
    for x, y in zip(before, (core.z, core.k, core.force), strict=True):
        np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize(("value", "error", "match"), [
    (0, ValueError, "num_threads must be an integer from 1 to"),
    (numba.config.NUMBA_NUM_THREADS + 1, ValueError, "NUMBA_NUM_THREADS"),
    (1.5, TypeError, "num_threads must be an integer"),
    (True, TypeError, "num_threads must be an integer"),
])
def test_num_threads_is_checked(value, error, match):
    with pytest.raises(error, match=match):
        _vec(Q, value, n=4)
