"""The description of a built vehicle: what every consumer reads instead of asking its kind.

A :class:`Vehicle` names the body degrees of freedom (``heave``, ``pitch``, ``roll``), the corners
(name, body position, axle, the road track the wheel runs on), the measurement points (the seat and
the corners), the ISO 2631-1 comfort channels (axis, weighting and the standard's multiplying factor)
and the static loads, and holds the :class:`~suspension_env.models.LinearModel`. Observation layouts,
reward terms, controllers, analysis, rendering, the CLI and the app derive everything from it, so a new
vehicle is a parameter class, its builder (:mod:`.build`), a preset and a registration line.

Comfort channels (ISO 2631-1:1997, 8.2 and Table 1, seated person, seat surface): the vertical
acceleration at the seat weighted by Wk with factor k = 1; each rotational body dof adds an angular
acceleration channel weighted by We, with the factors of the seat's rotational axes, pitch (ry)
0.40 m/rad and roll (rx) 0.63 m/rad. The factors convert angular acceleration (rad/s^2) to the
translational units of the vibration total value.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from .dofs import BODY_DOF_TABLE, BODY_DOFS
from .linear import Corner, LinearModel, point_row

#: ISO 2631-1 Table 1 (seat surface) for the rotational channels: dof -> (axis, factor in m/rad), from each
#: dof's ``comfort`` (:data:`~.dofs.BODY_DOF_TABLE`).
ROTATIONAL_CHANNELS: dict[str, tuple[str, float]] = {
    d.name: (d.comfort.axis, d.comfort.factor) for d in BODY_DOF_TABLE if d.comfort is not None
}


@dataclass(frozen=True)
class Point:
    """A point on the body: ``x`` forward of the centre of gravity, ``y`` to its left (m)."""

    name: str
    x: float  # m
    y: float = 0.0  # m


@dataclass(frozen=True)
class ComfortChannel:
    """One ISO 2631-1 comfort channel.

    Attributes
    ----------
    term : the reward term it feeds ("comfort" for the vertical seat channel, else the dof name)
    signal : "vertical" (acceleration of ``point``, m/s^2) or a rotational body dof ("pitch", "roll",
        angular acceleration in rad/s^2)
    point : the measurement point of a vertical channel ("seat"), None for a rotational one
    axis : ISO 2631-1 axis ("z", "ry", "rx")
    weighting : frequency weighting ("Wk", "We")
    factor : ISO 2631-1 multiplying factor k (1 for z; m/rad for rotations)
    """

    term: str
    signal: str
    point: str | None
    axis: str
    weighting: str
    factor: float


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A built vehicle: its linear model and what consumers need to know about it.

    Attributes
    ----------
    kind : the parameter class's vehicle name ("quarter_car", "half_car", "full_car"): for display
        and file names only; consumers read the fields below
    params : the parameter set it was built from
    model : the linear model (dofs, corners, matrices)
    seat : the comfort measurement point
    comfort : the comfort channels, vertical seat channel first
    """

    kind: str
    params: Any
    model: LinearModel
    seat: Point
    comfort: tuple[ComfortChannel, ...]

    # ---- degrees of freedom and corners ----------------------------------------------------------
    @property
    def dofs(self) -> tuple[str, ...]:
        """Body degrees of freedom, in state order."""
        return self.model.body_dofs

    @property
    def rotational_dofs(self) -> tuple[str, ...]:
        """Body dofs in radians (pitch, roll)."""
        return tuple(d for d in self.dofs if BODY_DOFS[d].rotational)

    def dof_index(self, dof: str) -> int:
        """Position of a body dof in the state (ValueError when the vehicle has no such dof)."""
        if dof not in self.dofs:
            raise ValueError(f"this {self.kind.replace('_', ' ')} has no {dof!r} dof; its dofs are {self.dofs}")
        return self.dofs.index(dof)

    @property
    def corners(self) -> tuple[Corner, ...]:
        return self.model.corners

    @property
    def n_corners(self) -> int:
        return self.model.n_corners

    @property
    def corner_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.corners)

    @property
    def suffixes(self) -> tuple[str, ...]:
        """Per-corner name suffixes of channels: ``""`` for a single corner, else ``"_<corner>"``."""
        return ("",) if self.n_corners == 1 else tuple(f"_{c.name}" for c in self.corners)

    @property
    def axles(self) -> tuple[str, ...]:
        """Axle names, front to rear, each once."""
        return tuple(dict.fromkeys(c.axle for c in sorted(self.corners, key=lambda c: -c.x)))

    @cached_property
    def tracks(self) -> tuple[str, ...]:
        """The road track of each corner ("center", "left", "right")."""
        return tuple(c.track for c in self.corners)

    @cached_property
    def wheel_offsets(self) -> np.ndarray:
        """Longitudinal position of each wheel relative to the leading axle, m (<= 0)."""
        x = np.array([c.x for c in self.corners])
        return x - x.max()

    @cached_property
    def wheelbase(self) -> float:
        """Distance between the leading and the trailing axle, m (0 for a single axle)."""
        return float(-self.wheel_offsets.min())

    @cached_property
    def track_width(self) -> float:
        """Distance between the left and the right road tracks, m: the mean track of the axles (both
        axles run on the same two tracks; 0 for a single-track vehicle)."""
        widths = []
        for axle in self.axles:
            ys = [c.y for c in self.corners if c.axle == axle]
            widths.append(max(ys) - min(ys))
        return float(np.mean(widths))

    @property
    def static_loads(self) -> np.ndarray:
        """Static tire force of each corner, N."""
        return self.model.static_loads

    @cached_property
    def points(self) -> dict[str, Point]:
        """Measurement points: the seat and every corner."""
        out = {"seat": self.seat}
        out.update({c.name: Point(c.name, c.x, c.y) for c in self.corners})
        return out

    # ---- signals ----------------------------------------------------------------------------------
    def point_row(self, x: float, y: float = 0.0) -> np.ndarray:
        """Coefficients over the body dofs giving the vertical motion of the body point (x, y)."""
        return point_row(self.dofs, x, y)

    def channel_row(self, channel: ComfortChannel) -> np.ndarray:
        """Coefficients over the body dofs' accelerations giving the channel's signal."""
        if channel.signal == "vertical":
            p = self.points[channel.point or "seat"]
            return self.point_row(p.x, p.y)
        row = np.zeros(len(self.dofs))
        row[self.dof_index(channel.signal)] = 1.0
        return row

    @cached_property
    def corner_rows(self) -> np.ndarray:
        """(n_c, n_body): body-point coefficients over each corner (the travel map's body part)."""
        return self.model.travel_map[:, : len(self.dofs)]


def comfort_channels(body_dofs: tuple[str, ...]) -> tuple[ComfortChannel, ...]:
    """The vertical seat channel (Wk, k = 1) plus the seat channel of each body dof that has one (pitch, roll:
    We, the dof's ``comfort``)."""
    out = [ComfortChannel("comfort", "vertical", "seat", "z", "Wk", 1.0)]
    for dof in body_dofs:
        seat = BODY_DOFS[dof].comfort
        if seat is not None:
            out.append(ComfortChannel(dof, dof, None, seat.axis, seat.weighting, seat.factor))
    return tuple(out)


def seat_point(model: LinearModel, seat: Any, kind: str) -> Point:
    """The seat as a :class:`Point`, checked to lie within the corners' footprint.

    ``seat`` is ``x`` (m ahead of the CG, on the centre line) or ``(x, y)``. One rule for every
    vehicle: ``x`` between the trailing and the leading axle, ``y`` between the right and the left
    wheels (so the quarter car's seat is its corner, 0).
    """
    from ..validation import check_real, check_sequence

    if isinstance(seat, (list, tuple, np.ndarray)):
        if len(seat) != 2:  # one item read as (x, 0) would be a silent y on a two-track car
            raise ValueError(f"seat must be x (a number, m ahead of the CG) or (x, y) (m ahead, m left of the CG), "
                             f"got {len(seat)} items: {seat!r}")
        xy = check_sequence("seat", seat, length=(2, 2))
        x = check_real("seat[0]", xy[0])
        y = check_real("seat[1]", xy[1])
    else:
        x, y = check_real("seat", seat), 0.0
    xs = [c.x for c in model.corners]
    ys = [c.y for c in model.corners]
    lo_x, hi_x, lo_y, hi_y = min(xs), max(xs), min(ys), max(ys)
    tol = 1e-12
    if not (lo_x - tol <= x <= hi_x + tol and lo_y - tol <= y <= hi_y + tol):
        raise ValueError(
            f"seat must lie within the {kind.replace('_', ' ')}'s corners: x (m ahead of the CG) in "
            f"[{lo_x:g}, {hi_x:g}] and y (m left of the CG) in [{lo_y:g}, {hi_y:g}], got ({x:g}, {y:g})"
        )
    return Point("seat", float(x), float(y))
