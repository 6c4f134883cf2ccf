"""Classical suspension controllers: passive, skyhook, groundhook and hybrid skyhook-groundhook.

Every law is first written as a desired actuator force per corner (N, positive pushes body and wheel
apart), computed from the body-point velocity ``v_b`` and the wheel velocity ``v_w`` (up positive):

* skyhook: a damper from the body to the sky, ``F = -c_sky * v_b``;
* groundhook: a damper from the wheel to the ground, ``F = c_ground * v_w`` (the actuator force acts
  on the wheel with the opposite sign, ``-F = -c_ground * v_w``);
* hybrid: ``F = alpha * F_sky + (1 - alpha) * F_ground``.

An active actuator (``actuator.mode="active"``) commands that force; it acts in parallel with the
car's passive spring and damper ``c_nom``. Because a body-to-wheel damper transmits the road's 4-8 Hz
content that Wk weights most, the active laws can also emulate a softer damper ``c_passive``: they add
``(c_nom - c_passive) * s'`` (``s'`` the extension rate), so that the controlled car is the spring,
a damper ``c_passive`` and the hook dampers. ``c_passive = c_nom`` gives the bare laws above
(``F = -c_sky v_b`` for skyhook). Defaults: skyhook and hybrid ``0.5 c_nom``, groundhook ``c_nom``.
The force is saturated at ``max_force`` (the env's action clipping).

A semi-active damper (``"semi_active"``) can only produce ``-c * s'`` with ``c`` in ``[c_min, c_max]``
and ``s' = v_b - v_w`` the extension rate, i.e. only forces that dissipate. Two realizations:

* ``law="continuous"`` (clipped): ``c = clip(-F / s', c_min, c_max)`` where ``F * s' < 0``, ``c_min``
  elsewhere; for skyhook that is ``c = clip(c_sky * v_b / (v_b - v_w))`` when ``v_b (v_b - v_w) > 0``;
* ``law="on_off"``: ``c_max`` where the desired force dissipates, ``c_min`` elsewhere.

In the semi-active hybrid each part contributes only where it dissipates on its own (the classical
hybrid of Ahmadian), so the sum always dissipates.

Default gains are damping ratios of each corner: ``c_sky = 2 * zeta_sky * sqrt(k * m_s)`` with the
suspension rate ``k`` and the sprung mass ``m_s`` the corner carries, ``c_ground = 2 * zeta_ground *
sqrt(kt * m_u)`` with the tire rate and the unsprung mass; pass ``c_sky`` / ``c_ground`` (N*s/m, a
number or one per corner) to set them directly.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..validation import check_real
from .base import Controller, corner_values

LAWS = ("continuous", "on_off")
#: the largest share of the vehicle's damping an active hook law may emulate (``passive_share``)
MAX_PASSIVE_SHARE = 3.0

#: default skyhook damping ratio (of the sprung mass on the suspension spring)
ZETA_SKY = 0.5
#: default groundhook damping ratio (of the unsprung mass on the tire)
ZETA_GROUND = 0.1


class Passive(Controller):
    """The passive car: zero force (active), or the vehicle's own damping coefficient (semi-active,
    clipped to ``[c_min, c_max]``)."""

    design_batch = True  # tune may drive its designs side by side (benchmark.designs)

    name = "passive"

    def act(self, phys: np.ndarray) -> np.ndarray:
        n = len(phys)
        if self.layout.semi_active:
            return np.tile(self.coefficient_action(self.layout.c_nominal), (n, 1))
        return np.zeros((n, self.nc))


class _VelocityFeedback(Controller):
    """A desired force from body and wheel velocities, realized by an active or a semi-active device."""

    design_batch = True  # tune may drive its designs side by side (benchmark.designs)

    #: default c_passive as a share of the vehicle's damping (active actuator)
    passive_share = 1.0

    def __init__(self, env: Any, law: str = "continuous", c_passive: Any = None,
                 passive_share: float | None = None) -> None:
        super().__init__(env)
        if law not in LAWS:
            raise ValueError(f"law must be one of {LAWS} (semi-active realization), got {law!r}")
        self.law = law
        c_nom = self.layout.c_nominal
        if passive_share is not None:
            if c_passive is not None:
                raise ValueError("give c_passive (N*s/m) or passive_share (of the vehicle's damping), not both")
            share = check_real("passive_share", passive_share)
            if not 0.0 <= share <= MAX_PASSIVE_SHARE:
                raise ValueError(f"passive_share must be in [0, {MAX_PASSIVE_SHARE:g}] (the share of the vehicle's "
                                 f"damping the active car keeps), got {passive_share!r}")
            self.passive_share = share
        self.c_passive = self.passive_share * c_nom if c_passive is None else corner_values(c_passive, self.nc, "c_passive")

    def hook_force(self, phys: np.ndarray) -> np.ndarray:
        """The hook law's force (N), (N, nc); semi-active: only its dissipative parts."""
        raise NotImplementedError

    def desired_force(self, phys: np.ndarray) -> np.ndarray:
        """Desired device force (N), (N, nc): the hook law, plus (active) the damping change to ``c_passive``."""
        force = self.hook_force(phys)
        if not self.layout.semi_active:
            force = force + (self.layout.c_nominal - self.c_passive) * self.reader.travel_rate(phys)
        return force

    def coefficient(self, phys: np.ndarray) -> np.ndarray:
        """Semi-active damper coefficient (N*s/m), (N, nc)."""
        force = self.desired_force(phys)
        rate = self.reader.travel_rate(phys)
        if self.law == "on_off":
            a = self.layout.actuator
            return np.where(force * rate < 0.0, a.c_max, a.c_min)
        return self.dissipative_coefficient(force, rate)

    def act(self, phys: np.ndarray) -> np.ndarray:
        if self.layout.semi_active:
            return self.coefficient_action(self.coefficient(phys))
        return self.force_action(self.desired_force(phys))


def _zeta(name: str, zeta: Any) -> float:
    z = check_real(name, zeta)
    if z < 0:
        raise ValueError(f"{name} must be a damping ratio >= 0, got {zeta!r}")
    return z


def _default_sky(ctrl: Controller, c_sky: Any, zeta: float) -> np.ndarray:
    zeta = _zeta("zeta_sky", zeta)
    if c_sky is None:
        L = ctrl.layout
        return 2.0 * float(zeta) * np.sqrt(L.car.k_susp * L.sprung_mass)
    return corner_values(c_sky, ctrl.nc, "c_sky")


def _default_ground(ctrl: Controller, c_ground: Any, zeta: float) -> np.ndarray:
    zeta = _zeta("zeta_ground", zeta)
    if c_ground is None:
        L = ctrl.layout
        mu = np.array([c.mass for c in L.car.corners])
        return 2.0 * float(zeta) * np.sqrt(L.car.kt * mu)
    return corner_values(c_ground, ctrl.nc, "c_ground")


class Skyhook(_VelocityFeedback):
    """Skyhook damping ``F = -c_sky * v_b`` (ideal active, or semi-active continuous / on-off).

    Parameters
    ----------
    env : the environment (single or vector)
    c_sky : skyhook coefficient, N*s/m (a number or one per corner); default ``2 zeta_sky sqrt(k m_s)``
    zeta_sky : damping ratio of the default ``c_sky`` (default 0.5: 1323 N*s/m for the sedan)
    law : semi-active realization, ``"continuous"`` (clipped) or ``"on_off"``
    c_passive : body-wheel damping the active car keeps, N*s/m (default: half the vehicle's)
    passive_share : the same as a share of the vehicle's damping, 0 to 3 (instead of ``c_passive``)
    """

    name = "skyhook"
    passive_share = 0.5

    def __init__(self, env: Any, c_sky: Any = None, zeta_sky: float = ZETA_SKY, law: str = "continuous",
                 c_passive: Any = None, passive_share: float | None = None) -> None:
        super().__init__(env, law, c_passive, passive_share)
        self.c_sky = _default_sky(self, c_sky, zeta_sky)

    def hook_force(self, phys: np.ndarray) -> np.ndarray:
        return -self.c_sky * self.reader.body_velocity(phys)

    def describe(self) -> str:
        return f"c_sky={self.c_sky.round(1).tolist()}, c_passive={self.c_passive.round(1).tolist()} N*s/m, law={self.law!r}"


class Groundhook(_VelocityFeedback):
    """Groundhook damping ``F = c_ground * v_w`` (the wheel sees ``-c_ground * v_w``).

    Parameters
    ----------
    env : the environment (single or vector)
    c_ground : groundhook coefficient, N*s/m; default ``2 zeta_ground sqrt(kt m_u)``
    zeta_ground : damping ratio of the default (default 0.1: 600 N*s/m for the sedan)
    law : semi-active realization, ``"continuous"`` or ``"on_off"``
    c_passive : body-wheel damping the active car keeps, N*s/m (default: the vehicle's)
    passive_share : the same as a share of the vehicle's damping, 0 to 3 (instead of ``c_passive``)
    """

    name = "groundhook"
    passive_share = 1.0

    def __init__(self, env: Any, c_ground: Any = None, zeta_ground: float = ZETA_GROUND, law: str = "continuous",
                 c_passive: Any = None, passive_share: float | None = None) -> None:
        super().__init__(env, law, c_passive, passive_share)
        self.c_ground = _default_ground(self, c_ground, zeta_ground)

    def hook_force(self, phys: np.ndarray) -> np.ndarray:
        return self.c_ground * self.reader.wheel_velocity(phys)

    def describe(self) -> str:
        return f"c_ground={self.c_ground.round(1).tolist()} N*s/m, law={self.law!r}"


class Hybrid(_VelocityFeedback):
    """Hybrid skyhook-groundhook ``F = alpha * (-c_sky v_b) + (1 - alpha) * c_ground v_w``.

    Parameters
    ----------
    env : the environment (single or vector)
    alpha : share of skyhook, in [0, 1] (1: skyhook, 0: groundhook; default 0.5)
    c_sky, zeta_sky, c_ground, zeta_ground : as for :class:`Skyhook` and :class:`Groundhook`
    law : semi-active realization, ``"continuous"`` or ``"on_off"``
    c_passive : body-wheel damping the active car keeps, N*s/m (default: half the vehicle's)
    passive_share : the same as a share of the vehicle's damping, 0 to 3 (instead of ``c_passive``)
    """

    name = "hybrid"
    passive_share = 0.5

    def __init__(self, env: Any, alpha: float = 0.5, c_sky: Any = None, zeta_sky: float = ZETA_SKY,
                 c_ground: Any = None, zeta_ground: float = ZETA_GROUND, law: str = "continuous",
                 c_passive: Any = None, passive_share: float | None = None) -> None:
        super().__init__(env, law, c_passive, passive_share)
        if isinstance(alpha, bool) or not isinstance(alpha, (int, float)) or not 0.0 <= alpha <= 1.0:
            raise ValueError(f"alpha must be a number in [0, 1] (share of skyhook), got {alpha!r}")
        self.alpha = float(alpha)
        self.c_sky = _default_sky(self, c_sky, zeta_sky)
        self.c_ground = _default_ground(self, c_ground, zeta_ground)

    def hook_force(self, phys: np.ndarray) -> np.ndarray:
        sky = -self.c_sky * self.reader.body_velocity(phys)
        ground = self.c_ground * self.reader.wheel_velocity(phys)
        if self.layout.semi_active:  # each part only where it dissipates by itself
            rate = self.reader.travel_rate(phys)
            sky = np.where(sky * rate < 0.0, sky, 0.0)
            ground = np.where(ground * rate < 0.0, ground, 0.0)
        return self.alpha * sky + (1.0 - self.alpha) * ground

    def describe(self) -> str:
        return (f"alpha={self.alpha}, c_sky={self.c_sky.round(1).tolist()}, c_ground={self.c_ground.round(1).tolist()} "
                f"N*s/m, law={self.law!r}")
