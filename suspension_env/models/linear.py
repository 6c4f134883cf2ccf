"""Linear state-space core assembled from suspension corners.

A vehicle is a set of rigid-body degrees of freedom (quarter car: body bounce; half car: bounce and
pitch) plus one wheel degree of freedom per corner. Each :class:`Corner` (spring, damper, actuator,
tire) connects a body point to its wheel and the wheel to the road, so the quarter car and the half car
share one assembly and nothing is derived twice.

With generalized coordinates ``q = [body dofs..., wheel dofs...]`` measured from static equilibrium
(up positive) the equations of motion of contact pattern ``p`` are

    M q'' + C_p q' + K_p q = S^T (f_act + f_nl) + E_p (kt*z_r + ct*z_r') - E_(not p) W

with ``S`` the travel map (``s = S q``, body point minus wheel), ``E`` the wheel selector, ``W`` the
static tire loads (a tire that has left the road no longer carries its static load: gravity acts
on the corner unopposed) and ``f_nl`` the non-linear part of the suspension force (damper curve minus
its linear value, bump stops). In first-order form ``x = [q, q']``:

    x' = A_p x + B_p u,   u = [f (n_c), z_r (n_c), z_r' (n_c), 1]
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .dofs import BODY_DOFS
from .params import BumpStops, DamperCurve


def point_row(body_dofs: tuple[str, ...], x: float, y: float = 0.0) -> np.ndarray:
    """Coefficients ``r`` with ``z(x, y) = r @ q_body``: the vertical displacement of a body point (each dof's
    ``lever``, :data:`~.dofs.BODY_DOFS`; x forward of the CG, y to its left, m)."""
    unknown = [d for d in body_dofs if d not in BODY_DOFS]
    if unknown:
        raise ValueError(f"body dofs must be among {tuple(BODY_DOFS)}, got {unknown}")
    return np.array([BODY_DOFS[d].lever(x, y) for d in body_dofs])


@dataclass(frozen=True, eq=False)
class Corner:
    """One suspension corner: body point, spring, damper, actuator, wheel and tire.

    Attributes
    ----------
    name : "corner" (quarter car), "front"/"rear" (half car), "front_left", ... (full car)
    x, y : position of the corner on the body, m (x forward of the CG, y to its left)
    track : the road track its wheel runs on: "center" (single-track vehicles), "left" or "right"
    axle : the axle it belongs to ("front", "rear"; "corner" for the quarter car)
    mass : unsprung mass, kg
    k : suspension rate, N/m
    c : linear suspension damping, N*s/m
    kt : tire stiffness, N/m
    ct : tire damping, N*s/m
    static_load : static tire force, N
    damper : optional damper curve (replaces ``c`` in the force law)
    bump_stops : optional travel limits
    """

    name: str
    x: float  # m
    y: float  # m
    track: str
    axle: str
    mass: float  # kg
    k: float  # N/m
    c: float  # N*s/m
    kt: float  # N/m
    ct: float  # N*s/m
    static_load: float  # N
    damper: DamperCurve | None = None
    bump_stops: BumpStops | None = None


@dataclass(frozen=True, eq=False)
class LinearModel:
    """Linear model data of a vehicle: mass, damping and stiffness matrices and the corner maps.

    Attributes
    ----------
    body_dofs : names of the body degrees of freedom, among :data:`~.dofs.BODY_DOFS`
    body_mass : body mass matrix (diagonal: mass, pitch inertia, roll inertia), in body dof units
    corners : the corners, one wheel dof each, in order
    g : gravity, m/s^2
    couplings : anti-roll bars ``(i, j, rate)``: a restoring force ``rate * (s_i - s_j)`` (N, rate in
        N/m) compressing corner ``i`` and extending corner ``j``
    """

    body_dofs: tuple[str, ...]
    body_mass: tuple[float, ...]
    corners: tuple[Corner, ...]
    g: float
    couplings: tuple[tuple[int, int, float], ...] = ()

    # ---- sizes and names -------------------------------------------------------------------------
    @property
    def n_corners(self) -> int:
        return len(self.corners)

    @property
    def n_dof(self) -> int:
        return len(self.body_dofs) + self.n_corners

    @property
    def n_states(self) -> int:
        return 2 * self.n_dof

    @property
    def n_inputs(self) -> int:
        return 3 * self.n_corners + 1

    @cached_property
    def dof_names(self) -> tuple[str, ...]:
        return tuple(BODY_DOFS[d].symbol for d in self.body_dofs) + tuple(f"z_wheel_{c.name}" for c in self.corners)

    @cached_property
    def state_names(self) -> tuple[str, ...]:
        return self.dof_names + tuple(f"d({n})/dt" for n in self.dof_names)

    @cached_property
    def input_names(self) -> tuple[str, ...]:
        nc = [c.name for c in self.corners]
        return (
            tuple(f"force_{n}" for n in nc)
            + tuple(f"z_road_{n}" for n in nc)
            + tuple(f"dz_road_{n}" for n in nc)
            + ("one",)
        )

    @property
    def full_contact(self) -> int:
        """Contact pattern with every tire on the road (bit i set: corner i in contact)."""
        return (1 << self.n_corners) - 1

    @property
    def n_patterns(self) -> int:
        return 1 << self.n_corners

    # ---- maps ---------------------------------------------------------------------------------------
    @cached_property
    def travel_map(self) -> np.ndarray:
        """``S`` (n_c, n_dof): suspension travel ``s = S q`` (body point minus wheel, extension > 0)."""
        nb = len(self.body_dofs)
        S = np.zeros((self.n_corners, self.n_dof))
        for i, c in enumerate(self.corners):
            S[i, :nb] = point_row(self.body_dofs, c.x, c.y)
            S[i, nb + i] = -1.0
        return S

    @cached_property
    def coupling_stiffness(self) -> np.ndarray:
        """``K_c`` (n_c, n_c): anti-roll bar forces ``-K_c s`` between corners (positive pushes apart)."""
        Kc = np.zeros((self.n_corners, self.n_corners))
        for i, j, rate in self.couplings:
            Kc[np.ix_([i, j], [i, j])] += rate * np.array([[1.0, -1.0], [-1.0, 1.0]])
        return Kc

    @cached_property
    def wheel_map(self) -> np.ndarray:
        """``E`` (n_c, n_dof): selects the wheel displacement of each corner."""
        nb = len(self.body_dofs)
        E = np.zeros((self.n_corners, self.n_dof))
        E[np.arange(self.n_corners), nb + np.arange(self.n_corners)] = 1.0
        return E

    @cached_property
    def mass_matrix(self) -> np.ndarray:
        return np.diag(np.concatenate([self.body_mass, [c.mass for c in self.corners]]))

    def _corner_vec(self, attr: str) -> np.ndarray:
        return np.array([getattr(c, attr) for c in self.corners], dtype=float)

    @cached_property
    def k_susp(self) -> np.ndarray:
        return self._corner_vec("k")

    @cached_property
    def c_susp(self) -> np.ndarray:
        return self._corner_vec("c")

    @cached_property
    def kt(self) -> np.ndarray:
        return self._corner_vec("kt")

    @cached_property
    def ct(self) -> np.ndarray:
        return self._corner_vec("ct")

    @cached_property
    def static_loads(self) -> np.ndarray:
        return self._corner_vec("static_load")

    @property
    def nonlinear(self) -> bool:
        """True when any corner has a damper curve or bump stops."""
        return any(c.damper is not None or c.bump_stops is not None for c in self.corners)

    def contact_mask(self, pattern: int) -> np.ndarray:
        return np.array([(pattern >> i) & 1 for i in range(self.n_corners)], dtype=float)

    def stiffness_damping(self, pattern: int) -> tuple[np.ndarray, np.ndarray]:
        """``K_p, C_p`` (n_dof, n_dof) for contact pattern ``pattern``."""
        S, E = self.travel_map, self.wheel_map
        on = self.contact_mask(pattern)
        K = S.T @ (np.diag(self.k_susp) + self.coupling_stiffness) @ S + E.T @ np.diag(self.kt * on) @ E
        C = S.T @ np.diag(self.c_susp) @ S + E.T @ np.diag(self.ct * on) @ E
        return K, C

    def continuous(self, pattern: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``(A, B)`` of ``x' = A x + B u`` for the contact pattern (default: every tire in contact).

        ``u = [f_1..f_nc, z_r1..z_rnc, z_r1'..z_rnc', 1]``; ``f`` is the force between body point and
        wheel (positive pushes them apart).
        """
        p = self.full_contact if pattern is None else int(pattern)
        if not 0 <= p < self.n_patterns:
            raise ValueError(f"pattern must be in [0, {self.n_patterns - 1}], got {pattern!r}")
        n, nc = self.n_dof, self.n_corners
        K, C = self.stiffness_damping(p)
        Minv = np.linalg.inv(self.mass_matrix)
        on = self.contact_mask(p)
        S, E = self.travel_map, self.wheel_map
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -Minv @ K
        A[n:, n:] = -Minv @ C
        F = np.zeros((n, self.n_inputs))  # generalized forces per input
        F[:, :nc] = S.T
        F[:, nc : 2 * nc] = E.T * (self.kt * on)
        F[:, 2 * nc : 3 * nc] = E.T * (self.ct * on)
        F[:, 3 * nc] = -E.T @ (self.static_loads * (1.0 - on))
        B = np.zeros((2 * n, self.n_inputs))
        B[n:] = Minv @ F
        return A, B

    def static_state(self, zr: np.ndarray) -> np.ndarray:
        """State at rest in static equilibrium on road heights ``zr`` (..., n_c) under the wheels.

        Solves ``K q = E^T (kt * zr)`` with every tire in contact; velocities are zero.
        """
        zr = np.asarray(zr, dtype=float)
        K, _ = self.stiffness_damping(self.full_contact)
        rhs = (zr * self.kt) @ self.wheel_map
        q = np.linalg.solve(K, rhs[..., None])[..., 0] if rhs.ndim > 1 else np.linalg.solve(K, rhs)
        return np.concatenate([q, np.zeros_like(q)], axis=-1)

    # ---- outputs (batch-first: x has shape (..., n_states)) -----------------------------------
    def travel(self, x: np.ndarray) -> np.ndarray:
        """Suspension travel (m), shape (..., n_c)."""
        return x[..., : self.n_dof] @ self.travel_map.T

    def travel_rate(self, x: np.ndarray) -> np.ndarray:
        """Suspension extension rate (m/s), shape (..., n_c)."""
        return x[..., self.n_dof :] @ self.travel_map.T

    def tire_force_if_contact(self, x: np.ndarray, zr: np.ndarray, dzr: np.ndarray) -> np.ndarray:
        """Total tire force (N) that a tire in contact would carry: static load plus dynamic force."""
        zw = x[..., len(self.body_dofs) : self.n_dof]
        vw = x[..., self.n_dof + len(self.body_dofs) :]
        return self.static_loads + self.kt * (zr - zw) + self.ct * (dzr - vw)

    def tire_penetration(self, x: np.ndarray, zr: np.ndarray) -> np.ndarray:
        """Geometric tire compression (m): static deflection plus road minus wheel; > 0 touches."""
        zw = x[..., len(self.body_dofs) : self.n_dof]
        return self.static_loads / self.kt + zr - zw

    def in_contact(self, x: np.ndarray, zr: np.ndarray, dzr: np.ndarray) -> np.ndarray:
        """Boolean (..., n_c): the tire touches the road and pushes on it."""
        return (self.tire_penetration(x, zr) > 0.0) & (self.tire_force_if_contact(x, zr, dzr) > 0.0)

    def nonlinear_force(self, x: np.ndarray) -> np.ndarray:
        """Non-linear part of the suspension force (N, positive pushes apart), shape (..., n_c).

        Damper curve minus its linear value ``c*v`` (which the linear core already applies), plus the
        bump-stop force.
        """
        out = np.zeros(x.shape[:-1] + (self.n_corners,))
        if not self.nonlinear:
            return out
        s = self.travel(x)
        v = self.travel_rate(x)
        for i, c in enumerate(self.corners):
            if c.damper is not None:
                out[..., i] -= c.damper.force(v[..., i]) - c.c * v[..., i]
            if c.bump_stops is not None:
                out[..., i] += c.bump_stops.force(s[..., i])
        return out


def patterns_from_contact(contact: np.ndarray) -> np.ndarray:
    """Integer contact pattern (bit i = corner i) from a boolean array (..., n_c)."""
    weights = 1 << np.arange(contact.shape[-1])
    return (contact.astype(np.int64) * weights).sum(axis=-1)
