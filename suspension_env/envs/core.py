"""The batched simulation shell shared by the single and the vector environments.

:class:`SuspensionCore` owns, for N vehicles of one configuration, the model state (car plus ISO 2631
filter states), the episode roads, the actuator state, the reward terms and the episode records. Its seams:
the vehicles and their parameter sets (:class:`.fleet.Fleet`), the compiled kernels' buffers
(:class:`.kernel_buffers.KernelBuffers`) and the step's info (:class:`.signals.InfoReader`); the road is
:mod:`.scenario`'s, the reward :mod:`.reward`'s and the observation :mod:`.observation`'s. The single env is a
core with N = 1.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
from typing import Any

import numba
import numpy as np

from ..models import Physics, VehicleParams, augmented_model, build_model
from ..models.physics import _physics as _physics_cache
from ..roads import ISO8608
from ..validation import check_int, check_memory, check_threads
from . import kernels
from .config import EnvConfig
from .fleet import Fleet
from .kernel_buffers import KernelBuffers
from .metrics import EpisodeRecorder
from .observation import ObservationBuilder
from .outputs import OutputLayout, actuator_samples, fast_matrix, sample_outputs
from .reward import weight_vector
from .scenario import check_options, check_road_size, iso_road_length, iso_road_tracks, realize
from .signals import InfoReader
from .threads import at_once

#: The reset options: ISO 8608 class, road seed, speed (m/s) and vehicle field overrides (SI).
RESET_OPTIONS = ("road_class", "road_seed", "speed", "vehicle")
#: Envs per call of the warm-up's lean periods (:meth:`SuspensionCore._warm_up`): their road and seat records
#: (200 kB an env at the defaults) are read and written a few samples a period, and a block's stay in cache from
#: one period to the next (about 40 % less time than 1024 envs together, measured).
_WARM_BLOCK = 128
#: The fewest envs of a call split into parts (:func:`.kernels.run_parts`, with ``num_threads`` > 1): two whole
#: chunks of rows (a part's rows start a chunk)
PARTS_MIN = 2 * kernels.CHUNK
#: Parts of such a call per thread (each of whole chunks): a part that stops early for the exact steps leaves its
#: thread to its next part, and the stopped parts go on together (:meth:`SuspensionCore._after`)
PARTS_PER_THREAD = 8
#: The fewest episodes of a reset whose roads are made in parts on ``num_threads`` threads (:mod:`.threads`)
REALIZE_PARTS_MIN = 16


class SuspensionCore:
    """N vehicles stepped together at the control period.

    Parameters
    ----------
    config : validated environment configuration
    num_envs : batch size
    num_threads : the threads of a wide call (:func:`.kernels.run_parts`, :data:`PARTS_MIN` cars or more) and of a wide
        reset's roads (:mod:`.threads`, :data:`REALIZE_PARTS_MIN` episodes or more); 1: one
    """

    def __init__(self, config: EnvConfig, num_envs: int, num_threads: int = 1) -> None:
        num_envs = check_int("num_envs", num_envs, minimum=1)
        self.config = config
        self.num_envs = int(num_envs)
        self.num_threads = check_threads(num_threads)
        self.fleet = fleet = Fleet(config, self.num_envs)  # the vehicles: checks randomization and the seat
        self.vehicle = fleet.vehicle
        if config.road.tracks is not None and not any(t != "center" for t in self.vehicle.tracks):
            raise ValueError(f"road.tracks sets how the left and right ISO 8608 tracks of a two-track vehicle "
                             f"relate; this {self.vehicle.kind.replace('_', ' ')} runs on one track (remove "
                             f"road.tracks), got {config.road.tracks!r}")
        allowed = ["both", *sorted({t for t in self.vehicle.tracks if t != "center"})]
        fixed = config.road.events if isinstance(config.road.events, tuple) else ()  # drawn layouts lie on both
        for i, ev in enumerate(fixed):  # a one-sided event needs a car with left and right tracks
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
        n_state = augmented_model(self.base_params, config.seat).n_states
        self.obs = ObservationBuilder(config, self.vehicle, n_state - build_model(self.base_params).n_states)
        self.layout = OutputLayout(n_state, self.K, self.nc, self.obs.n_noisy, len(self.vehicle.comfort),
                                   len(self.vehicle.rotational_dofs))
        self._check_tables(self.num_envs if config.randomization else 1)  # before the physics of the step is built
        N, nc = self.num_envs, self.nc
        fleet.build()
        n = self.phys[0].model.n_states
        self.z = np.zeros((N, n))
        self.pattern = np.full(N, self.phys[0].model.full_contact, dtype=np.int64)
        self.k = np.zeros(N, dtype=np.int64)
        self.speed = np.zeros(N)
        self.road_class: list[str | None] = [None] * N
        self.roads: list[Any] = [None] * N  # the episode's road of each env (for rendering)
        self.road_events: list[tuple[dict[str, Any], ...]] = [()] * N  # the episode's events (fixed or drawn)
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
        self._avg = self.layout.averaging(tuple(ch.term for ch in self.vehicle.comfort))
        self._out_kw: dict[str, Any] = dict(dt=self.dt, layout=self.layout, obs_mode=self.obs.mode,
                            obs_inv_scale=1.0 / self.obs.scales[: self.obs.n_noisy],
                            max_force=config.actuator.max_force, travel_limit=config.travel_limit)
        kw = self._out_kw
        self._fast_key = (kw["obs_mode"], tuple(kw["obs_inv_scale"]), tuple(self._decay), kw["max_force"],
                          kw["travel_limit"], self.layout.n_state, self.layout.K, self.layout.nc, self.layout.n_obs,
                          self.layout.n_channels, self.layout.n_rot)
        self._weights = weight_vector(config.reward)
        self._stops = fleet.stops
        self._all = np.arange(N, dtype=np.int64)
        self._obs = np.zeros((N, self.obs.size), dtype=np.float32)
        self._state_builder: ObservationBuilder | None = None  # state_observation's layout, built on first use
        self._setup_kernels()

    def _setup_kernels(self) -> None:
        """The compiled kernels' buffers (:class:`.kernel_buffers.KernelBuffers`): the core's per-env arrays become
        views of them; the per-parameter-set tables."""
        cfg, nc, K = self.config, self.nc, self.K
        act = cfg.actuator
        rot_keys = tuple(f"{ch.signal}_acceleration" for ch in self.vehicle.comfort[1:])
        self._info = InfoReader(K, nc, rot_keys)  # the compact info row's blocks and how to read them
        n_prev = nc * len(cfg.observation.preview)
        rec = self.recorder
        floats = {kernels.Fp.MAX_FORCE: act.max_force,
                  kernels.Fp.RATE_STEP: act.rate_limit * cfg.control_period if act.rate_limit is not None else 0.0}
        if self.semi_active:
            floats.update({kernels.Fp.C_MIN: act.c_min, kernels.Fp.C_MAX: act.c_max})
        mode = kernels.MODE_SEMI if self.semi_active else (
            kernels.MODE_RATE if act.rate_limit is not None else kernels.MODE_ACTIVE)
        kb = self._kb = KernelBuffers(
            self.layout, mode=mode, n_warm=self.n_warm, n_ctrl=self.n_ctrl, stops=self._stops,
            n_preview=len(cfg.observation.preview), averaging=self._avg, floats=floats, weights=self._weights,
            prev_inv=self.obs._inv[len(self.obs._inv) - n_prev :].copy(), info_blocks=self._info.blocks,
            arrays={"k": self.k, "pattern": self.pattern, "steps": rec.steps, "z": self.z, "force": self.force,
                    "command": self.command, "last": self.last_action, "zr": self.zr, "preview": self.preview,
                    "seat": rec.seat, "means": rec.means, "maxima": rec.maxima, "power": rec.power},
            parts=self.num_threads * PARTS_PER_THREAD if self.num_threads > 1 and self.num_envs >= PARTS_MIN else 1,
            threads=self.num_threads)
        v = kb.views
        self.k, self.pattern, rec.steps = v["k"], v["pattern"], v["steps"]
        self.z, self.force, self.command, self.last_action = v["z"], v["force"], v["command"], v["last"]
        self.zr, self.preview = v["zr"], v["preview"]
        rec.seat, rec.means, rec.maxima, rec.power = v["seat"], v["means"], v["maxima"], v["power"]
        self._ip = ip = kb.ip
        self._noise = cfg.observation.noise > 0
        self._ar = np.arange(K + 1)
        self._signal_dict: dict[str, Any] | None = None
        # the settings of an ordinary step (the warm-up and the exact path change them for their call only)
        self._flags = kernels.WRITE_STATE | kernels.INC_K | (0 if self._noise else kernels.WRITE_OBS)
        ip[kernels.Ip.FLAGS] = self._flags
        self._commit(np.zeros_like(kb.new_out(self.num_envs)), self.num_envs)  # the last step's output
        # a core of one (the single env): its action buffer (the kernels' own: every call of a core of one is on its
        # one env, so a step writes only its action), output size, the span of its reward and the compact head of its
        # info row in the output buffer, its observation row and its step counter (k[0] as a Python int)
        o1 = kb.offsets(self.num_envs)
        self._shape1, self._a1, self._size1 = (nc,), kb.actions[:1], o1["end"][0]
        self._a1row = self._a1[0]
        # the reward, then the head of the info row that holds the compact info (kernels.info_layout)
        self._slice1 = slice(o1["reward"][0], o1["info"][0] + self._info.compact_width) if self.num_envs == 1 \
            else slice(0, 0)
        self._run1: Any = None  # kernels.run's compiled function for the single env's arguments (kernels.entry_point)
        self._obs0 = self._obs[0]
        self._k1 = 0
        self._info_signals = self.config.info_signals
        self._out1 = np.zeros(self._size1)
        self._compact_info = self._info.compact_row_after(1)
        self._refresh_groups()

    def _refresh_groups(self) -> None:
        """Index the distinct parameter sets of the batch and stack their kernel tables (a new table buffer where
        they change: the single env's kernel arguments are made again)."""
        kb = self._kb
        kb.set_groups(self.phys, lambda ph: None if self.semi_active or ph.damper_curve else self._fast_matrix(ph))
        self._args1 = (kb.I, kb.F, kb.G, self._out1, self._obs)

    @property
    def _gphys(self) -> list[Physics]:
        """The distinct parameter sets of the batch, in the order of the kernels' tables."""
        return self._kb.physics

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

    def _check_tables(self, sets: int) -> None:
        """Refuse, before it is built, a one-matrix map of the control period (:func:`~.outputs.fast_matrix`:
        ``inputs x outputs`` per parameter set, both growing with ``control_period / physics_dt``) whose
        building exceeds ``validation.MAX_BYTES``: the stacked maps of ``sets`` parameter sets with their
        working copy, about four maps of temporaries while one is built (measured: 5 to 7 maps of peak memory
        for one set) and, with ``randomization``, the maps the physics cache keeps of the vehicles of earlier
        episodes (one per parameter set, up to its size)."""
        if self.semi_active:
            return  # the semi-active car takes the exact steps only: no map is built
        L, K, nc = self.layout, self.K, self.nc
        m_in = L.n_state + 2 * nc + (K + 1) * nc + 1
        inputs = (f"(state {L.n_state} + (control_period / physics_dt {K} + 3) x {nc} corners + 1) inputs"
                  f" x {L.size} outputs")
        stack = f"{sets} parameter sets x " if sets > 1 else ""
        terms = [(f"the one-matrix map of a control period: {stack}{inputs}, and a working copy", sets * m_in,
                  "inputs", 2 * L.size),
                 ("its temporaries while one is built (4 maps)", m_in, "inputs", 4 * L.size)]
        if self.config.randomization:
            kept = int(_physics_cache.cache_info().maxsize or 0)
            terms.append((f"randomization: the maps of the last {kept} vehicles drawn, kept by the physics cache",
                          kept * m_in, "inputs", L.size))
        check_memory(terms, remedy=f"raise physics_dt (now {self.config.physics_dt:g} s) or lower control_period"
                                   + (", or drop randomization" if self.config.randomization else ""))

    # ---- the vehicles (:class:`.fleet.Fleet`) ----------------------------------------------------
    @property
    def base_params(self) -> VehicleParams:
        """The configured vehicle (nominal: what the controllers design for)."""
        return self.fleet.base_params

    @property
    def params(self) -> list[VehicleParams]:
        """Each env's parameter set of its episode."""
        return self.fleet.params

    @property
    def phys(self) -> list[Physics]:
        """Each env's physics of its episode."""
        return self.fleet.phys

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
        fleet = self.fleet
        if opts.get("vehicle") is not None:
            opts["vehicle"] = fleet.check_overrides(opts["vehicle"])
        idx = np.asarray(idx, dtype=np.int64)
        params, physics = fleet.draw(rngs, opts.get("vehicle"))
        sets = fleet.distinct_with(idx, physics)
        if sets > len(self._kb.physics):  # more parameter sets than the tables hold: their memory first
            self._check_tables(sets)
        # realize checks the options before it writes a road: a refused reset leaves the envs as they were
        vehicles, road_opts = [ph.vehicle for ph in physics], {k: v for k, v in opts.items() if k != "vehicle"}
        parts = self.num_threads if len(idx) >= REALIZE_PARTS_MIN else 1
        if parts == 1:
            episodes = realize(self.config, vehicles, rngs, self.n_samples, self.n_warm, road_opts, self.zr,
                               self.preview, idx)
        else:  # the roads in parts on as many threads, the options checked for all of them first
            check_options(self.config, vehicles, self.n_samples, road_opts)
            cut = [len(idx) * t // parts for t in range(parts + 1)]
            made = at_once([functools.partial(realize, self.config, vehicles[a:b], rngs[a:b], self.n_samples,
                                              self.n_warm, road_opts, self.zr, self.preview, idx[a:b])
                            for a, b in itertools.pairwise(cut)])
            episodes = [ep for part in made for ep in part]
        for i, rng in zip(idx, rngs, strict=True):
            self.rngs[int(i)] = rng
        fleet.assign(idx, params, physics)
        for i, ep in zip(idx, episodes, strict=True):
            self.speed[i], self.road_class[i] = ep.speed, ep.road_class
            self.roads[i], self.x0[i], self.road_events[i] = ep.road, ep.x0, ep.events
            self.pattern[i] = self.phys[i].model.full_contact
        for phys, rows in fleet.groups(idx):  # at rest in static equilibrium on the road under the wheels
            self.z[idx[rows]] = fleet.static_states(phys, self.zr[idx[rows], 0])
        self._refresh_groups()
        self.force[idx] = np.stack([self.phys[i].c_nominal for i in idx]) if self.semi_active else 0.0
        self.command[idx] = 0.0
        self.last_action[idx] = 0.0
        self.k[idx] = -(self.n_warm // self.K) - 1
        if not self.n_warm:
            self._rest_signals(idx)
        self.k[idx] += 1
        if self.n_warm:
            self._warm_up(idx)
        self.k[idx] = 0
        self._k1 = 0
        # the seat acceleration at the episode's start: the last (warm-up or rest) call's info rows, without the
        # info arrays of core.signals
        self.recorder.reset(idx, self._view("info")[:, self._info.blocks["body_acceleration"].start])
        self._update_observation(idx)

    def _rest_signals(self, idx: np.ndarray) -> None:
        """Signals of vehicles at rest in static equilibrium (episode start without warm-up)."""
        L, n = self.layout, len(idx)
        self._commit(self._kb.new_out(n), n)
        Y = np.zeros((n, L.size))
        Y[:, L.z] = self.z[idx]
        Y[:, L.ratio] = 1.0
        if self.obs.mode == "state":
            Y[:, L.obs] = self._state_channels(idx, self.zr[idx, self.n_warm]) / self.obs.scales[: self.obs.n_noisy]
        self._set_y(np.arange(n), Y)
        self._finish(idx, 0)

    def _warm_up(self, idx: np.ndarray) -> None:
        """The warm-up of envs ``idx``: the passive car on its road for ``n_warm`` samples. The periods before the
        last are lean (:func:`.kernels.run`), in blocks of :data:`_WARM_BLOCK` envs while they take the one-matrix
        path (a block's road and records stay in cache from one period to the next), the envs left together
        from the first block that takes an exact step (each such period is a call from Python); in parts
        (``num_threads`` > 1) one call, whose parts are its blocks; the last period gives every env's whole output."""
        passive = self._passive_action(idx)
        periods = self.n_warm // self.K
        n, b = len(idx), 0
        if periods > 1 and self.fast_path and not self.semi_active and self._kb.parts == 1:  # in parts: one call
            while b + _WARM_BLOCK < n:
                rows = self.kernel_rows
                self._advance(idx[b : b + _WARM_BLOCK], passive[b : b + _WARM_BLOCK], repeat=periods - 1, lean=True)
                b += _WARM_BLOCK
                if self.kernel_rows - rows < _WARM_BLOCK * (periods - 1):
                    break
        if periods > 1 and b < n:
            self._advance(idx[b:], passive[b:], repeat=periods - 1, lean=True)
        self._advance(idx, passive)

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
        a = check_action_type(action)
        if a.shape != (len(idx), self.nc):
            raise ValueError(f"action must have shape {(len(idx), self.nc)}, got {np.shape(action)}")
        self._advance(idx, a, action)  # the kernels' action buffer takes it as float64 (KernelBuffers.call)
        reward = self._view("reward")
        if self._noise:
            self._update_observation(idx)
        if not arrays:
            return self._obs, reward, None
        if not self.config.info_signals:
            return self._obs, reward, self.compact_signals()
        info = dict(self.signals)
        info["clipped_action"] = self._view("clipped")
        return self._obs, reward, info

    def _fast_matrix(self, phys: Physics) -> np.ndarray:
        M = phys.fast_cache.get(self._fast_key)
        if M is None:
            M = phys.fast_cache[self._fast_key] = fast_matrix(phys, self._decay, **self._out_kw)  # type: ignore[arg-type]
        return M

    @property
    def fast_path(self) -> bool:
        """Whether the one-matrix path is taken where it applies (False: exact physics steps everywhere)."""
        return bool(self._ip[kernels.Ip.FAST])

    @fast_path.setter
    def fast_path(self, value: bool) -> None:
        self._ip[kernels.Ip.FAST] = 1 if value else 0

    @property
    def kernel_rows(self) -> int:
        """Env-periods taken by the compiled one-matrix path (the rest took the exact physics steps)."""
        return int(self._ip[kernels.Ip.KROWS])

    def _commit(self, out: np.ndarray, n: int) -> None:
        """Make ``out`` (a call on ``n`` envs) the last step's output: its info, signals and rows."""
        self._out, self._out_n, self._signal_dict = out, n, None

    def _chunks(self) -> tuple[np.ndarray, np.ndarray]:
        """The last step's output rows as the kernels hold them (:func:`.kernels.out_offsets`): the whole chunks
        ``(chunks, size, CHUNK)``, row ``r`` at ``[r // CHUNK, :, r % CHUNK]``, and the rest ``(size, rows)``."""
        n, C = self._out_n, kernels.CHUNK
        start, size = self._kb.offsets(n)["Y"]
        whole = n // C * C
        buf = self._out[start : start + n * size]
        return buf[: whole * size].reshape(n // C, size, C), buf[whole * size :].reshape(size, n - whole)

    def _y(self, cols: slice = slice(None)) -> np.ndarray:
        """The columns ``cols`` of the last step's output rows, ``(n, width)`` (a copy)."""
        head, rest = self._chunks()
        h = head[:, cols, :]
        return np.concatenate([h.transpose(0, 2, 1).reshape(-1, h.shape[1]), rest[cols].T])

    def _set_y(self, rows: np.ndarray, values: np.ndarray) -> None:
        """Write the last step's output rows ``rows`` (``values (len(rows), size)``)."""
        head, rest = self._chunks()
        C = kernels.CHUNK
        inside = rows < head.shape[0] * C
        r = rows[inside]
        head[r // C, :, r % C] = values[inside]
        rest[:, rows[~inside] - head.shape[0] * C] = values[~inside].T

    def _view(self, name: str) -> np.ndarray:
        """Block ``name`` of the last step's output buffer: (n, width), or (n,) for ``ok`` and ``reward`` (not
        ``Y``, held in chunks: :meth:`_y`)."""
        n = self._out_n
        start, width = self._kb.offsets(n)[name]
        v = self._out[start : start + n * width]
        return v if name in ("ok", "reward") else v.reshape(n, width)

    def _advance(self, idx: np.ndarray, a: np.ndarray, action: Any = None, repeat: int = 1, lean: bool = False) -> None:
        """One control period for envs ``idx``: state, signals, records (the rewards: ``_view("reward")``).

        ``action`` (the caller's, for messages) given: the step's checks (finite actions, inside the road).
        One compiled call (:func:`.kernels.run`) commands the actuators and takes the one-matrix path
        where every tire stays on the road and no bump stop is touched, and then computes rewards, signals
        and records; the other envs take the exact physics steps (:meth:`_slow`), then :func:`.kernels.finish`
        runs on all rows. ``repeat`` periods with the same action ``a`` (the warm-up) leave the last period's
        output; ``lean`` (the warm-up's periods before its last): every period lean (:func:`.kernels.run`), no
        reward, info or observation.
        """
        n, kb = len(idx), self._kb
        out = kb.new_out(n)
        kb.call(idx, a)
        parts = kb.parts > 1 and n >= PARTS_MIN
        if action is None or repeat != 1:
            ip = self._ip
            ip[kernels.Ip.CHECK], ip[kernels.Ip.REPEAT], ip[kernels.Ip.LEAN] = action is not None, repeat, lean
            try:
                code = self._run_parts(out) if parts else kernels.run(kb.I, kb.F, kb.G, out, self._obs)
            finally:
                ip[kernels.Ip.CHECK], ip[kernels.Ip.REPEAT], ip[kernels.Ip.LEAN] = 1, 1, 0
        else:
            code = self._run_parts(out) if parts else kernels.run(kb.I, kb.F, kb.G, out, self._obs)
        if code:
            self._after(code, idx, a, action, repeat, out, lean, parts)
        else:
            self._out, self._out_n, self._signal_dict = out, n, None

    def _run_parts(self, out: np.ndarray) -> int:
        """:func:`.kernels.run_parts` of the call in the kernels' buffers on ``num_threads`` of Numba's threads (the
        calling thread's count of Numba's threads set for the call, then set back)."""
        kb, threads = self._kb, numba.get_num_threads()
        numba.set_num_threads(self.num_threads)
        try:
            return int(kernels.run_parts(kb.I, kb.F, kb.G, out, self._obs))
        finally:
            numba.set_num_threads(threads)

    def _after(self, code: int, idx: np.ndarray, a: np.ndarray, action: Any, repeat: int, out: np.ndarray,
               lean: bool = False, parts: bool = False) -> None:
        """A period that did not complete on the one-matrix path: an error, or rows for the exact steps (of
        the call, or of each part of :func:`.kernels.run_parts` that stopped; those that did not are done)."""
        if code == kernels.PAST_ROAD:
            raise RuntimeError(
                f"env(s) {idx[self.k[idx] >= self.n_ctrl].tolist()} stepped past the episode's road "
                f"({self.n_ctrl} control steps = episode_duration {self.config.episode_duration} s); reset first "
                "or raise episode_duration"
            )
        if code == kernels.BAD_ACTION:
            raise ValueError(f"action must be finite, got {action!r}")
        self._commit(out, len(idx))
        n, ints = len(idx), self._kb.I
        # (code, first row, rows, periods done) of the call, or of each part that stopped (its header)
        stopped = [(code, 0, n, int(self._ip[kernels.Ip.DONE]))] if not parts else [
            (int(ints[h + kernels.Ip.CODE]), int(ints[h + kernels.Ip.ROW0]), int(ints[h + kernels.Ip.NIDX]),
             int(ints[h + kernels.Ip.DONE]))
            for h in range(kernels.N_IP, kernels.N_IP * (self._kb.parts + 1), kernels.N_IP)
            if ints[h + kernels.Ip.CODE] != kernels.OK_DONE]
        if any(c == kernels.NON_FINITE for c, *_ in stopped):
            self._raise_non_finite(idx)
        K = self.K
        flags = (self._flags | kernels.LEAN) if lean else self._flags
        ok, target, prev = self._view("ok"), self._view("target"), self._view("prev")
        # the rows of the exact steps, of every stopped part together (each row's steps and finish are its own)
        bad = np.concatenate([lo + np.flatnonzero(ok[lo : lo + m] == 0.0) for _, lo, m, _ in stopped])
        ii = idx[bad]
        zr = self.zr[ii[:, None], (self.n_warm + self.k[ii] * K)[:, None] + self._ar]  # (n_bad, K+1, nc)
        tb, pb = target[bad], prev[bad]
        Y = np.empty((len(bad), self.layout.size))
        for phys, rows in self.fleet.groups(ii):
            Y[rows] = self._slow(phys, ii[rows], rows, tb, pb, zr)
        self._set_y(bad, Y)
        if len(bad) == n:  # no row of the call was finished: all of them here
            self._finish(idx, flags)
        else:  # the kernel finished the others (kernels.SKIP_BAD)
            self._finish_rows(idx, bad, Y, flags)
        # the periods left (the warm-up's), once every stopped row is finished: the rows of all the stopped parts
        # together (in parts again where they are enough), as many periods as the fewest left, until none is left
        left = [(lo, m, repeat - done - 1) for _, lo, m, done in stopped if repeat > done + 1]
        while left:
            most = min(r for *_, r in left)
            rows = np.concatenate([np.arange(lo, lo + m) for lo, m, _ in left])
            self._advance(idx[rows], a[rows], action, most, lean)
            left = [(lo, m, r - most) for lo, m, r in left if r > most]

    def _finish(self, idx: np.ndarray, flags: int) -> None:
        """:func:`.kernels.finish` on the output rows of the last call (rewards, signals, records) of envs ``idx``."""
        ip, kb = self._ip, self._kb
        ip[kernels.Ip.FLAGS] = flags
        kb.call(idx, None)
        try:
            good = kernels.run_finish(kb.I, kb.F, kb.G, self._out, self._obs)
        finally:
            ip[kernels.Ip.FLAGS] = self._flags
        if not good:
            self._raise_non_finite(idx)
        self._signal_dict = None

    def _finish_rows(self, idx: np.ndarray, bad: np.ndarray, Y: np.ndarray, flags: int) -> None:
        """:func:`.kernels.finish` of the rows ``bad`` of the last call (of envs ``idx``) alone, from their output
        rows ``Y``: in an output buffer of their own (each row's results are those of the row in any chunk), whose
        rewards, info rows and means are then those rows' of the call's buffer."""
        out, n = self._out, self._out_n
        self._commit(self._kb.new_out(len(bad)), len(bad))
        self._set_y(np.arange(len(bad)), Y)
        self._finish(idx[bad], flags)
        rows = {name: self._view(name) for name in ("reward", "info", "means")}
        self._commit(out, n)
        for name, values in rows.items():
            self._view(name)[bad] = values

    def _raise_non_finite(self, idx: np.ndarray) -> None:
        bad = idx[~np.all(np.isfinite(self._y(self.layout.z)), axis=1)]
        steps = self.k[bad].tolist()
        raise FloatingPointError(
            f"non-finite state at control step {steps[0] if len(set(steps)) == 1 else steps} of env(s) "
            f"{bad.tolist()} with parameters {self.params[int(bad[0])]!r}"
        )

    def _slow(self, phys: Physics, ii: np.ndarray, rows: np.ndarray, target, prev, zr) -> np.ndarray:  # type: ignore[no-untyped-def]
        """The general path: physics steps with contact events and state-dependent forces."""
        K = self.K
        act = actuator_samples(target[rows], prev[rows], self._decay)
        zrr = zr[rows]
        if self.semi_active:  # the device's damping of each step, held at its value at the step's start
            Z, P = phys.stepper.steps_unchecked(self.z[ii], self.pattern[ii], zrr, np.zeros_like(zrr),
                                                np.ascontiguousarray(act[:, :K] - phys.c_nominal))
        else:
            Z, P = phys.stepper.steps_unchecked(self.z[ii], self.pattern[ii], zrr, act, None)
        self.pattern[ii] = P[:, -1]
        return sample_outputs(phys, Z, P, act, zrr, semi_active=self.semi_active, **self._out_kw)  # type: ignore[arg-type]

    @property
    def observations(self) -> np.ndarray:
        """The observations of every env after the last step or reset, ``(N, n_obs)`` float32 (the core's own
        buffer, overwritten by the next step: copy what is kept)."""
        return self._obs

    @property
    def signals(self) -> dict[str, Any]:
        """The info arrays of the envs of the last step (built on first use from the compact info rows): those
        of :meth:`compact_signals` and the per-step signal arrays."""
        if self._signal_dict is None:
            self._signal_dict = self._info.arrays(self._view("info"))
        return self._signal_dict

    @signals.setter
    def signals(self, value: dict[str, Any]) -> None:
        self._signal_dict = value

    def compact_signals(self) -> dict[str, Any]:
        """The info arrays without the per-step signal arrays (``info_signals`` off): the reward terms, the
        cost and the body accelerations of the envs of the last step (views of the compact info rows)."""
        return self._info.compact(self._view("info"))

    def scalar_info(self, row: int = 0) -> dict[str, Any]:
        """The info dict of env ``row`` of the last step (floats; with ``info_signals`` also small arrays per
        corner), built from its compact info row without the intermediate arrays (the arrays are views of
        the step's output buffer, which is new at every step)."""
        offsets, out = self._kb.offsets(self._out_n), self._out
        start, width = offsets["info"]
        start += row * width
        res = self._info.row(out[start : start + width], self.config.info_signals)
        if self.config.info_signals:
            cs = offsets["clipped"][0] + row * self.nc
            res["clipped_action"] = out[cs : cs + self.nc]
        return res

    def step_one(self, action: Any) -> tuple[np.ndarray, float, bool, dict[str, Any]]:
        """The single env's step (a core of one): ``(observation, reward, truncated, info)``.

        The same checks and the same compiled call as :meth:`step`, without the batch's generality: the
        reward and the compact info come out of the step's output buffer in one ``tolist``."""
        a = np.asarray(action)
        if a.dtype.kind not in "iuf":
            check_action_type(action)  # raises, naming the type
        if a.shape != self._shape1:
            raise ValueError(f"action must have shape {self._shape1}, got {a.shape}")
        self._a1row[...] = a  # float64 (1, nc); the kernel checks that it is finite
        # the info of a compact step holds floats only: its output buffer can be reused (core.signals, built
        # from it on demand, then lasts until the next step); with info_signals the arrays are views of it
        args = self._args1  # (the arenas, the output buffer, the observations): _refresh_groups
        if self._info_signals:
            args = (*args[:3], np.empty(self._size1), args[4])
        out = args[3]
        run = self._run1
        if run is None:  # the first step: the dispatcher compiles or loads the kernel, then its function is kept
            code = kernels.run(*args)
            self._run1 = kernels.entry_point(kernels.run, args)
        else:
            code = run(*args)
        if code:
            self._after(code, self._all, self._a1, action, 1, out)
        else:
            self._out, self._signal_dict = out, None
        if self._noise:
            self._update_observation(self._all)
        self._k1 = k = self._k1 + 1
        if self._info_signals:
            return self._obs0.copy(), float(out[self._slice1.start]), k >= self.n_ctrl, self.scalar_info(0)
        v = out[self._slice1].tolist()  # the reward, the head of the info row
        return self._obs0.copy(), v[0], k >= self.n_ctrl, self._compact_info(v)

    def _state_channels(self, idx: np.ndarray, zr: np.ndarray) -> np.ndarray:
        """The state observation's measured channels of envs ``idx`` (SI, unscaled): car state, road height
        ``zr`` under each wheel, comfort-filter states."""
        nx = self.phys[0].model.n_car
        return np.concatenate([self.z[idx, :nx], zr, self.z[idx, nx:]], axis=1)

    def _preview_now(self, idx: np.ndarray) -> np.ndarray | None:
        """The road heights ahead of each wheel of envs ``idx`` at their current control step (None: no preview)."""
        if not self.config.observation.preview:
            return None
        return self.preview[idx, np.minimum(self.k[idx], self.preview.shape[1] - 1)]

    def _update_observation(self, idx: np.ndarray) -> None:
        preview = self._preview_now(idx)
        rngs = [self.rngs[int(i)] for i in idx] if self.config.observation.noise > 0 else None
        self._obs[idx] = self.obs.build(self._y(self.layout.obs), self.last_action[idx], preview, rngs)

    def state_observation(self) -> np.ndarray:
        """What an env of this config observing mode ``"state"`` would observe now, ``(N, n)`` float32.

        The car state, the road height under each wheel and the comfort-filter states (noise-free), then the
        last action and the preview heights where the config observes a preview: the layout of
        :class:`~.observation.ObservationBuilder` in mode ``"state"``, whatever this env observes. This is
        privileged information for a policy that observes the sensors: the teacher's input when such a policy
        imitates a controller that needs the state (:mod:`agents.imitation`)."""
        builder = self._state_builder
        if builder is None:
            obs = dataclasses.replace(self.config.observation, mode="state", noise=0.0)
            n_filter = self.z.shape[1] - self.phys[0].model.n_car
            builder = self._state_builder = ObservationBuilder(dataclasses.replace(self.config, observation=obs),
                                                               self.vehicle, n_filter)
        idx = self._all
        zr = self.zr[idx, self.n_warm + self.k * self.K]  # the road under the wheels at the current control step
        measured = self._state_channels(idx, zr) / builder.scales[: builder.n_noisy]
        return builder.build(measured, self.last_action, self._preview_now(idx)).astype(np.float32)

    def episode_metrics(self, i: int) -> dict[str, Any]:
        return self.recorder.metrics(i, int(self.k[i]) * self.K, self.phys[i].model.static_loads)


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
