"""The full-car environment (single and native vector)."""

from __future__ import annotations

from typing import Any

from .base import SuspensionEnv
from .vector import SuspensionVectorEnv

# The full car's own reward weights; with them its LQR keeps RMS tire load and travel below passive at
# every corner on class C roads (see FullCarEnv's Rewards section).
FULL_CAR_DEFAULTS: dict[str, Any] = {
    "reward": {"comfort": 1.0, "pitch": 0.16, "roll": 0.3969, "tire_load": 3.0, "travel": 5.0, "effort": 0.1,
               "airborne": 10.0},
}


class FullCarEnv(SuspensionEnv):
    """
    ## Description

    A full car (7-DOF: heave, pitch and roll of the body, four wheel hops) with an actuator at each
    corner, driving at constant speed over two road tracks: the left wheels run on the left track, the
    right wheels on the right one, and each rear wheel follows its front wheel by the wheelbase. On ISO
    8608 roads the two tracks are correlated by the coherence of an isotropic surface (Kamash and
    Robson) at the vehicle's track width (``road.tracks``); road events may lie under one side only
    (``side: left``). Anti-roll bars couple the left and right corners of each axle. Comfort is the
    Wk-weighted vertical acceleration at the seat ``seat = [x, y]`` (m ahead of and left of the CG)
    plus the We-weighted pitch and roll accelerations. Everything else is as in
    :class:`~suspension_env.envs.QuarterCarEnv`.

    ## Action Space

    ``Box(-1, 1, (4,), float32)``: (front_left, front_right, rear_left, rear_right) actuator commands,
    scaled as in the quarter car.

    ## Observation Space

    ``Box(-inf, inf, (n,), float32)``, each channel = physical value / scale; corners in the order
    front_left, front_right, rear_left, rear_right.

    | mode      | index | observation                                   | unit   | scale |
    |-----------|-------|-----------------------------------------------|--------|-------|
    | sensors   | 0-3   | body acceleration over each corner            | m/s^2  | 5     |
    | sensors   | 4-7   | body velocity over each corner                | m/s    | 0.5   |
    | sensors   | 8-11  | suspension travel (four height sensors)       | m      | 0.05  |
    | sensors   | 12-15 | travel rate                                   | m/s    | 0.5   |
    | sensors   | 16-19 | wheel acceleration                            | m/s^2  | 50    |
    | sensors   | 20    | pitch rate (nose-down positive)               | rad/s  | 0.5   |
    | sensors   | 21    | roll rate (right side down positive)          | rad/s  | 0.5   |
    | sensors   | 22-25 | last action                                   | -      | 1     |
    | state     | 0-13  | zs, theta, phi, four wheel heights, their rates | m, rad, m/s, rad/s | 0.05, 0.5 |
    | state     | 14-17 | road height under each wheel                  | m      | 0.05  |
    | state     | 18-37 | Wk seat, We pitch and We roll filter states   | -      | 1     |
    | state     | 38-41 | last action                                   | -      | 1     |
    | + preview | ...   | road height ahead of each wheel, on its track | m      | 0.05  |

    ## Rewards

    As in the quarter car, with ``comfort`` at the seat, ``pitch`` and ``roll`` the We-weighted angular
    accelerations squared ((rad/s^2)^2) and the per-corner terms summed over the four corners. The
    full car has its own default weights (``FULL_CAR_DEFAULTS``: comfort 1, pitch 0.16 = 0.40^2 and roll
    0.3969 = 0.63^2 from ISO 2631-1's seat factors, tire_load 3, travel 5, effort 0.1, airborne 10); with them
    the full-car LQR keeps RMS tire load and RMS travel below passive at every corner on class C roads
    at 72 km/h (16 episodes: a_w -29 %, tire load -4 to -10 %, travel -3 to -15 % per corner; the
    tire-load and travel weights ``benchmarks/lqr_bound.py --cars`` finds to hold both at passive give
    the same 29 %).

    ## Starting State

    As in the quarter car (2 s of passive driving on the episode's road before the first observation).

    ## Episode End

    As in the quarter car.

    ## Arguments

    As in the quarter car, plus ``seat`` (``x`` or ``[x, y]`` in m, inside the wheels' footprint) and
    ``road.tracks``. The default vehicle is ``sedan_full``.

    ## Rendering

    ``rgb_array`` frames show the side view and a rear view that shows the roll.

    ## Version History

    * v0: initial release.
    """

    default_vehicle = "sedan_full"
    vehicle_kind = "full_car"
    default_config = FULL_CAR_DEFAULTS


class FullCarVectorEnv(SuspensionVectorEnv):
    """Native vector version of :class:`~suspension_env.envs.FullCarEnv`."""

    default_vehicle = "sedan_full"
    vehicle_kind = "full_car"
    default_config = FULL_CAR_DEFAULTS
