"""The results panel and the comparison table as rows of text, in the units vehicle engineers read.

The numbers are those of :func:`suspension_env.analysis.panel.results_panel` and
:func:`suspension_env.evaluation.evaluate`; this module only formats them. Which rows a vehicle gets
is read from its description (:func:`panel_row_specs`): one per rotational body dof (pitch, roll) and
per-corner rows when it has several corners.
"""

from __future__ import annotations

import math
from typing import Any

from ..models import Vehicle

#: (key of the cell id, label) of the rows every vehicle has, in page order
PANEL_ROWS: tuple[tuple[str, str], ...] = (
    ("body_frequency_hz", "Body (bounce) natural frequency"),
    ("wheel_hop_frequency_hz", "Wheel-hop natural frequency"),
    ("damping_ratio", "Damping ratio ζ (body mode)"),
    ("response_type", "Response type"),
    ("overshoot_pct", "Overshoot (road step)"),
    ("settling_time_s", "Settling time (2 %)"),
    ("weighted_rms_m_s2", "Weighted acceleration a_w"),
    ("comfort", "ISO 2631-1 Annex C"),
    ("peak_body_acceleration_m_s2", "Peak body acceleration"),
    ("max_stroke_mm", "Max suspension stroke"),
    ("min_tire_force_kN", "Min tire contact force"),
    ("time_airborne_s", "Time airborne"),
)
#: rows of a vehicle with several corners, after "max_stroke_mm"
CORNER_ROWS: tuple[tuple[str, str], ...] = (
    ("max_stroke_per_corner_mm", "Max stroke per corner"),
    ("peak_dynamic_tire_force_kN", "Peak dynamic tire force per corner"),
)


def panel_row_specs(vehicle: Vehicle) -> tuple[tuple[str, str], ...]:
    """``(key, label)`` of every row of the vehicle's results panel, in page order."""
    rows: list[tuple[str, str]] = []
    for key, label in PANEL_ROWS:
        rows.append((key, label))
        if key == "peak_body_acceleration_m_s2":
            rows += [(f"max_{d}", f"Peak {d} angle and rate") for d in vehicle.rotational_dofs]
        if key == "max_stroke_mm" and vehicle.n_corners > 1:
            rows += list(CORNER_ROWS)
    return tuple(rows)


def _fixed(x: float, digits: int) -> str:
    """``x`` with ``digits`` decimals, never "-0.000" for a value that rounds to zero."""
    text = f"{x:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text


def corner_label(name: str) -> str:
    """A corner's name as the page writes it ("front_left" -> "front left")."""
    return name.replace("_", " ")


def _corners(values: list[float], names: list[str], fmt: str, unit: str, scale: float = 1.0) -> str:
    """One value with its unit, or every corner's value, the unit, then the corner names."""
    text = " / ".join(fmt.format(v * scale) for v in values) + f" {unit}"
    return text if len(values) == 1 else text + f" ({' / '.join(map(corner_label, names))})"


def panel_rows(values: dict[str, Any], vehicle: Vehicle) -> list[tuple[str, str, str]]:
    """``(key, label, text)`` for every row of the vehicle's results panel."""
    v = values
    names = list(vehicle.corner_names)
    several_hops = sum(m["name"].endswith("hop") for m in v["modes"]) > 1
    text = {
        "body_frequency_hz": f"{v['body_frequency_hz']:.3f} Hz",
        "wheel_hop_frequency_hz": f"{v['wheel_hop_frequency_hz']:.3f} Hz"
                                  + (" (the lowest hop mode)" if several_hops else ""),
        "damping_ratio": _fixed(v["damping_ratio"], 3),
        "response_type": str(v["response_type"]),
        "overshoot_pct": f"{v['overshoot_pct']:.1f} %",
        "settling_time_s": (f"{v['settling_time_s']:.2f} s" if math.isfinite(v["settling_time_s"])
                            else "never (within the step response's run)"),
        "weighted_rms_m_s2": f"{v['weighted_rms_m_s2']:.3f} m/s² ({v['weighting']})",
        "comfort": ", ".join(v["comfort"]),
        "peak_body_acceleration_m_s2": f"{v['peak_body_acceleration_m_s2']:.2f} m/s²",
        "max_stroke_mm": f"{v['max_stroke_mm']:.1f} mm",
        "min_tire_force_kN": _corners(v["min_tire_force_kN"], names, "{:.3f}", "kN"),
        "time_airborne_s": _corners(v["time_airborne_s"], names, "{:.0f}", "ms", 1e3),
    }
    for d in vehicle.rotational_dofs:
        text[f"max_{d}"] = (f"{_fixed(v[f'max_{d}_deg'], 3)} deg, rate {_fixed(v[f'max_{d}_rate_deg_s'], 2)} deg/s, "
                            f"acceleration {_fixed(v[f'peak_{d}_acceleration_rad_s2'], 2)} rad/s²")
    if vehicle.n_corners > 1:
        text["max_stroke_per_corner_mm"] = _corners(v["max_stroke_per_corner_mm"], names, "{:.1f}", "mm")
        text["peak_dynamic_tire_force_kN"] = _corners(v["peak_dynamic_tire_force_kN"], names, "{:.3f}", "kN")
    return [(key, label, text[key]) for key, label in panel_row_specs(vehicle)]


def mode_rows(values: dict[str, Any]) -> list[tuple[str, str, str, str]]:
    """``(mode, fn, fd, zeta)`` texts of every vibration mode."""
    return [(m["name"], f"{m['natural_frequency_hz']:.3f} Hz", f"{m['damped_frequency_hz']:.3f} Hz",
             _fixed(m["damping_ratio"], 3)) for m in values["modes"]]


COMPARISON_COLUMNS: tuple[tuple[str, str, str, float, str], ...] = (
    # (metric key, header, unit, scale to the unit, format)
    ("weighted_rms", "a_w RMS", "m/s²", 1.0, "{:.3f}"),
    ("vdv", "VDV", "m/s^1.75", 1.0, "{:.3f}"),
    ("tire_load", "RMS tire load / static", "", 1.0, "{:.3f}"),
    ("max_travel", "max travel", "mm", 1e3, "{:.1f}"),
    ("airborne", "airborne (% of time)", "", 1.0, "{:.1f}"),
    ("return", "env return (sum of rewards)", "", 1.0, "{:.1f}"),
)


def comparison_rows(rows: list[dict[str, Any]]) -> list[list[str]]:
    """One row of texts per policy: name, then each column's value with its change against passive."""
    out = []
    for r in rows:
        cells = [str(r["policy"])]
        for key, _, _, scale, fmt in COMPARISON_COLUMNS:
            mean = r.get(f"{key}_mean")
            cell = "n/a" if mean is None else fmt.format(mean * scale)
            change = r.get(f"{key}_change_pct")
            if r["policy"] != "passive" and change is not None and key != "airborne":
                cell += f" ({change:+.1f} %)"
            cells.append(cell)
        out.append(cells)
    return out
