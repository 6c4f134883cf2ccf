"""Issue 14: command-line flags are refused up front, by flag name, with exit code 2 and no traceback."""

import subprocess
import sys
import time
from pathlib import Path

import pytest

from suspension_env.cli import main
from suspension_env.models import load_vehicle

ROOT = Path(__file__).resolve().parents[2]


def exit_code(argv):
    """``main(argv)``'s exit code: its return value, or argparse's ``SystemExit`` code."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def refused(argv, capsys, *needles, seconds=1.0):
    t0 = time.perf_counter()
    code = exit_code(argv)
    elapsed = time.perf_counter() - t0
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in err, err
    assert elapsed < seconds, f"refused after {elapsed:.2f} s"
    return err


# ---- sizes and speeds -----------------------------------------------------------------------------------
@pytest.mark.parametrize(("argv", "samples"), [
    (["--duration", "1e6"], "1,000,000,001"),  # 1e6 s / 1 ms + 1
    (["--duration", "1e4"], "10,000,001"),
    (["--dt", "0.0001"], "40,000,001"),  # 4 s / 0.1 us + 1
])
@pytest.mark.parametrize("command", [["analyze"], ["simulate", "--csv", "{tmp}/run.csv"]])
def test_run_sizes_are_bounded(command, argv, samples, capsys, tmp_path):
    cmd = [c.format(tmp=tmp_path) for c in command]
    refused([*cmd, *argv], capsys, "--duration", "--dt", f"= {samples} samples", "GB > the 1 GB bound")


def test_dt_beyond_the_wk_rate(capsys):
    refused(["analyze", "--dt", "10"], capsys, "--dt", "3.846 ms", "260 Hz")


@pytest.mark.parametrize("speed", ["400", "0", "nan"])
def test_analyze_speed(speed, capsys):
    refused(["analyze", "--speed", speed], capsys, "--speed", "300 km/h")


def test_evaluate_speed_in_kmh(capsys):
    refused(["evaluate", "--speed", "100000"], capsys, "--speed", "300 km/h")


@pytest.mark.parametrize("episodes", ["100000000", "100000"])
def test_evaluate_episodes(episodes, capsys, tmp_path):  # issue 28: the documented maximum, 10 000
    refused(["evaluate", "--episodes", episodes, "--out", str(tmp_path), "--no-progress"], capsys,
            "--episodes", "1-10000")


def test_negative_road_seed(capsys):
    refused(["analyze", "--road", "iso8608", "--seed", "-1"], capsys, "--seed", ">= 0")


# ---- the seat: the env's rule -------------------------------------------------------------------------------
def test_point_outside_the_half_car_axles(capsys):
    p = load_vehicle("service_vehicle_half")
    refused(["analyze", "--vehicle", "service_vehicle_half", "--point", "10"], capsys,
            "point", f"[{-p.lr:g}, {p.lf:g}]", "got (10, 0)")


def test_point_off_the_quarter_car_corner(capsys):
    refused(["analyze", "--point", "0.3"], capsys, "point", "quarter car", "[0, 0]")


# ---- output paths: a missing folder is an error, not a new folder --------------------------------------------
@pytest.mark.parametrize(("argv", "flag"), [
    (["analyze", "--plot", "{missing}/a.png"], "--plot"),
    (["simulate", "--csv", "{missing}/run.csv"], "--csv"),
    (["evaluate", "--out", "{missing}/out", "--no-progress"], "--out"),
    (["evaluate", "--episodes", "1", "--out", "{tmp}/out", "--no-progress", "--video", "{missing}/v"], "--video"),
    (["demo", "--out", "{missing}/demo"], "--out"),
])
def test_missing_output_folders_are_not_created(argv, flag, capsys, tmp_path):
    missing = tmp_path / "no" / "such"
    if flag == "--video":
        pytest.importorskip("moviepy")
    args = [a.format(missing=missing, tmp=tmp_path) for a in argv]
    refused(args, capsys, flag, str(missing), "does not exist")
    assert not missing.exists() and not missing.parent.exists()
    assert not (tmp_path / "out").exists()  # nothing was evaluated


def test_output_file_that_is_a_folder(capsys, tmp_path):
    refused(["simulate", "--csv", str(tmp_path)], capsys, "--csv", "folder", str(tmp_path))


def test_output_file_in_an_existing_folder_is_written(tmp_path):
    path = tmp_path / "run.csv"
    assert main(["simulate", "--duration", "0.2", "--csv", str(path)]) == 0
    assert len(path.read_text().splitlines()) == 1 + 201  # header, 0.2 s / 1 ms + 1 samples


# ---- YAML files --------------------------------------------------------------------------------------------
BAD_YAML = {
    "malformed.yaml": ("road: {kind: iso8608\nwarmup: 1\n", "line 2"),
    "tagged.yaml": ("road: !!python/object:os.system {}\n", "line 1"),
    "unclosed.yaml": ("warmup: [1, 2\n", "line 2"),
}


@pytest.mark.parametrize("name", sorted(BAD_YAML))
def test_evaluate_env_yaml_errors_name_the_file_and_line(name, capsys, tmp_path):
    text, line = BAD_YAML[name]
    path = tmp_path / name
    path.write_text(text)
    refused(["evaluate", "--env", str(path), "--out", str(tmp_path / "out"), "--no-progress"], capsys,
            "--env", str(path), "not valid YAML", line)


def test_yaml_that_is_not_a_mapping(capsys, tmp_path):
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    refused(["evaluate", "--env", str(path), "--no-progress"], capsys, str(path), "must hold a mapping", "list")


def test_yaml_with_a_wrong_type_is_an_error_not_a_traceback(capsys, tmp_path):
    path = tmp_path / "typed.yaml"
    path.write_text("control_period: fast\n")
    refused(["evaluate", "--env", str(path), "--no-progress"], capsys, "--env", "control_period",
            "finite number > 0, got str")


@pytest.mark.parametrize("name", sorted(BAD_YAML))
def test_train_config_yaml_errors_name_the_file(name, tmp_path):
    pytest.importorskip("stable_baselines3")
    text, line = BAD_YAML[name]
    path = tmp_path / name
    path.write_text(text)
    proc = subprocess.run([sys.executable, str(ROOT / "train.py"), "--config", str(path)], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert str(path) in proc.stderr and "not valid YAML" in proc.stderr and line in proc.stderr
