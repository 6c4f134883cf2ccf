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
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any

import numpy as np

from ..validation import check_finite_array, check_real
from .exact import bump_stop_forces, damper_forces
from .units import check_quantities, quantity

if TYPE_CHECKING:
    from .parts import AxleVehicle

G = 9.80665  # standard gravity, m/s^2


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
            check_finite_array(f"damper.{branch_name}", arr)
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
        check_real("c", c, 0.0, open_min=True)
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
            check_real(f"bump_stops.{f.name}", getattr(self, f.name), 0.0, open_min=True)

    def force(self, s: np.ndarray) -> np.ndarray:
        """Bump-stop force (N, positive = pushes body and wheel apart) at travel ``s`` (m)."""
        s = np.asarray(s, dtype=float)
        out = bump_stop_forces(np.ascontiguousarray(s).reshape(-1), float(self.compression), float(self.extension),
                               float(self.stiffness))
        return out.reshape(s.shape)


def _validate(obj: Any) -> None:
    """The checks of a vehicle parameter class: its quantity fields against their metadata
    (:func:`~.units.check_quantities`), and the damper curves and bump stops of every ``damper*`` /
    ``bump_stops*`` field coerced from mappings."""
    check_quantities(obj)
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
    """Quarter-car (2-DOF) parameters: one corner of the vehicle (a body with one single-wheel axle).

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

    ms: float = quantity("kg", "Sprung mass ms", maximum=1e5)
    mu: float = quantity("kg", "Unsprung mass mu", maximum=1e4)
    ks: float = quantity("N/m", "Spring stiffness ks", maximum=1e7, typed="N/mm")
    kt: float = quantity("N/m", "Tire stiffness kt", maximum=1e8, typed="N/mm")
    cs: float = quantity("N·s/m", "Damping coefficient c", inclusive=True, maximum=1e6, typed="N·s/mm")
    ct: float = quantity("N·s/m", "Tire damping ct", default=0.0, inclusive=True, maximum=1e5)
    damper: DamperCurve | None = None
    bump_stops: BumpStops | None = None
    g: float = quantity("m/s²", "Gravity g", default=G)

    def __post_init__(self) -> None:
        _validate(self)

    @classmethod
    def from_damping_ratio(cls, ms: float, mu: float, ks: float, kt: float, zeta: float, **kw: Any) -> QuarterCarParams:
        """Build with ``cs = 2*zeta*sqrt(ks*ms)`` (the body-mode ratio of the 1-DOF approximation)."""
        check_real("ms", ms, 0.0, open_min=True)
        check_real("ks", ks, 0.0, open_min=True)
        check_real("zeta", zeta, 0.0)
        return cls(ms=ms, mu=mu, ks=ks, kt=kt, cs=2.0 * zeta * math.sqrt(ks * ms), **kw)

    def to_axles(self) -> AxleVehicle:
        """The same vehicle as a body (heave) and one single-wheel axle named ``corner`` at the CG."""
        from .parts import Axle, AxleVehicle, Body

        axle = Axle("corner", 0.0, self.mu, self.ks, self.cs, self.kt, self.ct, damper=self.damper,
                    bump_stops=self.bump_stops)
        return AxleVehicle(Body(self.ms), (axle,), self.g, "quarter_car")

    @property
    def static_tire_load(self) -> float:
        """Static tire force, N: the full weight of sprung plus unsprung mass (from the assembled stiffness)."""
        return float(self.to_axles().static_loads()[0])

    @property
    def static_tire_deflection(self) -> float:
        """Static tire compression, m."""
        return self.static_tire_load / self.kt


@dataclass(frozen=True)
class HalfCarParams:
    """Pitch-plane half-car (4-DOF: bounce, pitch, front and rear wheel hop) parameters: a body (heave, pitch)
    with a single-wheel front axle at ``x = lf`` and rear axle at ``x = -lr``.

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

    ms: float = quantity("kg", "Sprung mass ms", maximum=1e5)
    iy: float = quantity("kg·m²", "Pitch inertia Iy", maximum=1e6)
    muf: float = quantity("kg", "Front unsprung mass", maximum=1e4)
    mur: float = quantity("kg", "Rear unsprung mass", maximum=1e4)
    kf: float = quantity("N/m", "Front spring rate", maximum=1e7, typed="N/mm")
    kr: float = quantity("N/m", "Rear spring rate", maximum=1e7, typed="N/mm")
    cf: float = quantity("N·s/m", "Front damping", inclusive=True, maximum=1e6, typed="N·s/mm")
    cr: float = quantity("N·s/m", "Rear damping", inclusive=True, maximum=1e6, typed="N·s/mm")
    ktf: float = quantity("N/m", "Front tire stiffness", maximum=1e8, typed="N/mm")
    ktr: float = quantity("N/m", "Rear tire stiffness", maximum=1e8, typed="N/mm")
    ctf: float = quantity("N·s/m", "Front tire damping", default=0.0, inclusive=True, maximum=1e5)
    ctr: float = quantity("N·s/m", "Rear tire damping", default=0.0, inclusive=True, maximum=1e5)
    lf: float = quantity("m", "CG to front axle lf", default=1.25, maximum=10.0)
    lr: float = quantity("m", "CG to rear axle lr", default=1.25, maximum=10.0)
    damper_front: DamperCurve | None = None
    damper_rear: DamperCurve | None = None
    bump_stops_front: BumpStops | None = None
    bump_stops_rear: BumpStops | None = None
    g: float = quantity("m/s²", "Gravity g", default=G)

    def __post_init__(self) -> None:
        _validate(self)

    @classmethod
    def from_radius_of_gyration(cls, ms: float, radius_of_gyration: float, **kw: Any) -> HalfCarParams:
        """Build with ``iy = ms * r^2`` from the pitch radius of gyration ``r`` (m)."""
        check_real("ms", ms, 0.0, open_min=True)
        check_real("radius_of_gyration", radius_of_gyration, 0.0, open_min=True)
        return cls(ms=ms, iy=ms * radius_of_gyration**2, **kw)

    def to_axles(self) -> AxleVehicle:
        """The same vehicle as a body (heave, pitch) and single-wheel axles ``front`` and ``rear``."""
        from .parts import Axle, AxleVehicle, Body

        front = Axle("front", self.lf, self.muf, self.kf, self.cf, self.ktf, self.ctf, damper=self.damper_front,
                     bump_stops=self.bump_stops_front)
        rear = Axle("rear", -self.lr, self.mur, self.kr, self.cr, self.ktr, self.ctr, damper=self.damper_rear,
                    bump_stops=self.bump_stops_rear)
        return AxleVehicle(Body(self.ms, iy=self.iy, dofs=("heave", "pitch")), (front, rear), self.g, "half_car")

    @property
    def wheelbase(self) -> float:
        """Axle distance ``lf + lr``, m."""
        return self.lf + self.lr

    @property
    def static_tire_loads(self) -> tuple[float, float]:
        """Static front and rear tire forces, N (from the assembled stiffness: the sprung weight split by the CG
        position plus the wheel weight)."""
        front, rear = self.to_axles().static_loads()
        return (float(front), float(rear))


@dataclass(frozen=True)
class FullCarParams:
    """Full-car (7-DOF: heave, pitch, roll and four wheel hops) parameters, left-right symmetric: a body (heave,
    pitch, roll) with a two-wheel front axle at ``x = lf`` (track ``tf``) and rear axle at ``x = -lr`` (``tr``).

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

    ms: float = quantity("kg", "Sprung mass ms", maximum=1e5)
    ix: float = quantity("kg·m²", "Roll inertia Ix", maximum=1e6)
    iy: float = quantity("kg·m²", "Pitch inertia Iy", maximum=1e6)
    muf: float = quantity("kg", "Front unsprung mass", maximum=1e4)
    mur: float = quantity("kg", "Rear unsprung mass", maximum=1e4)
    kf: float = quantity("N/m", "Front spring rate", maximum=1e7, typed="N/mm")
    kr: float = quantity("N/m", "Rear spring rate", maximum=1e7, typed="N/mm")
    cf: float = quantity("N·s/m", "Front damping", inclusive=True, maximum=1e6, typed="N·s/mm")
    cr: float = quantity("N·s/m", "Rear damping", inclusive=True, maximum=1e6, typed="N·s/mm")
    ktf: float = quantity("N/m", "Front tire stiffness", maximum=1e8, typed="N/mm")
    ktr: float = quantity("N/m", "Rear tire stiffness", maximum=1e8, typed="N/mm")
    ctf: float = quantity("N·s/m", "Front tire damping", default=0.0, inclusive=True, maximum=1e5)
    ctr: float = quantity("N·s/m", "Rear tire damping", default=0.0, inclusive=True, maximum=1e5)
    lf: float = quantity("m", "CG to front axle lf", default=1.25, maximum=10.0)
    lr: float = quantity("m", "CG to rear axle lr", default=1.45, maximum=10.0)
    tf: float = quantity("m", "Front track tf", default=1.55, maximum=10.0)
    tr: float = quantity("m", "Rear track tr", default=1.55, maximum=10.0)
    karb_f: float = quantity("N/m", "Front anti-roll bar (at the wheel)", default=0.0, inclusive=True, maximum=1e7,
                             typed="N/mm")
    karb_r: float = quantity("N/m", "Rear anti-roll bar (at the wheel)", default=0.0, inclusive=True, maximum=1e7,
                             typed="N/mm")
    damper_front: DamperCurve | None = None
    damper_rear: DamperCurve | None = None
    bump_stops_front: BumpStops | None = None
    bump_stops_rear: BumpStops | None = None
    g: float = quantity("m/s²", "Gravity g", default=G)

    def __post_init__(self) -> None:
        _validate(self)

    def to_axles(self) -> AxleVehicle:
        """The same vehicle as a body (heave, pitch, roll) and two-wheel axles ``front`` and ``rear``."""
        from .parts import Axle, AxleVehicle, Body

        front = Axle("front", self.lf, self.muf, self.kf, self.cf, self.ktf, self.ctf, track=self.tf,
                     karb=self.karb_f, damper=self.damper_front, bump_stops=self.bump_stops_front)
        rear = Axle("rear", -self.lr, self.mur, self.kr, self.cr, self.ktr, self.ctr, track=self.tr,
                    karb=self.karb_r, damper=self.damper_rear, bump_stops=self.bump_stops_rear)
        body = Body(self.ms, iy=self.iy, ix=self.ix, dofs=("heave", "pitch", "roll"))
        return AxleVehicle(body, (front, rear), self.g, "full_car")

    @property
    def wheelbase(self) -> float:
        """Axle distance ``lf + lr``, m."""
        return self.lf + self.lr

    @property
    def static_tire_loads(self) -> tuple[float, float, float, float]:
        """Static tire forces (front_left, front_right, rear_left, rear_right), N, from the assembled stiffness."""
        return tuple(float(w) for w in self.to_axles().static_loads())  # type: ignore[return-value]


FlatParams = QuarterCarParams | HalfCarParams | FullCarParams
"""The flat parameter classes (one per classic vehicle); each converts to an :class:`~.parts.AxleVehicle`
(``to_axles``), and :data:`~.parts.VehicleParams` is either."""
