"""The packed buffers of the compiled kernels (:mod:`.kernels`) for N envs of one configuration.

The kernels take three arenas instead of forty arrays (Numba's call overhead is per argument): the integer
arena (the parameters :class:`~.kernels.Ip`, the indices of a call's envs, the per-env integers, the column
tables), the state arena (a call's actions, every per-env array the kernels read and write) and the tables (of
the parameter sets, and the constants). :class:`KernelBuffers` builds them once, hands the per-env arrays back
as views of the state arena (the core's arrays are those views), stacks the tables of the batch's parameter sets
and sizes the output buffer of a call; :meth:`KernelBuffers.call` writes a call's envs and actions.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from . import kernels
from .kernels import Ip
from .outputs import OutputLayout
from .reward import REWARD_TERMS

if TYPE_CHECKING:
    from ..models import Physics

#: The per-env integers of the integer arena and the slots of their offsets.
INT_ARRAYS = {"k": Ip.O_K, "pattern": Ip.O_PATTERN, "group": Ip.O_GROUP, "steps": Ip.O_STEPS}
#: The per-env arrays of the state arena and the slots of their offsets.
STATE_ARRAYS = {"z": Ip.O_Z, "force": Ip.O_FORCE, "command": Ip.O_COMMAND, "last": Ip.O_LAST, "zr": Ip.O_ZR,
                "preview": Ip.O_PREVIEW, "seat": Ip.O_SEAT, "means": Ip.O_RMEANS, "maxima": Ip.O_RMAX,
                "power": Ip.O_RPOWER}
#: The blocks of the compact info row whose starts the kernels read, and their slots.
INFO_SLOTS = {"bump_stop": Ip.INFO_BUMP, "body_acceleration": Ip.INFO_ACC, "body_acceleration_samples": Ip.INFO_SAMPLES,
              "weighted_acceleration": Ip.INFO_AW, "rotational": Ip.INFO_ROT, "corners": Ip.INFO_CORNERS}


class KernelBuffers:
    """The kernels' arenas of N envs.

    Parameters
    ----------
    layout : the output row's layout
    mode : ``kernels.MODE_ACTIVE``, ``MODE_RATE`` or ``MODE_SEMI``
    n_warm : warm-up samples;  n_ctrl : control steps of an episode
    stops : some corner may have bump stops (the kernels check the travel)
    n_preview : preview distances
    averaging : the averaging table from the squared signals to the per-step means (:meth:`OutputLayout.averaging`)
    floats : the float parameters by :class:`~.kernels.Fp` slot
    weights : the reward weights;  prev_inv : the preview channels' inverse scales
    info_blocks : the compact info row's blocks (:func:`.kernels.info_layout`)
    arrays : the initial per-env arrays, by the names of :data:`INT_ARRAYS` (but ``group``) and :data:`STATE_ARRAYS`
    parts : the parts of a wide call (:func:`.kernels.run_parts`): the integer arena holds a header per part
    threads : the threads that run them: a call's output buffer holds a work space per thread
    """

    def __init__(self, layout: OutputLayout, *, mode: int, n_warm: int, n_ctrl: int, stops: bool, n_preview: int,
                 averaging: np.ndarray, floats: dict[kernels.Fp, float], weights: np.ndarray, prev_inv: np.ndarray,
                 info_blocks: dict[str, slice], arrays: dict[str, np.ndarray], parts: int = 1, threads: int = 1
                 ) -> None:
        L, K, nc = layout, layout.K, layout.nc
        self.layout = layout
        N = arrays["z"].shape[0]
        ip = np.zeros(kernels.N_IP, dtype=np.int64)
        work = kernels.work_size(self.inputs, L.size, averaging.shape[1])
        values = {
            Ip.MODE: mode, Ip.K: K, Ip.NS: L.n_state, Ip.NC: nc, Ip.NWARM: n_warm, Ip.STOPS: int(stops), Ip.FAST: 1,
            Ip.NCTRL: n_ctrl, Ip.Z: L.z.start, Ip.FEND: L.force_end.start, Ip.OBS: L.obs.start, Ip.NOBS: L.n_obs,
            Ip.ACC: L.acc.start, Ip.AW: L.aw.start, Ip.SQ0: L.squared.start, Ip.MAX: L.maxima.start,
            Ip.CHK0: L.check.start, Ip.CHK1: L.check.stop, Ip.TRAVEL: L.travel.start, Ip.RATIO: L.ratio.start,
            Ip.RATE: L.rate.start, Ip.FORCE: L.force.start, Ip.AIR: L.air.start, Ip.WACC: L.wheel_acc.start,
            Ip.SIZE: L.size, Ip.NCH: L.n_channels, Ip.NT: len(REWARD_TERMS), Ip.NPREV: n_preview,
            Ip.N: N, Ip.NZR: arrays["zr"].shape[1], Ip.NSEAT: arrays["seat"].shape[1],
            Ip.NPVS: arrays["preview"].shape[1], Ip.NM: averaging.shape[1], Ip.MIN: self.inputs,
            Ip.NINFO: info_blocks["end"].stop, Ip.CHECK: 1, Ip.REPEAT: 1, Ip.NPARTS: parts,
            Ip.NTHREADS: threads, Ip.WORKSIZE: work,
            **{slot: info_blocks[name].start for name, slot in INFO_SLOTS.items()},
        }
        for slot, val in values.items():
            ip[slot] = val
        sq_row, sq_col, sq_val = kernels.sparse_table(np.ascontiguousarray(averaging))
        # the lean columns of a warm-up period before its last (kernels.run): what the next period and the records
        # read, and what decides the path (the contact checks; the travel where there are bump stops)
        blocks = [L.z, L.force_end, L.check, L.seat] + ([L.travel] if stops else [])
        lcols = np.unique(np.concatenate([np.arange(b.start, b.stop) for b in blocks]))
        ints = {**{name: arrays[name] for name in INT_ARRAYS if name != "group"}, "group": np.zeros(N, dtype=np.int64)}
        # the call's header, then one per part (kernels.run_parts: each part's is written by the call)
        headers = np.concatenate([ip, np.zeros(kernels.N_IP * parts if parts > 1 else 0, dtype=np.int64)])
        self.I, iv, io = kernels.pack([("ip", headers), ("idx", np.arange(N)), *((name, ints[name]) for name in INT_ARRAYS),
                                       ("cols", np.stack([np.arange(L.size), np.zeros(L.size, dtype=np.int64)])),
                                       ("sq_row", sq_row), ("sq_col", sq_col),
                                       ("lean", np.stack([lcols, np.zeros_like(lcols)]))], np.int64)
        #: the integer parameters (a view of the integer arena)
        self.ip = ip = iv["ip"][: kernels.N_IP]
        self.parts = parts
        self.group = iv["group"]  # the parameter set of each env
        self._idx = iv["idx"]  # the envs of a call (its first ip[NIDX]: call)
        ip[Ip.O_IDX], ip[Ip.NIDX] = io["idx"], N
        self._src, self._lean = iv["cols"][1], iv["lean"]  # the independent column of each output column, lean ones
        for name, slot in INT_ARRAYS.items():
            ip[slot] = io[name]
        ip[Ip.O_COLS], ip[Ip.O_SQROW], ip[Ip.O_SQCOL] = io["cols"], io["sq_row"], io["sq_col"]
        ip[Ip.O_LEAN], ip[Ip.NLEAN], ip[Ip.NNZ] = io["lean"], len(lcols), len(sq_row)
        self.F, fv, fo = kernels.pack([("action", np.zeros((N, nc))), *((name, arrays[name]) for name in STATE_ARRAYS)])
        for name, slot in STATE_ARRAYS.items():
            ip[slot] = fo[name]
        ip[Ip.O_ACTION] = fo["action"]
        #: the actions of a call's envs (N, nc), a view of the state arena (its first ip[NIDX] rows: call)
        self.actions = fv.pop("action")
        #: the per-env arrays, views of the arenas (by the names of INT_ARRAYS and STATE_ARRAYS)
        self.views: dict[str, np.ndarray] = {**{name: iv[name] for name in INT_ARRAYS}, **fv}
        fp = np.zeros(kernels.N_FP)
        for fslot, val in floats.items():
            fp[fslot] = val
        # the constants, packed with the parameter sets' tables (set_groups)
        self._consts = [("fp", fp), ("weights", weights), ("prev_inv", prev_inv), ("sq_val", sq_val)]
        self.G = np.zeros(0)
        #: the parameter-set tables, views of ``G`` by name (``"Ms"``: the independent columns of the fast matrices;
        #: ``"pblk"``, ``"pcol"``, ``"pval"``: their row blocks, :func:`.kernels.row_blocks`; ...)
        self.tables: dict[str, np.ndarray] = {}
        #: the parameter sets whose tables ``G`` holds, in group order
        self.physics: list[Physics] = []
        self._widths = {"Y": L.size, "target": nc, "prev": nc, "clipped": nc, "ok": 1, "info": int(ip[Ip.NINFO]),
                        "means": averaging.shape[1], "reward": 1,
                        "work": work * threads}
        self._offsets: dict[int, dict[str, tuple[int, int]]] = {}

    @property
    def inputs(self) -> int:
        """The rows of the fast matrix: the state, the target and previous force, the road at the K + 1 samples, 1."""
        L = self.layout
        return L.n_state + 2 * L.nc + (L.K + 1) * L.nc + 1

    def call(self, idx: np.ndarray, a: np.ndarray | None) -> None:
        """Make the envs ``idx`` (int64) and their actions ``a`` (``(len(idx), nc)`` float64; None: the actions
        already written) those of the next kernel call (:func:`.kernels.run`, :func:`.kernels.run_parts`,
        :func:`.kernels.run_finish`)."""
        n = len(idx)
        self._idx[:n] = idx
        self.ip[Ip.NIDX] = n
        if a is not None:
            self.actions[:n] = a

    def offsets(self, n: int) -> dict[str, tuple[int, int]]:
        """(start, width) of each block of :data:`.kernels.OUT_BLOCKS` in the output buffer of a call on ``n``
        envs (``"end"``: its size)."""
        offsets = self._offsets.get(n)
        if offsets is None:
            offsets = self._offsets[n] = kernels.out_offsets(n, self._widths)
        return offsets

    def new_out(self, n: int) -> np.ndarray:
        """A fresh output buffer for a call on ``n`` envs; a new one at every step, so that the info arrays
        handed out at a step stay as they were."""
        return np.empty(self.offsets(n)["end"][0])

    def set_groups(self, physics: list[Physics], fast_matrix: Callable[[Physics], np.ndarray | None]) -> None:
        """Index the distinct parameter sets of the batch's ``physics`` (one per env) and stack their tables;
        ``fast_matrix`` gives a set's one-matrix map, or None where it never takes the one-matrix path."""
        pos: dict[int, int] = {}
        uniq: list[Physics] = []
        for ph in physics:
            if id(ph) not in pos:
                pos[id(ph)] = len(uniq)
                uniq.append(ph)
        if len(uniq) == 1:
            self.group[:] = 0
        else:
            self.group[:] = [pos[id(ph)] for ph in physics]
        if len(uniq) == len(self.physics) and all(p is q for p, q in zip(uniq, self.physics, strict=True)):
            return
        G, L, nc = len(uniq), self.layout, self.layout.nc
        ns = L.n_state
        Ms = np.zeros((G, self.inputs, L.size))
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
            M = fast_matrix(ph)
            if M is not None:
                fastok[g] = True
                Ms[g] = M
        self.physics = uniq
        alpha, beta = np.zeros((G, L.size)), np.zeros((G, L.size))  # per set (0 for a set off the one-matrix path)
        if fastok.any():
            prim, src, alpha[fastok], beta[fastok] = kernels.column_basis(Ms[fastok])
        else:  # no parameter set takes the one-matrix path
            prim, src = np.zeros(0, dtype=np.int64), np.zeros(L.size, dtype=np.int64)
        self._src[:] = src
        Mp = Ms[:, :, prim]
        # the independent columns the lean columns follow from (none without a one-matrix path)
        lean_prim, self._lean[1] = np.unique(src[self._lean[0]], return_inverse=True) if len(prim) else (prim, 0)
        Ml = Mp[:, :, lean_prim]
        # the products' row blocks (kernels.row_blocks), as floats of the tables (integers below 2**53: exact)
        pblk, pcol, pval = kernels.row_blocks(Mp)
        lblk, lcol, lval = kernels.row_blocks(Ml)
        self.G, self.tables, go = kernels.pack([("Ms", np.ascontiguousarray(Mp)), ("T", T), ("lo", lo),
                                      ("hi", hi), ("statics", statics), ("full", full), ("fastok", fastok),
                                      ("alpha", alpha), ("beta", beta), ("Ml", np.ascontiguousarray(Ml)),
                                      ("pblk", pblk), ("pcol", pcol), ("pval", pval),
                                      ("lblk", lblk), ("lcol", lcol), ("lval", lval), *self._consts])
        ip = self.ip
        ip[Ip.G], ip[Ip.NPRIM], ip[Ip.NLPRIM] = G, len(prim), len(lean_prim)
        ip[Ip.NPBLK], ip[Ip.NPCOL], ip[Ip.NPVAL] = len(pblk), len(pcol), pval.shape[1]
        ip[Ip.NLBLK], ip[Ip.NLCOL], ip[Ip.NLVAL] = len(lblk), len(lcol), lval.shape[1]
        for slot, name in ((Ip.O_MS, "Ms"), (Ip.O_T, "T"), (Ip.O_LO, "lo"), (Ip.O_HI, "hi"),
                           (Ip.O_STATICS, "statics"), (Ip.O_FULL, "full"), (Ip.O_FASTOK, "fastok"),
                           (Ip.O_ALPHA, "alpha"), (Ip.O_BETA, "beta"), (Ip.O_ML, "Ml"),
                           (Ip.O_PBLK, "pblk"), (Ip.O_PCOL, "pcol"), (Ip.O_PVAL, "pval"),
                           (Ip.O_LBLK, "lblk"), (Ip.O_LCOL, "lcol"), (Ip.O_LVAL, "lval"),
                           (Ip.O_FP, "fp"), (Ip.O_WEIGHTS, "weights"), (Ip.O_PREVINV, "prev_inv"),
                           (Ip.O_SQVAL, "sq_val")):
            ip[slot] = go[name]
