"""The truck tab (issue 27): configs/vehicles/truck_3axle.yaml's body and axles as the form, in typed units; the modes
against an independent eigen-analysis, the static loads against the weight, the road side, the seat, the env's
controllers and the drawing; the HTTP route with a dotted key; and a 4-axle vehicle of the test's own as a tab by
one line of TABS."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import scipy.linalg
import yaml

from suspension_env.app import inputs
from suspension_env.app.compute import analyze
from suspension_env.app.inputs import (
    BASELINE_CONTROLLERS,
    SEAT_X,
    SEAT_Y,
    InputError,
    Tab,
    choice_keys,
    component_id,
    controller_choices,
    env_for,
    parse_scenario,
    preset_values,
    seat_fields,
    tab_fields,
    tab_vehicle,
)
from suspension_env.models import load_vehicle
from suspension_env.models.presets import PRESET_DIR

from ..test_truck import CARRIER, _hand_matrices

G = 9.80665  # m/s^2, standard gravity (the preset sets no other)
#: typed unit -> factor to SI, by hand
TO_SI = {"kg": 1.0, "kg·m²": 1.0, "m": 1.0, "N/mm": 1e3, "N·s/mm": 1e3, "N·s/m": 1.0}
CORNERS = "(front left / front right / drive 1 left / drive 1 right / drive 2 left / drive 2 right)"


def truck_yaml() -> dict[str, Any]:
    return yaml.safe_load((PRESET_DIR / "truck_3axle.yaml").read_text(encoding="utf-8"))


def truck_form(**changes: object) -> dict[str, object]:
    """The truck tab's form as the page opens it (the preset's values typed in the form's units; a 50 mm bump under
    the left wheels at 50 km/h), then ``changes`` (input key -> typed text)."""
    form: dict[str, object] = {
        "model": "truck", "preset": "truck_3axle", "road_type": "half_sine_bump", "height": "50", "length": "2.5",
        "side": "left", "speed": "50", "duration": "1.5", "point": "3.0", "point_y": "0.5", "controllers": [],
        **{k: str(v) for k, v in preset_values("truck", "truck_3axle").items()},
    }
    form.update(changes)
    return form


def refusal(form: dict[str, object]) -> InputError:
    """The :class:`InputError` that ``parse_scenario`` raises for ``form`` (the test fails if it accepts it)."""
    with pytest.raises(InputError) as err:
        parse_scenario(form)
    return err.value


def test_the_form_is_the_yaml_in_typed_units() -> None:
    data = truck_yaml()
    typed = preset_values("truck", "truck_3axle")
    assert typed["axles.front.k"] == 300.0 and typed["axles.drive_1.c"] == 14.0  # N/mm, N s/mm
    for f in tab_fields("truck"):
        part, *rest = f.key.split(".")
        source = data["body"] if part == "body" else next(a for a in data["axles"] if a["name"] == rest[0])
        assert typed[f.key] * TO_SI[f.unit] == pytest.approx(source.get(rest[-1], 0.0), rel=1e-12), f.key
    # typed back, the form is the preset
    assert parse_scenario(truck_form()).params == load_vehicle("truck_3axle")
    s = parse_scenario(truck_form(**{"axles.front.k": "250", "body.mass": "21000"}))
    assert (s.params.axles[0].k, s.params.body.mass) == (250_000.0, 21_000.0)
    assert s.point == (3.0, 0.5) and s.speed == pytest.approx(50 / 3.6)
    assert s.events == ({"type": "half_sine_bump", "height": 0.05, "length": 2.5, "start": inputs.EVENT_START,
                         "side": "left"},)


def _undamped_frequencies(data: dict[str, Any]) -> np.ndarray:
    """Natural frequencies (Hz) of M, K assembled by hand (tests/test_truck.py), by scipy.linalg.eigh."""
    m, _, k = _hand_matrices(data)
    return np.sort(np.sqrt(scipy.linalg.eigh(k, m, eigvals_only=True))) / (2 * np.pi)


def test_a_typed_front_spring_moves_the_modes_as_an_independent_eigen_analysis_says() -> None:
    undamped = {f"axles.{a}.c": "0" for a in ("front", "drive_1", "drive_2")}  # |eigenvalue| = undamped omega
    shown = {}
    for k in (300.0, 250.0):
        a = analyze(parse_scenario(truck_form(**undamped, **{"axles.front.k": f"{k:g}"}, duration="0.5")))
        data = truck_yaml()
        for axle in data["axles"]:
            axle["c"] = 0.0
        data["axles"][0]["k"] = k * 1e3  # N/mm typed, N/m in the matrices
        modes = {m["name"]: m["natural_frequency_hz"] for m in a.panel.values["modes"]}
        np.testing.assert_allclose(sorted(modes.values()), _undamped_frequencies(data), rtol=1e-9)
        shown[k] = modes
    # the softer front spring lowers the front axle's hop and the body's pitch
    assert shown[250.0]["front axle hop"] < shown[300.0]["front axle hop"] - 0.05
    assert shown[250.0]["pitch"] < shown[300.0]["pitch"] - 0.01


def test_the_tires_carry_the_whole_weight_at_rest() -> None:
    a = analyze(parse_scenario(truck_form(duration="0.5")))
    at_rest = a.panel.result.tire_force[0]  # N, before the bump (2 m ahead)
    assert at_rest.sum() == pytest.approx((20_000 + 2 * 350 + 4 * 550) * G, rel=1e-12)
    assert at_rest[0] == pytest.approx(at_rest[1], rel=1e-12)  # left and right wheels alike


@pytest.mark.parametrize(("key", "value", "needle"), [
    ("axles.front.k", "-300", "front: Spring rate per wheel (N/mm): must be > 0, got -300"),
    ("axles.drive_2.c", "", "drive_2: Damping per wheel (N·s/mm): enter a number"),
    ("axles.drive_1.track", "20", "drive_1: Track width (0: one wheel) (m): must be <= 10, got 20"),
    ("body.ix", "0", "body: Roll inertia Ix (kg·m²): must be > 0, got 0"),
    ("body.mass", "2,5", "body: Sprung mass (kg): '2,5' is not a number (use a decimal point)"),
])
def test_bad_input_names_the_field(key: str, value: str, needle: str) -> None:
    err = refusal(truck_form(**{key: value}))
    assert (err.key, str(err)) == (key, needle)


def test_a_vehicle_the_parts_refuse_gets_their_message() -> None:
    # a single front wheel (track 0) cannot hold the front anti-roll bar: the package's own check, as for the cars
    err = refusal(truck_form(**{"axles.front.track": "0"}))
    assert err.key == "vehicle" and "axles[front].karb needs two wheels (track > 0)" in str(err)


def test_a_bump_under_the_left_track_rolls_the_truck_and_one_under_both_does_not() -> None:
    assert "side" in choice_keys("truck")
    one = analyze(parse_scenario(truck_form(side="left")))
    both = analyze(parse_scenario(truck_form(side="both")))
    assert one.panel.values["max_roll_deg"] > 0.1
    assert abs(both.panel.values["max_roll_deg"]) <= 1e-12
    stroke = dict(zip(one.panel.values["corners"], one.panel.values["max_stroke_per_corner_mm"], strict=True))
    for axle in ("front", "drive_1", "drive_2"):
        assert stroke[f"{axle}_left"] > stroke[f"{axle}_right"]


def test_the_seat_is_chosen_in_length_and_width_inside_the_footprint() -> None:
    assert seat_fields(tab_vehicle("truck")) == (SEAT_X, SEAT_Y)
    err = refusal(truck_form(point_y="1.5"))
    assert err.key == "point_y"
    # the footprint: from the rear tandem axle to the front axle, between the front wheels
    assert "x (m ahead of the CG) in [-2.55, 3.3] and y (m left of the CG) in [-1.025, 1.025]" in str(err)


def test_the_env_s_controllers_drive_the_truck_against_passive() -> None:
    assert env_for("truck")[0] == "suspension_env/Vehicle-v0"
    assert controller_choices("truck") == BASELINE_CONTROLLERS  # no pretrained policy drives it
    with pytest.raises(InputError, match="controllers must be among"):
        parse_scenario(truck_form(controllers=["pretrained"]))
    a = analyze(parse_scenario(truck_form(controllers=["skyhook", "lqr"])))
    rows = {r["policy"]: r for r in a.comparison["rows"]}
    assert list(rows) == ["passive", "skyhook", "lqr"]
    assert all(np.isfinite(r["weighted_rms_mean"]) and np.isfinite(r["return_mean"]) for r in rows.values())
    assert rows["lqr"]["return_mean"] > rows["passive"]["return_mean"]  # the LQR minimises the reward's cost
    assert len(a.comparison["series"]["lqr"]["actuator_force"]) == 6  # one actuator per wheel station
    assert rows["passive"]["weighted_rms_mean"] == pytest.approx(a.panel.values["weighted_rms_m_s2"], rel=1e-6)


def _traces(figure: dict[str, Any], axis: str, name: str) -> list[dict[str, Any]]:
    return [t for t in figure["data"] if t.get("xaxis") == axis and t.get("name") == name]


def test_the_tab_answers_with_its_panel_and_draws_the_truck() -> None:
    pytest.importorskip("dash", reason="the app extra (dash, plotly) is not installed")
    from suspension_env.app.answer import decode
    from suspension_env.app.service import AnalysisService

    form = truck_form(duration="1")
    values = {k: v for k, v in form.items() if k not in ("model", "preset")}
    got = decode("truck", AnalysisService(workers=1).answer("truck", "truck_3axle", values))
    assert got[("truck-error", "children")] == ""
    assert got[("truck-value-max_stroke_per_corner_mm", "children")].endswith(f"mm {CORNERS}")
    assert got[("truck-value-max_roll", "children")].endswith("rad/s²")
    assert len(got[("truck-modes", "children")]) == 1 + 9  # heave, pitch, roll and six wheel stations
    animation = got[("truck-animation", "figure")]
    # the side view (from the left) shows one wheel per axle position; the rear view the leading axle's two
    assert len(_traces(animation, "x", "tire")) == 3
    assert len(_traces(animation, "x2", "tire")) == 2


def test_the_route_reads_a_dotted_field_from_its_component_id() -> None:
    pytest.importorskip("dash", reason="the app extra (dash, plotly) is not installed")
    from suspension_env.app.server import create_app
    from tests.reliability.test_app_inputs import callback_body

    client = create_app().server.test_client()
    body = callback_body(client.get("/_dash-layout").get_json(), client.get("/_dash-dependencies").get_json(), "truck")
    for item in body["inputs"]:
        if item["id"] == component_id("truck", "axles.front.k"):
            item["value"] = "-300"
    r = client.post("/_dash-update-component", json=body)
    assert r.status_code == 200
    response = r.get_json()["response"]
    assert response == {"truck-error": {"children": "front: Spring rate per wheel (N/mm): must be > 0, got -300"}}


@pytest.fixture
def carrier_tab(carrier_file: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    """A tab of the test's own: the 4-axle crane carrier (tests/test_truck.py), added as one line of TABS."""
    cached = (inputs.tab_params, inputs.tab_presets, inputs.tab_fields)
    monkeypatch.setitem(inputs.TABS, "carrier", Tab(
        "carrier", "Crane carrier (4 axles)", str(carrier_file),
        {"road_type": "half_sine_bump", "height": 50.0, "length": 2.5, "speed": 40.0, "duration": 1.0}, seat=(1.0, 0.0)))
    yield "carrier"
    for f in cached:
        f.cache_clear()


def test_a_four_axle_vehicle_is_a_tab_by_one_line(carrier_tab: str) -> None:
    pytest.importorskip("dash", reason="the app extra (dash, plotly) is not installed")
    from suspension_env.app.layout import model_tab
    from suspension_env.app.server import update

    data = yaml.safe_load(CARRIER)
    keys = [f.key for f in tab_fields(carrier_tab)]
    assert len(keys) == 2 + 4 * 8 and keys[:2] == ["body.mass", "body.iy"]  # no roll dof: no roll inertia
    typed = preset_values(carrier_tab, inputs.TABS[carrier_tab].preset)
    assert typed["axles.a3.k"] * 1e3 == data["axles"][2]["k"]  # N/mm -> N/m
    # one track, one row of wheels: no road side, no seat across
    assert "side" not in choice_keys(carrier_tab)
    assert seat_fields(tab_vehicle(carrier_tab)) == (SEAT_X,)
    assert controller_choices(carrier_tab) == BASELINE_CONTROLLERS
    assert f"'{component_id(carrier_tab, 'axles.a4.kt')}'" in str(model_tab(carrier_tab))
    values = {"road_type": "half_sine_bump", "road_class": "C", "height": "50", "length": "2.5", "seed": "0",
              "speed": "40", "duration": "1", "point": "1.0", "max_force": "2500", "controllers": ["lqr"],
              **{k: str(v) for k, v in typed.items()}, "axles.a3.k": "300"}
    s = parse_scenario({**values, "model": carrier_tab, "preset": inputs.TABS[carrier_tab].preset})
    assert s.params.axles[2].k == 300_000.0 and s.params.axles[3].k == data["axles"][3]["k"]
    out = update(carrier_tab, inputs.TABS[carrier_tab].preset, values)
    assert out[0] == ""
    assert any(isinstance(o, str) and o.endswith("(a1 / a2 / a3 / a4)") for o in out[1:])
    err = refusal({**values, "axles.a2.kt": "-1", "model": carrier_tab, "preset": inputs.TABS[carrier_tab].preset})
    assert (err.key, str(err)) == ("axles.a2.kt", "a2: Tire stiffness per wheel (N/mm): must be > 0, got -1")


def test_a_policy_trained_on_another_vehicle_of_the_same_env_is_not_offered():
    # Vehicle-v0 drives any preset: a policy of it trained on the truck may drive the truck tab, one trained on
    # another vehicle, or on the truck with a field changed, may not (the env id alone does not say the car)
    import json

    assert inputs._drives("truck", json.dumps({}))  # the env's default vehicle is the tab's preset, truck_3axle
    assert inputs._drives("truck", json.dumps({"vehicle": "truck_3axle"}))
    assert not inputs._drives("truck", json.dumps({"vehicle": "sedan_full"}))
    assert not inputs._drives("truck", json.dumps({"vehicle_overrides": {"body.mass": 21000.0}}))
    assert not inputs._drives("quarter", json.dumps({"vehicle": "matlab_quarter"}))
