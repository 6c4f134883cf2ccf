"""The compiled control-period kernels against the exact NumPy physics steps."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)

IDS = ("suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0", "suspension_env/FullCar-v0")


def _pair(env_id: str, **kw):  # type: ignore[no-untyped-def]
    envs = [gym.make(env_id, episode_duration=3.0, **kw) for _ in range(2)]
    envs[1].unwrapped.core.fast_path = False  # the reference: exact physics steps only
    for e in envs:
        e.reset(seed=7)
    return envs


@pytest.mark.parametrize("env_id", IDS)
def test_kernel_equals_exact_steps_over_a_random_road_episode(env_id):
    fast, ref = _pair(env_id, info_signals=True)
    rng = np.random.default_rng(0)
    n = fast.action_space.shape[0]
    done = False
    while not done:
        a = rng.uniform(-1, 1, n).astype(np.float32)
        o0, r0, _, done, i0 = fast.step(a)
        o1, r1, _, _, i1 = ref.step(a)
        assert np.isfinite(o0).all() and np.isfinite(r0)
        np.testing.assert_allclose(o0, o1, rtol=1e-5, atol=1e-6)
        assert r0 == pytest.approx(r1, rel=1e-10, abs=1e-12)
        for key in ("tire_force", "travel", "actuator_force", "wheel_acceleration"):
            np.testing.assert_allclose(i0[key], i1[key], rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(fast.unwrapped.core.z, ref.unwrapped.core.z, rtol=1e-10, atol=1e-12)
    m0, m1 = i0["episode_metrics"], i1["episode_metrics"]
    assert m0["weighted_rms"] == pytest.approx(m1["weighted_rms"], rel=1e-10)
    assert fast.unwrapped.core.kernel_rows > 0 and ref.unwrapped.core.kernel_rows == 0


def test_kernel_path_is_taken_in_the_default_config():
    env = gym.make("suspension_env/QuarterCar-v0")
    env.reset(seed=0)
    core = env.unwrapped.core
    before = core.kernel_rows
    for _ in range(100):
        env.step(np.zeros(1, dtype=np.float32))
    assert core.kernel_rows - before == 100  # class C road, small actions: every period on the one-matrix path


def test_vector_kernel_rows_equal_single_envs():
    n = 4
    vec = gym.make_vec(IDS[1], num_envs=n, vectorization_mode="vector_entry_point", episode_duration=0.5)
    singles = [gym.make(IDS[1], episode_duration=0.5) for _ in range(n)]
    vo, _ = vec.reset(seed=3)
    so = [e.reset(seed=3 + i)[0] for i, e in enumerate(singles)]
    np.testing.assert_allclose(vo, np.stack(so), rtol=1e-6, atol=1e-6)
    rng = np.random.default_rng(1)
    for _ in range(40):
        a = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        vo, vr, _, _, _ = vec.step(a)
        for i, e in enumerate(singles):
            o, r, *_ = e.step(a[i])
            np.testing.assert_allclose(vo[i], o, rtol=1e-6, atol=1e-6)
            assert vr[i] == pytest.approx(r, rel=1e-9, abs=1e-12)


def test_non_finite_action_changes_nothing():
    env = gym.make(IDS[0])
    env.reset(seed=0)
    core = env.unwrapped.core
    z, k = core.z.copy(), core.k.copy()
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan], dtype=np.float32))
    np.testing.assert_array_equal(core.z, z)
    np.testing.assert_array_equal(core.k, k)


def test_column_basis_rebuilds_every_column_of_the_fast_matrix():
    """Invariant: each column of the one-matrix map is alpha * (an independent column) + beta * (the constant
    input), for every parameter set, and the independent columns are fewer than all of them."""
    from suspension_env.envs import kernels

    for env_id in IDS:
        env = gym.make(env_id, randomization={"ks": [15000.0, 30000.0]} if env_id == IDS[0] else {})
        env.reset(seed=1)
        core = env.unwrapped.core
        M = np.stack([core._fast_matrix(ph) for ph in core._gphys])
        prim, src, alpha, beta = kernels.column_basis(M)
        rebuilt = alpha[:, None, :] * M[:, :, prim[src]]
        rebuilt[:, -1, :] += beta
        scale = np.abs(M).max(axis=(0, 1))
        assert np.all(np.abs(rebuilt - M) <= 1e-12 * scale + 1e-300)
        assert len(prim) < M.shape[2]


def test_column_basis_keeps_independent_columns():
    from suspension_env.envs import kernels

    rng = np.random.default_rng(0)
    M = rng.normal(size=(2, 6, 5))
    M = np.concatenate([M, 3.0 * M[:, :, 1:2], M[:, :, 2:3] * 0.0 + 1.0], axis=2)  # a scaled copy, a constant
    M[:, -1, 6] = 2.5
    M[:, :-1, 6] = 0.0
    prim, src, alpha, beta = kernels.column_basis(M)
    assert prim.tolist() == [0, 1, 2, 3, 4]
    assert src[5] == 1 and alpha[:, 5] == pytest.approx([3.0, 3.0]) and beta[:, 5] == pytest.approx(0.0, abs=1e-12)
    assert (alpha[:, 6] == 0.0).all() and (beta[:, 6] == 2.5).all()
    M[1, 0, 5] += 1.0  # a copy in one parameter set only is not a copy
    assert 5 in kernels.column_basis(M)[0].tolist()


def test_column_basis_takes_each_parameter_sets_own_scale_and_constant():
    """A column that is a copy in every set with another scale in each (a force over a randomized mass), and a
    constant of another value in each set, follow from the independent columns with each set's own alpha and
    beta; every set's coefficients are those of that set alone (the sets of a batch do not change a row's)."""
    from suspension_env.envs import kernels

    rng = np.random.default_rng(1)
    M = rng.normal(size=(2, 4, 3))
    M[:, :-1, 2] = 0.0  # column 2: the constant input only, another value in each parameter set
    M[:, -1, 2] = [1.0, 2.0]
    scaled = M[:, :, 1:2] * np.array([2.0, -0.5])[:, None, None]  # column 3: column 1 times 2, and times -0.5
    M = np.concatenate([M, 2.0 * M[:, :, 2:3], scaled], axis=2)  # column 3: twice column 2 in both sets
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        prim, src, alpha, beta = kernels.column_basis(M)
    assert prim.tolist() == [0, 1]
    np.testing.assert_array_equal(alpha[:, [2, 3]], 0.0)
    np.testing.assert_array_equal(beta[:, 2], [1.0, 2.0])
    np.testing.assert_array_equal(beta[:, 3], [2.0, 4.0])
    assert src[4] == 1
    np.testing.assert_allclose(alpha[:, 4], [2.0, -0.5], rtol=1e-15)
    rebuilt = alpha[:, None, :] * M[:, :, prim[src]]
    rebuilt[:, -1, :] += beta
    np.testing.assert_allclose(rebuilt, M, rtol=0, atol=1e-12)
    for g in range(2):  # each set alone: the same coefficients, to the bit
        one = kernels.column_basis(M[g : g + 1])
        np.testing.assert_array_equal(one[0], prim)
        np.testing.assert_array_equal(one[2][0], alpha[g])
        np.testing.assert_array_equal(one[3][0], beta[g])
