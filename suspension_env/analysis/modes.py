"""Modal analysis from the eigenvalues of the linear model (all tires in contact).

Each mode is named by the modal coordinate that holds most of its kinetic energy; the coordinates,
and so the names, come from the vehicle's description (:func:`mode_names`):

* one coordinate per body dof, named by the dof's ``mode`` (:data:`BODY_MODE_NAMES`): heave "bounce", pitch
  "pitch", roll "roll";
* per axle (front to rear): an axle with one wheel has "<axle> hop"; an axle with a left and a right
  wheel has "<axle> axle hop" (the two wheels in phase) and "<axle> axle tramp" (in antiphase);
* a vehicle with a single corner (the quarter car) keeps the quarter-car names "body bounce" and
  "wheel hop".

So the quarter car has "body bounce", "wheel hop"; the half car "bounce", "pitch", "front hop",
"rear hop"; the full car "bounce", "pitch", "roll", "front axle hop", "front axle tramp", "rear
axle hop", "rear axle tramp". The classical one-line estimates are reported separately by
:func:`approximate_frequencies`, labelled as approximations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..models import BODY_DOF_TABLE, Vehicle, VehicleParams, describe

TWO_PI = 2.0 * math.pi

#: Name of the mode of each body dof (each dof's ``mode``, :data:`~suspension_env.models.dofs.BODY_DOF_TABLE`).
BODY_MODE_NAMES: dict[str, str] = {d.name: d.mode for d in BODY_DOF_TABLE}


@dataclass(frozen=True)
class Mode:
    """One vibration mode.

    Attributes
    ----------
    name : the modal coordinate's name (see the module docstring)
    natural_frequency : undamped natural frequency |lambda| / 2 pi, Hz
    damped_frequency : |Im lambda| / 2 pi, Hz (0 for an overdamped mode)
    damping_ratio : -Re lambda / |lambda| (>= 1 for an overdamped pair)
    shape : dof participation (kinetic-energy fractions, sum 1), in dof order (body dofs, then the
        wheels in corner order)
    """

    name: str
    natural_frequency: float  # Hz
    damped_frequency: float  # Hz
    damping_ratio: float  # -
    shape: tuple[float, ...]


def _axle_corners(vehicle: Vehicle) -> list[tuple[str, list[int]]]:
    """Axles front to rear with the indices of their corners, left wheel first."""
    out = []
    for axle in vehicle.axles:
        idx = [i for i, c in enumerate(vehicle.corners) if c.axle == axle]
        out.append((axle, sorted(idx, key=lambda i: -vehicle.corners[i].y)))
    return out


def _coordinates(vehicle: Vehicle) -> tuple[tuple[str, ...], np.ndarray]:
    """Names of the modal coordinates and the orthonormal map ``T`` (n_dof, n_dof) from the
    mass-weighted dofs ``sqrt(m) q`` to them (so kinetic-energy fractions are preserved)."""
    nb, nc = len(vehicle.dofs), vehicle.n_corners
    n = nb + nc
    single = nc == 1
    names: list[str] = []
    rows: list[np.ndarray] = []
    for j, dof in enumerate(vehicle.dofs):
        names.append("body bounce" if single and dof == "heave" else BODY_MODE_NAMES[dof])
        rows.append(np.eye(n)[j])
    for axle, idx in _axle_corners(vehicle):
        if single:
            names.append("wheel hop")
            rows.append(np.eye(n)[nb + idx[0]])
        elif len(idx) == 1:
            names.append(f"{axle} hop")
            rows.append(np.eye(n)[nb + idx[0]])
        elif len(idx) == 2:
            left, right = np.eye(n)[nb + idx[0]], np.eye(n)[nb + idx[1]]
            names += [f"{axle} axle hop", f"{axle} axle tramp"]
            rows += [(left + right) / math.sqrt(2.0), (left - right) / math.sqrt(2.0)]
        else:  # more wheels on one axle: one hop coordinate per wheel
            for i in idx:
                names.append(f"{vehicle.corners[i].name} hop")
                rows.append(np.eye(n)[nb + i])
    return tuple(names), np.array(rows)


def mode_names(params: VehicleParams) -> tuple[str, ...]:
    """Names of the modes of ``params`` in coordinate order: body dofs (heave first), then the
    wheel coordinates axle by axle."""
    return _coordinates(describe(params))[0]


@lru_cache(maxsize=256)
def modes(params: VehicleParams) -> tuple[Mode, ...]:
    """Modes of ``params`` sorted by natural frequency, from the eigenvalues of ``A``.

    Complex pairs give ``wn = |lambda|``, ``zeta = -Re(lambda)/wn``. Real eigenvalues (overdamped
    modes) are paired by dominant modal coordinate: ``wn = sqrt(l1*l2)``, ``zeta = -(l1+l2)/(2 wn)``.
    Modes are matched to names by maximum kinetic-energy participation in the named coordinates
    (``linear_sum_assignment``).
    """
    vehicle = describe(params)
    model = vehicle.model
    A, _ = model.continuous()
    lam, vec = np.linalg.eig(A)
    n = model.n_dof
    masses = np.diag(model.mass_matrix)
    names, T = _coordinates(vehicle)
    # kinetic-energy fractions: m_j |v_j|^2 with v the velocity part of the eigenvector, per dof and
    # per modal coordinate (T is orthonormal on the mass-weighted velocities)
    weighted = np.sqrt(masses)[:, None] * vec[n:, :]  # (n, 2n)
    energy = np.abs(weighted.T) ** 2
    energy = energy / energy.sum(axis=1, keepdims=True)
    coord = np.abs((T @ weighted).T) ** 2
    coord = coord / coord.sum(axis=1, keepdims=True)
    candidates: list[tuple[float, float, float, np.ndarray, np.ndarray]] = []  # (wn, zeta, wd, energy, coord)
    for k in np.flatnonzero(lam.imag > 1e-9):
        wn = abs(lam[k])
        candidates.append((wn, -lam[k].real / wn, lam[k].imag, energy[k], coord[k]))

    def overdamped(i: int, j: int) -> tuple[float, float, float, np.ndarray, np.ndarray]:
        l1, l2 = lam[i].real, lam[j].real
        w = math.sqrt(l1 * l2)
        return (w, -(l1 + l2) / (2 * w), 0.0, (energy[i] + energy[j]) / 2, (coord[i] + coord[j]) / 2)

    by_coord: dict[int, list[int]] = {}
    for i in (int(r) for r in np.flatnonzero(np.abs(lam.imag) <= 1e-9)):
        by_coord.setdefault(int(np.argmax(coord[i])), []).append(i)
    leftovers: list[int] = []
    for idx in by_coord.values():
        while len(idx) >= 2:
            candidates.append(overdamped(idx.pop(), idx.pop()))
        leftovers += idx
    leftovers.sort(key=lambda i: lam[i].real)
    for i, j in zip(leftovers[::2], leftovers[1::2], strict=False):
        candidates.append(overdamped(i, j))
    cost = -np.array([c[4] for c in candidates])
    rows, cols = linear_sum_assignment(cost)
    out = [
        Mode(
            names[c],
            candidates[r][0] / TWO_PI,
            candidates[r][2] / TWO_PI,
            float(candidates[r][1]),
            tuple(float(e) for e in candidates[r][3]),
        )
        for r, c in zip(rows, cols, strict=True)
    ]
    return tuple(sorted(out, key=lambda m: m.natural_frequency))


def bounce_mode(params: VehicleParams) -> Mode:
    """The body's heave mode ("bounce"; "body bounce" for a single corner)."""
    name = mode_names(params)[0]
    return next(m for m in modes(params) if m.name == name)


def _series(a: float, b: float) -> float:
    return a * b / (a + b)


def approximate_frequencies(params: VehicleParams) -> dict[str, float]:
    """One-line estimates (Hz, damping ratios -), labelled as approximations.

    Each corner carries the sprung mass its static load implies, ``W/g - m_wheel`` (the body split by
    the CG position). A vehicle with a single corner (the quarter car) gets the page's
    ``sqrt(ks/ms)`` (``body_sqrt_ks_over_ms``) and ``sqrt((ks+kt)/mu)``
    (``wheel_hop_sqrt_ks_plus_kt_over_mu``), the series-spring ride frequency
    ``sqrt(ks*kt/(ks+kt)/ms)`` (``body_ride_rate``) and the 1-DOF damping ratio ``cs/(2 sqrt(ks
    ms))`` (``damping_ratio_1dof``). Otherwise, per axle (its corners summed): ``<axle>_body_ride_rate``,
    ``<axle>_hop`` ``sqrt((k+kt)/mu)``, for an axle with two wheels ``<axle>_tramp``
    ``sqrt((k + kt + 2 karb)/mu)`` per wheel (the wheels in antiphase twist the anti-roll bar), and
    ``<axle>_damping_ratio_1dof``. A vehicle with a roll dof adds ``roll_ride_rate``
    ``sqrt(K_roll/ix)``, each axle's roll stiffness (springs ``sum k y^2`` plus bars ``karb t^2``)
    in series with its tires' (``sum kt y^2``).
    """
    vehicle = describe(params)
    model = vehicle.model
    g = model.g
    corners = vehicle.corners
    sprung = [c.static_load / g - c.mass for c in corners]
    if vehicle.n_corners == 1:
        c, ms = corners[0], sprung[0]
        return {
            "body_sqrt_ks_over_ms": math.sqrt(c.k / ms) / TWO_PI,
            "body_ride_rate": math.sqrt(_series(c.k, c.kt) / ms) / TWO_PI,
            "wheel_hop_sqrt_ks_plus_kt_over_mu": math.sqrt((c.k + c.kt) / c.mass) / TWO_PI,
            "damping_ratio_1dof": c.c / (2.0 * math.sqrt(c.k * ms)),
        }
    axles = _axle_corners(vehicle)
    ride, hop, zeta = {}, {}, {}
    for axle, idx in axles:
        ms = sum(sprung[i] for i in idx)
        k = sum(corners[i].k for i in idx)
        kt = sum(corners[i].kt for i in idx)
        damping = sum(corners[i].c for i in idx)
        mu = sum(corners[i].mass for i in idx)
        ride[f"{axle}_body_ride_rate"] = math.sqrt(_series(k, kt) / ms) / TWO_PI
        hop[f"{axle}_hop"] = math.sqrt((k + kt) / mu) / TWO_PI
        if len(idx) == 2:
            bar = sum(rate for i, j, rate in model.couplings if {i, j} == set(idx))
            hop[f"{axle}_tramp"] = math.sqrt((k + kt + 4.0 * bar) / mu) / TWO_PI
        zeta[f"{axle}_damping_ratio_1dof"] = damping / (2.0 * math.sqrt(k * ms))
    out = {**ride, **hop, **zeta}
    if "roll" in vehicle.dofs:
        k_roll = 0.0
        for _, idx in axles:
            springs = sum(corners[i].k * corners[i].y ** 2 for i in idx)
            springs += sum(rate * (corners[i].y - corners[j].y) ** 2 for i, j, rate in model.couplings
                           if i in idx and j in idx)
            tires = sum(corners[i].kt * corners[i].y ** 2 for i in idx)
            if springs > 0 and tires > 0:
                k_roll += _series(springs, tires)
        ix = model.body_mass[vehicle.dof_index("roll")]
        out["roll_ride_rate"] = math.sqrt(k_roll / ix) / TWO_PI
    return out
