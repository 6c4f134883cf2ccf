"""Baseline controllers with Stable-Baselines3's ``predict`` signature.

Each controller is built from an environment (single or native vector): it reads the vehicle, the
actuator and the observation layout from it, and maps observations (one ``(n,)`` or a batch
``(N, n)``) to actions in the env's ``[-1, 1]`` scaling::

    import gymnasium as gym
    import suspension_env
    from suspension_env.controllers import LQR, Skyhook

    env = gym.make("suspension_env/QuarterCar-v0", observation={"mode": "state"})
    ctrl = LQR(env)
    obs, info = env.reset(seed=0)
    action, _ = ctrl.predict(obs)

* :class:`Passive`: zero force (active) or the vehicle's nominal damping (semi-active);
* :class:`Skyhook`, :class:`Groundhook`, :class:`Hybrid`: velocity feedback; ideal active, or
  semi-active continuous (clipped) and on-off (any observation mode);
* :class:`LQR`: the Riccati solution on the car + ISO-filter model with the reward's own weights
  (observation mode ``"state"``); :class:`PreviewLQR` adds road preview (``observation.preview``);
  :class:`WheelbaseLQR` feeds the preview LQR what the leading wheels have already crossed (memory,
  no road sensor: the bound for policies without road preview on a car with a wheelbase).
* :class:`MPC`: sampling MPC (MPPI) around the LQR, its candidates rolled out on the env's own compiled step
  and scored by the env's reward plus the LQR's cost-to-go, the road ahead from the road's stochastic model;
  :class:`PreviewMPC` rolls out on the previewed road, :class:`RealTimeMPC` (``mpc_rt``) fits the control
  period. The linear QP MPC (OSQP) it replaced is :class:`~.mpc_qp.LinearMPC` (unregistered).
* :class:`Lookahead`: one control period of the env's own step over a grid of actions plus the LQR's,
  scored by the period's reward and the LQR's cost-to-go (observation mode ``"state"``).

:func:`make_controller` builds one by name (the evaluation tool's policy names).
"""

from __future__ import annotations

from typing import Any

from .base import Controller, EnvLayout, MissingSignalError, SignalReader
from .classical import Groundhook, Hybrid, Passive, Skyhook
from .lookahead import Lookahead
from .lqr import LQR, LQRDesign, PreviewLQR, cost_outputs, discretize, lqr_continuous, lqr_design, lqr_discrete, van_loan
from .mpc import MPC, PreviewMPC, RealTimeMPC
from .mpc_qp import LinearMPC, PreviewLinearMPC
from .wheelbase import WheelbaseLQR

CONTROLLERS: dict[str, type[Controller]] = {
    "passive": Passive,
    "skyhook": Skyhook,
    "groundhook": Groundhook,
    "hybrid": Hybrid,
    "lqr": LQR,
    "lqr_preview": PreviewLQR,
    "lqr_wheelbase": WheelbaseLQR,
    "mpc": MPC,
    "mpc_preview": PreviewMPC,
    "mpc_rt": RealTimeMPC,
    "lookahead": Lookahead,
}


def make_controller(name: str, env: Any, **kwargs: Any) -> Controller:
    """The controller ``name`` (one of :data:`CONTROLLERS`) built from ``env``; ``kwargs`` go to its constructor."""
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; available: {sorted(CONTROLLERS)}")
    return CONTROLLERS[name](env, **kwargs)


__all__ = [
    "CONTROLLERS",
    "LQR",
    "Controller",
    "EnvLayout",
    "Groundhook",
    "Hybrid",
    "LQRDesign",
    "LinearMPC",
    "Lookahead",
    "MPC",
    "MissingSignalError",
    "Passive",
    "PreviewLQR",
    "PreviewLinearMPC",
    "PreviewMPC",
    "RealTimeMPC",
    "SignalReader",
    "Skyhook",
    "WheelbaseLQR",
    "cost_outputs",
    "discretize",
    "lqr_continuous",
    "lqr_design",
    "lqr_discrete",
    "make_controller",
    "van_loan",
]
