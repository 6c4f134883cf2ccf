"""Behaviour cloning with DAgger (the train config's ``imitation`` section, suspension_env.agents.imitation)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
ENV = {"config": "quarter_semi_active", "episode_duration": 1.0, "warmup": 0.1}
IMITATION = {"teacher": "lookahead", "iterations": 2, "samples": 4096, "epochs": 20, "batch_size": 256,
             "learning_rate": 0.003, "beta": 0.5}


def dagger_config(**extra) -> dict:
    return {
        "env_id": "suspension_env/QuarterCar-v0", "env": ENV, "algorithm": "PPO", "imitation": dict(IMITATION),
        "hyperparameters": {"n_steps": 16, "batch_size": 64, "n_epochs": 1}, "net_arch": [32, 32],
        "log_std_init": -3.0, "num_envs": 8, "timesteps": 8192, "seed": 1,
        "eval": {"frequency": 128, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 0,
                 "final_seed": 900},
        "checkpoint_frequency": 4096, **extra,
    }


@pytest.mark.parametrize(
    "change, needle",
    [
        ({"imitation": {"teachr": "lqr"}}, r"imitation\.teachr"),
        ({"imitation": {"teacher": "oracle"}}, r"imitation\.teacher"),
        ({"imitation": {"iterations": 0}}, r"imitation\.iterations"),
        ({"imitation": {"samples": 4100}}, r"imitation\.samples must be a multiple of num_envs"),
        ({"imitation": {"epochs": 1.5}}, r"imitation\.epochs"),
        ({"imitation": {"batch_size": True}}, r"imitation\.batch_size"),
        ({"imitation": {"learning_rate": -1e-3}}, r"imitation\.learning_rate"),
        ({"imitation": {"beta": 1.5}}, r"imitation\.beta"),
        ({"imitation": {"teacher_kwargs": "best"}}, r"imitation\.teacher_kwargs must be a mapping of lookahead's"),
        ({"imitation": 5}, "imitation must be a mapping"),
        ({"timesteps": 4096}, r"timesteps .* at least imitation\.iterations x imitation\.samples = 8192"),
        ({"algorithm": "SAC", "hyperparameters": {}}, "algorithm must be PPO"),
        ({"policy_base": "lqr"}, "policy_base must be null"),
        ({"frame_stack": 0}, r"frame_stack must be in \[1, 128\]"),
        ({"frame_stack": 2.5}, "frame_stack must be an integer"),
    ],
)
def test_imitation_config_errors_name_the_key(change, needle):
    from suspension_env.agents.config import train_config

    data = dagger_config()
    for key, value in change.items():
        data[key] = {**data[key], **value} if key == "imitation" and isinstance(value, dict) else value
    with pytest.raises(ValueError, match=needle):
        train_config(data)


def test_imitation_config_round_trips_through_the_run_folder_yaml():
    from suspension_env.agents.config import ImitationConfig, train_config

    cfg = train_config(dagger_config())
    assert isinstance(cfg.imitation, ImitationConfig) and cfg.imitation.total_samples == 8192
    again = train_config(yaml.safe_load(yaml.safe_dump(cfg.to_dict())))
    assert again == cfg
    assert train_config({k: v for k, v in dagger_config().items() if k != "imitation"}).imitation is None


def _mse_to_teacher(policy, teacher, env, steps: int = 100) -> float:
    """Mean squared difference of the policy's and the teacher's actions on the states the policy drives to."""
    obs, _ = env.reset(seed=777)
    err = []
    for _ in range(steps):
        a, _ = policy.predict(obs, deterministic=True)
        t, _ = teacher.predict(obs)
        err.append((np.clip(np.asarray(a).reshape(t.shape), -1, 1) - t) ** 2)
        obs = env.step(np.asarray(a, dtype=np.float32).reshape(t.shape))[0]
    return float(np.mean(err))


def test_short_dagger_run_tracks_the_teacher(tmp_path):
    """Two DAgger iterations of 2048 samples, then 512 steps of PPO: a run folder whose best model (with its
    normalization, as the evaluation tool loads it) follows the lookahead on fresh roads much better than the
    untrained policy, and whose learning curve has the student after every iteration at the states collected so
    far. (The lookahead's labels are most of the run's cost: 2048 samples an iteration, half the config's.)"""
    cfg_path = tmp_path / "dagger.yaml"
    cfg_path.write_text(yaml.safe_dump(dagger_config(timesteps=4096 + 512, imitation={**IMITATION, "samples": 2048})))
    run = tmp_path / "run"
    res = subprocess.run([sys.executable, str(ROOT / "train.py"), "--config", str(cfg_path), "--run-dir", str(run),
                          "--no-progress"], cwd=ROOT, capture_output=True, text=True, timeout=900)  # against a hang only
    assert res.returncode == 0, res.stderr
    assert "imitation iteration 1" in res.stderr
    assert json.loads((run / "status.json").read_text())["status"] == "completed"
    with np.load(run / "best" / "evaluations.npz") as d:
        steps = d["timesteps"].tolist()
    assert steps[:2] == [2048, 4096] and steps[-1] > 4096  # the imitation's iterations, then PPO's evaluations
    assert (run / "checkpoints" / "model_4096.zip").is_file()  # the checkpoint at the end of the imitation
    progress = (run / "logs" / "progress.csv").read_text()
    assert "imitation/loss" in progress and "imitation/student_mse" in progress

    from suspension_env.agents.config import train_config
    from suspension_env.agents.factory import make_env, make_model

    import suspension_env  # noqa: F401 - registers the env ids
    from suspension_env.controllers import make_controller
    from suspension_env.evaluation.policies import NormalizedPolicy, make_policy, normalization_path

    env = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=8, vectorization_mode="vector_entry_point", **ENV)
    teacher = make_controller("lookahead", env)
    best = run / "best" / "best_model.zip"
    with pytest.warns(UserWarning, match="pickled code"):
        student = make_policy(str(best), env)
    cfg = train_config(dagger_config())
    untrained = NormalizedPolicy(make_model(cfg, make_env(cfg, 8, 5, training=True), None), normalization_path(best))
    trained_mse = _mse_to_teacher(student, teacher, env)
    untrained_mse = _mse_to_teacher(untrained, teacher, env)
    print(f"MSE to the teacher: trained {trained_mse:.4f}, untrained {untrained_mse:.4f}")
    assert trained_mse < 0.5 * untrained_mse, (trained_mse, untrained_mse)


def test_frame_stack_is_refused_with_a_residual_base_or_rllib():
    from suspension_env.agents.config import train_config

    data = {k: v for k, v in dagger_config().items() if k != "imitation"}
    with pytest.raises(ValueError, match="frame_stack must be 1 with a policy_base"):
        train_config({**data, "frame_stack": 2, "policy_base": "skyhook"})
    with pytest.raises(ValueError, match="frame_stack is an SB3 option"):
        train_config({**data, "algorithm": "rllib_ppo", "hyperparameters": {}, "log_std_init": None, "frame_stack": 2})


def test_privileged_teacher_trains_a_frame_stacking_sensors_student(tmp_path):
    """The LQR needs the model state; on the sensors env it labels from the simulator's state while the student
    sees the last two sensor observations. The run's best model is recorded as stacking two frames, is given
    them by the evaluation tool, and follows the LQR (run on the same cars with the state) far better than the
    untrained policy does."""
    env = {"config": "quarter_class_c", "episode_duration": 1.0, "warmup": 0.5}
    im = {**IMITATION, "teacher": "lqr"}
    cfg_path = tmp_path / "dagger.yaml"
    cfg_path.write_text(yaml.safe_dump(dagger_config(env=env, imitation=im, frame_stack=2)))
    run = tmp_path / "run"
    res = subprocess.run([sys.executable, str(ROOT / "train.py"), "--config", str(cfg_path), "--run-dir", str(run),
                          "--no-progress"], cwd=ROOT, capture_output=True, text=True, timeout=900)  # against a hang only
    assert res.returncode == 0, res.stderr
    best = run / "best" / "best_model.zip"
    assert json.loads((run / "best" / "best_model_frames.json").read_text()) == {"frame_stack": 2}
    assert (run / "checkpoints" / "model_8192_frames.json").is_file()

    import suspension_env  # noqa: F401 - registers the env ids
    from suspension_env.controllers import make_controller
    from suspension_env.evaluation.frames import FrameStackPolicy
    from suspension_env.evaluation.policies import make_policy

    kw = dict(num_envs=4, vectorization_mode="vector_entry_point", **env)
    sensors = gym.make_vec("suspension_env/QuarterCar-v0", **kw)
    state = gym.make_vec("suspension_env/QuarterCar-v0", observation={"mode": "state"}, **kw)
    lqr = make_controller("lqr", state)
    with pytest.warns(UserWarning, match="pickled code"):
        student = make_policy(str(best), sensors)
    assert isinstance(student, FrameStackPolicy) and student.n_stack == 2

    def mse(policy) -> float:
        obs, _ = sensors.reset(seed=777)
        obs_state, _ = state.reset(seed=777)
        memory, err = None, []
        for t in range(90):
            a, memory = policy.predict(obs, state=memory, episode_start=np.full(4, t == 0))
            err.append((np.asarray(a).reshape(4, 1) - lqr.predict(obs_state)[0]) ** 2)
            obs = sensors.step(a)[0]
            obs_state = state.step(a)[0]
        return float(np.mean(err))

    class Untrained:  # the student's own network before training: its initial action layer gives ~0
        def predict(self, obs, **_):
            return np.zeros((len(obs), 1), np.float32), None

    trained, untrained = mse(student), mse(FrameStackPolicy(Untrained(), 2, sensors.single_observation_space.shape[0]))
    print(f"MSE to the LQR: trained {trained:.2e}, untrained (no force) {untrained:.2e}")
    assert trained < 0.1 * untrained, (trained, untrained)


def test_a_recurrent_teacher_keeps_its_memory_through_each_episode(monkeypatch):
    """The teacher's predict gets back the state it returned, and episode_start exactly at each env's first step
    (the start and after every autoreset), as the evaluation's rollout gives them."""
    from suspension_env.agents.config import train_config
    from suspension_env.agents.factory import make_env, make_model
    from suspension_env.agents.imitation import imitate

    import suspension_env.controllers as controllers

    calls: list[tuple[object, np.ndarray]] = []

    class Counting:  # its memory: the steps of the episode so far, per env
        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            calls.append((None if state is None else state.copy(), np.array(episode_start)))
            count = np.zeros(len(obs)) if state is None else np.where(episode_start, 0, state)
            return np.zeros((len(obs), 1), np.float32), count + 1

    monkeypatch.setattr(controllers, "make_controller", lambda name, env, **kw: Counting())
    env = {**ENV, "episode_duration": 0.1}  # 10-step episodes
    cfg = train_config(dagger_config(env=env, imitation={**IMITATION, "iterations": 1, "samples": 200}, num_envs=4,
                                     timesteps=200))
    from stable_baselines3.common.logger import configure

    model = make_model(cfg, make_env(cfg, 4, 0, training=True), None)
    model.set_logger(configure(None, []))
    imitate(model, cfg.imitation)
    assert len(calls) == 50
    for t, (state, start) in enumerate(calls):
        assert np.array_equal(start, np.full(4, t % 10 == 0)), t
        if t:
            assert np.array_equal(state, np.full(4, (t - 1) % 10 + 1)), t


def test_a_teacher_needing_a_preview_the_env_lacks_is_refused_naming_the_key():
    from suspension_env.agents.imitation import teacher_input
    from suspension_env.agents.vec_env import make_vec_env

    venv = make_vec_env("suspension_env/QuarterCar-v0", 2, seed=0, env_kwargs={"config": "quarter_class_c"})
    with pytest.raises(ValueError, match=r"imitation\.teacher 'lqr_preview' cannot label this env.*observation\.preview"):
        teacher_input("lqr_preview", venv)


def test_a_tuned_teacher_is_the_design_its_task_ships():
    """``imitation.teacher_kwargs: tuned`` labels with the controller the benchmark scores (the task's shipped
    design), not the textbook one; a mapping goes to the constructor as it is; off a task it is refused by key."""
    from suspension_env.agents.config import train_config
    from suspension_env.agents.factory import teacher_kwargs
    from suspension_env.agents.imitation import teacher_input
    from suspension_env.agents.vec_env import make_vec_env

    from suspension_env.controllers import make_controller
    from suspension_env.resources import data_dir

    shipped = yaml.safe_load((data_dir("configs", "references") / "quarter_severe-v1.yaml").read_text())
    tuned = shipped["references"]["lqr"]["kwargs"]
    data = {**dagger_config(), "env": {"config": "quarter_severe"},
            "imitation": {**IMITATION, "teacher": "lqr", "teacher_kwargs": "tuned"}}
    assert teacher_kwargs(train_config(data)) == tuned
    own = {"reward": {"travel": 40.0}}
    assert teacher_kwargs(train_config({**data, "imitation": {**data["imitation"], "teacher_kwargs": own}})) == own
    assert teacher_kwargs(train_config({**data, "imitation": {**data["imitation"], "teacher_kwargs": None}})) == {}
    off = {**data, "env": {"config": "quarter_severe", "episode_duration": 2.0}}
    with pytest.raises(ValueError, match=r"imitation\.teacher_kwargs: tuned: the env .* is no benchmark task's env"):
        teacher_kwargs(train_config(off))

    venv = make_vec_env("suspension_env/QuarterCar-v0", 4, seed=0, env_kwargs={"config": "quarter_severe"})
    obs = venv.reset()
    teacher, read = teacher_input("lqr", venv, tuned)
    native = venv.venv
    a_tuned, _ = make_controller("lqr", native, **tuned).predict(read(obs))
    a_textbook, _ = make_controller("lqr", native).predict(read(obs))
    a_teacher, _ = teacher.predict(read(obs))
    assert np.array_equal(a_teacher, a_tuned)
    assert not np.allclose(a_tuned, a_textbook)  # the two designs differ (travel x7.3): the check can fail
    with pytest.raises(TypeError):
        teacher_input("lqr", venv, {"gain": 2.0})
