"""The Gymnasium environments: API conformance, determinism, physics by construction and by hand."""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env import iso2631
from suspension_env.analysis import simulate
from suspension_env.envs.registration import ALL_ENV_IDS
from suspension_env.models import load_vehicle
from suspension_env.roads import HalfSineBump

# a pothole 150 m ahead: within every episode below (at 20 m/s; an event beyond its reach is refused), and beyond
# what the tests using it drive before they check the car at rest
FAR_POTHOLE = {"kind": "events", "events": [{"type": "pothole", "depth": 0.01, "length": 0.5, "start": 150.0}]}


@pytest.mark.parametrize("env_id", ALL_ENV_IDS)  # the generic id drives its default, the 3-axle truck
@pytest.mark.parametrize("mode", ["active", "semi_active"])
def test_gymnasium_and_sb3_check_env(env_id, mode):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make(env_id, actuator={"mode": mode}, episode_duration=1.0, warmup=0.2)
    check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(env, warn=True)


def test_seeded_runs_are_deterministic():
    def run(seed):
        env = gym.make("suspension_env/QuarterCar-v0")
        obs = [env.reset(seed=seed)[0]]
        rng = np.random.default_rng(0)
        for _ in range(50):
            obs.append(env.step(rng.uniform(-1, 1, 1).astype(np.float32))[0])
        return np.array(obs)

    np.testing.assert_array_equal(run(3), run(3))
    assert not np.array_equal(run(3), run(4))


@pytest.mark.parametrize("env_id", ALL_ENV_IDS)  # the generic id drives its default, the 3-axle truck
def test_vector_env_matches_single_envs_step_for_step(env_id):
    kw = dict(episode_duration=0.3, warmup=0.1, road={"classes": ["C", "D"], "speed_range": [10.0, 30.0]})
    n, seed = 3, 11
    vec = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", max_episode_steps=30, **kw)
    singles = [gym.make(env_id, max_episode_steps=30, **kw) for _ in range(n)]
    vo, _ = vec.reset(seed=seed)
    so = [e.reset(seed=seed + i)[0] for i, e in enumerate(singles)]
    np.testing.assert_allclose(vo, np.stack(so), rtol=1e-6, atol=1e-6)
    rng = np.random.default_rng(5)
    need_reset = [False] * n
    for _ in range(70):  # crosses two autoresets
        a = rng.uniform(-1.2, 1.2, vec.action_space.shape).astype(np.float32)
        vo, vr, _, vtr, _ = vec.step(a)
        for i, e in enumerate(singles):
            if need_reset[i]:
                o, r, tr = e.reset()[0], 0.0, False
            else:
                o, r, _, tr, _ = e.step(a[i])
            need_reset[i] = tr
            np.testing.assert_allclose(vo[i], o, rtol=1e-6, atol=1e-6)
            assert vr[i] == pytest.approx(r, rel=1e-9, abs=1e-12)
            assert vtr[i] == tr


def test_passive_report_bump_reproduces_simulate():
    """Zero action on the report's bump: the episode metrics are those of the passive analysis."""
    env = gym.make("suspension_env/HalfCar-v0", config="report_bump")
    env.reset(seed=0)
    info = {}
    for _ in range(400):
        _, _, _, tr, info = env.step(np.zeros(2, dtype=np.float32))
    assert tr
    m = info["episode_metrics"]
    ref = simulate(load_vehicle("service_vehicle_half"), HalfSineBump(0.15, 1.2, 10.0), 20 / 3.6, 4.0).metrics()
    for key in ("weighted_rms", "mtvv", "vdv", "peak_body_acceleration"):
        assert m[key] == pytest.approx(ref[key], rel=1e-9), key
    np.testing.assert_allclose(m["min_tire_force"], ref["min_tire_force"], rtol=1e-9)
    np.testing.assert_allclose(m["max_compression"], ref["max_compression"], rtol=1e-9)
    assert m["airborne_fraction"] > 0  # the soft service vehicle leaves the road on this bump
    # the reward's streaming (analogue) Wk filter agrees with the digital filter of the metrics
    assert m["weighted_rms_streaming"] == pytest.approx(m["weighted_rms"], rel=0.01)


def test_reward_is_the_weighted_sum_of_its_terms():
    weights = {"comfort": 1.5, "tire_load": 2.0, "travel": 3.0, "effort": 0.5, "airborne": 7.0}
    env = gym.make("suspension_env/QuarterCar-v0", reward=weights)
    env.reset(seed=1)
    for _ in range(20):
        _, r, _, _, info = env.step(np.array([0.3], dtype=np.float32))
        terms = info["reward_terms"]
        assert r == pytest.approx(-sum(weights.get(k, 0.0) * v for k, v in terms.items()), rel=1e-12)
        assert terms["effort"] == pytest.approx(0.3**2)  # (F / F_max)^2 with a constant command


def test_constant_actuator_force_on_flat_road_gives_static_travel_offset():
    """F pushes body and wheel apart: at rest the spring carries it, travel = F / ks; tire load unchanged."""
    env = gym.make("suspension_env/QuarterCar-v0", info_signals=True, road=FAR_POTHOLE, warmup=0.0, episode_duration=8.0)
    env.reset(seed=0)
    for _ in range(700):
        _, _, _, _, info = env.step(np.array([0.4], dtype=np.float32))
    F = 0.4 * 2500.0
    assert info["travel"][0] == pytest.approx(F / 20_000.0, rel=1e-3)
    assert info["tire_force"][0] == pytest.approx((350 + 50) * 9.80665, rel=1e-6)


def test_actuator_lag_is_first_order():
    tau = 0.05
    env = gym.make("suspension_env/QuarterCar-v0", info_signals=True, road=FAR_POTHOLE, warmup=0.0, actuator={"lag": tau})
    env.reset(seed=0)
    for k in range(1, 11):
        _, _, _, _, info = env.step(np.array([1.0], dtype=np.float32))
        assert info["actuator_force"][0] == pytest.approx(2500.0 * (1 - math.exp(-k * 0.01 / tau)), rel=1e-9)


def test_semi_active_device_only_dissipates():
    env = gym.make("suspension_env/QuarterCar-v0", info_signals=True, actuator={"mode": "semi_active"})
    env.reset(seed=2)
    rng = np.random.default_rng(0)
    for _ in range(100):
        _, _, _, _, info = env.step(rng.uniform(-1, 1, 1).astype(np.float32))
        assert info["actuator_force"][0] * info["travel_rate"][0] <= 0.0


def test_bad_actions_raise_or_are_clipped():
    env = gym.make("suspension_env/QuarterCar-v0", info_signals=True)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan], dtype=np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(2, dtype=np.float32))
    _, _, _, _, info = env.step(np.array([1.5], dtype=np.float32))
    assert info["clipped_action"][0] == pytest.approx(0.5)
    assert info["actuator_force"][0] == pytest.approx(2500.0)


def test_config_errors_name_the_key():
    with pytest.raises(ValueError, match="rewrd"):
        gym.make("suspension_env/QuarterCar-v0", rewrd={"comfort": 1.0})
    with pytest.raises(ValueError, match="reward.comfrt"):
        gym.make("suspension_env/QuarterCar-v0", reward={"comfrt": 1.0})
    with pytest.raises(ValueError, match="actuator.mode"):
        gym.make("suspension_env/QuarterCar-v0", actuator={"mode": "magnetic"})
    with pytest.raises(ValueError, match="road.classes"):
        gym.make("suspension_env/QuarterCar-v0", road={"classes": ["Q"]})
    # a key of the other actuator mode would be ignored: refused, in the mapping as written or as an override
    with pytest.raises(ValueError, match="actuator.c_min applies to actuator.mode 'semi_active', not 'active'"):
        gym.make("suspension_env/QuarterCar-v0", actuator={"c_min": 300.0})
    with pytest.raises(ValueError, match="actuator.max_force applies to actuator.mode 'active', not 'semi_active'"):
        gym.make("suspension_env/QuarterCar-v0", config="quarter_semi_active", actuator={"max_force": 1000.0})
    with pytest.raises(ValueError, match="actuator.rate_limit applies"):
        gym.make("suspension_env/QuarterCar-v0", actuator={"mode": "semi_active", "rate_limit": 1e4})
    # changing the mode of a config file by an override leaves the file's keys of the old mode unused
    assert gym.make("suspension_env/QuarterCar-v0", config="quarter_semi_active",
                    actuator={"mode": "active", "max_force": 1000.0}).unwrapped.config.actuator.max_force == 1000.0
    with pytest.raises(ValueError, match="half car"):
        gym.make("suspension_env/HalfCar-v0", vehicle="sedan_quarter")
    env = gym.make("suspension_env/QuarterCar-v0")
    with pytest.raises(ValueError, match="road_sed"):
        env.reset(options={"road_sed": 3})


def test_reset_options_fix_the_scenario():
    env = gym.make("suspension_env/QuarterCar-v0", road={"classes": ["A", "B", "C"], "speed_range": [10.0, 30.0]})
    _, info = env.reset(seed=0, options={"road_class": "B", "speed": 12.5, "vehicle": {"ks": 25_000.0}})
    assert info["road_class"] == "B" and info["speed"] == 12.5 and info["params"].ks == 25_000.0
    o1 = env.reset(options={"road_class": "C", "road_seed": 7, "speed": 20.0})[0]
    o2 = env.reset(options={"road_class": "C", "road_seed": 7, "speed": 20.0})[0]
    np.testing.assert_array_equal(o1, o2)


@pytest.mark.parametrize("env_id", ALL_ENV_IDS)  # the generic id drives its default, the 3-axle truck
def test_fast_path_equals_physics_steps(env_id):
    """The one-matrix control period (where the car is linear) equals K exact physics steps."""
    kw = dict(road={"classes": ["D"]}, actuator={"lag": 0.02}, observation={"mode": "state"})
    envs = [gym.make(env_id, info_signals=True, **kw) for _ in range(2)]
    envs[1].unwrapped.core.fast_path = False
    o0, o1 = (e.reset(seed=4)[0] for e in envs)
    np.testing.assert_allclose(o0, o1, rtol=1e-6)
    rng = np.random.default_rng(1)
    for _ in range(150):
        a = rng.uniform(-1, 1, envs[0].action_space.shape).astype(np.float32)
        (o0, r0, *_ , i0), (o1, r1, *_, i1) = (e.step(a) for e in envs)
        np.testing.assert_allclose(o0, o1, rtol=1e-5, atol=1e-6)
        assert r0 == pytest.approx(r1, rel=1e-8, abs=1e-12)
        np.testing.assert_allclose(i0["tire_force"], i1["tire_force"], rtol=1e-9)


def test_road_preview_sees_the_road_ahead():
    bump = {"kind": "events", "speed_range": [10.0, 10.0],
            "events": [{"type": "half_sine_bump", "height": 0.1, "length": 2.0, "start": 3.0}]}
    env = gym.make("suspension_env/QuarterCar-v0", road=bump, warmup=0.0, observation={"preview": [0.5, 2.0]})
    obs, _ = env.reset(seed=0)
    names = env.unwrapped.observation_names
    i05, i2 = names.index("preview_0.5m"), names.index("preview_2m")
    road = HalfSineBump(0.1, 2.0, 3.0)
    for k in range(1, 40):
        obs, *_ = env.step(np.zeros(1, dtype=np.float32))
        x = 10.0 * k * 0.01  # the wheel's position after k control periods
        assert obs[i05] * 0.05 == pytest.approx(float(road.height(x + 0.5)), abs=1e-7)
        assert obs[i2] * 0.05 == pytest.approx(float(road.height(x + 2.0)), abs=1e-7)


def test_sensor_noise_has_the_configured_size():
    road = {"kind": "events", "events": [{**FAR_POTHOLE["events"][0], "start": 450.0}]}  # beyond the 400 m driven
    env = gym.make("suspension_env/QuarterCar-v0", road=road, warmup=0.0, observation={"noise": 0.1},
                   episode_duration=25.0, max_episode_steps=2500)
    env.reset(seed=0)
    obs = np.array([env.step(np.zeros(1, dtype=np.float32))[0] for _ in range(2000)])
    # the car is at rest on a flat road: the sensor channels are pure noise of std 0.1 (scaled units)
    np.testing.assert_allclose(obs[:, :5].std(axis=0), 0.1, rtol=0.08)
    assert np.all(obs[:, 5] == 0.0)  # the last action is not noisy


def test_domain_randomization_draws_within_ranges():
    env = gym.make("suspension_env/QuarterCar-v0", randomization={"ms": [300.0, 400.0], "cs": [1000.0, 3000.0]})
    seen = [env.reset(seed=s)[1]["params"] for s in range(20)]
    ms = np.array([p.ms for p in seen])
    assert np.all((ms >= 300) & (ms <= 400)) and ms.std() > 10
    assert all(1000 <= p.cs <= 3000 for p in seen)
    with pytest.raises(ValueError, match="randomization"):
        gym.make("suspension_env/QuarterCar-v0", randomization={"mass": [1.0, 2.0]})


def test_rate_limit_bounds_the_force_change():
    env = gym.make("suspension_env/QuarterCar-v0", info_signals=True, road=FAR_POTHOLE, warmup=0.0,
                   actuator={"rate_limit": 50_000.0})
    env.reset(seed=0)
    for k in range(1, 6):
        _, _, _, _, info = env.step(np.array([1.0], dtype=np.float32))
        assert info["actuator_force"][0] == pytest.approx(min(2500.0, 50_000.0 * 0.01 * k))


def test_non_finite_state_raises_with_step_and_parameters():
    env = gym.make("suspension_env/QuarterCar-v0")
    env.reset(seed=0)
    env.unwrapped.core.z[0, 0] = np.nan
    with pytest.raises(FloatingPointError, match="control step 0.*QuarterCarParams"):
        env.step(np.zeros(1, dtype=np.float32))


def test_half_car_seat_comfort_matches_simulate_at_that_point():
    env = gym.make("suspension_env/HalfCar-v0", config="report_bump", seat=0.6)
    env.reset(seed=0)
    for _ in range(400):
        _, _, _, tr, info = env.step(np.zeros(2, dtype=np.float32))
    ref = simulate(load_vehicle("service_vehicle_half"), HalfSineBump(0.15, 1.2, 10.0), 20 / 3.6, 4.0, point=0.6)
    assert info["episode_metrics"]["weighted_rms"] == pytest.approx(ref.metrics()["weighted_rms"], rel=1e-9)


def test_reset_now_matches_next_step_autoreset():
    kw = dict(episode_duration=0.2, warmup=0.1)
    a = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=2, vectorization_mode="vector_entry_point", **kw)
    b = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=2, vectorization_mode="vector_entry_point", **kw)
    a.reset(seed=1)
    b.reset(seed=1)
    zero = np.zeros((2, 1), dtype=np.float32)
    for _ in range(20):
        a.step(zero)
        _, _, _, tr, _ = b.step(zero)
    assert tr.all()
    obs_a, *_ = a.step(zero)  # next-step autoreset
    obs_b = b.reset_now(np.flatnonzero(tr))
    np.testing.assert_allclose(obs_a, obs_b)


def test_fast_path_with_bump_stops_equals_physics_steps():
    """With bump stops the one-matrix period is used only while no stop is touched: same results."""
    kw = dict(road={"classes": ["E"], "speed_range": [30.0, 30.0]},
              vehicle_overrides={"bump_stops": {"compression": 0.04, "extension": 0.04, "stiffness": 2e5}})
    envs = [gym.make("suspension_env/QuarterCar-v0", **kw) for _ in range(2)]
    envs[1].unwrapped.core.fast_path = False
    for e in envs:
        e.reset(seed=2)
    rng = np.random.default_rng(3)
    hits = 0.0
    for _ in range(200):
        a = rng.uniform(-1, 1, 1).astype(np.float32)
        (o0, r0, *_, i0), (o1, r1, *_, i1) = (e.step(a) for e in envs)
        np.testing.assert_allclose(o0, o1, rtol=1e-5, atol=1e-6)
        assert r0 == pytest.approx(r1, rel=1e-7, abs=1e-10)
        hits += i0["cost"]["bump_stop"]
    assert hits > 0  # the stops were reached on this road


def test_episode_comfort_is_measured_with_the_filter_settled_by_the_warm_up():
    """A passive ISO 8608 episode is the passive analysis of the same road measured after the warm-up."""
    env = gym.make("suspension_env/QuarterCar-v0")
    env.reset(seed=3)
    core = env.unwrapped.core
    info = {}
    for _ in range(1000):
        _, _, _, tr, info = env.step(np.zeros(1, dtype=np.float32))
    assert tr
    m = info["episode_metrics"]
    warm = env.unwrapped.config.warmup
    run = simulate(core.params[0], core.roads[0], float(core.speed[0]), warm + 10.0, x_start=float(core.x0[0]))
    ref = run.metrics(settle=warm)
    for key in ("weighted_rms", "mtvv", "vdv", "peak_body_acceleration"):
        assert m[key] == pytest.approx(ref[key], rel=1e-9), key
    np.testing.assert_allclose(m["min_tire_force"], ref["min_tire_force"], rtol=1e-9)
    # a filter started cold at the episode start gives another value (its start-up transient): the test tells
    k0 = int(round(warm / run.dt))
    cold = float(np.sqrt(np.mean(iso2631.weight(run.body_acceleration[k0:], 1 / run.dt, "Wk") ** 2)))
    assert abs(cold - m["weighted_rms"]) > 1e-3 * m["weighted_rms"]
    # the reward's streaming (analogue, settled) Wk filter agrees with the digital filter of the metrics
    assert m["weighted_rms_streaming"] == pytest.approx(m["weighted_rms"], rel=0.01)


def test_the_signal_arrays_are_in_the_info_only_with_info_signals():
    """The step info has the reward terms, the cost and the body accelerations; ``info_signals`` adds the
    per-step arrays; the episode is the same either way (single and vector env)."""
    compact = {"reward_terms", "cost", "body_acceleration", "weighted_acceleration"}
    arrays = {"body_acceleration_samples", "wheel_acceleration", "tire_force", "travel", "travel_rate",
              "actuator_force", "contact", "clipped_action"}
    lean, full = gym.make("suspension_env/QuarterCar-v0"), gym.make("suspension_env/QuarterCar-v0", info_signals=True)
    for e in (lean, full):
        e.reset(seed=0)
    for a in (0.3, -1.5):
        o0, r0, _, _, i0 = lean.step(np.array([a], dtype=np.float32))
        o1, r1, _, _, i1 = full.step(np.array([a], dtype=np.float32))
        assert set(i0) == compact and set(i1) == compact | arrays
        np.testing.assert_array_equal(o0, o1)
        assert r0 == r1 and all(i0[k] == i1[k] for k in compact)
    assert i1["clipped_action"][0] == pytest.approx(-0.5)
    kw = {"num_envs": 2, "vectorization_mode": "vector_entry_point"}
    vl = gym.make_vec("suspension_env/HalfCar-v0", **kw)
    vf = gym.make_vec("suspension_env/HalfCar-v0", info_signals=True, **kw)
    for v in (vl, vf):
        v.reset(seed=0)
    _, r0, _, _, i0 = vl.step(np.zeros((2, 2), dtype=np.float32))
    _, r1, _, _, i1 = vf.step(np.zeros((2, 2), dtype=np.float32))
    assert set(i0) == compact | {"pitch_acceleration"} and set(i1) == set(i0) | arrays
    np.testing.assert_array_equal(r0, r1)
    with pytest.raises(TypeError, match="info_signals must be true or false"):
        gym.make("suspension_env/QuarterCar-v0", info_signals="yes")


@pytest.mark.parametrize("env_id, config, preview", [
    ("suspension_env/QuarterCar-v0", "quarter_class_c", ()),
    ("suspension_env/QuarterCar-v0", "quarter_class_c", (0.5, 1.0)),
    ("suspension_env/HalfCar-v0", "half_class_c", ()),
    ("suspension_env/FullCar-v0", "full_class_c", ()),
])
def test_state_observation_is_what_a_state_env_observes(env_id, config, preview):
    """A sensors env's core gives, at every step and across an autoreset, the observation an env of the same
    config observing mode "state" shows when driven by the same actions on the same seeds (to the bit)."""
    from suspension_env.controllers import make_controller

    kw = dict(config=config, episode_duration=0.4, warmup=0.2, vectorization_mode="vector_entry_point")
    sensors = gym.make_vec(env_id, num_envs=3, observation={"mode": "sensors", "preview": list(preview)}, **kw)
    state = gym.make_vec(env_id, num_envs=3, observation={"mode": "state", "preview": list(preview)}, **kw)
    lqr = make_controller("lqr", state)
    obs_sensors, _ = sensors.reset(seed=8)
    obs, _ = state.reset(seed=8)
    core = sensors.unwrapped.core
    assert obs_sensors.shape[1] != obs.shape[1]
    for t in range(100):  # 40-step episodes: two autoresets
        np.testing.assert_array_equal(core.state_observation(), obs, err_msg=f"step {t}")
        action = lqr.predict(obs)[0]
        sensors.step(action)
        obs = state.step(action)[0]
