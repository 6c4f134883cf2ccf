"""FullCar-v0: two-track roads, one-sided events, and the symmetric reduction to the half car at the
env level (the same physics core, read through the vehicle description)."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401
from suspension_env.models import HalfCarParams, load_vehicle

BUMP = {"type": "half_sine_bump", "height": 0.04, "length": 1.0, "start": 3.0}


def _run(env: gym.Env, steps: int, action: np.ndarray | None = None) -> list[dict]:
    env.reset(seed=0)
    a = np.zeros(env.action_space.shape, dtype=np.float32) if action is None else action
    return [env.step(a)[4] for _ in range(steps)]


def test_rear_wheels_run_on_the_front_wheels_tracks_delayed_by_the_wheelbase():
    env = gym.make("suspension_env/FullCar-v0", road={"tracks": "isotropic"})
    env.reset(seed=3)
    core = env.unwrapped.core
    p = load_vehicle("sedan_full")
    lag = (p.lf + p.lr) / core.speed[0] / core.dt  # samples: 2.7 m at 20 m/s = 135
    assert lag == pytest.approx(round(lag), abs=1e-9)
    lag = int(round(lag))
    zr = core.zr[0]  # (samples, corners): front_left, front_right, rear_left, rear_right
    np.testing.assert_allclose(zr[lag:, 2], zr[:-lag, 0], atol=1e-12)
    np.testing.assert_allclose(zr[lag:, 3], zr[:-lag, 1], atol=1e-12)
    # isotropic tracks differ (coherence < 1 away from n = 0) but are strongly correlated
    left, right = zr[:, 0], zr[:, 1]
    assert np.max(np.abs(left - right)) > 1e-3
    assert np.corrcoef(left, right)[0, 1] > 0.5


def test_identical_tracks_give_a_symmetric_car_no_roll():
    env = gym.make("suspension_env/FullCar-v0", road={"tracks": "identical"})
    infos = _run(env, 200)
    core = env.unwrapped.core
    np.testing.assert_array_equal(core.zr[0][:, 0], core.zr[0][:, 1])
    assert max(abs(i["roll_acceleration"]) for i in infos) < 1e-9
    assert max(i["reward_terms"]["roll"] for i in infos) < 1e-18


def test_an_event_under_the_left_wheels_lifts_the_left_side():
    env = gym.make("suspension_env/FullCar-v0", warmup=0.0, road={"kind": "events", "events": [{**BUMP, "side": "left"}]})
    env.reset(seed=0)
    core = env.unwrapped.core
    assert np.all(core.zr[0][:, [1, 3]] == 0.0) and core.zr[0][:, 0].max() == pytest.approx(0.04)
    i_roll = core.vehicle.dofs.index("roll")
    rolls = []
    for _ in range(250):  # 2.5 s: the front wheel reaches the bump at 3 m / 20 m/s = 0.15 s
        env.step(np.zeros(4, dtype=np.float32))
        rolls.append(core.z[0, i_roll])
    # the left side is lifted, i.e. the right side is down relative to it: roll (positive right side
    # down, z(y) = zs + y*phi) goes positive first
    first = next(r for r in rolls if abs(r) > 1e-5)
    assert first > 0.0
    assert max(rolls) > 1e-3


@pytest.mark.parametrize("road", [{"tracks": "identical"},
                                  {"kind": "events", "events": [{**BUMP, "height": 0.12}]}])
def test_symmetric_full_car_equals_the_half_car_with_axle_summed_parameters(road):
    """Passive, identical tracks: the full car's heave and pitch are the half car's with each axle's two
    corners summed, so comfort and pitch terms agree; per-corner terms: each full-car corner carries half
    the half car's axle, (dF/F)^2 and (s/limit)^2 per corner are equal, and the full car sums four."""
    f = load_vehicle("sedan_full")
    h = HalfCarParams(ms=f.ms, iy=f.iy, muf=2 * f.muf, mur=2 * f.mur, kf=2 * f.kf, kr=2 * f.kr, cf=2 * f.cf,
                      cr=2 * f.cr, ktf=2 * f.ktf, ktr=2 * f.ktr, ctf=2 * f.ctf, ctr=2 * f.ctr, lf=f.lf, lr=f.lr)
    full = gym.make("suspension_env/FullCar-v0", info_signals=True, road=road)
    half = gym.make("suspension_env/HalfCar-v0", info_signals=True, vehicle=h,
                    road={k: v for k, v in road.items() if k != "tracks"},
                    reward=dataclasses.asdict(full.unwrapped.config.reward))
    a = _run(full, 300)
    b = _run(half, 300)
    assert max(x["tire_force"].min() for x in a) >= 0.0
    if "kind" in road:  # the 12 cm bump lifts the wheels off: one-sided contact in both
        assert min(x["tire_force"].min() for x in b) == 0.0
    for x, y in zip(a, b, strict=True):
        for term in ("comfort", "pitch"):
            assert x["reward_terms"][term] == pytest.approx(y["reward_terms"][term], rel=1e-9, abs=1e-14)
        for term in ("tire_load", "travel", "airborne"):
            scale = 1.0 if term == "airborne" else 2.0
            assert x["reward_terms"][term] == pytest.approx(scale * y["reward_terms"][term], rel=1e-9, abs=1e-14)
        np.testing.assert_allclose(x["tire_force"][[0, 2]], 0.5 * y["tire_force"], rtol=1e-9, atol=1e-7)
        np.testing.assert_allclose(x["travel"][[0, 2]], y["travel"], rtol=1e-9, atol=1e-13)


def test_seat_outside_the_wheels_footprint_is_refused():
    with pytest.raises(ValueError, match="seat must lie within"):
        gym.make("suspension_env/FullCar-v0", seat=[0.0, 1.0])
    with pytest.raises(ValueError, match="seat must lie within"):
        gym.make("suspension_env/QuarterCar-v0", seat=0.5)
    env = gym.make("suspension_env/FullCar-v0", seat=[0.3, 0.35])
    assert env.unwrapped.core.vehicle.seat.y == 0.35


def test_off_centre_seat_feels_roll():
    """At y = 0.5 m the seat's vertical acceleration includes + y * roll acceleration."""
    ev = {"kind": "events", "events": [{**BUMP, "side": "left"}]}
    centre = _run(gym.make("suspension_env/FullCar-v0", warmup=0.0, road=ev), 60)
    side = _run(gym.make("suspension_env/FullCar-v0", warmup=0.0, road=ev, seat=[0.0, 0.5]), 60)
    for x, y in zip(centre, side, strict=True):
        assert y["body_acceleration"] == pytest.approx(x["body_acceleration"] + 0.5 * x["roll_acceleration"],
                                                       rel=1e-9, abs=1e-12)


def test_a_one_sided_event_on_a_single_track_car_is_refused():
    ev = {"kind": "events", "events": [{**BUMP, "side": "left"}]}
    for env_id in ("suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0"):
        with pytest.raises(ValueError, match=r"road.events\[0\].side"):
            gym.make(env_id, road=ev)
    with pytest.raises(ValueError, match="side"):
        gym.make("suspension_env/FullCar-v0", road={"kind": "events", "events": [{**BUMP, "side": "middle"}]})
