"""Exact-discretization stepper for batches of vehicles, with one-sided tire contact.

Between two physics samples the road height at each wheel is taken as linear in time (first-order
hold), and the road velocity seen by the tire damper is its slope ``(z_r1 - z_r0)/dt``, so the model
is integrated exactly for the piecewise-linear interpolant of the road; forces are first-order held
too. For every contact pattern and every sub-step ``dt/2^j`` (``j = 0..levels``) the transition
matrices come from one ``scipy.linalg.expm`` of the augmented block matrix
``[[A dt, B dt, 0], [0, 0, I], [0, 0, 0]]``, computed once per (model, dt).

One-sided contact makes the model piecewise linear. A step is taken in each vehicle's current
contact pattern; where the pattern at the end differs, that vehicle alone is re-stepped: a binary
search with the precomputed sub-steps locates the switch to ``dt/2^levels`` and the rest of the step
is taken in the new pattern (several switches per step are handled). Non-linear suspension forces
(damper curve, bump stops) enter as a force between body and wheel with a predictor-corrector
(trapezoidal) hold.

The tables are built here (NumPy, SciPy); the stepping itself is compiled (:mod:`.exact`, Numba), one car
at a time and all the samples of a :meth:`Stepper.steps` call in one loop.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np
from scipy.linalg import expm

from ..blas import one_blas_thread
from ..validation import check_real
from . import exact
from .augmented import AugmentedModel
from .build import build_model
from .linear import LinearModel, patterns_from_contact
from .parts import VehicleParams

System = LinearModel | AugmentedModel

ContactMode = Literal["one_sided", "linear"]
CONTACT_MODES: tuple[str, ...] = ("one_sided", "linear")
MAX_SWITCHES_PER_STEP = exact.MAX_SWITCHES_PER_STEP


@dataclass(frozen=True, eq=False)
class DiscreteTables:
    """Transition tables indexed ``[pattern, level]``; level ``j`` is a step of ``dt * 2**(j - levels)``.

    ``x1 = phi x0 + gf0 f0 + gf1 f1 + gr0 zr0 + gr1 zr1 + gc``
    """

    phi: np.ndarray  # (P, L, n, n)
    gf0: np.ndarray  # (P, L, n, nc)
    gf1: np.ndarray  # (P, L, n, nc)
    gr0: np.ndarray  # (P, L, n, nc)
    gr1: np.ndarray  # (P, L, n, nc)
    gc: np.ndarray  # (P, L, n)


def _discretize(A: np.ndarray, B: np.ndarray, h: float, nc: int) -> tuple[np.ndarray, ...]:
    n, m = B.shape
    big = np.zeros((n + 2 * m, n + 2 * m))
    big[:n, :n] = A * h
    big[:n, n : n + m] = B * h
    big[n : n + m, n + m :] = np.eye(m)
    E = expm(big)
    phi = E[:n, :n]
    ga = E[:n, n : n + m]  # int_0^h e^{A s} ds B        (zero-order hold)
    gb = E[:n, n + m :]  # (1/h) int_0^h e^{A(h-s)} s ds B (ramp part)
    g0 = ga - gb
    f, r, dr, one = slice(0, nc), slice(nc, 2 * nc), slice(2 * nc, 3 * nc), 3 * nc
    gr0 = g0[:, r] - ga[:, dr] / h
    gr1 = gb[:, r] + ga[:, dr] / h
    return phi, g0[:, f], gb[:, f], gr0, gr1, ga[:, one]


@lru_cache(maxsize=64)
def discrete_tables(model: System, dt: float, levels: int) -> DiscreteTables:
    """Precompute the transition tables of ``model`` at ``dt`` and its binary sub-steps."""
    P, L, n, nc = model.n_patterns, levels + 1, model.n_states, model.n_corners
    one_blas_thread()  # small matrices: a second OpenBLAS thread only waits (suspension_env.blas)
    arrays = [np.zeros((P, L, n, n))] + [np.zeros((P, L, n, nc)) for _ in range(4)] + [np.zeros((P, L, n))]
    for p in range(P):
        A, B = model.continuous(p)
        for j in range(L):
            parts = _discretize(A, B, dt * 2.0 ** (j - levels), nc)
            for arr, part in zip(arrays, parts, strict=True):
                arr[p, j] = part
    for arr in arrays:
        arr.setflags(write=False)
    return DiscreteTables(*arrays)


class Stepper:
    """Steps a batch of vehicles of one parameter set by one physics step ``dt``.

    Parameters
    ----------
    params : vehicle parameters, or an already built :class:`LinearModel` or :class:`AugmentedModel`
    dt : physics step, s (default 1 ms)
    contact : ``"one_sided"`` (default; a tire can only push, the wheel leaves the road when the
        total tire force would become negative) or ``"linear"`` (the textbook model, tires can pull)
    event_levels : contact switches are located to ``dt / 2**event_levels``

    All state arrays are batch-first: ``x`` has shape ``(N, n_states)``, road heights and forces
    ``(N, n_corners)``, contact patterns ``(N,)`` integers (bit i set: corner i touches the road).
    """

    def __init__(
        self,
        params: VehicleParams | System,
        dt: float = 1e-3,
        contact: ContactMode = "one_sided",
        event_levels: int = 8,
    ) -> None:
        check_real("dt", dt, 0.0, open_min=True, allowed="a finite physics step > 0 in seconds")
        if dt > 0.05:
            raise ValueError(f"dt must be <= 0.05 s to resolve wheel hop, got {dt!r}")
        if contact not in CONTACT_MODES:
            raise ValueError(f"contact must be one of {CONTACT_MODES}, got {contact!r}")
        if not isinstance(event_levels, int) or not 0 <= event_levels <= 16:
            raise ValueError(f"event_levels must be an integer in [0, 16], got {event_levels!r}")
        self.model: System = params if isinstance(params, (LinearModel, AugmentedModel)) else build_model(params)
        self.dt = float(dt)
        self.contact = contact
        self.levels = event_levels
        self.tables = discrete_tables(self.model, self.dt, self.levels)
        self._continuous = [self.model.continuous(p) for p in range(self.model.n_patterns)]
        t, j = self.tables, self.levels
        # full-step map [phi | gf0 | gf1 | gr0 | gr1 | gc] acting on [x, f0, f1, zr0, zr1, 1]
        self._combined = np.stack([
            np.concatenate([t.phi[p, j], t.gf0[p, j], t.gf1[p, j], t.gr0[p, j], t.gr1[p, j], t.gc[p, j][:, None]], axis=1)
            for p in range(self.model.n_patterns)
        ])
        #: what the compiled steps and outputs read of the car (the arguments ``nb ... stops`` of :func:`.exact.steps`)
        self.car_data = _car_data(self.model)
        self._kernel_args = (self._combined, t.phi, t.gf0, t.gf1, t.gr0, t.gr1, t.gc, *self.car_data)
        self._no_damping = np.zeros((1, 1, self.model.n_corners))
        self._nonlinear = bool(self.model.nonlinear)
        self._linear_contact = contact == "linear"

    # ---- helpers --------------------------------------------------------------------------------
    @property
    def n_states(self) -> int:
        return self.model.n_states

    @property
    def n_corners(self) -> int:
        return self.model.n_corners

    def equilibrium(self, n: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """``n`` vehicles at rest in static equilibrium on a flat road: ``(x, pattern)``."""
        return np.zeros((n, self.n_states)), np.full(n, self.model.full_contact, dtype=np.int64)

    def pattern(self, x: np.ndarray, zr: np.ndarray, dzr: np.ndarray) -> np.ndarray:
        """Contact pattern implied by the state and the road (all tires in contact for ``linear``)."""
        if self.contact == "linear":
            return np.full(x.shape[0], self.model.full_contact, dtype=np.int64)
        return patterns_from_contact(self.model.in_contact(x, zr, dzr))

    def derivative(
        self,
        x: np.ndarray,
        pattern: np.ndarray,
        force: np.ndarray,
        zr: np.ndarray,
        dzr: np.ndarray,
        damping: np.ndarray | None = None,
        nonlinear: bool = True,
    ) -> np.ndarray:
        """State derivative ``x'`` (N, n) in the given patterns.

        ``force`` is the external (actuator) force; the non-linear suspension force (unless
        ``nonlinear=False``: the linear core alone) and the force of an added ``damping`` (N*s/m per
        corner, semi-active devices) are computed from ``x`` here.
        """
        f = force + self.state_force(x, damping) if nonlinear else force
        if not nonlinear and damping is not None:
            f = f - damping * self.model.travel_rate(x)
        u = np.concatenate([f, zr, dzr, np.ones((x.shape[0], 1))], axis=1)
        out = np.empty_like(x)
        for p in np.unique(pattern):
            sel = pattern == p
            A, B = self._continuous[int(p)]
            out[sel] = x[sel] @ A.T + u[sel] @ B.T
        return out

    def tire_forces(self, x: np.ndarray, pattern: np.ndarray, zr: np.ndarray, dzr: np.ndarray) -> np.ndarray:
        """Total tire force (N, >= 0) of each corner: zero where the tire is off the road."""
        ft = self.model.tire_force_if_contact(x, zr, dzr)
        if self.contact == "linear":
            return ft
        on = ((pattern[:, None] >> np.arange(self.n_corners)) & 1).astype(bool)
        return np.where(on, np.maximum(ft, 0.0), 0.0)

    # ---- stepping -------------------------------------------------------------------------------
    def state_force(self, x: np.ndarray, damping: np.ndarray | None = None) -> np.ndarray:
        """State-dependent force between body and wheel (N): non-linear suspension part plus
        ``-damping * travel_rate`` for an added damping coefficient (N*s/m, per corner)."""
        f = self.model.nonlinear_force(x)
        if damping is not None:
            f = f - damping * self.model.travel_rate(x)
        return f

    def step(
        self,
        x: np.ndarray,
        pattern: np.ndarray,
        zr0: np.ndarray,
        zr1: np.ndarray,
        force0: np.ndarray | None = None,
        force1: np.ndarray | None = None,
        damping: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Advance ``x`` by ``dt``.

        Parameters
        ----------
        x : (N, n_states) state at the start of the step
        pattern : (N,) contact pattern at the start of the step
        zr0, zr1 : (N, n_corners) road height under each wheel at the start and end of the step, m
        force0, force1 : (N, n_corners) force between body and wheel (actuator) at the start and end
            of the step, N; ``force1`` defaults to ``force0`` (zero-order hold), both default to zero
        damping : (N, n_corners) damping coefficient added between body and wheel, N*s/m (a
            semi-active damper's deviation from the linear ``c``); its force depends on the state and
            is held by the same predictor-corrector as the non-linear suspension force

        Returns
        -------
        (x1, pattern1)
        """
        nc = self.n_corners
        for name, arr in (("zr0", zr0), ("zr1", zr1), ("force0", force0), ("force1", force1)):
            if arr is not None and not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} must be finite; got non-finite values")
        zr = np.stack([np.asarray(zr0, dtype=float), np.asarray(zr1, dtype=float)], axis=1)
        force = None
        if force0 is not None:
            f0 = np.asarray(force0, dtype=float)
            force = np.stack([f0, f0 if force1 is None else np.asarray(force1, dtype=float)], axis=1)
        elif force1 is not None:
            force = np.stack([np.zeros((zr.shape[0], nc)), np.asarray(force1, dtype=float)], axis=1)
        Z, P = self.steps(x, pattern, zr, force, None if damping is None else np.asarray(damping, dtype=float)[:, None])
        return Z[:, 0], P[:, 0]

    def steps(
        self,
        x: np.ndarray,
        pattern: np.ndarray,
        zr: np.ndarray,
        force: np.ndarray | None = None,
        damping: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """``K`` physics steps in one compiled call (:func:`.exact.steps`): the states and patterns after each.

        Parameters
        ----------
        x : (N, n_states) state at the start
        pattern : (N,) contact pattern at the start
        zr : (N, K+1, n_corners) road height under each wheel at the K+1 sample times, m
        force : (N, K+1, n_corners) actuator force at the sample times (first-order held between them), N;
            default zero
        damping : (N, K, n_corners) damping added between body and wheel during each step, N*s/m (as in
            :meth:`step`); default none

        Returns
        -------
        (Z, P) : the states ``(N, K, n_states)`` and patterns ``(N, K)`` after each step
        """
        x = np.ascontiguousarray(x, dtype=float)
        zr = np.ascontiguousarray(zr, dtype=float)
        n, nc = self.n_states, self.n_corners
        if x.ndim != 2 or x.shape[1] != n:
            raise ValueError(f"x must have shape (N, {n}) (N cars, n_states), got {x.shape}")
        N = x.shape[0]
        if zr.ndim != 3 or zr.shape[0] != N or zr.shape[1] < 2 or zr.shape[2] != nc:
            raise ValueError(f"zr must have shape ({N}, K+1, {nc}) with K >= 1 (road heights at the samples, m), "
                             f"got {zr.shape}")
        K = zr.shape[1] - 1
        if not np.all(np.isfinite(zr)):
            raise ValueError("zr must be finite; got non-finite values")
        if force is None:
            force = np.zeros_like(zr)
        force = np.ascontiguousarray(force, dtype=float)
        if force.shape != zr.shape:
            raise ValueError(f"force must have the shape of zr {zr.shape} (N, K+1, n_corners), got {force.shape}")
        if not np.all(np.isfinite(force)):
            raise ValueError("force must be finite; got non-finite values")
        damped = damping is not None
        d = np.ascontiguousarray(damping, dtype=float) if damped else np.zeros((1, 1, nc))
        if damped and d.shape != (N, K, nc):
            raise ValueError(f"damping must have shape ({N}, {K}, {nc}) (N*s/m per step and corner), got {d.shape}")
        if damped and not np.all(np.isfinite(d)):
            raise ValueError("damping must be finite (N*s/m); got non-finite values")
        p = np.ascontiguousarray(pattern, dtype=np.int64)
        if p.shape != (N,):
            raise ValueError(f"pattern must have shape ({N},), got {p.shape}")
        return self.steps_unchecked(x, p, zr, force, d if damped else None)

    def steps_unchecked(self, x: np.ndarray, pattern: np.ndarray, zr: np.ndarray, force: np.ndarray,
                        damping: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`steps` for callers whose arrays are already what it checks (C-contiguous float64 of the
        right shapes, finite; ``pattern`` int64): the env's control period."""
        N, K = zr.shape[0], zr.shape[1] - 1
        Z = np.empty((N, K, self.n_states))
        P = np.empty((N, K), dtype=np.int64)
        damped = damping is not None
        exact.steps(x, pattern, zr, force, damping if damped else self._no_damping, damped,
                    damped or self._nonlinear, self._linear_contact, self.levels, self.dt, *self._kernel_args, Z, P)
        return Z, P


def _car_data(model: System) -> tuple[object, ...]:
    """What the compiled steps read of the car (the arguments ``nb ... stops`` of :func:`.exact.steps`)."""
    car: LinearModel = model.car if isinstance(model, AugmentedModel) else model
    nc = car.n_corners
    curves = [c.damper.tables() if c.damper is not None else None for c in car.corners]
    m = max([2] + [v.shape[1] for v, _, _ in filter(None, curves)])
    dv, df = np.zeros((nc, 2, m)), np.zeros((nc, 2, m))
    dn = np.full((nc, 2), 2, dtype=np.int64)
    stops = np.zeros((nc, 3))
    for i, (corner, curve) in enumerate(zip(car.corners, curves, strict=True)):
        if curve is not None:
            v, f, n = curve
            dv[i, :, : v.shape[1]], df[i, :, : v.shape[1]], dn[i] = v, f, n
        if corner.bump_stops is not None:
            b = corner.bump_stops
            stops[i] = (b.compression, b.extension, b.stiffness)
    dmp_on = np.array([c is not None for c in curves])
    stop_on = np.array([c.bump_stops is not None for c in car.corners])
    return (len(car.body_dofs), car.n_dof, car.static_loads, car.kt, car.ct, np.ascontiguousarray(car.travel_map),
            car.c_susp, dmp_on, dv, df, dn, stop_on, stops)
