"""A readable NumPy reference of one control period: the specification the compiled kernels are tested against.

This module is a test oracle and a readable spec, not a fast path: no env imports it (the envs step through
:mod:`.kernels`, compiled), and it is written for reading, in plain NumPy, one concept per function. It takes
an explicit :class:`CoreState` (everything the kernels carry from one control period to the next) and returns a
new one, with the observation, the reward terms and the info signals of the period:

    (new_state, result) = reference_step(settings, physics, state, action, road)

One control period of ``K = control_period / physics_dt`` physics steps ``dt``, for a batch of N envs of one
parameter set (every array batch-first):

1. **Action.** ``a`` is clipped to [-1, 1] (``clipped_action = a - clip(a)``). Active: the commanded force is
   ``clip(a) * max_force`` (N), limited to ``rate_limit * control_period`` from the last command where a rate
   limit is set. Semi-active: the damping coefficient ``c_min + (clip(a) + 1) / 2 * (c_max - c_min)`` (N*s/m).
2. **Actuator.** A first-order lag from the force at the end of the last period towards the command: at the
   physics samples ``s = 0..K``, ``u_s = target + (previous - target) * exp(-s dt / lag)`` (without lag the
   command acts at once: ``u_s = target``).
3. **Physics.** Each physics step is the exact discretization of the linear model of the current contact
   pattern for first-order-held inputs (``x1 = phi x0 + gf0 f0 + gf1 f1 + gr0 zr0 + gr1 zr1 + gc``, the
   stepper's tables of :func:`~suspension_env.models.stepper.discrete_tables`). Where the contact pattern at the
   end of a step differs from the one at its start, the step is taken again with the switch located by
   halving (:func:`located_step`). With a state-dependent force (bump stops, a damper curve, a semi-active
   device's damping) each step is a predictor-corrector: the force at the start, a predicted step, the force
   at its end, the step again with the force held first-order between the two.
4. **Signals** at each physics sample (:func:`period_signals`): the state derivative ``A_p x + B_p u`` gives the
   comfort channels' accelerations and, through the filter outputs ``C_w w + D_w a``, their ISO 2631-1
   weighted values; the travel, its rate, the tire force (0 off the road), the device force.
5. **Reward.** Each term of :data:`~suspension_env.envs.reward.REWARD_TERMS` is the mean over the K samples of
   a squared signal (summed over corners); the reward is ``-sum(weight * term)``.
6. **Observation** (noise-free; the env adds ``observation.noise`` from its own generator): the sensors or the
   state at the end of the period over their scales, the clipped action, the preview heights.
7. **Records** of the episode (from control step 0 on): the sums of the per-step means, the travel and load
   maxima, the actuator energy, the step count; the seat acceleration of every sample (warm-up included).

Nothing here is shared with the kernels' code paths but the model's data (matrices, discretization tables,
corner parameters) and the reward and observation tables (names, weights, scales).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..iso2631 import weighting_state_space
from .reward import COST_TERMS, REWARD_TERMS, weight_vector

if TYPE_CHECKING:
    from ..models import Physics
    from .config import EnvConfig
    from .core import SuspensionCore

#: The most contact switches located within one physics step (then the step ends in the current pattern).
MAX_SWITCHES_PER_STEP = 4


@dataclass(frozen=True)
class PeriodSettings:
    """What a control period reads of the env config (SI units).

    Attributes
    ----------
    K : physics steps per control period;  dt : physics step, s
    n_warm : warm-up samples (the road's sample of control step ``k``, physics step 0, is ``n_warm + k K``)
    n_ctrl : control steps of an episode
    semi_active : the actuator sets a damping coefficient (else a force)
    max_force : N;  rate_step : N per control period (None: no rate limit);  c_min, c_max : N*s/m
    lag : s (0: none);  travel_limit : m (normalizes the travel term)
    linear_contact : tires can pull (``contact="linear"``)
    weights : the reward weights in :data:`REWARD_TERMS` order
    obs_state : observe the model state (else the sensors)
    obs_scales : the scale of every observation channel (observed = physical / scale)
    n_preview : preview distances
    """

    K: int
    dt: float
    n_warm: int
    n_ctrl: int
    semi_active: bool
    max_force: float
    rate_step: float | None
    c_min: float
    c_max: float
    lag: float
    travel_limit: float
    linear_contact: bool
    weights: np.ndarray
    obs_state: bool
    obs_scales: np.ndarray
    n_preview: int

    @classmethod
    def from_config(cls, config: EnvConfig, obs_scales: np.ndarray) -> PeriodSettings:
        """The settings of ``config``; ``obs_scales``: the scales of its observation layout
        (:attr:`ObservationBuilder.scales <suspension_env.envs.observation.ObservationBuilder>`)."""
        act = config.actuator
        K = config.n_sub
        return cls(K=K, dt=config.physics_dt, n_warm=int(round(config.warmup / config.physics_dt / K)) * K,
                   n_ctrl=config.n_steps, semi_active=act.mode == "semi_active", max_force=act.max_force,
                   rate_step=None if act.rate_limit is None else act.rate_limit * config.control_period,
                   c_min=act.c_min, c_max=act.c_max, lag=act.lag, travel_limit=config.travel_limit,
                   linear_contact=config.contact == "linear", weights=weight_vector(config.reward),
                   obs_state=config.observation.mode == "state", obs_scales=np.asarray(obs_scales, dtype=float),
                   n_preview=len(config.observation.preview))

    @property
    def decay(self) -> np.ndarray:
        """``(K+1,)``: the actuator lag's decay at the physics samples (zeros without lag)."""
        s = np.arange(self.K + 1)
        return np.exp(-s * self.dt / self.lag) if self.lag > 0 else np.zeros(self.K + 1)


@dataclass(frozen=True)
class CoreState:
    """Everything a control period carries to the next, for N envs (batch-first).

    Attributes
    ----------
    z : (N, n) the car state (displacements, then velocities; m, rad, m/s, rad/s) and the comfort-filter states
    pattern : (N,) the contact pattern (bit c: corner c's tire on the road)
    k : (N,) the control step (negative during the warm-up); the road position is sample ``n_warm + k K``
    force : (N, nc) the actuator force (N) or semi-active coefficient (N*s/m) at the end of the last period
    command : (N, nc) the last commanded force (N; the rate limit's reference)
    last_action : (N, nc) the last clipped action
    record_means : (N, n_terms + 2 nc) the sums over the episode's steps of the per-step means (the reward terms,
        then per corner the mean squared load ratio deviation and the mean squared travel / travel_limit)
    record_maxima : (N, 3, nc) the episode's maxima of travel, of -travel and of 1 - tire force / static load
    record_power : (N,) the sum over the episode's samples of actuator force x travel rate (W)
    record_steps : (N,) the episode's control steps so far
    """

    z: np.ndarray
    pattern: np.ndarray
    k: np.ndarray
    force: np.ndarray
    command: np.ndarray
    last_action: np.ndarray
    record_means: np.ndarray
    record_maxima: np.ndarray
    record_power: np.ndarray
    record_steps: np.ndarray

    @classmethod
    def of_core(cls, core: SuspensionCore) -> CoreState:
        """A copy of the state of every env of ``core``."""
        rec = core.recorder
        return cls(z=core.z.copy(), pattern=core.pattern.copy(), k=core.k.copy(), force=core.force.copy(),
                   command=core.command.copy(), last_action=core.last_action.copy(),
                   record_means=rec.means.copy(), record_maxima=rec.maxima.copy(), record_power=rec.power.copy(),
                   record_steps=rec.steps.copy())

    def rows(self, idx: np.ndarray) -> CoreState:
        """The state of envs ``idx``."""
        return CoreState(**{f.name: getattr(self, f.name)[idx] for f in dataclasses.fields(self)})


@dataclass(frozen=True)
class EpisodeRoad:
    """The episode's road of N envs: the heights under each wheel at every physics sample (m, ``(N, samples,
    nc)``, warm-up included) and the preview heights ahead of each wheel at every control step (m, ``(N,
    steps + 1, nc, n_preview)``)."""

    heights: np.ndarray
    preview: np.ndarray

    @classmethod
    def of_core(cls, core: SuspensionCore) -> EpisodeRoad:
        return cls(core.zr.copy(), core.preview.copy())

    def rows(self, idx: np.ndarray) -> EpisodeRoad:
        return EpisodeRoad(self.heights[idx], self.preview[idx])


@dataclass(frozen=True)
class PeriodResult:
    """What a control period gives besides the new state.

    Attributes
    ----------
    observation : (N, n_obs) noise-free
    reward : (N,)
    terms : the reward terms, name -> (N,)
    info : the env's info with ``info_signals`` (reward terms, cost, accelerations, per-corner signals)
    corner_means : (N, 2 nc) per corner the mean squared load ratio deviation, then of travel / travel_limit
    seat : (N, K) the seat's vertical acceleration at the physics samples 1..K (m/s^2)
    """

    observation: np.ndarray
    reward: np.ndarray
    terms: dict[str, np.ndarray]
    info: dict[str, Any]
    corner_means: np.ndarray
    seat: np.ndarray


# ---- 1, 2: action and actuator -----------------------------------------------------------------------
def actuator_command(settings: PeriodSettings, action: np.ndarray, command: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """The actuator's target of the clipped ``action`` (N or N*s/m) and the new commanded force."""
    if settings.semi_active:
        return settings.c_min + (action + 1.0) * 0.5 * (settings.c_max - settings.c_min), command
    target = action * settings.max_force
    if settings.rate_step is not None:
        target = np.minimum(np.maximum(target, command - settings.rate_step), command + settings.rate_step)
        return target, target
    return target, command


def passive_action(settings: PeriodSettings, physics: Physics, n: int) -> np.ndarray:
    """The action of the passive car (the warm-up's): no force, or the nominal damping."""
    if not settings.semi_active:
        return np.zeros((n, physics.model.n_corners))
    a = 2 * (physics.c_nominal - settings.c_min) / (settings.c_max - settings.c_min) - 1
    return np.tile(np.clip(a, -1.0, 1.0), (n, 1))


# ---- 3: physics --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Car:
    """The car data the physics and the signals read (from the model of one parameter set)."""

    nb: int  # body dofs
    nd: int  # dofs (body, then one wheel per corner)
    S: np.ndarray  # (nc, nd) travel map: travel = S q (extension > 0)
    static: np.ndarray  # (nc,) static tire loads, N
    kt: np.ndarray  # (nc,) tire rates, N/m
    ct: np.ndarray  # (nc,) tire damping, N*s/m
    c_lin: np.ndarray  # (nc,) linear suspension damping, N*s/m
    corners: tuple[Any, ...]

    @classmethod
    def of(cls, physics: Physics) -> _Car:
        car = physics.model.car
        return cls(len(car.body_dofs), car.n_dof, car.travel_map, car.static_loads, car.kt, car.ct, car.c_susp,
                   car.corners)

    def travel(self, x: np.ndarray) -> np.ndarray:
        return x[..., : self.nd] @ self.S.T

    def travel_rate(self, x: np.ndarray) -> np.ndarray:
        return x[..., self.nd : 2 * self.nd] @ self.S.T

    def wheel(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Wheel displacement and velocity of each corner (m, m/s)."""
        return x[..., self.nb : self.nd], x[..., self.nd + self.nb : 2 * self.nd]

    def tire_force(self, x: np.ndarray, zr: np.ndarray, dzr: np.ndarray) -> np.ndarray:
        """The tire force a tire in contact carries: static load plus stiffness and damping (N)."""
        zw, vw = self.wheel(x)
        return self.static + self.kt * (zr - zw) + self.ct * (dzr - vw)

    def penetration(self, x: np.ndarray, zr: np.ndarray) -> np.ndarray:
        """Geometric tire compression (m; > 0 touches): static deflection plus road minus wheel."""
        return self.static / self.kt + zr - self.wheel(x)[0]

    def pattern(self, x: np.ndarray, zr: np.ndarray, dzr: np.ndarray) -> np.ndarray:
        """The contact pattern: bit c set where corner c's tire touches the road and pushes on it."""
        on = (self.penetration(x, zr) > 0.0) & (self.tire_force(x, zr, dzr) > 0.0)
        return (on.astype(np.int64) << np.arange(len(self.static))).sum(axis=-1)

    def state_force(self, x: np.ndarray, damping: np.ndarray | None) -> np.ndarray:
        """The state-dependent force between body and wheel (N, > 0 pushes apart): a damper curve minus its
        linear part, a bump stop's spring beyond its limits, ``-damping * travel rate`` of an added damping."""
        s, v = self.travel(x), self.travel_rate(x)
        f = np.zeros_like(s)
        for c, corner in enumerate(self.corners):
            if corner.damper is not None:
                f[..., c] -= damper_force(corner.damper, v[..., c]) - self.c_lin[c] * v[..., c]
            if corner.bump_stops is not None:
                b = corner.bump_stops
                f[..., c] += b.stiffness * (np.maximum(-b.compression - s[..., c], 0.0)
                                            - np.maximum(s[..., c] - b.extension, 0.0))
        if damping is not None:
            f -= damping * v
        return f


def damper_force(curve: Any, v: np.ndarray) -> np.ndarray:
    """A damper curve's force (N) resisting the extension rate ``v`` (m/s): rebound points for ``v >= 0``,
    bump points (magnitudes) below, linear between ``(0, 0)`` and the points, the last slope beyond."""
    out = np.empty_like(v)
    for sign, points, where in ((1.0, curve.rebound, v >= 0.0), (-1.0, curve.bump, v < 0.0)):
        vs = np.array([0.0] + [p[0] for p in points])
        fs = np.array([0.0] + [p[1] for p in points])
        speed = np.abs(v[where])
        slope = (fs[-1] - fs[-2]) / (vs[-1] - vs[-2])
        f = np.where(speed > vs[-1], fs[-1] + slope * (speed - vs[-1]), np.interp(speed, vs, fs))
        out[where] = sign * f
    return out


def _step_map(tables: Any, p: np.ndarray, level: int, x: np.ndarray, f0: np.ndarray, f1: np.ndarray,
              za: np.ndarray, zb: np.ndarray) -> np.ndarray:
    """``phi x + gf0 f0 + gf1 f1 + gr0 za + gr1 zb + gc`` in the patterns ``p (N,)`` at the tables' ``level``."""
    t = tables
    return (np.einsum("nij,nj->ni", t.phi[p, level], x) + np.einsum("nij,nj->ni", t.gf0[p, level], f0)
            + np.einsum("nij,nj->ni", t.gf1[p, level], f1) + np.einsum("nij,nj->ni", t.gr0[p, level], za)
            + np.einsum("nij,nj->ni", t.gr1[p, level], zb) + t.gc[p, level])


def located_step(physics: Physics, car: _Car, x: np.ndarray, p: int, za: np.ndarray, zb: np.ndarray,
                 f0: np.ndarray, f1: np.ndarray) -> tuple[np.ndarray, int]:
    """One physics step of one car whose contact pattern changes within it: time in units of
    ``dt / 2**levels``; the car advances in its pattern by the largest binary sub-steps after which the pattern
    still holds, then one unit across the switch, into the new pattern; after :data:`MAX_SWITCHES_PER_STEP`
    switches (chatter) the step is finished in the current pattern. Inputs are linear in time over the step."""
    tables, levels, dt = physics.stepper.tables, physics.stepper.levels, physics.stepper.dt
    T = 1 << levels
    dz = (zb - za) / dt

    def sub(x: np.ndarray, p: int, j: int, t: int) -> tuple[np.ndarray, np.ndarray]:
        a, b = t / T, (t + (1 << j)) / T
        fa, fb, ra, rb = f0 + (f1 - f0) * a, f0 + (f1 - f0) * b, za + (zb - za) * a, za + (zb - za) * b
        x1 = _step_map(tables, np.array([p]), j, x[None], fa[None], fb[None], ra[None], rb[None])[0]
        return x1, rb

    def advance_holding(x: np.ndarray, p: int, t: int, check: bool) -> tuple[np.ndarray, int]:
        for j in range(levels - 1, -1, -1):
            if t + (1 << j) <= T:
                x1, rb = sub(x, p, j, t)
                if not check or car.pattern(x1, rb, dz) == p:
                    x, t = x1, t + (1 << j)
        return x, t

    t = 0
    for _ in range(MAX_SWITCHES_PER_STEP):
        x, t = advance_holding(x, p, t, check=True)
        if t >= T:
            return x, p
        x, rb = sub(x, p, 0, t)  # across the switch
        t += 1
        p = int(car.pattern(x, rb, dz))
    x, _ = advance_holding(x, p, t, check=False)  # chatter: the rest in the current pattern
    return x, p


def physics_step(settings: PeriodSettings, physics: Physics, car: _Car, x: np.ndarray, p: np.ndarray,
                 za: np.ndarray, zb: np.ndarray, f0: np.ndarray, f1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One physics step of every car in its pattern; the cars whose pattern changes are stepped again with the
    switch located (:func:`located_step`). Returns the states and patterns at the end."""
    tables, levels = physics.stepper.tables, physics.stepper.levels
    x1 = _step_map(tables, p, levels, x, f0, f1, za, zb)
    if settings.linear_contact:
        return x1, p.copy()
    p1 = car.pattern(x1, zb, (zb - za) / settings.dt)
    for r in np.flatnonzero(p1 != p):
        x1[r], p1[r] = located_step(physics, car, x[r], int(p[r]), za[r], zb[r], f0[r], f1[r])
    return x1, p1


def physics_period(settings: PeriodSettings, physics: Physics, z: np.ndarray, pattern: np.ndarray,
                   zr: np.ndarray, act: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The K physics steps of a control period from states ``z (N, n)`` in patterns ``pattern (N,)``, with the
    road ``zr`` and the actuator ``act`` at the samples ``(N, K+1, nc)``: the states ``(N, K, n)`` and patterns
    ``(N, K)`` after each step. Active: ``act`` is a force between body and wheel; semi-active: a damping
    coefficient, whose deviation from the linear damping is held at its value at the step's start."""
    car = _Car.of(physics)
    N, K = zr.shape[0], settings.K
    state_forces = settings.semi_active or physics.model.nonlinear
    Z, P = np.empty((N, K, z.shape[1])), np.empty((N, K), dtype=np.int64)
    x, p = z, pattern
    for i in range(K):
        za, zb = zr[:, i], zr[:, i + 1]
        if settings.semi_active:
            f0 = f1 = np.zeros_like(za)
            damping: np.ndarray | None = act[:, i] - physics.c_nominal
        else:
            f0, f1, damping = act[:, i], act[:, i + 1], None
        if state_forces:  # predictor-corrector: the force at the start, then at the predicted end
            fs = car.state_force(x, damping)
            predicted, _ = physics_step(settings, physics, car, x, p, za, zb, f0 + fs, f1 + fs)
            x, p = physics_step(settings, physics, car, x, p, za, zb, f0 + fs,
                                f1 + car.state_force(predicted, damping))
        else:
            x, p = physics_step(settings, physics, car, x, p, za, zb, f0, f1)
        Z[:, i], P[:, i] = x, p
    return Z, P


# ---- 4: signals at the physics samples ---------------------------------------------------------------
def period_signals(settings: PeriodSettings, physics: Physics, Z: np.ndarray, P: np.ndarray, act: np.ndarray,
                   zr: np.ndarray) -> dict[str, np.ndarray]:
    """The signals at the physics samples 1..K of a period (sample ``i`` is the state ``Z[:, i]``):

    ``acc``, ``weighted`` (N, channels, K): each comfort channel's acceleration and its weighted value;
    ``travel``, ``rate``, ``tire``, ``device``, ``airborne`` (N, K, nc): suspension travel (m), its rate (m/s),
    tire force (N, 0 off the road), device force (N: the actuator's, or a semi-active device's
    ``-c * rate``), tire off the road; ``xdot`` (N, K, n_car): the car's state derivative."""
    m, car = physics.model, _Car.of(physics)
    n_car = m.n_car
    dzr = np.diff(zr, axis=1) / settings.dt  # the road's rate over each step (first-order hold)
    z_road = zr[:, 1:]
    a = act[:, 1:]
    if settings.semi_active:
        force = car.state_force(Z, a - physics.c_nominal)
    else:
        force = a + car.state_force(Z, None)
    u = np.concatenate([force, z_road, dzr, np.ones(Z.shape[:2] + (1,))], axis=-1)
    AB = [m.continuous(p) for p in range(m.n_patterns)]
    A = np.stack([A[:n_car] for A, _ in AB])[P]  # (N, K, n_car, n)
    B = np.stack([B[:n_car] for _, B in AB])[P]
    xdot = np.einsum("nkij,nkj->nki", A, Z) + np.einsum("nkij,nkj->nki", B, u)
    acc, weighted = [], []
    for j, (ch, sl) in enumerate(zip(m.channels, m.filter_slices, strict=True)):
        _, _, Cw, Dw = weighting_state_space(ch.weighting)
        a_j = xdot @ m.signal_row(j)
        acc.append(a_j)
        weighted.append(Z[..., sl] @ np.asarray(Cw)[0] + float(np.asarray(Dw)[0, 0]) * a_j)
    on = ((P[..., None] >> np.arange(len(car.static))) & 1).astype(bool)
    tire = np.where(on, np.maximum(car.tire_force(Z[..., :n_car], z_road, dzr), 0.0), 0.0)
    rate = car.travel_rate(Z)
    return {"acc": np.stack(acc, axis=1), "weighted": np.stack(weighted, axis=1), "travel": car.travel(Z),
            "rate": rate, "tire": tire, "device": -a * rate if settings.semi_active else a.copy(),
            "airborne": ~on, "xdot": xdot}


# ---- 5: reward ---------------------------------------------------------------------------------------
def reward_terms(settings: PeriodSettings, physics: Physics, sig: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The reward terms of :data:`REWARD_TERMS`, each the mean over the period's samples of a squared signal."""
    static = physics.model.static_loads
    N = sig["travel"].shape[0]
    terms = {name: np.zeros(N) for name in REWARD_TERMS}
    for j, ch in enumerate(physics.vehicle.comfort):
        terms[ch.term] = np.mean(sig["weighted"][:, j] ** 2, axis=1)
    terms["tire_load"] = np.mean(np.sum((sig["tire"] / static - 1.0) ** 2, axis=2), axis=1)
    terms["travel"] = np.mean(np.sum((sig["travel"] / settings.travel_limit) ** 2, axis=2), axis=1)
    if not settings.semi_active:
        terms["effort"] = np.mean(np.sum((sig["device"] / settings.max_force) ** 2, axis=2), axis=1)
    terms["airborne"] = np.mean(sig["airborne"].any(axis=2), axis=1)
    return terms


def reward(settings: PeriodSettings, terms: dict[str, np.ndarray]) -> np.ndarray:
    return -sum(w * terms[name] for name, w in zip(REWARD_TERMS, settings.weights, strict=True))  # type: ignore[return-value]


def bump_stop_fraction(physics: Physics, travel: np.ndarray) -> np.ndarray:
    """The fraction of the period's samples with any corner's travel beyond its bump stops."""
    lo = np.array([-c.bump_stops.compression if c.bump_stops else -np.inf for c in physics.model.car.corners])
    hi = np.array([c.bump_stops.extension if c.bump_stops else np.inf for c in physics.model.car.corners])
    return np.mean(((travel > hi) | (travel < lo)).any(axis=2), axis=1)


# ---- 6: observation ----------------------------------------------------------------------------------
def observation(settings: PeriodSettings, physics: Physics, sig: dict[str, np.ndarray], z_end: np.ndarray,
                zr_end: np.ndarray, last_action: np.ndarray, preview: np.ndarray | None) -> np.ndarray:
    """The observation at the end of the period (noise-free): the measured channels over their scales (the
    sensors: per corner the body point's acceleration and velocity, the travel, its rate, the wheel's
    acceleration, then each rotational dof's rate; or the state: the car state, the road under each wheel, the
    comfort-filter states), the clipped action, the preview heights ahead of each wheel over their scale."""
    car, n_car = _Car.of(physics), physics.model.n_car
    nb, nd = car.nb, car.nd
    if settings.obs_state:
        measured = np.concatenate([z_end[:, :n_car], zr_end, z_end[:, n_car:]], axis=1)
    else:
        xdot_end = sig["xdot"][:, -1]
        S_body = car.S[:, :nb]
        rot = [nd + physics.model.car.body_dofs.index(d) for d in physics.vehicle.rotational_dofs]
        measured = np.concatenate([xdot_end[:, nd : nd + nb] @ S_body.T, z_end[:, nd : nd + nb] @ S_body.T,
                                   sig["travel"][:, -1], sig["rate"][:, -1], xdot_end[:, nd + nb : 2 * nd],
                                   z_end[:, rot]], axis=1)
    parts = [measured, last_action]
    if preview is not None and settings.n_preview:
        parts.append(preview.reshape(len(measured), -1))
    return np.concatenate(parts, axis=1) / settings.obs_scales


# ---- the period --------------------------------------------------------------------------------------
def reference_step(settings: PeriodSettings, physics: Physics, state: CoreState, action: np.ndarray,
                   road: EpisodeRoad) -> tuple[CoreState, PeriodResult]:
    """One control period of N envs of one parameter set ``physics`` from ``state`` with ``action (N, nc)`` on
    their ``road``: the new state and the period's observation, reward, terms and info (see the module)."""
    action = np.asarray(action, dtype=float)
    if not np.all(np.isfinite(action)):
        raise ValueError(f"action must be finite, got {action!r}")
    if np.any(state.k >= settings.n_ctrl):
        raise RuntimeError("stepped past the episode's road; reset first")
    N, K = action.shape[0], settings.K
    # 1, 2: the action, the actuator at the samples
    a = np.clip(action, -1.0, 1.0)
    target, command = actuator_command(settings, a, state.command)
    act = target[:, None, :] + (state.force - target)[:, None, :] * settings.decay[None, :, None]
    # 3: the physics on the road of this period's samples
    first = settings.n_warm + state.k * K
    zr = road.heights[np.arange(N)[:, None], first[:, None] + np.arange(K + 1)]  # (N, K+1, nc)
    Z, P = physics_period(settings, physics, state.z, state.pattern, zr, act)
    # 4, 5: signals and reward
    sig = period_signals(settings, physics, Z, P, act, zr)
    terms = reward_terms(settings, physics, sig)
    rw = reward(settings, terms)
    static = physics.model.static_loads
    corner_means = np.concatenate([np.mean((sig["tire"] / static - 1.0) ** 2, axis=1),
                                   np.mean((sig["travel"] / settings.travel_limit) ** 2, axis=1)], axis=1)
    # 6: the observation (its preview at the next control step)
    preview = None
    if settings.n_preview:
        preview = road.preview[np.arange(N), np.minimum(state.k + 1, road.preview.shape[1] - 1)]
    z_end = Z[:, -1]
    obs = observation(settings, physics, sig, z_end, zr[:, K], a, preview)
    # the info signals
    acc = sig["acc"]
    info: dict[str, Any] = {
        "reward_terms": terms,
        "cost": {**{name: terms[name] for name in COST_TERMS}, "bump_stop": bump_stop_fraction(physics, sig["travel"])},
        "body_acceleration": acc[:, 0, -1], "weighted_acceleration": sig["weighted"][:, 0, -1],
        **{f"{ch.signal}_acceleration": acc[:, j, -1] for j, ch in enumerate(physics.vehicle.comfort) if j},
        "body_acceleration_samples": acc[:, 0].copy(),
        "wheel_acceleration": sig["xdot"][:, -1, physics.model.car.n_dof + len(physics.model.car.body_dofs):],
        "tire_force": sig["tire"][:, -1], "travel": sig["travel"][:, -1], "travel_rate": sig["rate"][:, -1],
        "actuator_force": sig["device"][:, -1], "contact": ~sig["airborne"][:, -1], "clipped_action": action - a,
    }
    # 7: the episode's records (from control step 0 on) and the new state
    live = state.k >= 0
    means = np.concatenate([np.stack([terms[name] for name in REWARD_TERMS], axis=1), corner_means], axis=1)
    maxima = np.stack([sig["travel"].max(axis=1), (-sig["travel"]).max(axis=1),
                       (1.0 - sig["tire"] / static).max(axis=1)], axis=1)
    power = np.sum(sig["device"] * sig["rate"], axis=(1, 2))
    new = CoreState(
        z=z_end.copy(), pattern=P[:, -1].copy(), k=state.k + 1, force=act[:, K].copy(), command=command.copy(),
        last_action=a, record_means=state.record_means + np.where(live[:, None], means, 0.0),
        record_maxima=np.where(live[:, None, None], np.maximum(state.record_maxima, maxima), state.record_maxima),
        record_power=state.record_power + np.where(live, power, 0.0), record_steps=state.record_steps + live)
    return new, PeriodResult(obs, rw, terms, info, corner_means, acc[:, 0].copy())


def rest_state(settings: PeriodSettings, physics: Physics, road: EpisodeRoad) -> CoreState:
    """The state at a reset, before the warm-up: at rest in static equilibrium on the road under the wheels,
    every tire on the road, at control step ``-n_warm / K``, the passive actuator, empty records."""
    N, nc = road.heights.shape[0], road.heights.shape[2]
    z = physics.model.static_state(road.heights[:, 0])
    zeros = np.zeros((N, nc))
    force = np.tile(physics.c_nominal, (N, 1)) if settings.semi_active else zeros
    return CoreState(z=z, pattern=np.full(N, physics.model.full_contact, dtype=np.int64),
                     k=np.full(N, -(settings.n_warm // settings.K), dtype=np.int64), force=force.copy(),
                     command=zeros.copy(), last_action=zeros.copy(),
                     record_means=np.zeros((N, len(REWARD_TERMS) + 2 * nc)), record_maxima=np.full((N, 3, nc), -np.inf),
                     record_power=np.zeros(N), record_steps=np.zeros(N, dtype=np.int64))
