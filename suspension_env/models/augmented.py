"""The vehicle model augmented with ISO 2631-1 weighting-filter states.

The weighting filters are linear systems driven by body accelerations, which are linear outputs of
the car model, so car and filters form one linear system per contact pattern:

    x' = A_p x + B_p u                    (car)
    a  = c (A_p x + B_p u)                (a comfort channel: seat acceleration, pitch or roll acceleration)
    w' = A_w w + B_w a,   a_w = C_w w + D_w a

Its exact discretization (the same :class:`~suspension_env.models.Stepper`) yields the weighted
acceleration at every physics sample with no separate filtering loop. The weightings come from
:func:`suspension_env.iso2631.weighting_state_space`, the analogue definition of the standard.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from .linear import LinearModel
from .vehicle import ComfortChannel, Vehicle


@dataclass(frozen=True, eq=False)
class AugmentedModel:
    """Car model plus one weighting filter per comfort channel of the vehicle; has the system
    interface the :class:`Stepper` uses.

    Parameters
    ----------
    vehicle : the vehicle description; its ``comfort`` channels (vertical seat acceleration with Wk,
        angular accelerations with We) are filtered in order, after the car states
    """

    vehicle: Vehicle

    @property
    def car(self) -> LinearModel:
        return self.vehicle.model

    @property
    def channels(self) -> tuple[ComfortChannel, ...]:
        return self.vehicle.comfort

    # ---- the system interface used by the stepper -------------------------------------------------
    @property
    def n_car(self) -> int:
        return self.car.n_states

    @cached_property
    def filter_slices(self) -> tuple[slice, ...]:
        out, start = [], self.n_car
        for ch in self.channels:
            n = self._filter_ss(ch.weighting)[0].shape[0]
            out.append(slice(start, start + n))
            start += n
        return tuple(out)

    @property
    def n_states(self) -> int:
        return self.filter_slices[-1].stop if self.channels else self.n_car

    @property
    def n_corners(self) -> int:
        return self.car.n_corners

    @property
    def n_inputs(self) -> int:
        return self.car.n_inputs

    @property
    def n_patterns(self) -> int:
        return self.car.n_patterns

    @property
    def full_contact(self) -> int:
        return self.car.full_contact

    @property
    def nonlinear(self) -> bool:
        return self.car.nonlinear

    @property
    def static_loads(self) -> np.ndarray:
        return self.car.static_loads

    def signal_row(self, k: int) -> np.ndarray:
        """Row ``c`` over the car's state derivative giving comfort channel ``k``'s signal."""
        nd = self.car.n_dof
        c = np.zeros(self.n_car)
        c[nd : nd + len(self.car.body_dofs)] = self.vehicle.channel_row(self.channels[k])
        return c

    @staticmethod
    @lru_cache(maxsize=16)
    def _filter_ss(weighting: str) -> tuple[np.ndarray, ...]:
        from ..iso2631 import weighting_state_space

        return tuple(np.asarray(m, dtype=float) for m in weighting_state_space(weighting))

    def continuous(self, pattern: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        Ac, Bc = self.car.continuous(pattern)
        n = self.n_states
        A = np.zeros((n, n))
        B = np.zeros((n, Bc.shape[1]))
        A[: self.n_car, : self.n_car] = Ac
        B[: self.n_car] = Bc
        for k, (ch, sl) in enumerate(zip(self.channels, self.filter_slices, strict=True)):
            Aw, Bw, _, _ = self._filter_ss(ch.weighting)
            c = self.signal_row(k)
            A[sl, : self.n_car] = np.outer(Bw[:, 0], c @ Ac)
            A[sl, sl] = Aw
            B[sl] = np.outer(Bw[:, 0], c @ Bc)
        return A, B

    def weighted(self, z: np.ndarray, xdot_car: np.ndarray) -> np.ndarray:
        """Weighted signals ``(..., n_filters)`` from augmented states and the car's state derivative."""
        out = np.empty(z.shape[:-1] + (len(self.channels),))
        for k, (ch, sl) in enumerate(zip(self.channels, self.filter_slices, strict=True)):
            _, _, Cw, Dw = self._filter_ss(ch.weighting)
            out[..., k] = z[..., sl] @ Cw[0] + Dw[0, 0] * (xdot_car @ self.signal_row(k))
        return out

    # car-part delegation (batch-first: the car states are the first n_car entries)
    def in_contact(self, z: np.ndarray, zr: np.ndarray, dzr: np.ndarray) -> np.ndarray:
        return self.car.in_contact(z[..., : self.n_car], zr, dzr)

    def tire_force_if_contact(self, z: np.ndarray, zr: np.ndarray, dzr: np.ndarray) -> np.ndarray:
        return self.car.tire_force_if_contact(z[..., : self.n_car], zr, dzr)

    def tire_penetration(self, z: np.ndarray, zr: np.ndarray) -> np.ndarray:
        return self.car.tire_penetration(z[..., : self.n_car], zr)

    def nonlinear_force(self, z: np.ndarray) -> np.ndarray:
        return self.car.nonlinear_force(z[..., : self.n_car])

    def travel(self, z: np.ndarray) -> np.ndarray:
        return self.car.travel(z[..., : self.n_car])

    def travel_rate(self, z: np.ndarray) -> np.ndarray:
        return self.car.travel_rate(z[..., : self.n_car])

    def static_state(self, zr: np.ndarray) -> np.ndarray:
        x = self.car.static_state(zr)
        pad = np.zeros(x.shape[:-1] + (self.n_states - self.n_car,))
        return np.concatenate([x, pad], axis=-1)
