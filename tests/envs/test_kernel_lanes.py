"""The compiled step's chunks of rows (suspension_env/envs/kernels.py): a chunk's rows run as the lanes of its loops
(:data:`~suspension_env.envs.kernels.CHUNK` rows, column-major), which changes the order of the loops, not of any
sum.

- The lanes' product :func:`~suspension_env.envs.kernels._blocks_lanes`, by the row blocks that leave out the
  tables' structural zeros (:func:`~suspension_env.envs.kernels.row_blocks`), is the row's product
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
    """A table without zeros (one block a row span, every column): the row's sums, and NumPy's to rounding."""
    rng = np.random.default_rng(m_in)
    M = rng.standard_normal((m_in, w))
    V = rng.standard_normal((m_in, lanes))
    P = np.full((w, lanes), np.nan)
    blocks, cols, values = kernels.row_blocks(M[None])
    kernels._blocks_lanes(P, V, blocks.astype(float), cols.astype(float), np.ascontiguousarray(values[0]))
    y = np.empty(w)
    for lane in range(lanes):
        kernels._vecmat(y, np.ascontiguousarray(V[:, lane]), M)
        np.testing.assert_array_equal(P[:, lane], y)
    np.testing.assert_allclose(P, M.T @ V, rtol=1e-12, atol=1e-12 * np.abs(M).sum())


def _structured(rng: np.random.Generator, G: int, m_in: int, w: int) -> np.ndarray:
    """``G`` tables ``(m_in, w)`` zero where the step's are, by structure: rows zero everywhere (the previous force
    without a lag), a lower-triangular block (no output reads the road at a later sample), sparse rows (a comfort
    filter's state feeds its own channel), and entries zero in one set only."""
    Ms = rng.standard_normal((G, m_in, w))
    Ms[:, 3] = 0.0
    tri = m_in // 2
    for j in range(tri, m_in):
        Ms[:, j, : (j - tri) * w // (m_in - tri)] = 0.0
    Ms[:, 5:9, w // 3 :] = 0.0
    Ms[0, 1, ::3] = 0.0
    return Ms


@pytest.mark.parametrize(("m_in", "w", "lanes", "G"), [(26, 64, 64, 1), (49, 150, 17, 2), (87, 230, 64, 3),
                                                       (12, 5, 16, 1)])
def test_the_blocks_product_is_the_rows_product(m_in, w, lanes, G):
    """:func:`~suspension_env.envs.kernels._blocks_lanes` on the tables' row blocks
    (:func:`~suspension_env.envs.kernels.row_blocks`) leaves out entries zero in every set: each lane's sums are
    the row's (:func:`~suspension_env.envs.kernels._vecmat`) on the whole table, to the bit, in every set."""
    rng = np.random.default_rng(m_in)
    Ms = _structured(rng, G, m_in, w)
    blocks, cols, values = kernels.row_blocks(Ms)
    V = rng.standard_normal((m_in, lanes))
    y = np.empty(w)
    for g in range(G):
        P = np.full((w, lanes), np.nan)
        kernels._blocks_lanes(P, V, blocks.astype(float), cols.astype(float), np.ascontiguousarray(values[g]))
        for lane in range(lanes):
            kernels._vecmat(y, np.ascontiguousarray(V[:, lane]), Ms[g])
            np.testing.assert_array_equal(P[:, lane], y)
            np.testing.assert_array_equal(np.signbit(P[:, lane]), np.signbit(y))


def test_the_blocks_product_keeps_exact_cancellations():
    """Partial sums that cancel to zero and the zero terms left out after them: the row's sums, signs of zero
    included (a sum started at 0.0 never becomes -0, so adding the zero terms changes nothing)."""
    M = np.array([[1.0, 2.0, 0.0], [1.0, -2.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 4.0], [0.0, 1.0, 0.0]])
    V = np.array([[1.0, -3.0], [-1.0, 3.0], [5.0, -5.0], [-0.5, 0.5], [2.0, -2.0]])
    blocks, cols, values = kernels.row_blocks(M[None])
    P = np.full((3, 2), np.nan)
    kernels._blocks_lanes(P, V, blocks.astype(float), cols.astype(float), np.ascontiguousarray(values[0]))
    y = np.empty(3)
    for lane in range(2):
        kernels._vecmat(y, np.ascontiguousarray(V[:, lane]), M)
        np.testing.assert_array_equal(P[:, lane], y)
        np.testing.assert_array_equal(np.signbit(P[:, lane]), np.signbit(y))
    assert P[0, 0] == 0.0 and not np.signbit(P[0, 0])  # 1 - 1, then zeros: +0


@pytest.mark.parametrize(("m_in", "w", "G"), [(26, 64, 1), (49, 150, 2), (87, 230, 3)])
def test_the_row_blocks_hold_every_nonzero_once_in_row_order(m_in, w, G):
    """Every entry not zero in some set is in exactly one block, with its value in every set; a column's blocks
    come in the order of their rows; and the blocks cost no more than four dense rows a pass (the cost
    :func:`~suspension_env.envs.kernels.row_blocks` minimises: ``rows + 2`` per column of a block)."""
    Ms = _structured(np.random.default_rng(w), G, m_in, w)
    blocks, cols, values = kernels.row_blocks(Ms)
    seen = np.zeros((m_in, w), dtype=np.int64)
    last_row = np.full(w, -1)
    for j, nj, c0, c1, o in blocks:
        assert nj in kernels.BLOCK_ROWS and j + nj <= m_in
        for q in range(c0, c1):
            s = cols[q]
            assert last_row[s] < j  # the column's blocks in row order
            last_row[s] = j + nj - 1
            seen[j : j + nj, s] += 1
            np.testing.assert_array_equal(values[:, o + (q - c0) * nj : o + (q - c0 + 1) * nj], Ms[:, j : j + nj, s])
    nonzero = (Ms != 0.0).any(axis=0)
    assert (seen <= 1).all() and (seen[nonzero] == 1).all()
    dense = sum(w * (min(4, m_in - j) + 2) for j in range(0, m_in, 4))
    assert sum((c1 - c0) * (nj + 2) for _, nj, c0, c1, _ in blocks) <= dense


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
    vec = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)
    vec.reset(seed=11)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.2, 1.2, (STEPS, *vec.action_space.shape))
    got = _run(vec, actions)
    for i in range(n):
        single = gym.make(env_id, **kw)
        single.reset(seed=11 + i)
        want = _run(single, actions[:, i])
        for g, w in zip(got, want, strict=True):  # to the bit, with the randomized rows' parameter sets too
            np.testing.assert_array_equal(g[i], w)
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
