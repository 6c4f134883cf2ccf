r"""Sampling MPC (MPPI) around the LQR, rolled out on the env's own compiled step.

Why sampling
------------
What binds on the hard tasks is non-smooth: bump stops (a stiff spring that engages at +-60 mm), a tire
that leaves the road (one-sided contact), the reward's airborne term (a fraction of samples) and the
actuator's saturation. A sampling MPC needs no derivative of any of them: each candidate plan is driven
through the package's one physics core (a *probe* :class:`~suspension_env.envs.core.SuspensionCore` of the
env's config, as :class:`~.lookahead.Lookahead` builds it: the same compiled kernels, contact events, bump
stops and reward), so its prediction model has every nonlinearity the env has and its cost is the env's
reward itself. The constraints are priced exactly as the reward prices them, because they *are* the
reward: no limit, margin or penalty of its own. An iterated linearisation (SQP / RTI with OSQP) would
need a contact pattern per step and a smoothed airborne indicator, and a QP per iteration; the QP MPC on the
linear model (no stops, no lift-off, soft limits with a penalty of its own) is kept as
:class:`~.mpc_qp.LinearMPC` (it lost to the LQR where the constraints bind, issue 24).

The plan
--------
Every control period, for each env: ``M`` sequences of action perturbations ``v_j = (v_j0 .. v_j,H-1)``
(``samples``) are added to the action of a feedback policy, the *base*: the (clipped) LQR, or the preview
LQR with preview, designed with the weights ``lqr_reward`` (default: the env's). Candidate ``j`` is rolled
out for ``H`` periods (``horizon``) with ``a_k = clip(pi(x_k) + v_jk, -1, 1)`` and scored

    S_j = mean over the road futures of [ - sum_k r_k  +  terminal * x~_H' P_pi x~_H / T ]

with ``r_k`` the env's reward of period ``k`` and ``P_pi`` the cost-to-go of following the base policy
forever on the linear model, priced by the *env's* reward weights (a discrete Lyapunov equation on the
base's closed loop; for the LQR of the env's own weights it is the Riccati solution ``P``); ``/ T``:
the design's cost is integrated over a period, the reward is a per-period mean. With ``terminal_cost="design"``
``P_pi`` is instead the base LQR's own Riccati solution, priced by its design weights ``lqr_reward``: where a
task's tuned LQR raised a weight (travel, for the bump stops a short horizon does not see coming), the tuned
weights are the better estimate of what follows the horizon, and a short horizon priced by the env's weights
pulls the action back toward the untuned design (quarter_severe, below). The plan is the MPPI
average ``U = sum_j w_j v_j / sum_j w_j``, ``w_j = exp(-(S_j - min S) / (temperature (max S - min S)))``
(the temperature is relative to the spread of the costs, so it does not depend on the task's scale), and
``iterations`` rounds resample around it. The applied action is ``clip(pi(x_0) + U_0)``; the plan, shifted
one period, is the next step's centre. The candidates always include the centre (no noise) and the base
policy itself (``v = 0``), and the perturbations are smooth in time (AR(1), ``noise_correlation``).
Without noise (``noise = 0``) every candidate is the base policy and the action is the LQR's exactly; with
the env's own weights and nothing binding, the LQR's action is the minimizer of the linear model's
horizon cost, so the MPC departs from it where the model that the probe adds (stops, contact, saturation,
the reward's own sampling) says it should.

The road
--------
Without preview the controller knows the road under the wheels now and in the past. The prediction is
the road's own stochastic model: an ISO 8608 road of waviness 2 is a random walk in height, whose
increments per period are white with a variance set by the road class and the speed. Its state (the
last increment) and its parameters (the increments' variance and their lag-one correlation ``rho``,
clipped to ``[0, 0.95]``) are estimated from the observed heights by exponentially weighted averages with
time constant ``road_memory``. The futures rolled out are ``road_samples`` draws of the model, shared by
every candidate (common random numbers, antithetic pairs): the mean ``d_k = rho^(k+1) d_0`` plus AR(1)
innovations; ``road_samples = 1`` is the mean future alone. The road is linear in time over each period.
With preview (:class:`PreviewMPC`) the heights ahead are the observed ones, interpolated at every physics
sample of the horizon (as :class:`~.lqr.PreviewLQR` interpolates them at every period), and beyond the
farthest preview point the model's futures continue from the last previewed height.

What the probe does not see: domain randomization and reset-time vehicle overrides (the nominal car, as
for the LQR), an actuator lag (refused: the actuator's force is not observed), observation noise (the
observation is taken as the state). A rate limit is kept: ``predict``'s recurrent state is the last
commanded force, which the probe starts from.

Measured
--------
Returns on development seeds (never the held-out 9 000 000 - 9 999 999), 16 episodes from seed 1 000 000,
the native vector env, paired differences with 95 % t intervals (``benchmarks/mpc_timing.py --returns``);
``lqr_t40`` is the LQR with the travel weight raised from 8 to 40 (issue 24's tuned LQR), ``mpc_t40`` the
MPC around it (``lqr_reward={"travel": 40}``); defaults otherwise:

===================================  ========  ========  ========  ===========================  ===========================
task (episode)                       lqr       lqr_t40   mpc       mpc - lqr                    mpc - lqr_t40
===================================  ========  ========  ========  ===========================  ===========================
quarter_severe (10 s)                -52863    -49971    -49043    +3821 [+2178, +5463]         +928 [+424, +1433]
quarter_severe (5 s)                 -27201    -25681    -25248    +1953 [+607, +3300]          +433 [+28, +838]
quarter_severe (5 s), ``mpc_t40``                        -25162                                 +520 [+129, +910]
quarter_course (10 s) [#]_           -9240     -9184     -8954     +286 [+182, +390]            +229 [+148, +311]
quarter_course (10 s), ``mpc_t40``                       -8911     +330 [+205, +455]            +273 [+179, +367]
===================================  ========  ========  ========  ===========================  ===========================

.. [#] the course drawn per episode seed (``road.events: {random: ...}``).

quarter_preview (5 s): ``mpc_preview`` -683.4 against ``lqr_preview`` -683.4, +0.0 [-0.0, +0.0]: a tie,
as it must be there. Nothing binds on that task (the preview LQR's force stays below 0.67 of max_force, no
tire leaves the road, the sedan has no bump stops and a linear damper), so the task is the linear-quadratic
problem whose optimum, given the same preview and the same road model beyond it, *is* the preview LQR; every
perturbed candidate costs more than the base in the probe and the MPPI average stays within 6e-4 of it.

What the road model's futures buy (quarter_severe, 10 s, the same seeds, around the travel-40 LQR, H 10,
8 samples): 2 sampled futures against the mean future alone +1052 [-25, +2128]; a longer horizon with them
(H 20, 8 samples, 2 futures) +252 [+37, +467] over ``lqr_t40``. The real-time variant ``mpc_rt`` (H 5, 8
samples, the mean future): +748 [+288, +1208] over ``lqr`` but -2144 [-3349, -939] below ``lqr_t40``; around
the travel-40 LQR -486 [-1161, +189] against it (a tie): its horizon is too short to see a stop coming. On
quarter_course (10 s, the same seeds) the short horizon is enough: ``mpc_rt`` -8936, +304 [+202, +407] over
``lqr`` and +248 [+158, +337] over ``lqr_t40``; around the travel-40 LQR -8870, +314 [+206, +422] over it. The
best horizon is the task's: a parameter for the tuner.

Tuned (``suspension-env tune --controller mpc_rt``; its space in :mod:`suspension_env.benchmark.spaces`): around
quarter_severe's tuned LQR, with the default ``terminal_cost="reward"`` every perturbation cost return on the 32
training episodes from seed 1 000 000 (``mpc_rt`` -575 [-1069, -81] below the tuned LQR; H 8 x 16 samples -361
[-803, +81]): the short horizon, priced by the env's weights, pulled the action back toward the untuned LQR.
Priced by the base's design weights (``"design"``) the same sizes gave +61 [-190, +311] and +228 [-12, +468]. The
shipped design (12 TPE trials, then coordinate sweeps to convergence with a 1e-4 gain tolerance, 13 rounds:
``"design"``, terminal 1.44, H 4 x 12, noise 0.92; re-polished with its samples held at 16, ``tune --from-shipped
--fix samples=16``: H 5 x 16, noise 0.83) returns +658.4 [+360.6, +956.1] over the tuned LQR on the task's 32
held-out episodes (``benchmarks/mpc_heldout.py``); on quarter_course the tuned ``mpc_rt`` (H 6 x 16, its terminal
cost priced by the reward) +345.0 [+248.4, +441.6].

Time per env-step, the single env, on this machine's 2 cores shared with other work (load 4.5 while
measured; ``benchmarks/mpc_timing.py --episodes 1``), median / p95 / max in ms, beside the LQR's 0.13-0.21
and the env's 0.08-0.24 (medians):

===============  ========================  ====================  ====================
variant          H x samples x futures     quarter_severe        quarter_class_c
===============  ========================  ====================  ====================
``mpc``          20 x 32 x 4               50.5 / 80.2 / 108     22.3 / 28.5 / 48.5
``mpc_rt``       5 x 8 x 1                 2.18 / 4.21 / 40.1    2.43 / 6.67 / 98.8
===============  ========================  ====================  ====================

``mpc_rt``'s p95 fits the 10 ms control period; its max does not (an occasional pause of the shared
machine or a probe of exact physics steps). On quarter_severe most of ``mpc``'s time is the probe's exact
physics steps over stops and lift-off; for a small batch most of ``mpc_rt``'s is the probe's per-call
overhead (about 0.4 ms per period rolled out), so its time grows with the horizon more than with the
samples (H 12 x 8 x 2: 10.8 / 14.4). A batch shares the probe: 16 envs of quarter_severe take 50 ms per
env-step each with ``mpc`` (1.6 with ``mpc_rt``), under a load of 5 - 11.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np
import scipy.linalg

from ..blas import one_blas_thread
from ..envs.config import RewardConfig
from ..envs.core import SuspensionCore
from ..validation import FLOAT_BYTES, MAX_BYTES, check_choice, check_int, check_real
from .base import Controller
from .lqr import LQR, LQRDesign, PreviewLQR, lqr_design
from .mpc_qp import FORMULATIONS, LinearMPC, PreviewLinearMPC, prediction, qp_template, qp_values

#: the largest number of candidate plans per iteration (each is a car in the probe's batch, per road future)
MAX_SAMPLES = 4096
#: how the terminal cost prices the base policy's cost-to-go (``MPC``'s ``terminal_cost``)
TERMINAL_COSTS = ("reward", "design")
#: the largest number of road futures per candidate
MAX_ROAD_SAMPLES = 256
RHO_MAX = 0.95  # the largest lag-one correlation of the road increments the road model uses


# ---- argument checks ------------------------------------------------------------------------------------------


def _int_in(name: str, value: Any, low: int, high: int | None = None) -> int:
    out = check_int(name, value, minimum=None)
    if out < low or (high is not None and out > high):
        allowed = f"an integer >= {low}" if high is None else f"an integer from {low} to {high}"
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    return out


def _real_in(name: str, value: Any, low: float, high: float, *, open_low: bool = False,
             open_high: bool = False) -> float:
    return check_real(name, value, low, high, open_min=open_low, open_max=open_high,
                      allowed=f"a real number in {'(' if open_low else '['}{low:g}, {high:g}{')' if open_high else ']'}")


# ---- the base policy's cost-to-go under the env's reward -------------------------------------------------------


def closed_loop_value(base: LQRDesign, priced: LQRDesign) -> np.ndarray:
    """``P_pi``: the cost-to-go ``X' P_pi X`` (SI, integrated over the periods) of following ``base``'s feedback
    forever on the linear model, with the stage cost of ``priced`` (the same vehicle and period; its weights are
    the env's reward's). ``X = x~`` without preview, ``[x~, D]`` with ``base.preview_steps`` periods of preview
    (the increments shift, a new zero-mean one enters). A discrete Lyapunov equation on the closed loop; when
    ``base`` is the LQR of ``priced``'s own weights it is that LQR's Riccati solution."""
    pc = priced.period_cost()
    n, nc = pc.Bd.shape
    Np = base.preview_steps
    nD = Np * nc
    if Np:
        E1 = np.zeros((nc, nD))
        E1[:, :nc] = np.eye(nc)
        A = np.block([[pc.Ad, pc.Ed @ E1], [np.zeros((nD, n)), np.eye(nD, k=nc)]])
        B = np.concatenate([pc.Bd, np.zeros((nD, nc))])
        Q = np.block([[pc.Qxx, pc.Qxd @ E1], [E1.T @ pc.Qxd.T, E1.T @ pc.Qdd @ E1]])
        N = np.concatenate([pc.Qxf, E1.T @ pc.Qfd.T])
        K = np.concatenate([base.K, base.Kd], axis=1)
    else:
        A, B, Q, N, K = pc.Ad, pc.Bd, pc.Qxx, pc.Qxf, base.K
    Acl = A - B @ K
    Qcl = Q - N @ K - K.T @ N.T + K.T @ pc.Qff @ K
    if np.max(np.abs(np.linalg.eigvals(Acl))) >= 1.0:
        raise ValueError("the base LQR (lqr_reward) does not stabilize the linear model; its cost-to-go is infinite")
    one_blas_thread()
    P = scipy.linalg.solve_discrete_lyapunov(Acl.T, 0.5 * (Qcl + Qcl.T))
    return 0.5 * (P + P.T)


# ---- the road's stochastic model -------------------------------------------------------------------------------


class RoadModel:
    """The road under each wheel as a random walk whose increments per control period are AR(1), with its state
    and parameters estimated from the observed heights (per env of a batch; see the module docstring).

    ``update(zr, new)`` takes the heights observed now ``(N, nc)`` (``new``: the envs starting an episode, whose
    history is forgotten); ``mean_increments(P)`` the predicted increments ``(N, P, nc)``; ``innovation_std``
    the standard deviation of a period's innovation ``(N, nc)``; ``rho`` the lag-one correlation ``(N, nc)``.
    """

    def __init__(self, period: float, memory: float) -> None:
        self.beta = float(np.exp(-period / memory))  # the weight of the past per period
        self.n = 0

    def _alloc(self, N: int, nc: int) -> None:
        self.n = N
        self.last = np.zeros((N, nc))  # the height observed last
        self.d = np.zeros((N, nc))  # the last increment
        self.s0 = np.zeros((N, nc))  # weighted sums of d_k^2 and d_k d_(k-1), and their weights
        self.s1 = np.zeros((N, nc))
        self.w0 = np.zeros((N, 1))
        self.w1 = np.zeros((N, 1))
        self.seen = np.zeros(N, dtype=np.int64)  # heights observed this episode

    def update(self, zr: np.ndarray, new: np.ndarray | None = None) -> None:
        N, nc = zr.shape
        if self.n != N or self.last.shape[1] != nc:
            self._alloc(N, nc)
            new = np.ones(N, dtype=bool)
        if new is not None and new.any():
            for a in (self.last, self.d, self.s0, self.s1, self.w0, self.w1):
                a[new] = 0.0
            self.seen[new] = 0
        b = self.beta
        has = self.seen >= 1
        d = np.where(has[:, None], zr - self.last, 0.0)
        two = (self.seen >= 2)[:, None]
        self.s1 = np.where(two, b * self.s1 + d * self.d, self.s1)
        self.w1 = np.where(two, b * self.w1 + 1.0, self.w1)
        self.s0 = np.where(has[:, None], b * self.s0 + d * d, self.s0)
        self.w0 = np.where(has[:, None], b * self.w0 + 1.0, self.w0)
        self.d = d
        self.last = zr.copy()
        self.seen += 1

    @property
    def variance(self) -> np.ndarray:
        """The increments' variance per period ``(N, nc)`` (0 before two heights were seen)."""
        return np.divide(self.s0, self.w0, out=np.zeros_like(self.s0), where=self.w0 > 0)

    @property
    def rho(self) -> np.ndarray:
        c1 = np.divide(self.s1, self.w1, out=np.zeros_like(self.s1), where=self.w1 > 0)
        var = self.variance
        r = np.divide(c1, var, out=np.zeros_like(c1), where=var > 0)
        return np.clip(r, 0.0, RHO_MAX)

    @property
    def innovation_std(self) -> np.ndarray:
        return np.sqrt(self.variance * (1.0 - self.rho**2))

    def mean_increments(self, periods: int) -> np.ndarray:
        """``(N, periods, nc)``: ``E[d_k] = rho^(k+1) d_0`` for ``k = 0 .. periods - 1``."""
        powers = self.rho[:, None, :] ** np.arange(1, periods + 1)[None, :, None]
        return powers * self.d[:, None, :]


def ar1_paths(rng: np.random.Generator, count: int, steps: int, width: int, rho: float) -> np.ndarray:
    """``(count, steps, width)`` standard AR(1) paths (unit stationary variance, correlation ``rho`` between
    consecutive steps); antithetic: the second half of the paths is minus the first (``count`` even)."""
    pairs = (count + 1) // 2
    w = rng.standard_normal((pairs, steps, width))
    out = np.empty_like(w)
    out[:, 0] = w[:, 0]
    s = np.sqrt(1.0 - rho * rho)
    for k in range(1, steps):
        out[:, k] = rho * out[:, k - 1] + s * w[:, k]
    return np.concatenate([out, -out])[:count]


# ---- the controllers -----------------------------------------------------------------------------------------


class MPC(Controller):
    """Sampling MPC (MPPI) around the LQR on the env's own compiled step (see the module docstring).

    Needs observation mode ``"state"``. Its cost is the env's reward over ``horizon`` periods plus the base
    LQR's cost-to-go; its model the env's physics (a probe core of the env's config). With ``noise = 0`` its
    action is the base LQR's. With an ``actuator.rate_limit`` it is recurrent (``self.recurrent``):
    ``predict``'s state is the last commanded force of each env, ``(N, nc)`` in N (None or ``episode_start``
    start from 0, as the env does). Between calls it keeps, per env of the batch, its plan and its road
    estimate (``episode_start`` forgets them; a batch of another size starts afresh). Its random draws come
    from its own generator (``seed``), restarted whenever every env of the batch starts an episode, and are
    shared by the envs of a batch, so a batch acts as one controller per env would. ``timing()`` reports the
    time per env-step.

    Parameters (search ranges for tuning in brackets)
    ----------
    env : the environment (single or vector)
    horizon : prediction horizon in control periods (integer >= 1, default 20; bounded by the memory of the
        probe, ``validation.MAX_BYTES``) [5, 60]
    samples : candidate plans per iteration, the centre and the base policy included (integer 1 to
        :data:`MAX_SAMPLES`, default 32) [8, 128, log]
    iterations : sampling rounds per control period (integer 1 to 20, default 1) [1, 3]
    noise : standard deviation of the action perturbations, in action units (force / max_force, or the
        semi-active coefficient's scaled action; a real in [0, 2], default 0.3) [0.05, 1.0, log]
    noise_correlation : correlation of a perturbation between consecutive periods (AR(1); in [0, 1), default
        0.8) [0, 0.95]
    temperature : MPPI temperature relative to the spread of the candidates' costs (a real in (0, 100],
        default 0.1; small: the best candidate) [0.01, 1, log]
    road_samples : road futures per candidate, drawn from the road model (integer 1 to
        :data:`MAX_ROAD_SAMPLES`, default 4; 1: the mean future) [1, 8]
    road_memory : time constant of the road model's estimates, s (a real in (0, 3600], default 1.0)
        [0.1, 10, log]
    terminal : weight of the base policy's cost-to-go at the horizon's end (a real in [0, 100], default 1)
        [0.25, 4, log]
    terminal_cost : how that cost-to-go is priced: ``"reward"`` (default), following the base forever priced by the
        env's reward weights (``P_pi``); ``"design"``, the base LQR's own Riccati cost-to-go, priced by its design
        weights ``lqr_reward`` (the same with the env's weights) ["reward", "design"]
    lqr_reward : design weights of the base LQR, a :class:`RewardConfig` or a mapping of weights replacing the
        env's (default: the env's), as for :class:`~.lqr.LQR`; the MPC's cost stays the env's reward [the LQR's
        own ranges, e.g. travel in [2, 200], log]
    seed : seed of the perturbations and road futures (integer >= 0, default 0)
    """

    residual_base = False  # a probe rollout of samples x road futures per car and step: too slow for training

    name = "mpc"
    needs_state = True

    def __init__(self, env: Any, horizon: int = 20, samples: int = 32, *, iterations: int = 1, noise: float = 0.3,
                 noise_correlation: float = 0.8, temperature: float = 0.1, road_samples: int = 4,
                 road_memory: float = 1.0, terminal: float = 1.0, terminal_cost: str = "reward",
                 lqr_reward: RewardConfig | dict[str, float] | None = None, seed: int = 0) -> None:
        Controller.__init__(self, env)
        self.reader.state(np.zeros((1, self.reader.n_obs)), "MPC")  # the LQR's clear error, before any work
        self._setup(env, LQR(env, reward=lqr_reward), horizon=horizon, samples=samples, iterations=iterations,
                    noise=noise, noise_correlation=noise_correlation, temperature=temperature,
                    road_samples=road_samples, road_memory=road_memory, terminal=terminal,
                    terminal_cost=terminal_cost, seed=seed)

    # ---- construction ---------------------------------------------------------------------------------------
    def _setup(self, env: Any, base: LQR, **kw: Any) -> None:
        self.horizon = _int_in("horizon", kw["horizon"], 1)
        self.samples = _int_in("samples", kw["samples"], 1, MAX_SAMPLES)
        self.iterations = _int_in("iterations", kw["iterations"], 1, 20)
        self.noise = _real_in("noise", kw["noise"], 0.0, 2.0)
        self.noise_correlation = _real_in("noise_correlation", kw["noise_correlation"], 0.0, 1.0, open_high=True)
        self.temperature = _real_in("temperature", kw["temperature"], 0.0, 100.0, open_low=True)
        self.road_samples = _int_in("road_samples", kw["road_samples"], 1, MAX_ROAD_SAMPLES)
        self.road_memory = _real_in("road_memory", kw["road_memory"], 0.0, 3600.0, open_low=True)
        self.terminal = _real_in("terminal", kw["terminal"], 0.0, 100.0)
        self.terminal_cost = check_choice("terminal_cost", kw["terminal_cost"], TERMINAL_COSTS)
        self.seed = _int_in("seed", kw["seed"], 0)
        L = self.layout
        act = L.actuator
        if act.lag > 0:
            raise ValueError(f"the MPC starts its rollouts from the commanded force (the actuator's force is not "
                             f"observed); this env has actuator.lag = {float(act.lag):g} s: set actuator.lag 0, or "
                             "use a controller that does not predict the force")
        self.lqr = base
        self.design = base.design
        self.reward = base.reward  # the base's design weights
        T = L.period
        self.period = T
        self.K = int(L.config.n_sub)
        self.preview_steps = self.design.preview_steps
        priced = lqr_design(L.params, L.config.reward, period=T, seat=L.config.seat,
                            travel_limit=float(L.config.travel_limit), max_force=float(act.max_force),
                            semi_active=L.semi_active)
        # SI, integrated over periods: the base's cost-to-go priced by the env's reward, or by its own design weights
        self.value = closed_loop_value(self.design, priced if self.terminal_cost == "reward" else self.design)
        self.semi_active = L.semi_active
        self.recurrent = (not L.semi_active) and act.rate_limit is not None
        car = L.car
        self._nd = car.n_dof
        self._travel_map = car.travel_map
        self._G = self.design.G
        self._n_state = self._G.shape[0]
        self._check_memory(max(1, int(getattr(_core_of(env), "num_envs", 1))))
        cfg = L.config
        # the probe: the env's config (vehicle, actuator, reward, physics) for one horizon, no warm-up; its road is
        # written before every rollout, so its road section is the ISO road of the env's speeds without events
        self._probe_config = dataclasses.replace(
            cfg, episode_duration=cfg.control_period * self.horizon, warmup=0.0, info_signals=False,
            observation=dataclasses.replace(cfg.observation, noise=0.0),
            road=dataclasses.replace(cfg.road, kind="iso8608", events=()))
        self._probes: dict[int, SuspensionCore] = {}
        self._rng = np.random.default_rng(self.seed)
        self.road = RoadModel(T, self.road_memory)
        self._plan: np.ndarray | None = None  # per env: the plan's perturbations (N, H, nc)
        self.last_plan = np.zeros((0, self.horizon, self.nc))
        self.last_costs = np.zeros((0, self.samples))
        self.reset_timing()

    def _values_per_row(self, H: int) -> float:
        """float64 values one probe row takes for a horizon of ``H`` periods: the probe core's road and seat
        record at every physics sample, counted twice (building the probe packs them into one buffer while the
        originals still live: the peak, measured in tests/reliability/test_input_bounds.py), and its preview
        heights at every period, the road futures (at every sample, as heights and at the period boundaries),
        the candidate's actions and rewards and the state."""
        K, nc = self.K, self.nc
        S = H * K + 1
        Hr = H + self.preview_steps
        n_prev = len(self.layout.preview)
        return float(2 * S * (nc + 1) + (H + 1) * nc * n_prev + (Hr * K + 1) * nc + (Hr + 1) * nc + 3 * H * nc + H
                     + 4 * self._n_state + 64)

    def _check_memory(self, batch: int) -> None:
        rows = batch * self.samples * self.road_samples
        need = rows * self._values_per_row(self.horizon) * FLOAT_BYTES
        if need > MAX_BYTES:
            per = rows * (self._values_per_row(2) - self._values_per_row(1)) * FLOAT_BYTES
            most = max(0, int((MAX_BYTES - rows * self._values_per_row(0) * FLOAT_BYTES) // per))
            raise ValueError(f"horizon must be at most {most} periods for a batch of {batch} env(s) with samples "
                             f"{self.samples} and road_samples {self.road_samples}: the rollouts of horizon "
                             f"{self.horizon} take about {need / 1e9:.3g} GB ({rows} probe cars, growing linearly "
                             f"with the horizon), more than the {MAX_BYTES / 1e9:g} GB bound on the memory one "
                             "input may take (validation.MAX_BYTES); use a shorter horizon, fewer samples or fewer "
                             "road_samples")

    def _probe(self, rows: int) -> SuspensionCore:
        core = self._probes.get(rows)
        if core is None:
            core = self._probes[rows] = SuspensionCore(self._probe_config, rows)
        return core

    # ---- the base policy -------------------------------------------------------------------------------------
    def base_action(self, x: np.ndarray, zr: np.ndarray, D: np.ndarray | None = None) -> np.ndarray:
        """The base LQR's action ``(rows, nc)`` in ``[-1, 1]`` at car-plus-filter states ``x`` with the road
        ``zr`` under the wheels (and the road increments ahead ``D``, preview), realized as the LQR realizes it
        (saturated; semi-active: the clipped dissipative coefficient)."""
        force = self.design.force(x, zr, D)
        if self.semi_active:
            nd = self._nd
            rate = x[:, nd : 2 * nd] @ self._travel_map.T
            return self.coefficient_action(self.dissipative_coefficient(force - self.layout.c_nominal * rate, rate))
        return self.force_action(force)

    # ---- the road ahead --------------------------------------------------------------------------------------
    def road_mean(self, phys: np.ndarray) -> tuple[np.ndarray, int]:
        """``(heights (N, P * K + 1, nc), known)``: the mean predicted road under each wheel at every physics
        sample of ``P = horizon + preview_steps`` periods, and the periods known from the observation (0 here:
        the road model's mean beyond the current height)."""
        _, zr = self.reader.state(phys, "MPC")
        P = self.horizon + self.preview_steps
        d = self.road.mean_increments(P)  # (N, P, nc)
        bounds = np.concatenate([zr[:, None, :], zr[:, None, :] + np.cumsum(d, axis=1)], axis=1)
        return self._samples_from_bounds(bounds), 0

    def _samples_from_bounds(self, bounds: np.ndarray) -> np.ndarray:
        """Heights at the period boundaries ``(N, P + 1, nc)`` to every physics sample ``(N, P K + 1, nc)``
        (linear in time over each period)."""
        K = self.K
        frac = np.arange(K) / K
        a, b = bounds[:, :-1], bounds[:, 1:]
        inner = a[:, :, None, :] + (b - a)[:, :, None, :] * frac[None, None, :, None]  # (N, P, K, nc)
        N, P, _, nc = inner.shape
        return np.concatenate([inner.reshape(N, P * K, nc), bounds[:, -1:]], axis=1)

    def road_futures(self, phys: np.ndarray, innovations: np.ndarray) -> np.ndarray:
        """``(N, R, P K + 1, nc)``: the road futures rolled out, the mean plus the road model's innovations
        ``innovations`` (standard, ``(R, P, nc)``) from the first period the observation does not give."""
        mean, known = self.road_mean(phys)
        N, S, nc = mean.shape
        P = (S - 1) // self.K
        R = innovations.shape[0]
        if P - known <= 0 or not np.any(innovations):
            return np.broadcast_to(mean[:, None], (N, R, S, nc)).copy()
        std = self.road.innovation_std  # (N, nc)
        rho = self.road.rho  # (N, nc)
        # AR(1) increments of the innovations' part: e_k = rho e_(k-1) + std w_k, summed into heights
        w = innovations[None, :, : P - known, :] * std[:, None, None, :]  # (N, R, P - known, nc)
        e = np.empty_like(w)
        e[:, :, 0] = w[:, :, 0]
        for k in range(1, P - known):
            e[:, :, k] = rho[:, None, :] * e[:, :, k - 1] + w[:, :, k]
        dev = np.zeros((N, R, P + 1, nc))
        dev[:, :, known + 1 :] = np.cumsum(e, axis=2)
        K = self.K
        frac = np.arange(K) / K
        a, b = dev[:, :, :-1], dev[:, :, 1:]
        inner = a[:, :, :, None, :] + (b - a)[:, :, :, None, :] * frac[None, None, None, :, None]
        dev_s = np.concatenate([inner.reshape(N, R, P * K, nc), dev[:, :, -1:]], axis=2)
        return mean[:, None] + dev_s

    # ---- rollouts -----------------------------------------------------------------------------------------
    def rollout(self, phys: np.ndarray, roads: np.ndarray, perturbations: np.ndarray,
                prev: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Drive the env's own step from the observed states for ``horizon`` periods.

        ``phys`` ``(N, n)`` physical observations; ``roads`` ``(N, R, H K + 1 [+ preview_steps K], nc)`` road
        heights under each wheel at every physics sample; ``perturbations`` ``(N, M, H, nc)`` added to the base
        policy's action; ``prev`` ``(N, nc)`` the last commanded force (rate limit). Returns ``(rewards (N, R, M,
        H), final states (N, R, M, n_x), terminal cost (N, R, M))`` with the terminal cost ``x~_H' P_pi x~_H /
        T`` in reward units (not yet weighted by ``terminal``)."""
        x0, _ = self.reader.state(phys, "MPC")
        N, M, H, nc = perturbations.shape
        R = roads.shape[1]
        K, Np = self.K, self.preview_steps
        rows = N * R * M
        self._check_memory(N)
        core = self._probe(rows)
        rep = (N, R, M)
        x = np.broadcast_to(x0[:, None, None, :], (*rep, x0.shape[1])).reshape(rows, -1)
        road = np.broadcast_to(roads[:, :, None], (N, R, M, *roads.shape[2:])).reshape(rows, *roads.shape[2:])
        bounds = road[:, ::K]  # (rows, H + Np + 1, nc) heights at the period boundaries
        v = np.broadcast_to(perturbations[:, None], (N, R, M, H, nc)).reshape(rows, H, nc)
        ph = core.phys[0]
        core.z[:] = x
        dzr = (road[:, 1] - road[:, 0]) / float(self.layout.config.physics_dt)
        core.pattern[:] = ph.stepper.pattern(x, road[:, 0], dzr)
        core.k[:] = 0
        core.zr[:] = road[:, : H * K + 1]
        if self.recurrent:
            p = np.zeros((N, nc)) if prev is None else prev
            core.command[:] = np.broadcast_to(p[:, None, None], (N, R, M, nc)).reshape(rows, nc)
            core.force[:] = core.command
        rewards = np.empty((rows, H))
        for k in range(H):
            D = self._increments(bounds, k) if Np else None
            a = np.clip(self.base_action(core.z, bounds[:, k], D) + v[:, k], -1.0, 1.0)
            _, r, _ = core.step(a, arrays=False)
            rewards[:, k] = r
        xH = core.z.copy()
        X = self.design.reduced(xH, bounds[:, H])
        if Np:
            X = np.concatenate([X, self._increments(bounds, H)], axis=1)
        term = np.einsum("ri,ij,rj->r", X, self.value, X) / self.period
        return rewards.reshape(N, R, M, H), xH.reshape(N, R, M, -1), term.reshape(N, R, M)

    def _increments(self, bounds: np.ndarray, k: int) -> np.ndarray:
        """The road increments ``D_k = [d_k, .., d_(k + N_p - 1)]`` ``(rows, N_p nc)`` from the heights at the
        period boundaries ``(rows, P + 1, nc)`` (the preview LQR's shift register)."""
        Np = self.preview_steps
        d = bounds[:, k + 1 : k + Np + 1] - bounds[:, k : k + Np]
        return d.reshape(len(bounds), -1)

    # ---- per step ---------------------------------------------------------------------------------------------
    def plan(self, phys: np.ndarray, prev: np.ndarray | None = None, new: np.ndarray | None = None) -> np.ndarray:
        """The MPPI plan's first move, as actions ``(N, nc)`` in ``[-1, 1]``, from physical observations
        ``(N, n)``; ``prev`` the last commanded force (rate limit), ``new`` the envs starting an episode. Keeps
        ``last_plan`` (the perturbations ``(N, H, nc)``) and ``last_costs`` (the last round's ``S_j``)."""
        t0 = time.perf_counter()
        N, H, nc, M = len(phys), self.horizon, self.nc, self.samples
        x, zr = self.reader.state(phys, "MPC")
        if self._plan is None or len(self._plan) != N:
            self._plan = np.zeros((N, H, nc))
            new = np.ones(N, dtype=bool)
        plan = self._plan
        if new is not None and new.any():
            plan[new] = 0.0
            if new.all():  # every env starts an episode: the draws restart, so an episode's actions do not
                self._rng = np.random.default_rng(self.seed)  # depend on what the controller did before
        self.road.update(zr, new)
        D0 = self._observed_increments(phys)
        base0 = self.base_action(x, zr, D0)
        U = np.concatenate([plan[:, 1:], np.zeros((N, 1, nc))], axis=1)  # the last plan, one period on
        if self.noise > 0 and M > 1:
            P = H + self.preview_steps
            known = self.road_mean(phys)[1]
            R = self.road_samples if P > known and np.any(self.road.variance > 0) else 1  # identical futures: one
            innov = ar1_paths(self._rng, R, P, nc, 0.0) if R > 1 else np.zeros((1, P, nc))
            roads = self.road_futures(phys, innov)
            try:
                for _ in range(self.iterations):
                    eps = self.noise * ar1_paths(self._rng, max(M - 2, 0), H, nc, self.noise_correlation)
                    V = np.concatenate([U[:, None], np.zeros((N, 1, H, nc)), U[:, None] + eps[None]], axis=1)[:, :M]
                    rewards, _, term = self.rollout(phys, roads, V, prev)
                    S = (-rewards.sum(axis=3) + self.terminal * term).mean(axis=1)  # (N, M)
                    lo, hi = S.min(axis=1, keepdims=True), S.max(axis=1, keepdims=True)
                    spread = np.where(hi > lo, hi - lo, 1.0)
                    w = np.exp(-(S - lo) / (self.temperature * spread))
                    w /= w.sum(axis=1, keepdims=True)
                    U = np.einsum("nm,nmhc->nhc", w, V)
                    self.last_costs = S
                self.solves += N
            except FloatingPointError:  # a candidate the probe could not integrate: the base policy
                self.fallbacks += N
                U = np.zeros((N, H, nc))
        plan[:] = U
        self.last_plan = U.copy()
        action = np.clip(base0 + U[:, 0], -1.0, 1.0)
        dt = (time.perf_counter() - t0) / N
        self._times.extend([dt] * N)
        return action

    def _observed_increments(self, phys: np.ndarray) -> np.ndarray | None:
        """The base's road increments ahead from the observation (the preview LQR's; none without preview)."""
        return None

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """As :meth:`Controller.predict`; with a rate limit, ``state`` is the last commanded force ``(N, nc)``, N
        (None: new episodes), and the returned state the new one; otherwise ``state`` is returned unchanged."""
        single, phys = self.physical_batch(observation)
        N = len(phys)
        new = self.episode_flags(episode_start, N)
        prev = None
        if self.recurrent:
            fmax = self.layout.actuator.max_force
            if state is None:
                new = np.ones(N, dtype=bool)
                prev = np.zeros((N, self.nc))
            else:
                if not isinstance(state, np.ndarray) or state.size != N * self.nc:
                    raise ValueError(f"state must be None (new episodes) or the last forces this controller returned, "
                                     f"an array of shape {(N, self.nc)}; got {type(state).__name__} "
                                     f"{getattr(state, 'shape', state)!r}")
                prev = np.clip(np.array(state, dtype=float).reshape(N, self.nc), -fmax, fmax)
                if new is not None:
                    prev[new] = 0.0
        action = self.plan(phys, prev, new)
        if self.recurrent:  # the env's own rate window, from the last command
            assert prev is not None
            step = float(self.layout.actuator.rate_limit) * self.period
            force = np.clip(action * self.layout.actuator.max_force, prev - step, prev + step)
            action = force / self.layout.actuator.max_force
            out_state: Any = force
        else:
            out_state = state
        action = np.clip(action, -1.0, 1.0).astype(np.float32)
        return (action[0] if single else action), out_state

    def act(self, phys: np.ndarray) -> np.ndarray:
        return self.plan(phys)

    # ---- bookkeeping -----------------------------------------------------------------------------------------
    def timing(self) -> dict[str, float]:
        """Time per env-step (ms: ``median_ms``, ``p95_ms``, ``max_ms``; a batch's time shared by its envs), the
        counts ``steps`` (env-steps), ``solves`` (env-steps planned by sampling) and ``fallbacks`` (env-steps
        where a rollout failed and the base policy acted)."""
        t = np.asarray(self._times) * 1e3

        def pct(p: float) -> float:
            return float(np.percentile(t, p)) if t.size else float("nan")

        return {"median_ms": pct(50), "p95_ms": pct(95), "max_ms": pct(100), "steps": int(t.size),
                "solves": self.solves, "fallbacks": self.fallbacks}

    def reset_timing(self) -> None:
        """Forget the step times and counts."""
        self._times: list[float] = []
        self.solves = self.fallbacks = 0

    def describe(self) -> str:
        return (f"MPPI, horizon {self.horizon} x {self.period} s, {self.samples} samples x {self.road_samples} road "
                f"futures, {self.iterations} iteration(s), noise {self.noise:g} (corr {self.noise_correlation:g}), "
                f"temperature {self.temperature:g}, base {self.lqr.describe()}")


class PreviewMPC(MPC):
    """The sampling MPC with road preview: the observed heights ahead are the road of the rollouts, the preview
    LQR the base policy (its cost-to-go, priced by the env's reward, the terminal cost).

    Needs observation mode ``"state"`` and ``observation.preview``. The heights are interpolated at every
    physics sample up to the farthest preview point; beyond it the road model's futures continue from the last
    previewed height (its increments' statistics estimated from the heights observed under the wheels).

    Parameters
    ----------
    env : the environment (single or vector)
    horizon, samples : as for :class:`MPC`
    preview : preview distance the base preview LQR uses, m (default: the farthest observed;
        :class:`~.lqr.PreviewLQR`'s ``horizon``)
    speed : vehicle speed, m/s (default: the env's fixed ``road.speed_range``; required when it is a range)
    iterations, noise, noise_correlation, temperature, road_samples, road_memory, terminal, terminal_cost,
        lqr_reward, seed : as for :class:`MPC`
    """

    name = "mpc_preview"
    needs_preview = True
    needs_speed = True

    def __init__(self, env: Any, horizon: int = 20, samples: int = 32, preview: float | None = None,
                 speed: float | None = None, *, iterations: int = 1, noise: float = 0.3,
                 noise_correlation: float = 0.8, temperature: float = 0.1, road_samples: int = 4,
                 road_memory: float = 1.0, terminal: float = 1.0, terminal_cost: str = "reward",
                 lqr_reward: RewardConfig | dict[str, float] | None = None, seed: int = 0) -> None:
        Controller.__init__(self, env)
        probe = np.zeros((1, self.reader.n_obs))
        self.reader.state(probe, "MPC")
        self.reader.preview(probe, "MPC with preview")
        self.preview_lqr = PreviewLQR(env, horizon=preview, speed=speed, reward=lqr_reward)
        self.speed = self.preview_lqr.speed
        self._setup(env, self.preview_lqr, horizon=horizon, samples=samples, iterations=iterations, noise=noise,
                    noise_correlation=noise_correlation, temperature=temperature, road_samples=road_samples,
                    road_memory=road_memory, terminal=terminal, terminal_cost=terminal_cost, seed=seed)
        L = self.layout
        grid = np.concatenate([[0.0], np.asarray(L.preview, dtype=float)])
        order = np.argsort(grid, kind="stable")
        self._grid, self._order = grid[order], order
        P = self.horizon + self.preview_steps
        dist = self.speed * float(L.config.physics_dt) * np.arange(P * self.K + 1)
        self._known = int(min(P, np.floor(self._grid[-1] / (self.speed * self.period) + 1e-9)))
        eye = np.eye(len(grid))
        W = np.stack([np.interp(np.minimum(dist, self._grid[-1]), self._grid, eye[j]) for j in range(len(grid))],
                     axis=1)  # (S, n_grid): heights at the samples from the sorted grid; held beyond it
        self._sample_interp = W

    def road_mean(self, phys: np.ndarray) -> tuple[np.ndarray, int]:
        _, zr = self.reader.state(phys, "MPC with preview")
        ahead = self.reader.preview(phys, "MPC with preview")  # (N, nc, n_prev)
        heights = np.concatenate([zr[:, :, None], ahead], axis=2)[:, :, self._order]  # (N, nc, n_grid) sorted
        return np.einsum("sg,ncg->nsc", self._sample_interp, heights), self._known

    def _observed_increments(self, phys: np.ndarray) -> np.ndarray:
        return self.preview_lqr.road_increments(phys)

    def describe(self) -> str:
        return f"{super().describe()}, {self.preview_lqr.describe()}"


class RealTimeMPC(MPC):
    """:class:`MPC` with the defaults of a real-time budget: a horizon of 5 periods, 8 samples, one road future
    (the mean), so that its p95 step time fits the 10 ms control period of the single env on this machine
    (``benchmarks/mpc_timing.py``; the time is mostly the probe's per-call overhead, so it grows with the
    horizon more than with the samples). Every parameter of :class:`MPC` can still be given."""

    name = "mpc_rt"

    def __init__(self, env: Any, horizon: int = 5, samples: int = 8, **kwargs: Any) -> None:
        kwargs.setdefault("road_samples", 1)
        super().__init__(env, horizon=horizon, samples=samples, **kwargs)


def _core_of(env: Any) -> Any:
    return getattr(getattr(env, "unwrapped", env), "core", None)


__all__ = ["FORMULATIONS", "MAX_ROAD_SAMPLES", "MAX_SAMPLES", "MPC", "LinearMPC", "PreviewLinearMPC", "PreviewMPC",
           "RealTimeMPC", "RoadModel", "ar1_paths", "closed_loop_value", "prediction", "qp_template", "qp_values"]
