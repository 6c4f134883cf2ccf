"""The reward-term table is the one source of the config's weights, the env's terms and the LQR's cost."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401
from suspension_env.controllers.lqr import cost_outputs, env_model
from suspension_env.envs import RewardConfig, env_config
from suspension_env.envs.registration import ALL_ENV_IDS
from suspension_env.envs.reward import REWARD_TABLE, REWARD_TERMS
from suspension_env.models import load_vehicle


def test_reward_config_fields_and_defaults_are_the_tables():
    fields = dataclasses.fields(RewardConfig)
    assert tuple(f.name for f in fields) == REWARD_TERMS
    assert RewardConfig() == RewardConfig(**{t.name: t.default for t in REWARD_TABLE})
    # ISO 2631-1 seat factors squared (Table 1: ry 0.40, rx 0.63 m/rad)
    assert RewardConfig().pitch == pytest.approx(0.40**2) and RewardConfig().roll == pytest.approx(0.63**2)


def test_an_unknown_weight_is_refused_naming_the_terms():
    with pytest.raises(ValueError, match="roll"):
        env_config(reward={"yaw": 1.0})
    with pytest.raises(ValueError, match="reward.roll"):
        env_config(reward={"roll": -1.0})


@pytest.mark.parametrize("env_id", ALL_ENV_IDS)
def test_every_env_reports_every_term(env_id):
    env = gym.make(env_id)
    env.reset(seed=0)
    info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))[4]
    assert tuple(info["reward_terms"]) == REWARD_TERMS
    assert set(info["cost"]) == {t.name for t in REWARD_TABLE if t.cost} | {"bump_stop"}


@pytest.mark.parametrize(("preset", "comfort_terms"), [
    ("sedan_quarter", {"comfort"}), ("service_vehicle_half", {"comfort", "pitch"}),
    ("sedan_full", {"comfort", "pitch", "roll"}), ("truck_3axle", {"comfort", "pitch", "roll"}),
])
def test_the_lqr_cost_has_one_row_per_comfort_channel(preset, comfort_terms):
    out = cost_outputs(env_model(load_vehicle(preset)), RewardConfig(), travel_limit=0.1, max_force=2500.0)
    assert {t for t in out.terms if next(r for r in REWARD_TABLE if r.name == t).comfort} == comfort_terms
    assert set(out.terms) <= set(REWARD_TERMS)
