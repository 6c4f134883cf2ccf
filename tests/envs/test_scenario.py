"""An event course on top of an ISO 8608 road (road.kind iso8608 with road.events)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401


def _road_under_wheel(env_kwargs: dict, seed: int, steps: int) -> tuple[np.ndarray, float]:
    env = gym.make("suspension_env/QuarterCar-v0", observation={"mode": "state"}, **env_kwargs)
    obs, info = env.reset(seed=seed)
    u = env.unwrapped
    i, scale = u.observation_names.index("z_road"), u.observation_scales[u.observation_names.index("z_road")]
    z = [obs[i] * scale]
    for _ in range(steps):
        obs, *_ = env.step(np.zeros(1, dtype=np.float32))
        z.append(obs[i] * scale)
    env.close()
    return np.array(z, dtype=float), float(info["speed"])


@pytest.mark.parametrize("speed", [12.0, 23.5])
def test_events_on_an_iso_road_add_the_event_profile_at_its_position(speed):
    """Same seed with and without the course: the difference under the wheel is the bump's own formula,
    h sin(pi u / L) for u = v t - start in [0, L], placed from the wheel at the start of the episode."""
    h, L, start = 0.05, 0.8, 3.0
    base = {"road": {"kind": "iso8608", "classes": ["B"], "speed_range": [speed, speed]}}
    course = {"road": {**base["road"], "events": [{"type": "half_sine_bump", "height": h, "length": L,
                                                    "start": start}]}}
    steps = 60
    z0, v0 = _road_under_wheel(base, 11, steps)
    z1, v1 = _road_under_wheel(course, 11, steps)
    assert v0 == v1 == speed
    u = speed * 0.01 * np.arange(steps + 1) - start  # control period 10 ms
    expected = np.where((u >= 0) & (u <= L), h * np.sin(np.pi * np.clip(u, 0, L) / L), 0.0)
    assert np.max(expected) > 0.9 * h  # the window covers the bump
    np.testing.assert_allclose(z1 - z0, expected, atol=1e-6)
    assert np.std(z0) > 1e-4  # the random road is there underneath


def test_the_course_task_config_builds_and_has_its_events():
    env = gym.make("suspension_env/QuarterCar-v0", config="quarter_course")
    cfg = env.unwrapped.config
    assert cfg.road.kind == "iso8608" and cfg.road.classes == ("B",)
    assert cfg.road.layout.random and set(cfg.road.events["random"]["types"]) >= {"half_sine_bump", "pothole", "step"}
    assert cfg.contact == "one_sided" and cfg.observation.mode == "state"
    _, info = env.reset(seed=0)
    assert {e["type"] for e in info["road_events"]} <= {"half_sine_bump", "cosine_bump", "pothole", "step"}
    assert 5 <= len(info["road_events"]) <= 9
    env.close()


def test_a_bad_event_on_an_iso_road_is_refused_by_name():
    with pytest.raises(ValueError, match=r"road\.events\[0\]"):
        gym.make("suspension_env/QuarterCar-v0",
                 road={"kind": "iso8608", "events": [{"type": "half_sine_bump", "height": 0.05, "length": -1.0}]})


def test_a_batch_reset_samples_each_episode_road_under_each_wheel():
    """Half car, four envs of random speeds, with preview: the heights the reset wrote are the episode road's
    at the front wheel x0 + v t and the rear wheel a wheelbase behind (plus each preview distance)."""
    preview = [0.5, 1.5]
    vec = gym.make_vec("suspension_env/HalfCar-v0", num_envs=4, vectorization_mode="vector_entry_point",
                       road={"classes": ["C", "E"], "speed_range": [8.0, 30.0]},
                       observation={"mode": "sensors", "preview": preview})
    vec.reset(seed=21)
    core = vec.unwrapped.core if hasattr(vec.unwrapped, "core") else vec.core
    wheelbase = core.vehicle.wheelbase
    dt, K = core.config.physics_dt, core.K
    t = np.arange(core.n_samples + 1) * dt
    assert len(set(core.speed.tolist())) == 4
    for i in range(4):
        front = core.x0[i] + core.speed[i] * t
        expected = np.stack([core.roads[i].height(front), core.roads[i].height(front - wheelbase)], axis=1)
        np.testing.assert_allclose(core.zr[i], expected, rtol=0, atol=1e-15)
        tc = t[core.n_warm :: K]
        for p, d in enumerate(preview):
            np.testing.assert_allclose(core.preview[i, :, 0, p], core.roads[i].height(core.x0[i] + core.speed[i] * tc + d),
                                       rtol=0, atol=1e-15)


def test_a_refused_reset_leaves_the_episode_as_it_was():
    """A bad option after a valid one: the error names it, and the env steps on its old episode with its old
    vehicle, exactly as an env that never saw the refused reset."""
    env, twin = (gym.make("suspension_env/QuarterCar-v0") for _ in range(2))
    for e in (env, twin):
        e.reset(seed=4)
        e.step(np.zeros(1, dtype=np.float32))
    with pytest.raises(ValueError, match=r"options\['speed'\]"):
        env.reset(options={"vehicle": {"ks": 30000.0}, "speed": -1.0})
    core = env.unwrapped.core
    assert core.params[0].ks == twin.unwrapped.core.params[0].ks != 30000.0
    for _ in range(5):
        a = np.full(1, 0.3, dtype=np.float32)
        np.testing.assert_array_equal(env.step(a)[0], twin.step(a)[0])
