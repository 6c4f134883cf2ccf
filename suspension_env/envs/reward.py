"""The reward terms, in one table.

Each term is a non-negative cost averaged over the physics samples of one control step; the reward is
``-sum(weight[name] * term[name])`` with the weights of :class:`~suspension_env.envs.config.RewardConfig`,
whose fields and defaults are this table's. The env's output layout (which signal feeds which term),
the episode metrics, the config's validation and the LQR's quadratic cost are all derived from it.
A comfort term whose channel the vehicle does not have (``pitch`` on the quarter car, ``roll`` on the
half car) is identically 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..models.dofs import BODY_DOF_TABLE


@dataclass(frozen=True)
class RewardTerm:
    """One named reward term.

    Attributes
    ----------
    name : the term's name (its weight's key in ``reward:``, its key in ``info["reward_terms"]``)
    signal : what is squared and averaged over the control period's physics samples
    unit : the unit of the term
    default : default weight
    cost : a constraint violation (also reported in ``info["cost"]``)
    comfort : the term is fed by the vehicle's comfort channel of this name
    """

    name: str
    signal: str
    unit: str
    default: float
    cost: bool = False
    comfort: bool = False


REWARD_TABLE: tuple[RewardTerm, ...] = (
    RewardTerm("comfort", "Wk-weighted vertical seat acceleration, squared", "(m/s^2)^2", 1.0, comfort=True),
    # one term per body dof with an ISO 2631-1 seat channel (pitch, roll), weighted by default with the seat
    # factor squared (pitch 0.40^2, roll 0.63^2 (m/rad)^2): the dof table's ``comfort`` and ``reward_weight``
    *(RewardTerm(d.name, f"{d.comfort.weighting}-weighted {d.name} acceleration, squared", f"({d.unit}/s^2)^2",
                 d.reward_weight, comfort=True) for d in BODY_DOF_TABLE if d.comfort is not None),
    RewardTerm("tire_load", "(dynamic tire load / static load)^2, summed over corners", "-", 40.0),
    RewardTerm("travel", "(suspension travel / travel_limit)^2, summed over corners", "-", 8.0),
    RewardTerm("effort", "(actuator force / max_force)^2, summed over corners (active actuator)", "-", 0.1),
    RewardTerm("airborne", "fraction of samples with any tire off the road", "-", 10.0, cost=True),
)
REWARD_TERMS: tuple[str, ...] = tuple(t.name for t in REWARD_TABLE)
COST_TERMS: tuple[str, ...] = tuple(t.name for t in REWARD_TABLE if t.cost)



def weight_vector(weights: object) -> np.ndarray:
    """The weights in :data:`REWARD_TERMS` order."""
    return np.array([float(getattr(weights, name)) for name in REWARD_TERMS])
