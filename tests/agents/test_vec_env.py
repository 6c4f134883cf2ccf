"""The SB3 VecEnv adapter of the native vector env: SB3's contract, same-step autoreset against the Gymnasium
vector env stepped in parallel, episode statistics, seeding, PPO and VecNormalize on it."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import VecEnv, VecNormalize
from suspension_env.agents.vec_env import SuspensionVecEnv, make_vec_env

ENV_ID = "suspension_env/QuarterCar-v0"
STEPS = 5  # episode length of the short-episode tests
# short warm-up (fast resets); randomized roads and speeds, sensor noise: every reset and step draws from the generators
KWARGS = {"warmup": 0.1, "max_episode_steps": STEPS, "road": {"classes": ["B", "C", "D"], "speed_range": [10, 30]},
          "observation": {"noise": 0.05}}


def actions(rng: np.random.Generator, n: int) -> np.ndarray:
    return rng.uniform(-1, 1, (n, 1)).astype(np.float32)


def test_is_an_sb3_vec_env_with_single_env_spaces_shapes_and_dtypes():
    venv = make_vec_env(ENV_ID, 3, seed=0, env_kwargs=KWARGS)
    single = gym.make(ENV_ID, **{k: v for k, v in KWARGS.items() if k != "max_episode_steps"})
    assert isinstance(venv, VecEnv) and venv.num_envs == 3
    assert venv.observation_space == single.observation_space and venv.action_space == single.action_space
    obs = venv.reset()
    assert obs.shape == (3, *single.observation_space.shape) and obs.dtype == np.float32
    assert len(venv.reset_infos) == 3 and all(10 <= i["speed"] <= 30 for i in venv.reset_infos)
    obs, rewards, dones, infos = venv.step(actions(np.random.default_rng(0), 3))
    assert obs.shape == (3, *single.observation_space.shape) and obs.dtype == np.float32
    assert rewards.shape == (3,) and rewards.dtype == np.float32
    assert dones.shape == (3,) and dones.dtype == bool and not dones.any()
    assert isinstance(infos, list) and len(infos) == 3
    for i, info in enumerate(infos):
        assert set(info) == {"reward_terms", "cost", "TimeLimit.truncated"}
        assert info["TimeLimit.truncated"] is False
        assert set(info["reward_terms"]) == {"comfort", "pitch", "roll", "tire_load", "travel", "effort", "airborne"}
        assert set(info["cost"]) == {"airborne", "bump_stop"}
        assert all(type(v) is float for v in info["reward_terms"].values())
        # the per-env dicts are the native env's batched info, row i
        assert info["reward_terms"] == venv.venv.env_info(venv.batched_info, i)["reward_terms"]
        assert info["cost"] == venv.venv.env_info(venv.batched_info, i)["cost"]
    venv.close()


def test_same_step_autoreset_matches_the_gymnasium_vector_env_stepped_in_parallel():
    n = 3
    venv = make_vec_env(ENV_ID, n, seed=11, env_kwargs=KWARGS)
    raw = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="vector_entry_point", **KWARGS)
    rng = np.random.default_rng(1)
    obs = venv.reset()
    raw_obs, _ = raw.reset(seed=11)
    np.testing.assert_array_equal(obs, raw_obs)
    episodes = 0
    for _ in range(3 * STEPS):
        a = actions(rng, n)
        obs, rewards, dones, infos = venv.step(a)
        raw_obs, raw_rew, term, trunc, raw_info = raw.step(a)
        np.testing.assert_array_equal(rewards, raw_rew.astype(np.float32))
        np.testing.assert_array_equal(dones, term | trunc)
        if not dones.any():
            np.testing.assert_array_equal(obs, raw_obs)
            assert not any("terminal_observation" in i or "episode" in i for i in infos)
            continue
        assert dones.all() and trunc.all()  # all episodes have the same length
        episodes += 1
        for i in range(n):
            # the adapter's terminal observation is the Gymnasium env's obs at the truncation step ...
            np.testing.assert_array_equal(infos[i]["terminal_observation"], raw_obs[i])
            assert infos[i]["TimeLimit.truncated"] is True
            assert infos[i]["episode_metrics"] == raw_info["episode_metrics"][i]
        # ... and its returned obs the Gymnasium env's next-step reset obs (that step's action is ignored)
        reset_obs, reset_rew, term, trunc, _ = raw.step(np.zeros((n, 1), np.float32))
        assert not (term | trunc).any() and not reset_rew.any()
        np.testing.assert_array_equal(obs, reset_obs)
        assert not any(np.array_equal(obs[i], infos[i]["terminal_observation"]) for i in range(n))
    assert episodes == 3
    venv.close()
    raw.close()


def test_episode_statistics_are_the_sums_of_the_rewards():
    n = 2
    venv = make_vec_env(ENV_ID, n, seed=3, env_kwargs=KWARGS)
    raw = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="vector_entry_point", **KWARGS)
    rng = np.random.default_rng(2)
    venv.reset()
    raw.reset(seed=3)
    returned = np.zeros(n)
    native = np.zeros(n)
    for _ in range(STEPS):
        a = actions(rng, n)
        _, rewards, dones, infos = venv.step(a)
        native += raw.step(a)[1]
        returned += rewards
    assert dones.all()
    for i in range(n):
        ep = infos[i]["episode"]
        assert set(ep) == {"r", "l", "t"} and ep["l"] == STEPS and ep["t"] >= 0.0
        assert ep["r"] == pytest.approx(native[i], rel=1e-12)  # the env's float64 rewards, summed
        assert ep["r"] == pytest.approx(returned[i], rel=1e-5)  # the float32 rewards SB3 sees
        assert ep["r"] < 0
    # the next episode's statistics start from zero
    for _ in range(STEPS):
        _, _, dones, infos = venv.step(actions(rng, n))
    assert dones.all() and all(i["episode"]["l"] == STEPS for i in infos)


def rollout(venv: SuspensionVecEnv, steps: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(5)
    obs = [venv.reset()]
    rewards = []
    for _ in range(steps):
        o, r, _, _ = venv.step(actions(rng, venv.num_envs))
        obs.append(o)
        rewards.append(r)
    return np.array(obs), np.array(rewards)


def test_deterministic_under_seed():
    runs = []
    for seed in (7, 7, 8):
        venv = make_vec_env(ENV_ID, 2, env_kwargs=KWARGS)
        assert venv.seed(seed) == [seed, seed + 1]  # SB3: env i gets seed + i, at the next reset
        runs.append(rollout(venv, 2 * STEPS + 2))  # through two autoresets
        assert venv._seeds == [None, None]  # seeds are used once
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])
    assert not np.array_equal(runs[0][0], runs[2][0])
    # seed(s) + reset() equals the Gymnasium vector env's reset(seed=s), env i seeded s + i
    raw = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="vector_entry_point", **KWARGS)
    np.testing.assert_array_equal(runs[0][0][0], raw.reset(seed=7)[0])
    # a reset without a new seed keeps the generators (a new episode, not the seeded one again)
    venv = make_vec_env(ENV_ID, 2, seed=7, env_kwargs=KWARGS)
    first = venv.reset()
    assert not np.array_equal(venv.reset(), first)
    # seeds set per env (by hand): a seeded env starts its seeded episode, an unseeded one a random one
    venv._seeds = [None, 8]
    np.testing.assert_array_equal(venv.reset()[1], first[1])


def test_reset_options_for_all_envs():
    venv = make_vec_env(ENV_ID, 2, seed=0, env_kwargs=KWARGS)
    venv.set_options({"speed": 15.0, "road_class": "A"})
    venv.reset()
    assert [i["speed"] for i in venv.reset_infos] == [15.0, 15.0]
    assert venv._options == [{}, {}]  # used once
    venv.set_options([{"speed": 15.0}, {"speed": 20.0}])
    with pytest.raises(NotImplementedError, match="options per env"):
        venv.reset()


def test_info_keys_and_batched_info():
    venv = make_vec_env(ENV_ID, 3, seed=0, env_kwargs={**KWARGS, "info_signals": True},
                        info_keys=("tire_force", "body_acceleration"))
    venv.reset()
    _, _, _, infos = venv.step(np.zeros((3, 1), np.float32))
    for i, info in enumerate(infos):
        assert set(info) == {"tire_force", "body_acceleration", "TimeLimit.truncated"}
        np.testing.assert_array_equal(info["tire_force"], venv.batched_info["tire_force"][i])
        assert info["body_acceleration"] == venv.batched_info["body_acceleration"][i]
    assert venv.batched_info["tire_force"].shape == (3, 1)
    quiet = make_vec_env(ENV_ID, 2, seed=0, env_kwargs=KWARGS, info_keys=())
    quiet.reset()
    assert quiet.step(np.zeros((2, 1), np.float32))[3] == [{"TimeLimit.truncated": False}] * 2
    bad = make_vec_env(ENV_ID, 2, seed=0, env_kwargs=KWARGS, info_keys=("nope",))
    bad.reset()
    with pytest.raises(KeyError, match="nope"):
        bad.step(np.zeros((2, 1), np.float32))


def test_attributes_methods_wrappers_and_render():
    venv = make_vec_env(ENV_ID, 3, seed=0, env_kwargs=KWARGS)
    venv.reset()
    venv.step(np.zeros((3, 1), np.float32))
    assert venv.get_attr("render_mode") == [None] * 3
    assert venv.get_attr("observation_space", indices=[0]) == [venv.observation_space]
    assert venv.get_attr("max_episode_steps") == [STEPS] * 3
    assert venv.has_attr("observation_names") and not venv.has_attr("no_such_attribute")
    venv.set_attr("custom", 1)
    assert venv.get_attr("custom", indices=2) == [1]
    with pytest.raises(NotImplementedError, match="set_attr\\('custom'\\) on a subset"):
        venv.set_attr("custom", 2, indices=[0])
    metrics = venv.env_method("episode_metrics", indices=[0, 2])
    assert len(metrics) == 2 and all("weighted_rms" in m for m in metrics)
    for name in ("reset", "step", "render", "seed"):
        with pytest.raises(NotImplementedError, match=f"env_method\\('{name}'\\)"):
            venv.env_method(name)
    with pytest.raises(NotImplementedError, match="no method 'nope'"):
        venv.env_method("nope")
    assert venv.env_is_wrapped(Monitor) == [False] * 3 and venv.env_is_wrapped(Monitor, indices=1) == [False]
    with pytest.raises(NotImplementedError, match="render"):
        venv.render()
    with pytest.raises(TypeError, match="SuspensionVectorEnv"):
        make_vec_env("CartPole-v1", 2)
    with pytest.raises(TypeError, match="unwrapped"):
        SuspensionVecEnv(gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="sync"))  # type: ignore[arg-type]


def test_ppo_learns_on_it():
    # episodes of 40 steps: PPO bootstraps every truncation from terminal_observation, the logger gets episodes
    venv = make_vec_env(ENV_ID, 2, seed=0, env_kwargs={"warmup": 0.1, "max_episode_steps": 40})
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(256)
    assert model.num_timesteps == 256
    assert len(model.ep_info_buffer) == 2 * (128 // 40)
    assert all(ep["l"] == 40 and np.isfinite(ep["r"]) for ep in model.ep_info_buffer)


def test_vec_normalize_wraps_it():
    venv = make_vec_env(ENV_ID, 2, seed=0, env_kwargs=KWARGS)
    plain = make_vec_env(ENV_ID, 2, seed=0, env_kwargs=KWARGS)  # the same episodes, unnormalized
    norm = VecNormalize(venv)
    obs = norm.reset()
    plain.reset()
    assert obs.shape == (2, *venv.observation_space.shape)
    rng = np.random.default_rng(0)
    for _ in range(STEPS):
        a = actions(rng, 2)
        obs, rewards, dones, infos = norm.step(a)
        plain_obs, _, _, plain_infos = plain.step(a)
    assert dones.all() and rewards.dtype == np.float32
    np.testing.assert_array_equal(norm.get_original_obs(), plain_obs)
    np.testing.assert_allclose(obs, norm.normalize_obs(plain_obs), rtol=1e-6)
    for i in range(2):  # the terminal observation is normalized like the returned obs
        np.testing.assert_allclose(infos[i]["terminal_observation"],
                                   norm.normalize_obs(plain_infos[i]["terminal_observation"]), rtol=1e-6)
    assert norm.obs_rms.count > STEPS * 2 and np.all(np.abs(obs) <= norm.clip_obs)
    model = PPO("MlpPolicy", norm, n_steps=32, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(64)
    assert model.num_timesteps == 64
