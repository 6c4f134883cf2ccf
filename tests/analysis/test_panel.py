"""The results panel reads the vehicle description: the same entries for every vehicle, plus what it has."""

import math

import numpy as np
import pytest

from suspension_env.analysis import modes
from suspension_env.analysis.panel import results_panel
from suspension_env.models import load_vehicle
from suspension_env.roads import Flat, HalfSineBump, RoadPair

QUARTER_KEYS = {
    "vehicle", "speed_m_s", "settle_s", "modes", "body_frequency_hz", "wheel_hop_frequency_hz", "damping_ratio",
    "response_type", "overshoot_pct", "settling_time_s", "weighted_rms_m_s2", "weighting", "comfort", "mtvv_m_s2",
    "vdv_m_s175", "peak_body_acceleration_m_s2", "max_stroke_mm", "max_compression_mm", "max_extension_mm",
    "min_tire_force_kN", "max_tire_force_kN", "time_airborne_s", "approximations",
}
BUMP = HalfSineBump(height=0.05, length=1.0, start=2.0)


def test_quarter_car_panel_keeps_its_entries(sedan):
    """The committed quarter-car report stores this panel: no entry may appear or vanish."""
    v = results_panel(sedan, BUMP, 10.0, 2.0).values
    assert set(v) == QUARTER_KEYS
    assert [m["name"] for m in v["modes"]] == ["body bounce", "wheel hop"]


def test_half_car_panel_adds_the_point_and_pitch(report_half):
    v = results_panel(report_half, BUMP, 5.0, 2.0, point=0.5).values
    assert set(v) - QUARTER_KEYS == {"body_point_m_ahead_of_cg", "peak_pitch_acceleration_rad_s2", "max_pitch_deg",
                                     "max_pitch_rate_deg_s", "corners", "max_stroke_per_corner_mm",
                                     "peak_dynamic_tire_force_kN"}
    assert v["body_point_m_ahead_of_cg"] == 0.5 and v["corners"] == ["front", "rear"]


def test_full_car_panel():
    p = load_vehicle("sedan_full")
    panel = results_panel(p, RoadPair(HalfSineBump(height=0.08, length=1.0, start=2.0), Flat()), 10.0, 3.0)
    v = panel.values
    assert len(v["modes"]) == 7
    assert {m["name"] for m in v["modes"]} == {"bounce", "pitch", "roll", "front axle hop", "front axle tramp",
                                               "rear axle hop", "rear axle tramp"}
    by_name = {m.name: m for m in modes(p)}
    # the wheel-hop frequency is the lowest axle hop (the wheels in phase), not a tramp mode
    assert v["wheel_hop_frequency_hz"] == min(by_name["front axle hop"].natural_frequency,
                                              by_name["rear axle hop"].natural_frequency)
    r = panel.result
    assert v["max_roll_deg"] == pytest.approx(math.degrees(np.max(np.abs(r.roll))), rel=1e-12)
    assert v["max_roll_rate_deg_s"] == pytest.approx(math.degrees(np.max(np.abs(r.roll_rate))), rel=1e-12)
    assert v["peak_roll_acceleration_rad_s2"] == pytest.approx(np.max(np.abs(r.roll_acceleration)), rel=1e-12)
    assert v["corners"] == ["front_left", "front_right", "rear_left", "rear_right"]
    stroke = v["max_stroke_per_corner_mm"]
    assert stroke == pytest.approx((np.max(np.abs(r.travel), axis=0) * 1e3).tolist(), rel=1e-12)
    assert max(stroke) == pytest.approx(v["max_stroke_mm"], rel=1e-12)
    assert stroke[0] > 3 * stroke[1] and stroke[2] > 3 * stroke[3]  # the bump is under the left wheels
    for key in ("min_tire_force_kN", "max_tire_force_kN", "time_airborne_s", "peak_dynamic_tire_force_kN"):
        assert len(v[key]) == 4
    assert v["time_airborne_s"][0] > 0 and v["time_airborne_s"][1] == 0
    assert "body_point_m_left_of_cg" in v and "body_point_m_ahead_of_cg" in v
    text = "\n".join(panel.lines())
    for needle in ("Peak roll angle", "Peak pitch angle", "front axle tramp", "rear_right", "roll_ride_rate"):
        assert needle in text
