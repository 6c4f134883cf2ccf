"""Passive (or prescribed-force) simulation over a road, and the summary metrics of a run."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from .. import iso2631
from ..models import ContactMode, HalfCarParams, Stepper, VehicleParams, build_model, wheel_offsets
from ..roads import Road
from .step_response import step_response


def _check_positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Time series of one run; arrays are indexed by sample (and corner where it applies).

    Corner order: the quarter car has one corner; the half car ``(front, rear)``. The body point is
    ``point`` metres ahead of the centre of gravity (half car; 0 = CG; the quarter car's body is a
    point mass).
    """

    params: VehicleParams
    road: Road
    speed: float  # m/s
    dt: float  # s
    contact: ContactMode
    point: float  # m ahead of the CG
    t: np.ndarray  # (T,) s
    x: np.ndarray  # (T, n) model states
    xdot: np.ndarray  # (T, n) state derivatives
    zr: np.ndarray  # (T, nc) road height under each wheel, m
    dzr: np.ndarray  # (T, nc) road vertical velocity under each wheel (step slope), m/s
    pattern: np.ndarray  # (T,) contact pattern
    tire_force: np.ndarray  # (T, nc) total tire force, N

    @property
    def n_body(self) -> int:
        return 2 if isinstance(self.params, HalfCarParams) else 1

    @property
    def _n_dof(self) -> int:
        return self.x.shape[1] // 2

    def _at_point(self, block: np.ndarray) -> np.ndarray:
        return block[:, 0] - self.point * block[:, 1] if self.n_body == 2 else block[:, 0]

    @cached_property
    def body_displacement(self) -> np.ndarray:
        """Vertical displacement of the body point from equilibrium, m."""
        return self._at_point(self.x[:, : self.n_body])

    @cached_property
    def body_velocity(self) -> np.ndarray:
        return self._at_point(self.x[:, self._n_dof : self._n_dof + self.n_body])

    @cached_property
    def body_acceleration(self) -> np.ndarray:
        """Vertical acceleration of the body point, m/s^2."""
        return self._at_point(self.xdot[:, self._n_dof : self._n_dof + self.n_body])

    @cached_property
    def pitch(self) -> np.ndarray:
        """Pitch angle, rad, positive nose-down (half car only)."""
        self._need_half_car("pitch")
        return self.x[:, 1]

    @cached_property
    def pitch_rate(self) -> np.ndarray:
        self._need_half_car("pitch_rate")
        return self.x[:, self._n_dof + 1]

    @cached_property
    def pitch_acceleration(self) -> np.ndarray:
        self._need_half_car("pitch_acceleration")
        return self.xdot[:, self._n_dof + 1]

    def _need_half_car(self, what: str) -> None:
        if self.n_body != 2:
            raise AttributeError(f"{what} exists for the half car only")

    @cached_property
    def wheel_displacement(self) -> np.ndarray:
        """(T, nc) wheel displacement, m."""
        return self.x[:, self.n_body : self._n_dof]

    @cached_property
    def wheel_velocity(self) -> np.ndarray:
        return self.x[:, self._n_dof + self.n_body :]

    @cached_property
    def wheel_acceleration(self) -> np.ndarray:
        """(T, nc) wheel acceleration, m/s^2."""
        return self.xdot[:, self._n_dof + self.n_body :]

    @cached_property
    def travel(self) -> np.ndarray:
        """(T, nc) suspension travel, m (extension positive)."""
        return build_model(self.params).travel(self.x)

    @cached_property
    def contact_flags(self) -> np.ndarray:
        """(T, nc) True where the tire touches the road."""
        return ((self.pattern[:, None] >> np.arange(self.zr.shape[1])) & 1).astype(bool)

    def metrics(self, weighting: str = "Wk", settle: float = 0.0) -> dict[str, Any]:
        """Summary of the run (SI units), measured from ``settle`` (s) on.

        ``settle`` discards the start of the run (a warm-up, a transient) for every run metric: the
        comfort values (weighted RMS, MTVV, VDV, the weighting filter runs over the whole run so that
        its state has settled), peaks, travel, tire forces and time airborne. Step-response entries
        (overshoot, settling time, response type) describe the vehicle's body response to a road step
        under every wheel, computed with :func:`step_response`.
        """
        if isinstance(settle, bool) or not isinstance(settle, (int, float)) or not math.isfinite(settle) \
                or not 0 <= settle < self.t[-1]:
            raise ValueError(f"settle must be a time in s within the run [0, {self.t[-1]:g}), got {settle!r}")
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
        if self.n_body == 2:
            out["peak_pitch_acceleration"] = float(np.max(np.abs(self.pitch_acceleration[keep])))
            out["max_pitch"] = float(np.max(np.abs(self.pitch[keep])))
        return out

    @cached_property
    def static_loads(self) -> np.ndarray:
        """(nc,) static tire loads, N."""
        return build_model(self.params).static_loads

    def to_columns(self) -> dict[str, np.ndarray]:
        """Named time series (for CSV export)."""
        cols: dict[str, np.ndarray] = {
            "t_s": self.t,
            "body_displacement_m": self.body_displacement,
            "body_velocity_m_s": self.body_velocity,
            "body_acceleration_m_s2": self.body_acceleration,
        }
        if self.n_body == 2:
            cols["pitch_rad"] = self.pitch
            cols["pitch_rate_rad_s"] = self.pitch_rate
            cols["pitch_acceleration_rad_s2"] = self.pitch_acceleration
        names = ("front", "rear") if self.n_body == 2 else ("wheel",)
        for i, n in enumerate(names):
            cols[f"road_{n}_m"] = self.zr[:, i]
            cols[f"wheel_{n}_displacement_m"] = self.wheel_displacement[:, i]
            cols[f"wheel_{n}_acceleration_m_s2"] = self.wheel_acceleration[:, i]
            cols[f"travel_{n}_m"] = self.travel[:, i]
            cols[f"tire_force_{n}_N"] = self.tire_force[:, i]
            cols[f"contact_{n}"] = self.contact_flags[:, i].astype(float)
        return cols


def simulate(
    params: VehicleParams,
    road: Road,
    speed: float,
    duration: float,
    dt: float = 1e-3,
    contact: ContactMode = "one_sided",
    x_start: float = 0.0,
    point: float = 0.0,
) -> SimulationResult:
    """Simulate the passive vehicle driving over ``road`` at constant ``speed``.

    Parameters
    ----------
    params : vehicle parameters
    road : spatial road profile
    speed : forward speed, m/s (> 0)
    duration : simulated time, s (> 0)
    dt : physics step, s
    contact : ``"one_sided"`` (tires can lift off) or ``"linear"``
    x_start : position of the leading wheel at t = 0, m (a half car's rear wheel is a wheelbase behind)
    point : half car only: the body point reported as "body", metres ahead of the CG (a seat position)

    The vehicle starts at rest in static equilibrium with the road under its wheels.
    """
    speed = _check_positive("speed", speed)
    duration = _check_positive("duration", duration)
    dt = _check_positive("dt", dt)
    if not isinstance(road, Road):
        raise ValueError(f"road must be a suspension_env.roads.Road, got {type(road).__name__}")
    if isinstance(point, bool) or not isinstance(point, (int, float)) or not math.isfinite(point):
        raise ValueError(f"point must be a finite distance ahead of the CG in m, got {point!r}")
    if point and not isinstance(params, HalfCarParams):
        raise ValueError("point applies to the half car only (the quarter-car body is a point mass)")
    if isinstance(x_start, bool) or not isinstance(x_start, (int, float)) or not math.isfinite(x_start):
        raise ValueError(f"x_start must be a finite position in m, got {x_start!r}")
    stepper = Stepper(params, dt=dt, contact=contact)
    n = int(round(duration / dt))
    t = np.arange(n + 1) * dt
    offsets = np.asarray(wheel_offsets(params))
    zr = road.height(x_start + speed * t[:, None] + offsets)  # (T, nc)
    dzr = np.vstack([np.zeros((1, zr.shape[1])), np.diff(zr, axis=0) / dt])
    model = stepper.model
    x = np.empty((n + 1, model.n_states))
    pat = np.empty(n + 1, dtype=np.int64)
    x[0] = model.static_state(zr[0])
    pat[0] = stepper.pattern(x[:1], zr[:1], dzr[:1])[0]
    xk, pk = x[:1], pat[:1]
    for k in range(n):
        xk, pk = stepper.step(xk, pk, zr[k : k + 1], zr[k + 1 : k + 2])
        x[k + 1], pat[k + 1] = xk[0], pk[0]
    if not np.all(np.isfinite(x)):
        raise FloatingPointError(f"simulation produced non-finite states for {params!r}")
    zeros = np.zeros_like(zr)
    xdot = stepper.derivative(x, pat, zeros, zr, dzr)
    ft = stepper.tire_forces(x, pat, zr, dzr)
    return SimulationResult(
        params=params, road=road, speed=speed, dt=dt, contact=contact, point=float(point),
        t=t, x=x, xdot=xdot, zr=zr, dzr=dzr, pattern=pat, tire_force=ft,
    )
