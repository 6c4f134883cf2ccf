"""The environment of any vehicle: its vehicle is any preset, YAML file or parameter set (single and vector)."""

from __future__ import annotations

from .base import SuspensionEnv
from .vector import SuspensionVectorEnv


class VehicleEnv(SuspensionEnv):
    """
    ## Description

    The suspension environment of any vehicle given as data: a preset name (``vehicle="truck_3axle"``), a YAML
    vehicle file (a flat quarter, half or full car, or ``type: axles``: a body and any number of axles of one
    or two wheels) or a parameter set. Everything the env exposes follows from the vehicle's description: one
    actuator per corner, the observation channels per corner and per rotational dof, the comfort channels of
    its dofs, the road tracks of its wheels. Everything else is as in :class:`~suspension_env.envs.QuarterCarEnv`.

    ## Action Space

    ``Box(-1, 1, (n_corners,), float32)``: one actuator command per corner, in corner order (axle by axle,
    left wheel first), scaled as in the quarter car.

    ## Observation Space

    As in the quarter car, per corner and per rotational body dof (``env.observation_names`` names every
    channel).

    ## Rewards

    As in the quarter car, with the comfort terms of the vehicle's comfort channels (``pitch`` and ``roll``
    when the body has those dofs) and the per-corner terms summed over its corners; the default weights are
    :data:`~suspension_env.envs.reward.REWARD_TABLE`'s.

    ## Starting State, Episode End

    As in the quarter car.

    ## Arguments

    As in the quarter car; ``vehicle`` defaults to ``truck_3axle`` (a laden 3-axle rigid truck, six wheels).

    ## Version History

    * v0: initial release.
    """

    default_vehicle = "truck_3axle"
    vehicle_kind = None  # any vehicle


class VehicleVectorEnv(SuspensionVectorEnv):
    """Native vector version of :class:`VehicleEnv`."""

    default_vehicle = "truck_3axle"
    vehicle_kind = None
