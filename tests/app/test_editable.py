"""The vehicle fields the page edits, from the parameters' own field metadata and their parts: the flat classes'
own fields, a body and its axles by dotted key (any number of axles), and the dotted keys' component ids."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from suspension_env.app.editable import editable_quantities, parameter_value
from suspension_env.app.inputs import component_id, input_key, params_fields, vehicle_fields
from suspension_env.models import load_vehicle
from suspension_env.models.presets import PRESET_DIR

#: the scalar fields of an axle, as configs/vehicles/truck_3axle.yaml and docs/vehicles.md list them
AXLE_FIELDS = ["x", "mass", "k", "c", "kt", "ct", "track", "karb"]


def test_the_truck_edits_its_body_and_every_axle_by_dotted_key() -> None:
    data = yaml.safe_load((PRESET_DIR / "truck_3axle.yaml").read_text(encoding="utf-8"))
    p = load_vehicle("truck_3axle")
    found = editable_quantities(p)
    # heave, pitch and roll: the mass and both inertias; then every axle's scalar fields, in the file's order
    axles = [a["name"] for a in data["axles"]]
    assert axles == ["front", "drive_1", "drive_2"]
    assert list(found) == ["body.mass", "body.iy", "body.ix",
                           *(f"axles.{a}.{f}" for a in axles for f in AXLE_FIELDS)]
    # each key reads the file's value (SI); fields the file leaves out are the Axle defaults (0)
    for key in found:
        part, *rest = key.split(".")
        source = data["body"] if part == "body" else next(a for a in data["axles"] if a["name"] == rest[0])
        assert parameter_value(p, key) == source.get(rest[-1], 0.0), key
    # labels name the part; units and bounds are the field's own
    assert found["axles.front.k"].label == "front: Spring rate per wheel"
    assert (found["axles.front.k"].unit, found["axles.front.k"].typed) == ("N/m", "N/mm")
    assert found["body.ix"].label == "body: Roll inertia Ix"
    # gravity is not a vehicle property; the name, the dof list and optional settings are not numbers
    assert not {"g", "name", "body.dofs", "axles.front.damper", "axles.front.bump_stops"} & set(found)


def test_a_four_axle_vehicle_gets_its_fields_by_the_same_rule(carrier_file: Path) -> None:
    p = load_vehicle(carrier_file)
    fields = params_fields(p)
    keys = [f.key for f in fields]
    # heave and pitch only: no roll inertia to type
    assert keys == ["body.mass", "body.iy", *(f"axles.a{i}.{f}" for i in range(1, 5) for f in AXLE_FIELDS)]
    f = {f.key: f for f in fields}["axles.a3.k"]
    assert f.title == "a3: Spring rate per wheel (N/mm)"
    assert f.parse("350") == 350_000.0  # the YAML's 350000.0 N/m, typed in N/mm


def test_an_inertia_of_the_body_s_dofs_must_be_positive() -> None:
    # Body allows 0 for an inertia ("not used"); the truck pitches and rolls, so the page requires > 0
    fields = {f.key: f for f in params_fields(load_vehicle("truck_3axle"))}
    assert not fields["body.ix"].inclusive and not fields["body.iy"].inclusive
    assert fields["axles.front.c"].inclusive  # a damper may be 0


def test_the_flat_classes_keep_their_own_fields() -> None:
    for preset in ("sedan_quarter", "service_vehicle_half", "sedan_full"):
        p = load_vehicle(preset)
        assert [f.key for f in params_fields(p)] == [f.key for f in vehicle_fields(type(p))]


def test_a_dotted_key_has_a_component_id_without_dots_and_back() -> None:
    assert component_id("truck", "axles.drive_1.k") == "truck-axles-drive_1-k"
    assert component_id("truck", "axles.drive_1.k", "row") == "truck-row-axles-drive_1-k"
    assert component_id("full", "point_y") == "full-point_y"
    for key in ("axles.drive_1.k", "body.mass", "point_y", "road_type"):
        assert input_key("truck", component_id("truck", key)) == key
    with pytest.raises(ValueError, match="an input key cannot hold '-'"):
        component_id("truck", "axles.a-b.k")
    with pytest.raises(ValueError, match="is not of the tab 'truck'"):
        input_key("truck", "full-ms")
