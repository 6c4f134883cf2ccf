"""The full-car tab: typed units, the roll mode against a hand-built 7-DOF model, one-sided roads, the rear view."""

from __future__ import annotations

import math

import numpy as np
import pytest

from suspension_env.app import inputs
from suspension_env.app.compute import analyze
from suspension_env.app.inputs import EVENT_START, InputError, controller_choices, parse_scenario, preset_values
from suspension_env.app.results import panel_rows
from suspension_env.models import FullCarParams, describe
from suspension_env.roads import RoadPair


def full_form(**changes: object) -> dict[str, object]:
    """The full-car tab's form in typed units (kg, kg m^2, N/mm, N s/mm, N s/m, m, km/h, mm, s)."""
    form: dict[str, object] = {
        "model": "full", "preset": "sedan_full", "road_type": "bump", "height": "40", "length": "2.5", "side": "left",
        "speed": "54", "duration": "2", "point": "0.2", "point_y": "0.35", "controllers": [],
        "ms": "1400", "ix": "550", "iy": "2537.5", "muf": "50", "mur": "45", "kf": "20", "kr": "22", "cf": "1.852",
        "cr": "1.9", "ktf": "180", "ktr": "190", "ctf": "0", "ctr": "50", "lf": "1.25", "lr": "1.45", "tf": "1.55",
        "tr": "1.5", "karb_f": "10", "karb_r": "4",
    }
    form.update(changes)
    return form


def test_typed_engineering_units_become_si() -> None:
    s = parse_scenario(full_form())
    p = s.params
    assert isinstance(p, FullCarParams)
    # kg and kg m^2 unchanged; N/mm and N s/mm times 1000; N s/m unchanged; m unchanged
    assert (p.ms, p.ix, p.iy, p.muf, p.mur) == (1400.0, 550.0, 2537.5, 50.0, 45.0)
    assert (p.kf, p.kr, p.ktf, p.ktr) == (20_000.0, 22_000.0, 180_000.0, 190_000.0)
    assert (p.cf, p.cr, p.ctf, p.ctr) == (1852.0, 1900.0, 0.0, 50.0)
    assert (p.lf, p.lr, p.tf, p.tr) == (1.25, 1.45, 1.55, 1.5)
    assert (p.karb_f, p.karb_r) == (10_000.0, 4000.0)  # anti-roll bars typed in N/mm at the wheel
    assert s.point == (0.2, 0.35)
    assert s.speed == pytest.approx(15.0)  # 54 km/h / 3.6
    assert s.events == ({"type": "half_sine_bump", "height": 0.04, "length": 2.5, "start": EVENT_START,
                         "side": "left"},)
    assert parse_scenario(full_form(side="both")).events[0].get("side") is None


def test_preset_fills_the_form_in_typed_units() -> None:
    # configs/vehicles/sedan_full.yaml: 20000 N/m springs, 1852 N s/m dampers, bars 10000 and 4000 N/m
    v = preset_values("full", "sedan_full")
    assert (v["kf"], v["cf"], v["ktf"], v["karb_f"], v["karb_r"], v["ix"]) == (20.0, 1.852, 180.0, 10.0, 4.0, 550.0)


@pytest.mark.parametrize(("key", "value", "needle"), [
    ("karb_f", "-1", "Front anti-roll bar (at the wheel) (N/mm): must be >= 0, got -1"),
    ("ix", "0", "Roll inertia Ix (kg·m²): must be > 0, got 0"),
    ("tr", "x", "Rear track tr (m): 'x' is not a number"),
    ("side", "middle", "Road side of the event: must be one of left, right, both, got 'middle'"),
])
def test_bad_input_names_the_field(key: str, value: str, needle: str) -> None:
    with pytest.raises(InputError) as err:
        parse_scenario(full_form(**{key: value}))
    assert err.value.key == key
    assert needle in str(err.value)


@pytest.mark.parametrize(("x", "y", "key"), [("0.2", "0.9", "point_y"), ("1.3", "0", "point")])
def test_a_seat_outside_the_footprint_gets_the_package_message(x: str, y: str, key: str) -> None:
    with pytest.raises(InputError) as err:
        parse_scenario(full_form(point=x, point_y=y))
    params = parse_scenario(full_form()).params
    with pytest.raises(ValueError) as rule:
        describe(params, (float(x), float(y)))
    assert str(err.value) == f"Seat position (m): {rule.value}"
    assert err.value.key == key
    # the footprint: between the axles, and between the outermost right and left wheels
    assert "x (m ahead of the CG) in [-1.45, 1.25] and y (m left of the CG) in [-0.775, 0.775]" in str(err.value)


def hand_built_roll_frequency(p: FullCarParams) -> float:
    """The roll mode's natural frequency (Hz) of the 7-DOF car, from M, C, K assembled here by hand.

    q = [zs, theta, phi, z_fl, z_fr, z_rl, z_rr]; pitch positive nose-down, roll positive right side down, y to
    the left: the body point over corner (x, y) is zs - x theta + y phi; travel s = body point - wheel. Springs
    and dampers act on s, tires on the wheel, and an axle's anti-roll bar stores karb (s_left - s_right)^2 / 2.
    """
    corners = [(p.lf, p.tf / 2, p.kf, p.cf, p.ktf, p.ctf), (p.lf, -p.tf / 2, p.kf, p.cf, p.ktf, p.ctf),
               (-p.lr, p.tr / 2, p.kr, p.cr, p.ktr, p.ctr), (-p.lr, -p.tr / 2, p.kr, p.cr, p.ktr, p.ctr)]
    m = np.diag([p.ms, p.iy, p.ix, p.muf, p.muf, p.mur, p.mur])
    k = np.zeros((7, 7))
    c = np.zeros((7, 7))
    travel = []
    for i, (x, y, ks, cs, kt, ct) in enumerate(corners):
        a = np.zeros(7)
        a[:3] = (1.0, -x, y)
        a[3 + i] = -1.0
        travel.append(a)
        k += ks * np.outer(a, a)
        c += cs * np.outer(a, a)
        k[3 + i, 3 + i] += kt
        c[3 + i, 3 + i] += ct
    for left, right, karb in ((0, 1, p.karb_f), (2, 3, p.karb_r)):
        d = travel[left] - travel[right]
        k += karb * np.outer(d, d)
    a_mat = np.block([[np.zeros((7, 7)), np.eye(7)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam, vec = np.linalg.eig(a_mat)
    upper = lam.imag > 0
    # the mode whose kinetic energy is most in roll (mass-weighted velocities)
    energy = np.abs(np.sqrt(np.diag(m))[:, None] * vec[7:, upper]) ** 2
    roll = np.argmax(energy[2] / energy.sum(axis=0))
    return float(np.abs(lam[upper][roll]) / (2 * np.pi))


def test_the_roll_mode_is_the_hand_built_eigenvalue() -> None:
    for changes in ({}, {"karb_f": "25", "karb_r": "0", "cf": "3", "ctf": "200"}):
        a = analyze(parse_scenario(full_form(**changes)))
        values = a.panel.values
        names = [m["name"] for m in values["modes"]]
        assert sorted(names) == sorted(["bounce", "pitch", "roll", "front axle hop", "front axle tramp",
                                        "rear axle hop", "rear axle tramp"])
        roll = next(m for m in values["modes"] if m["name"] == "roll")
        assert roll["natural_frequency_hz"] == pytest.approx(hand_built_roll_frequency(a.scenario.params), rel=1e-6)


def test_a_one_sided_bump_rolls_the_car_and_a_both_sided_one_does_not() -> None:
    one = analyze(parse_scenario(full_form(side="left", point_y="0")))
    both = analyze(parse_scenario(full_form(side="both", point_y="0")))
    assert isinstance(one.panel.result.road, RoadPair) and not isinstance(both.panel.result.road, RoadPair)
    assert one.panel.values["max_roll_deg"] > 0.1 and one.panel.values["max_roll_rate_deg_s"] > 1.0
    assert abs(both.panel.values["max_roll_deg"]) <= 1e-12
    assert abs(both.panel.values["max_roll_rate_deg_s"]) <= 1e-12
    # left wheels on the bump, right wheels on the flat: the left corners stroke more
    stroke = dict(zip(one.panel.values["corners"], one.panel.values["max_stroke_per_corner_mm"], strict=True))
    assert stroke["front_left"] > 2 * stroke["front_right"] and stroke["rear_left"] > 2 * stroke["rear_right"]
    rows = {key: text for key, _, text in panel_rows(one.panel.values, one.vehicle)}
    assert rows["max_roll"].startswith(f"{one.panel.values['max_roll_deg']:.3f} deg, rate ")
    assert rows["max_stroke_per_corner_mm"].endswith("mm (front left / front right / rear left / rear right)")


def test_transmissibility_has_heave_and_roll_inputs() -> None:
    a = analyze(parse_scenario(full_form(tr="1.55", point_y="0")))
    tr = a.transmissibility
    assert list(tr["inputs"]) == ["heave", "roll"]
    heave, roll = tr["inputs"]["heave"], tr["inputs"]["roll"]
    assert len(heave["wheels"]) == 4
    # a symmetric car on the same road left and right does not roll; on antiphase tracks its centre line
    # does not move, and at 0.1 Hz the body follows the road: roll * half track / road = 1 (1-DOF estimate
    # 1 / (1 - (0.1 / 1.8)^2) = 1.003)
    assert max(heave["rotations"]["roll"]) < 1e-9
    assert max(roll["body"]) < 1e-9
    assert tr["levers_m"]["roll"] == pytest.approx(0.775)
    assert 1.0 < roll["rotations"]["roll"][0] < 1.01


def test_the_rear_view_rolls_with_the_body_and_puts_each_wheel_on_its_track() -> None:
    pytest.importorskip("plotly", reason="the app extra (dash, plotly) is not installed")
    from suspension_env.app.figures import animation_figure

    a = analyze(parse_scenario(full_form()))
    fig = animation_figure(a)
    res = a.panel.result
    assert {t.xaxis for t in fig.data} == {"x", "x2"}  # side view and rear view
    t_hit = (EVENT_START + 1.25) / a.scenario.speed  # the front wheels in the middle of the bump
    frame = min(fig.frames, key=lambda f: abs(float(f.name) - t_hit))
    k = int(np.argmin(np.abs(res.t - float(frame.name))))
    rear = [t for t in frame.data if t.xaxis == "x2"]
    body = next(t for t in rear if t.name == "body")
    slope = (body.y[0] - body.y[1]) / (body.x[1] - body.x[0])  # left edge minus right edge over the width, m/m
    assert slope == pytest.approx(float(res.roll[k]), rel=1e-9, abs=1e-12)  # roll, right side down positive
    assert res.roll[k] > 1e-3
    text = next(t for t in rear if t.name == "roll").text[0]
    assert text == f"roll {math.degrees(float(res.roll[k])):+.2f}°"
    # the ground across the axle: the left track's bump under the left wheel (drawn at x = -y < 0), flat on the right
    ground = next(t for t in rear if t.name == "road")
    x_front = a.scenario.speed * res.t[k]
    bump = 0.04 * math.sin(math.pi * (x_front - EVENT_START) / 2.5)
    assert ground.y[1] == pytest.approx(bump) and ground.y[2] == 0.0
    assert ground.x[1] < 0 < ground.x[2]
    # the quarter car has no rear view
    from .test_inputs import quarter_form

    quarter = animation_figure(analyze(parse_scenario(quarter_form())))
    assert {t.xaxis for t in quarter.data} == {"x"}


def test_iso_road_gives_two_coherent_tracks_and_one_run_with_the_env() -> None:
    a = analyze(parse_scenario(full_form(road_type="iso8608", road_class="C", seed="2", speed="72", duration="3",
                                         controllers=["lqr"])))
    road = a.panel.result.road
    assert isinstance(road, RoadPair)
    x = np.linspace(a.x_start + 15.0, a.x_start + 60.0, 500)
    left, right = road.left.height(x), road.right.height(x)
    assert not np.allclose(left, right) and np.corrcoef(left, right)[0, 1] > 0.5  # long waves shared
    passive = a.comparison["rows"][0]
    assert passive["policy"] == "passive"
    assert passive["weighted_rms_mean"] == pytest.approx(a.panel.values["weighted_rms_m_s2"], rel=1e-6)
    assert len(a.comparison["series"]["lqr"]["actuator_force"]) == 4


def test_pretrained_is_offered_only_when_a_policy_for_the_env_is_shipped(monkeypatch: pytest.MonkeyPatch) -> None:
    shipped = inputs.pretrained_metadata()
    full = [n for n, meta in shipped.items() if meta.get("env_id") == "suspension_env/FullCar-v0"]
    assert ("pretrained" in controller_choices("full")) == bool(full)
    assert "pretrained" in controller_choices("quarter")  # quarter_active
    monkeypatch.setattr(inputs, "pretrained_metadata",
                        lambda: {**shipped, "full_test": {"env_id": "suspension_env/FullCar-v0", "algorithm": "PPO"}})
    assert "pretrained" in controller_choices("full")
    assert "full_test" in inputs.pretrained_models("full")
    assert "full_test" not in inputs.pretrained_models("half")


def test_pretrained_policies_of_another_interface_are_not_offered(monkeypatch: pytest.MonkeyPatch) -> None:
    quarter = "suspension_env/QuarterCar-v0"
    monkeypatch.setattr(inputs, "pretrained_metadata", lambda: {
        "plain": {"env_id": quarter, "env": {}},
        "rough_roads": {"env_id": quarter, "env": {"road": {"classes": ["E"]}}},
        "with_preview": {"env_id": quarter, "env": {"observation": {"preview": [0.2, 0.4]}}},
        "semi_active": {"env_id": quarter, "env": {"actuator": {"mode": "semi_active"}}},
        "full_state": {"env_id": quarter, "env": {"observation": {"mode": "state"}}},
        "plain_seed1": {"env_id": quarter, "env": {}},  # a further training seed of "plain": offered once
    })
    # the page drives an active actuator and observes the env's default sensors, without preview
    assert inputs.pretrained_models("quarter") == ("plain", "rough_roads")
    assert inputs.pretrained_models("full") == ()
    assert "pretrained" not in controller_choices("full")
