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
from . import kernels
from .config import EnvConfig
from .metrics import EpisodeRecorder
from .observation import ObservationBuilder
from .outputs import OutputLayout, actuator_samples, fast_matrix, sample_outputs
from .reward import COST_TERMS, REWARD_TERMS, weight_vector
from .scenario import check_road_size, iso_road_length, iso_road_tracks, realize

#: The reset options: ISO 8608 class, road seed, speed (m/s) and vehicle field overrides (SI).
RESET_OPTIONS = ("road_class", "road_seed", "speed", "vehicle")
#: The per-corner info signals, in the order of the compact info rows (after the scalar signals).
_CORNER_SIGNALS = ("wheel_acceleration", "tire_force", "travel", "travel_rate", "actuator_force", "contact")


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
        self._all = np.arange(N, dtype=np.int64)
        self._all_full = True  # kept for callers; the kernels check the contact pattern of every env
        self._last_Y = np.zeros((N, self.layout.size))
        self._obs = np.zeros((N, self.obs.size), dtype=np.float32)
        self._setup_kernels()

    def _setup_kernels(self) -> None:
        """The integer and float parameters of the compiled kernels, and the per-parameter-set tables."""
        L, cfg, nc, K = self.layout, self.config, self.nc, self.K
        ip = np.zeros(kernels.N_IP, dtype=np.int64)
        act = cfg.actuator
        ip[kernels.I_MODE] = kernels.MODE_SEMI if self.semi_active else (
            kernels.MODE_RATE if act.rate_limit is not None else kernels.MODE_ACTIVE)
        nch = len(self.vehicle.comfort)
        values = {
            kernels.I_K: K, kernels.I_NS: L.n_state, kernels.I_NC: nc, kernels.I_NWARM: self.n_warm,
            kernels.I_STOPS: int(self._stops), kernels.I_FAST: 1, kernels.I_NCTRL: self.n_ctrl,
            kernels.I_Z: L.z.start, kernels.I_FEND: L.force_end.start, kernels.I_OBS: L.obs.start,
            kernels.I_NOBS: L.n_obs, kernels.I_ACC: L.acc.start, kernels.I_AW: L.aw.start,
            kernels.I_SQ0: L.squared.start, kernels.I_SQ1: L.squared.stop, kernels.I_MAX: L.maxima.start,
            kernels.I_CHK0: L.check.start, kernels.I_CHK1: L.check.stop, kernels.I_TRAVEL: L.travel.start,
            kernels.I_RATIO: L.ratio.start, kernels.I_RATE: L.rate.start, kernels.I_FORCE: L.force.start,
            kernels.I_AIR: L.air.start, kernels.I_WACC: L.wheel_acc.start, kernels.I_SIZE: L.size,
            kernels.I_NCH: nch, kernels.I_NT: len(REWARD_TERMS), kernels.I_NPREV: len(cfg.observation.preview),
        }
        for key, val in values.items():
            ip[key] = val
        self._ip = ip
        fp = np.zeros(kernels.N_FP)
        fp[kernels.F_MAXF] = act.max_force
        fp[kernels.F_RSTEP] = act.rate_limit * cfg.control_period if act.rate_limit is not None else 0.0
        if self.semi_active:
            fp[kernels.F_CMIN], fp[kernels.F_CMAX] = act.c_min, act.c_max
        self._fp = fp
        nt = len(REWARD_TERMS)
        self._info_at = (nt, nt + 3 + K, nt + 3 + K + nch - 1)
        self._n_info = self._info_at[2] + len(_CORNER_SIGNALS) * nc
        self._rot_keys = tuple(f"{ch.signal}_acceleration" for ch in self.vehicle.comfort[1:])
        n_prev = nc * len(cfg.observation.preview)
        self._prev_inv = self.obs._inv[len(self.obs._inv) - n_prev :].copy()
        self._noise = cfg.observation.noise > 0
        self._avg = np.ascontiguousarray(self._avg)
        self._ar = np.arange(K + 1)
        self._info = np.zeros((self.num_envs, self._n_info))
        self._signal_dict: dict[str, Any] | None = None
        self._clipped = np.zeros((self.num_envs, nc))
        self._scratch: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self.kernel_rows = 0  # env-periods taken by the compiled one-matrix path (the rest: exact steps)
        self._gphys: list[Physics] = []
        self._group = np.zeros(self.num_envs, dtype=np.int64)
        self._refresh_groups()

    def _refresh_groups(self) -> None:
        """Index the distinct parameter sets of the batch and stack their kernel tables."""
        pos: dict[int, int] = {}
        uniq: list[Physics] = []
        for ph in self.phys:
            if id(ph) not in pos:
                pos[id(ph)] = len(uniq)
                uniq.append(ph)
        if len(uniq) == 1:
            self._group[:] = 0
        else:
            self._group[:] = [pos[id(ph)] for ph in self.phys]
        if len(uniq) == len(self._gphys) and all(p is q for p, q in zip(uniq, self._gphys, strict=True)):
            return
        G, L, nc = len(uniq), self.layout, self.nc
        ns = L.n_state
        m_in = ns + 2 * nc + (self.K + 1) * nc + 1
        Ms = np.zeros((G, m_in, L.size))
        T = np.zeros((G, nc, ns))
        lo, hi, statics = np.empty((G, nc)), np.empty((G, nc)), np.empty((G, nc))
        full = np.empty(G, dtype=np.int64)
        fastok = np.zeros(G, dtype=np.bool_)
        for g, ph in enumerate(uniq):
            tm = ph.model.car.travel_map
            T[g, :, : tm.shape[1]] = tm
            lo[g], hi[g] = ph.travel_lo[:nc], ph.travel_hi[:nc]
            statics[g] = ph.model.static_loads
            full[g] = ph.model.full_contact
            if not (self.semi_active or ph.damper_curve):
                fastok[g] = True
                Ms[g] = self._fast_matrix(ph)
        self._gphys = uniq
        self._Ms, self._T, self._lo, self._hi, self._statics, self._full, self._fastok = \
            Ms, T, lo, hi, statics, full, fastok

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
        idx = np.asarray(idx, dtype=np.int64)
        self._one_physics = all(ph is self.phys[0] for ph in self.phys)
        self._refresh_groups()
        self.force[idx] = np.stack([self.phys[i].c_nominal for i in idx]) if self.semi_active else 0.0
        self.command[idx] = 0.0
        self.last_action[idx] = 0.0
        self.k[idx] = -(self.n_warm // self.K) - 1
        if not self.n_warm:
            self._rest_signals(idx)
        self.k[idx] += 1
        if self.n_warm:
            passive = self._passive_action(idx)
            self._advance(idx, passive, repeat=self.n_warm // self.K)  # warm-up: the passive car on its road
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
    def step(self, action: np.ndarray, idx: np.ndarray | None = None, arrays: bool = True
             ) -> tuple[np.ndarray, np.ndarray, dict[str, Any] | None]:
        """Advance envs ``idx`` (default all) one control period.

        Returns the observations of all envs, and the rewards and info arrays of ``idx`` (``arrays=False``:
        no info dict; :meth:`scalar_info` builds one env's).
        """
        idx = self._all if idx is None else np.asarray(idx, dtype=np.int64)
        a = np.asarray(check_action_type(action), dtype=np.float64)
        if a.shape != (len(idx), self.nc):
            raise ValueError(f"action must have shape {(len(idx), self.nc)}, got {np.shape(action)}")
        reward = self._advance(idx, a, action)
        if self._noise:
            self._update_observation(idx)
        if not arrays:
            return self._obs, reward, None
        info = dict(self.signals)
        info["clipped_action"] = self._clipped
        return self._obs, reward, info

    def _fast_matrix(self, phys: Physics) -> np.ndarray:
        M = phys.fast_cache.get(self._fast_key)
        if M is None:
            M = phys.fast_cache[self._fast_key] = fast_matrix(phys, self._decay, **self._out_kw)  # type: ignore[arg-type]
        return M

    def _advance(self, idx: np.ndarray, a: np.ndarray, action: Any = None, repeat: int = 1) -> np.ndarray:
        """One control period for envs ``idx``: state, signals, records; returns the rewards.

        ``action`` (the caller's, for messages) given: the step's checks (finite actions, inside the road).
        One compiled call (:func:`.kernels.begin`) commands the actuators and takes the one-matrix path
        where every tire stays on the road and no bump stop is touched; the other envs take the exact
        physics steps (:meth:`_slow`); :func:`.kernels.finish` then computes rewards, signals and records.
        ``repeat`` periods with the same action ``a`` (the warm-up) returns the last period's rewards.
        """
        K, nc, n = self.K, self.nc, len(idx)
        scratch = self._scratch.get(n)
        if scratch is None:
            scratch = self._scratch[n] = (np.empty(n, dtype=np.bool_), np.empty((n, nc)), np.empty((n, nc)))
        ok, target, prev = scratch
        Y = np.empty((n, self.layout.size))
        out = np.empty((n, nc + self._n_info + self._avg.shape[1] + 1))  # clipped, info, means, reward
        clipped, info = out[:, :nc], out[:, nc : nc + self._n_info]
        means, reward = out[:, nc + self._n_info : -1], out[:, -1]
        self._ip[kernels.I_FAST] = 1 if self.fast_path else 0
        if not a.flags.c_contiguous:
            a = np.ascontiguousarray(a)
        flags = kernels.WRITE_STATE | kernels.INC_K | (0 if self._noise else kernels.WRITE_OBS)
        rec = self.recorder
        code = kernels.period(idx, a, self._ip, self._fp, self.z, self.force, self.command, self.last_action,
                              self.zr, self.k, self.pattern, self._group, self._Ms, self._T, self._lo, self._hi,
                              self._full, self._fastok, Y, ok, target, prev, clipped, action is not None,
                              self._avg, self._weights, self._statics, rec.seat, rec.means, rec.maxima, rec.power,
                              rec.steps, info, means, reward, self._obs, self.preview, self._prev_inv, flags,
                              repeat)
        if code == kernels.PAST_ROAD:
            raise RuntimeError(
                f"env(s) {idx[self.k[idx] >= self.n_ctrl].tolist()} stepped past the episode's road "
                f"({self.n_ctrl} control steps = episode_duration {self.config.episode_duration} s); reset first "
                "or raise episode_duration"
            )
        if code == kernels.BAD_ACTION:
            raise ValueError(f"action must be finite, got {action!r}")
        self._clipped = clipped
        if code == kernels.NON_FINITE:
            self._raise_non_finite(idx, Y)
        done = int(self._ip[kernels.I_DONE])
        self.kernel_rows += n * done
        if code == kernels.OK_DONE:
            self._info, self._signal_dict, self._last_Y = info, None, Y
            return reward
        self.kernel_rows += n - code
        bad = np.flatnonzero(~ok)
        ii = idx[bad]
        zr = self.zr[ii[:, None], (self.n_warm + self.k[ii] * K)[:, None] + self._ar]  # (n_bad, K+1, nc)
        tb, pb = target[bad], prev[bad]
        for phys, rows in self._groups(ii):
            Y[bad[rows]] = self._slow(phys, ii[rows], rows, tb, pb, zr)
        reward = self._finish(idx, Y, flags)
        if repeat > done + 1:
            return self._advance(idx, a, action, repeat - done - 1)
        return reward

    def _finish(self, idx: np.ndarray, Y: np.ndarray, flags: int) -> np.ndarray:
        n = len(idx)
        info = np.empty((n, self._n_info))
        means = np.empty((n, self._avg.shape[1]))
        reward = np.empty(n)
        rec = self.recorder
        if not kernels.finish(idx, Y, self._ip, self._avg, self._weights, self._group, self._statics, self._lo,
                              self._hi, self.z, self.force, self.k, rec.seat, rec.means, rec.maxima, rec.power,
                              rec.steps, info, means, reward, self._obs, self.last_action, self.preview,
                              self._prev_inv, flags):
            self._raise_non_finite(idx, Y)
        self._info = info
        self._signal_dict = None
        self._last_Y = Y
        return reward

    def _raise_non_finite(self, idx: np.ndarray, Y: np.ndarray) -> None:
        bad = idx[~np.all(np.isfinite(Y[:, self.layout.z]), axis=1)]
        steps = self.k[bad].tolist()
        raise FloatingPointError(
            f"non-finite state at control step {steps[0] if len(set(steps)) == 1 else steps} of env(s) "
            f"{bad.tolist()} with parameters {self.params[int(bad[0])]!r}"
        )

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
        """Reward terms, info signals and records from the output rows of one control period (state,
        step counter and observation untouched)."""
        return self._finish(idx, Y, 0)

    @property
    def signals(self) -> dict[str, Any]:
        """The info arrays of the envs of the last step (built on first use from the compact info rows)."""
        if self._signal_dict is None:
            info, (nt, o_rot, o_blk) = self._info, self._info_at
            K, nc = self.K, self.nc
            terms = {name: info[:, j] for j, name in enumerate(REWARD_TERMS)}
            d: dict[str, Any] = {
                "reward_terms": terms,
                "cost": {**{name: terms[name] for name in COST_TERMS}, "bump_stop": info[:, nt]},
                "body_acceleration": info[:, nt + 1],
                "body_acceleration_samples": info[:, nt + 2 : nt + 2 + K],
                "weighted_acceleration": info[:, nt + 2 + K],
            }
            for j, ch in enumerate(self.vehicle.comfort[1:]):
                d[f"{ch.signal}_acceleration"] = info[:, o_rot + j]
            for j, key in enumerate(_CORNER_SIGNALS):
                d[key] = info[:, o_blk + j * nc : o_blk + (j + 1) * nc]
            d["contact"] = d["contact"] > 0.5
            self._signal_dict = d
        return self._signal_dict

    @signals.setter
    def signals(self, value: dict[str, Any]) -> None:
        self._signal_dict = value

    def scalar_info(self, row: int = 0) -> dict[str, Any]:
        """The info dict of env ``row`` of the last step (floats, and small arrays per corner), built from
        its compact info row without the intermediate arrays (the arrays are views of that row, which is
        new at every step)."""
        info = self._info[row]
        v = info.tolist()
        nt, o_rot, o_blk = self._info_at
        K, nc = self.K, self.nc
        terms = dict(zip(REWARD_TERMS, v[:nt], strict=True))
        out: dict[str, Any] = {
            "reward_terms": terms,
            "cost": {**{name: terms[name] for name in COST_TERMS}, "bump_stop": v[nt]},
            "body_acceleration": v[nt + 1],
            "body_acceleration_samples": info[nt + 2 : nt + 2 + K],
            "weighted_acceleration": v[nt + 2 + K],
        }
        for j, name in enumerate(self._rot_keys):
            out[name] = v[o_rot + j]
        for j, key in enumerate(_CORNER_SIGNALS[:-1]):
            out[key] = info[o_blk + j * nc : o_blk + (j + 1) * nc]
        out["contact"] = info[o_blk + 5 * nc : o_blk + 6 * nc] > 0.5
        out["clipped_action"] = self._clipped[row]
        return out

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
