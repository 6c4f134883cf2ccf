"""The RL Zoo (rl_zoo3) on the suspension envs: train, enjoy and -optimize run through the Zoo's own command
line, and every entry of configs/zoo/*.yml builds, through the Zoo's ExperimentManager, the model that
its configs/train counterpart builds through suspension_env.agents.factory."""

from __future__ import annotations

import argparse
import csv
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
ZOO = ROOT / "configs" / "zoo"
QUARTER = "suspension_env/QuarterCar-v0"
RUN_NAME = "suspension_env-QuarterCar-v0"  # the Zoo's folder name for the id: "/" becomes "-"
SHORT_ENV = {"config": "quarter_class_c", "episode_duration": 0.5, "warmup": 0.1}  # 50-step episodes
SHORT_ENV_ARGS = ["--env-kwargs", "config:'quarter_class_c'", "episode_duration:0.5", "warmup:0.1"]
ENV_IDS = ("suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0", "suspension_env/FullCar-v0")
PPO_ENV = {"suspension_env/QuarterCar-v0": "quarter_active", "suspension_env/HalfCar-v0": "half_active",
           "suspension_env/FullCar-v0": "full_active"}


def zoo(module: str, *args: str, timeout: float = 900) -> subprocess.CompletedProcess:  # against a hang only
    res = subprocess.run([sys.executable, "-m", f"rl_zoo3.{module}", "--gym-packages", "suspension_env", *args],
                         cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    assert res.returncode == 0, f"rl_zoo3.{module} exited {res.returncode}:\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}"
    return res


@pytest.fixture(scope="module")
def trained(tmp_path_factory) -> Path:
    """A Zoo log folder with one PPO run of 1024 steps (2 envs x 256 steps x 2 rollouts) on 50-step episodes; the
    Zoo's periodic evaluation at 1024 (every 512 steps of each env)."""
    log = tmp_path_factory.mktemp("zoo_logs")
    zoo("train", "--algo", "ppo", "--env", QUARTER, "--conf-file", "configs/zoo/ppo.yml", "-f", str(log),
        "-n", "1024", "--seed", "0", "--num-threads", "1", "--device", "cpu", "--eval-freq", "1024",
        "--eval-episodes", "1", *SHORT_ENV_ARGS, "--hyperparams", "n_envs:2", "n_steps:256", "batch_size:128")
    return log


def test_zoo_trains_ppo_into_its_log_folder(trained):
    from stable_baselines3 import PPO

    run = trained / "ppo" / f"{RUN_NAME}_1"
    model_zip = run / f"{RUN_NAME}.zip"
    assert model_zip.is_file(), sorted(p.name for p in run.iterdir())
    assert (run / "best_model.zip").is_file()  # the Zoo's periodic evaluation ran on our env
    assert (run / RUN_NAME / "vecnormalize.pkl").is_file()  # normalize: true
    model = PPO.load(model_zip, device="cpu")
    assert model.num_timesteps == 1024
    assert model.n_steps == 256 and model.n_envs == 2  # the --hyperparams overrides
    assert model.observation_space.shape == (6,) and model.action_space.shape == (1,)
    saved = yaml.load((run / RUN_NAME / "config.yml").read_text(), Loader=yaml.UnsafeLoader)  # the Zoo's own file
    assert dict(saved)["env_kwargs"] == SHORT_ENV  # --env-kwargs reached the env config


@pytest.mark.filterwarnings("ignore:loading .* runs pickled code:UserWarning")  # our own model
def test_zoo_model_is_evaluated_against_passive(trained):
    from suspension_env.agents.zoo import export_normalization

    from suspension_env.evaluation import evaluate

    run = trained / "ppo" / f"{RUN_NAME}_1"
    stats = export_normalization(run)
    assert stats == run / f"{RUN_NAME}_normalization.npz" and stats.is_file()
    with np.load(stats) as d:
        assert d["mean"].shape == (6,) and np.all(d["var"] > 0)
    ev = evaluate(QUARTER, ["passive", str(run / f"{RUN_NAME}.zip")], episodes=2, seed=7,
                  env_kwargs={k: v for k, v in SHORT_ENV.items() if k != "config"}, plots=False, progress=False)
    assert [r["policy"] for r in ev.rows] == ["passive", RUN_NAME]
    ppo, passive = ev.row(RUN_NAME), ev.row("passive")
    assert ppo["episodes"] == 2
    assert math.isfinite(ppo["weighted_rms_mean"]) and ppo["weighted_rms_mean"] > 0
    assert ppo["weighted_rms_mean"] != passive["weighted_rms_mean"]  # the model's actions reached the car


def test_enjoy_replays_the_trained_model(trained):
    res = zoo("enjoy", "--algo", "ppo", "--env", QUARTER, "-f", str(trained), "--no-render", "-n", "300",
              "--device", "cpu", "--num-threads", "1")
    assert f"{RUN_NAME}_1/{RUN_NAME}.zip" in res.stdout  # found the latest run under the dashed name
    # the training's --env-kwargs (50-step episodes), read back from the run's args.yml: 300 steps, 6 episodes
    assert "6 Episodes" in res.stdout and "Mean episode length: 50.00" in res.stdout, res.stdout[-2000:]


def test_optimize_keeps_every_trial_within_n_with_the_shipped_n_envs(tmp_path):
    """-optimize on the shipped ppo.yml (n_envs 16): the sampler draws n_steps up to 4096 per env, one rollout
    of up to 65 536 steps, which -n did not bound. A trial whose rollout is larger than -n (512) is pruned
    before its first step (suspension_env.agents.zoo.RolloutWithinBudget); seed 0 draws n_steps 1024, 2048, 256, then 32,
    which fits (32 x 16 = 512) and completes."""
    res = zoo("train", "--algo", "ppo", "--env", QUARTER, "--conf-file", "configs/zoo/ppo.yml", "-f", str(tmp_path),
              "-optimize", "--n-trials", "4", "-n", "512", "--n-evaluations", "1", "--eval-episodes", "1", "--seed",
              "0", "--num-threads", "1", "--device", "cpu", "--no-optim-plots", *SHORT_ENV_ARGS, timeout=1800)
    reports = sorted((tmp_path / "ppo").glob(f"report_{RUN_NAME}_4-trials-512-*.csv"))
    assert len(reports) == 1, sorted(p.name for p in (tmp_path / "ppo").iterdir())
    with reports[0].open(newline="") as f:
        trials = list(csv.DictReader(f))  # optuna's trials_dataframe
    assert [t["state"] for t in trials] == ["PRUNED", "PRUNED", "PRUNED", "COMPLETE"], res.stdout[-3000:]
    for t in trials:
        rollout = 2 ** int(t["params_n_steps_pow"]) * 16
        assert (rollout <= 512) == (t["state"] == "COMPLETE")
        if rollout > 512:
            assert f"= {rollout} steps) is larger than the budget of 512 steps (-n)" in res.stdout
    assert math.isfinite(float(trials[-1]["value"]))


@pytest.mark.parametrize("name", ["ppo", "sac", "td3"])
def test_every_zoo_entry_bounds_its_rollout_by_the_budget(name):
    assert {e.get("callback") for e in zoo_entries(name).values()} == {"suspension_env.agents.zoo.RolloutWithinBudget"}


def test_a_run_whose_rollout_is_larger_than_its_budget_is_refused_before_its_first_step():
    from stable_baselines3 import PPO, SAC
    from suspension_env.agents.zoo import RolloutWithinBudget

    def env():
        import gymnasium as gym

        return gym.make(QUARTER, **{k: v for k, v in SHORT_ENV.items() if k != "config"})

    with pytest.raises(ValueError, match=r"n_steps 64 x n_envs 1 = 64 steps\) is larger than the budget of 32"):
        PPO("MlpPolicy", env(), n_steps=64, batch_size=32, device="cpu").learn(32, callback=RolloutWithinBudget())
    model = PPO("MlpPolicy", env(), n_steps=32, batch_size=32, device="cpu").learn(32, callback=RolloutWithinBudget())
    assert model.num_timesteps == 32
    with pytest.raises(ValueError, match=r"train_freq 64 x n_envs 1 = 64 steps\) is larger than the budget of 32"):
        SAC("MlpPolicy", env(), train_freq=64, learning_starts=0, device="cpu").learn(
            32, callback=RolloutWithinBudget())


def zoo_entries(name: str) -> dict:
    return yaml.safe_load((ZOO / f"{name}.yml").read_text())


@pytest.mark.parametrize("name", ["ppo", "sac", "td3"])
def test_zoo_files_have_an_entry_per_env(name):
    from gymnasium import registry

    import suspension_env  # noqa: F401 - registers the env ids

    entries = zoo_entries(name)
    assert sorted(entries) == sorted(ENV_IDS)
    assert all(env_id in registry for env_id in entries)


def expected_config(algo: str, env_id: str):
    """The configs/train config a Zoo entry mirrors, or (no such config) the one it is derived from."""
    from suspension_env.agents.config import train_config

    if algo == "ppo":
        return train_config(PPO_ENV[env_id])
    env_cfg = train_config(PPO_ENV[env_id])  # the env of the env's PPO config
    if algo == "sac":
        base = train_config("quarter_active_sac")
        if env_id == QUARTER:
            return base
        return train_config(base, env_id=env_id, env=env_cfg.env, timesteps=3 * base.timesteps)
    return train_config(train_config("quarter_active_sac"), algorithm="TD3", action_noise=0.1, env_id=env_id,
                        env=env_cfg.env, timesteps=100_000 if env_id == QUARTER else 300_000)


def model_summary(model) -> dict:
    """What defines a model's training: algorithm, hyperparameters, policy network, envs, normalization."""
    out: dict = {"class": type(model).__name__, "n_envs": model.n_envs, "policy_kwargs": model.policy_kwargs,
                 "policy": str(model.policy), "observation_space": model.observation_space,
                 "action_space": model.action_space}
    for key in ("learning_rate", "gamma", "batch_size", "n_steps", "n_epochs", "gae_lambda", "ent_coef",
                "clip_range", "clip_range_vf", "vf_coef", "max_grad_norm", "target_kl", "buffer_size",
                "learning_starts", "train_freq", "gradient_steps", "tau", "policy_delay", "target_policy_noise",
                "target_noise_clip", "target_update_interval"):
        if hasattr(model, key):
            v = getattr(model, key)
            out[key] = v(1.0) if callable(v) else (v.frequency, v.unit.value) if hasattr(v, "unit") else v
    if getattr(model, "action_noise", None) is not None:
        noise = model.action_noise
        out["action_noise"] = (type(noise).__name__, noise._mu.tolist(), noise._sigma.tolist())
    if hasattr(model.policy, "log_std"):
        out["log_std"] = model.policy.log_std.detach().tolist()
    vn = model.get_vec_normalize_env()
    out["normalize"] = None if vn is None else (vn.norm_obs, vn.norm_reward, vn.gamma, vn.clip_obs, vn.clip_reward)
    return out


@pytest.mark.parametrize("algo", ["ppo", "sac", "td3"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_zoo_entry_builds_the_train_config_model(tmp_path, algo, env_id):
    import gymnasium as gym
    import torch
    from rl_zoo3.exp_manager import ExperimentManager
    from suspension_env.agents.factory import make_env, make_model

    torch.set_num_threads(1)
    manager = ExperimentManager(argparse.Namespace(), algo, env_id, str(tmp_path), eval_freq=-1, save_freq=-1,
                                seed=0, verbose=0, device="cpu", config=str(ZOO / f"{algo}.yml"))
    model, _ = manager.setup_experiment()  # the Zoo's own parsing: schedules, policy_kwargs, noise, normalize
    cfg = expected_config(algo, env_id)
    ours = make_model(cfg, make_env(cfg, cfg.num_envs, seed=0, training=True), tensorboard_log=None)
    assert model_summary(model) == model_summary(ours)
    assert manager.n_timesteps == cfg.timesteps
    # every Zoo env runs the config's env (DummyVecEnv of Monitor-wrapped single envs)
    want = gym.make(cfg.env_id, **cfg.env).unwrapped.config
    assert model.get_env().get_attr("config") == [want] * cfg.num_envs
    model.get_env().close()
    ours.get_env().close()
