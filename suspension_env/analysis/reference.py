"""Independent reference solution: ``scipy.integrate.solve_ivp`` on equations of motion written here.

Used by the accuracy benchmark and the tests to check the exact-discretization stepper. It shares
nothing with the stepper but the vehicle's description (corner positions, rates, masses, static
loads, anti-roll bars): the right-hand side is assembled here from Newton's laws, force by force;
the time integration (DOP853), the road input (analytic height and slope, no hold), the static
equilibrium and the contact switching (``solve_ivp`` events located to solver tolerance) are
independent of the stepper. Integration is restarted at every slope or height break of the road
under any wheel.

Equations of motion (coordinates from static equilibrium, up positive; see
:mod:`suspension_env.models.params` for the sign conventions). Corner ``i`` at ``(x_i, y_i)`` has
the body point ``z_i = zs - x_i theta + y_i phi`` (the dofs the vehicle has), the travel
``s_i = z_i - zw_i`` and the rate ``v_i``. The suspension pushes body and wheel apart with

    F_i = -k_i s_i - c_i v_i - sum_bars karb (s_i - s_j)          (bar (i, j): +karb (s_i - s_j) on j)

and the tire pushes the wheel up with ``P_i = kt_i (zr_i - zw_i) + ct_i (zr_i' - zw_i')`` beyond its
static load ``W_i`` while in contact, and with ``-W_i`` (no force at all) off the road. Then

    ms zs'' = sum F_i,   iy theta'' = -sum x_i F_i,   ix phi'' = sum y_i F_i,   mw_i zw_i'' = P_i - F_i.

A tire in contact leaves the road when its total force ``W_i + P_i`` or its compression
``W_i / kt_i + zr_i - zw_i`` falls through zero; a tire off the road lands when its compression
rises through zero. Tires whose switches coincide (the two wheels of an axle of a symmetric car on
identical tracks) switch together.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from ..models import BODY_DOFS, ContactMode, VehicleParams, describe
from ..roads import Road, RoadPair, wheel_heights, wheel_slopes
from ._common import check_road, positive, track_breakpoints


@dataclass(frozen=True)
class ReferenceResult:
    """States and inputs of the reference solution at the requested times (state order as the model's)."""

    t: np.ndarray  # (T,) s
    x: np.ndarray  # (T, n) states
    xdot: np.ndarray  # (T, n) state derivatives
    zr: np.ndarray  # (T, nc) road height under each wheel, m
    dzr: np.ndarray  # (T, nc) road vertical velocity under each wheel, m/s
    pattern: np.ndarray  # (T,) contact pattern
    tire_force: np.ndarray  # (T, nc) total tire force, N


class _Car:
    """The equations of motion above, from the vehicle's description."""

    def __init__(self, params: VehicleParams) -> None:
        v = describe(params)
        cs = v.corners
        self.nb, self.nc = len(v.dofs), len(cs)
        self.n = self.nb + self.nc
        # arm[i, j]: vertical motion of corner i's body point per unit of body dof j (the dof's lever: heave 1,
        # pitch -x, roll y; the sign conventions, not the assembly this reference checks)
        self.arm = np.array([[BODY_DOFS[d].lever(c.x, c.y) for d in v.dofs] for c in cs])
        self.inertia = np.array(v.model.body_mass, dtype=float)
        self.mw = np.array([c.mass for c in cs])
        self.k = np.array([c.k for c in cs])
        self.c = np.array([c.c for c in cs])
        self.kt = np.array([c.kt for c in cs])
        self.ct = np.array([c.ct for c in cs])
        self.w = np.array([c.static_load for c in cs])
        self.bars = tuple(v.model.couplings)

    def accelerations(self, q: np.ndarray, qd: np.ndarray, zr: np.ndarray, dzr: np.ndarray,
                      on: np.ndarray) -> np.ndarray:
        """Generalized accelerations (n,) for positions ``q``, velocities ``qd``, contact ``on``."""
        nb = self.nb
        s = self.arm @ q[:nb] - q[nb:]
        sd = self.arm @ qd[:nb] - qd[nb:]
        f = -self.k * s - self.c * sd
        for i, j, rate in self.bars:
            f[i] -= rate * (s[i] - s[j])
            f[j] += rate * (s[i] - s[j])
        p = np.where(on, self.kt * (zr - q[nb:]) + self.ct * (dzr - qd[nb:]), -self.w)
        body = self.arm.T @ f / self.inertia
        wheels = (p - f) / self.mw
        return np.concatenate([body, wheels])

    def rhs(self, x: np.ndarray, zr: np.ndarray, dzr: np.ndarray, on: np.ndarray) -> np.ndarray:
        return np.concatenate([x[self.n :], self.accelerations(x[: self.n], x[self.n :], zr, dzr, on)])

    def tire_force(self, x: np.ndarray, zr: np.ndarray, dzr: np.ndarray) -> np.ndarray:
        """Total tire force (..., nc) a tire in contact would carry, N."""
        zw, vw = x[..., self.nb : self.n], x[..., self.n + self.nb :]
        return self.w + self.kt * (zr - zw) + self.ct * (dzr - vw)

    def compression(self, x: np.ndarray, zr: np.ndarray) -> np.ndarray:
        """Geometric tire compression (..., nc), m: > 0 touches the road."""
        return self.w / self.kt + zr - x[..., self.nb : self.n]

    def at_rest(self, zr: np.ndarray) -> np.ndarray:
        """State at rest in static equilibrium on road heights ``zr`` (every tire in contact).

        The accelerations are linear in the positions: probe them at zero and along each position,
        then solve for the positions where they vanish.
        """
        on = np.ones(self.nc, dtype=bool)
        zero = np.zeros(self.n)
        a0 = self.accelerations(zero, zero, zr, np.zeros(self.nc), on)
        J = np.column_stack([self.accelerations(e, zero, zr, np.zeros(self.nc), on) - a0 for e in np.eye(self.n)])
        q = np.linalg.solve(J, -a0)
        return np.concatenate([q, zero])


def reference_solution(
    params: VehicleParams,
    road: Road | RoadPair,
    speed: float,
    t_eval: np.ndarray,
    contact: ContactMode = "one_sided",
    x_start: float = 0.0,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_step: float = 2e-3,
) -> ReferenceResult:
    """Passive response of ``params`` driving over ``road`` at ``speed`` (m/s), at times ``t_eval`` (s).

    ``road`` is a Road (the same under every wheel) or a RoadPair (each wheel on its own track). The
    leading wheel is at ``x_start`` at t = 0 and the vehicle starts at rest in static equilibrium
    with the road under its wheels. Linear suspensions only (no damper curve, no bump stops).
    """
    vehicle = describe(params)
    if vehicle.model.nonlinear:
        raise ValueError("reference_solution supports linear suspensions only (no damper curve, no bump stops)")
    if contact not in ("one_sided", "linear"):
        raise ValueError(f"contact must be 'one_sided' or 'linear', got {contact!r}")
    road = check_road(road)
    speed = positive("speed", speed, "m/s")
    car = _Car(params)
    offsets = vehicle.wheel_offsets
    t_eval = np.asarray(t_eval, dtype=float)
    t_end = float(t_eval[-1])
    nc = car.nc

    def road_at(t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        xw = x_start + np.asarray(t)[..., None] * speed + offsets
        return wheel_heights(road, vehicle.tracks, xw), speed * wheel_slopes(road, vehicle.tracks, xw)

    def mask(p: int) -> np.ndarray:
        return np.array([(p >> i) & 1 for i in range(nc)], dtype=bool)

    def rhs(t: float, x: np.ndarray, p: int) -> np.ndarray:
        zr, dzr = road_at(t)
        return car.rhs(x, zr, dzr, mask(p))

    # time breaks where a wheel crosses a road break on its track
    breaks: list[float] = []
    for off, track in zip(offsets, vehicle.tracks, strict=True):
        bp = track_breakpoints(road, track, x_start + off, x_start + off + speed * t_end)
        breaks.extend(((bp - x_start - off) / speed).tolist())
    segments = [0.0, *sorted({b for b in breaks if 0.0 < b < t_end}), t_end]

    def make_events(p: int) -> list:
        events = []
        for i in range(nc):

            def force_ev(t: float, x: np.ndarray, p: int = p, i: int = i) -> float:  # solve_ivp passes args
                zr, dzr = road_at(t)
                return float(car.tire_force(x, zr, dzr)[i])

            def pen_ev(t: float, x: np.ndarray, p: int = p, i: int = i) -> float:
                zr, _ = road_at(t)
                return float(car.compression(x, zr)[i])

            pen_ev.terminal = True  # type: ignore[attr-defined]
            if (p >> i) & 1:
                force_ev.terminal = True  # type: ignore[attr-defined]
                force_ev.direction = -1  # type: ignore[attr-defined]
                pen_ev.direction = -1  # type: ignore[attr-defined]
                events += [(force_ev, i), (pen_ev, i)]
            else:
                pen_ev.direction = 1  # type: ignore[attr-defined]
                events += [(pen_ev, i)]
        return events

    scale = np.concatenate([car.w, car.w / car.kt])  # N and m: the event functions' natural sizes

    def simultaneous(evs: list, sol: Any, t0: float, t_stop: float) -> set[int]:
        """Corners whose events cross zero at ``t_stop`` too (to 1e-9 of their scale, in their direction).

        solve_ivp stops at the first terminal root and drops the others of the same step, so wheels that
        leave or land together (a symmetric car on identical tracks) would otherwise switch one at a
        time.
        """
        back = t_stop - min(1e-7, 0.5 * (t_stop - t0))
        x1, x0 = sol.sol(t_stop), sol.sol(back)
        out = set()
        for j, (ev, i) in enumerate(evs):
            g1, g0 = ev(t_stop, x1), ev(back, x0)
            size = scale[i] if ev.__name__ == "force_ev" else scale[nc + i]
            if abs(g1) <= 1e-9 * size and (g1 - g0) * ev.direction > 0 and not sol.t_events[j].size:
                out.add(i)
        return out

    zr0, _ = road_at(0.0)
    x = car.at_rest(zr0)
    p = (1 << nc) - 1
    ts: list[np.ndarray] = []
    xs: list[np.ndarray] = []
    ps: list[np.ndarray] = []
    for a, b in zip(segments[:-1], segments[1:], strict=True):
        t = a
        while t < b:
            evs = make_events(p) if contact == "one_sided" else []
            sol = solve_ivp(
                rhs, (t, b), x, method="DOP853", args=(p,), rtol=rtol, atol=atol,
                events=[e for e, _ in evs] or None, max_step=max_step, dense_output=True,
            )
            if not sol.success:
                raise RuntimeError(f"reference solver failed at t={t}: {sol.message}")
            t_stop = float(sol.t[-1])
            last = t_stop >= t_end
            sel = t_eval[(t_eval >= t) & ((t_eval < t_stop) | (last & (t_eval <= t_stop)))]
            if sel.size:
                ts.append(sel)
                xs.append(sol.sol(sel).T)
                ps.append(np.full(sel.size, p))
            x = sol.y[:, -1].copy()
            if sol.status == 1:  # a contact event ended the piece: toggle that corner, and its twins
                k = next(k for k, te in enumerate(sol.t_events) if te.size)
                fired = {evs[k][1]} | simultaneous(evs, sol, t, t_stop)
                for i in fired:
                    p ^= 1 << i
                t = t_stop
            else:
                t = b
    t_all = np.concatenate(ts)
    x_all = np.concatenate(xs)
    p_all = np.concatenate(ps)
    if t_all.size != t_eval.size or np.any(np.diff(t_all) <= 0):
        raise RuntimeError("reference solver did not return every requested time exactly once")
    zr, dzr = road_at(t_all)
    xdot = np.stack([car.rhs(xi, z, dz, mask(int(pi))) for xi, z, dz, pi in zip(x_all, zr, dzr, p_all, strict=True)])
    ft = car.tire_force(x_all, zr, dzr)
    if contact == "one_sided":
        on = ((p_all[:, None] >> np.arange(nc)) & 1).astype(bool)
        ft = np.where(on, ft, 0.0)
    return ReferenceResult(t=t_all, x=x_all, xdot=xdot, zr=zr, dzr=dzr, pattern=p_all, tire_force=ft)
