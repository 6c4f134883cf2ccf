"""The environment of any vehicle: its vehicle is any preset, YAML file or parameter set (single and vector)."""

from __future__ import annotations

from .base import SuspensionEnv
from .vector import SuspensionVectorEnv


class VehicleEnv(SuspensionEnv):
    """
    ## Description

    The suspension environment of any vehicle given as data: a preset name (``vehicle="truck_3axle"``), a YAML
    vehicle file (a flat quarter, half or full car, or ``type: axles``: a body and any number of axles of one
    or two wheels, see the vehicles page) or a parameter set. Everything the env exposes follows from the
    vehicle's description: one actuator per corner, the observation channels per corner and per rotational dof,
    the comfort channels of its dofs, the road tracks of its wheels (a single-track vehicle's on the centre
    track, a two-wheel axle's on the left and right tracks, each wheel at its own distance behind the leading
    axle). Everything else is as in :class:`~suspension_env.envs.QuarterCarEnv`. The default vehicle is the
    laden 3-axle rigid truck ``truck_3axle`` (heave, pitch and roll, six wheel stations: ``front_left``,
    ``front_right``, ``drive_1_left``, ``drive_1_right``, ``drive_2_left``, ``drive_2_right``).

    ## Action Space

    ``Box(-1, 1, (n_c,), float32)``: one actuator command per corner, in corner order (axle by axle, left wheel
    first; the truck: 6), scaled as in the quarter car.

    ## Observation Space

    ``Box(-inf, inf, (n,), float32)``, each channel = physical value / scale, per corner in corner order
    (``env.observation_names`` names every channel). With ``n_c`` corners and ``n_r`` rotational body dofs
    (pitch, roll); the indices are the truck's (``n_c`` = 6, ``n_r`` = 2):

    | mode      | index | observation                                      | unit   | scale |
    |-----------|-------|--------------------------------------------------|--------|-------|
    | sensors   | 0-5   | body acceleration over each corner               | m/s^2  | 5     |
    | sensors   | 6-11  | body velocity over each corner                   | m/s    | 0.5   |
    | sensors   | 12-17 | suspension travel                                | m      | 0.05  |
    | sensors   | 18-23 | travel rate                                      | m/s    | 0.5   |
    | sensors   | 24-29 | wheel acceleration                               | m/s^2  | 50    |
    | sensors   | 30-31 | the rate of each rotational dof (pitch, roll)    | rad/s  | 0.5   |
    | sensors   | 32-37 | last action                                      | -      | 1     |
    | state     | 0-17  | the body dofs, the wheel heights, their rates    | m, rad, m/s, rad/s | 0.05, 0.5 |
    | state     | 18-23 | road height under each wheel                     | m      | 0.05  |
    | state     | 24-43 | the comfort filters' states (Wk seat, We per rotational dof) | - | 1 |
    | state     | 44-49 | last action                                      | -      | 1     |
    | + preview | ...   | road height ahead of each wheel, on its track    | m      | 0.05  |

    ## Rewards

    As in the quarter car, with the comfort terms of the vehicle's comfort channels (``pitch`` and ``roll``
    when the body has those dofs; identically 0 otherwise) and the per-corner terms summed over its corners;
    the default weights are :data:`~suspension_env.envs.reward.REWARD_TABLE`'s (comfort 1, pitch 0.16, roll
    0.3969, tire_load 40, travel 8, effort 0.1, airborne 10), not tuned per vehicle.

    ## Starting State

    As in the quarter car (2 s of passive driving on the episode's road before the first observation).

    ## Episode End

    As in the quarter car.

    ## Arguments

    As in the quarter car, plus ``seat`` (``x`` or ``[x, y]`` in m, inside the wheels' footprint) and, for a
    two-track vehicle, ``road.tracks``. ``vehicle`` defaults to ``truck_3axle``; ``vehicle_overrides`` takes an
    axle vehicle's fields by dotted key (``{"body.mass": 21000.0, "axles.front.k": 320000.0}``).

    ## Rendering

    ``rgb_array`` frames show the side view (every wheel at its position) and, for a two-track vehicle, a rear
    view of the leading axle that shows the roll.

    ## Version History

    * v0: initial release.
    """

    default_vehicle = "truck_3axle"
    vehicle_kind = None  # any vehicle


class VehicleVectorEnv(SuspensionVectorEnv):
    """Native vector version of :class:`~suspension_env.envs.VehicleEnv`."""

    default_vehicle = "truck_3axle"
    vehicle_kind = None
