"""The body's degrees of freedom, in one table: what each dof is, and every name derived from it.

A body dof is one entry of :data:`BODY_DOF_TABLE` (a :class:`BodyDof`). Everything named after a dof is derived
from the entry, so adding a dof is one entry here:

=============================  ==================================================================================
derived                        from
=============================  ==================================================================================
the state name (``zs``, ...)   ``symbol`` (:attr:`~.linear.LinearModel.dof_names`, the ``state`` observation)
a point's displacement         ``lever``: ``z(x, y) = sum_d lever_d(x, y) q_d`` (:func:`~.linear.point_row`, the
                               travel map, the seat's comfort row)
the body's inertia field       ``inertia`` (a field of :class:`~.parts.Body`, with its unit, label and bound; the
                               YAML ``body:`` keys; the mass-matrix diagonal)
whether the wheels hold it     ``support`` (the message when the axles cannot carry the dof)
the mode's name                ``mode`` (:data:`~suspension_env.analysis.modes.BODY_MODE_NAMES`)
the ISO 2631-1 seat channel    ``comfort`` (axis, weighting, factor; :data:`~.vehicle.ROTATIONAL_CHANNELS`), and
                               its reward term and default weight (``reward_weight``;
                               :data:`~suspension_env.envs.reward.REWARD_TABLE`, the ``reward:`` config keys, the
                               ``weighted_rms_<dof>`` episode metric, the ``<dof>_acceleration`` info key)
the rate sensor                ``rate_scale`` (a rotational dof's ``<dof>_rate`` sensor observation's scale)
the analysis outputs           the dof's name (``SimulationResult.<dof>``, ``<dof>_rate`` or ``<dof>_velocity``,
                               ``<dof>_acceleration``; the frequency response's ``<dof>`` and
                               ``<dof>_acceleration`` outputs)
=============================  ==================================================================================

``heave`` comes first and every body has it: its inertia is the body's mass, and the body point's motion (the
seat, the corners) is reported through it as the ``body_*`` signals rather than under its own name. The levers are
those of small rotations of a rigid body about its centre of gravity, ``x`` forward and ``y`` to the left (m):
heave moves every point by 1, pitch (positive nose-down) by ``-x``, roll (positive right side down) by ``+y``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Inertia:
    """The body's inertia of one dof: the :class:`~.parts.Body` field that holds it.

    Attributes
    ----------
    field : the field's name ("mass", "iy", "ix"), also its YAML key under ``body:``
    unit : its SI unit ("kg", "kg·m²")
    label : a short human label
    maximum : a plausible upper bound (for input forms; see :class:`~.units.Quantity`)
    """

    field: str
    unit: str
    label: str
    maximum: float


@dataclass(frozen=True)
class SeatChannel:
    """The ISO 2631-1 comfort channel of a rotational dof (Table 1, seated person, seat surface).

    Attributes
    ----------
    axis : the ISO 2631-1 axis ("ry", "rx")
    weighting : the frequency weighting ("We")
    factor : the multiplying factor k, m/rad (converts angular acceleration to the vibration total value's units)
    """

    axis: str
    weighting: str
    factor: float


@dataclass(frozen=True, eq=False)
class BodyDof:
    """One body degree of freedom and the names derived from it (see the module docstring).

    Attributes
    ----------
    name : the dof's name ("heave", "pitch", "roll"), as listed in ``body.dofs``
    unit : its unit ("m" or "rad")
    symbol : its state name ("zs", "theta", "phi")
    sign : the positive direction, in words
    lever : ``lever(x, y)``: the vertical displacement (m) of the body point ``(x, y)`` per unit of the dof
    lever_text : the lever as a formula, for the docs ("-x")
    inertia : the body field holding the dof's inertia
    support : what the axles need for the wheels to carry the dof (the error message's end)
    mode : the name of the dof's vibration mode
    comfort : its ISO 2631-1 seat channel, or None (then no reward term either)
    reward_weight : the default weight of its reward term (the factor squared, as written in the standard's table)
    rate_scale : the scale of its rate as a sensor observation (``<dof>_rate``, a gyro), rad/s; every rotational
        dof has one (> 0), a displacement dof none (0: its motion is observed at the body points)
    """

    name: str
    unit: str
    symbol: str
    sign: str
    lever: Callable[[float, float], float]
    lever_text: str
    inertia: Inertia
    support: str
    mode: str
    comfort: SeatChannel | None = None
    reward_weight: float = 0.0
    rate_scale: float = 0.0

    def __post_init__(self) -> None:
        if self.rotational != (self.rate_scale > 0):
            raise ValueError(f"body dof {self.name!r}: a rotational dof (rad) has a rate_scale, a displacement "
                             f"dof none; got unit {self.unit!r}, rate_scale {self.rate_scale!r}")

    @property
    def rotational(self) -> bool:
        """The dof is an angle (rad): its rate is ``<dof>_rate`` (not ``_velocity``)."""
        return self.unit == "rad"

    @property
    def rate_word(self) -> str:
        """"rate" for an angle, "velocity" for a displacement (``pitch_rate``, ``heave_velocity``)."""
        return "rate" if self.rotational else "velocity"


#: every body dof a vehicle may have, heave first (the order of ``body.dofs``, of the Body fields and of the
#: reward's comfort terms)
BODY_DOF_TABLE: tuple[BodyDof, ...] = (
    BodyDof("heave", "m", "zs", "up", lambda x, y: 1.0, "1",
            Inertia("mass", "kg", "Sprung mass", 1e5), "an axle", "bounce"),
    BodyDof("pitch", "rad", "theta", "nose-down", lambda x, y: -float(x), "-x",
            Inertia("iy", "kg·m²", "Pitch inertia Iy", 1e7), "axles at two positions at least", "pitch",
            comfort=SeatChannel("ry", "We", 0.40), reward_weight=0.16, rate_scale=0.5),
    BodyDof("roll", "rad", "phi", "right side down", lambda x, y: float(y), "y",
            Inertia("ix", "kg·m²", "Roll inertia Ix", 1e7), "an axle with two wheels (track > 0)", "roll",
            comfort=SeatChannel("rx", "We", 0.63), reward_weight=0.3969, rate_scale=0.5),
)

#: the body dofs by name
BODY_DOFS: dict[str, BodyDof] = {d.name: d for d in BODY_DOF_TABLE}

__all__ = ["BODY_DOFS", "BODY_DOF_TABLE", "BodyDof", "Inertia", "SeatChannel"]
