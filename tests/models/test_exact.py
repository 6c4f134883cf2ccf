"""The compiled exact physics steps (``models/exact.py``, issue 13) against references written here.

The reference is the quarter car's equations of motion typed in from the free-body diagram (not the
package's matrices, damper tables or force laws), with the damper curve interpolated by ``np.interp``,
integrated by ``scipy.integrate.solve_ivp`` (Radau, rtol 1e-10, steps of at most 0.1 ms; its events stop
and restart it at every bump-stop contact, lift-off and touch-down, so it never steps across one).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from suspension_env.analysis.simulate import simulate
from suspension_env.models import BumpStops, DamperCurve, Stepper
from suspension_env.roads import HalfSineBump

REBOUND = ((0.1, 400.0), (0.5, 1600.0))  # (m/s, N): digressive, stiffer in rebound
BUMP = ((0.1, 250.0), (0.5, 700.0))
STOP = (0.035, 0.035, 2.0e5)  # compression, extension (m), rate (N/m)


def _damper(v: float) -> float:
    """The curve above: linear between (0, 0) and the points, the last segment's slope beyond."""
    pts = REBOUND if v >= 0 else BUMP
    vs = np.array([0.0] + [p[0] for p in pts])
    fs = np.array([0.0] + [p[1] for p in pts])
    s = abs(v)
    f = fs[-1] + (fs[-1] - fs[-2]) / (vs[-1] - vs[-2]) * (s - vs[-1]) if s > vs[-1] else float(np.interp(s, vs, fs))
    return f if v >= 0 else -f


def _reference(p, road, speed, t_eval):  # type: ignore[no-untyped-def]
    """States [zs, zu, vs, vu] from static equilibrium, one-sided tire, bump stops, the damper curve."""
    g = p.g
    static = (p.ms + p.mu) * g
    comp, ext, k_stop = STOP

    def zr(t: float) -> tuple[float, float]:
        x = speed * t
        return float(road.height(np.array([x]))[0]), float(road.slope(np.array([x]))[0]) * speed

    def tire(t: float, y: np.ndarray) -> tuple[float, float]:
        h, dh = zr(t)
        pen = static / p.kt + h - y[1]
        return pen, static + p.kt * (h - y[1]) + p.ct * (dh - y[3])

    def rhs(t: float, y: np.ndarray, on: bool) -> list[float]:
        s, v = y[0] - y[1], y[2] - y[3]
        stop = k_stop * (max(-comp - s, 0.0) - max(s - ext, 0.0))
        apart = -p.ks * s - _damper(v) + stop  # dynamic force pushing body and wheel apart, N
        ft = tire(t, y)[1] if on else 0.0
        return [y[2], y[3], apart / p.ms, (ft - static - apart) / p.mu]

    def kinks(on: bool) -> list:  # type: ignore[type-arg]
        def stop_lo(t, y, *_):  # type: ignore[no-untyped-def]
            return y[0] - y[1] + comp

        def stop_hi(t, y, *_):  # type: ignore[no-untyped-def]
            return y[0] - y[1] - ext

        def contact(t, y, *_):  # type: ignore[no-untyped-def]
            pen, force = tire(t, y)
            return min(pen, force) if on else pen

        for e in (stop_lo, stop_hi, contact):
            e.terminal = True  # type: ignore[attr-defined]
        return [stop_lo, stop_hi, contact]

    t0, y0, on = 0.0, np.zeros(4), True
    ts, ys = [], []
    t_end = float(t_eval[-1])
    while t0 < t_end:
        sol = solve_ivp(rhs, (t0, t_end), y0, method="Radau", rtol=1e-10, atol=1e-12, max_step=1e-4,
                        args=(on,), events=kinks(on), dense_output=True)
        t1 = float(sol.t[-1])
        inside = (t_eval >= t0) & (t_eval <= t1)
        if np.any(inside):
            ts.append(t_eval[inside])
            ys.append(sol.sol(t_eval[inside]).T)
        t_eval = t_eval[~inside]
        y0 = sol.y[:, -1].copy()
        if sol.status == 1:  # an event: step past the kink, then decide the contact state there
            t1 += 1e-9
            y0 = sol.sol(t1)
            pen, force = tire(t1, y0)
            on = pen > 0.0 and force > 0.0
        t0 = t1
    return np.concatenate(ts), np.concatenate(ys)


@pytest.mark.parametrize("height", [0.06, 0.12])  # both engage the stops and lift the wheel off (12 cm: longer)
def test_nonlinear_quarter_car_matches_an_independent_ode(sedan, height):
    p = replace(sedan, ct=50.0, damper=DamperCurve(bump=BUMP, rebound=REBOUND), bump_stops=BumpStops(*STOP))
    road = HalfSineBump(height=height, length=0.5, start=1.0)
    speed = 10.0
    r = simulate(p, road, speed, duration=0.6)
    t_ref, y_ref = _reference(p, road, speed, r.t)
    np.testing.assert_allclose(t_ref, r.t)
    travel = r.x[:, 0] - r.x[:, 1]
    assert np.max(np.abs(travel)) > STOP[0]  # the stops are engaged
    assert np.sum(r.pattern == 0) > 20  # and the tire leaves the road (measured: 47 and 78 samples of 1 ms)
    # the exact stepper's error is that of the first-order hold of the state-dependent force, O(dt^2): measured
    # 0.04-0.12 % of each state's peak; without the stops or with a linear damper the same comparison is 20-100 %
    for col in range(4):
        scale = np.max(np.abs(y_ref[:, col]))
        np.testing.assert_allclose(r.x[:, col], y_ref[:, col], atol=3e-3 * scale)
    np.testing.assert_allclose(travel, y_ref[:, 0] - y_ref[:, 1], atol=3e-3 * np.max(np.abs(travel)))


def test_added_damping_converges_to_a_car_with_that_damping(sedan):
    """A constant added damping ``d`` (the semi-active path, held by the predictor-corrector) against the car
    with ``cs + d``, a linear model the stepper integrates exactly: close at 1 ms, and the error falls as
    dt^2 (about 4 x for half the step), the order of a first-order hold of a state-dependent force."""
    d = 1500.0
    rng = np.random.default_rng(3)
    x0 = np.zeros((4, 4))
    x0[:, 0] = rng.uniform(-0.03, 0.03, 4)  # body displacements: the tires stay on the road
    p0 = np.full(4, 1)
    T = 0.4  # s
    errors = []
    for dt in (1e-3, 5e-4):
        K = round(T / dt)
        zr = np.zeros((4, K + 1, 1))
        Za, Pa = Stepper(replace(sedan, cs=sedan.cs + d), dt=dt).steps(x0, p0, zr)
        Zb, Pb = Stepper(sedan, dt=dt).steps(x0, p0, zr, None, np.full((4, K, 1), d))
        assert np.all(Pa == 1) and np.all(Pb == 1)
        scale = np.max(np.abs(Za), axis=(0, 1))  # per state
        errors.append(np.max(np.abs(Zb - Za), axis=(0, 1)) / scale)
    assert np.all(errors[0] < 3e-3)
    assert np.all(3.0 < errors[0] / errors[1]) and np.all(errors[0] / errors[1] < 5.0)


def test_steps_equals_one_step_at_a_time_across_contact_switches(sedan):
    s = Stepper(sedan)
    x0 = np.zeros((3, 4))
    x0[:, 1] = (0.0, 0.02, 0.05)  # wheels pushed up by 0, 2, 5 cm: the last two rebound off the road
    x0[:, 3] = (0.0, 1.0, 2.0)
    p0 = np.full(3, 1)
    K = 300
    zr = np.zeros((3, K + 1, 1))
    Z, P = s.steps(x0, p0, zr)
    x, p = x0, p0
    for i in range(K):
        x, p = s.step(x, p, zr[:, i], zr[:, i + 1])
        np.testing.assert_array_equal(x, Z[:, i])
        np.testing.assert_array_equal(p, P[:, i])
    assert np.any(P[2] == 0)  # a switch happened


def test_steps_names_its_bad_inputs(sedan):
    s = Stepper(sedan)
    x, p = s.equilibrium(2)
    with pytest.raises(ValueError, match="zr must have shape"):
        s.steps(x, p, np.zeros((2, 1, 1)))
    with pytest.raises(ValueError, match="zr must be finite"):
        s.steps(x, p, np.full((2, 3, 1), np.nan))
    with pytest.raises(ValueError, match="force must have the shape"):
        s.steps(x, p, np.zeros((2, 3, 1)), np.zeros((2, 2, 1)))
    with pytest.raises(ValueError, match="damping must have shape"):
        s.steps(x, p, np.zeros((2, 3, 1)), None, np.zeros((2, 3, 1)))
    with pytest.raises(ValueError, match="damping must be finite"):
        s.steps(x, p, np.zeros((2, 3, 1)), None, np.full((2, 2, 1), np.inf))
    with pytest.raises(ValueError, match="x must have shape"):
        s.steps(np.zeros((2, 5)), p, np.zeros((2, 3, 1)))
