"""The generated leaderboard on a short exploration sample: who is on it, what scores 100, the files."""

from __future__ import annotations

import json

import pytest

from suspension_env.benchmark.leaderboard import families, leaderboard, task_card
from suspension_env.cli import main
from suspension_env.tasks import get_task


def test_each_shipped_family_is_listed_under_the_task_its_card_trained_on():
    # two families on one task: a name's seed suffix groups it, a name that only starts like another does not
    assert families(get_task("quarter_severe")) == {
        "quarter_severe": ["pretrained:quarter_severe", "pretrained:quarter_severe_seed1",
                           "pretrained:quarter_severe_seed2"],
        "quarter_severe_dagger": ["pretrained:quarter_severe_dagger", "pretrained:quarter_severe_dagger_seed1",
                                  "pretrained:quarter_severe_dagger_seed2"]}
    assert set(families(get_task("quarter_course"))) == {"quarter_course", "quarter_course_dagger"}
    quarter = families(get_task("quarter_class_c"))
    # the state-observation models are the class C task too: the observation is the policy's, the task its dynamics
    assert {"quarter_active", "quarter_active_state", "quarter_active_dagger", "quarter_active_state_dagger"} <= set(quarter)
    assert "quarter_preview" in families(get_task("quarter_preview"))
    assert "quarter_preview" not in quarter
    # the half and the full car: their cards name the config, the env adds its own default weights; a state
    # observation (the wheelbase residuals') is the same task
    assert families(get_task("half_class_c")) == {
        "half_active": ["pretrained:half_active", "pretrained:half_active_seed1", "pretrained:half_active_seed2"],
        "half_class_c_wheelbase": ["pretrained:half_class_c_wheelbase", "pretrained:half_class_c_wheelbase_seed1",
                                   "pretrained:half_class_c_wheelbase_seed2"]}
    full = families(get_task("full_class_c"))
    assert set(full) == {"full_active", "full_class_c_wheelbase"}
    assert full["full_active"] == ["pretrained:full_active", "pretrained:full_active_seed1",
                                   "pretrained:full_active_seed2"]


def test_the_best_reference_of_a_class_scores_100_and_a_family_averages_its_runs(tmp_path, capsys):
    out = tmp_path / "board"
    # quarter_semi_active: no MPC among its references, so the sample is quick
    assert main(["benchmark", "--leaderboard", "--tasks", "quarter_semi_active", "--episodes", "2", "--seed", "4200",
                 "--out", str(out), "--no-progress"]) == 0
    data = json.loads((out / "leaderboard.json").read_text())
    board = data["tasks"]["quarter_semi_active-v1"]
    entries = {e["name"]: e for e in board["entries"]}
    refs = [e for e in board["entries"] if e["kind"].startswith("reference")]
    bar = max(refs, key=lambda e: e["return_mean"])
    assert bar["score"] == pytest.approx(100.0) and all(e["bar"] == bar["name"] for e in refs)
    fam = entries["quarter_semi_active"]
    assert fam["runs"] == 3 and fam["score"] == pytest.approx(sum(fam["run_scores"]) / 3)
    assert "passive" not in entries
    printed = capsys.readouterr().out
    assert "| quarter_semi_active | learned (PPO, DAgger of lookahead) |" in printed  # its card: imitation: lookahead
    cards = (out / "tasks.md").read_text()
    assert "### quarter_semi_active-v1" in cards and "held-out episodes | 32, seeds 9002000-9002031" in cards
    assert (out / "leaderboard.png").stat().st_size > 1000


def test_leaderboard_or_policy_not_both(capsys):
    assert main(["benchmark", "--leaderboard", "--policy", "lqr"]) == 2
    assert "give --policy P" in capsys.readouterr().err
    assert main(["benchmark"]) == 2


def test_a_task_card_reads_its_definition():
    card = task_card(get_task("quarter_semi_active"))
    assert "semi-active damper, 300-5000 N s/m" in card and "seeds 9002000-9002031" in card
    assert leaderboard is not None
