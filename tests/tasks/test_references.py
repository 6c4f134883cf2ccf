"""The shipped tuned references: which task an env is, what each file holds, and that it builds."""

from __future__ import annotations

import pytest

from suspension_env.envs.config import env_config
from suspension_env.evaluation.policies import pretrained_observation
from suspension_env.tasks import TASKS, check_not_heldout, get_task
from suspension_env.tasks.references import reference, reference_env, references_dir, shipped_references, task_of_config


def test_tasks_that_differ_only_in_what_is_observed_are_told_apart_by_the_observation():
    assert task_of_config(env_config("quarter_class_c")).id == "quarter_class_c-v1"
    assert task_of_config(env_config("quarter_preview")).id == "quarter_preview-v1"
    # the state observation of the class C car is still that task (a controller observes what it needs) ...
    assert task_of_config(env_config("quarter_class_c_state")).id == "quarter_class_c-v1"
    # ... and any preview makes it the preview task
    assert task_of_config(env_config("quarter_class_c", observation={"preview": [0.5]})).id == "quarter_preview-v1"
    # another cost or road is no task
    assert task_of_config(env_config("quarter_class_c", reward={"travel": 9.0})) is None
    assert task_of_config(env_config("quarter_class_c", road={"classes": ["D"]})) is None


def test_a_pretrained_model_observes_what_its_card_says_it_was_trained_on():
    sensors = env_config("quarter_class_c").observation
    assert pretrained_observation("quarter_active_state", sensors)["mode"] == "state"
    assert pretrained_observation("quarter_active", sensors) is None


@pytest.mark.parametrize("path", sorted(references_dir().glob("*.yaml")), ids=lambda p: p.stem)
def test_every_shipped_reference_file_is_for_its_frozen_task_and_builds(path):
    task = TASKS[path.stem]
    refs = shipped_references(task)
    assert refs, f"{path.name} ships no reference"
    import yaml

    data = yaml.safe_load(path.read_text())
    assert data["config_sha256"] == task.config_sha256  # tuned on the frozen definition
    known = {n for names in task.references.values() for n in names}
    for name, rec in refs.items():
        assert name in known, f"{name} is not a reference of {task.id}"
        seeds = rec["tuning_episodes"]
        check_not_heldout(f"{path.name} {name}", seeds["first_seed"], seeds["episodes"])  # never held-out
        assert f"--task {task.id} --controller {name} " in rec["command"]
        if not rec.get("inherited"):
            assert rec["tuning_return"] >= rec["textbook_return"]  # trial 0 is the textbook design
        else:  # built around a tuned base, searching nothing itself
            assert rec["trials"] == 0
        env = reference_env(task, name, num_envs=2)
        ctrl = reference(task, name, env)
        assert ctrl.name == name
        env.close()


def test_get_task_still_takes_a_bare_name():
    assert get_task("quarter_severe").id == "quarter_severe-v1"
