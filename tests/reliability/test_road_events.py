"""Road events in the envs: fixed events within what the episode reaches, and layouts drawn per episode seed.

- A fixed event starting behind the leading wheel at the start of the episode, or beyond the farthest the
  episode reads the road (the fastest speed times the episode's duration, plus the longest preview), is refused
  by name with its start (issue 28: "road events that start behind the car or 1e9 m ahead are accepted"; they
  were bounded only by 2e7 m).
- ``quarter_course`` draws its layout per episode seed: the single env, the native vector env (also after its
  autoresets) and SB3's adapter give the same layout and the same episode for the same seed; two seeds give two
  layouts; the reported layout is the road the car drives; every event lies in the ranges the YAML header
  documents.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401
from suspension_env.envs import HalfCarEnv, QuarterCarEnv
from suspension_env.envs.config import env_config

Q, H = "suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0"
BUMP = {"type": "half_sine_bump", "height": 0.05, "length": 1.0}
# quarter_course's documented distribution (its YAML header): the ranges every event must lie in
COURSE = {"half_sine_bump": {"height": (0.04, 0.12), "length": (0.4, 1.0)},
          "cosine_bump": {"height": (0.04, 0.12), "length": (1.0, 2.0)},
          "pothole": {"depth": (0.04, 0.08), "length": (0.3, 0.8)},
          "step": {"height": (0.04, 0.06), "ramp_length": (0.05, 0.2)}}
SHORT = {"warmup": 0.1, "episode_duration": 5.0}  # 50 .. 125 m: the course (at least 46 m) still fits


# ---- fixed events: from the car's start to the episode's reach ---------------------------------------------
@pytest.mark.parametrize(("road", "kwargs", "reach"), [
    ({"kind": "events", "speed_range": [10.0, 10.0]}, {"episode_duration": 5.0}, 50.0),  # 10 m/s x 5 s
    ({"kind": "events", "speed_range": [5.0, 12.0]}, {"episode_duration": 5.0}, 60.0),  # the fastest: 12 m/s
    ({"kind": "events", "speed_range": [10.0, 10.0]}, {"episode_duration": 5.0, "observation": {"preview": [0.5, 2.0]}},
     52.0),  # + the longest preview
    ({"kind": "iso8608", "speed_range": [10.0, 10.0]}, {"episode_duration": 2.0, "warmup": 0.5}, 20.0),  # warm-up behind
])
def test_a_fixed_event_beyond_the_episodes_reach_is_refused_with_its_start(road, kwargs, reach):
    at_reach = {**road, "events": [BUMP | {"start": 3.0}, BUMP | {"start": reach}]}
    QuarterCarEnv(road=at_reach, **kwargs).reset(seed=0)  # the last position the episode reads: allowed
    beyond = {**road, "events": [BUMP | {"start": 3.0}, BUMP | {"start": reach + 0.5}]}
    with pytest.raises(ValueError) as exc:
        env_config(road=beyond, **kwargs)
    msg = str(exc.value)
    assert msg.startswith("road.events[1].start must be from 0 (the leading wheel at the start of the episode")
    assert f"to {reach:g} m" in msg and f"got {reach + 0.5:g} m (half_sine_bump)" in msg and "never met" in msg


@pytest.mark.parametrize("start", [-1e9, -0.5, -1e-9])
def test_a_fixed_event_behind_the_car_is_refused(start):
    with pytest.raises(ValueError, match=r"road\.events\[0\]\.start must be from 0 .*got -"):
        QuarterCarEnv(road={"kind": "iso8608", "events": [BUMP | {"start": start}]})


def test_the_reach_follows_the_episode_not_an_absolute_bound():
    """1 km ahead: refused in the default 200 m episode (20 m/s x 10 s), met in a 60 s one (1200 m)."""
    road = {"kind": "events", "events": [BUMP | {"start": 1000.0}]}
    with pytest.raises(ValueError, match=r"road\.events\[0\]\.start .* to 200 m .* got 1000 m"):
        QuarterCarEnv(road=road)
    assert HalfCarEnv(road=road, episode_duration=60.0).config.road.events[0]["start"] == 1000.0


def test_the_vector_env_refuses_the_same():
    with pytest.raises(ValueError, match=r"road\.events\[0\]\.start .* to 200 m .* got 1e\+09 m"):
        gym.make_vec(Q, num_envs=2, vectorization_mode="vector_entry_point",
                     road={"kind": "events", "events": [BUMP | {"start": 1e9}]})


# ---- drawn layouts: validated against the episode ------------------------------------------------------------
def test_a_layout_that_does_not_fit_the_slowest_episode_is_refused_naming_both():
    road = {"kind": "events", "speed_range": [5.0, 20.0],
            "events": {"random": {"count": [1, 20], "types": {"cosine_bump": {"height": 0.05, "length": [1.0, 3.0]}}}}}
    # 5 + 20 x (3 + 2) + 5 = 110 m against 5 m/s x 10 s = 50 m
    with pytest.raises(ValueError, match=r"road\.events: the layout needs episodes of at least 110 m .* the shortest "
                                         r"drives 50 m \(road\.speed_range min 5 m/s x episode_duration 10 s\)"):
        env_config(road=road)
    assert env_config(road=road, episode_duration=22.0).road.layout.random  # 110 m at 5 m/s


def test_a_reset_speed_too_slow_for_the_layout_is_refused_and_leaves_the_env_as_it_was():
    env = gym.make(Q, config="quarter_course", **SHORT)
    obs, _ = env.reset(seed=1)
    with pytest.raises(ValueError, match=r"needs an episode of at least 46 m .* this one drives 25 m"):
        env.reset(seed=1, options={"speed": 5.0})  # 5 m/s x 5 s
    _, info = env.reset(seed=1, options={"speed": 12.0})
    assert info["speed"] == 12.0


def test_a_bad_layout_key_in_an_env_config_is_named():
    with pytest.raises(ValueError, match=r"road\.events\.random\.types\.pothole: unknown key\(s\) \['deep'\]"):
        QuarterCarEnv(road={"events": {"random": {"count": 3, "types": {"pothole": {"deep": 0.05, "length": 0.5}}}}})
    # a wrong type: TypeError from the road section, which env_config reports as the section's ValueError
    with pytest.raises(ValueError, match=r"road: road\.events must be a list of event mappings or a mapping"):
        QuarterCarEnv(road={"events": "random"})
    with pytest.raises(ValueError, match=r"road: road\.events\.random\.count must be an integer, got float"):
        QuarterCarEnv(road={"events": {"random": {"count": 3.0, "types": {"step": {"height": 0.05}}}}})


# ---- drawn layouts: one seed one layout, single = vector ---------------------------------------------------
def _episode(env, seed=None, steps=600):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for k in range(steps):
        obs, reward, *_ = env.step(np.array([0.5 * np.sin(0.05 * k)], dtype=np.float32))
        out.append(obs)
    return info, np.array(out)


def test_one_seed_gives_one_layout_and_two_seeds_two_layouts():
    env = gym.make(Q, config="quarter_course", **SHORT)
    a, obs_a = _episode(env, seed=7, steps=50)
    b, obs_b = _episode(env, seed=7, steps=50)
    c, _ = _episode(env, seed=8, steps=50)
    assert a["road_events"] == b["road_events"] and np.array_equal(obs_a, obs_b)
    assert a["road_events"] != c["road_events"]
    starts = {tuple(round(e["start"], 6) for e in env.reset(seed=s)[1]["road_events"]) for s in range(40)}
    assert len(starts) == 40


def test_the_vector_env_draws_each_envs_layout_as_the_single_env_also_after_autoreset():
    n, steps = 3, 500  # 5 s episodes at 10 ms
    venv = gym.make_vec(Q, num_envs=n, vectorization_mode="vector_entry_point", config="quarter_course", **SHORT)
    single = gym.make(Q, config="quarter_course", **SHORT)
    obs, info = venv.reset(seed=20)
    first = [_episode(single, seed=20 + i, steps=steps) for i in range(n)]
    second = [None] * n
    for i in range(n):  # each single env's next episode: its generator goes on, as the vector env's does
        single.reset(seed=20 + i)
        for _ in range(steps):
            single.step(np.zeros(1, dtype=np.float32))
        second[i] = _episode(single, steps=steps)
    assert info["_road_events"].all()
    vobs = [obs]
    for k in range(steps):
        obs, *_ = venv.step(np.full((n, 1), 0.5 * np.sin(0.05 * k), dtype=np.float32))
        vobs.append(obs)
    vobs = np.array(vobs)
    for i in range(n):
        assert info["road_events"][i] == first[i][0]["road_events"] == venv.unwrapped.road_events(i)
        np.testing.assert_array_equal(vobs[:, i], first[i][1])
    obs, *_ = venv.step(np.zeros((n, 1), dtype=np.float32))  # the next-step autoreset: new episodes, new layouts
    for i in range(n):
        assert venv.unwrapped.road_events(i) == second[i][0]["road_events"] != first[i][0]["road_events"]
        np.testing.assert_array_equal(obs[i], second[i][1][0])


def test_sb3s_adapter_drives_the_same_layouts():
    from suspension_env.agents.vec_env import make_vec_env

    venv = make_vec_env(Q, 2, seed=30, env_kwargs={"config": "quarter_course", **SHORT})
    obs = venv.reset()
    single = gym.make(Q, config="quarter_course", **SHORT)
    for i in range(2):
        o, info = single.reset(seed=30 + i)
        np.testing.assert_array_equal(obs[i], o)
        assert venv.venv.road_events(i) == info["road_events"]


def test_the_reported_layout_is_the_road_the_car_drives():
    """The same seed with the drawn layout written as a fixed course: the layout is drawn after the speed and the
    road's phases, so the background road, the speed and the events are the same, and so is the road under the
    wheel at every sample, to the bit."""
    cfg = env_config("quarter_course", **SHORT)
    drawn = gym.make(Q, config=cfg)
    _, info = drawn.reset(seed=5)
    road = {**{k: getattr(cfg.road, k) for k in ("kind", "classes", "speed_range")}, "events": info["road_events"]}
    fixed = gym.make(Q, config=cfg, road=road)
    _, info_fixed = fixed.reset(seed=5)
    assert info_fixed["speed"] == info["speed"] and info_fixed["road_events"] == info["road_events"]
    np.testing.assert_array_equal(drawn.unwrapped.core.zr, fixed.unwrapped.core.zr)
    assert np.ptp(drawn.unwrapped.core.zr) > 0.04  # the events are there (4 cm at least)


def test_a_layout_on_an_events_road_and_on_the_half_car():
    road = {"kind": "events", "speed_range": [8.0, 12.0],
            "events": {"random": {"count": [2, 4], "types": {"cosine_bump": {"height": [0.02, 0.05],
                                                                              "length": [0.5, 1.5]}}}}}
    venv = gym.make_vec(H, num_envs=2, vectorization_mode="vector_entry_point", road=road, episode_duration=4.0)
    obs, info = venv.reset(seed=3)
    for i in range(2):
        env = gym.make(H, road=road, episode_duration=4.0)
        o, single = env.reset(seed=3 + i)
        np.testing.assert_array_equal(obs[i], o)
        assert single["road_events"] == info["road_events"][i]
        assert 2 <= len(single["road_events"]) <= 4


# ---- quarter_course: the documented distribution -------------------------------------------------------------
def test_quarter_course_draws_inside_its_documented_ranges():
    env = gym.make(Q, config="quarter_course")
    counts, kinds = [], set()
    for seed in range(60):
        _, info = env.reset(seed=1_000 + seed)
        events, distance = info["road_events"], info["speed"] * 10.0  # the episode: 10 s
        assert 10.0 <= info["speed"] <= 25.0 and 5 <= len(events) <= 9
        counts.append(len(events))
        end = 5.0  # the first start, then the previous event's end and 2 m of plain road
        level = 0.0
        for e in events:
            kinds.add(e["type"])
            for arg, (lo, hi) in COURSE[e["type"]].items():
                value = abs(e[arg]) if e["type"] == "step" and arg == "height" else e[arg]
                assert lo <= value <= hi
            if e["type"] == "step":
                level = 0.0 if level else e["height"]
            assert e["start"] >= end
            end = e["start"] + e.get("length", e.get("ramp_length", 0.0)) + 2.0
        assert end - 2.0 <= distance - 5.0 + 1e-9
    assert kinds == set(COURSE) and len(set(counts)) >= 4
