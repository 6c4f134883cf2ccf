"""No training config may evaluate, select or tune on a task's held-out episodes (issue 24's protocol)."""

from __future__ import annotations

import pytest

pytest.importorskip("stable_baselines3")

from suspension_env.agents.config import train_config  # noqa: E402


def test_a_periodic_evaluation_on_held_out_seeds_is_refused_by_task():
    # quarter_severe-v1 holds seeds 9 003 000 .. 9 003 031; 8 periodic episodes from 9 002 995 reach 9 003 002
    with pytest.raises(ValueError, match=r"eval\.seed: seeds 9002995\.\.9003002 .*quarter_severe-v1"):
        train_config({"eval": {"seed": 9_002_995, "episodes": 8}})
    train_config({"eval": {"seed": 9_002_900, "episodes": 8}})  # 9 002 900 .. 9 002 907: between two tasks


def test_a_final_evaluation_on_held_out_seeds_is_refused_unless_it_has_no_episodes():
    with pytest.raises(ValueError, match=r"eval\.final_seed: .*half_class_c-v1"):
        train_config({"eval": {"final_seed": 9_004_000, "final_episodes": 4}})
    train_config({"eval": {"final_seed": 9_004_000, "final_episodes": 0}})


def test_every_shipped_train_config_stays_out_of_the_held_out_block():
    from suspension_env.agents.config import CONFIG_DIR

    for path in sorted(CONFIG_DIR.glob("*.yaml")):
        train_config(path)  # raises, naming the task, if a shipped config reached into one
