"""The task suite v1: frozen definitions, disjoint held-out seeds, and the guard that refuses them elsewhere."""

from __future__ import annotations

import hashlib

import gymnasium as gym
import pytest

from suspension_env.controllers import CONTROLLERS
from suspension_env.envs.config import CONFIG_DIR
from suspension_env.tasks import HELDOUT_BLOCK, SUITE_V1, TASKS, check_not_heldout, get_task
from suspension_env.tasks.registry import check_suite
from suspension_env.tasks.spec import TaskSpec


@pytest.mark.parametrize("task", SUITE_V1, ids=lambda t: t.id)
def test_a_task_is_frozen_to_its_env_config_bytes(task):
    """Editing a task's env config changes the task: it must then get a new version, not keep v1's name."""
    data = (CONFIG_DIR / f"{task.env_config}.yaml").read_bytes()
    assert hashlib.sha256(data).hexdigest() == task.config_sha256, (
        f"configs/envs/{task.env_config}.yaml changed: {task.id} is frozen; register {task.name}-v{task.version + 1}")


@pytest.mark.parametrize("task", SUITE_V1, ids=lambda t: t.id)
def test_a_task_builds_its_env_and_names_known_references(task):
    env = gym.make(task.env_id, config=task.env_config)
    env.reset(seed=task.heldout_seed)
    env.close()
    assert task.episodes >= 32
    for names in task.references.values():
        assert set(names) <= set(CONTROLLERS)


def test_the_suite_lists_the_issues_tasks_and_their_held_out_seeds_are_disjoint():
    assert {t.name for t in SUITE_V1} == {"quarter_class_c", "quarter_preview", "quarter_semi_active", "quarter_severe",
                                          "quarter_course", "half_class_c", "full_class_c"}
    seeds = [s for t in SUITE_V1 for s in t.heldout]
    assert len(seeds) == len(set(seeds)) == 7 * 32
    assert all(s in HELDOUT_BLOCK for s in seeds)


def test_check_not_heldout_refuses_a_range_that_touches_a_task_by_name():
    # quarter_class_c-v1 holds 9 000 000 .. 9 000 031
    check_not_heldout("eval.seed", 8_999_990, 10)  # 8 999 990 .. 8 999 999: just below
    check_not_heldout("eval.seed", 9_000_032, 968)  # between the first two tasks' ranges
    with pytest.raises(ValueError, match=r"eval\.seed: seeds 8999990\.\.9000000 .*quarter_class_c-v1"):
        check_not_heldout("eval.seed", 8_999_990, 11)
    with pytest.raises(ValueError, match=r"quarter_severe-v1 \(seeds 9003000\.\.9003031\)"):
        check_not_heldout("eval.final_seed", 9_003_031, 1)


def test_a_bare_name_is_the_newest_version_and_an_unknown_one_lists_the_tasks():
    assert get_task("quarter_severe") is TASKS["quarter_severe-v1"]
    with pytest.raises(ValueError, match="unknown task 'quarter_rally'.*quarter_severe-v1"):
        get_task("quarter_rally")
    with pytest.raises(TypeError, match="task must be a task name"):
        get_task(3)


def test_scores_of_a_class_count_the_references_of_every_class_that_knows_less():
    half = get_task("half_class_c")
    assert half.reference_names("memory")[-1] == "lqr_wheelbase"
    assert "lqr_wheelbase" not in half.reference_names("no_preview")
    assert set(get_task("quarter_preview").reference_names("preview")) >= {"lqr", "lqr_preview", "mpc_rt"}


def test_the_suite_check_refuses_overlaps_and_short_protocols():
    base = SUITE_V1[0]
    twin = TaskSpec("other", 1, base.env_id, base.env_config, base.config_sha256, 32, base.heldout_seed + 31,
                    "no_preview", "x")
    with pytest.raises(ValueError, match="overlap"):
        check_suite((base, twin))
    short = TaskSpec("short", 1, base.env_id, base.env_config, base.config_sha256, 8, 9_500_000, "no_preview", "x")
    with pytest.raises(ValueError, match="at least 32 episodes"):
        check_suite((short,))


def test_the_course_tasks_heldout_layouts_were_never_trained_on():
    # the course is drawn per episode seed: two held-out episodes have different courses, and a training env (a
    # 128-bit seed) another again
    task = TASKS["quarter_course-v1"]
    env = gym.make(task.env_id, config=task.env_config)
    layouts = [repr(env.reset(seed=s)[1]["road_events"]) for s in (task.heldout_seed, task.heldout_seed + 1, 2**127 + 5)]
    env.close()
    assert len(set(layouts)) == 3
