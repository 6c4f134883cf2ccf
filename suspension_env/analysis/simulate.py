"""Passive (or prescribed-force) simulation over a road, and the summary metrics of a run.

Everything vehicle-specific is read from the vehicle's description
(:func:`~suspension_env.models.describe`): the body dofs by name, the corners with their positions
and road tracks, the body point. Each wheel samples the road of its own track (a plain
:class:`~suspension_env.roads.Road` is the same under every wheel; a
:class:`~suspension_env.roads.RoadPair` gives the left and right tracks) at its own position: a
trailing wheel is ``wheelbase`` behind the leading one.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from .. import iso2631
from ..models import BODY_DOF_TABLE, ContactMode, Point, Stepper, Vehicle, VehicleParams, build_model
from ..roads import Road, RoadPair, wheel_heights
from ..validation import check_memory, check_real, check_speed
from ._common import check_road, positive, vehicle_at
from .step_response import step_response

#: the body dofs as attributes of :class:`SimulationResult`: name -> (dof, reader): ``heave`` (m),
#: ``heave_velocity``, ``heave_acceleration``, ``pitch`` (rad, positive nose-down), ``pitch_rate``,
#: ``pitch_acceleration``, ``roll`` (rad, positive right side down), ``roll_rate``, ``roll_acceleration``; one set
#: per dof of :data:`~suspension_env.models.dofs.BODY_DOF_TABLE`
DOF_ATTRIBUTES: dict[str, tuple[str, str]] = {
    name: (d.name, reader)
    for d in BODY_DOF_TABLE
    for name, reader in ((d.name, "dof"), (f"{d.name}_{d.rate_word}", "dof_rate"),
                         (f"{d.name}_acceleration", "dof_acceleration"))
}


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Time series of one run; arrays are indexed by sample (and corner where it applies).

    Corners are in the order of ``vehicle.corners`` (names in :attr:`corner_names`: ``corner`` for
    the quarter car, ``front, rear`` for the half car, ``front_left, front_right, rear_left,
    rear_right`` for the full car). The body point reported as "body" is ``vehicle.seat``
    (:attr:`point`), at ``x`` m ahead of and ``y`` m left of the centre of gravity. Body dofs are
    read by name (:meth:`dof`) or as attributes (:data:`DOF_ATTRIBUTES`, one set per dof of the dof table:
    ``heave``, ``heave_velocity``, ``heave_acceleration``, ``pitch``, ``pitch_rate``, ``pitch_acceleration``, ...,
    in m, rad and their rates); a dof the vehicle does not have raises an AttributeError saying so.

    Attributes
    ----------
    params : vehicle parameters
    vehicle : the description of ``params`` with the body point as its seat
    road : the road (a Road, or a RoadPair of left and right tracks)
    speed : forward speed, m/s
    dt : physics step, s
    contact : tire contact model
    t : (T,) sample times, s
    x : (T, n) model states (body dofs, wheel dofs, then their rates; SI, from static equilibrium)
    xdot : (T, n) state derivatives
    zr : (T, n_c) road height under each wheel, m
    dzr : (T, n_c) road vertical velocity under each wheel (step slope), m/s
    pattern : (T,) contact pattern (bit i set: corner i touches the road)
    tire_force : (T, n_c) total tire force, N
    """

    params: VehicleParams
    vehicle: Vehicle
    road: Road | RoadPair
    speed: float  # m/s
    dt: float  # s
    contact: ContactMode
    t: np.ndarray  # (T,) s
    x: np.ndarray  # (T, n) model states
    xdot: np.ndarray  # (T, n) state derivatives
    zr: np.ndarray  # (T, nc) road height under each wheel, m
    dzr: np.ndarray  # (T, nc) road vertical velocity under each wheel (step slope), m/s
    pattern: np.ndarray  # (T,) contact pattern
    tire_force: np.ndarray  # (T, nc) total tire force, N

    # ---- layout -----------------------------------------------------------------------------------
    @property
    def point(self) -> Point:
        """The body point reported as "body" (x m ahead of, y m left of the CG)."""
        return self.vehicle.seat

    @property
    def dofs(self) -> tuple[str, ...]:
        """Body degrees of freedom, in state order."""
        return self.vehicle.dofs

    @property
    def corner_names(self) -> tuple[str, ...]:
        return self.vehicle.corner_names

    @property
    def n_body(self) -> int:
        """Number of body dofs."""
        return len(self.vehicle.dofs)

    @property
    def _n_dof(self) -> int:
        return self.x.shape[1] // 2

    # ---- body dofs by name ------------------------------------------------------------------------
    def dof(self, name: str) -> np.ndarray:
        """(T,) displacement of body dof ``name`` (m for heave, rad for pitch and roll).

        Raises
        ------
        ValueError
            If the vehicle has no such dof (the message lists its dofs).
        """
        return self.x[:, self.vehicle.dof_index(name)]

    def dof_rate(self, name: str) -> np.ndarray:
        """(T,) rate of body dof ``name`` (m/s or rad/s)."""
        return self.x[:, self._n_dof + self.vehicle.dof_index(name)]

    def dof_acceleration(self, name: str) -> np.ndarray:
        """(T,) acceleration of body dof ``name`` (m/s^2 or rad/s^2)."""
        return self.xdot[:, self._n_dof + self.vehicle.dof_index(name)]

    def _named(self, name: str, which: str) -> np.ndarray:
        try:
            return getattr(self, which)(name)
        except ValueError as exc:  # an attribute the vehicle does not have
            raise AttributeError(str(exc)) from None

    def __getattr__(self, name: str) -> np.ndarray:
        """A body dof as an attribute, for each dof of the dof table (:data:`DOF_ATTRIBUTES`): ``<dof>``,
        its rate (``<dof>_rate`` for an angle, ``<dof>_velocity`` for a displacement) and ``<dof>_acceleration``;
        an AttributeError saying so for a dof the vehicle does not have."""
        read = DOF_ATTRIBUTES.get(name)
        if read is None:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        return self._named(*read)

    def __dir__(self) -> list[str]:
        dofs = self.vehicle.dofs
        return sorted({*super().__dir__(), *(name for name, (d, _) in DOF_ATTRIBUTES.items() if d in dofs)})

    # ---- the body point ---------------------------------------------------------------------------
    @cached_property
    def _point_row(self) -> np.ndarray:
        return self.vehicle.point_row(self.point.x, self.point.y)

    @cached_property
    def body_displacement(self) -> np.ndarray:
        """Vertical displacement of the body point from equilibrium, m."""
        return self.x[:, : self.n_body] @ self._point_row

    @cached_property
    def body_velocity(self) -> np.ndarray:
        """Vertical velocity of the body point, m/s."""
        return self.x[:, self._n_dof : self._n_dof + self.n_body] @ self._point_row

    @cached_property
    def body_acceleration(self) -> np.ndarray:
        """Vertical acceleration of the body point, m/s^2."""
        return self.xdot[:, self._n_dof : self._n_dof + self.n_body] @ self._point_row

    # ---- corners ----------------------------------------------------------------------------------
    @cached_property
    def wheel_displacement(self) -> np.ndarray:
        """(T, nc) wheel displacement, m."""
        return self.x[:, self.n_body : self._n_dof]

    @cached_property
    def wheel_velocity(self) -> np.ndarray:
        """(T, nc) wheel velocity, m/s."""
        return self.x[:, self._n_dof + self.n_body :]

    @cached_property
    def wheel_acceleration(self) -> np.ndarray:
        """(T, nc) wheel acceleration, m/s^2."""
        return self.xdot[:, self._n_dof + self.n_body :]

    @cached_property
    def travel(self) -> np.ndarray:
        """(T, nc) suspension travel, m (extension positive)."""
        return self.vehicle.model.travel(self.x)

    @cached_property
    def contact_flags(self) -> np.ndarray:
        """(T, nc) True where the tire touches the road."""
        return ((self.pattern[:, None] >> np.arange(self.zr.shape[1])) & 1).astype(bool)

    @cached_property
    def static_loads(self) -> np.ndarray:
        """(nc,) static tire loads, N."""
        return self.vehicle.static_loads

    # ---- summaries --------------------------------------------------------------------------------
    def metrics(self, weighting: str = "Wk", settle: float = 0.0) -> dict[str, Any]:
        """Summary of the run (SI units), measured from ``settle`` (s) on.

        ``settle`` discards the start of the run (a warm-up, a transient) for every run metric: the
        comfort values (weighted RMS, MTVV, VDV, the weighting filter runs over the whole run so that
        its state has settled), peaks, travel, tire forces and time airborne. Per-corner entries are
        lists in corner order. Each rotational body dof ``d`` (pitch, roll) adds ``max_d`` (rad),
        ``max_d_rate`` (rad/s) and ``peak_d_acceleration`` (rad/s^2). Step-response entries
        (overshoot, settling time, response type) describe the vehicle's body response to a road step
        under every wheel, computed with :func:`step_response`.
        """
        check_real("settle", settle, 0.0, float(self.t[-1]), open_max=True,
                   allowed=f"a time in s within the run [0, {self.t[-1]:g})")
        fs = 1.0 / self.dt
        keep = self.t >= settle
        a = self.body_acceleration
        aw_series = iso2631.weight(a, fs, weighting)[keep]
        aw = float(np.sqrt(np.mean(aw_series**2)))
        static = self.static_loads
        step = step_response(self.params)
        a, travel, force, contact = a[keep], self.travel[keep], self.tire_force[keep], self.contact_flags[keep]
        out: dict[str, Any] = {
            "peak_body_acceleration": float(np.max(np.abs(a))),
            "rms_body_acceleration": float(np.sqrt(np.mean(a**2))),
            "weighted_rms": aw,
            "weighting": weighting,
            "comfort": list(iso2631.comfort_reactions(aw)),
            "mtvv": float(iso2631.mtvv(aw_series, fs, weighting=None)),
            "vdv": float(iso2631.vdv(aw_series, fs, weighting=None)),
            "max_compression": (-travel.min(axis=0)).clip(min=0).tolist(),
            "max_extension": travel.max(axis=0).clip(min=0).tolist(),
            "max_stroke": float(np.max(np.abs(travel))),
            "min_tire_force": force.min(axis=0).tolist(),
            "max_tire_force": force.max(axis=0).tolist(),
            "peak_dynamic_tire_force": np.max(np.abs(force - static), axis=0).tolist(),
            "time_airborne": ((~contact).sum(axis=0) * self.dt).tolist(),
            "overshoot": step.overshoot,
            "settling_time": step.settling_time,
            "response_type": step.response_type,
        }
        for d in self.vehicle.rotational_dofs:
            out[f"peak_{d}_acceleration"] = float(np.max(np.abs(self.dof_acceleration(d)[keep])))
            out[f"max_{d}"] = float(np.max(np.abs(self.dof(d)[keep])))
            out[f"max_{d}_rate"] = float(np.max(np.abs(self.dof_rate(d)[keep])))
        return out

    def to_columns(self) -> dict[str, np.ndarray]:
        """Named time series in SI units (for CSV export); per-corner columns carry the corner's
        suffix (none for a single corner, else ``_<corner name>``)."""
        cols: dict[str, np.ndarray] = {
            "t_s": self.t,
            "body_displacement_m": self.body_displacement,
            "body_velocity_m_s": self.body_velocity,
            "body_acceleration_m_s2": self.body_acceleration,
        }
        for d in self.vehicle.rotational_dofs:
            cols[f"{d}_rad"] = self.dof(d)
            cols[f"{d}_rate_rad_s"] = self.dof_rate(d)
            cols[f"{d}_acceleration_rad_s2"] = self.dof_acceleration(d)
        for i, sfx in enumerate(self.vehicle.suffixes):
            cols[f"road{sfx}_m"] = self.zr[:, i]
            cols[f"wheel_displacement{sfx}_m"] = self.wheel_displacement[:, i]
            cols[f"wheel_acceleration{sfx}_m_s2"] = self.wheel_acceleration[:, i]
            cols[f"travel{sfx}_m"] = self.travel[:, i]
            cols[f"tire_force{sfx}_N"] = self.tire_force[:, i]
            cols[f"contact{sfx}"] = self.contact_flags[:, i].astype(float)
        return cols


def simulation_values(params: VehicleParams) -> int:
    """float64 values per sample at the peak of :func:`simulate`: the kept states and their derivatives
    (``n_states`` each), road height, road rate and tire force per corner, time and contact pattern
    (``2 n_states + 3 n_c + 2``), plus the temporaries of the final derivative (``3 n_states + 4 n_c + 1``);
    measured with ``tracemalloc``: 30 for the quarter car, 56 the half car, 100 the full car."""
    model = build_model(params)
    return 5 * model.n_states + 7 * model.n_corners + 3


def check_simulation_size(params: VehicleParams, duration: float, dt: float, what: str = "duration / dt",
                          remedy: str = "shorten duration or raise dt") -> int:
    """The samples of a run of ``duration`` (s) at ``dt`` (s); ``ValueError`` before anything is allocated
    when its arrays would exceed ``validation.MAX_BYTES`` (``what`` names the two in the message)."""
    n = duration / dt + 1.0
    check_memory([(what, n, "samples", simulation_values(params))], remedy=remedy)
    return int(round(duration / dt))


def simulate(
    params: VehicleParams,
    road: Road | RoadPair,
    speed: float,
    duration: float,
    dt: float = 1e-3,
    contact: ContactMode = "one_sided",
    x_start: float = 0.0,
    point: float | tuple[float, float] = 0.0,
) -> SimulationResult:
    """Simulate the passive vehicle driving over ``road`` at constant ``speed``.

    Parameters
    ----------
    params : vehicle parameters
    road : spatial road profile: a :class:`~suspension_env.roads.Road` (the same under every wheel)
        or a :class:`~suspension_env.roads.RoadPair` (left and right tracks; a single-track vehicle
        reads the left one)
    speed : forward speed, m/s (> 0)
    duration : simulated time, s (> 0)
    dt : physics step, s
    contact : ``"one_sided"`` (tires can lift off) or ``"linear"``
    x_start : position of the leading wheel at t = 0, m (every other wheel is its
        ``vehicle.wheel_offsets`` behind)
    point : the body point reported as "body" (a seat position): ``x`` m ahead of the CG, or
        ``(x, y)`` with ``y`` m to its left; it must lie within the wheels' footprint (the rule the
        env applies to its seat), so the quarter car's only point is 0

    Returns
    -------
    SimulationResult

    Raises
    ------
    TypeError
        If ``road`` is not a Road or RoadPair, or a number is not a number.
    ValueError
        For a non-positive ``speed``, ``duration`` or ``dt``, a ``speed`` above ``validation.MAX_SPEED``, a
        ``duration / dt`` whose arrays would exceed ``validation.MAX_BYTES``
        (:func:`check_simulation_size`), or a ``point`` outside the footprint.

    The vehicle starts at rest in static equilibrium with the road under its wheels.
    """
    speed = check_speed("speed", speed)
    duration = positive("duration", duration, "s")
    dt = positive("dt", dt, "s")
    road = check_road(road)
    x_start = check_real("x_start", x_start)
    vehicle = vehicle_at(params, point)
    n = check_simulation_size(params, duration, dt)
    stepper = Stepper(params, dt=dt, contact=contact)
    t = np.arange(n + 1) * dt
    zr = wheel_heights(road, vehicle.tracks, x_start + speed * t[:, None] + vehicle.wheel_offsets)  # (T, nc)
    dzr = np.vstack([np.zeros((1, zr.shape[1])), np.diff(zr, axis=0) / dt])
    model = stepper.model
    x = np.empty((n + 1, model.n_states))
    pat = np.empty(n + 1, dtype=np.int64)
    x[0] = model.static_state(zr[0])
    pat[0] = stepper.pattern(x[:1], zr[:1], dzr[:1])[0]
    Z, P = stepper.steps(x[:1], pat[:1], zr[None])  # the whole run in one compiled call
    x[1:], pat[1:] = Z[0], P[0]
    del Z, P  # before the derivative's temporaries: the peak stays that of simulation_values
    if not np.all(np.isfinite(x)):
        raise FloatingPointError(f"simulation produced non-finite states for {params!r}")
    zeros = np.zeros_like(zr)
    xdot = stepper.derivative(x, pat, zeros, zr, dzr)
    ft = stepper.tire_forces(x, pat, zr, dzr)
    return SimulationResult(
        params=params, vehicle=vehicle, road=road, speed=speed, dt=dt, contact=contact,
        t=t, x=x, xdot=xdot, zr=zr, dzr=dzr, pattern=pat, tire_force=ft,
    )
