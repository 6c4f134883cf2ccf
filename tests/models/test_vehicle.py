"""The vehicle description: what every consumer reads (hand values from the parameters and the
sign conventions of suspension_env.models.params; ISO 2631-1:1997 Table 1 for the comfort factors)."""

from __future__ import annotations

import numpy as np
import pytest

from suspension_env.models import VEHICLE_BUILDERS, describe, load_vehicle, preset_names


def test_every_preset_builds_a_description_whose_loads_carry_the_weight():
    for name in preset_names():
        p = load_vehicle(name)
        v = describe(p)
        assert type(p) in VEHICLE_BUILDERS
        unsprung = sum(c.mass for c in v.corners)
        sprung = p.body.mass if hasattr(p, "body") else p.ms  # an axle vehicle's body, or a flat class's ms
        assert v.static_loads.sum() == pytest.approx((sprung + unsprung) * p.g, rel=1e-12)
        assert v.dofs[0] == "heave" and len(v.corners) == len(v.tracks) == len(v.suffixes)


def test_full_car_corners_positions_and_tracks():
    p = load_vehicle("sedan_full")
    v = describe(p)
    assert v.kind == "full_car"
    assert v.dofs == ("heave", "pitch", "roll")
    got = {c.name: (c.x, c.y, c.track, c.axle) for c in v.corners}
    assert got == {
        "front_left": (p.lf, p.tf / 2, "left", "front"), "front_right": (p.lf, -p.tf / 2, "right", "front"),
        "rear_left": (-p.lr, p.tr / 2, "left", "rear"), "rear_right": (-p.lr, -p.tr / 2, "right", "rear"),
    }
    np.testing.assert_allclose(v.wheel_offsets, [0.0, 0.0, -(p.lf + p.lr), -(p.lf + p.lr)])
    # static loads: the sprung mass split by the CG position, half per side, plus the wheel
    wb = p.lf + p.lr
    front = (p.ms * p.lr / wb / 2 + p.muf) * p.g
    rear = (p.ms * p.lf / wb / 2 + p.mur) * p.g
    np.testing.assert_allclose(v.static_loads, [front, front, rear, rear], rtol=1e-12)


def test_body_point_sign_conventions():
    """z(x, y) = zs - x*theta + y*phi: pitch positive nose-down, roll positive right side down."""
    v = describe(load_vehicle("sedan_full"))
    q = np.array([0.0, 0.01, 0.0])  # 0.01 rad nose-down
    assert v.point_row(1.0, 0.0) @ q == pytest.approx(-0.01)  # the front goes down
    q = np.array([0.0, 0.0, 0.01])  # 0.01 rad right side down
    assert v.point_row(0.0, -0.7) @ q == pytest.approx(-0.007)  # the right side goes down
    assert v.point_row(0.0, 0.7) @ q == pytest.approx(0.007)


def test_comfort_channels_follow_iso_2631_table_1():
    channels = {c.term: c for c in describe(load_vehicle("sedan_full")).comfort}
    assert (channels["comfort"].weighting, channels["comfort"].axis, channels["comfort"].factor) == ("Wk", "z", 1.0)
    assert (channels["pitch"].weighting, channels["pitch"].axis, channels["pitch"].factor) == ("We", "ry", 0.40)
    assert (channels["roll"].weighting, channels["roll"].axis, channels["roll"].factor) == ("We", "rx", 0.63)
    assert [c.term for c in describe(load_vehicle("sedan_quarter")).comfort] == ["comfort"]
    assert [c.term for c in describe(load_vehicle("service_vehicle_half")).comfort] == ["comfort", "pitch"]


@pytest.mark.parametrize(("preset", "seat", "ok"), [
    ("sedan_quarter", 0.0, True), ("sedan_quarter", 0.1, False),
    ("service_vehicle_half", 1.25, True), ("service_vehicle_half", -1.3, False), ("service_vehicle_half", (0.0, 0.1), False),
    ("sedan_full", (1.25, 0.775), True), ("sedan_full", (1.3, 0.0), False), ("sedan_full", (0.0, -0.8), False),
])
def test_one_seat_rule_for_every_vehicle(preset, seat, ok):
    p = load_vehicle(preset)
    if ok:
        assert describe(p, seat).seat.x == pytest.approx(seat[0] if isinstance(seat, tuple) else seat)
    else:
        with pytest.raises(ValueError, match="seat must lie within"):
            describe(p, seat)


def test_seat_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError, match="seat"):
        describe(load_vehicle("sedan_full"), "front")
