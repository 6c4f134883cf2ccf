"""Rendering: frames of the right shape and type that change when the car moves; airborne tires in red; the
views derived from the vehicle's description (a rear view showing the roll for a vehicle with corners off the
centre line, none for the quarter and the half car)."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.envs.registration import ALL_ENV_IDS
from suspension_env.envs.rendering import rear_corners, road_for_drawing, side_corners

FULL = "suspension_env/FullCar-v0"
# a flat road (its only event 150 m ahead, out of view; within the episode's 200 m, as every event must be): the
# full car at rest is symmetric
FLAT = {"kind": "events", "events": [{"type": "half_sine_bump", "height": 0.05, "length": 1.0, "start": 150.0}]}
# the full car's layout: the rear view is a panel at the top right, the side view below it
REAR_PANEL = (slice(0, 192), slice(320, 640))


def red(f):
    """Pixels of a pure red (airborne) tire; the translucent body is not pure red."""
    return np.sum((f[..., 0] > 200) & (f[..., 1] < 60) & (f[..., 2] < 60))


def body_top_rows(panel):
    """Topmost row of the (translucent red) body in each column of a rear-view panel, -1 where there is none."""
    body = (panel[..., 0] > 180) & (panel[..., 1] > 60) & (panel[..., 1] < 110) & (panel[..., 2] < 110)
    return np.where(body.any(axis=0), body.argmax(axis=0), -1)


def body_tilt(frame):
    """Rows by which the rear view's body top is lower at its right end than at its left end (> 0: the right
    side down, a positive roll)."""
    top = body_top_rows(frame[REAR_PANEL])
    cols = np.flatnonzero(top >= 0)
    assert len(cols) > 100  # the body is in the panel
    return int(top[cols[-5]]) - int(top[cols[4]])


def full_car(**kw):
    env = gym.make(FULL, render_mode="rgb_array", warmup=0.0, **kw)
    env.reset(seed=0)
    return env


@pytest.mark.parametrize("env_id", ALL_ENV_IDS)
def test_rgb_array_frames(env_id):
    env = gym.make(env_id, render_mode="rgb_array", episode_duration=1.0, warmup=0.0)
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (360, 640, 3) and first.dtype == np.uint8
    for _ in range(30):
        env.step(np.ones(env.action_space.shape, dtype=np.float32))
    moved = env.render()
    assert moved.shape == first.shape
    assert np.mean(np.any(moved != first, axis=2)) > 0.001  # the road passed, the body moved, arrows appeared
    env.close()


def test_airborne_tire_is_drawn_red():
    drop = {"kind": "events", "events": [{"type": "step", "height": -0.3, "start": 1.0}], "speed_range": [10.0, 10.0]}
    env = gym.make("suspension_env/QuarterCar-v0", info_signals=True, render_mode="rgb_array", road=drop, warmup=0.0)
    env.reset(seed=0)
    before = red(env.render())
    airborne = False
    for _ in range(20):
        *_, info = env.step(np.zeros(1, dtype=np.float32))
        if not info["contact"][0]:
            airborne = True
            break
    assert airborne
    assert red(env.render()) > before + 500  # the wheel (about 1500 px) turned red


def test_check_env_with_rendering():
    env = gym.make("suspension_env/HalfCar-v0", render_mode="rgb_array", episode_duration=0.5, warmup=0.0)
    check_env(env.unwrapped)


def test_render_fps_is_one_frame_per_control_step() -> None:
    # a frame per control step plays in real time: 1 / 0.02 s = 50 frames per second
    env = gym.make("suspension_env/QuarterCar-v0", render_mode="rgb_array", control_period=0.02)
    assert env.metadata["render_fps"] == 50
    env.close()


# ---- views from the vehicle's description ----------------------------------------------------------------
def test_views_follow_the_corners():
    names = {}
    for env_id in ALL_ENV_IDS:
        env = gym.make(env_id)
        v = env.unwrapped.core.vehicle
        names[env_id] = ([v.corner_names[i] for i in side_corners(v)], [v.corner_names[i] for i in rear_corners(v)])
        env.close()
    assert names["suspension_env/QuarterCar-v0"] == (["corner"], [])  # on the centre line: no rear view
    assert names["suspension_env/HalfCar-v0"] == (["front", "rear"], [])
    # seen from the left: the left wheels, leading first; from behind: the leading axle, the car's left on the left
    assert names[FULL] == (["front_left", "rear_left"], ["front_left", "front_right"])
    assert names["suspension_env/Vehicle-v0"] == (["front_left", "drive_1_left", "drive_2_left"],  # the 3-axle truck
                                                  ["front_left", "front_right"])


def test_road_for_drawing_reads_the_track():
    from suspension_env.roads.tracks import ISO8608Pair

    pair = ISO8608Pair("D", length=100.0, track_width=1.5, seed=3)
    x = np.linspace(20.0, 40.0, 50)
    left, right = road_for_drawing(pair, x, "left"), road_for_drawing(pair, x, "right")
    np.testing.assert_array_equal(left, pair.left.height(x))
    np.testing.assert_array_equal(right, pair.right.height(x))
    assert not np.array_equal(left, right)
    np.testing.assert_array_equal(road_for_drawing(pair, x), left)  # "center" (the default) reads the left track
    np.testing.assert_array_equal(road_for_drawing(pair, x, "center"), left)
    # a synthesized profile is drawn flat beyond its ends, on every track
    outside = np.array([pair.left.start - 5.0, pair.x_end + 5.0])
    np.testing.assert_array_equal(road_for_drawing(pair, outside, "right"), 0.0)
    # a plain road is the same on every track
    np.testing.assert_array_equal(road_for_drawing(pair.left, x, "right"), left)


# ---- the full car's rear view ----------------------------------------------------------------------------
def test_full_car_frame():
    env = full_car(road=FLAT)
    frame = env.render()
    assert frame.shape == (360, 640, 3) and frame.dtype == np.uint8
    assert abs(body_tilt(frame)) <= 1  # at rest on a flat road: a level body
    env.close()


def test_full_car_rear_view_shows_the_roll():
    env = full_car(road=FLAT)
    core = env.unwrapped.core
    roll = core.vehicle.dofs.index("roll")
    level = env.render()
    for angle in (0.05, -0.05):  # rad, positive right side down
        core.z[0, roll] = angle
        rolled = env.render()
        region = np.any(rolled[REAR_PANEL] != level[REAR_PANEL], axis=2)
        assert np.sum(region) > 500  # the body tilted in the rear view
        tilt = body_tilt(rolled)
        assert np.sign(tilt) == np.sign(angle) and abs(tilt) >= 6  # about 2 * 0.975 m * 0.05 rad * 100 px/m
    core.z[0, roll] = 0.0
    assert np.array_equal(env.render(), level)
    env.close()


def test_one_sided_bump_rolls_the_rear_view():
    bump = {"kind": "events", "events": [{"type": "half_sine_bump", "height": 0.05, "length": 1.0, "start": 2.0,
                                          "side": "left"}]}
    try:
        env = full_car(road=bump)
    except (ValueError, TypeError) as exc:
        pytest.skip(f"one-sided road events are not available: {exc}")
    roll = env.unwrapped.core.vehicle.dofs.index("roll")
    tilts, rolls = [], []
    for _ in range(60):
        env.step(np.zeros(env.action_space.shape, dtype=np.float32))
        rolls.append(float(env.unwrapped.core.z[0, roll]))
        tilts.append(body_tilt(env.render()))
    k = int(np.argmax(np.abs(rolls)))
    assert rolls[k] > 0.005  # rad: the bump under the left wheels lifted the left side (right side down)
    assert np.sign(tilts[k]) == np.sign(rolls[k]) and abs(tilts[k]) >= 1
    env.close()


def test_full_car_airborne_tire_is_drawn_red():
    env = full_car(road=FLAT)
    core = env.unwrapped.core
    v = core.vehicle
    before = env.render()
    assert red(before) == 0
    # the front right wheel, seen only in the rear view, far below the road and out of contact
    i = v.corner_names.index("front_right")
    core.z[0, len(v.dofs) + i] = -0.25
    core.signals["contact"] = np.ones((1, v.n_corners), dtype=bool)
    core.signals["contact"][0, i] = False
    frame = env.render()
    assert red(frame[REAR_PANEL]) > 500  # the tire (about 1400 px) turned red in the rear view
    assert red(frame) == red(frame[REAR_PANEL])  # and no tire of the side view
    # the rear left wheel is seen only in the side view
    core.z[0, len(v.dofs) + i] = 0.0
    core.signals["contact"][0, i] = True
    core.signals["contact"][0, v.corner_names.index("rear_left")] = False
    frame = env.render()
    assert red(frame[REAR_PANEL]) == 0 and red(frame) > 500
    env.close()
