"""Plotly figures of one :class:`~suspension_env.app.compute.Analysis` (drawing only, no dynamics).

The bump animation replays the passive simulation's own states: each frame is the car at one instant
of :func:`suspension_env.analysis.simulate`'s result, the road drawn from the same road object.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from ..envs.rendering import road_for_drawing
from ..models import HalfCarParams, wheel_offsets
from .compute import Analysis

COLORS = {"passive": "#444444", "skyhook": "#1f77b4", "groundhook": "#8c564b", "hybrid": "#9467bd",
          "lqr": "#2ca02c"}
PRETRAINED_COLOR = "#d62728"
_RUNS = itertools.count()
ANIMATION_FPS = 25.0
MAX_POINTS = 4000

# drawing geometry of the side view, m (the motions are drawn to scale on top of it)
WHEEL_RADIUS = 0.30
BODY_BOTTOM = 0.75  # m above the road at rest
BODY_HEIGHT = 0.30
WINDOW_BEHIND, WINDOW_AHEAD = 3.0, 3.0  # m of road drawn behind the rear and ahead of the front wheel


def _color(name: str) -> str:
    return COLORS.get(name, PRETRAINED_COLOR)


def _every(n: int) -> int:
    return max(1, int(np.ceil(n / MAX_POINTS)))


def _circle(xc: float, zc: float, r: float, n: int = 28) -> tuple[list[float], list[float]]:
    a = np.linspace(0, 2 * np.pi, n)
    return (xc + r * np.cos(a)).tolist(), (zc + r * np.sin(a)).tolist()


def _spring(x: float, z0: float, z1: float, turns: int = 6, width: float = 0.07) -> tuple[list[float], list[float]]:
    zs = np.linspace(z0, z1, 2 * turns + 3)
    xs = np.full_like(zs, x)
    xs[1:-1:2] += width
    xs[2:-1:2] -= width
    return xs.tolist(), zs.tolist()


def _frame_traces(a: Analysis, k: int, xs_road: np.ndarray, road_z: np.ndarray) -> list[go.Scatter]:
    """The side view at sample ``k`` of the passive run: road, tires, springs, dampers, body."""
    res = a.panel.result
    p = a.scenario.params
    offs = np.asarray(wheel_offsets(p), dtype=float)  # m, each wheel relative to the leading wheel (<= 0)
    half = isinstance(p, HalfCarParams)
    traces = [go.Scatter(x=xs_road.tolist(), y=road_z.tolist(), mode="lines", line={"color": "#555", "width": 3},
                         fill="tozeroy", fillcolor="rgba(120,120,120,0.25)", name="road", hoverinfo="skip")]
    zs, theta = float(res.x[k, 0]), float(res.x[k, 1]) if half else 0.0
    cg = -float(p.lf) if isinstance(p, HalfCarParams) else 0.0  # x of the CG in the drawing frame (leading wheel at 0)
    for i, off in enumerate(offs):
        zu = float(res.wheel_displacement[k, i])
        airborne = not bool(res.contact_flags[k, i])
        cx, cz = _circle(off, WHEEL_RADIUS + zu, WHEEL_RADIUS)
        traces.append(go.Scatter(x=cx, y=cz, mode="lines", fill="toself",
                                 line={"color": "#c00" if airborne else "#222", "width": 2},
                                 fillcolor="rgba(200,0,0,0.5)" if airborne else "rgba(30,30,30,0.6)",
                                 name="tire (airborne)" if airborne else "tire", hoverinfo="skip"))
        z_body = zs - (off - cg) * theta if half else zs  # body point above the wheel (pitch + nose-down)
        sx, sz = _spring(off - 0.08, WHEEL_RADIUS + zu, BODY_BOTTOM + z_body)
        traces.append(go.Scatter(x=sx, y=sz, mode="lines", line={"color": "#1f77b4", "width": 2},
                                 name="spring", hoverinfo="skip"))
        traces.append(go.Scatter(x=[off + 0.1, off + 0.1], y=[WHEEL_RADIUS + zu, BODY_BOTTOM + z_body], mode="lines",
                                 line={"color": "#ff7f0e", "width": 6}, name="damper", hoverinfo="skip"))
    if half:
        x0, x1 = float(offs.min()) - 0.4, 0.4
    else:
        x0, x1 = -0.6, 0.6
    xb = np.array([x0, x1, x1, x0, x0])
    zb = np.array([0, 0, BODY_HEIGHT, BODY_HEIGHT, 0]) + BODY_BOTTOM
    zb = zb + (zs - (xb - cg) * theta if half else zs)
    traces.append(go.Scatter(x=xb.tolist(), y=zb.tolist(), mode="lines", fill="toself", line={"color": "#2a5caa"},
                             fillcolor="rgba(42,92,170,0.35)", name="body", hoverinfo="skip"))
    return traces


def _window(speed: float) -> tuple[float, float]:
    """Metres of road drawn behind the rear wheel and ahead of the front one: at least 0.3 s of driving."""
    return max(WINDOW_BEHIND, 0.3 * speed), max(WINDOW_AHEAD, 0.3 * speed)


def animation_figure(a: Analysis) -> go.Figure:
    """The passive response animation: the car's own states replayed at :data:`ANIMATION_FPS`.

    The view follows the car vertically (a random road wanders by metres over a run); its height is the
    same in every frame, so motions keep their scale.
    """
    res = a.panel.result
    offs = np.asarray(wheel_offsets(a.scenario.params), dtype=float)
    behind, ahead = _window(a.scenario.speed)
    xs_road = np.linspace(float(offs.min()) - behind, ahead, 200)
    step = max(1, int(round(1.0 / (ANIMATION_FPS * res.dt))))
    ks = list(range(int(np.searchsorted(res.t, a.settle - 1e-12)), res.t.size, step))
    p = a.scenario.params
    reach = max(p.lf, p.lr) if isinstance(p, HalfCarParams) else 0.0  # m from the CG to the farther axle
    roads, lows, highs = [], [], []
    for k in ks:
        road = road_for_drawing(res.road, a.x_start + a.scenario.speed * res.t[k] + xs_road)  # under the car
        roads.append(road)
        lows.append(min(float(road.min()), float(res.wheel_displacement[k].min())))
        pitch = abs(float(res.x[k, 1])) * (reach + 0.4) if res.n_body == 2 else 0.0  # body corner rise, m
        highs.append(float(res.x[k, 0]) + pitch)
    span = max(h - lo for h, lo in zip(highs, lows, strict=True)) + BODY_BOTTOM + BODY_HEIGHT + 0.5
    frames = []
    for k, road, lo in zip(ks, roads, lows, strict=True):
        layout = {"yaxis": {"range": [lo - 0.2, lo - 0.2 + span]}}
        frames.append(go.Frame(data=_frame_traces(a, k, xs_road, road), name=f"{res.t[k] - a.settle:.2f}", layout=layout))
    fig = go.Figure(data=frames[0].data, frames=frames)
    ms = int(round(1000 / ANIMATION_FPS))
    fig.update_layout(
        meta={"run": next(_RUNS)},  # the page plays each new animation once (see server.py)
        showlegend=False, height=330, margin={"l": 40, "r": 10, "t": 10, "b": 10},
        xaxis={"range": [float(xs_road[0]), float(xs_road[-1])], "zeroline": False},
        yaxis={"range": frames[0].layout.yaxis.range, "scaleanchor": "x", "scaleratio": 1},
        updatemenus=[{"type": "buttons", "x": 0.0, "y": -0.12, "xanchor": "left", "yanchor": "top",
                      "direction": "left", "pad": {"t": 0}, "buttons": [
            {"label": "▶ Play", "method": "animate",
             "args": [None, {"frame": {"duration": ms, "redraw": True}, "fromcurrent": True,
                             "transition": {"duration": 0}}]},
            {"label": "❚❚ Pause", "method": "animate",
             "args": [[None], {"frame": {"duration": 0, "redraw": False}, "mode": "immediate"}]}]}],
        sliders=[{"currentvalue": {"prefix": "t = ", "suffix": " s"}, "x": 0.3, "len": 0.7, "y": -0.05,
                  "pad": {"t": 0}, "steps": [
            {"label": f.name, "method": "animate",
             "args": [[f.name], {"frame": {"duration": 0, "redraw": True}, "mode": "immediate"}]} for f in frames]}],
    )
    return fig


def response_figure(a: Analysis) -> go.Figure:
    """Passive response over time: displacements, body acceleration, tire forces."""
    res = a.panel.result
    k0 = int(np.searchsorted(res.t, a.settle - 1e-12))  # the measured run (after an ISO road's warm-up)
    e = _every(res.t.size - k0)
    sl = slice(k0, None, e)
    t = res.t[sl] - a.settle
    half = isinstance(a.scenario.params, HalfCarParams)
    names = ("front", "rear") if half else ("",)
    fig = make_subplots(rows=3, cols=1, shared_xaxes=True, vertical_spacing=0.06,
                        subplot_titles=("Displacements (mm)", "Body acceleration (m/s²)", "Tire force (kN)"))
    fig.add_trace(go.Scatter(x=t, y=res.body_displacement[sl] * 1e3, name="body" + (" (seat)" if half else ""),
                             line={"color": "#2a5caa"}), 1, 1)
    for i, n in enumerate(names):
        where = f" ({n})" if n else ""
        fig.add_trace(go.Scatter(x=t, y=res.wheel_displacement[sl, i] * 1e3, name=f"{n} wheel".strip()), 1, 1)
        fig.add_trace(go.Scatter(x=t, y=res.zr[sl, i] * 1e3, name=f"road{where}", line={"dash": "dot"}), 1, 1)
        fig.add_trace(go.Scatter(x=t, y=res.tire_force[sl, i] / 1e3, name=f"tire force{where}"), 3, 1)
    fig.add_trace(go.Scatter(x=t, y=res.body_acceleration[sl], name="body acceleration", showlegend=False,
                             line={"color": "#2a5caa"}), 2, 1)
    fig.update_xaxes(title_text="time (s)", row=3, col=1)
    fig.update_layout(title="Response over time (passive)", height=560, margin={"l": 50, "r": 10, "t": 60, "b": 40})
    return fig


def transmissibility_figure(a: Analysis) -> go.Figure:
    """|xs/xr| and |xu/xr| against frequency, with the body and wheel-hop frequencies marked."""
    tr = a.transmissibility
    half = isinstance(a.scenario.params, HalfCarParams)
    fig = go.Figure()
    fig.add_trace(go.Scatter(x=tr["f_hz"], y=tr["body"], name="body |xs/xr|" + (" (seat)" if half else ""),
                             line={"color": "#2a5caa"}))
    for i, w in enumerate(tr["wheels"]):
        label = ("front", "rear")[i] if half else "wheel"
        fig.add_trace(go.Scatter(x=tr["f_hz"], y=w, name=f"{label} |xu/xr|"))
    v = a.panel.values
    top = max(max(tr["body"]), *(max(w) for w in tr["wheels"]))
    for f, label, side in ((v["body_frequency_hz"], "body", "top right"),
                           (v["wheel_hop_frequency_hz"], "wheel hop", "top left")):
        fig.add_trace(go.Scatter(x=[f, f], y=[1e-4, 2 * top], mode="lines+text", text=["", f"{label} {f:.2f} Hz"],
                                 textposition=side, line={"color": "#888", "dash": "dot"}, showlegend=False,
                                 hoverinfo="skip"))
    fig.update_layout(title="Transmissibility (all tires on the road)", height=360,
                      xaxis={"type": "log", "title": "frequency (Hz)",
                             "range": [float(np.log10(tr["f_hz"][0])), float(np.log10(tr["f_hz"][-1]))]},
                      yaxis={"type": "log", "title": "ratio (-)", "range": [-3.0, float(np.log10(4 * top))]},
                      margin={"l": 50, "r": 10, "t": 50, "b": 40})
    return fig


def comparison_figure(a: Analysis) -> go.Figure:
    """The Wk-weighted seat acceleration and the actuator force of every policy, same road."""
    comp: dict[str, Any] = a.comparison
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.1,
                        subplot_titles=("Wk-weighted seat acceleration (m/s²)", "Actuator force (kN)"))
    for name, s in comp.get("series", {}).items():
        c = _color(name)
        fig.add_trace(go.Scatter(x=comp["t"], y=s["weighted_acceleration"], name=name, line={"color": c}), 1, 1)
        for i, f in enumerate(s["actuator_force"]):
            fig.add_trace(go.Scatter(x=comp["t"], y=np.asarray(f) / 1e3, name=f"{name} force",
                                     line={"color": c, "dash": "dot" if i else "solid"}, showlegend=False), 2, 1)
    fig.update_xaxes(title_text="time (s)", row=2, col=1)
    fig.update_layout(title="Controllers against passive (Gymnasium env, same road)", height=460,
                      margin={"l": 50, "r": 10, "t": 60, "b": 40})
    return fig
