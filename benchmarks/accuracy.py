"""Accuracy of ``simulate`` (exact discretization, first-order-hold road) against scipy ``solve_ivp``.

Scenarios:
  * the report's half car on the report's bump (15 cm x 1.2 m half sine, 20 km/h, 10 m ahead);
  * the sedan quarter car on an ISO 8608 class D road at 72 km/h (seed 0), 10 s;
  * the sedan full car (7 DOF, anti-roll bars) on an 8 cm x 1 m half-sine bump under its left wheels
    only, 36 km/h, 2 m ahead: roll excited, the front left wheel leaves the road (one-sided contact).
Each at dt = 0.5, 1, 2, 5 ms, with linear and one-sided tire contact. The reference is DOP853 at
rtol 1e-10 / atol 1e-12, restarted at every slope break of the road under every wheel, with contact
switches located by solver events. Errors are relative, on the same sample times:
  peak |body acceleration| (CG), peak total tire force (worst corner), RMS body displacement;
for a vehicle with a roll dof also peak |roll acceleration| and RMS roll angle (their worst is
the "roll" column and enters the verdict).
The last column shows what a plain zero-order hold of the road at the step start (same model,
same matrices, road velocity ignored) would cost in peak tire force, for comparison.

Run: ``make bench`` or ``.venv/bin/python benchmarks/accuracy.py``. Target: <= 0.2 % at 1 ms.
"""

from __future__ import annotations

import argparse
import time
from typing import TYPE_CHECKING

import numpy as np

from suspension_env.analysis.reference import reference_solution
from suspension_env.analysis.simulate import simulate
from suspension_env.models import Stepper, describe, load_vehicle
from suspension_env.roads import ISO8608, Flat, HalfSineBump, RoadPair

if TYPE_CHECKING:  # for the type checker only: nothing more imported at run time
    from suspension_env.models import VehicleParams
    from suspension_env.roads import Road


def zoh_peak_tire_force(params, zr, dt, contact) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Peak tire force when the road heights ``zr`` (T, n_c) under the wheels are held at their step-start
    value (a naive zero-order hold)."""
    s = Stepper(params, dt=dt, contact=contact)
    x = s.model.static_state(zr[0])[None]
    pat = s.pattern(x, zr[:1], np.zeros_like(zr[:1]))
    peak = np.zeros(zr.shape[1])
    for k in range(len(zr) - 1):
        x, pat = s.step(x, pat, zr[k : k + 1], zr[k : k + 1])
        peak = np.maximum(peak, s.tire_forces(x, pat, zr[k + 1 : k + 2], np.zeros((1, zr.shape[1])))[0])
    return peak


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dts", default="0.5,1,2,5", help="physics steps in ms (default: %(default)s)")
    ap.add_argument("--iso-duration", type=float, default=10.0, help="ISO road run length, s (default: %(default)s)")
    args = ap.parse_args()
    dts = [float(v) / 1e3 for v in args.dts.split(",")]
    half = load_vehicle("service_vehicle_half")
    sedan = load_vehicle("sedan_quarter")
    full = load_vehicle("sedan_full")
    v_iso = 72 / 3.6
    scenarios: list[tuple[str, VehicleParams, Road | RoadPair, float, float]] = [
        ("report bump, half car", half, HalfSineBump(height=0.15, length=1.2, start=10.0), 20 / 3.6, 4.0),
        ("ISO 8608 D, sedan", sedan, ISO8608("D", length=v_iso * args.iso_duration + 10, seed=0), v_iso,
         args.iso_duration),
        ("left bump, full car", full, RoadPair(HalfSineBump(height=0.08, length=1.0, start=2.0), Flat()), 36 / 3.6,
         3.0),
    ]
    print(f"{'scenario':<24s} {'contact':<10s} {'dt ms':>6s} {'peak acc':>10s} {'peak Ft':>10s} "
          f"{'rms disp':>10s} {'roll':>10s} {'airborne ms':>12s} {'t_sim s':>8s} {'t_ref s':>8s} {'ref/sim':>8s} "
          f"{'ZOH peak Ft':>12s}")
    worst_1ms = 0.0
    for name, params, road, speed, duration in scenarios:
        for contact in ("linear", "one_sided"):
            for dt in dts:
                t0 = time.perf_counter()
                r = simulate(params, road, speed, duration, dt=dt, contact=contact)
                t_sim = time.perf_counter() - t0
                t0 = time.perf_counter()
                ref = reference_solution(params, road, speed, r.t, contact=contact)
                t_ref = time.perf_counter() - t0
                n = r.x.shape[1] // 2
                pa, pa_ref = np.abs(r.xdot[:, n]).max(), np.abs(ref.xdot[:, n]).max()
                e_acc = abs(pa - pa_ref) / pa_ref
                e_ft = np.max(np.abs(r.tire_force.max(0) - ref.tire_force.max(0)) / ref.tire_force.max(0))
                rms, rms_ref = np.sqrt(np.mean(r.x[:, 0] ** 2)), np.sqrt(np.mean(ref.x[:, 0] ** 2))
                e_rms = abs(rms - rms_ref) / rms_ref
                e_roll = float("nan")
                vehicle = describe(params)
                if "roll" in vehicle.dofs:
                    j = vehicle.dof_index("roll")
                    pr, pr_ref = np.abs(r.xdot[:, n + j]).max(), np.abs(ref.xdot[:, n + j]).max()
                    rr, rr_ref = np.sqrt(np.mean(r.x[:, j] ** 2)), np.sqrt(np.mean(ref.x[:, j] ** 2))
                    e_roll = max(abs(pr - pr_ref) / pr_ref, abs(rr - rr_ref) / rr_ref)
                zoh = zoh_peak_tire_force(params, r.zr, dt, contact)
                e_zoh = np.max(np.abs(zoh - ref.tire_force.max(0)) / ref.tire_force.max(0))
                air = (r.pattern != (1 << r.zr.shape[1]) - 1).sum() * dt * 1e3
                air_ref = (ref.pattern != (1 << r.zr.shape[1]) - 1).sum() * dt * 1e3
                if dt == 1e-3:
                    worst_1ms = max(worst_1ms, e_acc, e_ft, e_rms, 0.0 if np.isnan(e_roll) else e_roll)
                print(f"{name:<24s} {contact:<10s} {dt * 1e3:6.1f} {e_acc:10.2e} {e_ft:10.2e} {e_rms:10.2e} {e_roll:10.2e} "
                      f"{air:5.0f} / {air_ref:4.0f} {t_sim:8.2f} {t_ref:8.2f} {t_ref / t_sim:8.1f} {e_zoh:12.2e}")
    verdict = "meets" if worst_1ms <= 2e-3 else "MISSES"
    print(f"\nworst relative error at dt = 1 ms: {worst_1ms:.2e} ({verdict} the 0.2 % target)")


if __name__ == "__main__":
    main()
