"""Event layouts drawn per episode (roads.layouts): every key validated, every draw inside the documented ranges
and slots, one seed one layout, and the layouts' statistics over many seeds those of the documented
distribution (uniform counts, sizes and positions in their slots, types by weight, steps up or down by halves)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from suspension_env.roads import FixedLayout, RandomLayout, build_layout

TYPES = {
    "half_sine_bump": {"weight": 2, "height": [0.04, 0.12], "length": [0.4, 1.0]},
    "cosine_bump": {"weight": 1, "height": [0.04, 0.12], "length": [1.0, 2.0]},
    "pothole": {"weight": 2, "depth": [0.04, 0.08], "length": [0.3, 0.8], "shape": ["cosine", "rectangular"]},
    "step": {"weight": 2, "height": [0.04, 0.06], "ramp_length": [0.05, 0.2]},
}
SPEC = {"random": {"count": [5, 9], "first": 5.0, "clearance": 5.0, "gap": 2.0, "types": TYPES}}
LENGTH = {"half_sine_bump": "length", "cosine_bump": "length", "pothole": "length", "step": "ramp_length"}


def layout(**changes):
    return build_layout({"random": {**SPEC["random"], **changes}})


def draws(lay, n, distance=150.0, seed0=0):
    return [lay.draw(np.random.default_rng(seed0 + s), distance) for s in range(n)]


# ---- validation ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("spec", "error", "needle"), [
    ({"randm": {}}, ValueError, r"road\.events as a mapping names one drawn layout, one of \['random'\].*\['randm'\]"),
    ({"random": {}, "fixed": {}}, ValueError, r"names one drawn layout"),
    ({"random": [5, 9]}, TypeError, r"road\.events\.random must be a mapping with keys \['count', 'types'"),
    ("bumps", TypeError, r"road\.events must be a list of event mappings or a mapping"),
])
def test_a_layout_mapping_names_one_registered_layout(spec, error, needle):
    with pytest.raises(error, match=needle):
        build_layout(spec)


@pytest.mark.parametrize(("changes", "error", "needle"), [
    ({"cont": 3}, ValueError, r"road\.events\.random: unknown key\(s\) \['cont'\]; valid keys: \['count', 'types', "),
    ({"count": 5.0}, TypeError, r"road\.events\.random\.count must be an integer, got float"),
    ({"count": "5"}, TypeError, r"road\.events\.random\.count must be an integer or \[low, high\], got str"),
    ({"count": [9, 5]}, ValueError, r"road\.events\.random\.count must have low <= high"),
    ({"count": [5, 7, 9]}, ValueError, r"road\.events\.random\.count must be an integer or \[low, high\], got a list "
                                       r"of 3"),
    ({"count": [-1, 3]}, ValueError, r"road\.events\.random\.count must be from 0 to 1000"),
    ({"count": [1, 1001]}, ValueError, r"road\.events\.random\.count must be from 0 to 1000"),
    ({"count": [1, True]}, TypeError, r"road\.events\.random\.count\[1\] must be an integer, got bool"),
    ({"types": ["step"]}, TypeError, r"road\.events\.random\.types must be a mapping of event type"),
    ({"types": {}}, ValueError, r"road\.events\.random\.types must name at least one event type"),
    ({"types": {"sine": {"amplitude": 0.01, "wavelength": 2.0}}}, ValueError, r"unknown event type 'sine' \(a sine "
                                                                               r"never ends"),
    ({"types": {"speed_bump": {"height": 0.1}}}, ValueError, r"road\.events\.random\.types: unknown event type "
                                                              r"'speed_bump'.*'half_sine_bump', 'cosine_bump', "
                                                              r"'step', 'pothole'"),
    ({"types": {"step": 0.05}}, TypeError, r"road\.events\.random\.types\.step must be a mapping of the event's"),
    ({"types": {"step": {"height": 0.05, "start": 3.0}}}, ValueError, r"types\.step: start is drawn by the layout"),
    ({"types": {"step": {"height": 0.05, "side": "left"}}}, ValueError, r"types\.step: a drawn layout's events lie "
                                                                         r"on every track"),
    ({"types": {"pothole": {"depht": 0.05, "length": 0.5}}}, ValueError, r"types\.pothole: unknown key\(s\) "
                                                                          r"\['depht'\]; valid keys: \['weight', "
                                                                          r"'depth', 'length', 'shape'\]"),
    ({"types": {"pothole": {"length": 0.5}}}, ValueError, r"types\.pothole: missing key\(s\) \['depth'\]"),
    ({"types": {"cosine_bump": {"height": "0.1", "length": 1.0}}}, TypeError, r"types\.cosine_bump\.height must be a "
                                                                               r"number or \[low, high\], got str"),
    ({"types": {"cosine_bump": {"height": [0.1, "x"], "length": 1.0}}}, TypeError, r"cosine_bump\.height\[1\] must "
                                                                                    r"be a real number"),
    ({"types": {"cosine_bump": {"height": [0.1, 0.05], "length": 1.0}}}, ValueError, r"cosine_bump\.height must have "
                                                                                      r"low <= high"),
    ({"types": {"cosine_bump": {"height": [0.05, 0.8], "length": 1.0}}}, ValueError, r"types\.cosine_bump "
                                                                                      r"\(cosine_bump\): height must "
                                                                                      r"be > 0 and <= 0\.5 m"),
    ({"types": {"cosine_bump": {"height": 0.05, "length": [0.0, 1.0]}}}, ValueError, r"length must be positive"),
    ({"types": {"cosine_bump": {"height": 0.05, "length": [1.0, 150.0]}}}, ValueError, r"length must be > 0 and "
                                                                                        r"<= 100 m"),
    ({"types": {"cosine_bump": {"height": float("nan"), "length": 1.0}}}, ValueError, r"height must be finite"),
    ({"types": {"step": {"height": [-0.05, 0.05]}}}, ValueError, r"types\.step\.height is the step's magnitude: > 0"),
    ({"types": {"pothole": {"depth": 0.05, "length": 0.5, "shape": "square"}}}, ValueError, r"shape must be one of "
                                                                                             r"\('cosine', "
                                                                                             r"'rectangular'\)"),
    ({"types": {"pothole": {"depth": 0.05, "length": 0.5, "shape": 3}}}, TypeError, r"types\.pothole\.shape must be "
                                                                                     r"one of \['cosine', "
                                                                                     r"'rectangular'\]"),
    ({"types": {"pothole": {"depth": 0.05, "length": 0.5, "shape": []}}}, TypeError, r"non-empty list"),
    ({"types": {"step": {"height": 0.05, "weight": 0}}}, ValueError, r"types\.step\.weight must be > 0"),
    ({"types": {"step": {"height": 0.05, "weight": "2"}}}, TypeError, r"types\.step\.weight must be a real number"),
    ({"types": {"bump": {"height": 0.05, "length": 1.0}, "half_sine_bump": {"height": 0.05, "length": 1.0}}},
     ValueError, r"types names \['half_sine_bump'\] twice"),
    ({"first": -1.0}, ValueError, r"road\.events\.random\.first must be >= 0 m"),
    ({"gap": "2"}, TypeError, r"road\.events\.random\.gap must be a real number"),
    ({"clearance": float("inf")}, ValueError, r"road\.events\.random\.clearance must be finite"),
])
def test_every_key_of_a_random_layout_is_checked_by_name(changes, error, needle):
    with pytest.raises(error, match=needle):
        layout(**changes)


@pytest.mark.parametrize("missing", ["count", "types"])
def test_count_and_types_are_required(missing):
    spec = {k: v for k, v in SPEC["random"].items() if k != missing}
    with pytest.raises(ValueError, match=rf"road\.events\.random: missing key\(s\) \['{missing}'\]"):
        build_layout({"random": spec})


def test_a_fixed_list_is_a_fixed_layout_that_draws_nothing():
    events = [{"type": "step", "height": 0.02, "start": 3.0}]
    lay = build_layout(events)
    assert isinstance(lay, FixedLayout) and not lay.random
    rng = np.random.default_rng(4)
    state = rng.bit_generator.state
    assert lay.draw(rng, 100.0) == tuple(events)
    assert rng.bit_generator.state == state  # the generator is untouched: fixed courses keep their episodes


def test_aliases_and_defaults():
    lay = build_layout({"random": {"count": 3, "types": {"bump": {"height": 0.05, "length": 1.0}}}})
    assert isinstance(lay, RandomLayout) and lay.random
    assert (lay.count, lay.first, lay.clearance, lay.gap) == ((3, 3), 5.0, 5.0, 2.0)
    assert [t.name for t in lay.types] == ["half_sine_bump"]


# ---- hand-calculated layouts ------------------------------------------------------------------------------
def test_slots_by_hand():
    """Two 1 m bumps, first 5 m, clearance 5 m, gap 2 m: the shortest episode is 5 + 2 x (1 + 2) + 5 = 16 m, where
    the slots [5, 8) and [8, 11) leave no freedom: the bumps start at 5 and 8 m. In 100 m the slots are [5, 50)
    and [50, 95): the starts lie in [5, 47] and [50, 92]."""
    lay = build_layout({"random": {"count": 2, "types": {"half_sine_bump": {"height": 0.1, "length": 1.0}}}})
    assert lay.min_distance() == 16.0
    events = lay.draw(np.random.default_rng(0), 16.0)
    assert [e["start"] for e in events] == [5.0, 8.0]
    assert all(e == {"type": "half_sine_bump", "height": 0.1, "length": 1.0, "start": e["start"]} for e in events)
    with pytest.raises(ValueError, match=r"needs an episode of at least 16 m .* this one drives 15\.9 m"):
        lay.draw(np.random.default_rng(0), 15.9)
    starts = np.array([[e["start"] for e in lay.draw(np.random.default_rng(s), 100.0)] for s in range(500)])
    assert starts[:, 0].min() >= 5.0 and starts[:, 0].max() <= 47.0
    assert starts[:, 1].min() >= 50.0 and starts[:, 1].max() <= 92.0
    assert starts[:, 0].max() - starts[:, 0].min() > 40.0  # spread over the slot


def test_a_count_of_zero_is_a_road_without_events():
    lay = build_layout({"random": {"count": [0, 0], "types": {"step": {"height": 0.05}}}})
    assert lay.draw(np.random.default_rng(1), 50.0) == ()


# ---- every draw inside its ranges, reproducible ----------------------------------------------------------
def test_every_drawn_event_lies_within_the_documented_ranges_and_its_slot():
    lay = layout()
    distance = 150.0
    for events in draws(lay, 1500, distance):
        n = len(events)
        assert 5 <= n <= 9
        width = (distance - 5.0 - 5.0) / n
        level = 0.0
        for k, e in enumerate(events):
            spec = TYPES[e["type"]]
            assert set(e) == {"type", "start", *[a for a in spec if a != "weight"]}
            for arg, (lo, hi) in ((a, v) for a, v in spec.items() if a not in ("weight", "shape")):
                value = abs(e[arg]) if (e["type"], arg) == ("step", "height") else e[arg]
                assert lo <= value <= hi, (e, arg)
            if e["type"] == "pothole":
                assert e["shape"] in ("cosine", "rectangular")
            if e["type"] == "step":  # up or down from the base level, then back to it
                assert e["height"] == -level if level else True
                level = 0.0 if level else e["height"]
            length = e[LENGTH[e["type"]]]
            slot = 5.0 + k * width
            assert slot <= e["start"] and e["start"] + length + 2.0 <= slot + width + 1e-9
        assert events[-1]["start"] + events[-1][LENGTH[events[-1]["type"]]] <= distance - 5.0 + 1e-9


def test_one_seed_gives_one_layout_and_different_seeds_different_layouts():
    lay = layout()
    a = lay.draw(np.random.default_rng(123), 150.0)
    assert a == lay.draw(np.random.default_rng(123), 150.0)
    layouts = draws(lay, 200)
    keys = {tuple((e["type"], round(e["start"], 9)) for e in events) for events in layouts}
    assert len(keys) == 200  # 200 seeds, 200 different layouts


# ---- statistics over many seeds ----------------------------------------------------------------------------
N_LAYOUTS = 4000


@pytest.fixture(scope="module")
def many():
    return draws(layout(), N_LAYOUTS, seed0=10_000)


def test_the_count_is_uniform_on_5_to_9(many):
    counts = np.bincount([len(e) for e in many], minlength=10)[5:]
    assert counts.sum() == N_LAYOUTS
    assert stats.chisquare(counts).pvalue > 1e-3


def test_the_types_are_drawn_by_weight_2_1_2_2(many):
    names = list(TYPES)
    seen = np.array([sum(e["type"] == name for events in many for e in events) for name in names])
    expected = np.array([2, 1, 2, 2]) / 7 * seen.sum()
    assert stats.chisquare(seen, expected).pvalue > 1e-3


@pytest.mark.parametrize(("kind", "arg"), [("half_sine_bump", "height"), ("half_sine_bump", "length"),
                                           ("cosine_bump", "height"), ("cosine_bump", "length"),
                                           ("pothole", "depth"), ("pothole", "length"), ("step", "ramp_length")])
def test_sizes_are_uniform_on_their_ranges(many, kind, arg):
    lo, hi = TYPES[kind][arg]
    values = np.array([e[arg] for events in many for e in events if e["type"] == kind])
    assert values.size > 1000
    assert stats.kstest(values, stats.uniform(lo, hi - lo).cdf).pvalue > 1e-3


def test_steps_go_up_or_down_by_halves_and_come_back(many):
    first, magnitudes = [], []
    for events in many:
        level = 0.0
        for e in (e for e in events if e["type"] == "step"):
            if level == 0.0:
                first.append(e["height"] > 0)
                magnitudes.append(abs(e["height"]))
                level = e["height"]
            else:
                assert e["height"] == -level
                level = 0.0
    assert stats.binomtest(sum(first), len(first), 0.5).pvalue > 1e-3
    assert stats.kstest(magnitudes, stats.uniform(0.04, 0.02).cdf).pvalue > 1e-3


def test_pothole_shapes_by_halves(many):
    shapes = [e["shape"] == "cosine" for events in many for e in events if e["type"] == "pothole"]
    assert stats.binomtest(sum(shapes), len(shapes), 0.5).pvalue > 1e-3


def test_each_start_is_uniform_in_the_free_part_of_its_slot(many):
    """Event k of n starts uniformly on [a_k, a_k + w - length - gap], a_k = first + k w, w = (D - first -
    clearance) / n: its position relative to that interval is uniform on [0, 1]."""
    u = []
    for events in many:
        w = (150.0 - 10.0) / len(events)
        for k, e in enumerate(events):
            free = w - e[LENGTH[e["type"]]] - 2.0
            u.append((e["start"] - (5.0 + k * w)) / free)
    assert stats.kstest(u, stats.uniform(0, 1).cdf).pvalue > 1e-3
