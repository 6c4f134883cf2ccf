"""Fixed roads are unchanged by the per-episode event layouts: every frozen task config, the report's bump
and the fixed event course that ``quarter_course`` drove before its layout was drawn give the same episodes to
the bit (road under the wheels, observations, rewards), in the single and in the vector env.

The digests were recorded on the code before the layouts existed (commit e48da3b)."""

from __future__ import annotations

import hashlib

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401

Q, H, F = "suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0", "suspension_env/FullCar-v0"
#: quarter_course as it was: a fixed course on a class B road
FIXED_COURSE = {
    "vehicle": "sedan_quarter",
    "vehicle_overrides": {"bump_stops": {"compression": 0.06, "extension": 0.06, "stiffness": 200000.0}},
    "contact": "one_sided",
    "observation": {"mode": "state"},
    "road": {"kind": "iso8608", "classes": ["B"], "speed_range": [10.0, 25.0], "events": [
        {"type": "half_sine_bump", "height": 0.06, "length": 0.5, "start": 8.0},
        {"type": "pothole", "depth": 0.05, "length": 0.6, "start": 22.0},
        {"type": "cosine_bump", "height": 0.10, "length": 1.5, "start": 36.0},
        {"type": "step", "height": 0.04, "start": 50.0, "ramp_length": 0.1},
        {"type": "step", "height": -0.04, "start": 62.0, "ramp_length": 0.1},
        {"type": "half_sine_bump", "height": 0.12, "length": 0.8, "start": 76.0},
        {"type": "pothole", "depth": 0.08, "length": 0.4, "start": 90.0, "shape": "rectangular"},
    ]},
}
PINNED = [
    (Q, "quarter_class_c", "10cf24f93b8939ca"),
    (Q, "quarter_preview", "5fd4786692dd0d4f"),
    (Q, "quarter_semi_active", "f6f6ac049c331aa6"),
    (Q, "quarter_severe", "2352cb31813c92bb"),
    (H, "half_class_c", "c70688ce6a139e36"),
    (F, "full_class_c", "a562236dc732adfc"),
    (H, "report_bump", "fec64c8fa0c84094"),
    (Q, FIXED_COURSE, "714f80b8eaeec1e9"),
]


def _action(k: int, shape: tuple[int, ...]) -> np.ndarray:
    return np.full(shape, 0.3 * np.sin(k), dtype=np.float32)


def digest(env_id, config, seed=5, steps=40) -> str:
    env = gym.make(env_id, config=config)
    h = hashlib.sha256()
    obs, _ = env.reset(seed=seed)
    h.update(np.ascontiguousarray(env.unwrapped.core.zr).tobytes())
    h.update(obs.tobytes())
    for k in range(steps):
        obs, reward, *_ = env.step(_action(k, env.action_space.shape))
        h.update(obs.tobytes())
        h.update(np.float64(reward).tobytes())
    env.close()
    return h.hexdigest()[:16]


def vector_digest(env_id, config, row, seed=5, steps=40, n=3) -> str:
    """Env ``row`` of a native vector env seeded ``seed`` (env i is the single env seeded seed + i)."""
    venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", config=config)
    h = hashlib.sha256()
    obs, _ = venv.reset(seed=seed - row)
    h.update(np.ascontiguousarray(venv.unwrapped.core.zr[row : row + 1]).tobytes())
    h.update(obs[row].tobytes())
    for k in range(steps):
        obs, reward, *_ = venv.step(np.stack([_action(k, venv.single_action_space.shape)] * n))
        h.update(obs[row].tobytes())
        h.update(np.float64(reward[row]).tobytes())
    venv.close()
    return h.hexdigest()[:16]


@pytest.mark.parametrize(("env_id", "config", "expected"), PINNED,
                         ids=[c if isinstance(c, str) else "fixed_course" for _, c, _ in PINNED])
def test_fixed_roads_give_the_episodes_they_gave_before(env_id, config, expected):
    assert digest(env_id, config) == expected


@pytest.mark.parametrize(("env_id", "config", "expected"), [PINNED[3], PINNED[6], PINNED[7]],
                         ids=["quarter_severe", "report_bump", "fixed_course"])
def test_the_vector_env_gives_the_same_pinned_episodes(env_id, config, expected):
    assert vector_digest(env_id, config, row=2) == expected
