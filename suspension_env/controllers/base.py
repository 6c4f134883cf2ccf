"""What every baseline controller shares: the env's layout, the signal reader and SB3's ``predict``.

A controller is built from an environment (single or native vector, wrapped or not). It reads, once,
the vehicle, the actuator and the observation layout (channel names and scales), and then maps
observations to actions with Stable-Baselines3's signature::

    action, state = controller.predict(observation, state=None, episode_start=None, deterministic=True)

``observation`` is one observation ``(n,)`` or a batch ``(N, n)``; the action has shape ``(nc,)`` or
``(N, nc)`` in the env's ``[-1, 1]`` scaling (active: force / ``max_force``; semi-active: the damper
coefficient mapped linearly from ``[c_min, c_max]``), clipped to the action space as the env clips it.
The controllers are stateless, so ``state`` is returned unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..models import BODY_DOFS, LinearModel, Vehicle, VehicleParams, augmented_model, build_model
from ..models.augmented import AugmentedModel
from ..validation import check_finite_array


class MissingSignalError(ValueError):
    """A controller needs a signal that the env's observation mode does not provide."""


def _unwrap(env: Any) -> Any:
    u = getattr(env, "unwrapped", env)
    if not hasattr(u, "core"):
        raise TypeError(f"controllers are built from a suspension_env environment, got {type(env).__name__}")
    return u


@dataclass(frozen=True, eq=False)
class EnvLayout:
    """Everything a controller reads from the env, once, at construction.

    Attributes
    ----------
    config : the env's :class:`~suspension_env.envs.config.EnvConfig`
    params : the nominal vehicle (domain randomization is not seen by the controllers)
    vehicle : its description (dofs, corners, comfort channels);  car : its linear model
    nc : number of corners
    names, scales : observation channels (physical value = observation * scale)
    """

    config: Any
    params: VehicleParams
    vehicle: Vehicle
    car: LinearModel
    nc: int
    names: tuple[str, ...]
    scales: np.ndarray

    @classmethod
    def from_env(cls, env: Any) -> EnvLayout:
        u = _unwrap(env)
        core = u.core
        names = getattr(u, "observation_names", None)
        scales = getattr(u, "observation_scales", None)
        if names is None or scales is None:  # the vector env: the same builder as the single env
            names, scales = core.obs.names, core.obs.scales
        params = core.base_params
        return cls(config=core.config, params=params, vehicle=core.vehicle, car=build_model(params), nc=int(core.nc),
                   names=tuple(names), scales=np.asarray(scales, dtype=float))

    # ---- configuration shortcuts -------------------------------------------------------------
    @property
    def mode(self) -> str:
        return str(self.config.observation.mode)

    @property
    def semi_active(self) -> bool:
        return self.config.actuator.mode == "semi_active"

    @property
    def actuator(self) -> Any:
        return self.config.actuator

    @property
    def period(self) -> float:
        return float(self.config.control_period)

    @property
    def preview(self) -> tuple[float, ...]:
        return tuple(self.config.observation.preview)

    @property
    def suffixes(self) -> tuple[str, ...]:
        return self.vehicle.suffixes

    @property
    def c_nominal(self) -> np.ndarray:
        """The vehicle's linear damping per corner, N*s/m."""
        return self.car.c_susp.copy()

    @property
    def sprung_mass(self) -> np.ndarray:
        """Sprung mass carried by each corner, kg (static load / g minus the unsprung mass)."""
        return self.car.static_loads / self.car.g - np.array([c.mass for c in self.car.corners])

    def augmented_model(self) -> AugmentedModel:
        """Car plus comfort filters, built exactly as the env builds them (one per comfort channel)."""
        return augmented_model(self.params, self.config.seat)

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(name) from None


class SignalReader:
    """Physical signals from observation batches, by channel name.

    ``body_velocity`` and ``travel_rate`` come from the ``sensors`` channels or from the ``state``
    (car velocities mapped to the body points); the wheel velocity is their difference. ``state``
    returns the car-plus-filter state and the road height under each wheel (``state`` mode only);
    ``preview`` the road heights ahead (when the env observes them).
    """

    def __init__(self, layout: EnvLayout) -> None:
        self.layout = layout
        L = layout
        nd, nb = L.car.n_dof, len(L.car.body_dofs)
        self.n_obs = len(L.names)
        self._bp = L.car.travel_map[:, :nb]  # body-point coefficients of each corner
        self._S = L.car.travel_map
        self._sensor_idx: dict[str, list[int]] | None = None
        self._state_idx: tuple[list[int], list[int], list[int]] | None = None
        if L.mode == "sensors":
            self._sensor_idx = {key: [L.index(key + s) for s in L.suffixes] for key in ("body_velocity", "travel_rate")}
        else:
            dofs = [BODY_DOFS[d].symbol for d in L.vehicle.dofs] + ["z_wheel" + s for s in L.suffixes]
            car = [L.index(d) for d in dofs] + [L.index("d_" + d) for d in dofs]
            if len(car) != 2 * nd:
                raise ValueError(f"unexpected state layout: {L.names}")
            road = [L.index("z_road" + s) for s in L.suffixes]
            filt = sorted((i for i, n in enumerate(L.names) if n.startswith("filter_state_")),
                          key=lambda i: int(L.names[i].rsplit("_", 1)[1]))
            self._state_idx = (car, road, filt)
            # the columns as index arrays, made once: a list index is converted at every call (tens of us a step)
            self._x_cols, self._road_cols = np.array(car + filt, dtype=np.intp), np.array(road, dtype=np.intp)
        self._preview_idx = [[L.index(f"preview{s}_{d:g}m") for d in L.preview] for s in L.suffixes] if L.preview else []

    @property
    def state_columns(self) -> tuple[list[int], list[int], list[int]] | None:
        """Observation columns of ``(car states, road height under each wheel, comfort-filter states)`` in the
        augmented model's order (observation mode ``"state"``), or ``None`` in the other modes."""
        return self._state_idx

    def physical(self, obs: np.ndarray) -> np.ndarray:
        return np.asarray(obs, dtype=float) * self.layout.scales

    def body_velocity(self, phys: np.ndarray) -> np.ndarray:
        """Vertical velocity of the body point over each corner, m/s, (N, nc)."""
        if self._sensor_idx is not None:
            return phys[:, self._sensor_idx["body_velocity"]]
        car = self._car(phys)
        nd, nb = self.layout.car.n_dof, len(self.layout.car.body_dofs)
        return car[:, nd : nd + nb] @ self._bp.T

    def travel_rate(self, phys: np.ndarray) -> np.ndarray:
        """Suspension extension rate, m/s, (N, nc)."""
        if self._sensor_idx is not None:
            return phys[:, self._sensor_idx["travel_rate"]]
        nd = self.layout.car.n_dof
        return self._car(phys)[:, nd:] @ self._S.T

    def wheel_velocity(self, phys: np.ndarray) -> np.ndarray:
        """Vertical wheel velocity, m/s, (N, nc): body-point velocity minus extension rate."""
        return self.body_velocity(phys) - self.travel_rate(phys)

    def _car(self, phys: np.ndarray) -> np.ndarray:
        assert self._state_idx is not None
        return phys[:, self._state_idx[0]]

    def state(self, phys: np.ndarray, who: str) -> tuple[np.ndarray, np.ndarray]:
        """``(x, zr)``: car state followed by the comfort-filter states (the augmented model's order), and the
        road height under each wheel."""
        if self._state_idx is None:
            raise MissingSignalError(
                f"{who} needs the full model state (car states, road height under the wheels, comfort-filter states), "
                f"which observation mode 'state' provides; this env observes {self.layout.mode!r} "
                "(make the env with observation={'mode': 'state'})"
            )
        return phys[:, self._x_cols], phys[:, self._road_cols]

    def preview(self, phys: np.ndarray, who: str) -> np.ndarray:
        """Road heights ahead of each wheel, m, (N, nc, n_preview) at ``layout.preview`` distances."""
        if not self._preview_idx:
            raise MissingSignalError(
                f"{who} needs the road heights ahead of the wheels, which the observation option 'preview' "
                "provides (e.g. observation={'mode': 'state', 'preview': [0.5, 1.0, 1.5, 2.0]}, distances in m); "
                "this env observes no preview"
            )
        return np.stack([phys[:, idx] for idx in self._preview_idx], axis=1)


class Controller:
    """Base class: layout, signal reader, action scaling and SB3's ``predict``."""

    #: short name used by the evaluation tool
    name = "controller"
    #: reads the full model state (observation mode "state")
    needs_state = False
    #: reads the road ahead (observation.preview)
    needs_preview = False
    #: needs the one speed of its episodes (m/s)
    needs_speed = False
    #: keeps a memory in ``predict``'s ``state`` (pass it back; None starts an episode)
    recurrent = False
    #: cheap and stateless enough to run under a residual policy at every training step
    residual_base = True
    #: its action for a car depends on that car's observations and memory alone, deterministically, and costs
    #: little: ``tune`` may drive many designs' episodes side by side in one env (:mod:`~suspension_env.benchmark.designs`)
    design_batch = False

    def __init__(self, env: Any) -> None:
        self.layout = EnvLayout.from_env(env)
        self.reader = SignalReader(self.layout)
        self.nc = self.layout.nc
        self._core = _unwrap(env).core  # the env's speeds, for the controllers built for one speed

    # ---- action scaling ---------------------------------------------------------------------------
    def force_action(self, force: np.ndarray) -> np.ndarray:
        """Action of an active actuator commanding ``force`` (N), saturated at ``max_force``."""
        return np.clip(force / self.layout.actuator.max_force, -1.0, 1.0)

    def coefficient_action(self, c: np.ndarray) -> np.ndarray:
        """Action of a semi-active damper set to coefficient ``c`` (N*s/m), clipped to [c_min, c_max]."""
        a = self.layout.actuator
        return np.clip(2.0 * (c - a.c_min) / (a.c_max - a.c_min) - 1.0, -1.0, 1.0)

    def dissipative_coefficient(self, force: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """Damper coefficient realizing a desired force ``force`` (N) at extension rate ``rate`` (m/s).

        The device's force is ``-c * rate`` with ``c`` in ``[c_min, c_max]``: where the desired force
        dissipates (``force * rate < 0``) ``c = clip(-force / rate)``, elsewhere ``c_min`` (the closest a
        damper gets to zero force).
        """
        a = self.layout.actuator
        dissipative = force * rate < 0.0
        c = np.divide(-force, rate, out=np.full_like(force, a.c_min), where=dissipative)
        return np.clip(c, a.c_min, a.c_max)

    # ---- the SB3 interface ----------------------------------------------------------------------------
    def act(self, phys: np.ndarray) -> np.ndarray:
        """Actions ``(N, nc)`` in ``[-1, 1]`` from physical observations ``(N, n)``."""
        raise NotImplementedError

    @staticmethod
    def episode_flags(episode_start: Any, n: int) -> np.ndarray | None:
        """``episode_start`` as one bool per observation of a batch of ``n`` (``None`` stays ``None``);
        ``ValueError`` when it has another number of flags."""
        if episode_start is None:
            return None
        new = np.asarray(episode_start, dtype=bool).reshape(-1)
        if new.shape != (n,):
            raise ValueError(f"episode_start must have one flag per observation ({n}), got shape {new.shape}")
        return new

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """Action(s) for one observation ``(n,)`` or a batch ``(N, n)`` (Stable-Baselines3's signature)."""
        single, phys = self.physical_batch(observation)
        action = np.clip(self.act(phys), -1.0, 1.0).astype(np.float32)
        return (action[0] if single else action), state

    def physical_batch(self, observation: np.ndarray) -> tuple[bool, np.ndarray]:
        """``(single, phys)``: whether one observation was given, and the physical batch ``(N, n)``.

        A non-finite observation is refused (an action computed from it would be NaN), and so is, for a
        controller built for one speed (``needs_speed``), an env that drives at another one."""
        obs = np.asarray(observation, dtype=float)
        if obs.ndim not in (1, 2) or obs.shape[-1] != self.reader.n_obs:
            raise ValueError(f"observation must have shape ({self.reader.n_obs},) or (N, {self.reader.n_obs}), "
                             f"got {obs.shape}")
        check_finite_array("observation", obs)
        phys = self.reader.physical(obs[None] if obs.ndim == 1 else obs)
        if self.needs_speed:
            self.check_env_speed(len(phys))
        return obs.ndim == 1, phys

    def check_env_speed(self, n: int) -> None:
        """Refuse to act for a batch of ``n`` observations of the env this controller was built from while that
        env drives at another speed than the controller's ``speed`` (its preview or wheelbase delay is spaced
        for that one speed). Envs not yet reset (speed 0) and batches of another size are not checked."""
        speed = getattr(self, "speed", None)
        core = self._core
        if speed is None or int(getattr(core, "num_envs", -1)) != n:
            return
        driven = np.asarray(core.speed, dtype=float)
        bad = (driven > 0) & (np.abs(driven - speed) > 1e-9 * speed)
        if bad.any():
            v = float(driven[bad][0])
            raise ValueError(f"{type(self).__name__} was built for episodes at speed {speed:g} m/s ({speed * 3.6:g} "
                             f"km/h), but its env drives at {v:g} m/s ({v * 3.6:g} km/h): build it with "
                             f"speed={v:g}, or reset the env at {speed:g} m/s")

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.describe()})"

    def describe(self) -> str:
        return ""


def corner_values(value: Any, nc: int, name: str) -> np.ndarray:
    """A gain given as a number or one number per corner, as an (nc,) array of finite values >= 0."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number >= 0 or {nc} numbers >= 0 (one per corner), got {value!r}") from None
    check_finite_array(name, arr)
    if arr.ndim == 0:
        arr = np.full(nc, float(arr))
    if arr.shape != (nc,) or np.any(arr < 0):
        raise ValueError(f"{name} must be a number >= 0 or {nc} numbers >= 0 (one per corner), got {value!r}")
    return arr

