"""FastPPO (``suspension_env.agents.fast_ppo``): SB3's PPO with a batched rollout, against references outside it.

The references: SB3's own ``collect_rollouts`` on the same seeded model and env; the single env stepped by
hand with the stored actions (each car its own env, seeded as the vector env seeds it); the GAE recursion
written out for a three-step rollout; SB3's ``PPO.load`` and the evaluation tool reading the saved model;
and passive suspension, which a short training run must beat on comfort."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch as th
import yaml
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize
from suspension_env.agents.config import train_config
from suspension_env.agents.factory import algorithm_class, make_env
from suspension_env.agents.fast_ppo import FastPPO
from suspension_env.agents.vec_env import make_vec_env

import suspension_env  # noqa: F401  (registers the env ids)

ROOT = Path(__file__).resolve().parents[2]
ENV_ID = "suspension_env/QuarterCar-v0"
ENV = {"config": "quarter_class_c", "episode_duration": 0.2, "warmup": 0.0}  # 20 control steps of 10 ms
GAMMA, LAM = 0.9, 0.8


def model(cls: type[PPO], num_envs: int = 4, n_steps: int = 30, normalize: bool = True, seed: int = 5,
          env_kwargs: dict | None = None) -> PPO:
    env = make_vec_env(ENV_ID, num_envs, env_kwargs=env_kwargs or ENV, info_keys=())  # seeded by the model
    venv = VecNormalize(env, gamma=GAMMA) if normalize else env
    return cls("MlpPolicy", venv, n_steps=n_steps, batch_size=num_envs * n_steps, n_epochs=1, gamma=GAMMA,
               gae_lambda=LAM, seed=seed, policy_kwargs={"net_arch": [8, 8]}, device="cpu")


def rollout(m: PPO) -> PPO:
    """One ``collect_rollouts`` from ``learn``'s own set-up (the env reset, the callbacks started)."""
    _, callback = m._setup_learn(m.n_steps * m.n_envs, callback=None)
    callback.on_training_start(locals(), globals())
    assert m.collect_rollouts(m.env, callback, m.rollout_buffer, n_rollout_steps=m.n_steps)
    return m


@pytest.mark.parametrize("normalize", [True, False])
def test_the_rollout_is_sb3s_own(normalize):
    """Same seed, same env: FastPPO's buffer is SB3's ``collect_rollouts``'s (30 steps, one truncation per car at
    step 20: the bootstrapped rewards to float32 rounding, one batched value pass instead of one per car)."""
    fast, ref = rollout(model(FastPPO, normalize=normalize)), rollout(model(PPO, normalize=normalize))
    a, b = fast.rollout_buffer, ref.rollout_buffer
    for name in ("observations", "actions", "episode_starts", "values", "log_probs"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    np.testing.assert_allclose(a.rewards, b.rewards, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(a.advantages, b.advantages, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(a.returns, b.returns, rtol=1e-5, atol=1e-5)
    assert a.episode_starts[20].all() and not a.episode_starts[1:20].any()
    assert [e["r"] for e in fast.ep_info_buffer] == [e["r"] for e in ref.ep_info_buffer]
    assert len(fast.ep_info_buffer) == 4 and fast.num_timesteps == ref.num_timesteps == 120


def plain_run(actions: np.ndarray, seeds: list[int], env_kwargs: dict) -> tuple[np.ndarray, np.ndarray, list]:
    """Each car's own single env, stepped by hand with its actions: (observations before each step, rewards,
    [(step, car, terminal observation)] of the truncated episodes, each followed by a reset)."""
    n_steps, n = actions.shape[:2]
    obs = np.zeros((n_steps, n, 0))
    rewards = np.zeros((n_steps, n))
    ends = []
    rows: list[list[np.ndarray]] = [[] for _ in range(n)]
    for i, seed in enumerate(seeds):
        env = gym.make(ENV_ID, **env_kwargs)
        o, _ = env.reset(seed=seed)
        low, high = env.action_space.low, env.action_space.high
        for t in range(n_steps):
            rows[i].append(o)
            o, r, terminated, truncated, _ = env.step(np.clip(actions[t, i], low, high))
            rewards[t, i] = r
            if terminated or truncated:
                assert truncated and not terminated
                ends.append((t, i, o))
                o, _ = env.reset()
        env.close()
    obs = np.stack([np.stack(r) for r in rows], axis=1)
    return obs, rewards, ends


def test_the_rollout_is_the_env_stepped_by_hand():
    """Without normalization the buffer holds what each car's single env (seeded 5 + i, as the vector env seeds
    car i) observes and earns under the stored actions; a truncated step's reward is bootstrapped with
    gamma V(terminal observation), V evaluated here on the single env's terminal observation."""
    m = rollout(model(FastPPO, normalize=False))
    buf = m.rollout_buffer
    obs, rewards, ends = plain_run(buf.actions, [5 + i for i in range(4)], ENV)
    np.testing.assert_allclose(buf.observations, obs, rtol=1e-6, atol=1e-7)
    expected = rewards.astype(np.float32).astype(np.float64)
    assert [(t, i) for t, i, _ in ends] == [(19, i) for i in range(4)]
    for t, i, terminal in ends:
        with th.no_grad():
            value = float(m.policy.predict_values(th.as_tensor(terminal[None], dtype=th.float32))[0, 0])
        expected[t, i] += GAMMA * value
    np.testing.assert_allclose(buf.rewards, expected, rtol=1e-5, atol=1e-6)


def test_advantages_are_the_gae_recursion_written_out():
    """One car, episodes of 2 steps, a rollout of 3: step 1 ends the first episode by truncation, step 2 starts
    the next. With delta_t = r_t + gamma V(s_t+1) - V(s_t) (the bootstrap target of step 1 is V of its terminal
    observation, and the rollout's last target V of the observation after it):
    A_2 = delta_2, A_1 = r_1 + gamma V(terminal) - V(s_1) (nothing flows back across the reset),
    A_0 = delta_0 + gamma lambda A_1."""
    env = {**ENV, "episode_duration": 0.02}
    m = rollout(model(FastPPO, num_envs=1, n_steps=3, normalize=False, env_kwargs=env))
    buf = m.rollout_buffer
    obs, r, ends = plain_run(buf.actions, [5], env)
    assert [(t, i) for t, i, _ in ends] == [(1, 0)]
    terminal = ends[0][2]
    final = np.asarray(m._last_obs)[0]  # the observation after the rollout's last step

    def value(o: np.ndarray) -> float:
        with th.no_grad():
            return float(m.policy.predict_values(th.as_tensor(o[None], dtype=th.float32))[0, 0])

    r = r[:, 0].astype(np.float32).astype(np.float64)
    v = [value(obs[t, 0]) for t in range(3)]
    a2 = r[2] + GAMMA * value(final) - v[2]
    a1 = r[1] + GAMMA * value(terminal) - v[1]
    a0 = r[0] + GAMMA * v[1] - v[0] + GAMMA * LAM * a1
    np.testing.assert_allclose(buf.advantages[:, 0], [a0, a1, a2], rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(buf.returns[:, 0], np.add([a0, a1, a2], v), rtol=1e-5, atol=1e-5)


def test_the_saved_model_is_an_sb3_ppo_model(tmp_path):
    """SB3's ``PPO.load`` reads FastPPO's zip and acts as the trained policy; the evaluation tool's reader calls it
    a PPO model."""
    from suspension_env.evaluation.policies import model_algorithm

    m = model(FastPPO, n_steps=16)
    m.learn(128)
    path = tmp_path / "fast.zip"
    m.save(path)
    loaded = PPO.load(path, device="cpu")
    assert type(loaded) is PPO and model_algorithm(str(path)) == "PPO"
    obs = np.random.default_rng(0).normal(size=(32, m.observation_space.shape[0])).astype(np.float32)
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], m.predict(obs, deterministic=True)[0])


def test_the_factory_builds_fastppo_on_lean_training_cars():
    cfg = train_config({"algorithm": "FastPPO", "num_envs": 4, "env": ENV,
                        "hyperparameters": {"n_steps": 8, "batch_size": 32}})
    assert algorithm_class("FastPPO") is FastPPO
    train_env, eval_env = make_env(cfg, 4, 0, training=True), make_env(cfg, 4, 0, training=False)
    assert train_env.venv.info_keys == () and eval_env.venv.info_keys != ()
    with pytest.raises(ValueError, match="unknown key"):
        train_config({"algorithm": "FastPPO", "hyperparameters": {"n_delta": 4}})


def test_train_py_runs_fastppo_and_the_evaluation_tool_reads_its_model(tmp_path):
    cfg = {"env_id": ENV_ID, "env": {"episode_duration": 0.5, "warmup": 0.1}, "algorithm": "FastPPO",
           "hyperparameters": {"n_steps": 16, "batch_size": 64, "n_epochs": 1}, "net_arch": [16, 16], "num_envs": 8,
           "timesteps": 512, "seed": 3, "checkpoint_frequency": 128,
           "eval": {"frequency": 256, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 2,
                    "final_seed": 900}}
    path = tmp_path / "fast.yaml"
    path.write_text(yaml.safe_dump(cfg))
    run = tmp_path / "run"
    res = subprocess.run([sys.executable, str(ROOT / "train.py"), "--config", str(path), "--run-dir", str(run),
                          "--no-progress"], cwd=ROOT, capture_output=True, text=True, timeout=900)  # against a hang only
    assert res.returncode == 0, res.stderr
    for name in ("final/model.zip", "final/model_normalization.npz", "best/best_model.zip",
                 "evaluation/evaluation.csv", "checkpoints/manifest.json"):
        assert (run / name).is_file(), name
    from suspension_env.evaluation import evaluate

    ev = evaluate(ENV_ID, ["passive", str(run / "final" / "model.zip")], episodes=2, seed=7,
                  env_kwargs=cfg["env"], progress=False)
    assert len(ev.rows) == 2


def test_a_short_training_run_beats_passive_suspension(tmp_path):
    """quarter_active_fast's settings for 65536 steps (8 rollouts): on 8 episodes of the evaluation seeds the
    deterministic policy keeps the wheel at least 5 % closer to its static position than passive suspension
    (RMS suspension travel) on the same roads, at no more than 3 % worse comfort (ISO 2631 weighted RMS
    acceleration), and earns more reward. Its starting policy is passive: a zero mean force (SB3's 0.01-gain
    action layer); the first thing it learns is the travel (8.7 % less here, 1.1 % worse comfort)."""
    from suspension_env.agents.run import train

    from suspension_env.evaluation import evaluate

    cfg = train_config("quarter_active_fast", timesteps=65536)
    res = train(cfg, run_dir=tmp_path / "run", progress_bar=False, evaluate_at_end=False)
    ev = evaluate(cfg.env_id, ["passive", str(res.model_path)], episodes=8, seed=cfg.eval.seed,
                  env_kwargs=dict(cfg.env), progress=False)
    passive, trained = ev.rows
    assert trained["rms_travel_change_pct"] <= -5.0
    assert trained["weighted_rms_change_pct"] <= 3.0
    assert trained["return_mean"] > passive["return_mean"]
