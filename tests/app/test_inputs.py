"""The page's inputs: typed units to SI, presets, and messages that name the field (no clipping)."""

from __future__ import annotations

import pytest

from suspension_env.app.inputs import (
    EVENT_START,
    InputError,
    parse_scenario,
    preset_values,
)


def quarter_form(**changes: object) -> dict[str, object]:
    form: dict[str, object] = {
        "model": "quarter", "preset": "sedan_quarter", "road_type": "bump", "height": "50", "length": "2.5",
        "speed": "36", "duration": "3", "ms": "350", "mu": "50", "ks": "20", "kt": "180", "cs": "1.5", "ct": "0",
        "controllers": [],
    }
    form.update(changes)
    return form


def test_typed_engineering_units_become_si() -> None:
    s = parse_scenario(quarter_form())
    p = s.params
    # typed kg, N/mm, N*s/mm, km/h, mm (hand conversions)
    assert (p.ms, p.mu, p.ks, p.kt, p.cs) == (350.0, 50.0, 20_000.0, 180_000.0, 1500.0)
    assert s.speed == pytest.approx(10.0)
    assert s.events == ({"type": "half_sine_bump", "height": 0.05, "length": 2.5, "start": EVENT_START},)


def test_presets_fill_the_form_in_typed_units() -> None:
    # configs/vehicles/sedan_quarter.yaml: ms 350 kg, ks 20000 N/m, zeta 0.35 -> cs = 2*0.35*sqrt(20000*350)
    v = preset_values("quarter", "sedan_quarter")
    assert v["ms"] == 350.0 and v["ks"] == 20.0 and v["kt"] == 180.0
    assert v["cs"] == pytest.approx(2 * 0.35 * (20_000 * 350) ** 0.5 / 1e3, rel=1e-5)
    h = preset_values("half", "service_vehicle_half")
    assert h["iy"] == pytest.approx(515.45 * 1.55**2, rel=1e-5) and h["kf"] == 12.394


@pytest.mark.parametrize(
    ("key", "value", "needle"),
    [
        ("ms", "-350", "Sprung mass ms (kg): must be > 0, got -350"),
        ("ms", "", "Sprung mass ms (kg): enter a number"),
        ("ks", "abc", "Spring stiffness ks (N/mm): 'abc' is not a number"),
        ("cs", "-1", "Damping coefficient c (N·s/mm): must be >= 0"),
        ("kt", "nan", "Tire stiffness kt (N/mm): must be a finite number"),
        ("speed", "0", "Vehicle speed V (km/h): must be > 0"),
        ("speed", "400", "Vehicle speed V (km/h): must be <= 300"),
        ("height", None, "Height, depth or amplitude (mm): enter a number"),
    ],
)
def test_bad_input_names_the_field_and_what_is_allowed(key: str, value: object, needle: str) -> None:
    with pytest.raises(InputError) as err:
        parse_scenario(quarter_form(**{key: value}))
    assert err.value.key == key
    assert needle in str(err.value)


def test_iso_road_needs_a_class_and_a_whole_seed() -> None:
    s = parse_scenario(quarter_form(road_type="iso8608", road_class="d", seed="7"))
    assert (s.road_class, s.seed, s.events) == ("D", 7, ())
    with pytest.raises(InputError, match="ISO 8608 class: must be one of A, B, C, D, E, F, G, H"):
        parse_scenario(quarter_form(road_type="iso8608", road_class="Z", seed="0"))
    with pytest.raises(InputError, match="Road seed: must be a whole number"):
        parse_scenario(quarter_form(road_type="iso8608", road_class="C", seed="1.5"))


def test_unknown_choices_are_refused() -> None:
    with pytest.raises(InputError, match="road type must be one of"):
        parse_scenario(quarter_form(road_type="cobbles"))
    with pytest.raises(InputError, match="preset must be one of"):
        parse_scenario(quarter_form(preset="service_vehicle_half"))
    with pytest.raises(InputError, match="controllers must be among"):
        parse_scenario(quarter_form(controllers=["pid"]))


def test_half_car_seat_must_lie_between_the_axles() -> None:
    form = {"model": "half", "preset": "service_vehicle_half", "road_type": "step", "height": "20", "speed": "20",
            "duration": "2", "point": "1.3", "ms": "515.45", "iy": "1238.37", "muf": "23.61", "mur": "28",
            "kf": "12.394", "kr": "14.662", "cf": "0.6927", "cr": "0.8176", "ktf": "181.8", "ktr": "181.8",
            "ctf": "0", "ctr": "0", "lf": "1.25", "lr": "1.25"}
    # the package's one seat rule (models.describe): within the wheels' footprint
    with pytest.raises(InputError, match=r"Seat position \(m\): seat must lie within the half car's corners: "
                                         r"x \(m ahead of the CG\) in \[-1.25, 1.25\] .* got \(1.3, 0\)") as err:
        parse_scenario(form)
    assert err.value.key == "point"
    assert parse_scenario({**form, "point": "-1.25"}).point == (-1.25, 0.0)


def test_old_road_names_still_work() -> None:
    # the road registry's aliases: the page's earlier "bump" is the half-sine bump
    assert parse_scenario(quarter_form(road_type="bump")).road_type == "half_sine_bump"
    assert parse_scenario(quarter_form(road_type="half_sine_bump")).events[0]["type"] == "half_sine_bump"
    assert parse_scenario(quarter_form(road_type="cosine-bump")).events[0]["type"] == "cosine_bump"
    pothole = parse_scenario(quarter_form(road_type="pothole", height="30")).events[0]
    assert pothole == {"type": "pothole", "depth": 0.03, "length": 2.5, "start": EVENT_START}
    sine = parse_scenario(quarter_form(road_type="sine", height="10", length="5")).events[0]
    assert sine == {"type": "sine", "amplitude": 0.01, "wavelength": 5.0, "start": EVENT_START}
    assert parse_scenario(quarter_form(road_type="step", length="abc")).events[0] == {
        "type": "step", "height": 0.05, "start": EVENT_START}  # a step has no length: the field is not read


def test_a_single_track_vehicle_has_no_road_side() -> None:
    with pytest.raises(InputError, match=r"Road side of the event: this vehicle's wheels run on one track; "
                                         r"only 'both' applies, got 'left'") as err:
        parse_scenario(quarter_form(side="left"))
    assert err.value.key == "side"


def test_motions_and_roads_too_fast_for_the_1_ms_step_are_refused() -> None:
    # a 1 g body on 20 N/mm: sqrt(20000 / 0.001) / (2 pi) = 711.8 Hz
    with pytest.raises(InputError, match=r"vehicle: its fastest mode is at 711.8 Hz, above the 100 Hz"):
        parse_scenario(quarter_form(ms="0.001"))
    # a sine of 0.05 m wavelength at 36 km/h: 10 / 0.05 = 200 Hz; the shortest allowed is 10 / 100 = 0.1 m
    with pytest.raises(InputError, match=r"excites 200 Hz, above the 100 Hz .* give at least 0.1 m"):
        parse_scenario(quarter_form(road_type="sine", length="0.05"))
    # a 5 cm bump at 36 km/h lasts 5 ms; ten samples need 0.1 m
    with pytest.raises(InputError, match=r"event lasts 5 ms, less than the 10 ms .* give at least 0.1 m"):
        parse_scenario(quarter_form(length="0.05"))
    assert parse_scenario(quarter_form(road_type="sine", length="0.1")).events[0]["wavelength"] == 0.1


def test_huge_values_and_commas_get_their_message() -> None:
    with pytest.raises(InputError, match=r"Damping coefficient c \(N·s/mm\): must be <= 1000, got 1e\+300"):
        parse_scenario(quarter_form(cs="1e300"))
    with pytest.raises(InputError, match=r"'1,5' is not a number \(use a decimal point\)"):
        parse_scenario(quarter_form(cs="1,5"))
    with pytest.raises(InputError, match=r"Duration \(s\): must be >= 0.1, got 0.005"):
        parse_scenario(quarter_form(duration="0.005"))


def test_controllers_come_in_a_fixed_order() -> None:
    assert parse_scenario(quarter_form(controllers=["lqr", "pretrained", "skyhook"])).controllers == (
        "skyhook", "lqr", "pretrained")
