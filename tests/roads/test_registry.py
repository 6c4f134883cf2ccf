"""The road registry: canonical names, aliases, event mappings and sided events."""

import numpy as np
import pytest

from suspension_env.roads import (
    ALIASES,
    ISO8608,
    ROADS,
    SIDES,
    CompositeRoad,
    CosineBump,
    Flat,
    HalfSineBump,
    Pothole,
    Road,
    RoadPair,
    Sine,
    Step,
    build_event,
    canonical,
    event_names,
    events_pair,
    road_class,
    split_side,
)

# The vocabularies in use when the registry was introduced, typed in from their sources.
CLI_ROAD_KINDS = ("bump", "cosine-bump", "step", "pothole", "sine", "iso8608", "flat")  # cli.py --road
APP_ROAD_TYPES = ("bump", "cosine_bump", "pothole", "step", "sine", "iso8608")  # app/inputs.py
CONFIG_EVENT_TYPES = ("half_sine_bump", "cosine_bump", "step", "pothole", "sine")  # envs/config.py

EXPECTED_CLASS = {
    "bump": HalfSineBump,
    "half_sine_bump": HalfSineBump,
    "cosine-bump": CosineBump,
    "cosine_bump": CosineBump,
    "step": Step,
    "pothole": Pothole,
    "sine": Sine,
    "iso8608": ISO8608,
    "flat": Flat,
}

X = np.linspace(-1.0, 12.0, 1301)  # m


# --------------------------------------------------------------------------- names
def test_canonical_names_and_classes():
    assert ROADS == {
        "half_sine_bump": HalfSineBump,
        "cosine_bump": CosineBump,
        "step": Step,
        "pothole": Pothole,
        "sine": Sine,
        "iso8608": ISO8608,
        "flat": Flat,
    }
    assert ALIASES == {"bump": "half_sine_bump", "cosine-bump": "cosine_bump"}
    assert set(ALIASES.values()) <= set(ROADS)
    assert not set(ALIASES) & set(ROADS)


@pytest.mark.parametrize("name", sorted(set(CLI_ROAD_KINDS + APP_ROAD_TYPES + CONFIG_EVENT_TYPES)))
def test_every_spelling_in_use_resolves(name):
    assert road_class(name) is EXPECTED_CLASS[name]
    assert ROADS[canonical(name)] is EXPECTED_CLASS[name]


def test_canonical_names_map_to_themselves():
    for name in ROADS:
        assert canonical(name) == name


def test_event_names_are_the_config_event_types():
    assert event_names() == CONFIG_EVENT_TYPES
    assert all(name in ROADS for name in event_names())


@pytest.mark.parametrize("bad", ["bumpy", "Bump", "half-sine-bump", "", "iso-8608"])
def test_unknown_name_lists_the_valid_ones(bad):
    with pytest.raises(ValueError, match=r"half_sine_bump, cosine_bump, step, pothole, sine, iso8608, flat.*bump"):
        canonical(bad)
    with pytest.raises(ValueError, match="unknown road"):
        road_class(bad)


def test_non_string_name_is_a_type_error():
    with pytest.raises(TypeError, match="str"):
        canonical(3)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- build_event
@pytest.mark.parametrize(
    ("spec", "direct"),
    [
        ({"type": "half_sine_bump", "height": 0.05, "length": 1.0, "start": 2.0}, HalfSineBump(0.05, 1.0, 2.0)),
        ({"type": "bump", "height": 0.05, "length": 1.0}, HalfSineBump(0.05, 1.0)),
        ({"type": "cosine-bump", "height": 0.04, "length": 2.0, "start": 1.0}, CosineBump(0.04, 2.0, 1.0)),
        ({"type": "cosine_bump", "height": 0.04, "length": 2.0}, CosineBump(0.04, 2.0)),
        ({"type": "step", "height": -0.02, "start": 3.0, "ramp_length": 0.5}, Step(-0.02, 3.0, 0.5)),
        ({"type": "pothole", "depth": 0.03, "length": 0.4, "shape": "rectangular"},
         Pothole(0.03, 0.4, shape="rectangular")),
        ({"type": "sine", "amplitude": 0.01, "wavelength": 2.0, "start": 1.0}, Sine(0.01, wavelength=2.0, start=1.0)),
        ({"type": "sine", "amplitude": 0.01, "frequency": 5.0, "speed": 10.0}, Sine(0.01, frequency=5.0, speed=10.0)),
    ],
)
def test_build_event_equals_direct_construction(spec, direct):
    road = build_event(spec, "road.events[0]")
    assert road == direct
    np.testing.assert_array_equal(road.height(X), direct.height(X))


def test_build_event_accepts_a_side_and_leaves_the_spec_alone():
    spec = {"type": "step", "height": 0.1, "side": "left"}
    assert build_event(spec) == Step(0.1)
    assert spec == {"type": "step", "height": 0.1, "side": "left"}


@pytest.mark.parametrize(
    ("spec", "pattern"),
    [
        ({"type": "bump", "heigth": 0.05, "length": 1.0},
         r"road\.events\[3\] \(half_sine_bump\): unknown argument\(s\) \['heigth'\]; "
         r"valid: \['height', 'length', 'start'\]"),
        ({"type": "pothole", "depth": 0.05, "length": 1.0, "radius": 2.0}, r"unknown argument\(s\) \['radius'\]"),
        ({"type": "bump", "length": 1.0}, r"road\.events\[3\] \(half_sine_bump\): missing argument\(s\) \['height'\]"),
        ({"type": "sine", "wavelength": 1.0}, r"missing argument\(s\) \['amplitude'\]"),
        ({"type": "pothole", "depth": -0.05, "length": 1.0}, r"road\.events\[3\] \(pothole\): depth must be positive"),
        ({"type": "sine", "amplitude": 0.01}, r"road\.events\[3\] \(sine\): give either wavelength"),
        ({"type": "iso8608"}, r"road\.events\[3\]: type must be an event road.*half_sine_bump.*got 'iso8608'"),
        ({"type": "flat"}, r"type must be an event road"),
        ({"type": "speed_bump", "height": 0.1}, r"type must be an event road.*'bump', 'cosine-bump'"),
        ({"height": 0.1}, r"road\.events\[3\]: missing 'type'"),
        ({"type": "step", "height": 0.1, "side": "middle"}, r"side must be one of \('left', 'right', 'both'\)"),
    ],
)
def test_build_event_errors_name_the_place_and_the_problem(spec, pattern):
    with pytest.raises(ValueError, match=pattern):
        build_event(spec, "road.events[3]")


@pytest.mark.parametrize(
    ("spec", "pattern"),
    [
        (["step", 0.1], r"road\.events\[3\] must be a mapping"),
        ({"type": 7, "height": 0.1}, r"road\.events\[3\]: type"),
        ({"type": "step", "height": 0.1, "side": 1}, r"road\.events\[3\]: side must be a str"),
    ],
)
def test_build_event_type_errors(spec, pattern):
    with pytest.raises(TypeError, match=pattern):
        build_event(spec, "road.events[3]")


# --------------------------------------------------------------------------- sides
def test_split_side():
    assert SIDES == ("left", "right", "both")
    spec = {"type": "step", "height": 0.1}
    side, rest = split_side(spec)
    assert side == "both" and rest == spec and rest is not spec
    for wanted in SIDES:
        side, rest = split_side({**spec, "side": wanted})
        assert side == wanted and rest == spec
    with pytest.raises(ValueError, match=r"ev: side must be one of"):
        split_side({**spec, "side": "Left"}, "ev")
    with pytest.raises(TypeError, match="side"):
        split_side({**spec, "side": None})
    with pytest.raises(TypeError, match="mapping"):
        split_side("step")  # type: ignore[arg-type]


def test_events_without_sides_give_one_plain_road():
    specs = [
        {"type": "half_sine_bump", "height": 0.05, "length": 1.0, "start": 2.0},
        {"type": "pothole", "depth": 0.03, "length": 0.5, "start": 5.0, "side": "both"},
    ]
    road = events_pair(specs, "road.events")
    assert isinstance(road, Road)
    expected = HalfSineBump(0.05, 1.0, 2.0).height(X) + Pothole(0.03, 0.5, 5.0).height(X)
    np.testing.assert_allclose(road.height(X), expected, atol=1e-15)
    single = events_pair([{"type": "step", "height": 0.1}])
    assert single == Step(0.1)
    assert isinstance(events_pair([]), Flat)


def test_sided_events_give_a_pair():
    both = {"type": "half_sine_bump", "height": 0.05, "length": 1.0, "start": 2.0}
    left = {"type": "pothole", "depth": 0.03, "length": 0.5, "start": 5.0, "side": "left"}
    right = {"type": "step", "height": 0.02, "start": 8.0, "side": "right"}
    bump, hole, step = HalfSineBump(0.05, 1.0, 2.0), Pothole(0.03, 0.5, 5.0), Step(0.02, 8.0)
    pair = events_pair([both, left, right], "road.events")
    assert isinstance(pair, RoadPair)
    np.testing.assert_allclose(pair.height_on("left", X), bump.height(X) + hole.height(X), atol=1e-15)
    np.testing.assert_allclose(pair.height_on("right", X), bump.height(X) + step.height(X), atol=1e-15)
    np.testing.assert_allclose(pair.height_on("center", X), pair.height_on("left", X))
    np.testing.assert_allclose(pair.breakpoints(0.0, 10.0), [2.0, 3.0, 8.0])
    # only one side: the other track is flat
    only_left = events_pair([left])
    assert isinstance(only_left, RoadPair)
    assert isinstance(only_left.right, Flat)
    assert only_left.left == hole
    summed = events_pair([left, left])
    assert isinstance(summed.left, CompositeRoad)


def test_events_pair_reports_the_item():
    specs = [{"type": "step", "height": 0.1}, {"type": "bump", "height": 0.05}]
    with pytest.raises(ValueError, match=r"road\.events\[1\] \(half_sine_bump\): missing argument\(s\) \['length'\]"):
        events_pair(specs, "road.events")
    with pytest.raises(ValueError, match=r"road\.events\[0\]: side"):
        events_pair([{"type": "step", "height": 0.1, "side": "up"}], "road.events")
    for bad in ({"type": "step", "height": 0.1}, "step", 3):
        with pytest.raises(TypeError, match="road.events must be a list"):
            events_pair(bad, "road.events")  # type: ignore[arg-type]
