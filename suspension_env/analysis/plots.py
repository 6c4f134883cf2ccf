"""Figures of an analysis (matplotlib is imported only when a figure is drawn)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import iso2631
from .frequency_response import frequency_response
from .panel import Panel

_CORNER_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:olive", "tab:cyan")


def _color(i: int) -> str:
    """Colour of corner ``i`` (never the body's red)."""
    return _CORNER_COLORS[i % len(_CORNER_COLORS)]


def plot_analysis(panel: Panel, path: str | Path) -> Path:
    """Bump response (displacements, body acceleration, tire force) and transmissibility, one PNG.

    Everything is drawn from the run's vehicle description: one curve per corner, and for a vehicle
    with rotational body dofs a third row with the body angles over time and, for a two-track
    vehicle, the roll response to a road that is ``+Z`` on the left track and ``-Z`` on the right.
    """
    path = Path(path)
    if not path.parent.is_dir():  # a mistyped folder is an error, not a new folder
        raise ValueError(f"path {str(path)!r}: the folder {str(path.parent)!r} does not exist; create it first")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r = panel.result
    vehicle = r.vehicle
    names = vehicle.corner_names
    single = vehicle.n_corners == 1
    rotational = vehicle.rotational_dofs
    two_track = all(t in ("left", "right") for t in vehicle.tracks)
    rows = 3 if rotational else 2
    fig, ax = plt.subplots(rows, 2, figsize=(12, 4 * rows), constrained_layout=True)
    t = r.t
    p = r.point
    where = f" ({p.x:+.2f} m ahead" + (f", {p.y:+.2f} m left" if two_track else "") + " of the CG)"
    a = ax[0, 0]
    leading = [i for i, o in enumerate(vehicle.wheel_offsets) if o == vehicle.wheel_offsets.max()]
    for i in leading:
        a.plot(t, r.zr[:, i] * 1e3, ":", color="k" if i == leading[0] else "0.5",
               label="road" if single else f"road under the {names[i]} wheel")
    a.plot(t, r.body_displacement * 1e3, "r", label="body" + ("" if single else where))
    for i, n in enumerate(names):
        a.plot(t, r.wheel_displacement[:, i] * 1e3, color=_color(i), label="wheel" if single else f"{n} wheel")
    a.set(xlabel="time [s]", ylabel="displacement [mm]", title="Bump response")
    a.legend(fontsize=8)
    a = ax[0, 1]
    aw = iso2631.weight(r.body_acceleration, 1.0 / r.dt, "Wk")
    a.plot(t, r.body_acceleration, "r", lw=0.8, label="body acceleration")
    a.plot(t, aw, "b", lw=0.8, label=f"Wk-weighted (aw = {panel.values['weighted_rms_m_s2']:.3f} m/s²)")
    a.set(xlabel="time [s]", ylabel="acceleration [m/s²]", title="Body acceleration")
    a.legend(fontsize=8)
    a = ax[1, 0]
    for i, n in enumerate(names):
        a.plot(t, r.tire_force[:, i] / 1e3, color=_color(i), label="tire" if single else f"{n} tire")
        a.axhline(r.static_loads[i] / 1e3, ls="--", lw=0.6, color="gray")
    a.set(xlabel="time [s]", ylabel="total tire force [kN]", title="Tire contact force (dashed: static)")
    a.legend(fontsize=8)
    a = ax[1, 1]
    f = np.logspace(-1, np.log10(50), 600)
    point = (p.x, p.y)
    T = np.abs(frequency_response(r.params, f, "body_displacement", speed=r.speed, point=point))
    a.loglog(f, T, "r", label="|xs / xr|" + ("" if single else " (same road on every track)"))
    for m in panel.values["modes"]:
        a.axvline(m["natural_frequency_hz"], ls=":", color="gray")
        a.text(m["natural_frequency_hz"], T.max(), m["name"], rotation=90, fontsize=7, va="top")
    a.axhline(1.0, color="k", lw=0.5)
    a.set(xlabel="frequency [Hz]", ylabel="transmissibility [-]", title="Frequency response (transmissibility)")
    a.legend(fontsize=8)
    if rotational:
        a = ax[2, 0]
        for d in rotational:
            a.plot(t, np.degrees(r.dof(d)), label=d)
        a.set(xlabel="time [s]", ylabel="angle [deg]", title="Body angles (pitch nose-down, roll right side down)")
        a.legend(fontsize=8)
        a = ax[2, 1]
        if two_track and "roll" in rotational:
            half_track = 0.5 * (max(c.y for c in vehicle.corners) - min(c.y for c in vehicle.corners))
            R = np.abs(frequency_response(r.params, f, "roll", speed=r.speed, road_input="roll")) * half_track
            a.loglog(f, R, "m", label="|phi| * t/2 / Z (left +Z, right -Z)")
            a.axhline(1.0, color="k", lw=0.5)
            a.set(xlabel="frequency [Hz]", ylabel="roll transmissibility [-]", title="Roll response to a twisting road")
        else:
            P = np.abs(frequency_response(r.params, f, "pitch", speed=r.speed))
            a.loglog(f, P, "m", label="|theta / Z|")
            a.set(xlabel="frequency [Hz]", ylabel="pitch [rad/m]", title="Pitch response")
        a.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
