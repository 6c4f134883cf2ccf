"""Rendering: frames of the right shape and type that change when the car moves; airborne tires in red."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import suspension_env


@pytest.mark.parametrize("env_id", suspension_env.ENV_IDS)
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
    env = gym.make("suspension_env/QuarterCar-v0", render_mode="rgb_array", road=drop, warmup=0.0)
    env.reset(seed=0)
    red = lambda f: np.sum((f[..., 0] > 200) & (f[..., 1] < 60) & (f[..., 2] < 60))  # noqa: E731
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
