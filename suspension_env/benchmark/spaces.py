"""What ``tune`` may change in each classical controller: the registry of tuning spaces.

A controller's space is a tuple of :class:`Param`; each is one keyword argument of the controller's
constructor (a dotted name is a key of a mapping argument: ``reward.travel`` is ``reward={"travel": ...}``).
The LQRs' design weights are searched as multiples of the task env's own reward weights (log scale), so that
one space serves every task; the shipped reference records the absolute weights. A parameter that only applies
to one actuator mode says so (``actuator``): the hook laws' ``passive_share`` is the active car's, their
semi-active ``law`` the damper's.

Defined once, read by ``suspension-env tune``, :func:`suspension_env.benchmark.reference` and the docs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..controllers import CONTROLLERS


@dataclass(frozen=True)
class Param:
    """One tunable constructor argument.

    ``low``/``high`` bound a number (``log``: searched on a log scale; ``integer``: an int); ``choices`` lists
    the values of a categorical one. ``relative`` marks a reward weight searched as a multiple of the env's
    own weight of that term. ``actuator`` restricts it to ``"active"`` or ``"semi_active"`` envs. ``zero``: the
    value 0 (off) is also allowed below a log-scale range; the search samples the range, the polish that
    follows it may step from the lower bound to 0 (where a term's optimum is none of it).
    """

    name: str
    low: float | None = None
    high: float | None = None
    log: bool = False
    integer: bool = False
    choices: tuple[Any, ...] | None = None
    relative: bool = False
    actuator: str | None = None
    zero: bool = False
    help: str = ""

    def __post_init__(self) -> None:
        if self.choices is None and (self.low is None or self.high is None or not self.low < self.high):
            raise ValueError(f"tuning parameter {self.name}: a number needs low < high, got {self.low}, {self.high}")
        if self.log and (self.low is None or self.low <= 0):
            raise ValueError(f"tuning parameter {self.name}: a log-scale range needs low > 0")
        if self.zero and not self.log:
            raise ValueError(f"tuning parameter {self.name}: zero (off below the range) is for a log-scale range")
        if self.actuator not in (None, "active", "semi_active"):
            raise ValueError(f"tuning parameter {self.name}: actuator must be None, 'active' or 'semi_active'")


def _weights(*terms: str, key: str = "reward") -> tuple[Param, ...]:
    # the effort weight may be off (the comfort term already prices the force: the body's acceleration is the
    # force over the mass; the quarter car's tuned LQRs take 0) or large (the course's tuned LQR ran into a bound
    # of 30 x the reward's: an LQR that does less over bumps and potholes)
    return tuple(Param(f"{key}.{t}", 1 / 30, 1000.0 if t == "effort" else 30.0, log=True, relative=True,
                       zero=t == "effort", help=f"design weight of the reward's {t!r} term, as a multiple of the env's")
                 for t in terms)


_LQR_WEIGHTS = _weights("tire_load", "travel", "effort")
_SHARE = Param("passive_share", 0.0, 1.5, actuator="active",
               help="share of the vehicle's damping the active car keeps (the rest is emulated away)")
_LAW = Param("law", choices=("continuous", "on_off"), actuator="semi_active", help="the semi-active realization")
_SKY = Param("zeta_sky", 0.02, 5.0, log=True, help="skyhook damping ratio of the sprung mass")
# on these tasks the tuned ground damping is often none at all (off, below the log range)
_GROUND = Param("zeta_ground", 1e-4, 2.0, log=True, zero=True, help="groundhook damping ratio of the unsprung mass")

# the real-time MPC: its base LQR's design weights and its own sampling parameters, sized for the real-time budget
# (horizon <= 8 periods, <= 16 samples, the mean road future). benchmarks/mpc_timing.py times the costliest corner
# (rt_max) beside the defaults and the shipped tuned designs. At load 2.5-5, quarter_severe: p95 11.0 ms for 8 x 16,
# 7.1 ms for the defaults, 6.6 ms for its tuned 4 x 12 then; quarter_course: 5.5, 4.1 and 5.7 ms (its tuned 6 x 9
# then). The designs shipped now (samples held at 16): 5 x 16 and 6 x 16, p95 6.5 and 4.8 ms with three busy
# processes on the two cores, 1.9 and 0.95 ms on the quiet machine. Under
# a load of 5-8 the 8 x 16 corner measured 16.2 ms on quarter_severe: check a tuned design's p95 there. Its cost is
# the env's reward, not searched
_MPC_RT = (*_weights("tire_load", "travel", "effort", key="lqr_reward"),
           Param("horizon", 2, 8, integer=True, help="prediction horizon, control periods"),
           # log: a sampling MPC gains a little from each sample more, too little for a polish step of one sample
           # to see on the tuning episodes (quarter_course's 9 converged there; 16 returned +29.8 [+11.7, +48.0]
           # more on the held-out episodes). Samples are a compute budget: the shipped designs hold them at the
           # top of this range (tune --fix samples=16), whose p95 at their horizons fits the 10 ms period
           Param("samples", 4, 16, integer=True, log=True, help="candidate plans per step"),
           Param("noise", 0.05, 1.0, log=True, help="standard deviation of the action perturbations"),
           Param("noise_correlation", 0.0, 0.95, help="correlation of a perturbation between periods"),
           Param("temperature", 0.01, 1.0, log=True, help="MPPI temperature, relative to the costs' spread"),
           Param("terminal", 0.25, 4.0, log=True, help="weight of the base policy's cost-to-go at the horizon"),
           Param("terminal_cost", choices=("reward", "design"),
                 help="that cost-to-go priced by the env's reward or by the base LQR's design weights"))

#: controller name -> its tuning space (the controllers of :data:`suspension_env.controllers.CONTROLLERS`)
TUNING_SPACES: dict[str, tuple[Param, ...]] = {
    "skyhook": (_SKY, _SHARE, _LAW),
    "groundhook": (_GROUND, _SHARE, _LAW),
    "hybrid": (Param("alpha", 0.0, 1.0, help="the skyhook share of the hybrid law"), _SKY, _GROUND, _SHARE, _LAW),
    "lqr": _LQR_WEIGHTS,
    "lqr_preview": _LQR_WEIGHTS,
    "lqr_wheelbase": _LQR_WEIGHTS,
    "mpc_rt": _MPC_RT,
    "lookahead": (Param("candidates", 3, 31, integer=True, help="actions tried per step (odd: the grid holds 0)"),),
}

unknown = sorted(set(TUNING_SPACES) - set(CONTROLLERS))
if unknown:  # pragma: no cover - a registry typo
    raise RuntimeError(f"TUNING_SPACES names unknown controllers {unknown}")


def tunable_names() -> list[str]:
    """The controllers ``tune`` can tune."""
    return sorted(TUNING_SPACES)


def space_for(name: str, semi_active: bool) -> tuple[Param, ...]:
    """The tuning space of controller ``name`` on an env whose actuator is semi-active or not."""
    if name not in TUNING_SPACES:
        raise ValueError(f"--controller: {name!r} has no tuning space; tunable: {tunable_names()}")
    mode = "semi_active" if semi_active else "active"
    return tuple(p for p in TUNING_SPACES[name] if p.actuator in (None, mode))


def to_kwargs(values: dict[str, Any], space: tuple[Param, ...], env_weights: Any) -> dict[str, Any]:
    """The constructor keyword arguments of a point of ``space`` (``values`` by parameter name): relative reward
    weights become absolute (times ``env_weights``' own, a RewardConfig), dotted names nested mappings."""
    out: dict[str, Any] = {}
    for p in space:
        v = values[p.name]
        if p.relative:
            v = float(v) * float(getattr(env_weights, p.name.split(".", 1)[1]))
        elif p.integer:
            v = int(v)
        elif p.choices is None:
            v = float(v)
        if "." in p.name:
            head, key = p.name.split(".", 1)
            out.setdefault(head, {})[key] = v
        else:
            out[p.name] = v
    return out


def textbook_point(space: tuple[Param, ...], controller_defaults: dict[str, Any]) -> dict[str, Any]:
    """The untuned design as a point of ``space`` (relative weights 1, the constructor's defaults), or the
    parameters of it that lie inside the space (Optuna's enqueued first trial)."""
    point: dict[str, Any] = {}
    for p in space:
        if p.relative:
            point[p.name] = 1.0
            continue
        if p.name not in controller_defaults:
            continue
        v = controller_defaults[p.name]
        if p.choices is not None:
            if v in p.choices:
                point[p.name] = v
        elif v is not None and p.low <= v <= p.high:  # type: ignore[operator]
            point[p.name] = v
    return point


__all__ = ["TUNING_SPACES", "Param", "space_for", "textbook_point", "to_kwargs", "tunable_names"]
