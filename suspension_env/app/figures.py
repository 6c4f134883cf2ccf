"""Plotly figures of one :class:`~suspension_env.app.compute.Analysis` (drawing only, no dynamics).

Everything is read from the vehicle's description (corners with their positions, tracks and axles,
body dofs, the seat), never from its kind. The animation replays the passive simulation's own states:
each frame is the car at one instant of :func:`suspension_env.analysis.simulate`'s result, the road
drawn from the same road object. The side view (seen from the left) shows one wheel per position
along the car, on its corner's track; a vehicle with corners off the centre line also gets a rear view
of its leading axle (seen from behind, the car's left on the left), each wheel on its own track and
the body rolling between them (:func:`~suspension_env.envs.rendering.rear_corners`).
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from ..analysis.modes import BODY_MODE_NAMES
from ..envs.rendering import rear_corners, road_for_drawing, side_corners
from ..models import Vehicle
from .compute import Analysis
from .results import corner_label

COLORS = {"passive": "#444444", "skyhook": "#1f77b4", "groundhook": "#8c564b", "hybrid": "#9467bd",
          "lqr": "#2ca02c", "lqr_wheelbase": "#17becf"}
#: the pretrained policies' colours, in the order they are drawn (none of COLORS'; repeats after the last)
PRETRAINED_COLORS = ("#d62728", "#ff7f0e", "#e377c2", "#bcbd22", "#7f7f7f", "#aec7e8")
CORNER_DASHES = ("solid", "dot", "dash", "dashdot", "longdash", "longdashdot")
_RUNS = itertools.count()
ANIMATION_FPS = 25.0
MAX_POINTS = 4000

# drawing geometry, m (the motions are drawn to scale on top of it)
WHEEL_RADIUS = 0.30
BODY_BOTTOM = 0.75  # m above the road at rest
BODY_HEIGHT = 0.30
BODY_OVERHANG = 0.5  # m of body ahead of the leading and behind the trailing wheel (side view)
WINDOW_BEHIND, WINDOW_AHEAD = 3.0, 3.0  # m of road drawn behind the rear and ahead of the front wheel
TIRE_WIDTH = 0.22  # m, rear view
SPRING_INBOARD = 0.28  # m from a wheel centre to its spring (rear view)
BODY_SIDE_OVERHANG = 0.2  # m of body outboard of the outermost wheel centres (rear view)
REAR_MARGIN = 0.25  # m of rear view outboard of the body
GROUND_DEPTH = 10.0  # m of ground drawn below the lowest road point (out of view)
#: which wheel modes each road input of the transmissibility excites most (marked on its plot)
INPUT_WHEEL_MODES = {"heave": "hop", "roll": "tramp"}


def series_colors(names: list[str]) -> dict[str, str]:
    """Each drawn policy's colour: a baseline its own (:data:`COLORS`), the pretrained policies the colours of
    :data:`PRETRAINED_COLORS` in their order, so that two pretrained policies are told apart."""
    out, k = {}, 0
    for name in names:
        if name in COLORS:
            out[name] = COLORS[name]
        else:
            out[name] = PRETRAINED_COLORS[k % len(PRETRAINED_COLORS)]
            k += 1
    return out


def _every(n: int) -> int:
    return max(1, int(np.ceil(n / MAX_POINTS)))


def _where(vehicle: Vehicle, i: int) -> str:
    """`` (front left)`` for corner ``i`` of a vehicle with several corners, else nothing."""
    return f" ({corner_label(vehicle.corner_names[i])})" if vehicle.n_corners > 1 else ""


def _circle(xc: float, zc: float, r: float, n: int = 28) -> tuple[list[float], list[float]]:
    a = np.linspace(0, 2 * np.pi, n)
    return (xc + r * np.cos(a)).tolist(), (zc + r * np.sin(a)).tolist()


def _spring(x: float, z0: float, z1: float, turns: int = 6, width: float = 0.07) -> tuple[list[float], list[float]]:
    zs = np.linspace(z0, z1, 2 * turns + 3)
    xs = np.full_like(zs, x)
    xs[1:-1:2] += width
    xs[2:-1:2] -= width
    return xs.tolist(), zs.tolist()


def _line(x: list[float], y: list[float], axes: tuple[str, str], **kw: Any) -> dict[str, Any]:
    """A line of the animation as a plain trace mapping: Plotly checks the frames once, when the figure takes them
    (a ``go.Scatter`` per line was checked again by its frame and by the figure: most of a tab's analysis time)."""
    return {"type": "scatter", "x": x, "y": y, "mode": "lines", "xaxis": axes[0], "yaxis": axes[1],
            "hoverinfo": "skip", **kw}


def _ground(x: list[float], z: list[float], bottom: float, axes: tuple[str, str]) -> dict[str, Any]:
    """The road surface through ``(x, z)`` and the ground below it down to ``bottom``."""
    return _line([*x, x[-1], x[0], x[0]], [*z, bottom, bottom, z[0]], axes, line={"color": "#555", "width": 3},
                 fill="toself", fillcolor="rgba(120,120,120,0.25)", name="road")


def _tire(airborne: bool, **kw: Any) -> dict[str, Any]:
    return {"fill": "toself", "line": {"color": "#c00" if airborne else "#222", "width": 2},
            "fillcolor": "rgba(200,0,0,0.5)" if airborne else "rgba(30,30,30,0.6)",
            "name": "tire (airborne)" if airborne else "tire", **kw}


class _Geometry:
    """What the animation draws of a vehicle, fixed for a run: the corners of each view and their positions."""

    def __init__(self, a: Analysis) -> None:
        v = self.vehicle = a.vehicle
        self.offs = np.asarray(v.wheel_offsets, dtype=float)  # m, each wheel relative to the leading one (<= 0)
        self.x_lead = max(c.x for c in v.corners)  # m, the leading axle ahead of the CG
        self.side = side_corners(v)
        self.side_y = v.corners[self.side[0]].y  # the side seen (the leftmost corners)
        self.rear = rear_corners(v)
        self.nb = len(v.dofs)
        behind, ahead = _window(a.scenario.speed)
        self.xs_road = np.linspace(float(self.offs.min()) - behind, ahead, 200)
        if self.rear:
            ys = [v.corners[i].y for i in self.rear]
            self.body_y = (max(ys) + BODY_SIDE_OVERHANG, min(ys) - BODY_SIDE_OVERHANG)  # left, right edge, m
            self.rear_half = max(abs(y) for y in ys) + BODY_SIDE_OVERHANG + REAR_MARGIN
            self.x_rear = v.corners[self.rear[0]].x

    def body_z(self, q: np.ndarray, x: float, y: float) -> float:
        """Height of the body's underside at the body point (x, y) (m from the CG), drawing frame."""
        return BODY_BOTTOM + float(self.vehicle.point_row(x, y) @ q)


def _side_traces(a: Analysis, g: _Geometry, k: int, road_z: np.ndarray, bottom: float) -> tuple[list[dict[str, Any]],
                                                                                              float]:
    """The side view at sample ``k``: road, tires, springs, dampers, body; and the highest body point, m."""
    res, v = a.panel.result, g.vehicle
    axes = ("x", "y")
    q = res.x[k, : g.nb]
    traces = [_ground(g.xs_road.tolist(), road_z.tolist(), bottom, axes)]
    for i in g.side:
        off, zu = float(g.offs[i]), float(res.wheel_displacement[k, i])
        cx, cz = _circle(off, WHEEL_RADIUS + zu, WHEEL_RADIUS)
        traces.append(_line(cx, cz, axes, **_tire(not bool(res.contact_flags[k, i]))))
        top = g.body_z(q, v.corners[i].x, v.corners[i].y)
        sx, sz = _spring(off - 0.08, WHEEL_RADIUS + zu, top)
        traces.append(_line(sx, sz, axes, line={"color": "#1f77b4", "width": 2}, name="spring"))
        traces.append(_line([off + 0.1, off + 0.1], [WHEEL_RADIUS + zu, top], axes,
                            line={"color": "#ff7f0e", "width": 6}, name="damper"))
    x0, x1 = float(g.offs.min()) - BODY_OVERHANG, BODY_OVERHANG  # drawing frame: the leading wheel at 0
    under = [g.body_z(q, x + g.x_lead, g.side_y) for x in (x0, x1)]
    zb = [under[0], under[1], under[1] + BODY_HEIGHT, under[0] + BODY_HEIGHT, under[0]]
    traces.append(_line([x0, x1, x1, x0, x0], zb, axes, fill="toself", line={"color": "#2a5caa"},
                        fillcolor="rgba(42,92,170,0.35)", name="body"))
    return traces, max(zb)


def _rear_traces(a: Analysis, g: _Geometry, k: int, x_lead: float, bottom: float) -> tuple[list[dict[str, Any]],
                                                                                           float]:
    """The rear view of the leading axle at sample ``k`` (seen from behind: drawing x = -y); the highest point."""
    res, v = a.panel.result, g.vehicle
    axes = ("x2", "y2")
    q = res.x[k, : g.nb]
    heights = [float(road_for_drawing(res.road, np.array([x_lead + g.offs[i]]), v.corners[i].track)[0])
               for i in g.rear]
    xs = [-g.rear_half, *(-v.corners[i].y for i in g.rear), g.rear_half]
    traces = [_ground(xs, [heights[0], *heights, heights[-1]], bottom, axes)]
    for i in g.rear:
        wx, zu = -v.corners[i].y, float(res.wheel_displacement[k, i])
        zc = WHEEL_RADIUS + zu
        traces.append(_line([wx - TIRE_WIDTH / 2, wx + TIRE_WIDTH / 2, wx + TIRE_WIDTH / 2, wx - TIRE_WIDTH / 2,
                             wx - TIRE_WIDTH / 2], [zu, zu, zu + 2 * WHEEL_RADIUS, zu + 2 * WHEEL_RADIUS, zu], axes,
                            **_tire(not bool(res.contact_flags[k, i]))))
        sx = wx - math.copysign(SPRING_INBOARD, wx) if wx else wx
        xs_s, zs_s = _spring(sx, zc, g.body_z(q, g.x_rear, -sx))
        traces.append(_line([wx, *xs_s], [zc, *zs_s], axes, line={"color": "#1f77b4", "width": 2}, name="spring"))
    y_l, y_r = g.body_y
    under = [g.body_z(q, g.x_rear, y) for y in (y_l, y_r)]
    zb = [under[0], under[1], under[1] + BODY_HEIGHT, under[0] + BODY_HEIGHT, under[0]]
    traces.append(_line([-y_l, -y_r, -y_r, -y_l, -y_l], zb, axes, fill="toself", line={"color": "#2a5caa"},
                        fillcolor="rgba(42,92,170,0.35)", name="body"))
    mid = g.body_z(q, g.x_rear, 0.5 * (y_l + y_r)) + 0.5 * BODY_HEIGHT  # the body's centre
    traces.append(_line([-y_l, -y_r], [mid, mid], axes, line={"color": "#333", "width": 1, "dash": "dash"},
                        name="level"))  # a level line through the body's centre makes the roll readable
    roll = (under[0] - under[1]) / (y_l - y_r)  # rad, right side down positive
    traces.append({"type": "scatter", "x": [0.0], "y": [max(zb) + 0.12], "mode": "text",
                   "text": [f"roll {math.degrees(roll):+.2f}°"], "textposition": "middle center", "xaxis": axes[0],
                   "yaxis": axes[1], "hoverinfo": "skip", "name": "roll"})
    return traces, max(zb) + 0.2


def _window(speed: float) -> tuple[float, float]:
    """Metres of road drawn behind the rear wheel and ahead of the front one: at least 0.3 s of driving."""
    return max(WINDOW_BEHIND, 0.3 * speed), max(WINDOW_AHEAD, 0.3 * speed)


def animation_figure(a: Analysis) -> go.Figure:
    """The passive response animation: the car's own states replayed at :data:`ANIMATION_FPS`.

    The view follows the car vertically (a random road wanders by metres over a run); its height is the
    same in every frame, so motions keep their scale.
    """
    res = a.panel.result
    g = _Geometry(a)
    track = g.vehicle.corners[g.side[0]].track
    step = max(1, int(round(1.0 / (ANIMATION_FPS * res.dt))))
    ks = list(range(int(np.searchsorted(res.t, a.settle - 1e-12)), res.t.size, step))
    drawn = []
    for k in ks:
        x_lead = a.x_start + a.scenario.speed * res.t[k]  # the leading wheel, m along the road
        road = road_for_drawing(res.road, x_lead + g.xs_road, track)  # under the car
        lo = min(float(road.min()), float(res.wheel_displacement[k].min()))
        traces, hi = _side_traces(a, g, k, road, lo - GROUND_DEPTH)
        if g.rear:
            rear, hi_rear = _rear_traces(a, g, k, x_lead, lo - GROUND_DEPTH)
            traces, hi = traces + rear, max(hi, hi_rear)
        drawn.append((k, traces, lo, hi))
    span = max(hi - lo for _, _, lo, hi in drawn) + 0.4
    frames: list[dict[str, Any]] = []
    for k, traces, lo, _ in drawn:
        yr = [lo - 0.2, lo - 0.2 + span]
        layout = {"yaxis": {"range": yr}, **({"yaxis2": {"range": yr}} if g.rear else {})}
        frames.append({"data": traces, "name": f"{res.t[k] - a.settle:.2f}", "layout": layout})
    fig = make_subplots(rows=1, cols=2, column_widths=[0.72, 0.28], horizontal_spacing=0.03,
                        subplot_titles=("side view (from the left)",
                                        f"{g.vehicle.corners[g.rear[0]].axle} axle from behind")) \
        if g.rear else go.Figure()
    fig.add_traces(frames[0]["data"])
    fig.frames = frames  # checked here, once
    ms = int(round(1000 / ANIMATION_FPS))
    fig.update_layout(
        meta={"run": next(_RUNS)},  # the page plays each new animation once (see server.py)
        showlegend=False, height=330, margin={"l": 40, "r": 10, "t": 24 if g.rear else 10, "b": 10},
        xaxis={"range": [float(g.xs_road[0]), float(g.xs_road[-1])], "zeroline": False},
        yaxis={"range": frames[0]["layout"]["yaxis"]["range"], "scaleanchor": "x", "scaleratio": 1},
        updatemenus=[{"type": "buttons", "x": 0.0, "y": -0.12, "xanchor": "left", "yanchor": "top",
                      "direction": "left", "pad": {"t": 0}, "buttons": [
            {"label": "▶ Play", "method": "animate",
             "args": [None, {"frame": {"duration": ms, "redraw": True}, "fromcurrent": True,
                             "transition": {"duration": 0}}]},
            {"label": "❚❚ Pause", "method": "animate",
             "args": [[None], {"frame": {"duration": 0, "redraw": False}, "mode": "immediate"}]}]}],
        sliders=[{"currentvalue": {"prefix": "t = ", "suffix": " s"}, "x": 0.3, "len": 0.7, "y": -0.05,
                  "pad": {"t": 0}, "steps": [
            {"label": f["name"], "method": "animate",
             "args": [[f["name"]], {"frame": {"duration": 0, "redraw": True}, "mode": "immediate"}]} for f in frames]}],
    )
    if g.rear:
        fig.update_layout(xaxis2={"range": [-g.rear_half, g.rear_half], "zeroline": False},
                          yaxis2={"range": frames[0]["layout"]["yaxis2"]["range"], "scaleanchor": "x2", "scaleratio": 1})
        fig.update_annotations(font_size=11)
    return fig


def response_figure(a: Analysis) -> go.Figure:
    """Passive response over time: displacements (seat, heave, every wheel and its road), body angles,
    the seat's acceleration and every tire force."""
    res, v = a.panel.result, a.vehicle
    k0 = int(np.searchsorted(res.t, a.settle - 1e-12))  # the measured run (after an ISO road's warm-up)
    e = _every(res.t.size - k0)
    sl = slice(k0, None, e)
    t = res.t[sl] - a.settle
    angles = v.rotational_dofs
    titles = ["Displacements (mm)", *(["Body angles (deg)"] if angles else []), "Body acceleration at the seat (m/s²)",
              "Tire force (kN)"]
    rows = len(titles)
    fig = make_subplots(rows=rows, cols=1, shared_xaxes=True, vertical_spacing=0.05, subplot_titles=titles)
    several = len(v.dofs) > 1  # the seat is not the only body point
    fig.add_trace(go.Scatter(x=t, y=res.body_displacement[sl] * 1e3, name="body at the seat" if several else "body",
                             line={"color": "#2a5caa"}), 1, 1)
    if several:
        fig.add_trace(go.Scatter(x=t, y=res.dof("heave")[sl] * 1e3, name="heave (CG)",
                                 line={"color": "#2a5caa", "dash": "dash"}), 1, 1)
    for d in angles:
        fig.add_trace(go.Scatter(x=t, y=np.degrees(res.dof(d)[sl]), name=d), 2, 1)
    for i in range(v.n_corners):
        where = _where(v, i)
        fig.add_trace(go.Scatter(x=t, y=res.wheel_displacement[sl, i] * 1e3, name=f"wheel{where}"), 1, 1)
        fig.add_trace(go.Scatter(x=t, y=res.zr[sl, i] * 1e3, name=f"road{where}", line={"dash": "dot"}), 1, 1)
        fig.add_trace(go.Scatter(x=t, y=res.tire_force[sl, i] / 1e3, name=f"tire force{where}"), rows, 1)
    fig.add_trace(go.Scatter(x=t, y=res.body_acceleration[sl], name="body acceleration", showlegend=False,
                             line={"color": "#2a5caa"}), rows - 1, 1)
    fig.update_xaxes(title_text="time (s)", row=rows, col=1)
    fig.update_layout(title="Response over time (passive)", height=190 * rows,
                      margin={"l": 50, "r": 10, "t": 60, "b": 40})
    return fig


def _marks(a: Analysis, road_input: str) -> list[tuple[float, str]]:
    """(frequency Hz, label) of the modes a road input excites most: its body mode and its lowest wheel mode."""
    v = a.panel.values
    if road_input == "heave":
        return [(v["body_frequency_hz"], "body"), (v["wheel_hop_frequency_hz"], "wheel hop")]
    out = [(m["natural_frequency_hz"], m["name"]) for m in v["modes"] if m["name"] == BODY_MODE_NAMES.get(road_input)]
    wheel = [m for m in v["modes"] if m["name"].endswith(INPUT_WHEEL_MODES.get(road_input, "\0"))]
    if wheel:
        m = min(wheel, key=lambda m: m["natural_frequency_hz"])
        out.append((m["natural_frequency_hz"], m["name"]))
    return out


def transmissibility_figure(a: Analysis) -> go.Figure:
    """|xs/xr|, |xu/xr| and the body's rotations against frequency for each road input, modes marked."""
    tr, v = a.transmissibility, a.vehicle
    inputs = tr["inputs"]
    titles = [f"Road input: {d['label']}" for d in inputs.values()]
    fig = make_subplots(rows=len(inputs), cols=1, vertical_spacing=0.12, subplot_titles=titles)
    f = tr["f_hz"]
    several = len(v.dofs) > 1
    for row, (name, d) in enumerate(inputs.items(), start=1):
        legend = row == 1
        fig.add_trace(go.Scatter(x=f, y=d["body"], name="body |xs/xr|" + (" (seat)" if several else ""),
                                 line={"color": "#2a5caa"}, legendgroup="body", showlegend=legend), row, 1)
        for i, w in enumerate(d["wheels"]):
            label = corner_label(v.corner_names[i]) if v.n_corners > 1 else "wheel"
            fig.add_trace(go.Scatter(x=f, y=w, name=f"{label} |xu/xr|", legendgroup=f"w{i}", showlegend=legend,
                                     line={"color": f"hsl({40 + 70 * i}, 65%, 45%)"}), row, 1)
        for dof, values in d["rotations"].items():
            fig.add_trace(go.Scatter(x=f, y=values, name=f"{dof} × {tr['levers_m'][dof]:.3g} m / xr",
                                     legendgroup=dof, showlegend=legend,
                                     line={"dash": "dash", "color": "#7f7f7f" if dof == "pitch" else "#17becf"}),
                          row, 1)
        curves = [d["body"], *d["wheels"], *d["rotations"].values()]
        top = max(max(c) for c in curves)
        for fm, label in _marks(a, name):
            fig.add_trace(go.Scatter(x=[fm, fm], y=[1e-4, 2 * top], mode="lines+text", text=["", f"{label} {fm:.2f} Hz"],
                                     textposition="top right", line={"color": "#888", "dash": "dot"},
                                     showlegend=False, hoverinfo="skip"), row, 1)
        fig.update_xaxes(type="log", range=[float(np.log10(f[0])), float(np.log10(f[-1]))], row=row, col=1,
                         title_text="frequency (Hz)" if row == len(inputs) else None)
        fig.update_yaxes(type="log", title_text="ratio (-)", range=[-3.0, float(np.log10(4 * top))], row=row, col=1)
    fig.update_layout(title="Transmissibility (all tires on the road)", height=80 + 300 * len(inputs),
                      margin={"l": 50, "r": 10, "t": 70, "b": 40})
    return fig


def comparison_figure(a: Analysis) -> go.Figure:
    """The Wk-weighted seat acceleration and the actuator force of every policy, same road."""
    comp: dict[str, Any] = a.comparison
    v = a.vehicle
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.1,
                        subplot_titles=("Wk-weighted seat acceleration (m/s²)", "Actuator force (kN)"))
    series = comp.get("series", {})
    colors = series_colors(list(series))
    for name, s in series.items():
        c = colors[name]
        fig.add_trace(go.Scatter(x=comp["t"], y=s["weighted_acceleration"], name=name, line={"color": c}), 1, 1)
        for i, force in enumerate(s["actuator_force"]):
            fig.add_trace(go.Scatter(x=comp["t"], y=np.asarray(force) / 1e3, name=f"{name} force{_where(v, i)}",
                                     line={"color": c, "dash": CORNER_DASHES[i % len(CORNER_DASHES)]},
                                     showlegend=False), 2, 1)
    fig.update_xaxes(title_text="time (s)", row=2, col=1)
    fig.update_layout(title="Controllers against passive (Gymnasium env, same road)", height=460,
                      margin={"l": 50, "r": 10, "t": 60, "b": 40})
    return fig
