"""The evaluation tool: statistics by hand, same scenarios for every policy, the CLI's files and errors."""

from __future__ import annotations

import argparse
import csv
import json
import math

import gymnasium as gym
import numpy as np
import pytest
import yaml

import suspension_env  # noqa: F401
from suspension_env.cli import main
from suspension_env.controllers import Passive
from suspension_env.evaluation import RolloutResult, columns, confidence_interval, evaluate, rollout, summarize
from suspension_env.evaluation.cli import add_evaluate_parser

QC = "suspension_env/QuarterCar-v0"
SHORT = {"warmup": 0.2, "episode_duration": 0.5}


def test_confidence_interval_by_hand():
    # x = 1..4: mean 2.5, s = sqrt(5/3), sem = s/2, t(0.975, 3) = 3.182446 (tables)
    mean, lo, hi = confidence_interval([1.0, 2.0, 3.0, 4.0])
    half = 3.182446 * math.sqrt(5 / 3) / 2
    assert mean == 2.5
    assert lo == pytest.approx(2.5 - half, rel=1e-6) and hi == pytest.approx(2.5 + half, rel=1e-6)
    m1, lo1, hi1 = confidence_interval([7.0])
    assert m1 == 7.0 and math.isnan(lo1) and math.isnan(hi1)


def _fake(aw, load, ret):
    m = [{"weighted_rms": a, "mtvv": 2 * a, "vdv": 3 * a, "rms_dynamic_tire_load_ratio": [lo], "max_travel": [0.03],
          "rms_travel": [0.01], "airborne_fraction": 0.0, "mean_actuator_power": 0.0}
         for a, lo in zip(aw, load, strict=True)]
    return RolloutResult(metrics=m, returns=np.asarray(ret, dtype=float), time=np.zeros(0))


def test_summary_changes_against_passive():
    rows = summarize({"passive": _fake([1.0, 1.2], [0.2, 0.2], [-100, -120]),
                      "better": _fake([0.8, 0.9], [0.1, 0.3], [-55, -55])})
    p, b = rows
    assert p["weighted_rms_change_pct"] == 0.0
    assert b["weighted_rms_mean"] == pytest.approx(0.85)
    assert b["weighted_rms_change_pct"] == pytest.approx(100 * (0.85 - 1.1) / 1.1)
    assert b["return_change_pct"] == pytest.approx(100 * (-55 + 110) / 110)  # a higher return is positive
    assert math.isnan(b["airborne_change_pct"])  # passive 0: no change defined
    assert list(p) == columns()


def test_episodes_are_the_same_whatever_the_batch_size():
    def run(n):
        env = gym.make_vec(QC, info_signals=True, num_envs=n, vectorization_mode="vector_entry_point", **SHORT)
        return [m["weighted_rms"] for m in rollout(env, Passive(env), 3, seed=5).metrics]

    np.testing.assert_allclose(run(1), run(3), rtol=1e-12)


def test_observation_mode_and_preview_do_not_change_the_episodes():
    # evaluate gives the LQRs a 'state' (+ preview) observation: the roads must stay the same
    def run(**kw):
        env = gym.make_vec(QC, info_signals=True, num_envs=2, vectorization_mode="vector_entry_point", **SHORT, **kw)
        return [m["weighted_rms"] for m in rollout(env, Passive(env), 2, seed=1).metrics]

    np.testing.assert_allclose(run(), run(observation={"mode": "state", "preview": [0.5, 1.0, 2.0]}), rtol=1e-12)


@pytest.fixture
def tiny_config(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump({"vehicle": "sedan_quarter", **SHORT}))
    return path


def test_evaluate_cli_writes_the_table(tiny_config, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["evaluate", "--env", str(tiny_config), "--policy", "skyhook,lqr,lqr_preview", "--episodes", "3",
                 "--num-envs", "2", "--seed", "4", "--road", "c", "--speed", "72", "--out", str(out), "--no-progress"])
    assert code == 0
    printed = capsys.readouterr().out
    assert "a_w RMS" in printed and "lqr_preview" in printed and "72 km/h" in printed
    with open(out / "evaluation.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["policy"] for r in rows] == ["passive", "skyhook", "lqr", "lqr_preview"]  # passive added first
    assert list(rows[0]) == columns()
    assert float(rows[0]["weighted_rms_change_pct"]) == 0.0
    assert all(r["episodes"] == "3" for r in rows)
    data = json.loads((out / "evaluation.json").read_text())
    assert data["options"] == {"road_class": "C", "speed": 20.0}
    assert len(data["episodes"]["lqr"]) == 3 and "weighted_rms" in data["episodes"]["lqr"][0]
    for name in ("time_histories.png", "psd.png", "metrics.png"):
        assert (out / name).stat().st_size > 1000


def test_evaluate_api_compares_on_the_same_episodes():
    ev = evaluate(QC, ["passive"], episodes=2, seed=0, env_kwargs=SHORT, progress=False)
    again = evaluate(QC, ["passive"], episodes=2, seed=0, env_kwargs=SHORT, progress=False)
    assert ev.row("passive")["weighted_rms_mean"] == again.row("passive")["weighted_rms_mean"]
    assert ev.files == {}


@pytest.mark.parametrize(("argv", "flag"), [
    (["--episodes", "0"], "--episodes"),
    (["--seed", "-1"], "--seed"),
    (["--road", "Z"], "--road"),
    (["--speed", "-5"], "--speed"),
    (["--speed", "fast"], "--speed"),
    (["--num-envs", "0"], "--num-envs"),
])
def test_bad_flag_values_are_argparse_errors_naming_the_flag(argv, flag, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["evaluate", *argv])
    assert exc.value.code == 2
    assert flag in capsys.readouterr().err


@pytest.mark.parametrize(("argv", "words"), [
    (["--policy", "skyhook,fuzzy"], ["--policy", "fuzzy", "lqr"]),
    (["--policy", "missing/model.zip"], ["--policy", "does not exist"]),
    (["--env", "no_such_env"], ["--env", "no_such_env"]),
])
def test_bad_policies_and_envs_are_clear_errors(argv, words, capsys, tmp_path):
    assert main(["evaluate", *argv, "--out", str(tmp_path), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert all(w in err for w in words)


def test_parser_wires_into_a_main_parser(capsys):
    parser = argparse.ArgumentParser()
    add_evaluate_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["evaluate", "--speed", "36"])
    assert args.speed == 36.0 and args.policy == "passive,skyhook,lqr" and callable(args.func)
    with pytest.raises(SystemExit):
        parser.parse_args(["evaluate", "--help"])
    assert "km/h" in capsys.readouterr().out


def test_sb3_model_zip_is_evaluated_like_a_baseline(tmp_path):
    sb3 = pytest.importorskip("stable_baselines3")
    env = gym.make(QC, **SHORT)
    model = sb3.PPO("MlpPolicy", env, n_steps=64, batch_size=64, seed=0, device="cpu")
    path = tmp_path / "ppo.zip"
    model.save(path)
    with pytest.warns(UserWarning, match="pickled"):
        ev = evaluate(QC, [str(path)], episodes=2, env_kwargs=SHORT, progress=False)
    assert [r["policy"] for r in ev.rows] == ["passive", "ppo"]
    assert math.isfinite(ev.row("ppo")["weighted_rms_mean"])


def test_two_models_with_one_name_get_their_folders_in_the_row_names(tmp_path):
    """A run's final/model.zip and best/model.zip can be compared in one call: the rows are told apart by the
    folders (as many as it takes)."""
    from suspension_env.evaluation.policies import policy_names

    specs = [str(tmp_path / "run" / "final" / "model.zip"), str(tmp_path / "run" / "best" / "model.zip"), "lqr"]
    assert policy_names(specs) == ["final/model", "best/model", "lqr"]
    deep = [str(tmp_path / "a" / "x" / "m.zip"), str(tmp_path / "b" / "x" / "m.zip")]
    assert policy_names(deep) == ["a/x/m", "b/x/m"]


def test_rotational_comfort_columns_follow_the_vehicle():
    """The We pitch and roll columns are printed for the cars that have those dofs; on identical left
    and right tracks the symmetric full car does not roll (a physical invariant), so its roll RMS is 0."""

    q = evaluate("quarter_class_c", ("passive",), episodes=1, seed=0, progress=False)
    assert "We" not in q.table() and math.isnan(q.rows[0]["roll_weighted_rms_mean"])
    f = evaluate("full_class_c", ("passive",), episodes=1, seed=0, env_kwargs={"road": {"tracks": "identical"}},
                 progress=False)
    assert "pitch We" in f.table() and "roll We" in f.table()
    assert f.rows[0]["roll_weighted_rms_mean"] < 1e-9 < f.rows[0]["pitch_weighted_rms_mean"]


def test_the_mpc_reports_its_solve_times_in_the_table_and_the_json(tmp_path):
    """A severe-road scenario with bump stops so that the MPC solves QPs; its timing is in the table and the JSON."""
    env = {"vehicle_overrides": {"bump_stops": {"compression": 0.03, "extension": 0.03, "stiffness": 2e5}},
           "road": {"kind": "iso8608", "classes": ["E"], "speed_range": [25.0, 25.0]}, "episode_duration": 1.0,
           "warmup": 0.2}
    ev = evaluate("suspension_env/QuarterCar-v0", ["passive", "lqr", "mpc"], episodes=2, seed=3, env_kwargs=env,
                  out_dir=tmp_path, plots=False, progress=False)
    t = ev.results["mpc"].extras["timing"]
    assert t["steps"] == 2 * 100 and t["solves"] > 0 and t["median_ms"] > 0
    assert "mpc: solve time per car and control period" in ev.table()
    assert json.loads((tmp_path / "evaluation.json").read_text())["timing"]["mpc"]["solves"] == t["solves"]
    assert "timing" not in ev.results["lqr"].extras
