"""Vehicle parameter sets: frozen dataclasses in SI units, validated on construction.

Sign conventions (used everywhere in the package)
-------------------------------------------------
* Vertical coordinates are measured from static equilibrium, **up positive**.
* Suspension travel ``s = z_body_point - z_wheel``: positive in extension (rebound), negative in
  compression (bump).
* Half-car pitch ``theta`` is **positive nose-down**: the body point over the front axle is
  ``zs - lf*theta``, over the rear axle ``zs + lr*theta``, and at a point ``x`` ahead of the centre of
  gravity ``zs - x*theta``.
* Full-car roll ``phi`` is **positive right side down**: with ``y`` measured to the left of the
  centre of gravity, the body point at ``(x, y)`` is at ``zs - x*theta + y*phi`` (the left side rises).
* Corner positions: ``x`` forward of the CG, ``y`` to the left of it (m); the front axle is at
  ``x = lf``, the rear at ``x = -lr``; the left wheels at ``y = +t/2``, the right at ``y = -t/2``.
* The actuator force acts between body and wheel; positive pushes them apart (body up, wheel down).
* Anti-roll bar of an axle (rate ``karb``, N/m at the wheel): a restoring force ``karb * (s_left -
  s_right)`` compresses the left corner and extends the right one by the same amount, so it acts only
  when the two sides' travels differ (roll, or one-sided road inputs); equivalently a roll stiffness
  ``karb * t^2`` (N*m/rad) for an axle of track ``t``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from .exact import bump_stop_forces, damper_forces

G = 9.80665  # standard gravity, m/s^2


def _check_finite(name: str, value: float) -> None:
    if not isinstance(value, (int, float, np.floating, np.integer)) or isinstance(value, bool):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    if not math.isfinite(float(value)):
        raise ValueError(f"{name} must be finite, got {value!r}")


def _check_positive(name: str, value: float) -> None:
    _check_finite(name, value)
    if value <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")


def _check_non_negative(name: str, value: float) -> None:
    _check_finite(name, value)
    if value < 0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")


@dataclass(frozen=True)
class DamperCurve:
    """Piecewise-linear damper force-velocity curve with separate bump and rebound branches.

    The damper force ``F_d(v)`` (N) resists the suspension extension rate ``v = ds/dt`` (m/s):
    the force on the body is ``-F_d(v)``. ``rebound`` holds points ``(v, F)`` with ``v > 0, F > 0``
    (extension), ``bump`` holds points ``(v, F)`` with ``v > 0, F > 0`` for the compression branch
    given as magnitudes (compression speed and resisting force). The curve passes through the origin,
    is interpolated linearly between points and extrapolated with the slope of the last segment.
    Each branch must be strictly increasing in velocity and non-decreasing in force (a damper only
    dissipates).

    Parameters
    ----------
    bump : tuple of (velocity m/s, force N)
    rebound : tuple of (velocity m/s, force N)
    """

    bump: tuple[tuple[float, float], ...]
    rebound: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        for branch_name in ("bump", "rebound"):
            pts = getattr(self, branch_name)
            try:
                arr = np.asarray(pts, dtype=float)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"damper.{branch_name} must be a list of (velocity, force) pairs") from exc
            if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 1:
                raise ValueError(
                    f"damper.{branch_name} must be a non-empty list of (velocity, force) pairs, got {pts!r}"
                )
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"damper.{branch_name} must be finite, got {pts!r}")
            if np.any(arr <= 0):
                raise ValueError(
                    f"damper.{branch_name}: velocities and forces must be > 0 (magnitudes), got {pts!r}"
                )
            v = np.concatenate([[0.0], arr[:, 0]])
            f = np.concatenate([[0.0], arr[:, 1]])
            if np.any(np.diff(v) <= 0) or np.any(np.diff(f) < 0):
                raise ValueError(
                    f"damper.{branch_name}: velocities must increase strictly and forces must not "
                    f"decrease, got {pts!r}"
                )
            object.__setattr__(self, branch_name, tuple((float(a), float(b)) for a, b in arr))

    @classmethod
    def linear(cls, c: float) -> DamperCurve:
        """A linear damper ``F = c*v`` (N*s/m) written as a curve."""
        _check_positive("c", c)
        return cls(bump=((1.0, float(c)),), rebound=((1.0, float(c)),))

    def force(self, v: np.ndarray) -> np.ndarray:
        """Damper force ``F_d(v)`` (N) resisting extension rate ``v`` (m/s), vectorized (the compiled law
        :func:`suspension_env.models.exact.damper_force`, which the exact physics steps use)."""
        v = np.asarray(v, dtype=float)
        vt, ft, nt = self.tables()
        return damper_forces(np.ascontiguousarray(v).reshape(-1), vt[None], ft[None], nt[None]).reshape(v.shape)

    def tables(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The curve as the compiled law reads it: velocities and forces ``(2, m)`` (row 0 rebound, row 1
        bump, each from ``(0, 0)``, zero-padded to the longer branch) and the point counts ``(2,)``."""
        m = 1 + max(len(self.rebound), len(self.bump))
        v, f = np.zeros((2, m)), np.zeros((2, m))
        n = np.zeros(2, dtype=np.int64)
        for row, pts in enumerate((self.rebound, self.bump)):
            n[row] = 1 + len(pts)
            v[row, 1 : n[row]] = [p[0] for p in pts]
            f[row, 1 : n[row]] = [p[1] for p in pts]
        return v, f, n


@dataclass(frozen=True)
class BumpStops:
    """Suspension travel limits with linear elastic bump stops.

    When the travel ``s`` exceeds ``extension`` (m, > 0) or goes below ``-compression`` (m, > 0) a
    spring of ``stiffness`` (N/m) acts on the excess, pushing the travel back inside the limits.
    Contact with a stop is reported as a constraint violation by the consumers.
    """

    compression: float  # m, available bump travel from static equilibrium (> 0)
    extension: float  # m, available rebound travel from static equilibrium (> 0)
    stiffness: float  # N/m, bump-stop rate

    def __post_init__(self) -> None:
        for f in fields(self):
            _check_positive(f"bump_stops.{f.name}", getattr(self, f.name))

    def force(self, s: np.ndarray) -> np.ndarray:
        """Bump-stop force (N, positive = pushes body and wheel apart) at travel ``s`` (m)."""
        s = np.asarray(s, dtype=float)
        out = bump_stop_forces(np.ascontiguousarray(s).reshape(-1), float(self.compression), float(self.extension),
                               float(self.stiffness))
        return out.reshape(s.shape)


def _validate(obj: Any, positive: tuple[str, ...], non_negative: tuple[str, ...]) -> None:
    """The checks of a vehicle parameter class: numbers, and the damper curves and bump stops of every
    ``damper*`` / ``bump_stops*`` field coerced from mappings."""
    for name in positive:
        _check_positive(name, getattr(obj, name))
    for name in non_negative:
        _check_non_negative(name, getattr(obj, name))
    for f in fields(obj):
        if f.name.startswith("damper"):
            object.__setattr__(obj, f.name, _coerce_damper(getattr(obj, f.name), f.name))
        elif f.name.startswith("bump_stops"):
            object.__setattr__(obj, f.name, _coerce_stops(getattr(obj, f.name), f.name))


def _coerce_damper(value: Any, name: str) -> DamperCurve | None:
    if value is None or isinstance(value, DamperCurve):
        return value
    if isinstance(value, dict):
        unknown = set(value) - {"bump", "rebound"}
        if unknown:
            raise ValueError(f"{name}: unknown key(s) {sorted(unknown)}; allowed: bump, rebound")
        try:
            return DamperCurve(bump=tuple(map(tuple, value["bump"])), rebound=tuple(map(tuple, value["rebound"])))
        except KeyError as exc:
            raise ValueError(f"{name} needs both 'bump' and 'rebound' branches") from exc
    raise ValueError(f"{name} must be a DamperCurve, a mapping with bump/rebound, or None; got {value!r}")


def _coerce_stops(value: Any, name: str) -> BumpStops | None:
    if value is None or isinstance(value, BumpStops):
        return value
    if isinstance(value, dict):
        allowed = {"compression", "extension", "stiffness"}
        unknown = set(value) - allowed
        if unknown:
            raise ValueError(f"{name}: unknown key(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
        missing = allowed - set(value)
        if missing:
            raise ValueError(f"{name}: missing key(s) {sorted(missing)}")
        return BumpStops(**value)
    raise ValueError(f"{name} must be a BumpStops, a mapping, or None; got {value!r}")


@dataclass(frozen=True)
class QuarterCarParams:
    """Quarter-car (2-DOF) parameters: one corner of the vehicle.

    Attributes
    ----------
    ms : sprung (body) mass of the corner, kg
    mu : unsprung (wheel) mass, kg
    ks : suspension spring rate, N/m
    kt : tire vertical stiffness, N/m
    cs : suspension damping coefficient, N*s/m (the linear value; see ``damper``)
    ct : tire damping coefficient, N*s/m
    damper : optional non-linear damper curve replacing ``cs`` in the force law
    bump_stops : optional travel limits with bump stops
    g : gravitational acceleration, m/s^2 (sets the static tire load)
    """

    ms: float  # kg
    mu: float  # kg
    ks: float  # N/m
    kt: float  # N/m
    cs: float  # N*s/m
    ct: float = 0.0  # N*s/m
    damper: DamperCurve | None = None
    bump_stops: BumpStops | None = None
    g: float = G  # m/s^2

    def __post_init__(self) -> None:
        _validate(self, ("ms", "mu", "ks", "kt", "g"), ("cs", "ct"))

    @classmethod
    def from_damping_ratio(cls, ms: float, mu: float, ks: float, kt: float, zeta: float, **kw: Any) -> QuarterCarParams:
        """Build with ``cs = 2*zeta*sqrt(ks*ms)`` (the body-mode ratio of the 1-DOF approximation)."""
        _check_positive("ms", ms)
        _check_positive("ks", ks)
        _check_non_negative("zeta", zeta)
        return cls(ms=ms, mu=mu, ks=ks, kt=kt, cs=2.0 * zeta * math.sqrt(ks * ms), **kw)

    @property
    def static_tire_load(self) -> float:
        """Static tire force, N: the full weight of sprung plus unsprung mass."""
        return (self.ms + self.mu) * self.g

    @property
    def static_tire_deflection(self) -> float:
        """Static tire compression, m."""
        return self.static_tire_load / self.kt


@dataclass(frozen=True)
class HalfCarParams:
    """Pitch-plane half-car (4-DOF: bounce, pitch, front and rear wheel hop) parameters.

    Attributes
    ----------
    ms : sprung mass, kg
    iy : pitch moment of inertia about the centre of gravity, kg*m^2
    muf, mur : front and rear unsprung masses, kg
    kf, kr : front and rear suspension rates, N/m
    cf, cr : front and rear suspension damping, N*s/m
    ktf, ktr : front and rear tire stiffness, N/m
    ctf, ctr : front and rear tire damping, N*s/m
    lf, lr : distances from the centre of gravity to the front and rear axles, m
    damper_front, damper_rear : optional non-linear damper curves
    bump_stops_front, bump_stops_rear : optional travel limits
    g : gravitational acceleration, m/s^2
    """

    ms: float  # kg
    iy: float  # kg*m^2
    muf: float  # kg
    mur: float  # kg
    kf: float  # N/m
    kr: float  # N/m
    cf: float  # N*s/m
    cr: float  # N*s/m
    ktf: float  # N/m
    ktr: float  # N/m
    ctf: float = 0.0  # N*s/m
    ctr: float = 0.0  # N*s/m
    lf: float = field(default=1.25)  # m
    lr: float = field(default=1.25)  # m
    damper_front: DamperCurve | None = None
    damper_rear: DamperCurve | None = None
    bump_stops_front: BumpStops | None = None
    bump_stops_rear: BumpStops | None = None
    g: float = G  # m/s^2

    def __post_init__(self) -> None:
        _validate(self, ("ms", "iy", "muf", "mur", "kf", "kr", "ktf", "ktr", "lf", "lr", "g"), ("cf", "cr", "ctf", "ctr"))

    @classmethod
    def from_radius_of_gyration(cls, ms: float, radius_of_gyration: float, **kw: Any) -> HalfCarParams:
        """Build with ``iy = ms * r^2`` from the pitch radius of gyration ``r`` (m)."""
        _check_positive("ms", ms)
        _check_positive("radius_of_gyration", radius_of_gyration)
        return cls(ms=ms, iy=ms * radius_of_gyration**2, **kw)

    @property
    def wheelbase(self) -> float:
        """Axle distance ``lf + lr``, m."""
        return self.lf + self.lr

    @property
    def static_tire_loads(self) -> tuple[float, float]:
        """Static front and rear tire forces, N (sprung weight split by the CG position plus wheel weight)."""
        wb = self.wheelbase
        return (
            (self.ms * self.lr / wb + self.muf) * self.g,
            (self.ms * self.lf / wb + self.mur) * self.g,
        )


@dataclass(frozen=True)
class FullCarParams:
    """Full-car (7-DOF: heave, pitch, roll and four wheel hops) parameters, left-right symmetric.

    Attributes
    ----------
    ms : sprung mass, kg
    ix : roll moment of inertia about the centre of gravity, kg*m^2
    iy : pitch moment of inertia about the centre of gravity, kg*m^2
    muf, mur : unsprung mass per front and per rear wheel, kg
    kf, kr : suspension rate per front and per rear corner, N/m
    cf, cr : suspension damping per front and per rear corner, N*s/m
    ktf, ktr : tire stiffness per front and per rear wheel, N/m
    ctf, ctr : tire damping per front and per rear wheel, N*s/m
    lf, lr : distances from the centre of gravity to the front and rear axles, m
    tf, tr : front and rear track widths, m
    karb_f, karb_r : anti-roll bar rates at the wheel, N/m (0 = none; see the module's conventions)
    damper_front, damper_rear : optional non-linear damper curves of the front and rear corners
    bump_stops_front, bump_stops_rear : optional travel limits of the front and rear corners
    g : gravitational acceleration, m/s^2

    The corners are, in order, front_left, front_right, rear_left, rear_right; the centre of gravity
    is on the centre line, so the static loads are equal left and right.
    """

    ms: float  # kg
    ix: float  # kg*m^2
    iy: float  # kg*m^2
    muf: float  # kg
    mur: float  # kg
    kf: float  # N/m
    kr: float  # N/m
    cf: float  # N*s/m
    cr: float  # N*s/m
    ktf: float  # N/m
    ktr: float  # N/m
    ctf: float = 0.0  # N*s/m
    ctr: float = 0.0  # N*s/m
    lf: float = 1.25  # m
    lr: float = 1.45  # m
    tf: float = 1.55  # m
    tr: float = 1.55  # m
    karb_f: float = 0.0  # N/m
    karb_r: float = 0.0  # N/m
    damper_front: DamperCurve | None = None
    damper_rear: DamperCurve | None = None
    bump_stops_front: BumpStops | None = None
    bump_stops_rear: BumpStops | None = None
    g: float = G  # m/s^2

    def __post_init__(self) -> None:
        _validate(self, ("ms", "ix", "iy", "muf", "mur", "kf", "kr", "ktf", "ktr", "lf", "lr", "tf", "tr", "g"),
                  ("cf", "cr", "ctf", "ctr", "karb_f", "karb_r"))

    @property
    def wheelbase(self) -> float:
        """Axle distance ``lf + lr``, m."""
        return self.lf + self.lr

    @property
    def static_tire_loads(self) -> tuple[float, float, float, float]:
        """Static tire forces (front_left, front_right, rear_left, rear_right), N."""
        wb = self.wheelbase
        front = (0.5 * self.ms * self.lr / wb + self.muf) * self.g
        rear = (0.5 * self.ms * self.lf / wb + self.mur) * self.g
        return (front, front, rear, rear)


VehicleParams = QuarterCarParams | HalfCarParams | FullCarParams
