"""The vehicles of a core: the configured vehicle, and each env's parameter set and physics, drawn at its resets.

:class:`Fleet` is the model seam of :class:`~.core.SuspensionCore`: it loads the configured vehicle (a preset, a
file or a mapping, with ``vehicle_overrides``), checks the config's ``randomization`` and the ``vehicle`` reset
option against the vehicle's own override keys (:func:`~suspension_env.models.override_keys`: a flat parameter
class's fields, an axle vehicle's dotted ``body.<field>`` and ``axles.<axle>.<field>``), draws each episode's
parameter set and keeps every env's :class:`~suspension_env.models.Physics`. It knows nothing of the kernels,
the road or the reward.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..models import (
    STRUCTURED_FIELDS,
    Physics,
    VehicleParams,
    build_model,
    describe,
    load_vehicle,
    override_keys,
    params_from_dict,
    physics_for,
)
from ..validation import check_overrides
from .config import EnvConfig


class Fleet:
    """The N vehicles of one configuration.

    Parameters
    ----------
    config : validated environment configuration (its ``vehicle``, ``vehicle_overrides``, ``randomization``,
        ``seat``, ``physics_dt``, ``contact``)
    num_envs : batch size
    """

    def __init__(self, config: EnvConfig, num_envs: int) -> None:
        self.config = config
        vehicle = params_from_dict(config.vehicle, "vehicle") if isinstance(config.vehicle, dict) else config.vehicle
        #: the configured vehicle (nominal: what the controllers design for)
        self.base_params: VehicleParams = load_vehicle(vehicle, config.vehicle_overrides or None)
        self._keys = override_keys(self.base_params)
        self._accepted = set(override_keys(self.base_params, positions=True))
        self._layout = self._layout_of(self.base_params)
        bad = sorted(set(config.randomization) - self._accepted)
        if bad:
            raise ValueError(f"randomization: unknown vehicle field(s) {bad}; valid fields: {sorted(self._keys)}")
        self.check_randomization()
        #: the configured vehicle's description, with the comfort seat (checked against the corners)
        self.vehicle = describe(self.base_params, config.seat)
        self._dt, self._K = config.physics_dt, config.n_sub
        self._n = num_envs
        #: each env's parameter set and physics (the same objects while nothing is drawn; the physics are built
        #: by :meth:`build`, after the core's memory checks)
        self.params: list[VehicleParams] = [self.base_params] * num_envs
        self.phys: list[Physics] = []
        #: whether every env has the same physics (one group)
        self.one_physics = True
        #: whether a wheel may reach a bump stop (the configured vehicle's, or a randomized stop)
        self.stops = any(c.bump_stops is not None for c in build_model(self.base_params).corners) or any(
            k.rsplit(".", 1)[-1].startswith("bump_stops") for k in config.randomization)

    def build(self) -> None:
        """Every env's physics: the configured vehicle's (built once; its tables may be large, so the core
        checks their memory first)."""
        self.phys = [self.physics(self.base_params)] * self._n

    def physics(self, params: VehicleParams) -> Physics:
        """The cached physics of ``params`` at the config's step, sub-steps, contact and seat."""
        return physics_for(params, self._dt, self._K, self.config.contact, self.config.seat)

    def check_randomization(self) -> None:
        """Every vehicle a reset may draw is a valid one, checked now rather than at a reset: each range's ends
        with the other fields nominal, and all the lower and all the upper ends together."""
        rnd = self.config.randomization
        if not rnd:
            return
        trials = [({k: v[j]}, f"randomization.{k}: its {end} end {v[j]!r}") for k, v in rnd.items()
                  for j, end in ((0, "lower"), (1, "upper"))]
        if len(rnd) > 1:
            trials += [({k: v[j] for k, v in rnd.items()}, f"randomization: every range at its {end} end")
                       for j, end in ((0, "lower"), (1, "upper"))]
        for changes, what in trials:
            try:
                self._check_layout(load_vehicle(self.base_params, changes))
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{what} gives an invalid vehicle ({exc}); every value of a range must give a "
                                 f"valid vehicle") from None

    def _check_layout(self, params: VehicleParams) -> None:
        """A drawn vehicle is valid and has the configured one's layout: the batch's state, actions and
        observations are sized by its body dofs and wheels (their names, positions' sides and road tracks)."""
        layout, want = self._layout_of(params), self._layout
        if layout != want:
            raise ValueError(f"it changes the vehicle's layout (body dofs and wheels {want} to {layout}): a drawn or "
                             f"overridden vehicle keeps the configured one's dofs and wheels")

    @staticmethod
    def _layout_of(params: VehicleParams) -> tuple[tuple[str, ...], tuple[tuple[str, str], ...]]:
        """The body dofs and the wheels (corner name, road track) of the vehicle ``params`` builds."""
        model = build_model(params)
        return tuple(model.body_dofs), tuple((c.name, c.track) for c in model.corners)

    def check_overrides(self, overrides: Any) -> dict[str, Any]:
        """The ``vehicle`` reset option: a mapping of the vehicle's override keys to values in SI units."""
        keys = sorted(self._keys)
        example = f"{{{keys[0]!r}: ...}}" if keys else "{}"
        if not isinstance(overrides, dict):
            raise TypeError(f"options['vehicle'] must be a mapping of vehicle field overrides in SI units, e.g. "
                            f"{example} (fields: {keys}), got {type(overrides).__name__} {overrides!r}")
        bad = sorted(str(k) for k in set(overrides) - self._accepted)
        if bad:
            raise ValueError(f"options['vehicle']: unknown field(s) {bad}; valid fields: {keys}")
        out = check_overrides("options['vehicle']", overrides, STRUCTURED_FIELDS)
        try:
            self._check_layout(load_vehicle(self.base_params, out))
        except ValueError as exc:  # the vehicle's own check names the field; the layout check the change
            raise ValueError(f"options['vehicle']: {exc}") from None
        return out

    def draw(self, rngs: list[np.random.Generator], overrides: dict[str, Any] | None
             ) -> tuple[list[VehicleParams], list[Physics]]:
        """The parameter sets and physics of new episodes, one per generator: each randomized field drawn
        uniformly from its range (in the config's order), then ``overrides`` (checked by
        :meth:`check_overrides`) applied."""
        if not (self.config.randomization or overrides):  # every env the configured vehicle (nothing is drawn)
            nominal = self.physics(self.base_params)
            return [self.base_params] * len(rngs), [nominal] * len(rngs)
        params = [self._draw(rng, overrides) for rng in rngs]
        return params, [self.physics(p) for p in params]

    def _draw(self, rng: np.random.Generator, overrides: dict[str, Any] | None) -> VehicleParams:
        changes: dict[str, Any] = {k: float(rng.uniform(lo, hi)) for k, (lo, hi) in self.config.randomization.items()}
        if overrides:
            changes.update(overrides)
        return load_vehicle(self.base_params, changes) if changes else self.base_params

    def distinct_with(self, idx: np.ndarray, physics: list[Physics]) -> int:
        """How many distinct parameter sets the batch would hold with envs ``idx`` given ``physics``."""
        ids = [id(ph) for ph in self.phys]
        for i, ph in zip(idx, physics, strict=True):
            ids[int(i)] = id(ph)
        return len(set(ids))

    def assign(self, idx: np.ndarray, params: list[VehicleParams], physics: list[Physics]) -> None:
        """Envs ``idx`` take the parameter sets ``params`` and their ``physics``."""
        for i, p, ph in zip(idx, params, physics, strict=True):
            self.params[int(i)], self.phys[int(i)] = p, ph
        first = self.phys[0]
        self.one_physics = all(ph is first for ph in self.phys)

    def groups(self, idx: np.ndarray) -> list[tuple[Physics, np.ndarray]]:
        """Envs of ``idx`` grouped by parameter set: (physics, positions in idx)."""
        if self.one_physics:
            return [(self.phys[0], np.arange(len(idx)))]
        out: dict[int, tuple[Physics, list[int]]] = {}
        for j, i in enumerate(idx):
            ph = self.phys[int(i)]
            out.setdefault(id(ph), (ph, []))[1].append(j)
        return [(ph, np.asarray(js)) for ph, js in out.values()]

    @staticmethod
    def static_map(phys: Physics) -> np.ndarray:
        """``(nc, n_states)``: the state at rest in static equilibrium per unit road height under each wheel
        (the model's ``static_state``, which is linear in the heights; computed once per parameter set)."""
        G = phys.fast_cache.get("static_map")
        if G is None:
            G = phys.fast_cache["static_map"] = phys.model.static_state(np.eye(phys.model.car.n_corners))
        return G

    @classmethod
    def static_states(cls, phys: Physics, heights: np.ndarray) -> np.ndarray:
        """``(N, n_states)``: the states at rest in static equilibrium on the road ``heights`` ``(N, nc)`` under
        the wheels, ``heights @ static_map(phys)`` summed wheel by wheel in order, without fused multiply-adds:
        the same values for any number of rows. (A BLAS product's rounding depends on how many rows it is given: a
        vector env's rows then differed from their single envs by an ulp.)"""
        G = cls.static_map(phys)
        z = heights[:, :1] * G[0]
        for k in range(1, G.shape[0]):
            z += heights[:, k : k + 1] * G[k]
        return z
