"""Numbers of the quarter-car page reproduction (``shared/seeds/000_*``): every claim against the package.

The page's worked example (ms 350 kg, mu 50 kg, ks 20 N/mm, kt 180 N/mm, damping ratio 0.35, the
``sedan_quarter`` preset) quotes results for a "road bump 50 mm at 2 Hz" without saying what that
input is. Four readings are computed:

* ``A``: a sine road of 50 mm amplitude at 2 Hz (steady state);
* ``B``: a sine road of 50 mm peak-to-peak (25 mm amplitude) at 2 Hz (steady state);
* ``C``: one half-sine bump 50 mm high lasting half a 2 Hz period (0.25 s);
* ``D``: one one-minus-cosine bump 50 mm high lasting one 2 Hz period (0.5 s).

A quarter car's response depends on the input in time only, so the speed of the bump readings does
not matter; :data:`SPEED` (36 km/h) sets the bump lengths (2.5 m and 5 m). :func:`compute` returns
every number of the report as plain JSON data; ``quarter_car_page_md`` renders it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from .. import iso2631
from ..analysis import SimulationResult, approximate_frequencies, frequency_response, modes, simulate, step_response
from ..analysis.panel import results_panel
from ..models import G, QuarterCarParams, load_vehicle
from ..roads import CosineBump, HalfSineBump, Pothole, Road, Sine, Step
from .report import numeric_claim, qualitative_claim
from .spectral import random_road_values

DOCUMENT = "quarter-car-page"
SOURCE = "shared/seeds/000_4b2c32df39a9b536.txt"
PRESET = "sedan_quarter"
SPEED = 10.0  # m/s (36 km/h) for the bump readings; the quarter-car response depends on time only
EVENT_START_TIME = 0.25  # s, the wheel reaches a bump reading's leading edge
BUMP_DURATION = 5.0  # s, simulated time of a bump reading (aw is averaged over the whole run)
SINE_DURATION = 8.0  # s
SINE_SETTLE = 4.0  # s discarded before the steady-state metrics of a sine reading (the transient decays as
# exp(-zeta wn t), below 2e-4 by then)
ROAD_FREQUENCY = 2.0  # Hz, the page's "at 2 Hz"
HEIGHT = 0.05  # m, the page's "50 mm"
RANDOM_ROAD = ("C", 20.0)  # ISO 8608 class and speed (m/s, 72 km/h) of the comfort comparisons
DT = 1e-3  # s

# What the page says (typed in from the document)
QUOTED = {
    "body_frequency_hz": 2.1, "wheel_hop_frequency_hz": 9.8, "damping_ratio": 0.35, "input_acceleration_g": 0.3,
    "weighted_rms_m_s2": 0.68, "max_stroke_mm": 42.0, "min_contact_force_kN": 2.8, "lockup_threshold_kN": 1.5,
    "soft_tire_kt": 120e3, "soft_tire_hop_hz": 8.0,
}


@dataclass(frozen=True)
class Reading:
    """One interpretation of the page's "road bump 50 mm at 2 Hz"."""

    key: str
    label: str
    kind: str  # "sine", "half-sine bump" or "cosine bump"
    amplitude: float  # m: sine amplitude or bump height
    event_time: float  # s: sine period or bump duration

    def road(self) -> Road:
        """The road profile of this reading (bumps reached at :data:`EVENT_START_TIME`)."""
        if self.kind == "sine":
            return Sine(amplitude=self.amplitude, frequency=1.0 / self.event_time, speed=SPEED)
        bump = HalfSineBump if self.kind == "half-sine bump" else CosineBump
        return bump(height=self.amplitude, length=SPEED * self.event_time, start=SPEED * EVENT_START_TIME)

    @property
    def duration(self) -> float:
        """Simulated time, s."""
        return SINE_DURATION if self.kind == "sine" else BUMP_DURATION

    @property
    def settle(self) -> float:
        """Start of the evaluation window, s (steady state for a sine, the whole run for a bump)."""
        return SINE_SETTLE if self.kind == "sine" else 0.0


READINGS: tuple[Reading, ...] = (
    Reading("A", "sine, 50 mm amplitude, 2 Hz", "sine", HEIGHT, 1.0 / ROAD_FREQUENCY),
    Reading("B", "sine, 50 mm peak-to-peak (25 mm amplitude), 2 Hz", "sine", HEIGHT / 2, 1.0 / ROAD_FREQUENCY),
    Reading("C", "half-sine bump 50 mm, 0.25 s (half a 2 Hz period)", "half-sine bump", HEIGHT, 0.5 / ROAD_FREQUENCY),
    Reading("D", "one-minus-cosine bump 50 mm, 0.5 s (one 2 Hz period)", "cosine bump", HEIGHT, 1.0 / ROAD_FREQUENCY),
)
READING = {r.key: r for r in READINGS}
_KEYS = tuple(READING)  # the readings' keys, in their order


def vehicle() -> QuarterCarParams:
    """The worked example (the ``sedan_quarter`` preset)."""
    params = load_vehicle(PRESET)
    assert isinstance(params, QuarterCarParams)
    return params


@lru_cache(maxsize=64)
def run(params: QuarterCarParams, key: str, contact: str = "one_sided") -> SimulationResult:
    """Simulate reading ``key`` (cached: the report and its figures share the runs)."""
    r = READING[key]
    return simulate(params, r.road(), SPEED, r.duration, dt=DT, contact=contact)  # type: ignore[arg-type]


def page_comfort_label(aw: float) -> str:
    """The page's own scale: < 0.315 comfortable, < 0.63 moderate, >= 0.63 uncomfortable."""
    return "comfortable" if aw < 0.315 else "moderate" if aw < 0.63 else "uncomfortable"


def road_acceleration(reading: Reading) -> dict[str, float]:
    """Peak and RMS vertical road acceleration (m/s^2) felt by the wheel during one event (one sine
    period, or the bump), from the road's slope: ``zr'' = v^2 dh'/dx``. The slope jumps at a half-sine
    bump's edges (velocity steps of ``h pi / T``) are impulses and are left out."""
    road = reading.road()
    x0 = 0.0 if reading.kind == "sine" else SPEED * EVENT_START_TIME
    x = np.linspace(x0, x0 + SPEED * reading.event_time, 20001)[1:-1]
    acc = SPEED**2 * np.gradient(road.slope(x), x)
    return {"peak": float(np.max(np.abs(acc))), "rms": float(np.sqrt(np.mean(acc**2)))}


def reading_metrics(params: QuarterCarParams, key: str, contact: str) -> dict[str, Any]:
    """Run metrics of one reading: steady state (after :data:`SINE_SETTLE`) for a sine, the whole run
    for a bump."""
    reading = READING[key]
    r = run(params, key, contact)
    m = r.metrics(settle=reading.settle)
    keep = r.t >= reading.settle
    aw = m["weighted_rms"]
    out: dict[str, Any] = {
        "peak_body_acceleration": float(np.max(np.abs(r.body_acceleration[keep]))),
        "weighted_rms": aw,
        "comfort": m["comfort"],
        "page_label": page_comfort_label(aw),
        "mtvv": m["mtvv"],
        "vdv": m["vdv"],
        "max_stroke_mm": float(np.max(np.abs(r.travel[keep]))) * 1e3,
        "max_compression_mm": float(-np.min(r.travel[keep])) * 1e3,
        "min_contact_force_kN": float(np.min(r.tire_force[keep])) / 1e3,
        "airborne_ms": float(m["time_airborne"][0]) * 1e3,
    }
    if reading.kind != "sine":
        # averaging time (from t = 0) that would give the page's aw
        w = iso2631.weight(r.body_acceleration, 1.0 / r.dt, "Wk")
        cumulative = np.sqrt(np.cumsum(w**2) / np.arange(1, w.size + 1))
        above = np.flatnonzero(cumulative >= QUOTED["weighted_rms_m_s2"])
        out["averaging_time_for_quoted_aw_s"] = float(r.t[above[-1]]) if above.size else None
    return out


def steady_state(params: QuarterCarParams, reading: Reading) -> dict[str, float]:
    """Steady-state amplitudes of a sine reading from the frequency response (all linear)."""
    f = np.array([1.0 / reading.event_time])
    a = reading.amplitude
    acc = float(np.abs(frequency_response(params, f, "body_acceleration"))[0])
    wk = float(np.abs(iso2631.weighting_response("Wk", f))[0])
    travel = float(np.abs(frequency_response(params, f, "suspension_travel"))[0, 0])
    tire = float(np.abs(frequency_response(params, f, "tire_force"))[0, 0])
    return {
        "peak_body_acceleration": a * acc,
        "weighted_rms": a * acc * wk / math.sqrt(2.0),
        "max_stroke_mm": a * travel * 1e3,
        "min_contact_force_kN": (params.static_tire_load - a * tire) / 1e3,
        "wk_at_road_frequency": wk,
    }


def _airborne_ms(r: SimulationResult) -> float:
    """Time off the road (ms), without the step response that ``metrics()`` adds."""
    return float((~r.contact_flags[:, 0]).sum() * r.dt * 1e3)


def _modes(params: QuarterCarParams) -> list[dict[str, Any]]:
    return [
        {"name": m.name, "natural_frequency_hz": float(m.natural_frequency),
         "damped_frequency_hz": float(m.damped_frequency), "damping_ratio": float(m.damping_ratio)}
        for m in modes(params)
    ]


def _with_zeta(params: QuarterCarParams, zeta: float) -> QuarterCarParams:
    return dataclasses.replace(params, cs=2.0 * zeta * math.sqrt(params.ks * params.ms))


def zeta_sweep(params: QuarterCarParams) -> list[dict[str, Any]]:
    """Road-step response against the page's damping ratio (cs = 2 zeta sqrt(ks ms))."""
    out = []
    for zeta in [0.1, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.5, 2.0]:
        p = _with_zeta(params, zeta)
        s = step_response(p)
        body = next(m for m in modes(p) if m.name == "body bounce")
        out.append({"zeta_page": zeta, "cs": p.cs, "overshoot_pct": s.overshoot, "settling_time_s": s.settling_time,
                    "body_mode_damping_ratio": body.damping_ratio, "response_type": s.response_type,
                    "overshoot_pct_1dof_formula": 100 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
                    if zeta < 1 else 0.0})
    return out


def _hop(params: QuarterCarParams) -> float:
    return next(float(m.natural_frequency) for m in modes(params) if m.name == "wheel hop")


def _body(params: QuarterCarParams) -> float:
    return next(float(m.natural_frequency) for m in modes(params) if m.name == "body bounce")


def _elasticity(params: QuarterCarParams, field: str, fn: Any, h: float = 0.05) -> float:
    """d ln fn / d ln field by central differences."""
    v = getattr(params, field)
    up, down = dataclasses.replace(params, **{field: v * (1 + h)}), dataclasses.replace(params, **{field: v * (1 - h)})
    return float((math.log(fn(up)) - math.log(fn(down))) / (math.log(1 + h) - math.log(1 - h)))


def ranges(params: QuarterCarParams) -> dict[str, Any]:
    """What the page's "How to Use" ranges imply for the example (corners of the ranges)."""
    body, hop, zeta = [], [], []
    for ms in (300.0, 400.0):
        for ks in (15e3, 25e3):
            body.append(_body(dataclasses.replace(params, ms=ms, ks=ks)))
            for c in (1500.0, 3000.0):
                zeta.append(c / (2 * math.sqrt(ks * ms)))
    for mu in (40.0, 60.0):
        for kt in (150e3, 200e3):
            for ks in (15e3, 25e3):
                hop.append(_hop(dataclasses.replace(params, mu=mu, kt=kt, ks=ks)))
    f = np.linspace(4.0, 8.0, 401)
    wk = np.abs(iso2631.weighting_response("Wk", f))
    c_grid = [250.0, 500.0, 750.0, 1000.0, 1500.0, 1852.0, 2000.0, 3000.0, 4000.0, 5000.0]
    cls, v = RANDOM_ROAD
    aw_c = [random_road_values(dataclasses.replace(params, cs=c), cls, v)["weighted_rms"] for c in c_grid]
    inside = (300 <= params.ms <= 400 and 40 <= params.mu <= 60 and 15e3 <= params.ks <= 25e3
              and 150e3 <= params.kt <= 200e3 and 1500 <= params.cs <= 3000)
    return {
        "body_frequency_hz": [min(body), max(body)], "wheel_hop_frequency_hz": [min(hop), max(hop)],
        "damping_ratio_1dof": [min(zeta), max(zeta)], "wk_4_8_hz": [float(wk.min()), float(wk.max())],
        "example_inside": inside, "c_grid": c_grid, "random_road_aw_vs_c": aw_c,
    }


def practical_notes(params: QuarterCarParams) -> dict[str, Any]:
    """The computations behind the "Practical Notes" and the dialogue's checkable statements."""
    cls, v = RANDOM_ROAD
    out: dict[str, Any] = {}
    # 1. zeta 0.25 -> 0.40: overshoot (road step, pothole) and the ride above 5 Hz
    pothole = Pothole(depth=HEIGHT, length=1.0, start=SPEED * EVENT_START_TIME)
    f = np.array([5.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0, 30.0])
    fine = np.linspace(5.0, 30.0, 2501)
    note1 = {}
    for zeta in (0.25, 0.40):
        p = _with_zeta(params, zeta)
        r = simulate(p, pothole, SPEED, 3.0, dt=DT)
        dip = float(-r.body_displacement.min())
        note1[f"{zeta:.2f}"] = {
            "cs": p.cs, "step_overshoot_pct": step_response(p).overshoot,
            "pothole_dip_mm": dip * 1e3, "pothole_rebound_mm": float(r.body_displacement.max()) * 1e3,
            "pothole_rebound_ratio": float(r.body_displacement.max()) / dip,
            "body_acc_gain": np.abs(frequency_response(p, f, "body_acceleration")).tolist(),
            "random_road_aw": random_road_values(p, cls, v)["weighted_rms"],
        }
    lo, hi = _with_zeta(params, 0.25), _with_zeta(params, 0.40)
    ratio = np.abs(frequency_response(hi, fine, "body_acceleration")) / np.abs(
        frequency_response(lo, fine, "body_acceleration"))
    below = fine[ratio < 1.0]
    out["damping_0p25_to_0p40"] = {
        "cases": note1, "f_hz": f.tolist(),
        "gain_ratio": (np.array(note1["0.40"]["body_acc_gain"]) / np.array(note1["0.25"]["body_acc_gain"])).tolist(),
        "fraction_5_30_hz_above_1": float(np.mean(ratio > 1.0)),
        "band_ratio_below_1_hz": [float(below.min()), float(below.max())] if below.size else None,
    }
    # 2. ks sweep with the page's c fixed: comfort and stroke
    ks_grid = [12e3, 14e3, 16e3, 18e3, 20e3, 22e3, 25e3]
    rows = []
    for ks in ks_grid:
        p = dataclasses.replace(params, ks=ks)
        rr = random_road_values(p, cls, v)
        row = {"ks": ks, "random_road_aw": rr["weighted_rms"], "random_road_3sigma_stroke_mm": 3e3 * rr["rms_stroke"],
               "stroke_A_mm": steady_state(p, READING["A"])["max_stroke_mm"]}
        rd = simulate(p, READING["D"].road(), SPEED, BUMP_DURATION, dt=DT)
        row["stroke_D_mm"] = float(np.max(np.abs(rd.travel))) * 1e3
        row["aw_D"] = float(iso2631.weighted_rms(rd.body_acceleration, 1.0 / DT, "Wk"))
        rs = simulate(p, Step(height=HEIGHT, start=SPEED * EVENT_START_TIME), SPEED, BUMP_DURATION, dt=DT)
        row["stroke_step_mm"] = float(np.max(np.abs(rs.travel))) * 1e3
        rows.append(row)
    out["ks_sweep"] = rows
    # 3. tire stiffness and the wheel-hop frequency
    soft = dataclasses.replace(params, kt=QUOTED["soft_tire_kt"])
    out["soft_tire"] = {
        "hop_eigen_hz": _hop(soft), "hop_formula_hz": approximate_frequencies(soft)["wheel_hop_sqrt_ks_plus_kt_over_mu"],
        "elasticity_hop_kt": _elasticity(params, "kt", _hop), "elasticity_hop_ks": _elasticity(params, "ks", _hop),
        "elasticity_hop_mu": _elasticity(params, "mu", _hop),
    }
    # 4. the page's aw targets on the ISO 2631-1 Annex C scale
    out["aw_targets"] = {str(a): list(iso2631.comfort_reactions(a)) for a in (1.0, 1.5, 2.0, 2.5)}
    out["aw_targets_page_label"] = {str(a): page_comfort_label(a) for a in (1.0, 1.5, 2.0, 2.5)}
    # dialogue: heavy unsprung mass and the time off the road
    bump = HalfSineBump(height=HEIGHT, length=1.0, start=SPEED * EVENT_START_TIME)
    out["unsprung_mass"] = []
    for mu in (40.0, 50.0, 75.0, 100.0, 150.0):
        r = simulate(dataclasses.replace(params, mu=mu), bump, SPEED, 3.0, dt=DT)
        out["unsprung_mass"].append({"mu": mu, "airborne_ms": _airborne_ms(r),
                                     "hop_hz": _hop(dataclasses.replace(params, mu=mu))})
    # dialogue: too little / too much damping
    out["damping"] = []
    for c in (500.0, 1000.0, params.cs, 3000.0, 5000.0):
        p = dataclasses.replace(params, cs=c)
        s = step_response(p)
        out["damping"].append({"cs": c, "settling_time_s": s.settling_time, "overshoot_pct": s.overshoot,
                               "random_road_aw": random_road_values(p, cls, v)["weighted_rms"],
                               "body_acc_gain_15hz": float(np.abs(frequency_response(p, np.array([15.0]),
                                                                                      "body_acceleration"))[0])})
    # misconceptions: the tire as the first filter
    out["tire"] = []
    for kt in (150e3, 180e3, 200e3):
        p = dataclasses.replace(params, kt=kt)
        out["tire"].append({"kt": kt, "random_road_aw": random_road_values(p, cls, v)["weighted_rms"],
                            "body_acc_gain_20hz": float(np.abs(frequency_response(p, np.array([20.0]),
                                                                                   "body_acceleration"))[0]),
                            "hop_hz": _hop(p)})
    return out


def transmissibility_peaks(params: QuarterCarParams) -> dict[str, float]:
    """Resonance peaks: |xs/xr| (body) and |dynamic tire force / xr| (wheel hop)."""
    f = np.linspace(0.2, 30.0, 2981)
    t = np.abs(frequency_response(params, f, "body_displacement"))
    ft = np.abs(frequency_response(params, f, "tire_force"))[:, 0]
    hop_band = f > 3.0
    return {"body_peak_hz": float(f[np.argmax(t)]), "body_peak_value": float(t.max()),
            "hop_peak_hz": float(f[hop_band][np.argmax(ft[hop_band])]),
            "transmissibility_at_2hz": float(np.abs(frequency_response(params, np.array([2.0]), "body_displacement"))[0])}


# ---- claims ------------------------------------------------------------------------------------------
def _seconds(t: float | None) -> str:
    return "(never reached)" if t is None else f"{t:.2f} s"


def _labels(m: list[str]) -> str:
    return ", ".join(m) if m else "none"


def _mode(n: dict[str, Any], name: str) -> dict[str, Any]:
    return next(m for m in n["modes"] if m["name"] == name)


def _one_sided(n: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """Each reading's metrics with the one-sided tire contact."""
    return {k: n["readings"][k]["one_sided"] for k in _KEYS}


def _claims(n: dict[str, Any]) -> list[dict[str, Any]]:
    """Every claim of the page in its order: the worked example, the results panel and its formulas, "How to
    Use", the practical notes, the dialogue and the misconceptions."""
    groups = (_worked_example_claims, _panel_claims, _how_to_use_claims, _practical_note_claims, _dialogue_claims)
    return [claim for group in groups for claim in group(n)]


def _worked_example_claims(n: dict[str, Any]) -> list[dict[str, Any]]:
    """The worked example's numbers (WE1-WE9) against each reading of its road input."""
    v = n["vehicle"]
    rd = n["readings"]
    ap = n["approximations"]
    body = _mode(n, "body bounce")
    hop = _mode(n, "wheel hop")
    keys, one = _KEYS, _one_sided(n)
    claims = []
    w_needed = (2 * math.pi * QUOTED["body_frequency_hz"]) ** 2
    claims.append(numeric_claim(
        "WE1", "\"ωn1=2.1 Hz (hop frequency)\": the body frequency", QUOTED["body_frequency_hz"], "Hz",
        [("2-DOF eigenvalue, body mode", body["natural_frequency_hz"]),
         ("page formula sqrt(ks/ms)/2π", ap["body_sqrt_ks_over_ms"])],
        f"Both are about {ap['body_sqrt_ks_over_ms']:.2f} Hz. 2.1 Hz would need ks = {w_needed * v['ms'] / 1e3:.1f} N/mm "
        f"at 350 kg, or ms = {v['ks'] / w_needed:.0f} kg at 20 N/mm. The label is wrong too: \"hop\" is the wheel "
        "mode; ωn1 is the body mode. Frequencies are properties of the vehicle, not of the road input."))
    claims.append(numeric_claim(
        "WE2", "\"ωn2=9.8 Hz (wheel hop)\"", QUOTED["wheel_hop_frequency_hz"], "Hz",
        [("2-DOF eigenvalue, wheel-hop mode", hop["natural_frequency_hz"]),
         ("page formula sqrt((ks+kt)/mu)/2π", ap["wheel_hop_sqrt_ks_plus_kt_over_mu"])],
        "Consistent with the parameters; the eigenvalue is closer than the page's own formula."))
    claims.append(numeric_claim(
        "WE3", "\"damping ratio ζ=0.35\"", QUOTED["damping_ratio"], "",
        [("1-DOF definition c/(2 sqrt(ks ms))", ap["damping_ratio_1dof"]),
         ("2-DOF eigenvalue, body mode", body["damping_ratio"])],
        f"The preset sets c = 2ζ sqrt(ks ms) = {v['cs']:.0f} N·s/m. In the body mode the wheel moves with the body "
        f"(about ks/(ks+kt) = {v['ks'] / (v['ks'] + v['kt']):.2f} of it), so the damper sees less relative velocity "
        "and the mode's damping ratio is lower."))
    acc_readings = []
    for k in keys:
        g = rd[k]["road_acceleration_g"]
        acc_readings += [(f"{k} peak", g["peak"]), (f"{k} RMS", g["rms"])]
    c = numeric_claim("WE4", "\"With 0.3 g input acceleration\" (road acceleration under the wheel)",
                      QUOTED["input_acceleration_g"], "g", acc_readings, "")
    amp_03 = QUOTED["input_acceleration_g"] * G / (2 * math.pi * ROAD_FREQUENCY) ** 2
    c["reason"] = (f"Within 15 %: {_labels([r['reading'] for r in c['readings'] if r['match']])}. 50 mm amplitude at "
                   f"2 Hz is a {rd['A']['road_acceleration_g']['peak']:.2f} g input; 0.3 g at 2 Hz would be a "
                   f"{amp_03 * 1e3:.1f} mm amplitude. Only the RMS of a 50 mm peak-to-peak input (B, D) is near 0.3 g.")
    claims.append(c)
    c = numeric_claim("WE5", "\"weighted aw=0.68 m/s²\" (Wk, ISO 2631-1)", QUOTED["weighted_rms_m_s2"], "m/s²",
                      [(k, one[k]["weighted_rms"]) for k in keys], "")
    c["reason"] = (f"Within 15 %: {_labels([r['reading'] for r in c['readings'] if r['match']])}. Sines: steady state. "
                   f"Bumps: averaged over the {BUMP_DURATION:g} s run; a single bump's aw depends on the averaging time: "
                   f"0.68 m/s² is the average over the first {_seconds(one['C']['averaging_time_for_quoted_aw_s'])} "
                   f"(C) or {_seconds(one['D']['averaging_time_for_quoted_aw_s'])} (D). MTVV (1 s running RMS, the "
                   f"standard's measure for transients): C {one['C']['mtvv']:.2f}, D {one['D']['mtvv']:.2f} m/s².")
    claims.append(c)
    labels = "; ".join(f"{k} {one[k]['weighted_rms']:.2f} → {', '.join(one[k]['comfort'])}" for k in keys)
    claims.append(qualitative_claim(
        "WE6", "\"(comfortable per ISO 2631)\" for aw = 0.68 m/s²", False,
        f"0.68 on the page's own scale: {page_comfort_label(QUOTED['weighted_rms_m_s2'])}; ISO 2631-1 Annex C: "
        f"{', '.join(n['comfort_of_quoted_aw'])}. Computed: {labels}.",
        "The label contradicts the page's own thresholds (≥ 0.63 uncomfortable) and the standard, whatever the reading."))
    c = numeric_claim("WE7", "\"Max suspension stroke reaches 42 mm\"", QUOTED["max_stroke_mm"], "mm",
                      [(k, one[k]["max_stroke_mm"]) for k in keys], "")
    c["reason"] = (f"Within 15 %: {_labels([r['reading'] for r in c['readings'] if r['match']])}. The largest travel "
                   "either way; the largest compression is " + ", ".join(
                       f"{k} {one[k]['max_compression_mm']:.1f}" for k in keys) + " mm.")
    claims.append(c)
    c = numeric_claim("WE8", "\"tire contact force minimum 2.8 kN\"", QUOTED["min_contact_force_kN"], "kN",
                      [(k, one[k]["min_contact_force_kN"]) for k in keys], "")
    c["reason"] = (f"Within 15 %: {_labels([r['reading'] for r in c['readings'] if r['match']])}. Static load "
                   f"{v['static_tire_load'] / 1e3:.3f} kN (sprung plus unsprung weight).")
    claims.append(c)
    lowest = min(keys, key=lambda k: one[k]["min_contact_force_kN"])
    claims.append(qualitative_claim(
        "WE9", "\"(safe, above lockup threshold 1.5 kN)\"",
        all(one[k]["min_contact_force_kN"] > QUOTED["lockup_threshold_kN"] for k in keys),
        f"Lowest minimum: {one[lowest]['min_contact_force_kN']:.2f} kN (reading {lowest}); no reading lifts the wheel.",
        "The minimum stays above 1.5 kN under every reading; the 1.5 kN threshold itself is a rule of thumb the "
        "model cannot derive."))
    return claims


def _panel_claims(n: dict[str, Any]) -> list[dict[str, Any]]:
    """The results panel's text (RP1-RP5) and its formulas (F1-F3)."""
    ap = n["approximations"]
    body = _mode(n, "body bounce")
    hop = _mode(n, "wheel hop")
    claims = []
    zs = n["zeta_sweep"]
    under = [r for r in zs if r["zeta_page"] < 1]
    fastest = min(zs, key=lambda r: r["settling_time_s"])
    at1 = next(r for r in zs if r["zeta_page"] == 1.0)
    least = min(zs, key=lambda r: r["overshoot_pct"])
    claims.append(qualitative_claim(
        "RP1", "\"ζ<1 overshoots and bounces\"", all(r["overshoot_pct"] > 0 for r in under),
        f"Road-step overshoot {min(r['overshoot_pct'] for r in under):.1f}–{max(r['overshoot_pct'] for r in under):.1f} % "
        f"for ζ = {under[0]['zeta_page']:g}–{under[-1]['zeta_page']:g}.", "Holds (it also holds for ζ ≥ 1, see RP3)."))
    claims.append(numeric_claim(
        "RP2", "\"ζ=1 settles fastest\" (ζ of the shortest 2 % settling time)", 1.0, "",
        [("road-step response, ζ grid of the table", fastest["zeta_page"])],
        f"Fastest: {fastest['settling_time_s']:.3f} s at ζ = {fastest['zeta_page']:g}; ζ = 1 settles in "
        f"{at1['settling_time_s']:.3f} s. The 2-DOF body damping ratio at the page's ζ = 1 is "
        f"{at1['body_mode_damping_ratio']:.2f}."))
    claims.append(qualitative_claim(
        "RP3", "\"ζ=1 ... with no overshoot\"", at1["overshoot_pct"] < 0.5,
        f"Overshoot at ζ = 1: {at1['overshoot_pct']:.1f} %; smallest in the sweep {least['overshoot_pct']:.1f} % at "
        f"ζ = {least['zeta_page']:g}. The 1-DOF formula exp(-πζ/sqrt(1-ζ²)) gives 0 at ζ = 1.",
        "A road step drives the body through the damper too (c·żr), so a base-excited body overshoots at any ζ; the "
        "page's statement holds for a mass released from an offset, not for a bump."))
    high = [r for r in zs if r["zeta_page"] > 1]
    claims.append(qualitative_claim(
        "RP4", "\"ζ>1 returns sluggishly\"",
        all(r["overshoot_pct"] < 0.5 and r["settling_time_s"] > at1["settling_time_s"] for r in high),
        "; ".join(f"ζ = {r['zeta_page']:g}: settles in {r['settling_time_s']:.2f} s, overshoot {r['overshoot_pct']:.1f} %, "
                  f"body-mode ζ {r['body_mode_damping_ratio']:.2f}" for r in high) + ".",
        "A very stiff damper locks body and wheel together; the pair then bounces on the tire. The response overshoots "
        "instead of creeping back."))
    top = max(zs, key=lambda r: r["body_mode_damping_ratio"])
    claims.append(qualitative_claim(
        "RP5", "Response types implied by the panel text: ζ=1 critically damped, ζ>1 overdamped",
        any(r["response_type"] != "underdamped" for r in zs if r["zeta_page"] >= 1),
        "Response type from the body mode's eigenvalue damping ratio: "
        + ", ".join(f"ζ = {r['zeta_page']:g} {r['response_type']}" for r in zs if r["zeta_page"] >= 1)
        + f"; the body mode's damping ratio peaks at {top['body_mode_damping_ratio']:.3f} (page ζ = {top['zeta_page']:g}).",
        "With the tire in series the body mode of this vehicle is never critically damped: a stiffer damper ties body "
        "and wheel together and the pair bounces on the tire. The page's ζ is the 1-DOF ratio c/(2 sqrt(ks ms))."))
    claims.append(numeric_claim(
        "F1", "\"ωn1 ≈ sqrt(ks/ms)\" against the exact body mode", ap["body_sqrt_ks_over_ms"], "Hz",
        [("2-DOF eigenvalue", body["natural_frequency_hz"])],
        "A good approximation (it ignores the tire spring in series)."))
    claims.append(numeric_claim(
        "F2", "\"ωn2 ≈ sqrt((ks+kt)/mu)\" against the exact wheel-hop mode", ap["wheel_hop_sqrt_ks_plus_kt_over_mu"], "Hz",
        [("2-DOF eigenvalue", hop["natural_frequency_hz"])], "A good approximation (it treats the body as fixed)."))
    ex = n["comfort_examples"]
    claims.append(qualitative_claim(
        "F3", "\"aw < 0.315 comfortable / < 0.63 moderate / ≥ 0.63 uncomfortable\"", None,
        "; ".join(f"{a}: page {ex[a]['page']}, Annex C {', '.join(ex[a]['annex_c'])}" for a in ex) + ".",
        "The two boundaries are Annex C's; its labels are \"not uncomfortable\" and \"a little uncomfortable\", "
        "and above 0.5 m/s² its bands overlap, so the three-step scale is a simplification."))
    return claims


def _how_to_use_claims(n: dict[str, Any]) -> list[dict[str, Any]]:
    """"How to Use": the typical ranges and what to observe (H1-5 to H7)."""
    v = n["vehicle"]
    pn = n["notes"]
    body = _mode(n, "body bounce")
    hop = _mode(n, "wheel hop")
    claims = []
    rg = n["ranges"]
    claims.append(qualitative_claim(
        "H1-5", "\"How to Use\" typical ranges (ms 300–400 kg, mu 40–60 kg, ks 15–25 N/mm, kt 150–200 N/mm, "
        "c 1.5–3.0 N·s/mm)", rg["example_inside"],
        f"The example (c = {v['cs'] / 1e3:.3f} N·s/mm) lies inside. Over the ranges: body frequency "
        f"{rg['body_frequency_hz'][0]:.2f}–{rg['body_frequency_hz'][1]:.2f} Hz, wheel hop "
        f"{rg['wheel_hop_frequency_hz'][0]:.2f}–{rg['wheel_hop_frequency_hz'][1]:.2f} Hz, ζ (1-DOF) "
        f"{rg['damping_ratio_1dof'][0]:.2f}–{rg['damping_ratio_1dof'][1]:.2f}.",
        "Input ranges are not results; the row checks that the worked example is consistent with them."))
    aw_c = rg["random_road_aw_vs_c"]
    best_c = rg["c_grid"][int(np.argmin(aw_c))]
    claims.append(qualitative_claim(
        "H5", "\"c ... normally 1.5–3.0 [N·s/mm] for comfort tuning\"", None,
        f"aw on ISO 8608 class {RANDOM_ROAD[0]} at {RANDOM_ROAD[1] * 3.6:.0f} km/h: "
        + ", ".join(f"{c_ / 1e3:g} → {a:.2f}" for c_, a in zip(rg["c_grid"], aw_c, strict=True))
        + f" m/s² (lowest at c = {best_c / 1e3:g} N·s/mm).",
        "Ride comfort alone keeps improving below 1.5 N·s/mm; the range is a compromise with body control and stroke "
        "(see PN2, DL2), which the page does not say."))
    tp = n["transmissibility"]
    claims.append(qualitative_claim(
        "H6", "\"Apply road input ... and observe natural frequencies ωn1 and ωn2\"",
        abs(tp["body_peak_hz"] / body["natural_frequency_hz"] - 1) < 0.15
        and abs(tp["hop_peak_hz"] / hop["natural_frequency_hz"] - 1) < 0.15,
        f"The resonances show as peaks: |xs/xr| at {tp['body_peak_hz']:.2f} Hz (peak {tp['body_peak_value']:.2f}), dynamic "
        f"tire force at {tp['hop_peak_hz']:.2f} Hz.",
        "The frequencies do not depend on the input; the response peaks near them."))
    claims.append(qualitative_claim(
        "H7", "\"Check aw against ISO 2631 comfort limits (1.0–2.0 m/s² for 4–8 Hz)\"", False,
        f"|Wk| over 4–8 Hz: {rg['wk_4_8_hz'][0]:.3f}–{rg['wk_4_8_hz'][1]:.3f} (the most sensitive band, that part holds). "
        f"Annex C: 1.0 → {', '.join(pn['aw_targets']['1.0'])}; 2.0 → {', '.join(pn['aw_targets']['2.0'])}.",
        "ISO 2631-1:1997 gives no 1.0–2.0 m/s² comfort limit; on the page's own scale both values are \"uncomfortable\"."))
    return claims


def _practical_note_claims(n: dict[str, Any]) -> list[dict[str, Any]]:
    """The practical notes (PN1a-PN5)."""
    v = n["vehicle"]
    pn = n["notes"]
    hop = _mode(n, "wheel hop")
    keys, one = _KEYS, _one_sided(n)
    claims = []
    d = pn["damping_0p25_to_0p40"]
    lo_, hi_ = d["cases"]["0.25"], d["cases"]["0.40"]
    claims.append(qualitative_claim(
        "PN1a", "\"Increase damping ζ from 0.25 to 0.40 to reduce overshoot on potholes\"",
        hi_["step_overshoot_pct"] < lo_["step_overshoot_pct"]
        and hi_["pothole_rebound_ratio"] < lo_["pothole_rebound_ratio"],
        f"Road-step overshoot {lo_['step_overshoot_pct']:.1f} → {hi_['step_overshoot_pct']:.1f} %; after a 50 mm × 1 m "
        f"pothole at 36 km/h the body rebounds {lo_['pothole_rebound_mm']:.1f} → {hi_['pothole_rebound_mm']:.1f} mm "
        f"({100 * lo_['pothole_rebound_ratio']:.0f} → {100 * hi_['pothole_rebound_ratio']:.0f} % of the dip).", "Holds."))
    band = d["band_ratio_below_1_hz"]
    claims.append(qualitative_claim(
        "PN1b", "\"trade-off is stiffer ride feel above 5 Hz\"", d["fraction_5_30_hz_above_1"] > 0.5,
        "Body-acceleration gain ratio (ζ 0.40 / 0.25): "
        + ", ".join(f"{f:g} Hz {g:.2f}" for f, g in zip(d["f_hz"], d["gain_ratio"], strict=True))
        + f"; above 1 over {100 * d['fraction_5_30_hz_above_1']:.0f} % of 5–30 Hz"
        + (f", below 1 only at {band[0]:.1f}–{band[1]:.1f} Hz (wheel hop)." if band else "."),
        "Holds except around the wheel-hop resonance, where more damping lowers the response."))
    ks = pn["ks_sweep"]
    by = {r["ks"]: r for r in ks}
    comfort_better = by[16e3]["random_road_aw"] < by[18e3]["random_road_aw"] < by[20e3]["random_road_aw"]
    claims.append(qualitative_claim(
        "PN2a", "\"Lowering ks below 18 N/mm improves comfort\" (c fixed)", comfort_better,
        "aw on the random road: " + ", ".join(f"{r['ks'] / 1e3:g} N/mm {r['random_road_aw']:.3f}" for r in ks)
        + " m/s²; bump D: " + ", ".join(f"{r['aw_D']:.3f}" for r in ks) + " m/s².",
        f"Softer springs lower aw gradually, with no step at 18 N/mm: from 18 to 12 N/mm aw falls by "
        f"{100 * (1 - by[12e3]['random_road_aw'] / by[18e3]['random_road_aw']):.1f} % on the random road and "
        f"{100 * (1 - by[12e3]['aw_D'] / by[18e3]['aw_D']):.0f} % over bump D."))
    inputs = (("A", "stroke_A_mm"), ("D", "stroke_D_mm"), ("50 mm step", "stroke_step_mm"),
              ("random road 3σ", "random_road_3sigma_stroke_mm"))
    soft = [r for r in ks if r["ks"] < 18e3]
    bottoming = [lab for lab, key in inputs if any(r[key] > 60.0 for r in soft) and soft[0][key] > by[18e3][key]]
    trend = "; ".join(f"{lab} {100 * (by[12e3][key] / by[18e3][key] - 1):+.1f} %" for lab, key in inputs)
    flat = max(r["random_road_3sigma_stroke_mm"] for r in ks) < 1.01 * min(r["random_road_3sigma_stroke_mm"] for r in ks)
    claims.append(qualitative_claim(
        "PN2b", "\"... but risks bottoming (stroke >60 mm); verify clearance on SUVs with 80 mm travel\"", bool(bottoming),
        "Stroke (mm) at ks = " + ", ".join(f"{r['ks'] / 1e3:g}" for r in ks) + " N/mm: "
        + "; ".join(f"{lab} " + ", ".join(f"{r[key]:.0f}" for r in ks) for lab, key in inputs) + ".",
        f"Change of the stroke from 18 to 12 N/mm: {trend}. "
        + ("No input makes a spring softer than 18 N/mm push the stroke past 60 mm"
           if not bottoming else "Past 60 mm with a softer spring: " + ", ".join(bottoming))
        + ("; on the random road the stroke does not depend on ks: the road velocity of an ISO 8608 road (w = 2) is "
           "white noise of one-sided PSD G_v, and a quarter car without tire damping then has the travel variance "
           "G_v (ms + mu) / (4 c), whatever ks and kt" if flat else "")
        + ". Static sag under payload, which a softer spring increases, is outside this dynamic check."))
    st = pn["soft_tire"]
    claims.append(qualitative_claim(
        "PN3a", "\"Tire stiffness kt dominates wheel hop frequency\"",
        st["elasticity_hop_kt"] > 3 * abs(st["elasticity_hop_ks"]),
        f"d ln f_hop / d ln kt = {st['elasticity_hop_kt']:.3f}, / d ln ks = {st['elasticity_hop_ks']:.3f}, "
        f"/ d ln mu = {st['elasticity_hop_mu']:.3f}.", "Holds (with mu, which the note does not mention)."))
    claims.append(numeric_claim(
        "PN3b", "\"soft 120 N/mm tires cause ωn2 drop to 8 Hz\"", QUOTED["soft_tire_hop_hz"], "Hz",
        [("2-DOF eigenvalue, kt = 120 N/mm", st["hop_eigen_hz"]), ("formula sqrt((ks+kt)/mu)/2π", st["hop_formula_hz"])],
        f"From {hop['natural_frequency_hz']:.2f} Hz at 180 N/mm."))
    claims.append(qualitative_claim(
        "PN3c", "\"... worsening shimmy on washboard\"", None, "Shimmy is a lateral and steering oscillation.",
        "Outside a vertical quarter-car model."))
    claims.append(qualitative_claim(
        "PN4", "\"ISO 2631 aw target <1.5 m/s² for office-type comfort; commercial vehicles tolerate 2.5 m/s²\"", False,
        f"Annex C: 1.5 → {', '.join(pn['aw_targets']['1.5'])}; 2.5 → {', '.join(pn['aw_targets']['2.5'])}. Page scale: "
        f"both {pn['aw_targets_page_label']['1.5']}.",
        "ISO 2631-1:1997 sets no such targets, and the values contradict the page's own 0.63 m/s² boundary."))
    claims.append(qualitative_claim(
        "PN5", "\"Validate contact force minimum >1.5 kN to prevent brake chatter during 0.4 g braking input\"", None,
        f"The static load is {v['static_tire_load'] / 1e3:.2f} kN; the worked example's minimum is "
        f"{min(one[k]['min_contact_force_kN'] for k in keys):.2f}–"
        f"{max(one[k]['min_contact_force_kN'] for k in keys):.2f} kN "
        "over the readings.", "Braking, load transfer and brake chatter are outside a vertical quarter car."))
    return claims


def _dialogue_claims(n: dict[str, Any]) -> list[dict[str, Any]]:
    """The dialogue and the misconceptions (DL1, DL2, ML1-ML3)."""
    v = n["vehicle"]
    pn = n["notes"]
    claims = []
    um = pn["unsprung_mass"]
    claims.append(qualitative_claim(
        "DL1", "\"set the unsprung mass very high and hit the Bump ... the wheel ... loses contact longer\"",
        all(b["airborne_ms"] >= a["airborne_ms"] for a, b in zip(um, um[1:], strict=False)) and um[-1]["airborne_ms"]
        > um[0]["airborne_ms"],
        "Time off the road on a 50 mm × 1 m half-sine bump at 36 km/h: "
        + ", ".join(f"mu {r['mu']:g} kg {r['airborne_ms']:.0f} ms" for r in um) + ".", "Holds."))
    dm = pn["damping"]
    nominal = next(r for r in dm if r["cs"] == v["cs"])
    claims.append(qualitative_claim(
        "DL2", "\"Too low [c], and the car body oscillates too much ... Too high, and the suspension becomes harsh\"",
        dm[0]["settling_time_s"] > nominal["settling_time_s"] and dm[-1]["random_road_aw"] > nominal["random_road_aw"],
        "; ".join(f"c {r['cs'] / 1e3:.2f} N·s/mm: settles {r['settling_time_s']:.2f} s, random-road aw "
                  f"{r['random_road_aw']:.3f} m/s², gain at 15 Hz {r['body_acc_gain_15hz']:.0f} (m/s²)/m" for r in dm) + ".",
        "Holds: low c lengthens the settling, high c raises aw and the high-frequency gain."))
    tr = pn["tire"]
    claims.append(qualitative_claim(
        "ML1", "\"the tire ... acts as the first filter for high-frequency, small vibrations ... changing tire pressure "
        "alters ride comfort\" (e.g. ks=30 vs kt=200 N/mm)",
        tr[0]["body_acc_gain_20hz"] < tr[-1]["body_acc_gain_20hz"] and tr[0]["random_road_aw"] < tr[-1]["random_road_aw"],
        "; ".join(f"kt {r['kt'] / 1e3:g} N/mm: aw {r['random_road_aw']:.3f} m/s², gain at 20 Hz "
                  f"{r['body_acc_gain_20hz']:.0f} (m/s²)/m" for r in tr) + ".",
        f"Holds: the softer tire ({tr[0]['kt'] / 1e3:g} against {tr[-1]['kt'] / 1e3:g} N/mm) lowers aw by "
        f"{100 * (1 - tr[0]['random_road_aw'] / tr[-1]['random_road_aw']):.0f} % and the 20 Hz gain by "
        f"{100 * (1 - tr[0]['body_acc_gain_20hz'] / tr[-1]['body_acc_gain_20hz']):.0f} %."))
    claims.append(qualitative_claim(
        "ML2", "\"the front of an FF car ... has a larger sprung mass, resulting in a stiffer suspension design\"", None,
        "No vehicle data to test.", "Design practice, not a property of the model."))
    claims.append(qualitative_claim(
        "ML3", "\"real shock absorbers are typically non-linear ... treat c as a representative value\"", None,
        "The package offers non-linear dampers (DamperCurve); the page's model and this report are linear.",
        "A modelling remark, not a checkable result."))
    return claims


def compute() -> dict[str, Any]:
    """Every number of the quarter-car page report (plain JSON data)."""
    params = vehicle()
    n: dict[str, Any] = {
        "document": DOCUMENT, "source": SOURCE, "preset": PRESET, "dt": DT, "speed_bump_readings_m_s": SPEED,
        "random_road": {"class": RANDOM_ROAD[0], "speed_m_s": RANDOM_ROAD[1]},
        "vehicle": {"ms": params.ms, "mu": params.mu, "ks": params.ks, "kt": params.kt, "cs": params.cs,
                    "static_tire_load": params.static_tire_load},
        "modes": _modes(params),
        "approximations": approximate_frequencies(params),
        "quoted": QUOTED,
    }
    s = step_response(params)
    n["step_response"] = {"overshoot_pct": s.overshoot, "settling_time_s": s.settling_time, "response_type": s.response_type}
    readings: dict[str, Any] = {}
    for r in READINGS:
        acc = road_acceleration(r)
        entry: dict[str, Any] = {
            "label": r.label, "kind": r.kind, "amplitude_m": r.amplitude, "event_time_s": r.event_time,
            "duration_s": r.duration, "settle_s": r.settle,
            "road_acceleration_g": {"peak": acc["peak"] / G, "rms": acc["rms"] / G},
        }
        if r.kind != "sine":
            entry["bump_length_m"] = SPEED * r.event_time
        entry["one_sided"] = reading_metrics(params, r.key, "one_sided")
        # while every tire stays on the road the one-sided model is the linear one: run linear only if it matters
        entry["linear_run"] = entry["one_sided"]["airborne_ms"] > 0
        entry["linear"] = reading_metrics(params, r.key, "linear") if entry["linear_run"] else entry["one_sided"]
        if r.kind == "sine":
            entry["frequency_domain"] = steady_state(params, r)
        readings[r.key] = entry
    n["readings"] = readings
    panel = results_panel(params, READING["D"].road(), SPEED, BUMP_DURATION, dt=DT)
    n["panel_D"] = {"values": panel.values, "lines": panel.lines()}
    n["zeta_sweep"] = zeta_sweep(params)
    n["transmissibility"] = transmissibility_peaks(params)
    n["comfort_of_quoted_aw"] = list(iso2631.comfort_reactions(QUOTED["weighted_rms_m_s2"]))
    n["comfort_examples"] = {
        str(a): {"page": page_comfort_label(a), "annex_c": list(iso2631.comfort_reactions(a))}
        for a in (0.2, 0.4, 0.55, 0.68, 1.0)
    }
    n["ranges"] = ranges(params)
    n["notes"] = practical_notes(params)
    n["claims"] = _claims(n)
    matches = {r.key: 0 for r in READINGS}
    for c in n["claims"]:
        for row in c["readings"]:
            key = row["reading"].split(" ")[0]
            if key in matches and row["match"]:
                matches[key] += 1
    n["reading_matches"] = matches
    return n
