"""The quarter-car environment."""

from __future__ import annotations

from .base import SuspensionEnv


class QuarterCarEnv(SuspensionEnv):
    """
    ## Description

    One corner of a vehicle (2-DOF quarter car: body and wheel, linear spring and damper, a tire that
    can leave the road) driving over a road at constant speed, with an actuator between body and wheel.
    The agent commands the actuator every control period (default 10 ms); the physics advances in exact
    steps of ``physics_dt`` (default 1 ms) with the same core as :func:`suspension_env.analysis.simulate`.
    The goal is ride comfort (low ISO 2631-1 Wk-weighted body acceleration) while keeping the tire on the
    road and the suspension inside its travel.

    ## Action Space

    ``Box(-1, 1, (1,), float32)``. ``actuator.mode="active"``: force ``a * max_force`` (N, default 2.5 kN)
    added to the passive spring and damper; 0 is the passive car. ``"semi_active"``: damper coefficient
    ``c_min + (a + 1)/2 * (c_max - c_min)`` replacing the passive damper (it can only dissipate).
    Out-of-range actions are clipped (with ``info_signals``, ``info["clipped_action"]`` reports the amount); NaN, infinite or
    wrongly shaped actions raise ``ValueError``.

    ## Observation Space

    ``Box(-inf, inf, (n,), float32)``, each channel = physical value / scale.

    | mode      | index | observation                     | unit   | scale |
    |-----------|-------|---------------------------------|--------|-------|
    | sensors   | 0     | body vertical acceleration      | m/s^2  | 5     |
    | sensors   | 1     | body vertical velocity          | m/s    | 0.5   |
    | sensors   | 2     | suspension travel (extension +) | m      | 0.05  |
    | sensors   | 3     | suspension travel rate          | m/s    | 0.5   |
    | sensors   | 4     | wheel vertical acceleration     | m/s^2  | 50    |
    | sensors   | 5     | last action                     | -      | 1     |
    | state     | 0-3   | zs, zu, dzs/dt, dzu/dt          | m, m/s | 0.05, 0.5 |
    | state     | 4     | road height under the wheel     | m      | 0.05  |
    | state     | 5-12  | Wk comfort-filter states        | -      | 1     |
    | state     | 13    | last action                     | -      | 1     |
    | + preview | ...   | road height at each ``observation.preview`` distance ahead | m | 0.05 |

    ``observation.noise`` adds Gaussian noise (fraction of the scale) to every channel but the action.

    ## Rewards

    ``-sum(w_k * term_k)`` with weights from ``reward`` (:class:`~suspension_env.envs.config.RewardConfig`)
    and terms averaged over the physics samples of the step: ``comfort`` (Wk-weighted body acceleration
    squared, from the analogue ISO 2631-1 filter integrated with the car), ``tire_load`` (squared dynamic
    tire load / static load), ``travel`` (squared travel / ``travel_limit``), ``effort`` (squared force /
    max force), ``airborne`` (fraction of samples off the road). Every term is in ``info["reward_terms"]``;
    constraint violations (airborne, bump-stop contact fractions) are in ``info["cost"]``; the body and
    Wk-weighted accelerations are ``info["body_acceleration"]`` and ``info["weighted_acceleration"]``.
    ``info_signals=True`` adds the per-step arrays: ``body_acceleration_samples`` (every physics sample)
    and, per corner, ``wheel_acceleration``, ``tire_force``, ``travel``, ``travel_rate``,
    ``actuator_force``, ``contact``, ``clipped_action`` (off by default: they cost as much as the step).

    ## Starting State

    A new road (an ISO 8608 class and a speed drawn from ``road``, or the configured events; a layout of
    events drawn per episode when ``road.events`` names one, e.g. ``quarter_course``'s; the episode's events
    are in the reset ``info["road_events"]``) at every reset; the car starts at rest in static equilibrium
    and drives ``warmup`` seconds (default 2 s) passively before the episode starts, so that state and comfort
    filter are in steady state with the road. ``reset(options=...)`` can fix ``road_class``, ``road_seed``,
    ``speed`` (m/s) and ``vehicle`` (field overrides in SI units) for evaluation.

    ## Episode End

    Truncation only, where the episode ends: after ``episode_duration / control_period`` control steps
    (default 1000 steps = 10 s; the registration sets no other time limit, so the episode's length follows
    its config). ``gym.make(..., max_episode_steps=N)`` adds Gymnasium's ``TimeLimit``, whose truncations
    before the episode's end carry no metrics: shorten ``episode_duration`` instead. The step that ends the episode carries
    ``info["episode_metrics"]``: weighted RMS, MTVV, VDV, peak acceleration, RMS dynamic tire load
    ratio, max travel, min tire force, airborne fraction, mean actuator power. A non-finite state raises
    ``FloatingPointError`` naming the step and the parameters.

    ## Arguments

    ``gym.make("suspension_env/QuarterCar-v0", config=None, **kwargs)``: ``config`` is a shipped config
    name (``configs/envs``), a YAML path, a mapping or an :class:`~suspension_env.envs.config.EnvConfig`;
    keyword arguments override its keys: ``vehicle`` (preset, YAML, mapping or params),
    ``vehicle_overrides``, ``road``, ``actuator``, ``observation``, ``reward``, ``control_period`` (s),
    ``physics_dt`` (s), ``episode_duration`` (s), ``warmup`` (s), ``travel_limit`` (m), ``contact``
    (``"one_sided"`` or ``"linear"``), ``randomization`` (vehicle field -> [low, high], drawn per reset),
    ``info_signals`` (the per-step arrays in ``info``).
    Unknown keys raise ``ValueError`` naming them. The native vector env,
    ``gym.make_vec("suspension_env/QuarterCar-v0", num_envs=N, vectorization_mode="vector_entry_point",
    num_threads=1, **kwargs)``, also takes ``num_threads``: with 2 or more (up to Numba's pool,
    ``NUMBA_NUM_THREADS``), each call of 128 or more cars runs in parts on that many of Numba's threads, with the
    same results to the bit.

    ## Rendering

    ``render_mode="rgb_array"`` returns (360, 640, 3) uint8 side views; ``"human"`` shows them in a
    matplotlib window at ``metadata["render_fps"]``.

    ## Version History

    * v0: initial release.
    """

    default_vehicle = "sedan_quarter"
    vehicle_kind = "quarter_car"
