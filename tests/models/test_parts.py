"""Vehicles from parts (issue 27): a body and its axles, quantities declared as field metadata, static loads
from the assembled stiffness. Hand values: the lever rule for two axles; force and moment balance for three."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from suspension_env.models import (
    Axle,
    AxleVehicle,
    Body,
    QuarterCarParams,
    build_model,
    describe,
    load_vehicle,
    params_from_dict,
    quantities,
)
from suspension_env.models.units import QUANTITY


@pytest.mark.parametrize("name", ["matlab_quarter", "sedan_quarter", "service_vehicle_half", "sedan_full"])
def test_flat_presets_and_their_axles_build_the_same_model(name):
    flat = load_vehicle(name)
    axles = flat.to_axles()
    a, b = build_model(flat), build_model(axles)
    assert a.body_dofs == b.body_dofs and a.couplings == b.couplings
    assert [c.name for c in a.corners] == [c.name for c in b.corners]
    for pattern in range(a.n_patterns):
        for x, y in zip(a.continuous(pattern), b.continuous(pattern), strict=True):
            np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(a.static_loads, b.static_loads)
    assert describe(axles).kind == describe(flat).kind  # the converted vehicle keeps its name


def _truck(k_mid: float = 6e5) -> AxleVehicle:
    body = Body(10000.0, iy=5e4, ix=1e4, dofs=("heave", "pitch", "roll"))
    return AxleVehicle(body, (
        Axle("front", 3.0, 400.0, 3e5, 1e4, 2e6, track=2.0, karb=1e5),
        Axle("mid", -1.0, 600.0, k_mid, 1e4, 2e6, track=1.8),
        Axle("rear", -2.3, 600.0, 6e5, 1e4, 2e6, track=1.8),
    ), name="test_truck")


def test_three_axle_static_loads_balance_and_depend_on_the_springs():
    p = _truck()
    w = p.static_loads()
    x = np.array([c.x for c in build_model(p).corners])
    unsprung = 2 * (400.0 + 600.0 + 600.0)
    assert w.sum() == pytest.approx((10000.0 + unsprung) * p.g, rel=1e-12)  # force balance
    # moment balance about the CG: the sprung weight acts at x = 0, each wheel's weight at its axle
    wheel = np.repeat([400.0, 600.0, 600.0], 2) * p.g
    assert np.sum((w - wheel) * x) == pytest.approx(0.0, abs=1e-9 * w.sum())
    assert w[0] == w[1] and w[2] == w[3] and w[4] == w[5]  # left-right symmetric to the bit
    # indeterminate: a stiffer middle axle takes more of the load (the lever rule alone cannot say how much)
    assert _truck(9e5).static_loads()[2] > w[2]


def test_two_axle_loads_follow_the_lever_rule():
    body = Body(1000.0, iy=1500.0, dofs=("heave", "pitch"))
    p = AxleVehicle(body, (Axle("front", 1.0, 40.0, 2e4, 1e3, 2e5), Axle("rear", -1.5, 45.0, 3e4, 1e3, 2e5)))
    g = p.g
    np.testing.assert_allclose(p.static_loads(), [(1000.0 * 1.5 / 2.5 + 40.0) * g, (1000.0 * 1.0 / 2.5 + 45.0) * g],
                               rtol=1e-12)


def test_parts_are_validated_by_their_metadata():
    with pytest.raises(ValueError, match=r"axles\[front\].k must be a finite number > 0"):
        Axle("front", 1.0, 40.0, 0.0, 1e3, 2e5)
    with pytest.raises(ValueError, match="karb needs two wheels"):
        Axle("front", 1.0, 40.0, 2e4, 1e3, 2e5, karb=1e3)
    with pytest.raises(ValueError, match=r"body.iy must be > 0 for the pitch dof"):
        Body(1000.0, dofs=("heave", "pitch"))
    with pytest.raises(ValueError, match="body.dofs"):
        Body(1000.0, dofs=("pitch",))
    with pytest.raises(ValueError, match="pitch dof needs axles at two positions"):
        AxleVehicle(Body(1000.0, iy=1.0, dofs=("heave", "pitch")), (Axle("a", 0.0, 40.0, 2e4, 1e3, 2e5),))
    with pytest.raises(ValueError, match="needs a body with a roll dof"):
        AxleVehicle(Body(1000.0), (Axle("a", 0.0, 40.0, 2e4, 1e3, 2e5, track=1.5),))
    with pytest.raises(ValueError, match="ms must be a finite number > 0"):
        QuarterCarParams(ms=0.0, mu=50.0, ks=2e4, kt=2e5, cs=1e3)
    with pytest.raises(ValueError, match="cs must be a finite number >= 0"):
        QuarterCarParams(ms=300.0, mu=50.0, ks=2e4, kt=2e5, cs=-1.0)


def test_every_numeric_field_declares_its_unit_and_label():
    for cls in (QuarterCarParams, type(load_vehicle("service_vehicle_half")), type(load_vehicle("sedan_full")),
                Body, Axle, AxleVehicle):
        floats = [f.name for f in dataclasses.fields(cls) if f.type in ("float", float)]
        assert floats and set(floats) == set(quantities(cls)), cls
        for f in dataclasses.fields(cls):
            if QUANTITY in f.metadata:
                q = f.metadata[QUANTITY]
                assert q.unit and q.label and (q.maximum is None or q.maximum > q.minimum)


def test_the_app_reads_units_and_labels_from_the_metadata():
    from suspension_env.app.inputs import FIELD_UNITS, vehicle_fields

    q = quantities(QuarterCarParams)["ks"]
    f = FIELD_UNITS["ks"]
    assert (f.label, f.unit, f.to_si, f.maximum) == (q.label, "N/mm", 1e3, q.maximum / 1e3)
    assert [x.key for x in vehicle_fields(QuarterCarParams)] == ["ms", "mu", "ks", "kt", "cs", "ct"]


def test_an_axle_vehicle_from_a_mapping_names_unknown_keys():
    data = {"type": "axles", "body": {"mass": 1000.0},
            "axles": [{"name": "a", "x": 0.0, "mass": 40.0, "k": 2e4, "c": 1e3, "kt": 2e5}]}
    p = params_from_dict(data)
    assert isinstance(p, AxleVehicle) and describe(p).corner_names == ("a",)
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['spring'\] in axles\[0\]"):
        params_from_dict({**data, "axles": [{**data["axles"][0], "spring": 1.0}]})
    with pytest.raises(ValueError, match=r"unknown body key\(s\) \['inertia'\]"):
        params_from_dict({**data, "body": {"mass": 1.0, "inertia": 2.0}})
    with pytest.raises(ValueError, match=r"misses key\(s\) \['kt'\]"):
        params_from_dict({**data, "axles": [{k: v for k, v in data["axles"][0].items() if k != "kt"}]})


def test_dotted_overrides_replace_one_field_of_the_body_or_an_axle():
    truck = load_vehicle("truck_3axle", {"body.mass": 21000.0, "axles.front.k": 320000.0, "axles.2.c": 15000.0})
    assert (truck.body.mass, truck.axles[0].k, truck.axles[2].c) == (21000.0, 320000.0, 15000.0)
    assert truck.axles[1] == load_vehicle("truck_3axle").axles[1] and truck.name == "truck_3axle"
    # the same on parameters, and through an env's vehicle_overrides (the static loads follow the heavier body)
    assert load_vehicle(load_vehicle("truck_3axle"), {"body.mass": 21000.0, "axles.front.k": 320000.0,
                                                      "axles.2.c": 15000.0}) == truck
    import gymnasium as gym

    env = gym.make("suspension_env/Vehicle-v0", vehicle_overrides={"body.mass": 21000.0})
    assert env.unwrapped.core.base_params.body.mass == 21000.0
    assert float(describe(env.unwrapped.core.base_params).static_loads.sum()) == pytest.approx(23900.0 * truck.g)


@pytest.mark.parametrize(("overrides", "message"), [
    ({"k": 1.0}, r"unknown vehicle field\(s\) \['k'\].*dotted key"),
    ({"axles.rear.k": 1.0}, r"unknown axle 'rear' in 'axles.rear.k'; the axles are \['front', 'drive_1', 'drive_2'\]"),
    ({"axles.3.k": 1.0}, r"unknown axle '3' in 'axles.3.k'.*positions 0 to 2"),
    ({"axles.front.spring": 1.0}, r"unknown axle field 'spring' in 'axles.front.spring'; valid fields: \['x'"),
    ({"body.inertia": 1.0}, r"unknown body field 'inertia' in 'body.inertia'"),
    ({"axles.front.k": -1.0}, r"overrides 'axles.front.k': axles\[front\].k must be a finite number > 0"),
    ({"body.mass": 0.0}, r"overrides 'body.mass': body.mass must be a finite number > 0"),
    ({"axles.front.track": 0.0}, r"karb needs two wheels"),
])
def test_dotted_overrides_name_the_key(overrides, message):
    with pytest.raises(ValueError, match=message):
        load_vehicle("truck_3axle", overrides)
    if "." in next(iter(overrides)):  # the same on parameters
        with pytest.raises(ValueError, match=message):
            load_vehicle(load_vehicle("truck_3axle"), overrides)


def test_an_unknown_key_on_axle_parameters_lists_the_dotted_keys():
    with pytest.raises(ValueError, match=r"unknown key 'k' for an axle vehicle.*axles.<axle>.<field> \(axle: front, "
                                         r"drive_1, drive_2 or 0 to 2"):
        load_vehicle(load_vehicle("truck_3axle"), {"k": 1.0})
