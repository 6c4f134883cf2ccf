"""The compiled step's chunks of rows (suspension_env/envs/kernels.py): a chunk's rows run as the lanes of its loops
(:data:`~suspension_env.envs.kernels.CHUNK` rows, column-major), which changes the order of the loops, not of any
sum.

- The lanes' product :func:`~suspension_env.envs.kernels._vecmat_lanes` is the row's product
  :func:`~suspension_env.envs.kernels._vecmat` lane by lane, to the bit, and NumPy's ``V.T @ M`` to rounding.
- A vector env whose first chunk runs as lanes and whose last one row by row steps its envs as the single env
  seeded ``seed + i`` steps: observations, rewards and the per-step info, to rounding (the vector env's road
  synthesis and, with randomization, its column basis over several parameter sets, round differently from the
  single env's; a row in the wrong lane or column differs in the leading digit), also where the parameter sets
  differ inside a chunk (randomization: row by row) and where the road is rough enough for exact steps.
- The single env's calls of the compiled function itself (``kernels.entry_point``, past the dispatcher) step its
  episode as the dispatcher's, to the bit.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.envs import kernels

Q, H = "suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0"
STEPS = 40
#: a rough road with bump stops: some periods take the exact physics steps
ROUGH = {"road": {"classes": ["G", "H"], "speed_range": [15.0, 30.0]}, "contact": "one_sided",
         "vehicle_overrides": {"bump_stops": {"compression": 0.03, "extension": 0.03, "stiffness": 200000.0}}}
RANDOM = {"randomization": {"ms": [300.0, 400.0], "cs": [1000.0, 3000.0]}}


@pytest.mark.parametrize(("m_in", "w", "lanes"), [(26, 64, 64), (49, 150, 17), (7, 5, 16), (3, 2, 40)])
def test_the_lanes_product_is_the_rows_product(m_in, w, lanes):
    rng = np.random.default_rng(m_in)
    M = rng.standard_normal((m_in, w))
    V = rng.standard_normal((m_in, lanes))
    P = np.full((w, lanes), np.nan)
    kernels._vecmat_lanes(P, V, M)
    y = np.empty(w)
    for lane in range(lanes):
        kernels._vecmat(y, np.ascontiguousarray(V[:, lane]), M)
        np.testing.assert_array_equal(P[:, lane], y)
    np.testing.assert_allclose(P, M.T @ V, rtol=1e-12, atol=1e-12 * np.abs(M).sum())


def _run(env: gym.Env | gym.vector.VectorEnv, actions: np.ndarray) -> list[np.ndarray]:
    out = []
    for a in actions:
        obs, reward, _, _, info = env.step(a.astype(np.float32))
        terms = [np.asarray(v, dtype=float) for _, v in sorted({**info["reward_terms"], **info["cost"]}.items())]
        out += [np.asarray(obs), np.asarray(reward, dtype=float), np.stack(terms, axis=-1),
                np.asarray(info["body_acceleration"], dtype=float)]
    return out


@pytest.mark.parametrize(("env_id", "kw"), [(Q, {}), (H, {}), (Q, RANDOM), (Q, {"config": ROUGH})],
                         ids=["quarter", "half", "randomized", "rough"])
def test_a_vector_env_in_chunks_steps_as_the_single_envs(env_id, kw):
    n = kernels.CHUNK + 5  # a whole chunk (lanes), and 5 rows (row by row)
    rows = [0, kernels.CHUNK - 1, kernels.CHUNK, n - 1]
    vec = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)
    vec.reset(seed=11)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.2, 1.2, (STEPS, *vec.action_space.shape))
    got = _run(vec, actions)
    for i in rows:
        single = gym.make(env_id, **kw)
        single.reset(seed=11 + i)
        want = _run(single, actions[:, i])
        for g, w in zip(got, want, strict=True):
            np.testing.assert_allclose(g[i], w, rtol=1e-12, atol=1e-15)
    if kw.get("config") is ROUGH:  # some periods took the exact steps
        assert vec.unwrapped.core.kernel_rows < n * STEPS


def test_the_single_envs_compiled_entry_steps_as_the_dispatcher():
    """The single env calls :func:`~suspension_env.envs.kernels.run` through its compiled function after the first
    step (``kernels.entry_point``): its episode is the one of the same env stepped through the dispatcher."""
    rng = np.random.default_rng(3)
    actions = rng.uniform(-1.2, 1.2, (STEPS, 1))
    runs = []
    for entry in (True, False):
        env = gym.make(Q)
        env.reset(seed=5)
        core = env.unwrapped.core
        runs.append(_run(env, actions[:2]))  # the first step resolves the compiled function
        if entry:
            assert core._run1 is not kernels.run
        else:
            core._run1 = kernels.run
        runs[-1] += _run(env, actions[2:])
    for a, b in zip(*runs, strict=True):
        np.testing.assert_array_equal(a, b)
    assert kernels.entry_point(_run, (1, 2)) is _run  # not a Numba dispatcher: itself
