"""The results panel and the comparison table as rows of text, in the units vehicle engineers read.

The numbers are those of :func:`suspension_env.analysis.panel.results_panel` and
:func:`suspension_env.evaluation.evaluate`; this module only formats them.
"""

from __future__ import annotations

import math
from typing import Any

#: (key of the cell id, label, formatter of the panel values)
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


def _fixed(x: float, digits: int) -> str:
    """``x`` with ``digits`` decimals, never "-0.000" for a value that rounds to zero."""
    text = f"{x:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text


def _corners(values: list[float], fmt: str, scale: float = 1.0) -> str:
    if len(values) == 1:
        return fmt.format(values[0] * scale)
    return " / ".join(fmt.format(v * scale) for v in values) + " (front / rear)"


def panel_rows(values: dict[str, Any]) -> list[tuple[str, str, str]]:
    """``(key, label, text)`` for every row of the results panel."""
    v = values
    half = len(v["modes"]) > 2
    text = {
        "body_frequency_hz": f"{v['body_frequency_hz']:.3f} Hz",
        "wheel_hop_frequency_hz": f"{v['wheel_hop_frequency_hz']:.3f} Hz" + (" (the lower hop mode)" if half else ""),
        "damping_ratio": _fixed(v["damping_ratio"], 3),
        "response_type": str(v["response_type"]),
        "overshoot_pct": f"{v['overshoot_pct']:.1f} %",
        "settling_time_s": (f"{v['settling_time_s']:.2f} s" if math.isfinite(v["settling_time_s"])
                            else "never (within the step response's run)"),
        "weighted_rms_m_s2": f"{v['weighted_rms_m_s2']:.3f} m/s² ({v['weighting']})",
        "comfort": ", ".join(v["comfort"]),
        "peak_body_acceleration_m_s2": f"{v['peak_body_acceleration_m_s2']:.2f} m/s²",
        "max_stroke_mm": f"{v['max_stroke_mm']:.1f} mm",
        "min_tire_force_kN": _corners(v["min_tire_force_kN"], "{:.3f} kN"),
        "time_airborne_s": _corners(v["time_airborne_s"], "{:.0f} ms", 1e3),
    }
    return [(key, label, text[key]) for key, label in PANEL_ROWS]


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
