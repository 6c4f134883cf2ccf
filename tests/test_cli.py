"""The command line as a user types it."""

import csv
import json

import pytest

from suspension_env.cli import main


def test_analyze_prints_the_results_panel(capsys):
    assert main(["analyze", "--vehicle", "sedan_quarter"]) == 0
    out = capsys.readouterr().out
    for label in ("Body frequency", "Wheel-hop frequency", "Damping ratio", "Response type", "Overshoot",
                  "Settling time", "Weighted accel. aw", "Max stroke", "Min contact force"):
        assert label in out
    # the 2-DOF body frequency of the sedan is 1.17 Hz (damped eigenvalue modulus), not the page's 2.1 Hz
    assert "1.166 Hz" in out


def test_analyze_json_and_plot(tmp_path, capsys):
    png = tmp_path / "a.png"
    assert main(["analyze", "--vehicle", "sedan_quarter", "--json", "--plot", str(png),
                 "--set", "ks=18000", "--speed", "20"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["speed_m_s"] == pytest.approx(20 / 3.6)
    assert data["approximations"]["body_sqrt_ks_over_ms"] == pytest.approx((18000 / 350) ** 0.5 / 6.283185307, rel=1e-6)
    assert png.stat().st_size > 10_000


def test_simulate_writes_csv(tmp_path):
    path = tmp_path / "run.csv"
    assert main(["simulate", "--vehicle", "service_vehicle_half", "--height", "150", "--length", "1.2",
                 "--start", "10", "--speed", "20", "--duration", "1", "--csv", str(path)]) == 0
    rows = list(csv.reader(open(path)))
    assert "tire_force_rear_N" in rows[0] and len(rows) == 1 + 1001


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["analyze", "--vehicle", "nope"], "valid presets"),
        (["analyze", "--set", "kss=1"], "valid fields"),
        (["analyze", "--set", "ks=-5"], "ks"),
        (["analyze", "--speed", "0"], "--speed"),
        (["analyze", "--road", "sine"], "--wavelength"),
        (["analyze", "--road", "iso8608", "--road-class", "Z"], "road_class"),
    ],
)
def test_bad_input_names_what_is_wrong(argv, needle, capsys):
    assert main(argv) == 2
    assert needle in capsys.readouterr().err


def test_unknown_flag_is_rejected(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["analyze", "--sped", "20"])
    assert exc.value.code == 2
    assert "--sped" in capsys.readouterr().err


def test_analyze_full_car(tmp_path, capsys):
    png = tmp_path / "full.png"
    assert main(["analyze", "--vehicle", "sedan_full", "--side", "left", "--height", "80", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    for mode in ("bounce", "pitch", "roll", "front axle hop", "front axle tramp", "rear axle hop", "rear axle tramp"):
        assert f"\n{mode} " in out
    for label in ("Peak roll angle", "Per corner", "front_left", "rear_right", "under the left wheels"):
        assert label in out
    assert png.stat().st_size > 10_000


def test_analyze_full_car_json_per_corner(capsys):
    assert main(["analyze", "--vehicle", "sedan_full", "--road", "half_sine_bump", "--side", "right", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["modes"]) == 7
    assert data["corners"] == ["front_left", "front_right", "rear_left", "rear_right"]
    stroke = data["max_stroke_per_corner_mm"]
    assert stroke[1] > stroke[0] and stroke[3] > stroke[2]  # the event is under the right wheels
    assert data["max_roll_deg"] > 0 and data["max_roll_rate_deg_s"] > 0


@pytest.mark.parametrize("road", ["bump", "half_sine_bump", "cosine-bump", "cosine_bump", "step", "pothole"])
def test_cli_road_names_come_from_the_registry(road, capsys):
    assert main(["analyze", "--vehicle", "sedan_quarter", "--road", road, "--duration", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["max_stroke_mm"] > 1.0


def test_help_names_the_units(capsys):
    with pytest.raises(SystemExit):
        main(["analyze", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for needle in ("km/h", "in mm", "sedan_full", "--side", "half_sine_bump"):
        assert needle in text


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["analyze", "--side", "left"], "--side left needs a vehicle with left and right wheel tracks"),
        (["analyze", "--vehicle", "sedan_full", "--road", "iso8608", "--side", "left"], "applies to event roads"),
        (["analyze", "--vehicle", "sedan_full", "--point-y", "1.0"], "point"),
    ],
)
def test_side_and_point_errors(argv, needle, capsys):
    assert main(argv) == 2
    assert needle in capsys.readouterr().err


def test_every_subcommands_help_prints_its_percent_signs_once():
    """argparse formats only help strings with ``%``; a description's ``%%`` would print as ``%%``."""
    import argparse

    from suspension_env.cli import build_parser

    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert len(sub.choices) >= 8
    for name, p in sub.choices.items():
        assert "%%" not in p.format_help(), name
    assert "paired 95 % intervals" in " ".join(sub.choices["benchmark"].format_help().split())
