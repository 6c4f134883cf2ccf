"""Issue 28: sizes and times bounded, controllers that refuse what they cannot do, model files read
safely, and nothing accepted silently.

Every case is refused by name (the parameter, key, flag or file) and says what is allowed. The expected
numbers are worked out here by hand or measured here; nothing is timed.
"""

from __future__ import annotations

import os
import shutil
import tracemalloc
import warnings

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.envs import FullCarEnv, HalfCarEnv, QuarterCarEnv, QuarterCarVectorEnv, env_config
from suspension_env.evaluation.policies import PRETRAINED_DIR

QC = "suspension_env/QuarterCar-v0"
STATE = {"mode": "state"}
SHORT = {"warmup": 0.2, "episode_duration": 0.5}
BUMP = {"type": "half_sine_bump", "height": 0.05, "length": 1.0, "start": 5.0}


def peak_bytes(fn):
    """``fn()``'s result and the peak of the memory traced while it ran."""
    tracemalloc.start()
    try:
        out = fn()
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    return out, peak


def refused_with_little_memory(fn, error=ValueError, most=50e6):
    """``fn()`` must raise ``error`` before it allocates: less than ``most`` bytes traced. Returns the message."""
    tracemalloc.start()
    try:
        with pytest.raises(error) as exc:
            fn()
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    assert peak < most, f"{peak / 1e6:.0f} MB allocated before the refusal"
    return str(exc.value)


# ---- the MPCs' horizons -----------------------------------------------------------------------------------
def test_linear_mpc_horizon_is_bounded_by_the_memory_of_its_qp():
    from suspension_env.controllers import LinearMPC

    env = QuarterCarEnv(observation=STATE)
    # 10**6 periods: the prediction alone is (H + 1) x 13 x H values = 94.6 TiB; refused before it is allocated
    msg = refused_with_little_memory(lambda: LinearMPC(env, horizon=10**6))
    assert "horizon must be at most" in msg and "validation.MAX_BYTES" in msg and "horizon^2" in msg
    largest = int(msg.split("at most ")[1].split()[0])
    assert 100 < largest < 10**4
    msg = refused_with_little_memory(lambda: LinearMPC(env, horizon=largest + 1))
    assert f"at most {largest} " in msg


@pytest.mark.parametrize("formulation", ["prestabilized", "sparse"])
def test_linear_mpc_memory_estimate_bounds_what_is_measured(formulation):
    """The bound is honest: the peak memory traced while a linear MPC is built stays below the estimate it is
    refused by (and within a factor 3 of it, so that it does not refuse horizons that fit)."""
    from suspension_env.controllers import LinearMPC
    from suspension_env.controllers.mpc_qp import qp_values

    env = QuarterCarEnv(observation=STATE)
    mpc, peak = peak_bytes(lambda: LinearMPC(env, horizon=150, formulation=formulation))
    estimate = qp_values(mpc.design, 150, mpc.limits, formulation) * 8
    assert estimate / 3 < peak <= estimate


# The sampling MPC's rollouts grow linearly with the horizon. Per probe car (one per candidate and road future:
# 32 x 4 = 128 by default) and period of the quarter car (10 physics samples per 10 ms period, 1 corner, no
# preview, a car-plus-filter state of 12), in float64: the probe's road and seat record at every sample
# (2 x 10), twice while the probe is built (its arrays are packed into one buffer while the originals live:
# 2 x 2 x 10), the road future at every sample (10) and at the period's end (1), the candidate's action
# perturbation, action and force (3 x 1) and its reward (1): 55 values = 440 B per period. Fixed per car: the
# records' first samples, twice (4), the future's (1 + 1), 4 copies of the state (48) and 64 of bookkeeping:
# 118 values = 944 B. Within the 1 GB bound (validation.MAX_BYTES) the longest horizon is then
# floor((1e9 - cars x 944 B) / (cars x 440 B)): 17 753 periods for one env, 8 875 for a batch of two (256
# cars), 284 088 for mpc_rt (8 samples x 1 future).
def _most_periods(cars):
    return int((1e9 - cars * 944) // (cars * 440))


def _largest(msg):
    return int(msg.split("at most ")[1].split()[0])


def test_mpc_horizon_is_bounded_by_the_memory_of_its_rollouts():
    from suspension_env.controllers import MPC

    env = QuarterCarEnv(observation=STATE)
    assert _most_periods(128) == 17753
    # 10**6 periods: 128 cars x (10**6 x 440 B + 944 B) = 56.3 GB; refused before any of it is allocated
    msg = refused_with_little_memory(lambda: MPC(env, horizon=10**6))
    assert msg.startswith("horizon must be at most 17753 periods for a batch of 1 env(s) with samples 32 and "
                          "road_samples 4")
    assert "56.3 GB" in msg and "128 probe cars" in msg and "validation.MAX_BYTES" in msg
    assert "fewer samples or fewer road_samples" in msg
    # the bound is the largest horizon accepted: one period more is refused with the same number
    assert MPC(env, horizon=17753).horizon == 17753
    msg = refused_with_little_memory(lambda: MPC(env, horizon=17754))
    assert "at most 17753 periods" in msg and "128 probe cars" in msg


@pytest.mark.parametrize(("make", "cars", "needle"), [
    (lambda: (QuarterCarVectorEnv(num_envs=2, observation=STATE), {}), 256, "a batch of 2 env(s)"),
    (lambda: (QuarterCarEnv(observation=STATE), {"samples": 16}), 64, "samples 16 and road_samples 4"),
    (lambda: (QuarterCarEnv(observation=STATE), {"samples": 32, "road_samples": 2}), 64,
     "samples 32 and road_samples 2"),
], ids=["two-envs", "16-samples", "2-futures"])
def test_mpc_horizon_bound_scales_with_its_probe_cars(make, cars, needle):
    """Twice the probe cars (a batch of two, or half the samples, or half the futures: the same cars), about half
    the horizon: the bound is per car and period, not per horizon alone."""
    from suspension_env.controllers import MPC

    env, kwargs = make()
    msg = refused_with_little_memory(lambda: MPC(env, horizon=10**6, **kwargs))
    assert needle in msg and f"({cars} probe cars" in msg
    assert _largest(msg) == _most_periods(cars)


def test_mpc_rt_horizon_bound_is_its_own_few_cars():
    from suspension_env.controllers import make_controller

    env = QuarterCarEnv(observation=STATE)
    assert _most_periods(8) == 284088
    msg = refused_with_little_memory(lambda: make_controller("mpc_rt", env, horizon=10**7))
    assert "at most 284088 periods" in msg and "samples 8 and road_samples 1" in msg and "(8 probe cars" in msg


def test_mpc_memory_estimate_bounds_what_is_measured():
    """The bound is honest: the peak memory traced while the sampling MPC plans (its probe built, its rollouts
    of every candidate and road future) stays below the estimate it is refused by (440 B per car and period,
    944 B per car; see above) and within a factor 3 of it."""
    from suspension_env.controllers import MPC

    env = QuarterCarEnv(observation=STATE)
    H = 400

    def three_steps(mpc):
        # the first step knows one road height (one future, 32 cars); from the second on the road model has a
        # variance and the 4 futures are drawn: 128 cars, the probe of the estimate
        obs, _ = env.reset(seed=0)
        for _ in range(3):
            action, _ = mpc.predict(obs)
            obs, *_ = env.step(action)
        return mpc

    three_steps(MPC(env, horizon=5))  # the kernels compiled, outside the trace
    mpc = MPC(env, horizon=H)
    _, peak = peak_bytes(lambda: three_steps(mpc))
    assert mpc.last_costs.shape == (1, 32)
    estimate = 128 * (H * 440 + 944)
    assert estimate / 3 < peak <= estimate, f"{peak / 1e6:.1f} MB traced, {estimate / 1e6:.1f} MB estimated"


# ---- the networks, the threads, the evaluation ------------------------------------------------------------
def test_net_arch_must_be_a_list():
    from suspension_env.agents.config import train_config

    with pytest.raises((TypeError, ValueError)) as exc:
        train_config({"net_arch": 64})
    assert "net_arch must be a list" in str(exc.value) and "not iterable" not in str(exc.value)


def test_a_huge_network_is_refused_by_its_memory():
    from suspension_env.agents.config import train_config

    # [100000, 100000]: the hidden weights alone are 1e10 per network, 2 networks (policy, value), float32,
    # with their gradients and Adam's two moments: 4 x 4 B x 2e10 = 320 GB (298 GiB)
    msg = refused_with_little_memory(lambda: train_config({"net_arch": [100000, 100000]}))
    assert "net_arch [100000, 100000]" in msg and "298 GiB" in msg and "1 GiB" in msg


def test_a_network_too_big_for_the_envs_observations_is_refused_before_torch_builds_it():
    from stable_baselines3.common.vec_env import DummyVecEnv
    from suspension_env.agents.config import train_config
    from suspension_env.agents.factory import make_model

    # one layer of 5e6: 480 MB counting the hidden layer alone (accepted), but on the quarter car's 6 sensor
    # observations and 1 action 2 networks x ((6 + 1) x 5e6 + (5e6 + 1)) weights x 4 copies x 4 B = 1.28 GB
    cfg = train_config({"net_arch": [5_000_000], "num_envs": 1})
    env = DummyVecEnv([lambda: QuarterCarEnv(**SHORT)])
    try:
        msg = refused_with_little_memory(lambda: make_model(cfg, env, None))
    finally:
        env.close()
    assert "net_arch [5000000]" in msg and "6 observations and 1 actions" in msg and "1.19 GiB" in msg


def test_torch_threads_are_bounded_by_the_cpus():
    from suspension_env.agents.config import train_config

    cpus = len(os.sched_getaffinity(0))
    with pytest.raises(ValueError, match=rf"torch_threads must be an integer from 1 to the {cpus} CPUs"):
        train_config({"torch_threads": 1000})
    assert train_config({"torch_threads": cpus}).torch_threads == cpus


def test_evaluate_episodes_have_a_documented_maximum(tmp_path):
    from suspension_env.evaluation import evaluate

    # the missing --out parent would be refused too, after --episodes: the episodes must be refused first
    out = tmp_path / "missing" / "out"
    with pytest.raises(ValueError, match=r"--episodes must be an integer from 1 to 10000"):
        evaluate(QC, ("passive",), episodes=100_000, out_dir=out, progress=False, plots=False)


# ---- fine physics steps -------------------------------------------------------------------------------------
class _CountingNumpy:
    """numpy, counting the elements ``abs`` touches (the residual test of every column against its candidates)."""

    def __init__(self) -> None:
        self.elements = 0

    def __getattr__(self, name):
        return getattr(np, name)

    def abs(self, x, *args, **kwargs):
        out = np.abs(x, *args, **kwargs)
        self.elements += int(np.size(out))
        return out


def _reference_column_basis(Ms, rtol=1e-13):
    """The definition: each column tested against every independent column before it (the first match wins), in
    every parameter set with that set's own alpha (from the row where the independent column is largest in the
    set), beta and tolerance (rtol of the column's size in the set); a constant in every set is a constant."""
    G, m_in, size = Ms.shape
    A, c = Ms[:, :-1, :], Ms[:, -1, :]
    prim, pivots = [], []
    src, alpha, beta = np.zeros(size, dtype=np.int64), np.ones((G, size)), np.zeros((G, size))
    for d in range(size):
        size_d = [max(np.abs(A[g, :, d]).max(initial=0.0), abs(c[g, d])) for g in range(G)]
        tol = [rtol * max(x, 1e-300) for x in size_d]
        if all(np.abs(A[g, :, d]).max(initial=0.0) <= tol[g] for g in range(G)):
            src[d], alpha[:, d], beta[:, d] = 0, 0.0, c[:, d]
            continue
        for j, (p, piv) in enumerate(zip(prim, pivots, strict=True)):
            al = []
            for g in range(G):
                r = piv[g]
                if A[g, r, p] == 0:
                    break
                a = A[g, r, d] / A[g, r, p]
                if np.abs(A[g, :, d] - A[g, :, p] * a).max() > tol[g]:
                    break
                al.append(a)
            else:
                src[d], alpha[:, d], beta[:, d] = j, al, c[:, d] - c[:, p] * np.asarray(al)
                break
        else:
            src[d] = len(prim)
            prim.append(d)
            pivots.append([int(np.argmax(np.abs(A[g, :, d]))) for g in range(G)])
    return np.asarray(prim, dtype=np.int64), src, alpha, beta


def _fast_matrices(env):
    """The fast matrices the env's kernels were built from, stacked as ``column_basis`` takes them."""
    core = env.unwrapped.core
    return np.stack([core._fast_matrix(ph) for ph in core._gphys])


def _randomized_quarter_cars():  # 6 parameter sets in one core
    env = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=6, vectorization_mode="vector_entry_point",
                       randomization={"ms": [300.0, 400.0], "cs": [1000.0, 3000.0]})
    env.reset(seed=0)
    return env


@pytest.mark.parametrize("make", [lambda: QuarterCarEnv(physics_dt=2e-4), lambda: HalfCarEnv(physics_dt=5e-4),
                                  lambda: FullCarEnv(observation=STATE), _randomized_quarter_cars])
def test_column_basis_matches_its_definition(make):
    from suspension_env.envs import kernels

    Ms = _fast_matrices(make())
    got = kernels.column_basis(Ms)
    want = _reference_column_basis(Ms)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_allclose(g, w, rtol=1e-12, atol=1e-300)


def test_column_basis_work_grows_as_its_size_not_its_cube(monkeypatch):
    """At 50 us the quarter car's period has 200 samples, a map of 216 inputs x 3021 output columns (6.5e5
    entries). Testing each column against every independent column before it touched 4.0e8 entries (measured;
    the time went as the cube of the samples per period: 12 s at 25 us, minutes at 12.5 us); testing it
    against its few candidates touches 1.2e6, under twice the map."""
    from suspension_env.envs import kernels

    Ms = _fast_matrices(QuarterCarEnv(physics_dt=5e-5))
    G, m_in, size = Ms.shape
    assert (G, size) == (1, 3021)
    counter = _CountingNumpy()
    monkeypatch.setattr(kernels, "np", counter)
    kernels.column_basis(Ms)
    monkeypatch.undo()
    assert counter.elements <= 5 * size * m_in, f"{counter.elements:.3g} elements for a {m_in} x {size} matrix"


def test_a_fine_physics_step_whose_one_matrix_map_exceeds_the_memory_bound_is_refused_at_once():
    # the full car at 10 us: 1000 samples per 10 ms period, a map of (34 + 1003 x 4 + 1) = 4047 inputs x 55074
    # outputs, about six such maps at its peak while built: 4047 x 55074 x 6 x 8 B = 10.7 GB
    msg = refused_with_little_memory(lambda: FullCarEnv(physics_dt=1e-5))
    assert "control_period / physics_dt 1000" in msg and "10.7 GB" in msg and "raise physics_dt" in msg


# ---- controllers ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["mpc", "mpc_rt", "lqr"])
def test_controllers_refuse_a_nan_observation(name):
    from suspension_env.controllers import make_controller

    env = QuarterCarEnv(observation=STATE)
    obs, _ = env.reset(seed=0)
    controller = make_controller(name, env)
    bad = obs.copy()
    bad[2] = np.nan
    with pytest.raises(ValueError, match=r"observation must be finite: 1 of its 14 entries .* index 2"):
        controller.predict(bad)
    with pytest.raises(ValueError, match=r"observation must be finite"):
        controller.predict(np.stack([obs, bad]))


def test_a_non_finite_number_given_as_a_0d_array_is_named_with_its_value():
    from suspension_env.roads.iso8608 import iso8608_psd as psd
    from suspension_env.validation import check_finite_array

    with pytest.raises(ValueError, match=r"^x must be finite, got nan$"):
        check_finite_array("x", np.array(np.nan))
    with pytest.raises(ValueError, match=r"^n must be finite, got inf$"):
        psd(np.inf, 16e-6)
    with pytest.raises(ValueError, match=r"^n must be finite: 1 of its 3 entries are NaN or infinite \(the first at "
                                         r"index 1: nan\)$"):
        psd([0.1, np.nan, 1.0], 16e-6)


@pytest.mark.parametrize("cls", ["PreviewMPC", "PreviewLQR"])
def test_a_preview_controller_refuses_an_env_at_another_speed(cls):
    import suspension_env.controllers as controllers

    env = QuarterCarEnv(observation={"mode": "state", "preview": [0.5, 1.0, 1.5, 2.0]}, road={"speed_range": [20, 20]})
    kwargs = {"horizon": 5} if cls == "PreviewMPC" else {}
    ctrl = getattr(controllers, cls)(env, speed=40.0, **kwargs)
    obs, _ = env.reset(seed=0)
    with pytest.raises(ValueError, match=r"built for episodes at speed 40 m/s .* its env drives at 20 m/s"):
        ctrl.predict(obs)
    obs, _ = env.reset(seed=0, options={"speed": 40.0})  # the speed it was built for: it acts
    action, _ = ctrl.predict(obs)
    assert np.all(np.isfinite(action))


@pytest.mark.parametrize("cls", ["MPC", "PreviewMPC", "RealTimeMPC", "LinearMPC", "PreviewLinearMPC"])
def test_mpc_refuses_an_actuator_lag(cls):
    import suspension_env.controllers as controllers

    env = QuarterCarEnv(observation={"mode": "state", "preview": [0.5, 1.0]}, actuator={"lag": 0.02})
    with pytest.raises(ValueError, match=r"actuator\.lag = 0\.02 s"):
        getattr(controllers, cls)(env, horizon=5)


@pytest.mark.parametrize(("settings", "error", "needle"), [
    ({"foo": 1}, ValueError, "solver_settings['foo']: not an OSQP setting"),
    ({"max_iter": "x"}, TypeError, "solver_settings['max_iter'] must be an integer >= 1"),
    ({"max_iter": -5}, ValueError, "solver_settings['max_iter'] must be an integer >= 1, got -5"),
    ({"rho": -1.0}, ValueError, "solver_settings['rho'] must be a number > 0"),
    ({"alpha": 2.5}, ValueError, "solver_settings['alpha'] must be a number strictly between 0 and 2"),
    ({"eps_abs": -1.0}, ValueError, "solver_settings['eps_abs'] must be a number >= 0"),
    ({"time_limit": 0.0}, ValueError, "solver_settings['time_limit'] must be a number > 0"),
    ({"polishing": 1}, TypeError, "solver_settings['polishing'] must be True or False"),
    ({"polish": True}, ValueError, "OSQP names this setting 'polishing'"),
    ({"eps_abs": 0.0, "eps_rel": 0.0}, ValueError, "at least one of 'eps_abs' and 'eps_rel'"),
])
def test_linear_mpc_solver_settings_are_checked_against_osqps(settings, error, needle):
    from suspension_env.controllers import LinearMPC

    env = QuarterCarEnv(observation=STATE)
    with pytest.raises(error) as exc:
        LinearMPC(env, horizon=5, solver_settings=settings)
    assert needle in str(exc.value)
    mpc = LinearMPC(env, horizon=5, solver_settings={"time_limit": 0.008, "max_iter": 100, "polishing": False})
    assert mpc.max_iter == 4000 and mpc.horizon == 5  # valid ones: accepted, the controller's own left as they are


def test_the_sampling_mpc_takes_no_osqp_settings():
    from suspension_env.controllers import MPC

    # it solves no QP: OSQP's settings are refused by name, not ignored
    with pytest.raises(TypeError, match=r"solver_settings"):
        MPC(QuarterCarEnv(observation=STATE), horizon=5, solver_settings={"max_iter": 100})


@pytest.mark.parametrize(("kwargs", "error", "needle"), [
    ({"samples": 0}, ValueError, "samples must be an integer from 1 to 4096, got 0"),
    ({"samples": 4097}, ValueError, "samples must be an integer from 1 to 4096, got 4097"),
    ({"samples": 2.5}, TypeError, "samples must be an integer"),
    ({"horizon": 0}, ValueError, "horizon must be an integer >= 1, got 0"),
    ({"iterations": 21}, ValueError, "iterations must be an integer from 1 to 20, got 21"),
    ({"noise": -1}, ValueError, "noise must be a real number in [0, 2], got -1"),
    ({"noise": float("nan")}, ValueError, "noise must be a real number in [0, 2], got nan"),
    ({"noise": "x"}, TypeError, "noise must be a real number in [0, 2], got str 'x'"),
    ({"noise_correlation": 1.0}, ValueError, "noise_correlation must be a real number in [0, 1), got 1.0"),
    ({"temperature": 0}, ValueError, "temperature must be a real number in (0, 100], got 0"),
    ({"road_samples": 0}, ValueError, "road_samples must be an integer from 1 to 256, got 0"),
    ({"road_memory": 0.0}, ValueError, "road_memory must be a real number in (0, 3600], got 0.0"),
    ({"terminal": -1.0}, ValueError, "terminal must be a real number in [0, 100], got -1.0"),
    ({"seed": -1}, ValueError, "seed must be an integer >= 0, got -1"),
])
def test_the_sampling_mpc_s_parameters_are_checked(kwargs, error, needle):
    """Each of the sampling MPC's own parameters refused by name with its documented range (the MPC docstring)."""
    from suspension_env.controllers import MPC

    env = QuarterCarEnv(observation=STATE)
    with pytest.raises(error) as exc:
        MPC(env, **kwargs)
    assert needle in str(exc.value)
    name = next(iter(kwargs))
    edge = {"samples": 4096, "horizon": 1, "iterations": 20, "noise": 2.0, "noise_correlation": 0.0,
            "temperature": 100.0, "road_samples": 256, "road_memory": 3600.0, "terminal": 0.0, "seed": 0}[name]
    ok = MPC(env, **({"horizon": 2} if name != "horizon" else {}), **{name: edge})  # the range's end: accepted
    assert getattr(ok, name) == edge


# ---- model files ---------------------------------------------------------------------------------------------
class _Model:
    observation_space = gym.spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float32)


def _stats(path, **arrays):
    data = {"mean": np.zeros(6), "var": np.ones(6), "epsilon": 1e-8, "clip": 10.0}
    data.update(arrays)
    np.savez(path, **{k: v for k, v in data.items() if v is not None})


@pytest.mark.parametrize(("write", "needle"), [
    (lambda p: p.write_bytes(os.urandom(256)), "is not a zip (.npz) archive"),
    (lambda p: p.write_bytes(b"PK\x03\x04" + os.urandom(256)), "a damaged archive"),
    (lambda p: _stats(p, mean=np.zeros(5), var=np.ones(5)), "'mean' must have the model's observation shape (6,)"),
    (lambda p: _stats(p, var=-np.ones(6)), "'var' must be >= 0"),
    (lambda p: _stats(p, clip=None), "missing ['clip']"),
    (lambda p: _stats(p, mean=np.full(6, np.nan)), "'mean' must be finite"),
    (lambda p: _stats(p, epsilon=0.0), "'epsilon' must be one number > 0"),
])
def test_a_damaged_normalization_record_is_one_error_naming_the_file(tmp_path, write, needle):
    from suspension_env.evaluation.policies import NormalizedPolicy

    path = tmp_path / "model_normalization.npz"
    write(path)
    with pytest.raises(ValueError) as exc:
        NormalizedPolicy(_Model(), path)
    assert str(path) in str(exc.value) and needle in str(exc.value)


def test_a_run_s_final_and_best_models_are_compared_in_one_call(tmp_path):
    from suspension_env.evaluation import evaluate

    src = PRETRAINED_DIR / "quarter_active.zip"
    for folder in ("final", "best"):
        (tmp_path / folder).mkdir()
        shutil.copyfile(src, tmp_path / folder / "model.zip")
        shutil.copyfile(PRETRAINED_DIR / "quarter_active_normalization.npz",
                        tmp_path / folder / "model_normalization.npz")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # loading a zip warns about its pickled code
        ev = evaluate(QC, [str(tmp_path / "final" / "model.zip"), str(tmp_path / "best" / "model.zip")],
                      episodes=1, env_kwargs=SHORT, progress=False, plots=False)
    assert [r["policy"] for r in ev.rows] == ["passive", "final/model", "best/model"]
    # the same model file twice: the same numbers in both rows
    assert ev.row("final/model")["weighted_rms_mean"] == ev.row("best/model")["weighted_rms_mean"]


# ---- silent accepts ------------------------------------------------------------------------------------------
def test_a_one_item_seat_is_refused():
    with pytest.raises(ValueError, match=r"seat must be x \(a number, m ahead of the CG\) or \[x, y\]"):
        FullCarEnv(seat=(0.3,))
    assert FullCarEnv(seat=(0.3, 0.0)).core.vehicle.seat.x == 0.3
    # the model's own seat rule says the same (not only the env config)
    from suspension_env.models.vehicle import seat_point

    model = FullCarEnv().core.vehicle.model
    with pytest.raises(ValueError, match=r"seat must be x \(a number, m ahead of the CG\) or \(x, y\).*got 1 items"):
        seat_point(model, (0.3,), "full_car")
    assert seat_point(model, (0.3, 0.1), "full_car").y == 0.1


@pytest.mark.parametrize(("make", "needle"), [
    (lambda: QuarterCarEnv(road={"kind": "events", "events": [BUMP], "tracks": "independent"}),
     "road.kind 'events' has no ISO 8608 tracks"),
    (lambda: FullCarEnv(road={"kind": "events", "events": [BUMP], "tracks": "identical"}),
     "road.kind 'events' has no ISO 8608 tracks"),
    (lambda: QuarterCarEnv(road={"tracks": "independent"}), "this quarter car runs on one track"),
    (lambda: HalfCarEnv(road={"tracks": "identical"}), "this half car runs on one track"),
])
def test_road_tracks_where_there_are_none_are_refused(make, needle):
    with pytest.raises(ValueError) as exc:
        make()
    assert "road.tracks" in str(exc.value) and needle in str(exc.value)


def test_road_tracks_on_the_full_car_s_iso_road_still_apply():
    assert FullCarEnv(road={"tracks": "identical"}).config.road.tracks == "identical"
    assert FullCarEnv().config.road.coherence == "isotropic"  # the default


@pytest.mark.parametrize("start", [-50.0, -0.01, 1e9])
def test_road_events_behind_the_car_or_beyond_any_episode_are_refused(start):
    road = {"kind": "events", "events": [{**BUMP, "start": start}]}
    # the default episode: 20 m/s for 10 s, no preview: the wheel reads the road up to 200 m ahead
    with pytest.raises(ValueError, match=r"road\.events\[0\]\.start must be from 0 .* to 200 m"):
        QuarterCarEnv(road=road)


@pytest.mark.parametrize(("event", "needle"), [
    ({"type": "half_sine_bump", "height": 500.0, "length": 1.0}, "height must be > 0 and <= 0.5 m"),
    ({"type": "half_sine_bump", "height": 0.05, "length": 500.0}, "length must be > 0 and <= 100 m"),
    ({"type": "step", "height": -1.0}, "height must be from -0.5 to 0.5 m"),
    ({"type": "sine", "amplitude": 0.01, "frequency": 0.01, "speed": 20.0}, "wavelength (speed / frequency)"),
])
def test_road_events_are_bounded_physically(event, needle):
    with pytest.raises(ValueError) as exc:
        QuarterCarEnv(road={"kind": "events", "events": [{**event, "start": 5.0}]})
    assert "road.events[0]" in str(exc.value) and needle in str(exc.value)


@pytest.mark.parametrize(("argv", "needle"), [
    (["--height", "1e9"], "--height must be > 0 and <= 500 mm"),
    (["--road", "step", "--height=-1e4"], "--height (the step, mm; negative: a step down)"),
    (["--length", "500"], "--length must be at most 100 m"),
    (["--road", "sine", "--frequency", "1e6"], "--frequency must be from 0.1 Hz"),
    (["--road", "sine", "--wavelength", "1e-5"], "--wavelength must be from 0.1 m"),
    (["--start=-5"], "--start must be from 0"),
    (["--start", "1e9"], "--start must be from 0"),
    (["--tracks", "identical"], "--road bump has no ISO 8608 tracks"),
    (["--road", "iso8608", "--tracks", "identical"], "this quarter car runs on one track"),
])
def test_analyze_flags_are_bounded_physically(argv, needle, capsys):
    from suspension_env.cli import main

    assert main(["analyze", *argv]) == 2
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err


def test_the_app_refuses_a_500_m_bump():
    pytest.importorskip("dash", reason="the app extra is not installed")
    from suspension_env.app.inputs import InputError, parse_scenario
    from tests.app.test_inputs import quarter_form

    with pytest.raises(InputError, match=r"must be <= 100, got 500") as exc:
        parse_scenario(quarter_form(length="500"))
    assert exc.value.key == "length"


@pytest.mark.parametrize(("text", "key", "line"), [
    ("episode_duration: 5.0\nwarmup: 1.0\nepisode_duration: 6.0\n", "episode_duration", 3),
    ("road:\n  kind: iso8608\n  classes: [C]\n  classes: [D]\n", "classes", 4),
], ids=["top-level", "nested"])
def test_duplicate_yaml_keys_are_refused(tmp_path, text, key, line):
    path = tmp_path / "env.yaml"
    path.write_text(text)
    with pytest.raises(ValueError) as exc:
        env_config(path)
    msg = str(exc.value)
    assert str(path) in msg and f"duplicate key {key!r}" in msg and f"at line {line}," in msg


def test_duplicate_keys_in_a_training_config_are_refused(tmp_path):
    from suspension_env.agents.config import train_config

    path = tmp_path / "train.yaml"
    path.write_text("timesteps: 1000\nseed: 1\ntimesteps: 2000\n")
    with pytest.raises(ValueError, match=r"at line 3, column 1: .*duplicate key 'timesteps' \(first given at line 1\)"):
        train_config(path)


@pytest.mark.parametrize("value", ["35000", "2e4", True])
def test_vehicle_overrides_take_numbers_only(value):
    with pytest.raises(TypeError, match=r"vehicle_overrides\.ks must be a real number"):
        QuarterCarEnv(vehicle_overrides={"ks": value})
    env = QuarterCarEnv(episode_duration=0.1)
    with pytest.raises(TypeError, match=r"options\['vehicle'\]\.ks must be a real number"):
        env.reset(seed=0, options={"vehicle": {"ks": value}})
    assert QuarterCarEnv(vehicle_overrides={"ks": 35000}).core.base_params.ks == 35000.0


@pytest.mark.parametrize(("randomization", "needle"), [
    ({"ks": [-1e5, -5e4]}, "randomization.ks: its lower end -100000.0 gives an invalid vehicle"),
    ({"ms": [0.0, 300.0]}, "randomization.ms: its lower end 0.0 gives an invalid vehicle"),
    ({"mu": [40.0, 50.0], "cs": [-10.0, 1500.0]}, "randomization.cs: its lower end -10.0 gives an invalid vehicle"),
])
def test_randomization_ranges_are_checked_at_construction(randomization, needle):
    with pytest.raises(ValueError) as exc:
        QuarterCarVectorEnv(num_envs=2, randomization=randomization)
    assert needle in str(exc.value)
