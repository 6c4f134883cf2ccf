r"""Linear-quadratic regulators that minimize the environment's own cost.

Model
-----
The car's linear model (every tire on the road) ``x_c' = A x_c + B [f, z_r, z_r', 1]`` from
:func:`suspension_env.models.build_model`, augmented with the ISO 2631-1 weighting filters exactly as
the env has them (:class:`~suspension_env.models.augmented.AugmentedModel`: Wk on the seat
acceleration; We on each rotational channel (pitch, roll); filter states after the car states), and
with the road height ``z_r`` under each wheel as a state driven by the road velocity ``w = z_r'``, the
disturbance (white for an ISO 8608 road of waviness 2).

The road-height integrator is uncontrollable and costs nothing by itself: a constant road height
moves the car rigidly (no spring, damper or tire deflection, no acceleration). It is therefore taken
out exactly by the static-deflection coordinates ``x~ = x - G z_r``, with ``G z_r`` the static
equilibrium on road heights ``z_r`` (``A G + B_zr = 0``), so that

    x~' = A x~ + B_f f + (B_zr' - G) w

and the gain on the road-height state is ``-K G`` (the regulator is ``f = -K (x - G z_r)``). This is
the same optimal controller as the Riccati solution on ``[x, z_r]`` would give, without its marginal
mode.

Cost
----
The reward's weights on the reward's terms (:mod:`suspension_env.envs.reward`), as a quadratic form
of outputs ``y = C x~ + D f (+ D_w w)``: one row per comfort channel of the vehicle (Wk seat; We
pitch and roll where the vehicle has them), tire load ``((F_t - F_s)/F_s)^2``, travel ``(s / travel_limit)^2`` and effort
``(f / max_force)^2`` per corner, summed (effort only for the active actuator, as in the env; the
airborne penalty is not quadratic and not part of the design).

Discrete LQR (default): the force is held over the control period ``T`` (as the env holds it); the
transition and the cost integrated exactly over the period come from one matrix exponential (Van
Loan's method) and the gain from :func:`scipy.linalg.solve_discrete_are` (with the cross term).
Continuous LQR: :func:`scipy.linalg.solve_continuous_are`; it needs ``effort > 0`` because nothing
else in the cost depends on the force directly.

Preview LQR: with the road ahead of each wheel known ``N_p`` control periods ahead (``N_p = floor(
preview distance / (speed T))``), the increments ``d_k = z_r(t_{k+1}) - z_r(t_k)`` are a shift
register, ``D_{k+1} = shift(D_k)`` with a new, unknown (zero-mean) entry entering at the far end, and
the discrete Riccati equation of ``[x~, D]`` gives ``f = -K x~ - K_d D`` (standard discrete preview
control; the road is taken linear in time over each period).

The force is saturated at ``max_force`` as in the env. Semi-active: the LQR force (on top of the
nominal damper) is realized as closely as a damper can ("clipped optimal").
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg

from ..blas import one_blas_thread
from ..config_files import check_keys
from ..envs.config import RewardConfig
from ..models import VehicleParams, augmented_model
from ..models.augmented import AugmentedModel
from ..validation import check_real
from .base import Controller, MissingSignalError

# ---- generic LQR tools ------------------------------------------------------------------------------


def van_loan(F: np.ndarray, Qc: np.ndarray, T: float) -> tuple[np.ndarray, np.ndarray]:
    """``(expm(F T), int_0^T expm(F' t) Qc expm(F t) dt)`` from one matrix exponential (Van Loan, 1978)."""
    n = F.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = -F.T
    M[:n, n:] = Qc
    M[n:, n:] = F
    one_blas_thread()
    E = scipy.linalg.expm(M * T)
    phi = E[n:, n:]
    Qd = phi.T @ E[:n, n:]
    return phi, 0.5 * (Qd + Qd.T)


def discretize(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, N: np.ndarray | None, T: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Zero-order-hold discretization of ``x' = A x + B u`` and of the cost ``int x'Qx + 2x'Nu + u'Ru dt``
    over one period ``T``: returns ``(Ad, Bd, Qd, Rd, Nd)``, the cost integrated exactly."""
    n, m = B.shape
    N = np.zeros((n, m)) if N is None else N
    F = np.zeros((n + m, n + m))
    F[:n, :n] = A
    F[:n, n:] = B
    Qc = np.block([[Q, N], [N.T, R]])
    phi, Qz = van_loan(F, Qc, T)
    return phi[:n, :n], phi[:n, n:], Qz[:n, :n], Qz[n:, n:], Qz[:n, n:]


def lqr_continuous(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, N: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """``(K, P)`` of the continuous LQR: ``u = -K x`` minimizes ``int x'Qx + 2x'Nu + u'Ru dt``."""
    R = np.atleast_2d(R)
    if np.min(np.linalg.eigvalsh(0.5 * (R + R.T))) <= 0:
        raise ValueError("the continuous LQR needs a positive definite control weight R")
    one_blas_thread()
    P = scipy.linalg.solve_continuous_are(A, B, Q, R, s=N)
    BN = B.T @ P + (N.T if N is not None else 0.0)
    return np.linalg.solve(R, BN), P


def lqr_discrete(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, N: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """``(K, P)`` of the discrete LQR: ``u_k = -K x_k`` minimizes ``sum x'Qx + 2x'Nu + u'Ru``."""
    R = np.atleast_2d(R)
    one_blas_thread()
    P = scipy.linalg.solve_discrete_are(A, B, Q, R, s=N)
    BN = B.T @ P @ A + (N.T if N is not None else 0.0)
    return np.linalg.solve(R + B.T @ P @ B, BN), P


# ---- the env's cost as a quadratic form -------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class CostOutputs:
    """Rows ``y = C x~ + D f + D_w w`` whose weighted squares are the reward's quadratic terms."""

    names: tuple[str, ...]  # e.g. "comfort", "tire_load_front", ...
    terms: tuple[str, ...]  # the reward term of each row
    C: np.ndarray  # (ny, n)
    D: np.ndarray  # (ny, nc)
    Dw: np.ndarray  # (ny, nc), direct road-velocity feedthrough (tire damping)
    weights: np.ndarray  # (ny,)


def env_model(params: VehicleParams, seat: Any = 0.0) -> AugmentedModel:
    """Car plus comfort filters as the env builds them: one filter per comfort channel of the vehicle."""
    return augmented_model(params, seat)


def cost_outputs(
    model: AugmentedModel, reward: RewardConfig, *, travel_limit: float, max_force: float, semi_active: bool = False
) -> CostOutputs:
    """The reward's quadratic terms as outputs of the augmented model (in the coordinates ``x~``)."""
    car = model.car
    n, nc, nd, nb = model.n_states, car.n_corners, car.n_dof, len(car.body_dofs)
    Ac, Bc = car.continuous()
    sfx = [f"_{c.name}" for c in car.corners] if nc > 1 else [""]
    names, terms, C, D, Dw, W = [], [], [], [], [], []

    def row(name: str, term: str, c: np.ndarray, d: np.ndarray, dw: np.ndarray, w: float) -> None:
        names.append(name)
        terms.append(term)
        C.append(c)
        D.append(d)
        Dw.append(dw)
        W.append(float(w))

    for k, (ch, sl) in enumerate(zip(model.channels, model.filter_slices, strict=True)):
        _, _, Cw, Dwf = AugmentedModel._filter_ss(ch.weighting)
        c = np.zeros(n)
        c[sl] = Cw[0]
        sig = model.signal_row(k)  # a = sig @ x_car'
        c[: model.n_car] += Dwf[0, 0] * (sig @ Ac)
        term = ch.term
        row(term, term, c, Dwf[0, 0] * (sig @ Bc[:, :nc]), Dwf[0, 0] * (sig @ Bc[:, 2 * nc : 3 * nc]),
            getattr(reward, term))
    loads = car.static_loads
    for i in range(nc):
        c = np.zeros(n)
        c[nb + i] = -car.kt[i] / loads[i]
        c[nd + nb + i] = -car.ct[i] / loads[i]
        dw = np.zeros(nc)
        dw[i] = car.ct[i] / loads[i]
        row("tire_load" + sfx[i], "tire_load", c, np.zeros(nc), dw, reward.tire_load)
    for i in range(nc):
        c = np.zeros(n)
        c[:nd] = car.travel_map[i] / travel_limit
        row("travel" + sfx[i], "travel", c, np.zeros(nc), np.zeros(nc), reward.travel)
    if not semi_active:
        for i in range(nc):
            d = np.zeros(nc)
            d[i] = 1.0 / max_force
            row("effort" + sfx[i], "effort", np.zeros(n), d, np.zeros(nc), reward.effort)
    return CostOutputs(tuple(names), tuple(terms), np.array(C), np.array(D), np.array(Dw), np.array(W))


# ---- the design ----------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class PeriodCost:
    """One control period of the design model: ``x~+ = Ad x~ + Bd f + Ed d`` (force held, road increment ``d``
    linear in time) and the cost over the period, ``[x~; f; d]' [[Qxx, Qxf, Qxd], [., Qff, Qfd], [., ., Qdd]]
    [x~; f; d]`` (the env's quadratic terms integrated exactly; SI units)."""

    Ad: np.ndarray  # (n, n)
    Bd: np.ndarray  # (n, nc)
    Ed: np.ndarray  # (n, nc)
    Qxx: np.ndarray
    Qxf: np.ndarray
    Qff: np.ndarray
    Qxd: np.ndarray
    Qfd: np.ndarray
    Qdd: np.ndarray


@dataclass(frozen=True, eq=False)
class LQRDesign:
    """An LQR designed on the env's model and cost.

    ``force(x, zr, D)`` is the regulator: ``f = -K (x - G zr) - K_d D`` (N per corner), with ``x`` the
    car-plus-filter state, ``zr`` the road height under each wheel and ``D`` the road increments over
    the next ``preview_steps`` control periods (``[d_k (nc), d_(k+1) (nc), ...]``; preview only).
    """

    model: AugmentedModel
    outputs: CostOutputs
    period: float  # s (the discretization period; also recorded for the continuous design)
    discrete: bool
    preview_steps: int
    A: np.ndarray
    Bf: np.ndarray
    Bw: np.ndarray
    G: np.ndarray  # (n, nc) static state per unit road height
    K: np.ndarray  # (nc, n)
    Kd: np.ndarray  # (nc, preview_steps * nc)
    P: np.ndarray

    @property
    def gain_with_road(self) -> np.ndarray:
        """Gain on ``[x, zr]``: ``f = -[K, -K G] [x; zr]`` (the road-height column of the augmented state)."""
        return np.concatenate([self.K, -self.K @ self.G], axis=1)

    def reduced(self, x: np.ndarray, zr: np.ndarray) -> np.ndarray:
        """The design coordinates ``x~ = x - G zr`` (static deflection taken out)."""
        return x - zr @ self.G.T

    def discrete_model(self, period: float | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Ad, Bd, Ed)``: ``x~_(k+1) = Ad x~_k + Bd f_k + Ed d_k`` over one period with the force held and the
        road linear in time (``d_k`` its increment over the period)."""
        T = self.period if period is None else float(period)
        n, nc = self.A.shape[0], self.Bf.shape[1]
        F = np.zeros((n + 2 * nc, n + 2 * nc))
        F[:n, :n] = self.A
        F[:n, n : n + nc] = self.Bf
        F[:n, n + nc :] = self.Bw / T
        one_blas_thread()
        phi = scipy.linalg.expm(F * T)
        return phi[:n, :n], phi[:n, n : n + nc], phi[:n, n + nc :]

    def period_cost(self) -> PeriodCost:
        """The discrete model and the env's cost integrated over one control period (Van Loan), with the road
        increment as a held input: what :func:`lqr_design` builds the discrete design from (the MPC reuses it)."""
        T, out = self.period, self.outputs
        n, nc = self.A.shape[0], self.Bf.shape[1]
        Cz = np.concatenate([out.C, out.D, out.Dw / T], axis=1)
        F = np.zeros((n + 2 * nc, n + 2 * nc))
        F[:n, :n] = self.A
        F[:n, n : n + nc] = self.Bf
        F[:n, n + nc :] = self.Bw / T
        phi, Qz = van_loan(F, Cz.T @ np.diag(out.weights) @ Cz, T)
        f, d = slice(n, n + nc), slice(n + nc, n + 2 * nc)
        return PeriodCost(phi[:n, :n], phi[:n, f], phi[:n, d], Qz[:n, :n], Qz[:n, f], Qz[f, f], Qz[:n, d], Qz[f, d],
                          Qz[d, d])

    def force(self, x: np.ndarray, zr: np.ndarray, D: np.ndarray | None = None) -> np.ndarray:
        f = -self.reduced(x, zr) @ self.K.T
        if self.preview_steps and D is not None:
            f = f - D @ self.Kd.T
        return f


def lqr_design(
    params: VehicleParams,
    reward: RewardConfig | None = None,
    *,
    period: float = 0.01,
    discrete: bool = True,
    preview_steps: int = 0,
    seat: Any = 0.0,
    travel_limit: float = 0.1,
    max_force: float = 2500.0,
    semi_active: bool = False,
) -> LQRDesign:
    """Design the LQR of ``params`` for the reward weights ``reward`` (default: the env's defaults).

    Parameters
    ----------
    params : vehicle parameters
    reward : the reward weights (the quadratic weights of the design)
    period : control period, s (the force is held over it)
    discrete : discrete LQR at ``period`` (default) or the continuous LQR
    preview_steps : control periods of road preview (discrete only; 0: none)
    seat, travel_limit, max_force : as in the env config (SI)
    semi_active : the env's actuator is semi-active (no effort term in its cost)
    """
    reward = RewardConfig() if reward is None else reward
    check_real("period", period, 0.0, open_min=True, allowed="a control period in s > 0")
    if not isinstance(preview_steps, (int, np.integer)) or preview_steps < 0:
        raise ValueError(f"preview_steps must be an integer >= 0, got {preview_steps!r}")
    if preview_steps and not discrete:
        raise ValueError("the preview LQR is discrete; use discrete=True")
    model = env_model(params, seat)
    car = model.car
    n, nc = model.n_states, car.n_corners
    A, B = model.continuous()
    Bf, Br, Brd = B[:, :nc], B[:, nc : 2 * nc], B[:, 2 * nc : 3 * nc]
    G = model.static_state(np.eye(nc)).T  # (n, nc)
    scale = np.abs(Br).max() + 1.0
    if np.abs(A @ G + Br).max() > 1e-9 * scale:  # the static-deflection coordinates need it
        raise ValueError("the static equilibrium on a raised road is not a rigid motion of this model")
    Bw = Brd - G
    out = cost_outputs(model, reward, travel_limit=travel_limit, max_force=max_force, semi_active=semi_active)
    W = np.diag(out.weights)
    T = float(period)
    Kd = np.zeros((nc, preview_steps * nc))
    if not discrete:
        Q, R, N = out.C.T @ W @ out.C, out.D.T @ W @ out.D, out.C.T @ W @ out.D
        try:
            K, P = lqr_continuous(A, Bf, Q, R, N)
        except ValueError:
            raise ValueError("the continuous LQR needs reward.effort > 0 (no other term of the env's cost depends "
                             "on the force directly); use the discrete LQR or give an effort weight") from None
        return LQRDesign(model, out, T, False, 0, A, Bf, Bw, G, K, Kd, P)
    # held inputs over one period: the force f, and (preview) the road increment d = w T
    Cz = np.concatenate([out.C, out.D] + ([out.Dw / T] if preview_steps else []), axis=1)
    Bz = np.concatenate([Bf] + ([Bw / T] if preview_steps else []), axis=1)
    nz = Bz.shape[1]
    F = np.zeros((n + nz, n + nz))
    F[:n, :n] = A
    F[:n, n:] = Bz
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is reported below, by name
        phi, Qz = van_loan(F, Cz.T @ W @ Cz, T)
    if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(Qz))):
        fastest = float(np.max(np.abs(np.linalg.eigvals(A)))) / (2 * np.pi)
        raise ValueError(f"LQR design: the env's cost integrated over one control period ({T:g} s) overflows for "
                         f"this vehicle (fastest mode {fastest:.3g} Hz); its masses and rates are outside what the "
                         "LQR can be designed for at this period")
    Ad, Bd = phi[:n, :n], phi[:n, n : n + nc]
    Qxx, Qxf, Qff = Qz[:n, :n], Qz[:n, n : n + nc], Qz[n : n + nc, n : n + nc]
    if not preview_steps:
        K, P = lqr_discrete(Ad, Bd, Qxx, Qff, Qxf)
        return LQRDesign(model, out, T, True, 0, A, Bf, Bw, G, K, Kd, P)
    Ed = phi[:n, n + nc :]
    Qxd, Qfd, Qdd = Qz[:n, n + nc :], Qz[n : n + nc, n + nc :], Qz[n + nc :, n + nc :]
    nD = preview_steps * nc
    E1 = np.zeros((nc, nD))
    E1[:, :nc] = np.eye(nc)
    AX = np.block([[Ad, Ed @ E1], [np.zeros((nD, n)), np.eye(nD, k=nc)]])
    BX = np.concatenate([Bd, np.zeros((nD, nc))])
    QX = np.block([[Qxx, Qxd @ E1], [E1.T @ Qxd.T, E1.T @ Qdd @ E1]])
    NX = np.concatenate([Qxf, E1.T @ Qfd.T])
    KX, P = lqr_discrete(AX, BX, 0.5 * (QX + QX.T), Qff, NX)
    return LQRDesign(model, out, T, True, int(preview_steps), A, Bf, Bw, G, KX[:, :n], KX[:, n:], P)


def _reward(layout_reward: RewardConfig, reward: RewardConfig | dict[str, float] | None) -> RewardConfig:
    if reward is None:
        return layout_reward
    if isinstance(reward, RewardConfig):
        return reward
    if not isinstance(reward, dict):
        raise ValueError(f"reward must be a RewardConfig or a mapping of weights, got {reward!r}")
    check_keys(reward, RewardConfig, "reward")
    return dataclasses.replace(layout_reward, **reward)  # type: ignore[type-var]


# ---- controllers ------------------------------------------------------------------------------------


class LQR(Controller):
    """The LQR on the env's model and cost (the optimal linear reference for learned policies).

    Needs observation mode ``"state"`` (car states, road height under each wheel, comfort-filter
    states). Domain randomization and reset-time vehicle overrides are not seen: the design uses the
    nominal vehicle; neither are the actuator's lag and rate limit. ``discrete=False`` applies the
    continuous-time gain at the control period (the force held between steps).

    Parameters
    ----------
    env : the environment (single or vector)
    reward : design weights, a :class:`RewardConfig` or a mapping of weights replacing the env's
        (default: the env's own reward weights)
    discrete : discrete LQR at the control period (default) or the continuous LQR (needs effort > 0)
    """

    design_batch = True  # tune may drive its designs side by side (benchmark.designs)

    name = "lqr"
    needs_state = True

    def __init__(self, env: Any, reward: RewardConfig | dict[str, float] | None = None, discrete: bool = True) -> None:
        super().__init__(env)
        self._require(preview=False)
        L = self.layout
        self.reward = _reward(L.config.reward, reward)
        self.design = self._design(0, discrete=bool(discrete))

    def _require(self, preview: bool) -> None:
        probe = np.zeros((1, self.reader.n_obs))
        who = "LQR preview control" if preview else "LQR"
        self.reader.state(probe, who)
        if preview:
            self.reader.preview(probe, who)

    def _episode_speed(self, speed: float | None) -> float:
        """The one speed of the episodes (m/s): ``speed``, or the env's one-point ``road.speed_range``."""
        if speed is None:
            lo, hi = self.layout.config.road.speed_range
            if hi > lo:
                raise ValueError(f"the env's speed is drawn from {self.layout.config.road.speed_range} m/s; give "
                                 f"{type(self).__name__} the speed (m/s) of the episodes it drives, e.g. "
                                 f"{type(self).__name__}(env, speed=20.0)")
            speed = lo
        return check_real("speed", speed, 0.0, open_min=True, allowed="a speed in m/s > 0")

    def _design(self, steps: int, discrete: bool = True) -> LQRDesign:
        L = self.layout
        return lqr_design(L.params, self.reward, period=L.period, discrete=discrete, preview_steps=steps,
                          seat=L.config.seat, travel_limit=float(L.config.travel_limit),
                          max_force=float(L.actuator.max_force), semi_active=L.semi_active)

    def desired_force(self, phys: np.ndarray) -> np.ndarray:
        """The LQR force (N), (N, nc), before saturation."""
        x, zr = self.reader.state(phys, "LQR")
        return self.design.force(x, zr)

    def realize(self, force: np.ndarray, phys: np.ndarray) -> np.ndarray:
        if self.layout.semi_active:  # the device replaces the nominal damper: total = -c_nom s' + force
            rate = self.reader.travel_rate(phys)
            return self.coefficient_action(self.dissipative_coefficient(force - self.layout.c_nominal * rate, rate))
        return self.force_action(force)

    def act(self, phys: np.ndarray) -> np.ndarray:
        return self.realize(self.desired_force(phys), phys)

    def describe(self) -> str:
        kind = "discrete" if self.design.discrete else "continuous"
        return f"{kind}, period={self.design.period} s, reward={self.reward}"


class PreviewLQR(LQR):
    """Discrete LQR with road preview: the road ahead as a shift-register disturbance model.

    Needs observation mode ``"state"`` and ``observation.preview`` (road heights at given distances ahead
    of each wheel). The heights at the distances ``speed * T * i`` (``i = 1..N_p``) are interpolated
    linearly from the observed ones (and the height under the wheel at distance 0).

    Parameters
    ----------
    env : the environment (single or vector)
    horizon : preview distance used, m (default: the farthest observed distance)
    speed : vehicle speed, m/s (default: the env's fixed ``road.speed_range``; required when it is a range)
    reward : design weights (default: the env's)
    """

    name = "lqr_preview"
    needs_preview = True
    needs_speed = True

    def __init__(self, env: Any, horizon: float | None = None, speed: float | None = None,
                 reward: RewardConfig | dict[str, float] | None = None) -> None:
        Controller.__init__(self, env)
        self._require(preview=True)
        L = self.layout
        self.reward = _reward(L.config.reward, reward)
        far = max(L.preview)
        horizon = far if horizon is None else horizon
        if isinstance(horizon, bool) or not isinstance(horizon, (int, float)) or not 0 < horizon <= far + 1e-9:
            raise ValueError(f"horizon must be a distance in m in (0, {far:g}] (the farthest observed preview), "
                             f"got {horizon!r}")
        self.speed = self._episode_speed(speed)
        self.horizon = float(horizon)
        step = self.speed * L.period
        steps = int(np.floor(self.horizon / step + 1e-9))
        if steps < 1:
            raise ValueError(f"a preview of {self.horizon:g} m is shorter than one control period of travel "
                             f"({step:g} m at {self.speed:g} m/s)")
        self.design = self._design(steps)
        grid = np.concatenate([[0.0], np.asarray(L.preview, dtype=float)])
        order = np.argsort(grid, kind="stable")
        grid = grid[order]
        ahead = step * np.arange(steps + 1)
        eye = np.eye(len(grid))
        self._interp = np.stack([np.interp(ahead, grid, eye[j]) for j in range(len(grid))], axis=1)[:, np.argsort(order)]

    def road_increments(self, phys: np.ndarray) -> np.ndarray:
        """``D = [d_k, d_(k+1), ...]`` (N, N_p * nc): road-height increments under each wheel per period."""
        _, zr = self.reader.state(phys, "LQR preview control")
        ahead = self.reader.preview(phys, "LQR preview control")  # (N, nc, n_prev)
        heights = np.concatenate([zr[:, :, None], ahead], axis=2) @ self._interp.T  # (N, nc, N_p + 1)
        d = np.diff(heights, axis=2)  # (N, nc, N_p)
        return d.transpose(0, 2, 1).reshape(len(phys), -1)

    def desired_force(self, phys: np.ndarray) -> np.ndarray:
        x, zr = self.reader.state(phys, "LQR preview control")
        return self.design.force(x, zr, self.road_increments(phys))

    def describe(self) -> str:
        n = self.design.preview_steps
        T = self.layout.period
        return f"preview {n} periods = {n * self.speed * T:g} m at {self.speed:g} m/s, period={T} s"


__all__ = ["LQR", "CostOutputs", "LQRDesign", "MissingSignalError", "PeriodCost", "PreviewLQR", "cost_outputs",
           "discretize", "env_model", "lqr_continuous", "lqr_design", "lqr_discrete", "van_loan"]
