"""Fixed roads are unchanged by the per-episode event layouts: every frozen task config, the report's bump
and the fixed event course that ``quarter_course`` drove before its layout was drawn give the same episodes to
rounding (road under the wheels, observations, rewards), in the single and in the vector env.

The pins (``pinned_episodes.json``, :mod:`tests.roads.pinned`) were written by the code before the layouts existed
(commit e48da3b); they are numbers compared within rounding, not digests of the bytes, which depend on the CPU's SIMD
kernels that NumPy picks."""

from __future__ import annotations

import pytest

from .pinned import VECTOR_PINS, assert_same, episode_fingerprints, load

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
    (Q, "quarter_class_c"),
    (Q, "quarter_preview"),
    (Q, "quarter_semi_active"),
    (Q, "quarter_severe"),
    (H, "half_class_c"),
    (F, "full_class_c"),
    (H, "report_bump"),
    (Q, FIXED_COURSE),
]


def pin_name(config) -> str:
    return config if isinstance(config, str) else "fixed_course"


@pytest.mark.parametrize(("env_id", "config"), PINNED, ids=[pin_name(c) for _, c in PINNED])
def test_fixed_roads_give_the_episodes_they_gave_before(env_id, config):
    assert_same(episode_fingerprints(env_id, config), load(pin_name(config)))


@pytest.mark.parametrize(("env_id", "config"), [p for p in PINNED if pin_name(p[1]) in VECTOR_PINS],
                         ids=list(VECTOR_PINS))
def test_the_vector_env_gives_the_same_pinned_episodes(env_id, config):
    assert_same(episode_fingerprints(env_id, config, row=2), load(pin_name(config) + "/vector"))
