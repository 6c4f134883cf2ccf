"""Issue 14: env, config, reset and step inputs are refused up front, by name (or give the right data)."""

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.analysis import simulate
from suspension_env.envs import (
    MAX_EPISODE_STEPS,
    HalfCarEnv,
    QuarterCarEnv,
    QuarterCarVectorEnv,
    env_config,
)
from suspension_env.models import describe, load_vehicle, seat_point
from suspension_env.roads import HalfSineBump

QC = "suspension_env/QuarterCar-v0"
# a small bump 5 m ahead (inside the shortest episode below, 6.9 m: an event beyond an episode's reach is refused)
FLAT = {"kind": "events", "events": [{"type": "half_sine_bump", "height": 0.01, "length": 1.0, "start": 5.0}]}
ZERO = np.zeros(1, dtype=np.float32)


def run_to_truncation(env, limit=100_000):
    env.reset(seed=0)
    for n in range(1, limit + 1):
        _, _, terminated, truncated, info = env.step(ZERO)
        if terminated or truncated:
            return n, truncated, info
    raise AssertionError("the episode did not end")


# ---- the episode's own time limit ------------------------------------------------------------------------
@pytest.mark.parametrize(("kwargs", "steps"), [
    ({"control_period": 0.005}, 2000),  # 10 s / 5 ms
    ({"episode_duration": 20.0}, 2000),  # 20 s / 10 ms
    ({"episode_duration": 3.0, "control_period": 0.02}, 150),  # 3 s / 20 ms
])
def test_episode_ends_at_its_own_length_with_its_metrics(kwargs, steps):
    env = gym.make(QC, road=FLAT, warmup=0.0, **kwargs)
    n, truncated, info = run_to_truncation(env)
    assert (n, truncated) == (steps, True)
    assert "episode_metrics" in info
    assert info["episode_metrics"]["duration"] == pytest.approx(steps * kwargs.get("control_period", 0.01))


def test_vector_env_ends_at_the_same_length_with_metrics():
    venv = gym.make_vec(QC, num_envs=2, vectorization_mode="vector_entry_point", road=FLAT, warmup=0.0,
                        control_period=0.005)
    venv.reset(seed=0)
    steps, truncated = 0, np.zeros(2, dtype=bool)
    while not truncated.any() and steps < 3000:
        *_, truncated, info = venv.step(np.zeros((2, 1), dtype=np.float32))
        steps += 1
    assert steps == 2000 and truncated.all() and info["_episode_metrics"].all()  # 10 s / 5 ms


def test_registration_sets_no_fixed_time_limit_and_keeps_the_name():
    assert gym.spec(QC).max_episode_steps is None
    assert MAX_EPISODE_STEPS == 1000  # the default episode: 10 s / 10 ms


def test_make_with_a_longer_time_limit_still_ends_at_the_episode_with_metrics():
    env = gym.make(QC, road=FLAT, warmup=0.0, episode_duration=0.5, max_episode_steps=500)
    n, truncated, info = run_to_truncation(env)
    assert n == 50 and truncated and "episode_metrics" in info  # 0.5 s / 10 ms


# ---- physics_dt and the Wk filter's sampling rate ----------------------------------------------------------
@pytest.mark.parametrize("dt", [0.005, 0.01, 0.02, 0.04])
def test_physics_dt_beyond_the_wk_rate_is_refused_at_construction(dt):
    with pytest.raises(ValueError, match=r"physics_dt.*260 Hz") as exc:
        QuarterCarEnv(physics_dt=dt, control_period=dt)
    assert "3.846 ms" in str(exc.value)  # 1 / 260 Hz
    with pytest.raises(ValueError, match="physics_dt"):
        HalfCarEnv(physics_dt=dt, control_period=dt)


def test_physics_dt_at_the_wk_rate_runs_to_the_end():
    dt = 1.0 / 260.0
    env = QuarterCarEnv(physics_dt=dt, control_period=3 * dt, episode_duration=30 * 3 * dt, warmup=0.0, road=FLAT)
    n, truncated, info = run_to_truncation(env)
    assert n == 30 and truncated and np.isfinite(info["episode_metrics"]["weighted_rms"])


# ---- reset options -------------------------------------------------------------------------------------------
def test_reset_options_that_are_not_a_dict():
    env = QuarterCarEnv()
    with pytest.raises(TypeError, match=r"options must be a dict.*road_class.*got list"):
        env.reset(options=[1, 2])


def test_reset_vehicle_option_must_be_field_overrides():
    env = QuarterCarEnv()
    with pytest.raises(TypeError, match=r"options\['vehicle'\] must be a mapping.*'ks'.*got str 'sedan_quarter'"):
        env.reset(options={"vehicle": "sedan_quarter"})
    with pytest.raises(ValueError, match=r"unknown reset option\(s\) \['vehicle_name'\].*'vehicle'"):
        env.reset(options={"vehicle_name": "sedan_quarter"})


@pytest.mark.parametrize(("value", "error", "needle"), [
    (-1, ValueError, r"options\['road_seed'\] must be an integer >= 0, got -1"),
    ("3", TypeError, r"options\['road_seed'\] must be an integer"),
    (2.5, TypeError, r"options\['road_seed'\] must be an integer"),
])
def test_road_seed_option(value, error, needle):
    with pytest.raises(error, match=needle):
        QuarterCarEnv().reset(options={"road_seed": value})


def test_road_class_option():
    with pytest.raises(ValueError, match=r"options\['road_class'\].*A, B"):
        QuarterCarEnv().reset(options={"road_class": "Z"})
    _, info = QuarterCarEnv().reset(seed=0, options={"road_class": "b"})
    assert info["road_class"] == "B"


# ---- config types ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("key", ["randomization", "vehicle_overrides"])
def test_mappings_given_as_lists(key):
    with pytest.raises(TypeError, match=rf"{key} must be a mapping of vehicle field.*got list \[1, 2\]"):
        QuarterCarEnv(**{key: [1, 2]})


def test_episode_shorter_than_one_control_period_is_refused_at_construction():
    with pytest.raises(ValueError, match=r"episode_duration must be at least one control_period \(0.01 s\)"):
        env_config(episode_duration=0.001)


@pytest.mark.parametrize(("event", "needle"), [
    ({"type": "half_sine_bump", "height": -0.1, "length": 1.0, "start": 5.0}, "height"),
    ({"type": "half_sine_bump", "height": 0.1, "length": 0.0, "start": 5.0}, "length"),
    ({"type": "pothole", "depth": -0.05, "length": 0.5, "start": 5.0}, "depth"),
])
def test_bad_events_are_refused_at_construction(event, needle):
    with pytest.raises(ValueError, match=rf"road.events\[0\].*{needle}"):
        env_config(road={"kind": "events", "events": [event]})


# ---- vector env seeds and sizes ---------------------------------------------------------------------------
def test_vector_seed_as_an_array_is_a_list_of_seeds():
    venv = QuarterCarVectorEnv(num_envs=2, episode_duration=0.1)
    from_array, _ = venv.reset(seed=np.array([3, 4]))
    from_list, _ = venv.reset(seed=[3, 4])
    from_int, _ = venv.reset(seed=3)  # env i gets 3 + i
    np.testing.assert_array_equal(from_array, from_list)
    np.testing.assert_array_equal(from_array, from_int)


@pytest.mark.parametrize(("seed", "error", "needle"), [
    ("abc", TypeError, "seed must be an integer >= 0 or a list of 2 integers"),
    (np.array([[1, 2]]), ValueError, r"seed must be .*shape \(1, 2\)"),
    ([1], ValueError, "got 1 seeds"),
    ([1.5, 2], TypeError, "seed must be"),
    (-1, ValueError, "seed must be an integer >= 0"),
    (True, TypeError, "seed must be"),
])
def test_bad_vector_seeds(seed, error, needle):
    venv = QuarterCarVectorEnv(num_envs=2, episode_duration=0.1)
    with pytest.raises(error, match=needle):
        venv.reset(seed=seed)


@pytest.mark.parametrize(("num_envs", "error"), [(True, TypeError), (2.0, TypeError), (0, ValueError)])
def test_bad_num_envs(num_envs, error):
    with pytest.raises(error, match="num_envs must be an integer >= 1"):
        QuarterCarVectorEnv(num_envs=num_envs)


def test_bad_max_episode_steps():
    with pytest.raises(TypeError, match="max_episode_steps must be an integer"):
        QuarterCarVectorEnv(num_envs=1, max_episode_steps=True)


# ---- actions ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("action", [
    np.array([0.1 + 1j]), 0.1 + 1j, np.array([True]), True, np.array(["0.5"]), np.array([None], dtype=object),
])
def test_non_real_actions_are_type_errors(action):
    env = QuarterCarEnv()
    env.reset(seed=0)
    with pytest.raises(TypeError, match="action must be an array of real numbers"):
        env.step(action)
    venv = QuarterCarVectorEnv(num_envs=1)
    venv.reset(seed=0)
    with pytest.raises(TypeError, match="actions must be an array of real numbers"):
        venv.step(np.reshape(np.asarray(action), (1, 1)))


def test_integer_actions_are_real_numbers():
    env = QuarterCarEnv(info_signals=True)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([1]))
    assert info["actuator_force"] == pytest.approx(2500.0)  # a = 1: the full default max_force


def test_no_nan_leaves_a_step():
    env = QuarterCarEnv(road={"classes": ["H"], "speed_range": [40.0, 40.0]}, warmup=0.0, episode_duration=2.0)
    env.reset(seed=1)
    rng = np.random.default_rng(0)
    for _ in range(200):
        obs, reward, _, _, info = env.step(rng.choice([-50.0, 50.0], size=1))  # clipped to [-1, 1]
        assert np.isfinite(obs).all() and np.isfinite(reward)
        assert np.isfinite(info["body_acceleration"])


# ---- the seat: one rule, models.seat_point ----------------------------------------------------------------
@pytest.mark.parametrize("seat", [0.3, [0.0, 0.2], (-0.1, 0.0)])  # a one-item list is refused itself (issue 28)
def test_quarter_car_has_no_seat_off_its_corner(seat):
    with pytest.raises(ValueError, match=r"seat must lie within the quarter car's corners.*\[0, 0\]"):
        QuarterCarEnv(seat=seat)
    QuarterCarEnv(seat=0.0)  # its corner


def test_half_car_seat_outside_the_axles_is_refused_by_env_and_analysis_alike():
    params = load_vehicle("service_vehicle_half")
    x_out = params.lf + 0.5  # ahead of the front axle
    with pytest.raises(ValueError) as env_err:
        HalfCarEnv(seat=x_out)
    with pytest.raises(ValueError) as rule_err:
        seat_point(describe(params).model, x_out, "half_car")
    with pytest.raises(ValueError) as sim_err:
        simulate(params, HalfSineBump(0.05, 1.0, 2.0), 10.0, 0.1, point=x_out)
    assert str(rule_err.value) in str(env_err.value) and str(rule_err.value) in str(sim_err.value)
    assert f"[{-params.lr:g}, {params.lf:g}]" in str(rule_err.value)
    HalfCarEnv(seat=params.lf)  # on the front axle: inside
