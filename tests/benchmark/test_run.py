"""The benchmark command on a short exploration sample: files, the protocol flag, passive at 0, input errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from suspension_env.benchmark import shipped_references
from suspension_env.benchmark.run import benchmark, parse_policy
from suspension_env.cli import main


def test_passive_scores_exactly_zero_and_the_files_are_written(tmp_path, capsys):
    out = tmp_path / "bench"
    assert main(["benchmark", "--policy", "passive", "--tasks", "quarter_semi_active", "--episodes", "2", "--seed",
                 "4000", "--out", str(out), "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "exploration" in printed and "quarter_semi_active-v1" in printed
    data = json.loads((out / "benchmark.json").read_text())
    task = data["tasks"]["quarter_semi_active-v1"]
    assert task["score"] == 0.0 and task["score_ci"] == [0.0, 0.0]
    assert task["protocol"].startswith("exploration")
    shipped = shipped_references("quarter_semi_active")
    assert task["references_tuned"] == {r: r in shipped for r in task["references"]}
    assert data["references_tuned"] == all(task["references_tuned"].values())
    assert task["reference"] in task["references"] and task["reference_return_mean"] == max(task["references"].values())
    assert len(task["runs"]["passive"]["returns"]) == 2
    assert (out / "benchmark.md").is_file() and (out / "benchmark.png").stat().st_size > 1000


def test_a_reference_given_as_the_policy_is_rolled_out_once_and_two_seeds_aggregate():
    data = benchmark("skyhook,passive", tasks=["quarter_semi_active"], episodes=2, seed=4100)
    task = data["tasks"]["quarter_semi_active-v1"]
    assert set(task["runs"]) == {"skyhook", "passive"}
    sky = task["runs"]["skyhook"]["return_mean"]
    assert sky == pytest.approx(task["references"]["skyhook"])
    assert task["score"] == pytest.approx(np.mean([task["runs"]["skyhook"]["score"], 0.0]))


def test_policy_mappings_name_what_is_wrong():
    tasks = ["quarter_severe-v1", "half_class_c-v1"]
    assert parse_policy("lqr", tasks) == {t: ["lqr"] for t in tasks}
    assert parse_policy("quarter_severe=lqr+skyhook;half_class_c=lqr_wheelbase", tasks) == {
        "quarter_severe-v1": ["lqr", "skyhook"], "half_class_c-v1": ["lqr_wheelbase"]}
    with pytest.raises(ValueError, match=r"no policy given for task\(s\) \['half_class_c-v1'\]"):
        parse_policy("quarter_severe=lqr", tasks)
    with pytest.raises(ValueError, match="unknown task 'quarter_rally'"):
        parse_policy("quarter_rally=lqr;quarter_severe=lqr", tasks)
    with pytest.raises(ValueError, match="--policy must name a policy"):
        parse_policy(" ", tasks)


@pytest.mark.parametrize(("base", "task", "want"), [
    (None, "half_class_c", "no_preview"), ("lqr", "half_class_c", "no_preview"),
    ("lqr_wheelbase", "half_class_c", "memory"), ("lqr_preview", "quarter_class_c", "preview"),
    (None, "quarter_preview", "preview"),
])
def test_a_residual_model_is_in_its_bases_information_class(tmp_path, base, task, want):
    """A residual on the wheelbase LQR remembers the front wheels' road (memory); one on the preview LQR reads
    the road ahead (preview); a plain model on a task without preview has neither."""
    from suspension_env.benchmark.run import information_of
    from suspension_env.controllers.residual import save_base
    from suspension_env.tasks import get_task

    model = tmp_path / "model.zip"
    model.write_bytes(b"")
    if base is not None:
        save_base(model, base)
    assert information_of(str(model), get_task(task)) == want


def test_no_progress_bar_is_drawn_when_stderr_is_not_a_terminal(capsys):
    # without --no-progress: pytest's captured stderr is not a terminal, as a redirected log is not
    assert main(["benchmark", "--policy", "passive", "--tasks", "quarter_semi_active", "--episodes", "2", "--seed",
                 "4000"]) == 0
    err = capsys.readouterr().err
    assert "\r" not in err and "step" not in err
