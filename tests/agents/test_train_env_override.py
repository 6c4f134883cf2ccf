"""``train_env`` in a training config: env config keys merged over ``env`` for the training envs only.

The evaluation envs (periodic and final) keep ``env``; a bad override is an error naming ``train_env`` and the
key before anything is built; the task of a bank-road env is the task of its FFT-road env
(``task_of_config`` sees through ``road.synthesis``)."""

from __future__ import annotations

import pytest
import yaml
from suspension_env.agents.config import merged_env, train_config
from suspension_env.agents.factory import env_kwargs, make_env

from suspension_env.envs.config import env_config
from suspension_env.tasks.references import check_task_env, task_of_config

BANK = {"road": {"synthesis": "bank"}}
ENV = {"config": "quarter_class_c", "episode_duration": 0.2, "warmup": 0.0}  # 20 control steps of 10 ms


def config(**keys):
    return train_config({"algorithm": "FastPPO", "env": dict(ENV), "num_envs": 4, "timesteps": 160,
                         "hyperparameters": {"n_steps": 20, "batch_size": 40, "n_epochs": 1}, "net_arch": [8],
                         "eval": {"frequency": 80, "episodes": 2, "final_episodes": 0}, "checkpoint_frequency": 80,
                         **keys})


def native(vec):
    """The native vector env under the normalization and the adapter."""
    return vec.venv.venv


def test_merge_is_key_by_key_in_a_section():
    env = {"config": "quarter_class_c", "road": {"classes": ["C"], "speed_range": [20.0, 20.0]}}
    merged = merged_env(env, BANK)
    assert merged == {"config": "quarter_class_c",
                      "road": {"classes": ["C"], "speed_range": [20.0, 20.0], "synthesis": "bank"}}
    assert env["road"] == {"classes": ["C"], "speed_range": [20.0, 20.0]}  # env itself is left alone
    assert merged_env(env, {"warmup": 0.5})["warmup"] == 0.5
    assert merged_env(env, {}) == env


def test_the_training_envs_take_the_override_the_evaluation_envs_do_not():
    cfg = config(train_env=BANK)
    assert env_kwargs(cfg, training=True) == {**ENV, **BANK}
    assert env_kwargs(cfg, training=False) == ENV
    train, evaluation = make_env(cfg, 4, 0, training=True), make_env(cfg, 2, 10_000, training=False)
    try:
        assert native(train).config.road.synthesis == "bank"
        assert native(evaluation).config.road.synthesis == "fft"
        # the evaluation env is the one a config without train_env builds
        plain = make_env(config(), 2, 10_000, training=False)
        assert native(evaluation).config == native(plain).config
        plain.close()
    finally:
        train.close()
        evaluation.close()


@pytest.mark.parametrize(("train_env", "error", "words"), [
    ("bank", ValueError, ["train_env must be a mapping"]),  # train_config reports a TypeError as a ValueError
    ({"raod": {"synthesis": "bank"}}, ValueError, ["train_env", "'raod'", "road"]),
    ({"observation": {"mode": "state"}}, ValueError, ["train_env.observation", "observes"]),
    ({"road": {"synthesis": "fast"}}, ValueError, ["train_env", "road.synthesis", "fast"]),
    ({"road": "bank"}, ValueError, ["train_env", "road must be a mapping"]),
    ({"warmup": -1.0}, ValueError, ["train_env", "warmup"]),
])
def test_a_bad_override_names_train_env_and_the_key(train_env, error, words):
    with pytest.raises(error) as info:
        config(train_env=train_env)
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_an_error_of_env_itself_names_env():
    with pytest.raises(ValueError, match=r"^env: .*warmup"):
        config(env={**ENV, "warmup": -1.0}, train_env=BANK)


def test_the_rllib_engine_refuses_it():
    with pytest.raises(ValueError, match="train_env is an SB3 option"):
        train_config({"algorithm": "rllib_ppo", "env": dict(ENV), "train_env": BANK})


def test_task_of_config_sees_through_the_road_synthesis():
    for name, task in (("quarter_class_c", "quarter_class_c-v1"), ("quarter_severe", "quarter_severe-v1")):
        assert task_of_config(env_config(name, road={"synthesis": "bank"})).id == task
        assert task_of_config(env_config(name)).id == task
    # the rest of the road still tells tasks apart
    assert task_of_config(env_config("quarter_class_c", road={"synthesis": "bank", "classes": ["D"]})) is None


def test_check_task_env_takes_a_bank_road_env():
    import gymnasium as gym

    env = gym.make("suspension_env/QuarterCar-v0", config="quarter_class_c", road={"synthesis": "bank"})
    try:
        assert check_task_env("quarter_class_c", env).id == "quarter_class_c-v1"
    finally:
        env.close()


def test_a_run_records_the_override_and_trains(tmp_path):
    """A short FastPPO run with bank roads for training: it completes, its config.yaml records train_env (and
    env unchanged), and its best model was chosen on FFT-road evaluation episodes."""
    from suspension_env.agents.run import train

    res = train(config(train_env=BANK), run_dir=tmp_path / "run", progress_bar=False, evaluate_at_end=False)
    assert res.status == "completed" and res.timesteps == 160
    saved = yaml.safe_load((tmp_path / "run" / "config.yaml").read_text())
    assert saved["train_env"] == BANK and saved["env"] == ENV
    assert (tmp_path / "run" / "best" / "best_model.zip").is_file()
