"""The batched simulation shell shared by the single and the vector environments.

:class:`SuspensionCore` owns, for N vehicles of one configuration, the model state (car plus ISO 2631
filter states), the episode roads, the actuator state, the reward terms and the episode records; it
delegates the physics to :mod:`suspension_env.models`, the road to :mod:`.scenario`, the reward to
:mod:`.reward` and the observation to :mod:`.observation`. The single env is a core with N = 1.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from ..models import Physics, VehicleParams, build_model, describe, load_vehicle, physics_for
from ..roads import ISO8608
from ..validation import check_int, check_memory
from .config import EnvConfig
from .metrics import EpisodeRecorder
from .observation import ObservationBuilder
from .outputs import OutputLayout, actuator_samples, fast_matrix, sample_outputs
from .reward import COST_TERMS, REWARD_TERMS, weight_vector
from .scenario import check_road_size, iso_road_length, iso_road_tracks, realize

#: The reset options: ISO 8608 class, road seed, speed (m/s) and vehicle field overrides (SI).
RESET_OPTIONS = ("road_class", "road_seed", "speed", "vehicle")


class SuspensionCore:
    """N vehicles stepped together at the control period.

    Parameters
    ----------
    config : validated environment configuration
    num_envs : batch size
    """

    def __init__(self, config: EnvConfig, num_envs: int) -> None:
        num_envs = check_int("num_envs", num_envs, minimum=1)
        self.config = config
        self.num_envs = int(num_envs)
        vehicle = _from_mapping(config.vehicle) if isinstance(config.vehicle, dict) else config.vehicle
        self.base_params = load_vehicle(vehicle, config.vehicle_overrides or None)
        fields = {f.name for f in dataclasses.fields(self.base_params)}
        bad = sorted(set(config.randomization) - fields)
        if bad:
            raise ValueError(f"randomization: unknown vehicle field(s) {bad}; valid fields: {sorted(fields)}")
        self.vehicle = describe(self.base_params, config.seat)  # checks the seat against the corners
        allowed = ["both", *sorted({t for t in self.vehicle.tracks if t != "center"})]
        for i, ev in enumerate(config.road.events):  # a one-sided event needs a car with left and right tracks
            if ev.get("side", "both") not in allowed:
                raise ValueError(f"road.events[{i}].side must be one of {allowed} for this "
                                 f"{self.vehicle.kind.replace('_', ' ')}, got {ev['side']!r}")
        self.nc = self.vehicle.n_corners
        self.K = config.n_sub
        self.dt = config.physics_dt
        self.n_warm = int(round(config.warmup / config.physics_dt / self.K)) * self.K
        self.n_ctrl = config.n_steps
        self.n_samples = self.n_warm + self.n_ctrl * self.K
        self._check_sizes()
        self.semi_active = config.actuator.mode == "semi_active"
        n_filter = self._physics(self.base_params).model.n_states - build_model(self.base_params).n_states
        self.obs = ObservationBuilder(config, self.vehicle, n_filter)
        N, nc = self.num_envs, self.nc
        self.params: list[VehicleParams] = [self.base_params] * N
        self.phys: list[Physics] = [self._physics(self.base_params)] * N
        n = self.phys[0].model.n_states
        self.z = np.zeros((N, n))
        self.pattern = np.full(N, self.phys[0].model.full_contact, dtype=np.int64)
        self.k = np.zeros(N, dtype=np.int64)
        self.speed = np.zeros(N)
        self.road_class: list[str | None] = [None] * N
        self.roads: list[Any] = [None] * N  # the episode's road of each env (for rendering)
        self.x0 = np.zeros(N)  # m, leading-wheel position at the start of the warm-up
        self.zr = np.zeros((N, self.n_samples + 1, nc))
        self.preview = np.zeros((N, self.n_ctrl + 1, nc, len(config.observation.preview)))
        self.force = np.zeros((N, nc))  # actual actuator force (active) or coefficient (semi-active)
        self.command = np.zeros((N, nc))  # last commanded force (rate limit)
        self.last_action = np.zeros((N, nc))
        self.signals: dict[str, Any] = {}
        self.rngs: list[np.random.Generator] = [np.random.default_rng(0)] * N
        self.recorder = EpisodeRecorder(N, self.n_ctrl * self.K, nc, self.dt, config.travel_limit, self.n_warm,
                                        tuple(ch.term for ch in self.vehicle.comfort))
        lag = config.actuator.lag
        self._decay = np.exp(-np.arange(self.K + 1) * self.dt / lag) if lag > 0 else np.zeros(self.K + 1)
        self._ar = np.arange(self.K + 1)
        self.layout = OutputLayout(self.phys[0].model.n_states, self.K, nc, self.obs.n_noisy,
                                   len(self.vehicle.comfort), len(self.vehicle.rotational_dofs))
        self._avg = self.layout.averaging(tuple(ch.term for ch in self.vehicle.comfort))
        self._out_kw: dict[str, Any] = dict(dt=self.dt, layout=self.layout, obs_mode=self.obs.mode,
                            obs_inv_scale=1.0 / self.obs.scales[: self.obs.n_noisy],
                            max_force=config.actuator.max_force, travel_limit=config.travel_limit)
        kw = self._out_kw
        self._fast_key = (kw["obs_mode"], tuple(kw["obs_inv_scale"]), tuple(self._decay), kw["max_force"],
                          kw["travel_limit"], self.layout.n_state, self.layout.K, self.layout.nc, self.layout.n_obs,
                          self.layout.n_channels, self.layout.n_rot)
        self._weights = weight_vector(config.reward)
        self._one_physics = True
        self.fast_path = True  # one matrix product per control period where the model is linear
        self._stops = any(c.bump_stops is not None for c in build_model(self.base_params).corners) or any(
            k.startswith("bump_stops") for k in config.randomization)
        self._ones = np.ones((N, 1))
        self._all = np.arange(N)
        # the fast path's input rows [z, F, f_prev, zr_0..zr_K, 1]; state and actuator force live in it
        ns = self.z.shape[1]
        self._v = np.ones((N, ns + 2 * nc + (self.K + 1) * nc + 1))
        self._v[:, : ns + 2 * nc] = 0.0
        self.z = self._v[:, :ns]
        self.force = self._v[:, ns + nc : ns + 2 * nc]
        self._v_target = self._v[:, ns : ns + nc]
        self._v_road = self._v[:, ns + 2 * nc : -1]
        self._all_full = True  # every tire of every env on the road at the end of the last period
        self._last_Y = np.zeros((N, self.layout.size))
        self._obs = np.zeros((N, self.obs.size), dtype=np.float32)

    # ---- set-up ---------------------------------------------------------------------------------
    def _check_sizes(self) -> None:
        """Refuse, before anything is allocated, an episode whose arrays exceed ``validation.MAX_BYTES``: per
        env the road under each wheel and the seat acceleration at every physics sample, the preview heights at
        every control step and the ISO 8608 road's grid (x, height, slope per track); once, the temporaries of
        realizing one env's road (positions and heights under each wheel; about 7 values per sample for the
        episode metrics' Wk filter) and of synthesising the road."""
        cfg, N, nc = self.config, self.num_envs, self.nc
        S = self.n_samples + 1
        envs = f"num_envs {N} x " if N > 1 else ""
        samples = "(warmup + episode_duration) / physics_dt"
        terms: list[tuple[str, float, str, float]] = [(f"{envs}{samples}", N * S, "samples", nc + 1)]
        n_preview = len(cfg.observation.preview)
        if n_preview:
            terms.append((f"{envs}episode_duration / control_period x {n_preview} preview distances",
                          N * (self.n_ctrl + 1) * n_preview, "preview points", nc))
        v_max = cfg.road.speed_range[1]
        if cfg.road.kind == "iso8608":
            tracks = iso_road_tracks(cfg, self.vehicle)
            dx = float(ISO8608.dx)  # the grid spacing of the episode's ISO 8608 road (the class default)
            points = iso_road_length(cfg, self.vehicle, v_max, self.n_samples) / dx + 1
            margin = self.vehicle.wheelbase + 2.0
            terms.append((f"{envs}road length (road.speed_range[1] x (warmup + episode_duration) + "
                          f"max(observation.preview) + {margin:g} m) / dx {dx:g} m", N * points, "road grid points",
                          3 * tracks))
        terms.append((samples, S, "samples", max(3 * nc + 4, 7)))
        check_memory(terms, remedy="shorten episode_duration or warmup, raise physics_dt, or use fewer envs "
                                   "or preview distances")
        check_road_size(cfg, self.vehicle, v_max, self.n_samples, "road.speed_range[1]")

    def _physics(self, params: VehicleParams) -> Physics:
        return physics_for(params, self.dt, self.K, self.config.contact, self.config.seat)

    def _check_overrides(self, overrides: Any) -> dict[str, float]:
        """The ``vehicle`` reset option: a mapping of vehicle fields to values in SI units."""
        fields = sorted(f.name for f in dataclasses.fields(self.base_params))
        if not isinstance(overrides, dict):
            raise TypeError(f"options['vehicle'] must be a mapping of vehicle field overrides in SI units, e.g. "
                            f"{{'ks': 18000.0}} (fields: {fields}), got {type(overrides).__name__} {overrides!r}")
        bad = sorted(str(k) for k in set(overrides) - set(fields))
        if bad:
            raise ValueError(f"options['vehicle']: unknown field(s) {bad}; valid fields: {fields}")
        return dict(overrides)

    def _draw_params(self, rng: np.random.Generator, overrides: dict[str, float] | None) -> VehicleParams:
        p = self.base_params
        changes = {k: float(rng.uniform(lo, hi)) for k, (lo, hi) in self.config.randomization.items()}
        if overrides:
            fields = {f.name for f in dataclasses.fields(p)}
            bad = sorted(set(overrides) - fields)
            if bad:
                raise ValueError(f"options['vehicle']: unknown field(s) {bad}; valid fields: {sorted(fields)}")
            changes.update(overrides)
        return dataclasses.replace(p, **changes) if changes else p  # type: ignore[arg-type]

    def reset(
        self, idx: np.ndarray, rngs: list[np.random.Generator], options: dict[str, Any] | None = None
    ) -> None:
        """Start new episodes for the envs ``idx`` (warm-up included), env ``idx[j]`` drawing from ``rngs[j]``."""
        if options is not None and not isinstance(options, dict):
            raise TypeError(f"options must be a dict of reset options (keys {list(RESET_OPTIONS)}) or None, "
                            f"got {type(options).__name__} {options!r}")
        opts = dict(options or {})
        bad = sorted(str(k) for k in set(opts) - set(RESET_OPTIONS))
        if bad:
            raise ValueError(f"unknown reset option(s) {bad}; valid options: {list(RESET_OPTIONS)}")
        if opts.get("vehicle") is not None:
            opts["vehicle"] = self._check_overrides(opts["vehicle"])
        for i, rng in zip(idx, rngs, strict=True):
            self.rngs[int(i)] = rng
            params = self._draw_params(rng, opts.get("vehicle"))
            phys = self._physics(params)
            ep = realize(self.config, phys.vehicle, rng, self.n_samples, self.n_warm,
                         {k: v for k, v in opts.items() if k != "vehicle"})
            self.params[i] = params
            self.phys[i] = phys
            self.speed[i], self.road_class[i] = ep.speed, ep.road_class
            self.roads[i], self.x0[i] = ep.road, ep.x0
            self.zr[i] = ep.zr
            self.preview[i] = ep.preview
            self.z[i] = self.phys[i].model.static_state(ep.zr[0])
            self.pattern[i] = self.phys[i].model.full_contact
        idx = np.asarray(idx)
        self._one_physics = all(ph is self.phys[0] for ph in self.phys)
        self._all_full = self._one_physics and bool((self.pattern == self.phys[0].model.full_contact).all())
        self.force[idx] = np.stack([self.phys[i].c_nominal for i in idx]) if self.semi_active else 0.0
        self.command[idx] = 0.0
        self.last_action[idx] = 0.0
        self.k[idx] = -(self.n_warm // self.K) - 1
        if not self.n_warm:
            self._rest_signals(idx)
        self.k[idx] += 1
        if self.n_warm:
            passive = self._passive_action(idx)
            while np.any(self.k[idx] < 0):  # warm-up: the passive car on the episode's road
                self._advance(idx, passive)
        self.k[idx] = 0
        self.recorder.reset(idx, self.signals["body_acceleration"])
        self._update_observation(idx)

    def _rest_signals(self, idx: np.ndarray) -> None:
        """Signals of vehicles at rest in static equilibrium (episode start without warm-up)."""
        L, n = self.layout, len(idx)
        Y = np.zeros((n, L.size))
        Y[:, L.z] = self.z[idx]
        Y[:, L.ratio] = 1.0
        if self.obs.mode == "state":
            zr0 = self.zr[idx, self.n_warm]
            nx = self.phys[0].model.n_car
            measured = np.concatenate([self.z[idx, :nx], zr0, self.z[idx, nx:]], axis=1)
            Y[:, L.obs] = measured / self.obs.scales[: self.obs.n_noisy]
        self._signals(idx, Y)

    def _passive_action(self, idx: np.ndarray) -> np.ndarray:
        if not self.semi_active:
            return np.zeros((len(idx), self.nc))
        a = self.config.actuator
        c = np.stack([self.phys[i].c_nominal for i in idx])
        return np.clip(2 * (c - a.c_min) / (a.c_max - a.c_min) - 1, -1.0, 1.0)

    # ---- stepping --------------------------------------------------------------------------------
    def check_action(self, action: Any, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Validate an (n, nc) action in [-1, 1]; return (clipped, clipped amount)."""
        a = np.asarray(check_action_type(action), dtype=np.float64)
        if a.shape != (n, self.nc):
            raise ValueError(f"action must have shape {(n, self.nc)}, got {np.shape(action)}")
        if not np.isfinite(a.sum()):  # any NaN or inf makes the sum non-finite
            raise ValueError(f"action must be finite, got {action!r}")
        c = np.clip(a, -1.0, 1.0)
        return c, a - c

    def step(self, action: np.ndarray, idx: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
        """Advance envs ``idx`` (default all) one control period.

        Returns the observations of all envs, and the rewards and info arrays of ``idx``.
        """
        idx = self._all if idx is None else np.asarray(idx)
        a, clipped = self.check_action(action, len(idx))
        if self.k[idx].max() >= self.n_ctrl:
            raise RuntimeError(
                f"env(s) {idx[self.k[idx] >= self.n_ctrl].tolist()} stepped past the episode's road "
                f"({self.n_ctrl} control steps = episode_duration {self.config.episode_duration} s); reset first "
                "or raise episode_duration"
            )
        reward = self._advance(idx, a)
        self._update_observation(idx)
        info = dict(self.signals)
        info["clipped_action"] = clipped
        return self._obs, reward, info

    def _command(self, idx: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Commanded force (N, active) or damping coefficient (N*s/m, semi-active), (n, nc)."""
        cfg = self.config.actuator
        self.last_action[idx] = a
        if self.semi_active:
            return cfg.c_min + (a + 1.0) * 0.5 * (cfg.c_max - cfg.c_min)
        target = a * cfg.max_force
        if cfg.rate_limit is not None:
            step = cfg.rate_limit * self.config.control_period
            target = np.clip(target, self.command[idx] - step, self.command[idx] + step)
            self.command[idx] = target
        return target

    def _fast_matrix(self, phys: Physics) -> np.ndarray:
        M = phys.fast_cache.get(self._fast_key)
        if M is None:
            M = phys.fast_cache[self._fast_key] = fast_matrix(phys, self._decay, **self._out_kw)  # type: ignore[arg-type]
        return M

    def _advance(self, idx: np.ndarray, a: np.ndarray) -> np.ndarray:
        """One control period for envs ``idx``: state, signals, records; returns the rewards."""
        K, L = self.K, self.layout
        n = len(idx)
        if idx is self._all and self._all_full and self._one_physics and self.fast_path and not self.semi_active \
                and not self.phys[0].damper_curve:
            # the common case, without fancy indexing: the whole batch, one parameter set, linear
            k0 = int(self.k[0])
            if (self.k == k0).all():
                self._v_target[:] = self._command(idx, a)
                b = self.n_warm + k0 * K
                self._v_road[:] = self.zr[:, b : b + K + 1].reshape(n, -1)
                Yfast = self._v @ self._fast_matrix(self.phys[0])
                # every tire stays on the road (a NaN also fails here and takes the physics steps)
                ok = Yfast[:, L.check].min(axis=1) > 0.0
                if self._stops:  # and no bump stop is touched
                    ok &= self._inside_stops(self.phys[0], Yfast, self.z)
                if not ok.all():
                    slow = np.flatnonzero(~ok)
                    prev = self._v[:, self.z.shape[1] + self.nc : self.z.shape[1] + 2 * self.nc]
                    zr = self.zr[:, b : b + K + 1]
                    Yfast[slow] = self._slow(self.phys[0], slow, slow, self._v_target, prev, zr)
                    if not np.isfinite(Yfast[slow][:, L.z]).all():
                        bad = slow[~np.isfinite(Yfast[slow][:, L.z]).all(axis=1)]
                        raise FloatingPointError(
                            f"non-finite state at control step {k0} of env(s) {bad.tolist()} "
                            f"with parameters {self.params[int(bad[0])]!r}"
                        )
                    self._all_full = bool((self.pattern == self.phys[0].model.full_contact).all())
                self.z[:] = Yfast[:, L.z]
                self.force[:] = Yfast[:, L.force_end]
                reward = self._signals(idx, Yfast)
                self.k += 1
                return reward
        target = self._command(idx, a)
        prev = self.force[idx].copy()
        k0 = self.k[idx[0]]
        if np.all(self.k[idx] == k0):
            b = self.n_warm + int(k0) * K
            zr = self.zr[idx, b : b + K + 1]  # (n, K+1, nc)
        else:
            base = self.n_warm + self.k[idx] * K
            zr = self.zr[idx[:, None], base[:, None] + self._ar]
        Y: np.ndarray | None = None
        for phys, rows in self._groups(idx):
            ii = idx[rows]
            slow = rows
            if self.fast_path and not (self.semi_active or phys.damper_curve):
                v = np.concatenate([self.z[ii], target[rows], prev[rows], zr[rows].reshape(len(rows), -1),
                                    self._ones[: len(rows)]], axis=1)
                Yg = v @ self._fast_matrix(phys)
                ok = (self.pattern[ii] == phys.model.full_contact) & (Yg[:, L.check].min(axis=1) > 0.0)
                if self._stops:
                    ok &= self._inside_stops(phys, Yg, self.z[ii])
                if len(rows) == n:
                    Y = Yg
                else:
                    if Y is None:
                        Y = np.empty((n, L.size))
                    Y[rows] = Yg
                slow = rows[~ok]
            if Y is None:
                Y = np.empty((n, L.size))
            if slow.size:
                Y[slow] = self._slow(phys, idx[slow], slow, target, prev, zr)
            self.z[ii] = Y[rows, L.z]
        assert Y is not None
        if not np.isfinite(Y[:, L.z]).all():
            bad = idx[~np.all(np.isfinite(Y[:, L.z]), axis=1)]
            raise FloatingPointError(
                f"non-finite state at control step {self.k[bad].tolist()} of env(s) {bad.tolist()} "
                f"with parameters {self.params[int(bad[0])]!r}"
            )
        self.force[idx] = Y[:, L.force_end]
        self._all_full = bool((self.pattern == self.phys[0].model.full_contact).all()) if self._one_physics else False
        reward = self._signals(idx, Y)
        self.k[idx] += 1
        return reward

    def _slow(self, phys: Physics, ii: np.ndarray, rows: np.ndarray, target, prev, zr) -> np.ndarray:  # type: ignore[no-untyped-def]
        """The general path: physics steps with contact events and state-dependent forces."""
        K, nc = self.K, self.nc
        act = actuator_samples(target[rows], prev[rows], self._decay)
        z, p = self.z[ii], self.pattern[ii]
        Z = np.empty((len(ii), K, z.shape[1]))
        P = np.empty((len(ii), K), dtype=np.int64)
        forces = np.zeros((len(ii), K + 1, nc)) if self.semi_active else act
        zrr = zr[rows]
        for i in range(K):
            damping = (act[:, i] - phys.c_nominal) if self.semi_active else None
            z, p = phys.stepper.step(z, p, zrr[:, i], zrr[:, i + 1], forces[:, i], forces[:, i + 1], damping)
            Z[:, i], P[:, i] = z, p
        self.pattern[ii] = p
        return sample_outputs(phys, Z, P, act, zrr, semi_active=self.semi_active, **self._out_kw)  # type: ignore[arg-type]

    def _groups(self, idx: np.ndarray) -> list[tuple[Physics, np.ndarray]]:
        """Envs of ``idx`` grouped by parameter set: (physics, positions in idx)."""
        if self._one_physics:
            return [(self.phys[0], np.arange(len(idx)))]
        out: dict[int, tuple[Physics, list[int]]] = {}
        for j, i in enumerate(idx):
            ph = self.phys[int(i)]
            out.setdefault(id(ph), (ph, []))[1].append(j)
        return [(ph, np.asarray(js)) for ph, js in out.values()]

    def _signals(self, idx: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """Reward terms, info signals and records from the output rows of one control period."""
        L, nc = self.layout, self.nc
        nt = len(REWARD_TERMS)
        means = (Y[:, L.squared] ** 2) @ self._avg  # the reward terms, then per-corner load^2 and travel^2
        reward = -(means[:, :nt] @ self._weights)
        statics = self.phys[0].model.static_loads if self._one_physics else \
            np.stack([self.phys[int(i)].model.static_loads for i in idx])
        cols = list(REWARD_TERMS)
        last = slice(L.travel.stop - nc, L.travel.stop)
        cost = {name: means[:, cols.index(name)] for name in COST_TERMS}
        cost["bump_stop"] = self._bump_stop_fraction(idx, Y)
        self.signals = {
            "reward_terms": {name: means[:, j] for j, name in enumerate(cols)},
            "cost": cost,
            "body_acceleration": Y[:, L.seat.stop - 1],
            "body_acceleration_samples": Y[:, L.seat],  # at every physics sample of the step
            "weighted_acceleration": Y[:, L.channel(L.aw, 0).stop - 1],
        }
        for j, ch in enumerate(self.vehicle.comfort[1:], start=1):  # the rotational comfort channels
            self.signals[f"{ch.signal}_acceleration"] = Y[:, L.channel(L.acc, j).stop - 1]
        self.signals.update({
            "wheel_acceleration": Y[:, L.wheel_acc],
            "tire_force": statics * Y[:, L.ratio.stop - nc : L.ratio.stop],
            "travel": Y[:, last],
            "travel_rate": Y[:, L.rate.stop - nc : L.rate.stop],
            "actuator_force": Y[:, L.force.stop - nc : L.force.stop],
            "contact": Y[:, L.air.stop - nc : L.air.stop] < 0.5,
        })
        if idx is self._all and self.k[0] >= 0 and self._k_uniform():
            self.recorder.record_all(int(self.k[0]), Y, L, means)
        elif self.k[idx].min() >= 0:
            self.recorder.record(idx, self.k[idx], Y, L, means)
        elif self.k[idx].max() >= 0:
            live = self.k[idx] >= 0
            self.recorder.record(idx[live], self.k[idx][live], Y[live], L, means[live])
            self.recorder.record_seat(idx[~live], self.k[idx][~live], Y[~live], L)
        else:  # warm-up: only the seat acceleration is kept (the comfort filter runs through it)
            self.recorder.record_seat(idx, self.k[idx], Y, L)
        self._last_Y = Y
        return reward

    def _inside_stops(self, phys: Physics, Y: np.ndarray, z0: np.ndarray) -> np.ndarray:
        """Rows whose travel stays within the bump stops at the start and at every sample of the period
        (then the stop force is zero throughout and the linear core holds)."""
        t = Y[:, self.layout.travel]
        s0 = phys.model.travel(z0)
        nc = self.nc
        inside0 = ((s0 > phys.travel_lo[:nc]) & (s0 < phys.travel_hi[:nc])).all(axis=1)
        return np.asarray(inside0 & ((t > phys.travel_lo) & (t < phys.travel_hi)).all(axis=1))

    def _k_uniform(self) -> bool:
        return bool((self.k == self.k[0]).all())

    def _bump_stop_fraction(self, idx: np.ndarray, Y: np.ndarray) -> np.ndarray:
        if not self._stops:
            return np.zeros(len(idx))
        travel = Y[:, self.layout.travel].reshape(len(idx), self.K, self.nc)
        hit = np.zeros(travel.shape[:2], dtype=bool)
        for j, i in enumerate(idx):
            for c, corner in enumerate(self.phys[int(i)].model.car.corners):
                if corner.bump_stops is not None:
                    s = travel[j, :, c]
                    hit[j] |= (s > corner.bump_stops.extension) | (s < -corner.bump_stops.compression)
        return hit.mean(axis=1)

    def _update_observation(self, idx: np.ndarray) -> None:
        preview = None
        if self.config.observation.preview:
            preview = self.preview[idx, np.minimum(self.k[idx], self.preview.shape[1] - 1)]
        rngs = [self.rngs[int(i)] for i in idx] if self.config.observation.noise > 0 else None
        self._obs[idx] = self.obs.build(self._last_Y[:, self.layout.obs], self.last_action[idx], preview, rngs)

    def episode_metrics(self, i: int) -> dict[str, Any]:
        return self.recorder.metrics(i, int(self.k[i]) * self.K, self.phys[i].model.static_loads)


def _from_mapping(data: dict[str, Any]) -> VehicleParams:
    from ..models import params_from_dict

    return params_from_dict(data, "vehicle")


def check_action_type(action: Any, name: str = "action") -> np.ndarray:
    """``action`` as an array of real numbers: bools, complex numbers, strings and objects are refused
    (``TypeError`` naming ``name``) rather than cast."""
    try:
        a = np.asarray(action)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of real numbers in [-1, 1], got {action!r}") from None
    if a.dtype.kind not in "iuf":
        what = {"b": "bool", "c": "complex"}.get(a.dtype.kind, str(a.dtype))
        raise TypeError(f"{name} must be an array of real numbers in [-1, 1], got {what} values {action!r}")
    return a
