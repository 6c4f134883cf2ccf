"""The exact physics steps, compiled: one-sided contact with located switches, and the state-dependent
suspension forces (damper curves, bump stops, a semi-active damper's added damping).

This is the stepping of :class:`~suspension_env.models.stepper.Stepper` (its docstring gives the method:
exact discretization for first-order-held inputs, binary search of a contact switch with the precomputed
sub-steps, predictor-corrector hold of the state-dependent force), one car at a time and all the physics
samples of a call in one loop. It reads the stepper's transition tables; it derives no dynamics itself.
The force laws of the damper curve and the bump stop are defined here once: :class:`DamperCurve.force
<suspension_env.models.params.DamperCurve>` and :class:`BumpStops.force
<suspension_env.models.params.BumpStops>` call the same compiled functions.
"""

from __future__ import annotations

import numpy as np

from ..jit import jit

#: The files this module's compiled code inlines, with their digests (Numba's cache: suspension_env.jit)
_COMPILED_WITH = {"jit.py": "8e02e8a4bc298033"}

#: The most contact switches located within one physics step; past them (chatter) the step is finished
#: in the current pattern.
MAX_SWITCHES_PER_STEP = 4


@jit(inline="always")
def bump_stop_force(s: float, compression: float, extension: float, stiffness: float) -> float:  # pragma: no cover
    """Bump-stop force (N, positive pushes body and wheel apart) at travel ``s`` (m): a linear spring of
    ``stiffness`` (N/m) on the travel beyond ``extension`` or below ``-compression`` (m)."""
    return stiffness * (max(-compression - s, 0.0) - max(s - extension, 0.0))


@jit(inline="always")
def damper_force(v: np.ndarray, f: np.ndarray, n: np.ndarray, c: int, rate: float) -> float:  # pragma: no cover
    """Damper force (N) of curve ``c`` of the tables ``v, f (curves, 2, m)``, ``n (curves, 2)`` resisting the
    extension rate ``rate`` (m/s): branch 0 (rebound) for ``rate >= 0``, branch 1 (bump) as a negative force;
    each branch is linear between its ``n`` points ``(v, f)`` from ``(0, 0)`` and extrapolated with the last
    segment's slope."""
    b = 0 if rate >= 0.0 else 1
    speed = abs(rate)
    m = n[c, b]
    out = f[c, b, m - 1] + (f[c, b, m - 1] - f[c, b, m - 2]) / (v[c, b, m - 1] - v[c, b, m - 2]) * (speed - v[c, b, m - 1])
    for i in range(1, m):
        if speed <= v[c, b, i]:
            out = f[c, b, i - 1] + (f[c, b, i] - f[c, b, i - 1]) * ((speed - v[c, b, i - 1]) / (v[c, b, i] - v[c, b, i - 1]))
            break
    return out if b == 0 else -out


@jit()
def damper_forces(rate: np.ndarray, v: np.ndarray, f: np.ndarray, n: np.ndarray) -> np.ndarray:  # pragma: no cover
    """:func:`damper_force` of curve 0 of the tables at every value of the 1-D array ``rate``."""
    out = np.empty_like(rate)
    for i in range(rate.shape[0]):
        out[i] = damper_force(v, f, n, 0, rate[i])
    return out


@jit()
def bump_stop_forces(s: np.ndarray, compression: float, extension: float, stiffness: float
                     ) -> np.ndarray:  # pragma: no cover
    """:func:`bump_stop_force` of every value of the 1-D array ``s``."""
    out = np.empty_like(s)
    for i in range(s.shape[0]):
        out[i] = bump_stop_force(s[i], compression, extension, stiffness)
    return out


@jit(inline="always")
def tire_penetration(static: float, kt: float, zr: float, zw: float) -> float:  # pragma: no cover
    """Geometric tire compression (m) of a corner: static deflection ``static / kt`` plus road ``zr`` minus
    wheel ``zw``; > 0 touches."""
    return static / kt + zr - zw


@jit(inline="always")
def tire_force(static: float, kt: float, ct: float, zr: float, dzr: float, zw: float, vw: float
               ) -> float:  # pragma: no cover
    """Total tire force (N) a tire in contact carries: static load plus ``kt`` on the deflection and ``ct``
    on its rate (road rate ``dzr`` minus wheel velocity ``vw``)."""
    return static + kt * (zr - zw) + ct * (dzr - vw)


@jit(inline="always")
def _pattern(x, zr, dzr, nb, nd, static, kt, ct):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Contact pattern (bit c: corner c's tire touches the road and pushes on it) of the car state ``x``."""
    p = 0
    for c in range(static.shape[0]):
        zw, vw = x[nb + c], x[nd + nb + c]
        if (tire_penetration(static[c], kt[c], zr[c], zw) > 0.0
                and tire_force(static[c], kt[c], ct[c], zr[c], dzr[c], zw, vw) > 0.0):
            p |= 1 << c
    return p


@jit(inline="always")
def state_force(x, out, d, damped, S, nd, c_lin, dmp_on, dmp_v, dmp_f, dmp_n, stop_on, stops
                 ):  # type: ignore[no-untyped-def]  # pragma: no cover
    """The state-dependent force between body and wheel of each corner (N) into ``out``: the damper curve
    minus its linear part, the bump stop, ``-d * rate`` for an added damping ``d`` (N*s/m; ``damped``)."""
    for c in range(out.shape[0]):
        s, v = 0.0, 0.0
        for q in range(nd):
            s += S[c, q] * x[q]
            v += S[c, q] * x[nd + q]
        f = 0.0
        if dmp_on[c]:
            f -= damper_force(dmp_v, dmp_f, dmp_n, c, v) - c_lin[c] * v
        if stop_on[c]:
            f += bump_stop_force(s, stops[c, 0], stops[c, 1], stops[c, 2])
        if damped:
            f -= d[c] * v
        out[c] = f


@jit(inline="always")
def _full(x, p, za, zb, f0, f1, combined, out):  # type: ignore[no-untyped-def]  # pragma: no cover
    """``out = combined[p] @ [x, f0, f1, za, zb, 1]``: one whole physics step in pattern ``p`` (indexed, no
    views: a view per row costs more than the row's arithmetic)."""
    n, nc = x.shape[0], za.shape[0]
    for i in range(n):
        acc = combined[p, i, n + 4 * nc]
        for j in range(n):
            acc += combined[p, i, j] * x[j]
        for c in range(nc):
            acc += (combined[p, i, n + c] * f0[c] + combined[p, i, n + nc + c] * f1[c]
                    + combined[p, i, n + 2 * nc + c] * za[c] + combined[p, i, n + 3 * nc + c] * zb[c])
        out[i] = acc


@jit(inline="always")
def _sub(x, p, j, t0, T, za, zb, f0, f1, phi, gf0, gf1, gr0, gr1, gc, out, zend
         ):  # type: ignore[no-untyped-def]  # pragma: no cover
    """The sub-step of ``2**j`` time units from time ``t0`` (units of ``dt / T``) in pattern ``p`` into
    ``out``; the road height at its end into ``zend``."""
    a = t0 / T
    b = (t0 + (1 << j)) / T
    n, nc = x.shape[0], za.shape[0]
    for c in range(nc):
        zend[c] = za[c] + (zb[c] - za[c]) * b
    for i in range(n):
        acc = gc[p, j, i]
        for q in range(n):
            acc += phi[p, j, i, q] * x[q]
        for c in range(nc):
            acc += (gf0[p, j, i, c] * (f0[c] + (f1[c] - f0[c]) * a) + gf1[p, j, i, c] * (f0[c] + (f1[c] - f0[c]) * b)
                    + gr0[p, j, i, c] * (za[c] + (zb[c] - za[c]) * a) + gr1[p, j, i, c] * zend[c])
        out[i] = acc


@jit(inline="always")
def _advance(x, p, za, zb, f0, f1, out, w, tabs, car, levels, dt, linear_contact
             ):  # type: ignore[no-untyped-def]  # pragma: no cover
    """One physics step of the state ``x`` in pattern ``p`` into ``out``; returns the pattern at its end.
    Where the pattern at the end differs, the step is re-taken with the switches located (at most
    :data:`MAX_SWITCHES_PER_STEP`; then it is finished in the current pattern)."""
    combined, phi, gf0, gf1, gr0, gr1, gc = tabs
    nb, nd, static, kt, ct = car
    _full(x, p, za, zb, f0, f1, combined, out)
    if linear_contact:
        return p
    dz, xt, zend = w
    nc = za.shape[0]
    for c in range(nc):
        dz[c] = (zb[c] - za[c]) / dt
    p1 = _pattern(out, zb, dz, nb, nd, static, kt, ct)
    if p1 == p:
        return p
    T = 1 << levels
    t = 0
    n = x.shape[0]
    for q in range(n):
        out[q] = x[q]
    for _ in range(MAX_SWITCHES_PER_STEP):
        for j in range(levels - 1, -1, -1):  # the largest time in [t, T] up to which the pattern holds
            if t + (1 << j) <= T:
                _sub(out, p, j, t, T, za, zb, f0, f1, phi, gf0, gf1, gr0, gr1, gc, xt, zend)
                if _pattern(xt, zend, dz, nb, nd, static, kt, ct) == p:
                    for q in range(n):
                        out[q] = xt[q]
                    t += 1 << j
        if t >= T:
            break
        _sub(out, p, 0, t, T, za, zb, f0, f1, phi, gf0, gf1, gr0, gr1, gc, xt, zend)  # across the switch
        for q in range(n):
            out[q] = xt[q]
        t += 1
        p = _pattern(xt, zend, dz, nb, nd, static, kt, ct)
    for j in range(levels - 1, -1, -1):  # chatter: the rest of the step in the current pattern
        if t + (1 << j) <= T:
            _sub(out, p, j, t, T, za, zb, f0, f1, phi, gf0, gf1, gr0, gr1, gc, xt, zend)
            for q in range(n):
                out[q] = xt[q]
            t += 1 << j
    return p


@jit()
def steps(x0, p0, zr, force, damping, damped, state_forces, linear_contact, levels, dt, combined, phi, gf0, gf1,
          gr0, gr1, gc, nb, nd, static, kt, ct, S, c_lin, dmp_on, dmp_v, dmp_f, dmp_n, stop_on, stops, Z, P
          ):  # type: ignore[no-untyped-def]  # pragma: no cover
    """``K = zr.shape[1] - 1`` physics steps of the cars ``x0 (N, n)`` in the patterns ``p0 (N,)``, with the
    road heights ``zr`` and actuator forces ``force`` ``(N, K+1, nc)`` at the samples (first-order held),
    and, where ``damped``, the added damping ``damping (N, K, nc)`` (N*s/m) of each step: the states after
    each step into ``Z (N, K, n)``, the patterns into ``P (N, K)``. With ``state_forces`` (a damper curve,
    bump stops, or ``damped``) each step is a predictor-corrector: the state-dependent force at the start,
    a predicted step, the force at its end, the step again with that force held first-order.
    The car's data: ``nb`` body dofs, ``nd`` dofs, per corner the static load (N), tire rate (N/m) and
    damping (N*s/m), the travel map ``S (nc, nd)``, the linear damping ``c_lin``, the damper curves
    (``dmp_on``, tables ``dmp_v, dmp_f (nc, 2, m)``, counts ``dmp_n (nc, 2)``) and the bump stops
    (``stop_on``, ``stops (nc, 3)``: compression, extension, stiffness)."""
    N, n = x0.shape
    K, nc = zr.shape[1] - 1, zr.shape[2]
    tabs = (combined, phi, gf0, gf1, gr0, gr1, gc)
    car = (nb, nd, static, kt, ct)
    x = np.empty(n)
    xp = np.empty(n)
    xn = np.empty(n)
    w = (np.empty(nc), np.empty(n), np.empty(nc))
    fa = np.empty(nc)
    fb = np.empty(nc)
    fnl = np.empty(nc)
    d = np.zeros(nc)
    za = np.empty(nc)
    zb = np.empty(nc)
    f0 = np.empty(nc)
    f1 = np.empty(nc)
    for r in range(N):
        for q in range(n):
            x[q] = x0[r, q]
        p = p0[r]
        for i in range(K):
            for c in range(nc):
                za[c], zb[c] = zr[r, i, c], zr[r, i + 1, c]
                f0[c], f1[c] = force[r, i, c], force[r, i + 1, c]
            stages = 1
            if state_forces:  # the predictor's step, then the corrector's (one call site: one inlined copy)
                stages = 2
                if damped:
                    for c in range(nc):
                        d[c] = damping[r, i, c]
                state_force(x, fnl, d, damped, S, nd, c_lin, dmp_on, dmp_v, dmp_f, dmp_n, stop_on, stops)
                for c in range(nc):
                    fa[c] = f0[c] + fnl[c]
                    fb[c] = f1[c] + fnl[c]
            else:
                for c in range(nc):
                    fa[c], fb[c] = f0[c], f1[c]
            for stage in range(stages):
                last = stage == stages - 1
                p1 = _advance(x, p, za, zb, fa, fb, xn if last else xp, w, tabs, car, levels, dt, linear_contact)
                if not last:  # the force at the predicted end, held first-order with the one at the start
                    state_force(xp, fnl, d, damped, S, nd, c_lin, dmp_on, dmp_v, dmp_f, dmp_n, stop_on, stops)
                    for c in range(nc):
                        fb[c] = f1[c] + fnl[c]
            p = p1
            for q in range(n):
                x[q] = xn[q]
                Z[r, i, q] = xn[q]
            P[r, i] = p
