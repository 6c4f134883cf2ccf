import math

import pytest

from suspension_env.models import (
    BumpStops,
    DamperCurve,
    HalfCarParams,
    QuarterCarParams,
    load_vehicle,
    preset_names,
)

QC = dict(ms=350.0, mu=50.0, ks=20_000.0, kt=180_000.0, cs=1500.0)


@pytest.mark.parametrize("field, value", [("ms", -1.0), ("mu", 0.0), ("ks", float("nan")), ("kt", float("inf"))])
def test_invalid_positive_fields_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        QuarterCarParams(**{**QC, field: value})


def test_negative_damping_rejected_zero_allowed():
    with pytest.raises(ValueError, match="cs"):
        QuarterCarParams(**{**QC, "cs": -1.0})
    with pytest.raises(ValueError, match="ct"):
        QuarterCarParams(**{**QC, "ct": -0.1})
    assert QuarterCarParams(**{**QC, "cs": 0.0}).cs == 0.0


def test_bool_and_string_rejected():
    # a wrong type is a TypeError (validation.check_real, the package's rule), a bad value a ValueError
    with pytest.raises(TypeError, match="ms must be a finite number > 0, got bool True"):
        QuarterCarParams(**{**QC, "ms": True})
    with pytest.raises(TypeError, match="ks must be a finite number > 0, got str '20000'"):
        QuarterCarParams(**{**QC, "ks": "20000"})


def test_damping_ratio_constructor_hand_value():
    p = QuarterCarParams.from_damping_ratio(ms=350.0, mu=50.0, ks=20_000.0, kt=180_000.0, zeta=0.35)
    assert p.cs == pytest.approx(2 * 0.35 * math.sqrt(20_000 * 350), rel=1e-12)
    assert p.cs == pytest.approx(1852.03, abs=0.01)  # hand calculation: 0.7 * 2645.75


def test_radius_of_gyration_and_static_loads():
    h = HalfCarParams.from_radius_of_gyration(
        ms=500.0, radius_of_gyration=1.2, muf=30.0, mur=40.0, kf=1e4, kr=1e4, cf=500.0, cr=500.0,
        ktf=2e5, ktr=2e5, lf=1.0, lr=1.5, g=10.0,
    )
    assert h.iy == pytest.approx(500.0 * 1.44)
    front, rear = h.static_tire_loads
    assert front == pytest.approx((500 * 1.5 / 2.5 + 30) * 10)  # 3300 N
    assert rear == pytest.approx((500 * 1.0 / 2.5 + 40) * 10)  # 2400 N
    assert front + rear == pytest.approx((500 + 30 + 40) * 10)


def test_half_car_validation_names_field():
    with pytest.raises(ValueError, match="lf"):
        HalfCarParams(ms=500, iy=700, muf=30, mur=30, kf=1e4, kr=1e4, cf=1, cr=1, ktf=2e5, ktr=2e5, lf=-1.0)


def test_damper_curve_validation_and_values():
    d = DamperCurve(bump=((0.1, 100.0), (1.0, 400.0)), rebound=((0.1, 300.0), (1.0, 1200.0)))
    assert d.force([0.05])[0] == pytest.approx(150.0)  # half way along the first rebound segment
    assert d.force([-0.05])[0] == pytest.approx(-50.0)  # compression: negative force (resists)
    assert d.force([2.0])[0] == pytest.approx(1200.0 + 1000.0)  # extrapolated with the last slope 1000
    with pytest.raises(ValueError, match="damper.bump"):
        DamperCurve(bump=((0.1, 100.0), (0.05, 200.0)), rebound=((0.1, 1.0),))
    with pytest.raises(ValueError, match="damper.rebound"):
        DamperCurve(bump=((0.1, 100.0),), rebound=((0.1, -1.0),))


def test_bump_stops_force_hand_values():
    s = BumpStops(compression=0.05, extension=0.08, stiffness=1e5)
    assert list(s.force([0.0, 0.1, -0.07])) == pytest.approx([0.0, -2000.0, 2000.0])
    with pytest.raises(ValueError, match="bump_stops.stiffness"):
        BumpStops(compression=0.05, extension=0.08, stiffness=0.0)


def test_presets_load_with_document_values():
    assert {"sedan_quarter", "matlab_quarter", "service_vehicle_half"} <= set(preset_names())
    s = load_vehicle("sedan_quarter")
    assert (s.ms, s.mu, s.ks, s.kt) == (350.0, 50.0, 20_000.0, 180_000.0)
    assert s.cs == pytest.approx(1852.03, abs=0.01)
    m = load_vehicle("matlab_quarter")
    assert (m.ms, m.mu, m.ks, m.kt, m.cs) == (300.0, 60.0, 16_000.0, 190_000.0, 1000.0)
    h = load_vehicle("service_vehicle_half")
    assert h.iy == pytest.approx(515.45 * 1.55**2) and h.wheelbase == pytest.approx(2.5)


def test_preset_errors_list_valid_choices(tmp_path):
    with pytest.raises(ValueError, match="sedan_quarter"):
        load_vehicle("no_such_car")
    with pytest.raises(ValueError, match="valid fields"):
        load_vehicle("sedan_quarter", {"kss": 1.0})
    bad = tmp_path / "car.yaml"
    bad.write_text("type: quarter_car\nms: 300\nmu: 40\nks: 2e4\nkt: 2e5\ncs: 1000\nspring: 3\n")
    with pytest.raises(ValueError, match="spring"):
        load_vehicle(bad)
    with pytest.raises(ValueError, match="does not exist"):
        load_vehicle(tmp_path / "missing.yaml")
    assert load_vehicle("sedan_quarter", {"cs": 1000.0}).cs == 1000.0
