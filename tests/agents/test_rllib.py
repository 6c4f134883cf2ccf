"""RLlib's PPO as a training engine (``algorithm: rllib_ppo``): one iteration trains, checkpoints (verified by
the manifest), resumes, and is evaluated by ``suspension-env evaluate``; the exported policy acts as RLlib's
own action pipeline does."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from suspension_env.agents.config import train_config

ROOT = Path(__file__).resolve().parents[2]
ENV = {"episode_duration": 0.5, "warmup": 0.1}
CONFIG = {
    "env_id": "suspension_env/QuarterCar-v0", "env": ENV, "algorithm": "rllib_ppo",
    "hyperparameters": {"n_steps": 16, "batch_size": 32, "n_epochs": 1, "learning_rate": 3e-4},
    "net_arch": [8], "num_envs": 4, "num_env_runners": 0, "timesteps": 64, "seed": 1,
    "normalize": {"observation": False, "reward": False}, "checkpoint_frequency": 64,
    "eval": {"frequency": 64, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 2,
             "final_seed": 900},
}


def cli(*args: str, timeout: float = 900, env: dict | None = None) -> subprocess.CompletedProcess:  # against a hang
    return subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=timeout,
                          env=env)


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    """One iteration, trained with HOME in a folder of its own (where RLlib would leave ~/ray_results)."""
    tmp = tmp_path_factory.mktemp("rllib")
    path = tmp / "rllib.yaml"
    path.write_text(yaml.safe_dump(CONFIG))
    out = tmp / "run"
    home = tmp / "home"
    home.mkdir()
    env = {**os.environ, "HOME": str(home)}
    res = cli(str(ROOT / "train.py"), "--config", str(path), "--run-dir", str(out), "--no-progress", "--no-evaluation",
              env=env)
    assert res.returncode == 0, res.stderr[-3000:]
    return out


def steps(run: Path) -> list[int]:
    with open(run / "logs" / "progress.csv", newline="") as fh:
        return [int(r["time/total_timesteps"]) for r in csv.DictReader(fh)]


@pytest.mark.filterwarnings("ignore:loading .* runs pickled code:UserWarning")  # our own model
def test_one_iteration_trains_checkpoints_and_is_evaluated_by_the_evaluation_tool(run, capsys):
    status = json.loads((run / "status.json").read_text())
    # one iteration: n_steps (16) x num_envs (4) environment steps
    assert status == {**status, "status": "completed", "timesteps": 64, "engine": "rllib"}
    manifest = json.loads((run / "checkpoints" / "manifest.json").read_text())
    assert list(manifest) == ["rllib_64"] and manifest["rllib_64"]["files"]
    assert (run / "final" / "model.rllib" / "rllib_policy.json").is_file()
    evals = np.load(run / "best" / "evaluations.npz")
    assert evals["timesteps"].tolist() == [64] and evals["results"].shape == (1, 2)
    from suspension_env.cli import main  # in this process: the command line's path without a second Ray import

    code = main(["evaluate", "--env", "suspension_env/QuarterCar-v0", "--policy",
                 f"passive,{run / 'final' / 'model.rllib'}", "--episodes", "2", "--out", str(run / "evaluated")])
    assert code == 0, capsys.readouterr().err[-3000:]
    summary = json.loads((run / "evaluated" / "evaluation.json").read_text())["summary"]
    assert [r["policy"] for r in summary] == ["passive", "model"] and summary[1]["episodes"] == 2


@pytest.mark.filterwarnings("ignore:loading .* runs pickled code:UserWarning")  # our own model
def test_the_periodic_evaluation_scores_the_policy_not_passive(run):
    """evaluations.npz holds the trained policy's returns (at 64 steps, the candidate is the final model), not
    those of passive, which the evaluation tool adds first as its reference."""
    from suspension_env.evaluation import evaluate

    ev = evaluate("suspension_env/QuarterCar-v0", [str(run / "final" / "model.rllib")], episodes=2, seed=50,
                  env_kwargs=ENV, progress=False, plots=False)
    with np.load(run / "best" / "evaluations.npz") as d:
        recorded = d["results"][0]
    np.testing.assert_allclose(recorded, ev.results["model"].returns, rtol=1e-9)
    assert not np.allclose(recorded, ev.results["passive"].returns, rtol=1e-9, atol=0)
    assert (run / "best" / "model.rllib" / "rllib_policy.json").is_file()


def test_no_folder_is_left_in_ray_results(run):
    home = run.parent / "home"
    assert not (home / "ray_results").exists(), sorted(p.name for p in (home / "ray_results").iterdir())


def test_num_env_runners_must_divide_num_envs_and_is_refused_before_ray_starts(tmp_path):
    path = tmp_path / "rllib.yaml"
    path.write_text(yaml.safe_dump({**CONFIG, "num_env_runners": 3}))  # 4 envs on 3 runners
    res = cli(str(ROOT / "train.py"), "--config", str(path), "--run-dir", str(tmp_path / "run"), "--no-progress",
              "--no-evaluation")
    assert res.returncode == 2, res.stderr[-3000:]
    assert "num_env_runners 3 must divide num_envs 4" in res.stderr and "Traceback" not in res.stderr
    assert "Ray instance" not in res.stderr and not (tmp_path / "run").exists()


def test_a_ray_that_does_not_start_in_time_is_a_clear_error_with_the_setting(monkeypatch):
    import ray
    from suspension_env.agents import ray_session

    seen: dict = {}

    def init(**kwargs):  # what Ray 2.61 raises when its raylet does not register within its 30 s
        seen.update(kwargs, wait=os.environ.get("RAY_gcs_server_port_wait_time_s"))
        raise Exception("The current node timed out during startup. This could happen because some of the raylet "
                        "failed to startup or the GCS has become overloaded.")

    monkeypatch.setattr(ray, "init", init)
    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    monkeypatch.setenv("SUSPENSION_ENV_RAY_TIMEOUT", "300")
    monkeypatch.delenv("RAY_gcs_server_port_wait_time_s", raising=False)
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    with pytest.raises(ValueError, match=r"the local Ray did not start .*timed out during startup.*"
                                         r"SUSPENSION_ENV_RAY_TIMEOUT=<seconds> \(now 300 s"):
        ray_session.start_ray(num_cpus=2)
    assert seen["wait"] == "300" and seen["address"] == "local" and seen["num_cpus"] == 2
    monkeypatch.setenv("SUSPENSION_ENV_RAY_TIMEOUT", "soon")
    with pytest.raises(ValueError, match="SUSPENSION_ENV_RAY_TIMEOUT must be a number of seconds > 0, got 'soon'"):
        ray_session.start_ray()


def test_a_policy_folder_without_its_module_files_is_refused_naming_them(run, tmp_path):
    import shutil
    import warnings

    from suspension_env.evaluation.policies import RLlibPolicy

    folder = tmp_path / "model.rllib"
    shutil.copytree(run / "final" / "model.rllib", folder)
    shutil.rmtree(folder / "module")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the pickled-code warning, if it comes first
        with pytest.raises(ValueError, match=r"model\.rllib.*module"):
            RLlibPolicy(str(folder))


def test_a_resumed_run_continues_its_steps_log_and_checkpoints(run, tmp_path):
    import shutil

    copy = tmp_path / "run"
    shutil.copytree(run, copy)
    res = cli(str(ROOT / "train.py"), "--resume", str(copy), "--timesteps", "128", "--no-progress", "--no-evaluation")
    assert res.returncode == 0, res.stderr[-3000:]
    assert "resuming from rllib_64" in res.stderr
    assert steps(copy) == [64, 128]
    assert json.loads((copy / "status.json").read_text())["timesteps"] == 128
    assert json.loads((copy / "resumes.json").read_text())[-1]["changes"] == {"timesteps": [64, 128]}


def test_the_exported_policy_acts_as_rllibs_own_action_pipeline(run):
    import gymnasium as gym
    import torch
    from ray.rllib.core.rl_module.rl_module import RLModule
    from ray.rllib.models.torch.torch_distributions import TorchDiagGaussian
    from ray.rllib.utils.spaces.space_utils import unsquash_action

    from suspension_env.evaluation.policies import RLlibPolicy

    folder = run / "final" / "model.rllib"
    with pytest.warns(UserWarning, match="pickled code"):
        policy = RLlibPolicy(str(folder))
    env = gym.make("suspension_env/QuarterCar-v0", **ENV)
    obs = np.stack([env.observation_space.sample() * 0.1 for _ in range(5)]).astype(np.float32)
    ours, _ = policy.predict(obs, deterministic=True)
    module = RLModule.from_checkpoint(str(folder / "module"))
    with torch.no_grad():
        inputs = module.forward_inference({"obs": torch.as_tensor(obs)})["action_dist_inputs"]
    mean = TorchDiagGaussian.from_logits(inputs).to_deterministic().sample().numpy()
    theirs = np.stack([unsquash_action(np.clip(m, -1, 1), env.action_space) for m in mean])
    np.testing.assert_allclose(ours, theirs, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("change, needle", [
    ({"hyperparameters": {"n_stepz": 16}}, "n_stepz"),
    ({"policy_base": "lqr"}, "policy_base"),
    ({"algorithm": "PPO", "num_env_runners": 2}, "num_env_runners"),
])
def test_rllib_config_errors_name_the_key(change, needle):
    with pytest.raises(ValueError, match=needle):
        train_config({**CONFIG, **change})
