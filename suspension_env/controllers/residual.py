"""Residual policies: a learned correction on top of a baseline controller.

The action is the base controller's plus the policy's, clipped to the action space::

    a = clip(a_base(obs) + a_policy(obs), -1, 1)

so training starts from a good controller (SB3's policies start with an action mean near zero: the
base controller itself) and learns only what the base gets wrong: saturation, bump stops, tire
lift-off, a damper that can only dissipate. The same composition, and the same policy input
(:class:`PolicyInput`), is used in training (the ``policy_base`` key of a train config) and by the
evaluation tool (a model file with a ``<stem>_base.json`` beside it).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..config_files import read_record
from .base import Controller, EnvLayout, SignalReader

BASE_SUFFIX = "_base.json"


def residual_bases() -> tuple[str, ...]:
    """Controller names a residual policy can sit on: those cheap enough to run under a training loop (not the
    sampling or QP MPCs). A recurrent base (the wheelbase LQR's road memory) keeps its state beside the
    policy's; a base that needs the episode's speed can only be built on an env whose speed is fixed."""
    from . import CONTROLLERS

    return tuple(n for n, c in CONTROLLERS.items() if c.residual_base)


def check_base(name: Any, where: str = "policy_base") -> str:
    """``name`` if it is a controller a residual policy can sit on, else a ValueError naming ``where``."""
    if not isinstance(name, str):
        raise TypeError(f"{where} must be a controller name (one of {residual_bases()}), got {name!r}")
    if name not in residual_bases():
        raise ValueError(f"{where} must be one of {residual_bases()} (the controllers cheap enough to run under "
                         f"a training loop), got {name!r}")
    return name


def combine(base_action: np.ndarray, residual: np.ndarray) -> np.ndarray:
    """The applied action: base plus residual, clipped to the action space [-1, 1]."""
    return np.clip(np.asarray(base_action, dtype=np.float64) + residual, -1.0, 1.0).astype(np.float32)


def base_path(model_path: str | Path) -> Path:
    """Where the base controller of a model file is recorded."""
    p = Path(model_path)
    return p.with_name(p.stem + BASE_SUFFIX)


def save_base(model_path: str | Path, name: str, kwargs: dict[str, Any] | None = None) -> Path:
    """Record beside a model file that its actions are residuals on the controller ``name`` built with
    ``kwargs`` (e.g. a tuned LQR's design weights; none: its textbook design): ``{"policy_base": name}`` or
    ``{"policy_base": {"name": name, "kwargs": kwargs}}``."""
    path = base_path(model_path)
    check_base(name)
    if kwargs:
        if not isinstance(kwargs, dict):
            raise TypeError(f"kwargs of the base {name!r} must be a mapping, got {kwargs!r}")
        record: Any = {"name": name, "kwargs": kwargs}
    else:
        record = name
    path.write_text(json.dumps({"policy_base": record}) + "\n")
    return path


def load_base(model_path: str | Path) -> tuple[str, dict[str, Any]] | None:
    """The base controller recorded beside a model file and its keyword arguments (``{}``: its textbook
    design), or ``None`` for a plain policy."""
    path = base_path(model_path)
    if not path.is_file():
        return None
    shape = '<controller> or {"name": <controller>, "kwargs": {...}}'
    record = read_record(path, "policy_base", "residual-policy", shape)
    if isinstance(record, dict):
        if set(record) != {"name", "kwargs"} or not isinstance(record["kwargs"], dict):
            raise ValueError(f"{str(path)!r}: policy_base must be {shape}, got {record!r}")
        return check_base(record["name"], f"{path}: policy_base.name"), dict(record["kwargs"])
    return check_base(record, f"{path}: policy_base"), {}


class PolicyInput:
    """What the residual policy observes: the env's observation, with the model state (observation mode
    ``"state"``) in static-deflection coordinates ``x - G z_r`` and the road height itself zeroed.

    The absolute heights of body, wheels and road wander with the road's elevation, which moves the
    car rigidly and costs nothing; a network fed them learns spurious features of the elevation. The
    deflection coordinates are what the LQR's gain acts on (:class:`~suspension_env.controllers.lqr.LQRDesign`).
    Other observation modes pass unchanged (their channels are relative already).
    """

    def __init__(self, layout: EnvLayout, reader: SignalReader) -> None:
        self.idx = reader.state_columns
        self.scales = layout.scales
        if self.idx is not None:
            car, road, filt = self.idx
            self.state_cols = np.array(car + filt)
            self.road_cols = np.array(road)
            self.G = layout.augmented_model().static_state(np.eye(layout.nc))  # (nc, n): state per unit road height

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        if self.idx is None:
            return observation
        obs = np.array(observation, dtype=np.float32, copy=True)
        flat = obs.reshape(-1, obs.shape[-1])
        zr = flat[:, self.road_cols] * self.scales[self.road_cols]
        flat[:, self.state_cols] -= (zr @ self.G / self.scales[self.state_cols]).astype(np.float32)
        flat[:, self.road_cols] = 0.0
        return flat.reshape(obs.shape)


class ResidualPolicy:
    """``predict`` of a residual policy: the base controller's action plus the policy's.

    ``predict``'s state is the pair ``(base state, policy state)`` (``None`` for a stateless one), each reset
    where ``episode_start`` is set: a recurrent base (the wheelbase LQR's road memory) keeps its own.

    Parameters
    ----------
    base : the base controller, built from the env the policy drives
    policy : anything with SB3's ``predict`` (the trained model, with its observation normalization)
    """

    def __init__(self, base: Controller, policy: Any) -> None:
        self.base = base
        self.policy = policy
        self.policy_input = PolicyInput(base.layout, base.reader)
        self.observation_space = getattr(policy, "observation_space", None)

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        base_state, policy_state = (None, None) if state is None else state
        base_action, base_state = self.base.predict(observation, state=base_state, episode_start=episode_start)
        residual, policy_state = self.policy.predict(self.policy_input(observation), state=policy_state,
                                                     episode_start=episode_start, deterministic=deterministic)
        return combine(base_action, residual), (base_state, policy_state)

    def __repr__(self) -> str:
        return f"ResidualPolicy(base={self.base.name})"
