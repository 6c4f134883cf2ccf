"""Side view of a suspension env: the road passing under the wheels, tires, springs, dampers, the body
(pitching for the half car), actuator forces as arrows, airborne tires in red, and a text line with
time, speed and the current weighted acceleration.

matplotlib is imported only when a frame is drawn (``render()``), never by the physics.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .core import SuspensionCore

WHEEL_RADIUS = 0.3  # m, drawing only
BODY_HEIGHT = 0.35  # m, drawing only
SUSPENSION_LENGTH = 0.45  # m between wheel centre and body underside at static equilibrium, drawing only
FORCE_SCALE = 0.25 / 2500.0  # m of arrow per N


def road_for_drawing(road: Any, x: np.ndarray) -> np.ndarray:
    """Road heights at ``x`` for a drawing: a synthesized profile (ISO 8608) is drawn flat beyond its
    ends, where the physics never looks (drawing only; the road itself refuses such positions)."""
    x = np.asarray(x, dtype=float)
    if not hasattr(road, "x_end"):
        return np.asarray(road.height(x), dtype=float)
    inside = (x >= road.start) & (x <= road.x_end)
    z = np.zeros(x.shape)
    z[inside] = road.height(x[inside])
    return z


class SideView:
    """Draws frames of env 0 of a :class:`SuspensionCore` (``rgb_array`` or a ``human`` window)."""

    def __init__(self, core: SuspensionCore, mode: str, fps: float, size: tuple[int, int] = (640, 360)) -> None:
        import matplotlib

        if mode == "rgb_array":
            matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        self.plt = plt
        self.core = core
        self.mode = mode
        self.fps = fps
        dpi = 80
        self.fig = plt.figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
        self.ax = self.fig.add_axes((0, 0, 1, 1))
        self.ax.set_ylim(-0.5, 2.0)
        self.ax.set_aspect("equal")
        self.ax.axis("off")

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

    def _draw(self) -> None:
        from matplotlib.patches import Circle, FancyArrow, Polygon

        c, ax = self.core, self.ax
        # remove the previous frame's artists (cheaper than ax.clear(), which rebuilds the hidden axis)
        for artist in [*ax.lines, *ax.patches, *ax.collections, *ax.texts]:
            artist.remove()
        phys = c.phys[0]
        car = phys.model.car
        nb = len(car.body_dofs)
        z = c.z[0, : car.n_states]
        offsets = np.asarray([0.0] if not c.half else [0.0, -c.params[0].wheelbase])  # type: ignore[union-attr]
        t = (c.n_warm + int(c.k[0]) * c.K) * c.dt
        x_front = c.x0[0] + c.speed[0] * t
        span = (offsets.min() - 2.0, 3.0)
        xs = np.linspace(x_front + span[0], x_front + span[1], 300)
        h = road_for_drawing(c.roads[0], xs)
        ax.fill_between(xs - x_front, h, -1.0, color="0.6")
        ax.plot(xs - x_front, h, color="0.2", lw=1.5)
        sig = c.signals
        contact = np.atleast_1d(sig["contact"][0]) if "contact" in sig else np.ones(len(offsets), bool)
        force = np.atleast_1d(sig["actuator_force"][0]) if "actuator_force" in sig else np.zeros(len(offsets))
        body_pts = []
        for i, off in enumerate(offsets):
            zw = z[nb + i]
            wx, wy = off, WHEEL_RADIUS + zw
            ax.add_patch(Circle((wx, wy), WHEEL_RADIUS, color="black" if contact[i] else "red", zorder=3))
            ax.add_patch(Circle((wx, wy), WHEEL_RADIUS * 0.45, color="0.7", zorder=4))
            zb = float(np.dot(car.corners[i].body_point, z[:nb]))
            top = WHEEL_RADIUS + SUSPENSION_LENGTH + zb
            body_pts.append((wx, top))
            # spring (zigzag) on the left, damper on the right
            ys = np.linspace(wy, top, 19)
            zig = wx - 0.08 + 0.05 * ((np.arange(len(ys)) % 2) * 2 - 1)
            zig[[0, -1]] = wx - 0.08
            ax.plot(zig, ys, color="tab:blue", lw=1.5, zorder=2)
            mid = 0.5 * (wy + top)
            ax.plot([wx + 0.08, wx + 0.08], [wy, mid + 0.05], color="tab:green", lw=2, zorder=2)
            ax.add_patch(Polygon([(wx + 0.04, mid - 0.06), (wx + 0.12, mid - 0.06), (wx + 0.12, top), (wx + 0.04, top)],
                                 closed=True, fill=False, edgecolor="tab:green", lw=1.5, zorder=2))
            if abs(force[i]) > 1.0:
                length = float(force[i]) * FORCE_SCALE
                ax.add_patch(FancyArrow(wx + 0.22, mid, 0.0, length, width=0.03, head_width=0.09,
                                        head_length=min(0.06, abs(length)), color="tab:orange", zorder=5))
        # body: a box through the body points over the axles (pitch positive nose-down)
        if c.half:
            (x1, y1), (x2, y2) = body_pts
            ext = 0.6
            dx, dy = x1 - x2, y1 - y2
            u = np.array([dx, dy]) / np.hypot(dx, dy)
            a0, a1 = np.array([x2, y2]) - ext * u, np.array([x1, y1]) + ext * u
        else:
            (x1, y1), = body_pts
            a0, a1 = np.array([x1 - 0.6, y1]), np.array([x1 + 0.6, y1])
            u = np.array([1.0, 0.0])
        nrm = np.array([-u[1], u[0]])
        ax.add_patch(Polygon([a0, a1, a1 + BODY_HEIGHT * nrm, a0 + BODY_HEIGHT * nrm], closed=True,
                             color="tab:red", alpha=0.8, zorder=2))
        aw = float(sig["weighted_acceleration"][0]) if "weighted_acceleration" in sig else 0.0
        ax.text(0.02, 0.95, f"t = {t - c.n_warm * c.dt:6.2f} s   {3.6 * c.speed[0]:5.1f} km/h   a_w = {aw:+6.2f} m/s^2",
                transform=ax.transAxes, fontsize=11, family="monospace", va="top")
        ax.set_xlim(span[0], span[1])

