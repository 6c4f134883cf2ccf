"""The quarter-car page's "results panel", computed exactly, for any vehicle and road.

Shared by the CLI (``suspension-env analyze``), the reproduction reports and the app, so that every
place shows the same numbers. What the panel shows beyond the quarter car's entries is read from the
vehicle's description: every mode (:func:`~suspension_env.analysis.modes.modes`), the body point's
position along each axis the wheels span, the peaks of each rotational body dof (pitch, roll), and a
row per corner when there are several.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import iso2631
from ..models import ContactMode, VehicleParams
from ..roads import Road, RoadPair
from ._common import positive
from .modes import approximate_frequencies, bounce_mode, mode_names, modes
from .simulate import SimulationResult, simulate
from .step_response import step_response


@dataclass(frozen=True)
class Panel:
    """Results of one analysis: vehicle properties plus the metrics of one run."""

    values: dict[str, Any]
    result: SimulationResult

    def lines(self) -> list[str]:
        """Human-readable panel (engineering units: Hz, %, s, m/s^2, mm, kN)."""
        v = self.values
        out = []
        for m in v["modes"]:
            out.append(
                f"{m['name']:<22s} fn = {m['natural_frequency_hz']:7.3f} Hz   "
                f"fd = {m['damped_frequency_hz']:7.3f} Hz   zeta = {m['damping_ratio']:.3f}"
            )
        out += [
            f"{'Body frequency':<22s} {v['body_frequency_hz']:.3f} Hz",
            f"{'Wheel-hop frequency':<22s} {v['wheel_hop_frequency_hz']:.3f} Hz",
            f"{'Damping ratio':<22s} {v['damping_ratio']:.3f} (body mode)",
            f"{'Response type':<22s} {v['response_type']}",
            f"{'Overshoot':<22s} {v['overshoot_pct']:.1f} % (road step)",
            f"{'Settling time (2 %)':<22s} {v['settling_time_s']:.2f} s",
            f"{'Weighted accel. aw':<22s} {v['weighted_rms_m_s2']:.3f} m/s^2 ({v['weighting']}; "
            f"ISO 2631-1 Annex C: {', '.join(v['comfort'])})",
            f"{'Peak body accel.':<22s} {v['peak_body_acceleration_m_s2']:.3f} m/s^2",
            f"{'Max stroke':<22s} {v['max_stroke_mm']:.1f} mm "
            f"(compression {max(v['max_compression_mm']):.1f}, extension {max(v['max_extension_mm']):.1f})",
            f"{'Min contact force':<22s} {min(v['min_tire_force_kN']):.3f} kN",
            f"{'Time airborne':<22s} {max(v['time_airborne_s']) * 1e3:.1f} ms",
        ]
        for d in self.result.vehicle.rotational_dofs:
            out.append(f"{'Peak ' + d + ' angle':<22s} {v[f'max_{d}_deg']:.3f} deg   rate {v[f'max_{d}_rate_deg_s']:.2f} "
                       f"deg/s   acceleration {v[f'peak_{d}_acceleration_rad_s2']:.3f} rad/s^2")
        if "corners" in v:
            out.append(f"{'Per corner':<22s} {'stroke':>8s} {'compr.':>8s} {'ext.':>8s} {'min Ft':>9s} "
                       f"{'max Ft':>9s} {'airborne':>9s}")
            for i, name in enumerate(v["corners"]):
                out.append(
                    f"  {name:<20s} {v['max_stroke_per_corner_mm'][i]:5.1f} mm {v['max_compression_mm'][i]:5.1f} mm "
                    f"{v['max_extension_mm'][i]:5.1f} mm {v['min_tire_force_kN'][i]:6.3f} kN "
                    f"{v['max_tire_force_kN'][i]:6.3f} kN {v['time_airborne_s'][i] * 1e3:6.1f} ms"
                )
        out.append("Approximations (one-line formulas, for comparison):")
        for k, val in v["approximations"].items():
            unit = "" if "damping_ratio" in k else " %" if "pct" in k else " s" if "_s_" in k else " Hz"
            out.append(f"  {k:<36s} {val:.3f}{unit}")
        return out


def _approximations(params: VehicleParams) -> dict[str, float]:
    """One-line formulas, plus the 1-DOF step-response formulas for the quarter car."""
    out = approximate_frequencies(params)
    if "damping_ratio_1dof" in out:
        zeta = out["damping_ratio_1dof"]
        wn = 2 * math.pi * out["body_sqrt_ks_over_ms"]
        if zeta < 1:
            out["overshoot_pct_1dof_mass_spring"] = 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
        if zeta > 0:
            out["settling_time_s_4_over_zeta_wn"] = 4 / (zeta * wn)
    return out


def check_metrics_dt(dt: Any, weighting: str = "Wk", name: str = "dt", unit: str = "s") -> float:
    """``dt`` (in ``unit``, ``"s"`` or ``"ms"``) if the metrics' ISO 2631-1 ``weighting`` filter can run at
    ``1 / dt``: ``ValueError`` naming ``name`` and the largest step otherwise."""
    scale = 1e-3 if unit == "ms" else 1.0
    value = positive(name, dt, unit)
    fs_min = iso2631.MIN_FS[iso2631.canonical_name(weighting)] if isinstance(weighting, str) else None
    if fs_min is not None and value * scale > (1 + 1e-12) / fs_min:
        raise ValueError(f"{name} must be > 0 and <= 1/{fs_min:g} s = {1 / fs_min / scale:.4g} {unit}: the metrics' "
                         f"ISO 2631-1 {weighting} filter needs a sampling rate >= {fs_min:g} Hz, got {dt!r}")
    return value


def results_panel(
    params: VehicleParams,
    road: Road | RoadPair,
    speed: float,
    duration: float,
    dt: float = 1e-3,
    contact: ContactMode = "one_sided",
    x_start: float = 0.0,
    point: float | tuple[float, float] = 0.0,
    weighting: str = "Wk",
    settle: float = 0.0,
) -> Panel:
    """Modes, step-response figures and the run metrics of ``params`` over ``road`` at ``speed`` (m/s).

    The run starts at rest with the leading wheel at ``x_start`` (m); its metrics are measured from
    ``settle`` (s) on (a warm-up that lets the car and the weighting filter reach steady state).
    ``road`` and ``point`` are as for :func:`~suspension_env.analysis.simulate`. Values are in the
    units their keys name; per-corner lists are in corner order (``values["corners"]`` names them
    for a vehicle with several corners).
    """
    check_metrics_dt(dt, weighting)
    result = simulate(params, road, speed, duration, dt=dt, contact=contact, x_start=x_start, point=point)
    m = result.metrics(weighting=weighting, settle=settle)
    vehicle = result.vehicle
    ms = modes(params)
    body = bounce_mode(params)
    wheel_modes = {n for n in mode_names(params)[len(vehicle.dofs) :] if n.endswith("hop")}
    hops = [x for x in ms if x.name in wheel_modes]
    step = step_response(params)
    values: dict[str, Any] = {
        "vehicle": type(params).__name__,
        "speed_m_s": speed,
        "settle_s": settle,
        "modes": [
            {
                "name": x.name,
                "natural_frequency_hz": x.natural_frequency,
                "damped_frequency_hz": x.damped_frequency,
                "damping_ratio": x.damping_ratio,
            }
            for x in ms
        ],
        "body_frequency_hz": body.natural_frequency,
        "wheel_hop_frequency_hz": min(h.natural_frequency for h in hops),
        "damping_ratio": body.damping_ratio,
        "response_type": step.response_type,
        "overshoot_pct": step.overshoot,
        "settling_time_s": step.settling_time,
        "weighted_rms_m_s2": m["weighted_rms"],
        "weighting": weighting,
        "comfort": m["comfort"],
        "mtvv_m_s2": m["mtvv"],
        "vdv_m_s175": m["vdv"],
        "peak_body_acceleration_m_s2": m["peak_body_acceleration"],
        "max_stroke_mm": m["max_stroke"] * 1e3,
        "max_compression_mm": [c * 1e3 for c in m["max_compression"]],
        "max_extension_mm": [c * 1e3 for c in m["max_extension"]],
        "min_tire_force_kN": [f / 1e3 for f in m["min_tire_force"]],
        "max_tire_force_kN": [f / 1e3 for f in m["max_tire_force"]],
        "time_airborne_s": m["time_airborne"],
        "approximations": _approximations(params),
    }
    xs = [c.x for c in vehicle.corners]
    ys = [c.y for c in vehicle.corners]
    if max(xs) > min(xs):
        values["body_point_m_ahead_of_cg"] = vehicle.seat.x
    if max(ys) > min(ys):
        values["body_point_m_left_of_cg"] = vehicle.seat.y
    for d in vehicle.rotational_dofs:
        values[f"peak_{d}_acceleration_rad_s2"] = m[f"peak_{d}_acceleration"]
        values[f"max_{d}_deg"] = math.degrees(m[f"max_{d}"])
        values[f"max_{d}_rate_deg_s"] = math.degrees(m[f"max_{d}_rate"])
    if vehicle.n_corners > 1:
        values["corners"] = list(vehicle.corner_names)
        travel = result.travel[result.t >= settle]
        values["max_stroke_per_corner_mm"] = (np.abs(travel).max(axis=0) * 1e3).tolist()
        values["peak_dynamic_tire_force_kN"] = [f / 1e3 for f in m["peak_dynamic_tire_force"]]
    return Panel(values=values, result=result)
