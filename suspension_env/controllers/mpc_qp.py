r"""Constrained linear MPC on the LQR's model and cost, solved with OSQP (the QP building and :class:`LinearMPC`).

This was the package's ``mpc`` until the sampling MPC of :mod:`.mpc` replaced it (issue 24: its soft limits
price the bump stops and lift-off with a penalty the reward does not have, and its linear model has neither
bump stops nor a tire that leaves the road). It is kept, unregistered, as the QP reference and for the
linear-model tests; :class:`LinearMPC` and :class:`PreviewLinearMPC` are the former ``MPC`` and ``PreviewMPC``.

Model and cost
--------------
Exactly the discrete LQR's (:mod:`.lqr`): car plus ISO 2631 filters in the static-deflection coordinates
``x~ = x - G z_r``, the force held over the control period ``T``, the env's quadratic reward terms
integrated over the period (Van Loan, :meth:`~.lqr.LQRDesign.period_cost`) and, as terminal cost, the
DARE solution ``P``. Over a horizon of ``H`` periods the prediction state is ``Z = [x~, D, z_r]``: the
road increments ahead ``D`` (the preview LQR's shift register; empty without preview) and the road
height under each wheel. Without preview the road ahead is constant (zero increments: the
minimum-variance prediction of a road of waviness 2); with preview (:class:`PreviewLinearMPC`) the increments
come from the observed heights, interpolated as :class:`~.lqr.PreviewLQR` does, and are zero beyond it
(the preview LQR's ``P`` on ``[x~, D]`` is the terminal cost).

The decision variables are the force deviations from the LQR's feedback, ``v_k = f_k + K Z_k``
(condensed, pre-stabilized). With the terminal cost ``P`` the horizon cost is exactly
``Z_0' P Z_0 + sum_k v_k' (R + B'PB) v_k`` (completing the squares of the Riccati recursion):
block-diagonal and well conditioned, and without an active constraint the optimum is ``v = 0``, the
LQR's action, whatever ``H``.

Constraints
-----------
* hard, active actuator: ``|f_k| <= max_force``; with ``actuator.rate_limit``: ``|f_k - f_(k-1)| <=
  rate_limit T`` (``f_(-1)``: the last commanded force, kept in ``predict``'s recurrent state);
* soft, at the predicted states ``k = 1..H``, one slack ``e >= 0`` per row and step with the penalty
  ``penalty * e + 0.01 * penalty * e^2`` (the cost scaled so that ``R + B'PB`` has a unit mean diagonal in
  kN): an exact L1 penalty, so that a constraint that can hold does, and a small L2 term that makes the
  slack unique when it cannot:

  - suspension travel inside each corner's bump stops, ``-compression <= s <= extension``, in units of
    the clearance. Corners without bump stops get no travel constraint (the env's ``travel_limit`` scales
    the travel cost; it is not a limit);
  - no tire lift-off, ``(F_t - F_s) / F_s >= -1`` (static plus dynamic tire force, with the road velocity
    of the period ahead).

  Both are tightened by ``margin`` (default 5 % of the clearance and of the static load): the env
  checks them at every physics sample and on the non-linear car, the MPC at the control samples of its
  linear model.

Semi-active actuator: the force is the one on top of the nominal damper, as for the LQR, with no hard
bound; the first move is realized with the clipped-force projection (``dissipative_coefficient``, the
clipped LQR's realization), not the convex relaxation. The actuator lag is not modelled (nor by the LQR): an
env with ``actuator.lag > 0`` is refused.

Solver
------
One OSQP problem per controller (per vehicle), set up and factored once; per step only ``l`` and ``u``
change (and ``q`` in the two other formulations). Forces are in kN, soft rows in units of their bound.
Each env of a batch keeps its last primal and dual solution, shifted by one period, as its warm start
(an env whose last step needed no QP starts at the unconstrained optimum and its multipliers): one
factorization serves every env of the batch, one QP per env and step; every solve starts from the same
``rho`` (OSQP adapts it within a solve), so an env's result depends on its own data only. A solve runs at
``10 eps`` with polishing (the exact solution on the active set it found); where polishing fails it goes
on at ``eps``. A step whose unconstrained optimum (the LQR's closed loop over the horizon) already
satisfies every row is that optimum exactly (the QP is convex and the slacks are zero there): one matrix
product over the batch recognizes it and OSQP is skipped (``screen=False`` solves every step). A step
OSQP does not solve falls back to the saturated LQR action and is counted (``fallbacks``).

Formulations, measured on this machine (2 cores shared with training runs; ``benchmarks/mpc_timing.py
--compare``): quarter_severe (the sedan quarter car with +-60 mm bump stops on class D/E roads at
30 m/s), ``H = 50``, soft travel and tire rows, every step solved (``screen=False``), 2 episodes; time
per env-step in ms; first-move error relative to ``max_force`` against an accurate solve of the same QP
(every 5th constrained step), and against the LQR on the steps where no constraint is active:

=============  ===========================================  ====  ======  =====  ====  ================  =======  ========
formulation    variables                                    rows  median  p95    max   err median / max  vs LQR   fallback
=============  ===========================================  ====  ======  =====  ====  ================  =======  ========
sparse         states, forces, slacks (750); dynamics rows   900  3.67    41.8   250   2e-10 / 1.1e-2    1.7e-2   0
condensed      forces, slacks (150)                          300  1.79    5.58   34    5e-10 / 6.0e-4    0        0
prestabilized  deviations from the LQR, slacks (150)         300  0.29    6.03   90    8e-16 / 2.8e-4    0        2
=============  ===========================================  ====  ======  =====  ====  ================  =======  ========

(Earlier measurements, polishing off and a loose tolerance: sparse about 9 ms with a 1.8e-3 error;
condensed with soft rows 4.8 ms with 1.4e-3.) The sparse QP has 5x the variables and its equality rows
slow ADMM down (p95 above the control period); the two condensed ones need the same iterations where a
constraint binds, but the pre-stabilized one starts every step that follows an unconstrained one at its
exact optimum and has a block-diagonal cost: it is shipped. The shipped controller (screening on),
3 episodes per row, time per env-step in ms, median / p95 / max (the QP solves alone: median / p95):

===============  ===  ============================  ===============  ==========  =========
task             H    per env-step                  QP solves        solves      fallbacks
===============  ===  ============================  ===============  ==========  =========
quarter_severe   20   0.053 / 1.95 / 16             0.87 / 3.9       1001/3000   2
quarter_severe   50   0.058 / 8.69 / 95             3.6 / 17.9       1003/3000   3
quarter_severe   100  0.068 / 35.5 / 384            15.8 / 80        1003/3000   2
quarter_class_c  50   0.053 / 0.08 / 4              (none)           0/3000      0
===============  ===  ============================  ===============  ==========  =========

beside the LQR's 0.046 ms and the env's own step of 0.22 ms (medians). The worst steps are the
iteration limit (``max_iter``); for a hard real-time budget pass ``solver_settings={"time_limit": ...}``
(s): a solve stopped there falls back to the saturated LQR action.

What the constraints buy, and cost: on quarter_severe (4 episodes, seed 0) the MPC halves the samples in
contact with a bump stop (7.6 % against the LQR's 14.5 %), but the stops often cannot be avoided on
class E at 30 m/s and fighting them costs comfort and road holding: return -57.6k against the LQR's
-48.8k, airborne steps 16.3 % against 14.7 %. A lower ``penalty`` trades back (30: return -48.6k, stops
13.1 %, airborne 14.2 %) but is no longer exact (a bump the preview MPC clears at 1e3 is hit at 1e2).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg

from ..envs.config import RewardConfig
from ..validation import FLOAT_BYTES, MAX_BYTES, check_real
from .base import Controller
from .lqr import LQR, LQRDesign, PreviewLQR

#: the QP formulations (see the module docstring); the first is the default
FORMULATIONS = ("prestabilized", "condensed", "sparse")
KN = 1000.0  # N per kN: the QP's force unit
L2_RATIO = 0.01  # L2 weight of a slack per unit of its L1 weight
RHO = 0.1  # OSQP's ADMM step at the start of every solve (OSQP's default)
SCREEN_TOL = 1e-9  # round-off allowed to the unconstrained optimum's rows (kN, fractions of a bound)
INF = 1e30  # OSQP's infinity


def _osqp() -> Any:
    try:
        import osqp  # noqa: PLC0415
    except ImportError:
        raise ImportError("the MPC controllers solve their QPs with OSQP: pip install osqp (>= 1.0)") from None
    return osqp


# ---- the QP of one horizon ------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Limits:
    """What the QP constrains (SI): the force bound and the force step per period (``None``: none), and the
    soft rows ``lo <= c @ Z <= hi`` (one family per row: applied at every predicted state ``k = 1..H``;
    ``lo`` or ``hi`` infinite for a one-sided row) with the slacks' L1 and L2 weights."""

    max_force: float | None
    max_step: float | None
    soft: tuple[tuple[np.ndarray, float, float], ...]
    penalty: float
    quadratic: float


@dataclass(frozen=True, eq=False)
class QPTemplate:
    """``min 1/2 w'Pw + (q0 + Qz z)'w`` s.t. ``lo - Lz z <= A w <= hi - Lz z``, with ``z = [Z_0, f_(-1)]``
    (SI, the last force in kN; ``Qz`` None: ``q`` is constant).

    ``WU w + WUz z`` are the planned forces ``f_0..f_(H-1)`` (kN; the first ``nc`` rows the first move),
    ``Wunc z`` the unconstrained optimum (the LQR's closed loop, slacks zero), ``bounds`` the rows
    ``e >= 0``; ``shift_w`` / ``shift_y`` index a solution one period on.
    """

    formulation: str
    P: sp.csc_matrix
    q0: np.ndarray
    Qz: np.ndarray | None
    A: sp.csc_matrix
    lo: np.ndarray
    hi: np.ndarray
    Lz: np.ndarray
    WU: np.ndarray
    WUz: np.ndarray
    Wunc: np.ndarray
    bounds: np.ndarray
    shift_w: np.ndarray
    shift_y: np.ndarray

    @property
    def screen(self) -> np.ndarray:
        """The rows at the unconstrained optimum as a map of ``z``: inside ``[lo, hi]``, it is the optimum."""
        return np.asarray(self.A @ self.Wunc) + self.Lz

    def unconstrained_duals(self) -> tuple[np.ndarray, np.ndarray]:
        """``(y_c, Y_z)``: the multipliers ``y_c + Y_z z`` of the unconstrained optimum (on the equality rows and
        the slacks' bounds, the rows active there; 0 elsewhere): a warm start at the optimum itself."""
        active = np.flatnonzero((self.lo == self.hi) | np.isin(np.arange(len(self.lo)), self.bounds))
        m = len(self.lo)
        yc, Yz = np.zeros(m), np.zeros((m, self.Wunc.shape[1]))
        if not active.size:
            return yc, Yz
        Aa = sp.csc_matrix(self.A[active])
        grad = np.column_stack([self.q0, np.asarray(self.P @ self.Wunc) + (0.0 if self.Qz is None else self.Qz)])
        y = scipy.sparse.linalg.splu(sp.csc_matrix(Aa @ Aa.T)).solve(-np.asarray(Aa @ grad))  # A_act' y = -grad
        yc[active], Yz[active] = y[:, 0], y[:, 1:]
        return yc, Yz


class _Blocks:
    """Contiguous blocks laid out time-major ``(K, J)``, and the index map that shifts them one period on
    (the last period repeated)."""

    def __init__(self) -> None:
        self.size = 0
        self.src: list[np.ndarray] = []

    def add(self, K: int, J: int) -> np.ndarray:
        idx = self.size + np.arange(K * J).reshape(K, J)
        self.src.append(np.concatenate([idx[1:], idx[-1:]]).ravel())
        self.size += K * J
        return idx.ravel()

    def shift(self) -> np.ndarray:
        return np.concatenate(self.src) if self.src else np.zeros(0, dtype=int)


def prediction(design: LQRDesign, H: int) -> dict[str, Any]:
    """The prediction over ``H`` periods with ``f_k = v_k - Kz Z_k`` (SI): ``Z_k = Phi[k] Z_0 + Gam[k] v``
    (the LQR's closed loop plus the deviations ``v``), the open loop ``Az``, the forces ``Uv v + Uz Z_0``
    and ``Rbar = R + B'PB``, with which the horizon cost is ``Z_0' P Z_0 + sum_k v_k' Rbar v_k``."""
    pc = design.period_cost()
    n, nc = design.A.shape[0], design.Bf.shape[1]
    nD = design.preview_steps * nc
    nZ = n + nD + nc
    Az = np.zeros((nZ, nZ))
    Az[:n, :n] = pc.Ad
    Az[n + nD :, n + nD :] = np.eye(nc)
    if nD:  # x~ takes the first increment, D shifts, z_r integrates the increments
        Az[:n, n : n + nc] = pc.Ed
        Az[n : n + nD, n : n + nD] = np.eye(nD, k=nc)
        Az[n + nD :, n : n + nc] = np.eye(nc)
    Bz = np.zeros((nZ, nc))
    Bz[:n] = pc.Bd
    Kz = np.zeros((nc, nZ))
    Kz[:, :n] = design.K
    Kz[:, n : n + nD] = design.Kd
    Acl = Az - Bz @ Kz
    Phi = np.empty((H + 1, nZ, nZ))
    Phi[0] = np.eye(nZ)
    Gam = np.zeros((H + 1, nZ, H * nc))
    for k in range(H):
        Phi[k + 1] = Acl @ Phi[k]
        Gam[k + 1] = Acl @ Gam[k]
        Gam[k + 1][:, k * nc : (k + 1) * nc] += Bz
    Uv = np.eye(H * nc) - np.concatenate([Kz @ Gam[k] for k in range(H)])
    Uz = -np.concatenate([Kz @ Phi[k] for k in range(H)])
    Rbar = pc.Qff + pc.Bd.T @ design.P[:n, :n] @ pc.Bd
    return {"pc": pc, "n": n, "nc": nc, "nD": nD, "nZ": nZ, "Az": Az, "Kz": Kz, "Phi": Phi, "Gam": Gam, "Uv": Uv,
            "Uz": Uz, "Rbar": 0.5 * (Rbar + Rbar.T)}


def _csc(M: np.ndarray, tol: float = 1e-13) -> sp.csc_matrix:
    """Sparse, with round-off (relative to the largest entry) dropped."""
    big = float(np.abs(M).max()) if M.size else 0.0
    return sp.csc_matrix(np.where(np.abs(M) > tol * big, M, 0.0))


class _Rows:
    """Constraint rows ``lo <= Av v + Ae e + Lz z <= hi`` collected block by block."""

    def __init__(self, nv: int, ns: int, nz: int) -> None:
        self.nv, self.ns, self.nz = nv, ns, nz
        self.parts: list[tuple[np.ndarray, ...]] = []
        self.blocks = _Blocks()

    def add(self, av: np.ndarray | None, ae: np.ndarray | None, lz: np.ndarray | None, lo: Any, hi: Any,
            K: int, J: int) -> np.ndarray:
        m = K * J
        self.parts.append((np.zeros((m, self.nv)) if av is None else av, np.zeros((m, self.ns)) if ae is None else ae,
                           np.zeros((m, self.nz)) if lz is None else lz, np.broadcast_to(lo, (m,)),
                           np.broadcast_to(hi, (m,))))
        return self.blocks.add(K, J)

    def stack(self) -> tuple[np.ndarray, ...]:
        if not self.parts:
            return np.zeros((0, self.nv)), np.zeros((0, self.ns)), np.zeros((0, self.nz)), np.zeros(0), np.zeros(0)
        return tuple(np.concatenate(p) for p in zip(*self.parts, strict=True))


def _slack_rows(rows: _Rows, limits: Limits, H: int, cv: list[np.ndarray], cz: list[np.ndarray]) -> np.ndarray:
    """The soft rows (``y - e <= hi``, ``y + e >= lo``, the sides that exist) and the slacks' ``e >= 0``;
    ``cv[j]``, ``cz[j]``: family ``j``'s rows at ``k = 1..H`` over the variables and over ``z``."""
    ns = H * len(limits.soft)
    for j, (_, lo, hi) in enumerate(limits.soft):
        E = np.zeros((H, ns))
        E[:, j * H : (j + 1) * H] = np.eye(H)
        if np.isfinite(hi):
            rows.add(cv[j], -E, cz[j], -np.inf, hi, H, 1)
        if np.isfinite(lo):
            rows.add(cv[j], E, cz[j], lo, np.inf, H, 1)
    bounds = []
    for j in range(len(limits.soft)):
        E = np.zeros((H, ns))
        E[:, j * H : (j + 1) * H] = np.eye(H)
        bounds.append(rows.add(None, E, None, 0.0, np.inf, H, 1))
    return np.concatenate(bounds) if bounds else np.zeros(0, dtype=int)


def qp_template(design: LQRDesign, H: int, limits: Limits, formulation: str = FORMULATIONS[0]) -> QPTemplate:
    """The MPC's QP over ``H`` periods in one of :data:`FORMULATIONS`."""
    if formulation not in FORMULATIONS:
        raise ValueError(f"formulation must be one of {FORMULATIONS}, got {formulation!r}")
    pr = prediction(design, H)
    nc, nZ, Phi, Gam = pr["nc"], pr["nZ"], pr["Phi"], pr["Gam"]
    nz, Hm, nf = nZ + nc, H * nc, len(limits.soft)
    ns = H * nf
    cs = 1.0 / (KN**2 * float(np.mean(np.diag(pr["Rbar"]))))  # cost scale: Rbar of unit mean diagonal in kN
    Pe = 2.0 * limits.quadratic * np.eye(ns)
    qe = np.full(ns, limits.penalty)
    # the soft rows at k = 1..H over Z_0 (cz) and over the deviations v in kN (cv)
    cz = [np.concatenate([np.stack([c @ Phi[k] for k in range(1, H + 1)]), np.zeros((H, nc))], axis=1)
          for c, _, _ in limits.soft]
    if formulation == "sparse":
        return _sparse_template(design, pr, H, limits, cs, Pe, qe)
    cv = [np.stack([c @ Gam[k] for k in range(1, H + 1)]) * KN for c, _, _ in limits.soft]
    Uv = pr["Uv"]  # forces (kN) = Uv v + Uzz z
    Uzz = np.concatenate([pr["Uz"] / KN, np.zeros((Hm, nc))], axis=1)
    rows = _Rows(Hm, ns, nz)
    if limits.max_force is not None:
        rows.add(Uv, None, Uzz, -limits.max_force / KN, limits.max_force / KN, H, nc)
    if limits.max_step is not None:
        Dm = np.eye(Hm) - np.eye(Hm, k=-nc)
        prev = np.zeros((Hm, nz))
        prev[:nc, nZ:] = np.eye(nc)  # f_0 - f_(-1)
        rows.add(Dm @ Uv, None, Dm @ Uzz - prev, -limits.max_step / KN, limits.max_step / KN, H, nc)
    bounds = _slack_rows(rows, limits, H, cv, cz)
    Av, Ae, Lz, lo, hi = rows.stack()
    Pv = 2.0 * np.kron(np.eye(H), pr["Rbar"]) * KN**2 * cs
    wb = _Blocks()
    wb.add(H, nc)
    for _ in range(nf):
        wb.add(H, 1)
    q0 = np.concatenate([np.zeros(Hm), qe])
    if formulation == "prestabilized":
        WU = np.concatenate([Uv, np.zeros((Hm, ns))], axis=1)  # f = Uv v + Uzz z (f_k = v_k - Kz Z_k)
        return QPTemplate(formulation, _csc(sp.block_diag([Pv, Pe]).toarray()), q0, None,
                          _csc(np.concatenate([Av, Ae], axis=1)), lo, hi, Lz, WU, Uzz, np.zeros((Hm + ns, nz)),
                          bounds, wb.shift(), rows.blocks.shift())
    # condensed: the forces u themselves, v = Ti (u - Uzz z)
    Ti = np.linalg.inv(Uv)
    Pu = Ti.T @ Pv @ Ti
    Pu = 0.5 * (Pu + Pu.T)
    WU = np.eye(Hm, Hm + ns)
    return QPTemplate(formulation, _csc(sp.block_diag([Pu, Pe]).toarray()), q0,
                      np.concatenate([-Pu @ Uzz, np.zeros((ns, nz))]), _csc(np.concatenate([Av @ Ti, Ae], axis=1)),
                      lo, hi, Lz - Av @ Ti @ Uzz, WU, np.zeros((Hm, nz)), np.concatenate([Uzz, np.zeros((ns, nz))]),
                      bounds, wb.shift(), rows.blocks.shift())


def qp_values(design: LQRDesign, H: int, limits: Limits, formulation: str = FORMULATIONS[0]) -> float:
    """An upper bound on the float64 values :func:`qp_template` allocates for a horizon of ``H`` periods: every
    dense array of the build (the prediction ``Phi``, ``Gam``, the rows and the cost before they are made
    sparse, with their temporaries), counted as if all were alive at once. It grows as ``H^2``; the peaks
    measured (tracemalloc; the quarter, the quarter with bump stops and rate limit and the full car, every
    formulation, ``H`` = 100 and 200) are 0.5 to 0.7 of it, and OSQP's own memory is small beside it."""
    n, nc = design.A.shape[0], design.Bf.shape[1]
    nD = design.preview_steps * nc
    nZ = n + nD + nc
    nz, Hm, nf = nZ + nc, H * nc, len(limits.soft)
    ns = H * nf
    sides = sum(int(np.isfinite(lo)) + int(np.isfinite(hi)) for _, lo, hi in limits.soft)
    hard = (limits.max_force is not None) + (limits.max_step is not None)
    R = hard * Hm + H * sides + H * nf  # constraint rows over the forces
    pred = 2 * (H + 1) * nZ * nZ + (H + 1) * nZ * Hm + 3 * Hm * Hm + 2 * Hm * nZ  # Phi, Gam, Uv (and its parts), Uz
    soft = 3 * nf * H * Hm + 2 * nf * H * nz  # the soft rows over v and over z
    if formulation == "sparse":
        nw = H * n + Hm + ns
        Rs = H * n + R
        return float(pred + (H + 1) * nZ * nZ + 5 * nw * nw + 2 * nw * nz + 3 * nf * H * (H * n + Hm)
                     + 2 * Rs * (nw + nz) + 3 * Rs * nw + 4 * Hm * nw)
    rows = 2 * R * (Hm + ns + nz) + 2 * Hm * Hm + nf * H * (Hm + 2 * ns) + 2 * Hm * ns  # parts and stack
    cost = 3 * Hm * Hm + 3 * (Hm + ns) ** 2  # Pv, the block-diagonal cost dense before it is made sparse
    A = 3 * R * (Hm + ns) + Hm * (Hm + ns)  # the rows dense before they are made sparse, WU
    extra = 4 * Hm * Hm + 2 * R * Hm + 2 * R * nz if formulation == "condensed" else 0  # Ti, Pu, A Ti
    return float(pred + soft + rows + cost + A + extra)


def largest_horizon(design: LQRDesign, limits: Limits, formulation: str, nbytes: float) -> int:
    """The largest horizon whose :func:`qp_values` fit ``nbytes`` (0 if none does)."""
    lo, hi = 0, 1
    while qp_values(design, hi, limits, formulation) * FLOAT_BYTES <= nbytes:
        lo, hi = hi, 2 * hi
    while hi - lo > 1:  # qp_values(lo) fits, qp_values(hi) does not
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if qp_values(design, mid, limits, formulation) * FLOAT_BYTES <= nbytes else (lo, mid)
    return lo


def _sparse_template(design: LQRDesign, pr: dict[str, Any], H: int, limits: Limits, cs: float, Pe: np.ndarray,
                     qe: np.ndarray) -> QPTemplate:
    """States ``x~_1..x~_H``, forces (kN) and slacks as variables, the dynamics as equality rows; the road
    part of ``Z_k`` (known: ``D`` shifts, ``z_r`` integrates it) enters through ``z``."""
    pc, n, nc, nD, nZ, Az, Phi = pr["pc"], pr["n"], pr["nc"], pr["nD"], pr["nZ"], pr["Az"], pr["Phi"]
    nz, Hm, Hn, nf = nZ + nc, H * nc, H * n, len(limits.soft)
    ns = H * nf
    nw = Hn + Hm + ns
    Ao = np.empty((H + 1, nZ, nZ))  # the open loop: the road part of Z_k as a map of Z_0
    Ao[0] = np.eye(nZ)
    for k in range(H):
        Ao[k + 1] = Az @ Ao[k]

    def d(k: int) -> np.ndarray:  # the increment d_k (nc) as a map of Z_0
        return Ao[k][n : n + nc] if nD else np.zeros((nc, nZ))

    X = [slice(k * n, (k + 1) * n) for k in range(H)]  # x~_(k+1)
    F = [slice(Hn + k * nc, Hn + (k + 1) * nc) for k in range(H)]
    x0 = np.zeros((n, nz))
    x0[:, :n] = np.eye(n)
    P = np.zeros((nw, nw))
    Qz = np.zeros((nw, nz))
    for k in range(H):  # stage k: [x~; f; d]' Qz [x~; f; d], x~_0 known
        f = F[k]
        P[f, f] += 2 * pc.Qff * KN**2 * cs
        Qz[f, :nZ] += 2 * pc.Qfd @ d(k) * KN * cs
        if k == 0:
            Qz[f] += 2 * pc.Qxf.T @ x0 * KN * cs
            continue
        x = X[k - 1]
        P[x, x] += 2 * pc.Qxx * cs
        P[x, f] += 2 * pc.Qxf * KN * cs
        P[f, x] += 2 * pc.Qxf.T * KN * cs
        Qz[x, :nZ] += 2 * pc.Qxd @ d(k) * cs
    P[X[-1], X[-1]] += 2 * design.P[:n, :n] * cs  # terminal [x~_H; D_H]' P [x~_H; D_H]
    if nD:
        Qz[X[-1], :nZ] += 2 * design.P[:n, n:] @ Ao[H][n : n + nD] * cs
    P[Hn + Hm :, Hn + Hm :] = Pe
    rows = _Rows(Hn + Hm, ns, nz)
    A = np.zeros((Hn, Hn + Hm))  # x~_(k+1) - Ad x~_k - Bd f_k = Ed d_k (+ Ad x~_0 at k = 0)
    L = np.zeros((Hn, nz))
    for k in range(H):
        r = slice(k * n, (k + 1) * n)
        A[r, X[k]] = np.eye(n)
        A[r, F[k]] = -pc.Bd * KN
        L[r, :nZ] = -pc.Ed @ d(k)
        if k:
            A[r, X[k - 1]] = -pc.Ad
        else:
            L[r] -= pc.Ad @ x0
    rows.add(A, None, L, 0.0, 0.0, H, n)
    fsel = np.zeros((Hm, Hn + Hm))
    fsel[:, Hn:] = np.eye(Hm)
    if limits.max_force is not None:
        rows.add(fsel, None, None, -limits.max_force / KN, limits.max_force / KN, H, nc)
    if limits.max_step is not None:
        Dm = np.eye(Hm) - np.eye(Hm, k=-nc)
        prev = np.zeros((Hm, nz))
        prev[:nc, nZ:] = np.eye(nc)
        rows.add(Dm @ fsel, None, -prev, -limits.max_step / KN, limits.max_step / KN, H, nc)
    cv, cz = [], []
    for c, _, _ in limits.soft:
        a = np.zeros((H, Hn + Hm))
        lz = np.zeros((H, nz))
        for k in range(1, H + 1):
            a[k - 1, X[k - 1]] = c[:n]
            lz[k - 1, :nZ] = c[n:] @ Ao[k][n:]
        cv.append(a)
        cz.append(lz)
    bounds = _slack_rows(rows, limits, H, cv, cz)
    Av, Ae, Lz, lo, hi = rows.stack()
    WU = np.zeros((Hm, nw))
    WU[:, Hn : Hn + Hm] = np.eye(Hm)
    Wunc = np.zeros((nw, nz))
    for k in range(H):
        Wunc[X[k], :nZ] = Phi[k + 1][:n]
    Wunc[Hn : Hn + Hm] = np.concatenate([pr["Uz"] / KN, np.zeros((Hm, nc))], axis=1)
    wb = _Blocks()
    wb.add(H, n)
    wb.add(H, nc)
    for _ in range(nf):
        wb.add(H, 1)
    return QPTemplate("sparse", _csc(0.5 * (P + P.T)), np.concatenate([np.zeros(Hn + Hm), qe]), Qz,
                      _csc(np.concatenate([Av, Ae], axis=1)), lo, hi, Lz, WU, np.zeros((Hm, nz)), Wunc, bounds,
                      wb.shift(), rows.blocks.shift())


# ---- the controllers ------------------------------------------------------------------------------------------


def _integer(name: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer >= {low}, got {value!r}")
    if value < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def _number(name: str, value: Any, low: float, high: float = np.inf, what: str = "") -> float:
    allowed = f"a number in [{low:g}, {high:g})" if np.isfinite(high) else f"a number > {low:g}"
    allowed += what
    if np.isfinite(high):
        return check_real(name, value, low, high, open_max=True, allowed=allowed)
    return check_real(name, value, low, open_min=True, allowed=allowed)


def _flag(name: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


#: OSQP's settings (OSQP 1.x, ``validate_settings``): name -> (kind, what is allowed); the kinds are ``flag``
#: (True/False), ``int`` (an integer in ``[lo, hi]``), ``real`` (a finite number in the interval), ``choice``
_OSQP_SETTINGS: dict[str, tuple[str, Any]] = {
    "verbose": ("flag", None), "warm_starting": ("flag", None), "polishing": ("flag", None),
    "scaled_termination": ("flag", None), "check_dualgap": ("flag", None), "rho_is_vec": ("flag", None),
    "scaling": ("int", (0, None)), "adaptive_rho": ("choice", (False, True, 0, 1, 2, 3)),
    "adaptive_rho_interval": ("int", (0, None)), "adaptive_rho_fraction": ("real", ("(", 0.0, None)),
    "adaptive_rho_tolerance": ("real", ("[", 1.0, None)), "rho": ("real", ("(", 0.0, None)),
    "sigma": ("real", ("(", 0.0, None)), "alpha": ("real", ("(", 0.0, 2.0)), "max_iter": ("int", (1, None)),
    "eps_abs": ("real", ("[", 0.0, None)), "eps_rel": ("real", ("[", 0.0, None)),
    "eps_prim_inf": ("real", ("(", 0.0, None)), "eps_dual_inf": ("real", ("(", 0.0, None)),
    "check_termination": ("int", (0, None)), "time_limit": ("real", ("(", 0.0, None)),
    "delta": ("real", ("(", 0.0, None)), "polish_refine_iter": ("int", (0, None)),
    "cg_max_iter": ("int", (1, None)), "cg_tol_reduction": ("int", (1, None)),
    "cg_tol_fraction": ("real", ("(", 0.0, 1.0)), "device": ("int", (0, None)),
    "solver_type": ("choice", ("direct", "indirect")), "cg_preconditioner": ("choice", (None, "diagonal")),
}
#: OSQP's older names, and the settings the Python interface sets through another name
_OSQP_RENAMED = {"polish": "polishing", "warm_start": "warm_starting", "linsys_solver": "solver_type",
                 "cg_precond": "cg_preconditioner"}


def check_solver_settings(settings: Any) -> dict[str, Any]:
    """``solver_settings`` checked against OSQP's settings: each name one of OSQP's (:data:`_OSQP_SETTINGS`),
    each value of its type and range (``TypeError`` / ``ValueError`` naming ``solver_settings[<key>]``)."""
    if settings is None:
        return {}
    if not isinstance(settings, dict):
        raise TypeError(f"solver_settings must be a mapping of OSQP settings (e.g. {{'time_limit': 0.008}}), got "
                        f"{type(settings).__name__} {settings!r}")
    out: dict[str, Any] = {}
    for key, value in settings.items():
        name = f"solver_settings[{key!r}]"
        if key in _OSQP_RENAMED:
            raise ValueError(f"{name}: OSQP names this setting {_OSQP_RENAMED[key]!r}; use that name")
        if key not in _OSQP_SETTINGS:
            raise ValueError(f"{name}: not an OSQP setting; OSQP's settings are {sorted(_OSQP_SETTINGS)}")
        kind, allowed = _OSQP_SETTINGS[key]
        if kind == "flag":
            if not isinstance(value, (bool, np.bool_)):
                raise TypeError(f"{name} must be True or False, got {type(value).__name__} {value!r}")
            value = bool(value)
        elif kind == "int":
            lo, hi = allowed
            if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
                raise TypeError(f"{name} must be an integer >= {lo}, got {type(value).__name__} {value!r}")
            if value < lo or (hi is not None and value > hi):
                raise ValueError(f"{name} must be an integer >= {lo}, got {value!r}")
            value = int(value)
        elif kind == "real":
            bracket, lo, hi = allowed
            text = (f"a number {'>' if bracket == '(' else '>='} {lo:g}" if hi is None
                    else f"a number strictly between {lo:g} and {hi:g}")
            value = check_real(name, value, lo, hi, open_min=bracket == "(", open_max=True, allowed=text)
        elif value not in allowed or isinstance(value, float):
            raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
        out[key] = value
    return out


def _require(env: Any, preview: bool) -> None:
    """The signals the MPC reads (a :class:`~.base.MissingSignalError` naming the observation that has them)."""
    reader = Controller(env).reader
    probe = np.zeros((1, reader.n_obs))
    reader.state(probe, "MPC")
    if preview:
        reader.preview(probe, "MPC with preview")


class LinearMPC(Controller):
    """Constrained linear MPC: the LQR's model and cost over ``horizon`` periods, the actuator's force (and
    rate) limits as hard constraints, the bump stops and tire lift-off as soft ones (see the module).

    Needs observation mode ``"state"``. Without an active constraint its action is the LQR's. With an
    ``actuator.rate_limit`` it is recurrent (``self.recurrent``): ``predict``'s state is the last commanded
    force of each env, ``(N, nc)`` in N (None or ``episode_start`` start from 0, as the env does).
    ``timing()`` reports the solve times, ``fallbacks`` the steps OSQP did not solve.

    Parameters
    ----------
    env : the environment (single or vector)
    horizon : prediction horizon in control periods (integer >= 1; default 50: 0.5 s at 10 ms)
    reward : design weights (default: the env's), as for :class:`~.lqr.LQR`
    penalty : L1 weight of a soft constraint's slack, per unit of the bound (clearance, static load) and
        step, in the scaled cost (default 1e3, above the multipliers met on quarter_severe); L2 weight
        ``0.01 * penalty``
    margin : tightening of the soft constraints, a fraction of the clearance and of the static load in
        [0, 1) (default 0.05)
    eps : OSQP's absolute and relative tolerance (> 0, default 1e-4)
    max_iter : OSQP's iteration limit per solve (integer >= 1, default 4000)
    screen : skip OSQP where the unconstrained optimum satisfies every constraint (exact; default True)
    refine : first solve at ``10 eps`` with polishing, continued at ``eps`` where polishing fails (default
        True; False: one solve at ``eps``, no polishing)
    formulation : one of :data:`FORMULATIONS` (default ``"prestabilized"``; see the module)
    solver_settings : further OSQP settings, overriding the controller's (e.g. ``{"time_limit": 0.008}``);
        names and values are checked against OSQP's (:func:`check_solver_settings`)

    The horizon is bounded by the memory of building its QP (:func:`qp_values`, ``validation.MAX_BYTES``); an
    env with an actuator lag is refused (the prediction has none).
    """

    residual_base = False  # one QP per car and step: too slow under a training loop

    name = "mpc_linear"
    needs_state = True

    def __init__(self, env: Any, horizon: int = 50, reward: RewardConfig | dict[str, float] | None = None, *,
                 penalty: float = 1e3, margin: float = 0.05, eps: float = 1e-4, max_iter: int = 4000,
                 screen: bool = True, refine: bool = True, formulation: str = FORMULATIONS[0],
                 solver_settings: dict[str, Any] | None = None) -> None:
        _require(env, preview=False)
        self._setup(LQR(env, reward=reward), horizon=horizon, penalty=penalty, margin=margin, eps=eps,
                    max_iter=max_iter, screen=screen, refine=refine, formulation=formulation,
                    solver_settings=solver_settings)

    # ---- construction ---------------------------------------------------------------------------------------
    def _setup(self, lqr: LQR, *, horizon: Any, penalty: Any, margin: Any, eps: Any, max_iter: Any, screen: Any,
               refine: Any, formulation: Any, solver_settings: Any) -> None:
        osqp = _osqp()
        self.horizon = _integer("horizon", horizon, 1)
        self.penalty = _number("penalty", penalty, 0.0)
        self.margin = _number("margin", margin, 0.0, 1.0, " (a fraction of the clearance and of the static load)")
        self.eps = _number("eps", eps, 0.0)
        self.max_iter = _integer("max_iter", max_iter, 1)
        self.screen = _flag("screen", screen)
        self.refine = _flag("refine", refine)
        if formulation not in FORMULATIONS:
            raise ValueError(f"formulation must be one of {FORMULATIONS}, got {formulation!r}")
        extra = check_solver_settings(solver_settings)
        lag = float(lqr.layout.actuator.lag)
        if lag > 0:
            raise ValueError(f"the MPC predicts the actuator force as commanded (its model has no actuator lag); "
                             f"this env has actuator.lag = {lag:g} s: set actuator.lag 0, or use a controller "
                             "that does not predict the force")
        self.lqr = lqr
        self.layout, self.reader, self.nc, self._core = lqr.layout, lqr.reader, lqr.nc, lqr._core
        self.reward, self.design = lqr.reward, lqr.design
        L = self.layout
        active = not L.semi_active
        self.max_force = float(L.actuator.max_force) if active else None
        rate = L.actuator.rate_limit
        self.max_step = float(rate) * L.period if active and rate is not None else None
        self.recurrent = self.max_step is not None
        self.limits = Limits(self.max_force, self.max_step, self._soft_rows(), self.penalty, L2_RATIO * self.penalty)
        need = qp_values(self.design, self.horizon, self.limits, formulation) * FLOAT_BYTES
        if need > MAX_BYTES:
            most = largest_horizon(self.design, self.limits, formulation, MAX_BYTES)
            raise ValueError(f"horizon must be at most {most} periods for this env and formulation {formulation!r}: "
                             f"the QP of horizon {self.horizon} takes about {need / 1e9:.3g} GB to build (dense "
                             f"prediction and constraint rows, growing as horizon^2), more than the "
                             f"{MAX_BYTES / 1e9:g} GB bound on the memory one input may take (validation.MAX_BYTES)")
        qp = self.qp = qp_template(self.design, self.horizon, self.limits, formulation)
        self._screen_map = qp.screen
        self._plan_unc = qp.WU @ qp.Wunc + qp.WUz  # the unconstrained plan (kN) as a map of z
        self._yc, self._Yz = qp.unconstrained_duals()
        self._eps_first = 10.0 * self.eps if self.refine else self.eps
        settings: dict[str, Any] = {
            "verbose": False, "eps_abs": self._eps_first, "eps_rel": self._eps_first, "max_iter": self.max_iter,
            "polishing": self.refine, "rho": RHO, "adaptive_rho": True, "adaptive_rho_interval": 25,
            "warm_starting": True, "check_termination": 5, "scaling": 10}
        settings.update(extra)
        if settings["eps_abs"] == 0 and settings["eps_rel"] == 0:
            raise ValueError("solver_settings: at least one of 'eps_abs' and 'eps_rel' must be > 0 (OSQP's rule)")
        self.rho = float(settings["rho"])
        self.solver = osqp.OSQP()
        try:
            self.solver.setup(qp.P, qp.q0, qp.A, np.maximum(qp.lo, -INF), np.minimum(qp.hi, INF), **settings)
        except Exception as exc:  # noqa: BLE001 - a setting OSQP refuses that the checks above let through
            raise ValueError(f"solver_settings {extra!r}: OSQP refused its settings ({type(exc).__name__} "
                             f"{exc})") from None
        self._rho_changed = False
        self._memory: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # per env: primal, dual, valid
        self.last_plan = np.zeros((0, self.horizon, self.nc))
        self.reset_timing()

    def _soft_rows(self) -> tuple[tuple[np.ndarray, float, float], ...]:
        """The travel of every corner with bump stops (in units of its clearance) and the tire force ratio of
        every corner, as rows over ``Z = [x~, D, z_r]`` with their (tightened) bounds."""
        car, d = self.layout.car, self.design
        n, nc = d.A.shape[0], self.nc
        nD = d.preview_steps * nc
        nb, nd = len(car.body_dofs), car.n_dof
        G = d.G[:nd]  # x = x~ + G z_r
        keep = 1.0 - self.margin
        rows = []
        for i, corner in enumerate(car.corners):  # s = S (x~ + G z_r)_q
            stops = corner.bump_stops
            if stops is None:
                continue
            c = np.zeros(n + nD + nc)
            c[:nd] = car.travel_map[i]
            c[n + nD :] = car.travel_map[i] @ G
            clearance = min(stops.compression, stops.extension)
            rows.append((c / clearance, -keep * stops.compression / clearance, keep * stops.extension / clearance))
        T = self.layout.period
        for i in range(nc):  # (kt (z_r - z_w) + ct (z_r' - z_w')) / F_s >= -1, z_w = (x~ + G z_r)_w
            load, kt, ct = car.static_loads[i], car.kt[i], car.ct[i]
            c = np.zeros(n + nD + nc)
            c[nb + i] = -kt / load
            c[nd + nb + i] = -ct / load
            c[n + nD :] = -kt * G[nb + i] / load
            c[n + nD + i] += kt / load
            if nD:
                c[n + i] = ct / (T * load)  # the road velocity of the period ahead
            rows.append((c, -keep, np.inf))
        return tuple(rows)

    # ---- per step ---------------------------------------------------------------------------------------------
    def exogenous(self, phys: np.ndarray) -> np.ndarray:
        """``Z_0 = [x~, D, z_r]`` (N, nZ) from physical observations."""
        x, zr = self.reader.state(phys, "MPC")
        parts = [self.design.reduced(x, zr)]
        if self.design.preview_steps:
            parts.append(self.road_increments(phys))
        return np.concatenate([*parts, zr], axis=1)

    def road_increments(self, phys: np.ndarray) -> np.ndarray:
        """The road increments ahead (N, N_p * nc); none without preview."""
        return np.zeros((len(phys), 0))

    def forces(self, phys: np.ndarray, prev: np.ndarray | None = None, new: np.ndarray | None = None) -> np.ndarray:
        """The MPC's first move (N), ``(N, nc)``, from physical observations ``(N, n)``; ``prev``: the last
        commanded force of each env (N; default 0), ``new``: the envs starting an episode (no warm start).
        ``last_plan`` keeps the planned forces ``(N, H, nc)``, N (after a fallback: the LQR's beyond the first)."""
        t0 = time.perf_counter()
        Z0 = self.exogenous(phys)
        N, qp = len(Z0), self.qp
        prev = np.zeros((N, self.nc)) if prev is None else np.asarray(prev, dtype=float)
        z = np.concatenate([Z0, prev / KN], axis=1)
        if self._memory is None or len(self._memory[0]) != N:
            self._memory = (np.zeros((N, qp.P.shape[0])), np.zeros((N, qp.A.shape[0])), np.zeros(N, dtype=bool))
        xs, ys, warm = self._memory
        if new is not None:
            warm[np.asarray(new, dtype=bool).reshape(-1)] = False
        plan = z @ self._plan_unc.T  # the unconstrained optimum, kN
        todo = np.arange(N)
        if self.screen:
            Y = z @ self._screen_map.T
            ok = np.all((Y >= qp.lo - SCREEN_TOL) & (Y <= qp.hi + SCREEN_TOL), axis=1)
            warm[ok] = False
            todo = np.flatnonzero(~ok)
        times = np.full(N, (time.perf_counter() - t0) / N)  # the batch's share
        lo, hi = np.maximum(qp.lo - z @ qp.Lz.T, -INF), np.minimum(qp.hi - z @ qp.Lz.T, INF)
        for i in todo:
            t1 = time.perf_counter()
            data = {"l": lo[i], "u": hi[i]}
            if qp.Qz is not None:
                data["q"] = qp.q0 + qp.Qz @ z[i]
            self.solver.update(**data)
            if self._rho_changed:  # every solve starts from the same rho: an env's result depends on its own data
                self.solver.update_settings(rho=self.rho)
            if warm[i]:
                self.solver.warm_start(x=xs[i][qp.shift_w], y=ys[i][qp.shift_y])
            else:
                self.solver.warm_start(x=qp.Wunc @ z[i], y=self._yc + self._Yz @ z[i])
            status_val, status, w, y = self._solve()
            self.statuses[status] = self.statuses.get(status, 0) + 1
            self.solves += 1
            if status_val in (1, 2) and np.all(np.isfinite(w)):  # solved (or solved inaccurate)
                xs[i], ys[i], warm[i] = w, y, True
                plan[i] = qp.WU @ w + qp.WUz @ z[i]
            else:
                self.fallbacks += 1
                warm[i] = False
                plan[i, : self.nc] = self.lqr.desired_force(phys[i : i + 1])[0] / KN
            dt = time.perf_counter() - t1
            times[i] += dt
            self._qp_times.append(dt)
        self._times.extend(times.tolist())
        force = plan[:, : self.nc] * KN
        if self.max_step is not None:  # the env's own rate window and bound (solver tolerance, the fallback)
            force = np.clip(force, prev - self.max_step, prev + self.max_step)
        if self.max_force is not None:
            force = np.clip(force, -self.max_force, self.max_force)
        self.last_plan = plan.reshape(N, self.horizon, self.nc) * KN
        self.last_plan[:, 0] = force
        return force

    def _solve(self) -> tuple[int, str, np.ndarray, np.ndarray]:
        """One QP from the warm start set: at ``10 eps`` with polishing, continued at ``eps`` where it fails."""
        res = self.solver.solve(raise_error=False)
        self._rho_changed = res.info.rho_updates > 0
        w, y = np.array(res.x, dtype=float), np.array(res.y, dtype=float)
        if self.refine and res.info.status_val == 1 and res.info.status_polish != 1:
            self.refined += 1
            self.solver.update_settings(eps_abs=self.eps, eps_rel=self.eps)
            self.solver.warm_start(x=w, y=y)
            res = self.solver.solve(raise_error=False)
            self.solver.update_settings(eps_abs=self._eps_first, eps_rel=self._eps_first)
            self._rho_changed = self._rho_changed or res.info.rho_updates > 0
            w, y = np.array(res.x, dtype=float), np.array(res.y, dtype=float)
        return int(res.info.status_val), str(res.info.status), w, y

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
        prev = np.zeros((N, self.nc))
        if self.recurrent:
            if state is None:
                new = np.ones(N, dtype=bool)
            else:
                if not isinstance(state, np.ndarray) or state.size != N * self.nc:
                    raise ValueError(f"state must be None (new episodes) or the last forces this controller returned, "
                                     f"an array of shape {(N, self.nc)}; got {type(state).__name__} "
                                     f"{getattr(state, 'shape', state)!r}")
                prev = np.clip(np.array(state, dtype=float).reshape(N, self.nc), -self.layout.actuator.max_force,
                               self.layout.actuator.max_force)
                if new is not None:
                    prev[new] = 0.0
        force = self.forces(phys, prev, new)
        action = np.clip(self.lqr.realize(force, phys), -1.0, 1.0).astype(np.float32)
        return (action[0] if single else action), (force if self.recurrent else state)

    def act(self, phys: np.ndarray) -> np.ndarray:
        return self.lqr.realize(self.forces(phys), phys)

    # ---- bookkeeping -----------------------------------------------------------------------------------------
    def timing(self) -> dict[str, float]:
        """Solve time per env-step (ms: ``median_ms``, ``p95_ms``, ``max_ms``; the screened steps included, with
        their share of the batch's screening), the QP solves' own ``qp_median_ms`` and ``qp_p95_ms``, and the
        counts ``steps`` (env-steps), ``solves`` (QPs), ``refined`` and ``fallbacks``."""
        t, q = np.asarray(self._times) * 1e3, np.asarray(self._qp_times) * 1e3

        def pct(a: np.ndarray, p: float) -> float:
            return float(np.percentile(a, p)) if a.size else float("nan")

        return {"median_ms": pct(t, 50), "p95_ms": pct(t, 95), "max_ms": pct(t, 100), "qp_median_ms": pct(q, 50),
                "qp_p95_ms": pct(q, 95), "steps": int(t.size), "solves": self.solves, "refined": self.refined,
                "fallbacks": self.fallbacks}

    def reset_timing(self) -> None:
        """Forget the solve times and counts."""
        self._times: list[float] = []
        self._qp_times: list[float] = []
        self.solves = self.refined = self.fallbacks = 0
        self.statuses: dict[str, int] = {}

    def describe(self) -> str:
        return (f"horizon {self.horizon} x {self.layout.period} s, {self.qp.formulation}, "
                f"{len(self.limits.soft)} soft rows per step")


class PreviewLinearMPC(LinearMPC):
    """The MPC with road preview: the road increments over the horizon from the observed heights ahead.

    Needs observation mode ``"state"`` and ``observation.preview``. The increments are the preview LQR's
    (heights at ``speed * T * i`` interpolated from the observed ones, see :class:`~.lqr.PreviewLQR`), zero
    beyond the preview; the terminal cost is the preview LQR's ``P`` on ``[x~, D]``, so that without an
    active constraint the action is the preview LQR's, for any horizon.

    Parameters
    ----------
    env : the environment (single or vector)
    horizon : prediction horizon in control periods (integer >= 1, default 50)
    preview : preview distance used, m (default: the farthest observed; :class:`~.lqr.PreviewLQR`'s ``horizon``)
    speed : vehicle speed, m/s (default: the env's fixed ``road.speed_range``; required when it is a range)
    reward, penalty, margin, eps, max_iter, screen, refine, formulation, solver_settings : as for :class:`LinearMPC`
    """

    name = "mpc_linear_preview"
    needs_preview = True
    needs_speed = True

    def __init__(self, env: Any, horizon: int = 50, preview: float | None = None, speed: float | None = None,
                 reward: RewardConfig | dict[str, float] | None = None, *, penalty: float = 1e3, margin: float = 0.05,
                 eps: float = 1e-4, max_iter: int = 4000, screen: bool = True, refine: bool = True,
                 formulation: str = FORMULATIONS[0], solver_settings: dict[str, Any] | None = None) -> None:
        _require(env, preview=True)
        self.preview_lqr = PreviewLQR(env, horizon=preview, speed=speed, reward=reward)
        self.speed = self.preview_lqr.speed
        self._setup(self.preview_lqr, horizon=horizon, penalty=penalty, margin=margin, eps=eps, max_iter=max_iter,
                    screen=screen, refine=refine, formulation=formulation, solver_settings=solver_settings)

    def road_increments(self, phys: np.ndarray) -> np.ndarray:
        return self.preview_lqr.road_increments(phys)

    def describe(self) -> str:
        return f"{super().describe()}, {self.preview_lqr.describe()}"


__all__ = ["FORMULATIONS", "Limits", "LinearMPC", "PreviewLinearMPC", "QPTemplate", "check_solver_settings",
           "largest_horizon", "prediction", "qp_template", "qp_values"]
