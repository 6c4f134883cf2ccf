"""Frames of a suspension env, drawn from the vehicle's description (:class:`~suspension_env.models.Vehicle`).

The side view (seen from the left) shows one wheel per distinct corner position along the car (the
leftmost corner at each), the road of that corner's track passing under it, tires, springs, dampers,
the body through the body points over those corners (so it pitches), actuator forces as arrows,
airborne tires in red, and a text line with time, speed and the current weighted acceleration.

A vehicle with corners off the centre line (``corner.y != 0``) also gets a rear view of its leading
axle, seen from behind (the car's left on the left): each wheel on its own track's road, the springs,
and the body through the body points over the corners, so it rolls; the roll angle is added to the
text. A vehicle on the centre line (the quarter and the half car) gets the side view alone.

Everything is read from the description (corner ``x``/``y``/``track``/``axle``, body dofs), never from
the vehicle's kind. The artists are built once per vehicle and moved every frame. matplotlib is
imported only when a frame is drawn (``render()``), never by the physics.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

if TYPE_CHECKING:
    from ..models import Vehicle
    from .core import SuspensionCore

WHEEL_RADIUS = 0.3  # m, drawing only
BODY_HEIGHT = 0.35  # m, drawing only
SUSPENSION_LENGTH = 0.45  # m between wheel centre and body underside at static equilibrium, drawing only
FORCE_SCALE = 0.25 / 2500.0  # m of arrow per N
BODY_OVERHANG = 0.6  # m of body ahead of the leading and behind the trailing wheel (side view)
TIRE_WIDTH = 0.22  # m, rear view
BODY_SIDE_OVERHANG = 0.2  # m of body outboard of the outermost wheel centres (rear view)
SPRING_INBOARD = 0.28  # m from a wheel centre to its spring (rear view)
SIDE_YLIM = (-0.5, 2.0)  # m, side view alone
SIDE_YLIM_UNDER_REAR = (-0.5, 1.5)  # m, side view under a rear view
REAR_MARGIN = 0.25  # m of rear view outboard of the body
REAR_YLIM = (-0.3, 1.5)  # m
REAR_HEIGHT = 0.52  # of the figure
ROAD_POINTS = 300  # samples of the side view's road
_TOL = 1e-9  # m: corners closer than this along the car share a wheel position in the side view
_P = TypeVar("_P")


def road_for_drawing(road: Any, x: np.ndarray, track: str = "center") -> np.ndarray:
    """Road heights of ``track`` at ``x`` for a drawing.

    ``road`` is a road (the same profile on every track) or a two-track pair with ``left`` and
    ``right`` roads, of which ``"center"`` (a single-track vehicle) reads the left one. A synthesized
    profile (ISO 8608) is drawn flat beyond its ends, where the physics never looks (drawing only; the
    road itself refuses such positions).
    """
    if hasattr(road, "left"):  # a pair of tracks
        road = road.right if track == "right" else road.left
    x = np.asarray(x, dtype=float)
    if not hasattr(road, "x_end"):
        return np.asarray(road.height(x), dtype=float)
    inside = (x >= road.start) & (x <= road.x_end)
    z = np.zeros(x.shape)
    z[inside] = road.height(x[inside])
    return z


def side_corners(vehicle: Vehicle) -> tuple[int, ...]:
    """Corners drawn in the side view (seen from the left), leading first: at each distinct position
    along the car the corner farthest to the left."""
    best: dict[float, int] = {}
    for i, c in enumerate(vehicle.corners):
        key = next((x for x in best if abs(x - c.x) < _TOL), c.x)
        if key not in best or c.y > vehicle.corners[best[key]].y:
            best[key] = i
    return tuple(best[x] for x in sorted(best, reverse=True))


def rear_corners(vehicle: Vehicle) -> tuple[int, ...]:
    """Corners of the rear view, left to right: the leading axle's, when any corner of the vehicle is
    off the centre line; else ``()`` (no rear view)."""
    if all(c.y == 0.0 for c in vehicle.corners):
        return ()
    lead = max(c.x for c in vehicle.corners)
    idx = [i for i, c in enumerate(vehicle.corners) if abs(c.x - lead) < _TOL]
    return tuple(sorted(idx, key=lambda i: -vehicle.corners[i].y))


def _zigzag(x: float, bottom: float, top: float) -> tuple[np.ndarray, np.ndarray]:
    """A zigzag spring at ``x`` between the heights ``bottom`` and ``top``."""
    ys = np.linspace(bottom, top, 19)
    zig = x + 0.05 * ((np.arange(len(ys)) % 2) * 2 - 1)
    zig[[0, -1]] = x
    return zig, ys


def _add(ax: Any, patch: _P) -> _P:
    """``patch`` added to ``ax``, keeping its type."""
    ax.add_patch(patch)
    return patch


def _box(p0: np.ndarray, p1: np.ndarray, overhang: float) -> np.ndarray:
    """Corners of a body box whose underside runs through ``p0`` and ``p1`` (extended by ``overhang``
    beyond each), ``BODY_HEIGHT`` tall; level when the points coincide."""
    d = p1 - p0
    n = float(np.hypot(*d))
    u = d / n if n > 0.0 else np.array([1.0, 0.0])
    a0, a1 = p0 - overhang * u, p1 + overhang * u
    nrm = np.array([-u[1], u[0]]) * BODY_HEIGHT
    return np.array([a0, a1, a1 + nrm, a0 + nrm])


class SideView:
    """Draws frames of env 0 of a :class:`SuspensionCore` (``rgb_array`` or a ``human`` window): the
    side view, plus a rear view for a vehicle with corners off the centre line."""

    def __init__(self, core: SuspensionCore, mode: str, fps: float, size: tuple[int, int] = (640, 360)) -> None:
        import matplotlib

        if mode == "rgb_array":
            matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        self.plt = plt
        self.core = core
        self.mode = mode
        self.fps = fps
        self.size = size
        dpi = 80
        self.fig = plt.figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
        self.ax = self.fig.add_axes((0, 0, 1, 1))
        self.ax.set_ylim(*SIDE_YLIM)
        self.ax.set_aspect("equal")
        self.ax.axis("off")
        self.rear_ax: Any = None
        self.vehicle: Any = None

    def close(self) -> None:
        self.plt.close(self.fig)

    def frame(self) -> np.ndarray | None:
        self._draw()
        self.fig.canvas.draw()
        if self.mode == "human":
            self.plt.pause(1.0 / self.fps)
            return None
        rgba = np.asarray(self.fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
        return np.ascontiguousarray(rgba[..., :3])

    # ---- artists, built once per vehicle ---------------------------------------------------------------
    def _build(self, vehicle: Vehicle) -> None:
        from matplotlib.patches import Circle, FancyArrow, Polygon, Rectangle

        self.vehicle = vehicle
        ax = self.ax
        for a in (ax, self.rear_ax) if self.rear_ax is not None else (ax,):
            for artist in [*a.lines, *a.patches, *a.collections, *a.texts]:
                artist.remove()
        if self.rear_ax is not None:
            self.rear_ax.remove()
            self.rear_ax = None
        self.side = side_corners(vehicle)
        self.rear = rear_corners(vehicle)
        self.offsets = vehicle.wheel_offsets
        self.span = (float(self.offsets.min()) - 2.0, 3.0)
        ax.set_xlim(*self.span)
        ax.set_ylim(*(SIDE_YLIM_UNDER_REAR if self.rear else SIDE_YLIM))
        ax.set_anchor("S" if self.rear else "C")
        corners = vehicle.corners
        self.rows = np.stack([vehicle.point_row(c.x, c.y) for c in corners])  # body point over each corner
        # side view: the road of each drawn track (the first one filled), then the corners, the body, the text
        xs = np.linspace(*self.span, ROAD_POINTS)
        self.tracks = tuple(dict.fromkeys(corners[i].track for i in self.side))
        zero = np.zeros(ROAD_POINTS)
        self.road_fill = ax.fill_between(xs, zero, -1.0, color="0.6")
        self.road_lines = [ax.plot(xs, zero, color="0.2", lw=1.5)[0] for _ in self.tracks]
        self.wheels, self.hubs, self.springs, self.rods, self.dampers, self.arrows = [], [], [], [], [], []
        for _ in self.side:
            self.wheels.append(_add(ax, Circle((0.0, 0.0), WHEEL_RADIUS, color="black", zorder=3)))
            self.hubs.append(_add(ax, Circle((0.0, 0.0), WHEEL_RADIUS * 0.45, color="0.7", zorder=4)))
            self.springs.append(ax.plot([], [], color="tab:blue", lw=1.5, zorder=2)[0])
            self.rods.append(ax.plot([], [], color="tab:green", lw=2, zorder=2)[0])
            self.dampers.append(_add(ax, Polygon(np.zeros((4, 2)), closed=True, fill=False,
                                                 edgecolor="tab:green", lw=1.5, zorder=2)))
            self.arrows.append(_add(ax, FancyArrow(0.0, 0.0, 0.0, 0.1, width=0.03, head_width=0.09,
                                                   head_length=0.06, color="tab:orange", zorder=5)))
        self.body = _add(ax, Polygon(np.zeros((4, 2)), closed=True, color="tab:red", alpha=0.8, zorder=2))
        text_kw: dict[str, Any] = dict(fontsize=11, family="monospace", va="top")
        if not self.rear:
            self.text = ax.text(0.02, 0.95, "", transform=ax.transAxes, **text_kw)
            return
        self.text = ax.text(0.015, 0.975, "", transform=self.fig.transFigure, linespacing=1.4, **text_kw)
        # rear view: a panel at the top right, the leading axle seen from behind
        ys = np.array([corners[i].y for i in self.rear])
        half_width = float(np.abs(ys).max()) + BODY_SIDE_OVERHANG + REAR_MARGIN
        w_px, h_px = self.size
        px_per_m = REAR_HEIGHT * h_px / (REAR_YLIM[1] - REAR_YLIM[0])
        width = min(2.0 * half_width * px_per_m / w_px, 0.5)
        rax = self.rear_ax = self.fig.add_axes((0.99 - width, 0.99 - REAR_HEIGHT, width, REAR_HEIGHT))
        rax.set_xlim(-half_width, half_width)
        rax.set_ylim(*REAR_YLIM)
        rax.set_aspect("equal")
        rax.set_anchor("NE")
        rax.set_xticks([])
        rax.set_yticks([])
        rax.set_facecolor("0.97")
        for spine in rax.spines.values():
            spine.set_edgecolor("0.6")
        rax.text(0.03, 0.96, f"{corners[self.rear[0]].axle} axle from behind", transform=rax.transAxes,
                 fontsize=9, va="top", color="0.35")
        sx = np.array([-half_width - 1.0, *(-ys), half_width + 1.0])
        self.rear_x = sx
        self.rear_fill = rax.fill_between(sx, np.zeros(len(sx)), REAR_YLIM[0] - 1.0, color="0.6")
        self.rear_road = rax.plot(sx, np.zeros(len(sx)), color="0.2", lw=1.5)[0]
        self.tires, self.carriers, self.rear_springs = [], [], []
        for _ in self.rear:
            self.tires.append(_add(rax, Rectangle((0.0, 0.0), TIRE_WIDTH, 2 * WHEEL_RADIUS, color="black",
                                                  zorder=3)))
            self.carriers.append(rax.plot([], [], color="0.3", lw=2.5, zorder=2)[0])
            self.rear_springs.append(rax.plot([], [], color="tab:blue", lw=1.5, zorder=2)[0])
        self.rear_body = _add(rax, Polygon(np.zeros((4, 2)), closed=True, color="tab:red", alpha=0.8, zorder=2))
        self.level = rax.plot([], [], color="0.25", lw=0.8, ls="--", zorder=4)[0]  # makes the roll readable

    # ---- a frame ---------------------------------------------------------------------------------------
    def _draw(self) -> None:
        c = self.core
        vehicle = c.phys[0].vehicle
        if vehicle is not self.vehicle:  # the first frame, or a reset brought new parameters
            self._build(vehicle)
        corners = vehicle.corners
        nb = len(vehicle.dofs)
        z = c.z[0, : vehicle.model.n_states]
        zb = self.rows @ z[:nb]  # body point over each corner
        t = (c.n_warm + int(c.k[0]) * c.K) * c.dt
        x_front = c.x0[0] + c.speed[0] * t
        xs = np.linspace(*self.span, ROAD_POINTS)
        for j, track in enumerate(self.tracks):
            h = road_for_drawing(c.roads[0], xs + x_front, track)
            if j == 0:
                self.road_fill.set_data(xs, h, -1.0)
            self.road_lines[j].set_data(xs, h)
        sig = c.signals
        nc = len(corners)
        contact = np.atleast_1d(sig["contact"][0]) if "contact" in sig else np.ones(nc, bool)
        force = np.atleast_1d(sig["actuator_force"][0]) if "actuator_force" in sig else np.zeros(nc)
        body_pts = []
        for j, i in enumerate(self.side):
            wx, wy = float(self.offsets[i]), WHEEL_RADIUS + float(z[nb + i])
            self.wheels[j].set_center((wx, wy))
            self.wheels[j].set_color("black" if contact[i] else "red")
            self.hubs[j].set_center((wx, wy))
            top = WHEEL_RADIUS + SUSPENSION_LENGTH + float(zb[i])
            body_pts.append((wx, top))
            self.springs[j].set_data(*_zigzag(wx - 0.08, wy, top))  # spring on the left, damper on the right
            mid = 0.5 * (wy + top)
            self.rods[j].set_data([wx + 0.08, wx + 0.08], [wy, mid + 0.05])
            self.dampers[j].set_xy([(wx + 0.04, mid - 0.06), (wx + 0.12, mid - 0.06), (wx + 0.12, top),
                                    (wx + 0.04, top)])
            arrow = self.arrows[j]
            arrow.set_visible(bool(abs(force[i]) > 1.0))
            if arrow.get_visible():
                length = float(force[i]) * FORCE_SCALE
                arrow.set_data(x=wx + 0.22, y=mid, dx=0.0, dy=length, head_length=min(0.06, abs(length)))
        # the body through the body points over the trailing and the leading wheel (pitch positive nose-down)
        self.body.set_xy(_box(np.array(body_pts[-1]), np.array(body_pts[0]), BODY_OVERHANG))
        aw = float(sig["weighted_acceleration"][0]) if "weighted_acceleration" in sig else 0.0
        text = f"t = {t - c.n_warm * c.dt:6.2f} s   {3.6 * c.speed[0]:5.1f} km/h   a_w = {aw:+6.2f} m/s^2"
        if self.rear:
            roll = self._draw_rear(vehicle, z, zb, x_front, contact)
            text += f"\nroll = {np.degrees(roll):+5.2f} deg"
        self.text.set_text(text)

    def _draw_rear(self, vehicle: Vehicle, z: np.ndarray, zb: np.ndarray, x_front: float,
                   contact: np.ndarray) -> float:
        """Moves the rear view's artists; returns the roll angle (rad, right side down positive): the
        body's slope between the body points over the outermost corners of the axle."""
        corners = vehicle.corners
        nb = len(vehicle.dofs)
        x_axle = corners[self.rear[0]].x
        lead = np.array([x_front + float(self.offsets[self.rear[0]])])
        # the road across the axle: each track's height under its wheel, flat outboard of the wheels
        h = np.array([road_for_drawing(self.core.roads[0], lead, corners[i].track)[0] for i in self.rear])
        h = np.array([h[0], *h, h[-1]])
        self.rear_fill.set_data(self.rear_x, h, REAR_YLIM[0] - 1.0)
        self.rear_road.set_data(self.rear_x, h)
        q_body = z[:nb]

        def underside(y: float) -> float:  # height of the body's underside at y (m left of the CG)
            return WHEEL_RADIUS + SUSPENSION_LENGTH + float(vehicle.point_row(x_axle, y) @ q_body)

        for j, i in enumerate(self.rear):
            wx, wy = -corners[i].y, WHEEL_RADIUS + float(z[nb + i])
            self.tires[j].set_xy((wx - 0.5 * TIRE_WIDTH, wy - WHEEL_RADIUS))
            self.tires[j].set_color("black" if contact[i] else "red")
            sx = wx - float(np.sign(wx)) * SPRING_INBOARD
            self.carriers[j].set_data([wx, sx], [wy, wy])
            self.rear_springs[j].set_data(*_zigzag(sx, wy, underside(-sx)))
        left, right = self.rear[0], self.rear[-1]
        y_l, y_r = corners[left].y, corners[right].y
        top = WHEEL_RADIUS + SUSPENSION_LENGTH
        p_l, p_r = np.array([-y_l, top + zb[left]]), np.array([-y_r, top + zb[right]])
        if y_l - y_r > _TOL:
            roll = float((p_l[1] - p_r[1]) / (y_l - y_r))
        else:  # a single corner off the centre line: the body's slope there
            roll = float((vehicle.point_row(x_axle, y_l + 1.0) - vehicle.point_row(x_axle, y_l)) @ q_body)
            p_l, p_r = np.array([-y_l - 0.5, underside(y_l + 0.5)]), np.array([-y_l + 0.5, underside(y_l - 0.5)])
        box = _box(p_l, p_r, BODY_SIDE_OVERHANG)
        self.rear_body.set_xy(box)
        centre = 0.5 * (box[0, 1] + box[2, 1])
        self.level.set_data([box[0, 0], box[1, 0]], [centre, centre])
        return roll
