"""The package as users install it: a wheel built from the checkout, installed into a fresh venv outside it.

``make test-wheel`` (part of ``make test``) builds the wheel, installs it with its core dependencies only into a
new venv, and runs this file there from a folder outside the checkout (``-m "not train_extra"``); it then adds
the ``train`` extra (torch first) and runs the ``train_extra`` tests. In the development venv (an editable
install) the module skips: what it checks is the installed wheel.

Expected numbers are hand calculations: the sedan quarter car (ms = 350 kg, mu = 50 kg, ks = 20 kN/m,
kt = 180 kN/m) has its body mode near sqrt(ks kt / (ks + kt) / ms) / 2 pi = 1.141 Hz and its wheel hop near
sqrt((ks + kt) / mu) / 2 pi = 10.07 Hz (the damped 2-DOF modes lie within a few per cent of both).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import suspension_env

CHECKOUT = Path(os.environ.get("SUSPENSION_ENV_CHECKOUT", Path(__file__).resolve().parents[2]))
INSTALLED = Path(suspension_env.__file__).resolve().parent
if INSTALLED.is_relative_to(CHECKOUT.resolve()):
    pytest.skip("checks the installed wheel (make test-wheel), not the checkout's editable install",
                allow_module_level=True)

ENV_IDS = ("suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0", "suspension_env/FullCar-v0")
CLI = str(Path(sys.executable).with_name("suspension-env"))


def run(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([CLI, *args], cwd=cwd, capture_output=True, text=True, timeout=900)


def episode_returns(folder: Path) -> dict[str, list[float]]:
    """Each policy's episode returns in an evaluation's ``evaluation.json``."""
    data = json.loads((folder / "evaluation.json").read_text(encoding="utf-8"))
    return {name: [e["return"] for e in episodes] for name, episodes in data["episodes"].items()}


def test_the_wheel_holds_every_data_file_of_the_source():
    """Presets, env, train, sweep and Zoo configs and the pretrained models: the same bytes as the checkout's."""
    for folder in ("configs", "pretrained"):
        source = CHECKOUT / "suspension_env" / folder
        files = sorted(p.relative_to(source) for p in source.rglob("*") if p.is_file() and "__pycache__" not in p.parts)
        assert len(files) > 10, f"the checkout's {folder} looks empty: {source}"
        for rel in files:
            installed = INSTALLED / folder / rel
            assert installed.is_file(), f"the wheel lacks suspension_env/{folder}/{rel}"
            digest = hashlib.sha256(installed.read_bytes()).hexdigest()
            assert digest == hashlib.sha256((source / rel).read_bytes()).hexdigest(), f"{folder}/{rel} differs"


def test_the_wheel_claims_no_top_level_agents():
    """The training pipeline is installed as suspension_env.agents (pyproject's package-dir), never as a top-level
    ``agents`` (the import name of other distributions, such as openai-agents): not in the wheel's RECORD, not in
    its top_level.txt, not importable."""
    import importlib.machinery
    import importlib.metadata

    # the installed wheel's own metadata, read from its site-packages (a checkout on sys.path, which pytest may put
    # there, holds the editable install's suspension_env.egg-info under the same name)
    dists = [d for d in importlib.metadata.distributions(path=[str(INSTALLED.parent)])
             if d.metadata["Name"] == "suspension-env"]
    assert len(dists) == 1, [str(getattr(d, "_path", d)) for d in dists]
    dist = dists[0]
    # the files under site-packages (the console script's ../../../bin/suspension-env lies outside it)
    roots = {Path(str(f)).parts[0] for f in dist.files or () if not str(f).startswith("..")}
    assert "agents" not in roots and "agents.py" not in roots, sorted(roots)
    assert {r for r in roots if not r.endswith((".dist-info", ".pth"))} == {"suspension_env"}, sorted(roots)
    assert (dist.read_text("top_level.txt") or "suspension_env").split() == ["suspension_env"]
    assert importlib.machinery.PathFinder.find_spec("agents", [str(INSTALLED.parent)]) is None
    recorded = {str(f) for f in dist.files or ()}
    for module in ("__init__", "algorithms", "config", "run", "run_folder", "sb3", "rllib"):
        assert f"suspension_env/agents/{module}.py" in recorded, f"the wheel lacks suspension_env/agents/{module}.py"
    assert (INSTALLED / "agents" / "algorithms.py").is_file()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_envs_step_and_pass_gymnasiums_check(env_id):
    from gymnasium.utils.env_checker import check_env

    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    for _ in range(20):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert np.all(np.isfinite(obs)) and math.isfinite(reward)
    env.close()
    vec = gym.make_vec(env_id, num_envs=4, vectorization_mode="vector_entry_point")
    vec.reset(seed=0)
    obs, rewards, *_ = vec.step(np.zeros(vec.action_space.shape, dtype=np.float32))
    assert obs.shape[0] == 4 and np.all(np.isfinite(rewards))
    vec.close()


def test_analyze_gives_the_hand_calculated_modes(tmp_path):
    res = run("analyze", "--vehicle", "sedan_quarter", "--json", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    panel = json.loads(res.stdout)
    assert panel["body_frequency_hz"] == pytest.approx(math.sqrt(20e3 * 180e3 / 200e3 / 350) / (2 * math.pi), rel=0.05)
    assert panel["wheel_hop_frequency_hz"] == pytest.approx(math.sqrt(200e3 / 50) / (2 * math.pi), rel=0.05)
    res = run("analyze", "--vehicle", "service_vehicle_half", cwd=tmp_path)
    assert res.returncode == 0, res.stderr


def test_evaluate_passive_and_lqr(tmp_path):
    res = run("evaluate", "--env", "quarter_class_c", "--policy", "passive,lqr", "--episodes", "2",
              "--out", str(tmp_path / "ev"), "--no-progress", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    returns = episode_returns(tmp_path / "ev")
    assert set(returns) == {"passive", "lqr"} and all(len(r) == 2 for r in returns.values())
    assert np.mean(returns["lqr"]) > np.mean(returns["passive"])  # the LQR minimises the reward's own quadratic cost


def test_reproduce_writes_both_reports(tmp_path):
    for document in ("quarter-car-page", "half-car-report"):
        res = run("reproduce", document, "--out", str(tmp_path / document), "--no-figures", cwd=tmp_path)
        assert res.returncode == 0, res.stderr
        assert (tmp_path / document / "report.md").is_file()


@pytest.mark.parametrize(("args", "extra"), [
    (("train", "--config", "quarter_active"), "train"),
    (("sweep", "--config", "quarter_active_ppo"), "train"),
    (("app",), "app"),
    (("evaluate", "--env", "quarter_class_c", "--policy", "passive", "--episodes", "1", "--video", "v"), "video"),
    (("evaluate", "--env", "quarter_class_c", "--policy", "pretrained:quarter_active", "--episodes", "1"), "train"),
    (("demo",), "train"),
])
def test_a_command_without_its_extra_names_the_extra(tmp_path, args, extra):
    res = run(*args, cwd=tmp_path)
    assert res.returncode == 2, (res.stdout, res.stderr)
    assert f"suspension-env[{extra}]" in res.stderr, res.stderr
    assert "Traceback" not in res.stderr


@pytest.mark.train_extra
def test_train_extra_imports_suspension_env_agents():
    """With the train extra the training pipeline imports from the installed package, each module once."""
    import importlib.machinery

    import suspension_env.agents
    from suspension_env.agents.algorithms import ALGORITHMS
    from suspension_env.agents.factory import algorithm_class
    from suspension_env.agents.run import train

    assert Path(suspension_env.agents.__file__).resolve().parent == INSTALLED / "agents"
    assert callable(train) and {"PPO", "SAC", "TD3", "ARS", "FastPPO", "rllib_ppo"} <= set(ALGORITHMS)
    assert algorithm_class("ARS").__module__ == "suspension_env.agents.batched_ars"
    assert not [m for m in sys.modules if m == "agents" or m.startswith("agents.")]
    assert importlib.machinery.PathFinder.find_spec("agents", [str(INSTALLED.parent)]) is None


@pytest.mark.train_extra
def test_train_extra_evaluates_a_pretrained_policy(tmp_path):
    res = run("evaluate", "--env", "quarter_class_c", "--policy", "passive,lqr,pretrained:quarter_active",
              "--episodes", "2", "--out", str(tmp_path / "ev"), "--no-progress", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    returns = episode_returns(tmp_path / "ev")
    assert len(returns) == 3 and all(len(r) == 2 and np.all(np.isfinite(r)) for r in returns.values())


@pytest.mark.train_extra
def test_train_extra_sb3_check_env_and_a_short_training(tmp_path):
    from stable_baselines3.common.env_checker import check_env

    check_env(gym.make("suspension_env/QuarterCar-v0"))
    config = tmp_path / "tiny.yaml"
    config.write_text("env: {episode_duration: 0.5, warmup: 0.1}\nnum_envs: 4\ntimesteps: 512\n"
                      "hyperparameters: {n_steps: 32, batch_size: 64, n_epochs: 1}\nnet_arch: [16]\n"
                      "eval: {frequency: 256, episodes: 2, final_episodes: 0}\n")
    res = run("train", "--config", str(config), "--run-dir", str(tmp_path / "run"), "--no-progress", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "run" / "final" / "model.zip").is_file()


@pytest.mark.train_extra
def test_train_extra_without_ray_names_the_ray_extra(tmp_path):
    res = run("sweep", "--config", "quarter_active_ppo", cwd=tmp_path)
    assert res.returncode == 2 and "suspension-env[ray]" in res.stderr, res.stderr
