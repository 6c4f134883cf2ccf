"""What the page shows, against hand calculations and physical invariants."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

from suspension_env.app.compute import analyze
from suspension_env.app.inputs import parse_scenario

from .test_inputs import quarter_form


def body_mode_damping(ms: float, mu: float, ks: float, kt: float, c: float) -> tuple[float, float]:
    """(fn Hz, zeta) of the 2-DOF quarter car's lower mode, from M, C, K written out by hand."""
    m = np.diag([ms, mu])
    k = np.array([[ks, -ks], [-ks, ks + kt]])
    cm = np.array([[c, -c], [-c, c]])
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(m, k), -np.linalg.solve(m, cm)]])
    lam = np.linalg.eigvals(a)
    body = lam[np.argmin(np.abs(lam))]
    return float(np.abs(body) / (2 * np.pi)), float(-body.real / np.abs(body))


def test_panel_follows_the_typed_damping() -> None:
    for typed in ("1.0", "3.0"):
        a = analyze(parse_scenario(quarter_form(cs=typed)))
        fn, zeta = body_mode_damping(350, 50, 20_000, 180_000, float(typed) * 1e3)
        assert a.panel.values["damping_ratio"] == pytest.approx(zeta, rel=1e-9)
        assert a.panel.values["body_frequency_hz"] == pytest.approx(fn, rel=1e-9)


def test_transmissibility_invariants() -> None:
    a = analyze(parse_scenario(quarter_form()))
    f = np.asarray(a.transmissibility["f_hz"])
    assert list(a.transmissibility["inputs"]) == ["heave"]  # a single track: no left/right input
    body = np.asarray(a.transmissibility["inputs"]["heave"]["body"])
    # the body follows the road at low frequency (1-DOF estimate at 0.1 Hz: 1 / (1 - (0.1 / 1.2)^2) = 1.007)
    # and is isolated far above the wheel-hop frequency
    assert f[0] == pytest.approx(0.1) and 1.0 < body[0] < 1.02
    assert body[f > 30].max() < 0.01
    # the peak sits between the undamped body frequency and the wheel-hop frequency's low side
    peak = f[np.argmax(body)]
    assert 0.8 < peak < 1.6


def test_controllers_meet_the_same_road_as_passive() -> None:
    a = analyze(parse_scenario(quarter_form(controllers=["skyhook", "lqr"])))
    rows = {r["policy"]: r for r in a.comparison["rows"]}
    assert list(rows) == ["passive", "skyhook", "lqr"]
    # the env's passive episode (2 s warm-up on the flat road before the bump) and the analysis of the
    # same bump from rest describe one car on one road: the same weighted RMS over the same 3 s
    assert rows["passive"]["weighted_rms_mean"] == pytest.approx(a.panel.values["weighted_rms_m_s2"], rel=2e-3)
    # the passive car has no actuator force; the controllers use theirs within the 2.5 kN limit
    forces = {k: np.abs(np.asarray(v["actuator_force"])).max() for k, v in a.comparison["series"].items()}
    assert forces["passive"] == 0.0
    assert 0 < forces["skyhook"] <= 2500.0 + 1e-9 and 0 < forces["lqr"] <= 2500.0 + 1e-9
    n = len(a.comparison["t"])
    assert n == 300 and all(len(v["weighted_acceleration"]) == n for v in a.comparison["series"].values())


def test_half_car_iso_road() -> None:
    form = {"model": "half", "preset": "service_vehicle_half", "road_type": "iso8608", "road_class": "C",
            "seed": "3", "speed": "54", "duration": "3", "point": "0.5",
            "ms": "515.45", "iy": "1238.37", "muf": "23.61", "mur": "28", "kf": "12.394", "kr": "14.662",
            "cf": "0.6927", "cr": "0.8176", "ktf": "181.8188", "ktr": "181.8188", "ctf": "138", "ctr": "138",
            "lf": "1.25", "lr": "1.25",
            "controllers": ["lqr"]}
    a = analyze(parse_scenario(form))
    v = a.panel.values
    assert v["vehicle"] == "HalfCarParams" and v["body_point_m_ahead_of_cg"] == 0.5
    names = [m["name"] for m in v["modes"]]
    assert len(names) == 4 and "pitch" in names
    assert len(a.transmissibility["inputs"]["heave"]["wheels"]) == 2
    assert np.all(np.isfinite(a.comparison["series"]["lqr"]["weighted_acceleration"]))


def test_a_controller_that_cannot_be_built_is_left_out_with_its_reason(monkeypatch: pytest.MonkeyPatch) -> None:
    ev = importlib.import_module("suspension_env.evaluation.evaluate")

    real = ev.make_policy

    def failing_lqr(spec: str, env: object, speed: float | None = None, task: object = None) -> object:
        if spec == "lqr":
            raise ValueError("LQR design: no can do")
        return real(spec, env, speed, task)

    monkeypatch.setattr(ev, "make_policy", failing_lqr)
    a = analyze(parse_scenario(quarter_form(controllers=["lqr", "skyhook"])))
    assert [r["policy"] for r in a.comparison["rows"]] == ["passive", "skyhook"]
    assert "lqr not shown: LQR design: no can do" in a.notes


def test_iso_road_panel_and_passive_episode_are_one_run() -> None:
    # the panel drives the env's own road of the seeded episode from the env's start, after its warm-up:
    # the passive row of the comparison (the env's fast path) and the panel (simulate) must agree
    for speed in ("10", "72"):
        a = analyze(parse_scenario(quarter_form(road_type="iso8608", road_class="C", seed="5", speed=speed,
                                                duration="3", controllers=["skyhook"])))
        passive = a.comparison["rows"][0]
        assert passive["policy"] == "passive"
        assert passive["weighted_rms_mean"] == pytest.approx(a.panel.values["weighted_rms_m_s2"], rel=1e-6)
        assert passive["max_travel_mean"] == pytest.approx(a.panel.values["max_stroke_mm"] / 1e3, rel=1e-6)
        # the fade-in (10 m, the rear wheel starting 1 m into it) has passed before measuring starts
        assert float(speed) / 3.6 * (a.settle - 2.0) == pytest.approx(9.0, abs=float(speed) / 3.6 * 0.01)


def test_warnings_for_runs_outside_the_model() -> None:
    never = analyze(parse_scenario(quarter_form(speed="1", duration="1")))
    assert any("never reaches the road event" in n for n in never.notes)
    wild = analyze(parse_scenario(quarter_form(height="400", length="1", speed="90")))
    assert any("beyond any real suspension travel" in n for n in wild.notes)
