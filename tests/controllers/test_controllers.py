"""Baseline controllers: action scaling by hand, shapes, missing signals, and physics in the env."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401
from suspension_env.controllers import (
    CONTROLLERS,
    LQR,
    Groundhook,
    Hybrid,
    MissingSignalError,
    Passive,
    PreviewLQR,
    Skyhook,
    make_controller,
)
from suspension_env.evaluation import rollout

QC, HC = "suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0"
SEDAN_C = 2 * 0.35 * math.sqrt(20_000 * 350)  # the sedan's damping, N*s/m
C_MIN, C_MAX, F_MAX = 300.0, 5000.0, 2500.0  # the default actuator


def sensors_obs(env, **channels):
    """An observation with the given physical channel values (others 0)."""
    u = env.unwrapped
    obs = np.zeros(len(u.observation_names), dtype=np.float32)
    for name, value in channels.items():
        i = u.observation_names.index(name)
        obs[i] = value / u.observation_scales[i]
    return obs


def test_passive_actions():
    assert np.all(Passive(gym.make(QC)).predict(np.zeros(6))[0] == 0.0)
    semi = gym.make(QC, actuator={"mode": "semi_active"})
    a, _ = Passive(semi).predict(np.zeros(6))
    # the sedan's c = 1852 N*s/m mapped from [300, 5000] to [-1, 1]
    assert a[0] == pytest.approx(2 * (SEDAN_C - C_MIN) / (C_MAX - C_MIN) - 1, rel=1e-5)


def test_active_skyhook_force_by_hand():
    env = gym.make(QC)
    obs = sensors_obs(env, body_velocity=0.2, travel_rate=0.1)
    c_sky = 2 * 0.5 * math.sqrt(20_000 * 350)  # zeta_sky = 0.5
    # -c_sky v_b plus half the passive damping taken out: (c_nom - 0.5 c_nom) s'
    force = -c_sky * 0.2 + 0.5 * SEDAN_C * 0.1
    assert Skyhook(env).predict(obs)[0][0] == pytest.approx(force / F_MAX, rel=1e-5)
    bare = Skyhook(env, c_sky=1000.0, c_passive=SEDAN_C)  # F = -c_sky v_b exactly
    assert bare.predict(obs)[0][0] == pytest.approx(-1000.0 * 0.2 / F_MAX, rel=1e-5)
    assert Skyhook(env, c_sky=1e5).predict(obs)[0][0] == -1.0  # saturated at max_force


def test_semi_active_skyhook_coefficients_by_hand():
    env = gym.make(QC, actuator={"mode": "semi_active"})
    cont, onoff = Skyhook(env, c_sky=1000.0), Skyhook(env, c_sky=1000.0, law="on_off")

    def action_of(c):
        return 2 * (c - C_MIN) / (C_MAX - C_MIN) - 1

    # v_b (v_b - v_w) > 0: c = c_sky v_b / s'
    obs = sensors_obs(env, body_velocity=0.05, travel_rate=0.1)
    assert cont.predict(obs)[0][0] == pytest.approx(action_of(500.0), rel=1e-5)
    assert onoff.predict(obs)[0][0] == pytest.approx(1.0)
    # clipped at c_max
    assert cont.predict(sensors_obs(env, body_velocity=0.6, travel_rate=0.1))[0][0] == pytest.approx(1.0)
    # would push energy in: c_min
    obs = sensors_obs(env, body_velocity=-0.05, travel_rate=0.1)
    assert cont.predict(obs)[0][0] == pytest.approx(-1.0)
    assert onoff.predict(obs)[0][0] == pytest.approx(-1.0)


def test_groundhook_and_hybrid_by_hand():
    env = gym.make(QC)
    # v_w = v_b - s' = 0.2 - 0.1 = 0.1 m/s
    obs = sensors_obs(env, body_velocity=0.2, travel_rate=0.1)
    assert Groundhook(env, c_ground=800.0).predict(obs)[0][0] == pytest.approx(800.0 * 0.1 / F_MAX, rel=1e-5)
    hyb = Hybrid(env, alpha=0.25, c_sky=1000.0, c_ground=800.0, c_passive=SEDAN_C)
    want = 0.25 * (-1000.0 * 0.2) + 0.75 * 800.0 * 0.1
    assert hyb.predict(obs)[0][0] == pytest.approx(want / F_MAX, rel=1e-5)


@pytest.mark.parametrize("cls", [Skyhook, Groundhook, Hybrid])
@pytest.mark.parametrize("law", ["continuous", "on_off"])
def test_semi_active_laws_only_request_dissipative_forces(cls, law):
    env = gym.make(HC, actuator={"mode": "semi_active"})
    ctrl = cls(env, law=law)
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(2000, env.observation_space.shape[0])).astype(np.float32)
    action, _ = ctrl.predict(obs)
    phys = ctrl.reader.physical(obs)
    wanted = ctrl.desired_force(phys)
    rate = ctrl.reader.travel_rate(phys)
    harder = action > -1.0 + 1e-6  # a coefficient above c_min is asked for only where the wanted force dissipates
    assert np.all(wanted[harder] * rate[harder] < 0.0)
    assert np.all((action >= -1.0) & (action <= 1.0))


def test_semi_active_device_never_delivers_power_in_the_env():
    env = gym.make_vec(QC, info_signals=True, num_envs=2, vectorization_mode="vector_entry_point",
                       actuator={"mode": "semi_active"}, road={"classes": ["D"]}, warmup=0.5, episode_duration=2.0)
    ctrl = Skyhook(env, law="on_off")
    obs, _ = env.reset(seed=0)
    for _ in range(200):
        obs, _, _, trunc, info = env.step(ctrl.predict(obs)[0])
        assert np.all(info["actuator_force"] * info["travel_rate"] <= 1e-9)
    assert all(m["mean_actuator_power"] <= 0.0 for m in info["episode_metrics"])


def _check_shapes(env_id, name, obs_cfg):
    single = gym.make(env_id, observation=obs_cfg)
    vec = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point", observation=obs_cfg)
    nc = single.action_space.shape[0]
    obs, _ = single.reset(seed=0)
    vobs, _ = vec.reset(seed=0)
    for env in (single, vec):
        ctrl = make_controller(name, env)
        a, state = ctrl.predict(obs, state=None if ctrl.recurrent else "s")
        assert a.shape == (nc,) and a.dtype == np.float32 and (ctrl.recurrent or state == "s")
        b, _ = ctrl.predict(vobs, episode_start=np.ones(3, dtype=bool), deterministic=True)
        assert b.shape == (3, nc) and np.all(np.abs(b) <= 1.0)
        np.testing.assert_allclose(b[0], a, rtol=1e-6)  # env 0 of the vector env is the single env seeded alike
    with pytest.raises(ValueError, match="shape"):
        make_controller(name, single).predict(np.zeros(3))


@pytest.mark.parametrize("env_id", [QC, HC])
@pytest.mark.parametrize("name", sorted(n for n, c in CONTROLLERS.items() if not c.needs_preview))
def test_predict_shapes_single_and_batch(env_id, name):
    _check_shapes(env_id, name, {"mode": "state"})


@pytest.mark.parametrize("env_id", [QC, HC])
@pytest.mark.parametrize("name", sorted(n for n, c in CONTROLLERS.items() if c.needs_preview))
def test_preview_controllers_predict_shapes(env_id, name):
    _check_shapes(env_id, name, {"mode": "state", "preview": [0.5, 1.0, 2.0]})


def test_missing_signals_name_the_observation_that_has_them():
    sensors = gym.make(QC)
    with pytest.raises(MissingSignalError, match="observation mode 'state'"):
        LQR(sensors)
    with pytest.raises(ValueError, match="preview"):
        PreviewLQR(gym.make(QC, observation={"mode": "state"}))
    with pytest.raises(ValueError, match="speed"):
        PreviewLQR(gym.make(QC, observation={"mode": "state", "preview": [1.0]}, road={"speed_range": [10.0, 20.0]}))
    with pytest.raises(ValueError, match="c_sky"):
        Skyhook(sensors, c_sky=-1.0)
    with pytest.raises(ValueError, match="law"):
        Skyhook(sensors, law="sometimes")


def _metrics(env_id, factory, seed=100, episodes=4, **kw):
    env = gym.make_vec(env_id, info_signals=True, num_envs=episodes, vectorization_mode="vector_entry_point", warmup=2.0,
                       episode_duration=5.0, road={"classes": ["C"], "speed_range": [20.0, 20.0]}, **kw)
    res = rollout(env, factory(env), episodes, seed=seed)
    m = res.metrics
    return {"aw": np.mean([x["weighted_rms"] for x in m]),
            "load": np.max(np.mean([x["rms_dynamic_tire_load_ratio"] for x in m], axis=0)),
            "travel": np.max(np.mean([x["rms_travel"] for x in m], axis=0)), "return": res.returns.mean()}


@pytest.fixture(scope="module")
def class_c():
    """Passive, skyhook, LQR and preview LQR on the same seeded class C roads at 72 km/h (quarter car)."""
    obs = {"mode": "state", "preview": [0.2 * i for i in range(1, 11)]}
    return {name: _metrics(QC, lambda e, n=name: make_controller(n, e), observation=obs)
            for name in ("passive", "skyhook", "lqr", "lqr_preview")}


def test_skyhook_beats_passive_on_weighted_rms(class_c):
    assert class_c["skyhook"]["aw"] < 0.9 * class_c["passive"]["aw"]


def test_lqr_beats_passive_without_giving_up_road_holding(class_c):
    p, q = class_c["passive"], class_c["lqr"]
    assert q["aw"] < 0.97 * p["aw"]
    assert q["load"] <= 1.05 * p["load"]
    assert q["travel"] <= 1.05 * p["travel"]


def test_lqr_has_the_best_return_and_preview_improves_it(class_c):
    # the LQR minimizes the env's own (quadratic) cost: no other linear baseline may do better on it
    r = {k: v["return"] for k, v in class_c.items()}
    assert r["lqr"] > r["passive"] and r["lqr"] > r["skyhook"]
    assert r["lqr_preview"] > r["lqr"]
    assert class_c["lqr_preview"]["aw"] < class_c["lqr"]["aw"]


def test_half_car_lqr_lowers_the_cost():
    p = _metrics(HC, Passive, observation={"mode": "state"}, episodes=2)
    q = _metrics(HC, LQR, observation={"mode": "state"}, episodes=2)
    assert q["return"] > p["return"]
    assert q["load"] <= 1.05 * p["load"] and q["travel"] <= 1.05 * p["travel"]


def test_semi_active_skyhook_and_lqr_lower_the_weighted_rms():
    kw = {"actuator": {"mode": "semi_active"}, "observation": {"mode": "state"}}
    p = _metrics(QC, Passive, episodes=2, **kw)
    assert _metrics(QC, Skyhook, episodes=2, **kw)["aw"] < p["aw"]
    assert _metrics(QC, LQR, episodes=2, **kw)["return"] > p["return"]
