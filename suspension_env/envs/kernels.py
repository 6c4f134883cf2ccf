"""Compiled (Numba) kernels of one control period for a batch of envs.

The kernels read the precomputed one-matrix maps
(:func:`~suspension_env.envs.outputs.fast_matrix`: the linear sub-steps, comfort filters and every
output multiplied out, derived from the stepper's exact discretization tables); they do not derive the
dynamics a second time. One call per control period does, for every env of the batch: the action
checks and clipping, the actuator command (rate limit), the output row ``Y = v @ M``, the contact and
bump-stop checks (the dispatch between the one-matrix path and the exact physics steps), and, where
every row took the one-matrix path, the reward terms, the info signals, the episode records and the
observation (:func:`finish`). Rows that fail the checks take the exact physics steps and their output rows,
compiled too (:meth:`SuspensionCore._slow`: :meth:`Stepper.steps <suspension_env.models.stepper.Stepper.steps>`
and :func:`~suspension_env.envs.outputs.sample_outputs`, one call each for all those rows), then :func:`finish`
runs on all rows.

The rows run in chunks of :data:`CHUNK` envs, column-major: a chunk's envs are the lanes of the innermost loops of
the product, the columns from the independent ones and the sums over a row (the means, the reward, the
records' power), which vectorize over the envs; every sum is the one a row computes alone, in the same order, so
a chunk's rows are those of its envs stepped one by one, to the bit. A chunk of one row (the single env) or of
rows of several parameter sets takes the row's own product (:func:`_vecmat`). The kernels are compiled once per
machine (``cache=True``; Numba falls back to a user cache directory on a read-only install) and release the GIL;
they use no BLAS (its sums are in another order). With ``NUMBA_DISABLE_JIT=1`` they run as plain Python (slow, for
debugging).
"""

from __future__ import annotations

from collections import namedtuple
from enum import IntEnum, auto
from typing import Any

import numpy as np
from numba import get_thread_id, prange

from ..jit import jit as _jit
from ..jit import prefetch, view

#: The files this module's compiled code inlines, with their digests (Numba's cache: suspension_env.jit)
_COMPILED_WITH = {"jit.py": "8e02e8a4bc298033"}


def pack(arrays: list[tuple[str, np.ndarray]], dtype: type = np.float64) -> tuple[np.ndarray, dict[str, np.ndarray],
                                                                                    dict[str, int]]:
    """One contiguous buffer holding copies of ``arrays``: (buffer, views of it by name, offsets by name).

    The kernels take a handful of such buffers instead of forty arrays: Numba's call overhead is per argument
    (about 85 ns each), which at one car is as much as the physics."""
    offsets, o = {}, 0
    for name, arr in arrays:
        offsets[name] = o
        o += arr.size
    buf: np.ndarray = np.zeros(o, dtype=dtype)
    views: dict[str, np.ndarray] = {}
    for name, arr in arrays:
        v = buf[offsets[name] : offsets[name] + arr.size].reshape(arr.shape)
        v[...] = arr
        views[name] = v
    return buf, views, offsets


def out_offsets(n: int, widths: dict[str, int]) -> dict[str, tuple[int, int]]:
    """(start, width) of each block of :data:`OUT_BLOCKS` in the output buffer of a call on ``n`` envs: ``n`` rows
    of its width, row-major, but ``"Y"``, the output rows, in chunks of :data:`CHUNK` rows (the last one the rest),
    each column-major (rows ``r0 .. r0 + m`` of a chunk are ``(width, m)`` at ``r0 * width``), and ``"work"``, the
    call's work space (its width is its size: :func:`work_size`)."""
    out, o = {}, 0
    for name in OUT_BLOCKS:
        out[name] = (o, widths[name])
        o += widths[name] * (1 if name == "work" else n)
    out["end"] = (o, 0)
    return out


def work_size(m_in: int, size: int, n_means: int) -> int:
    """The size of a call's work space for ``m_in`` inputs, ``size`` output columns and ``n_means`` per-step
    means: one row's inputs and independent columns, then a chunk's (:func:`begin`), or a chunk's means, rewards
    and power (:func:`finish`)."""
    return max(m_in + size + (m_in + size) * CHUNK, (n_means + 2) * CHUNK)


def column_basis(Ms: np.ndarray, rtol: float = 1e-13) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The independent columns of the fast matrices ``Ms (G, m_in, size)`` (the last input row is the
    constant 1) and how every column follows from them in each parameter set ``g``:
    ``Y[:, c] = alpha[g, c] * Y[:, prim[src[c]]] + beta[g, c]``.

    Many outputs are scaled copies of others (travel / travel_limit, -travel, the load ratio minus one, the
    corner-major copies the records read, a force over a mass) or constant where every tire is on the road (the
    airborne flags); found from the matrices themselves, they are filled by one gather instead of a product. A
    column is a copy only if it is one in every parameter set, each set with its own ``alpha`` and ``beta``,
    found from that set's rows alone and within ``rtol`` of the column's size in that set: so a set's copies
    have the values they have in a batch of that set alone, where the sets share which columns are copies (a
    vector env's rows are then their single envs', to the bit). A set with a parameter at a structural value
    (a tire damping of 0 beside sets with damping) has copies the others lack: the batch computes those columns
    by the product, to rounding of the gather. Of several independent columns it copies, the first one found.
    Returns (prim, src, alpha, beta), ``alpha`` and ``beta`` of shape ``(G, size)``.

    Columns are taken in order; column ``d`` is tested (in each set ``alpha`` from the row where the candidate
    is largest in that set, and the residual of every row of the set) against the independent columns found
    before it that may be its copy: those whose scale-free signature in the first set ``s = r . (a / |a|)^2``
    (``a`` the column's non-constant rows there, ``r`` fixed weights in [0, 1)) is within
    ``w = 8 sqrt(m) tol / |a_d| + 1e-11`` of its own, where ``m`` is the number of those rows and ``tol`` the
    allowed residual. A copy within ``tol`` has a signature within half of ``w`` of its source's
    (``|s_d - s_p| <= 2 |a_d/|a_d| - a_p/|a_p|| <= 4 |e| / |a_d| <= 4 sqrt(m) tol / |a_d|``), so no copy is missed,
    and the test on the few candidates is the full one: the cost grows as ``size x m``, not ``size x m x
    columns found``, which at fine physics steps (thousands of columns) was minutes."""
    G, m_in, size = Ms.shape
    m = m_in - 1
    # the non-constant rows of each parameter set, column by column (one copy: contiguous columns)
    At = np.ascontiguousarray(Ms[:, :-1, :].transpose(2, 0, 1))  # (size, G, m)
    c = Ms[:, -1, :]  # (G, size) the constant row
    absmax = np.abs(At).max(axis=2) if m else np.zeros((size, G))  # (size, G)
    tol = rtol * np.maximum(np.maximum(absmax, np.abs(c).T), 1e-300)  # (size, G): per set
    first = At[:, 0, :]  # the first set's rows: the candidates' signatures
    weights = np.random.default_rng(0).random(m)
    norm = np.sqrt(np.einsum("ij,ij->i", first, first))
    with np.errstate(divide="ignore", invalid="ignore"):
        sig = np.einsum("ij,ij,j->i", first, first, weights) / norm**2  # NaN for a zero column
        window = 8.0 * np.sqrt(m) * tol[:, 0] / norm + 1e-11
    narrow = np.isfinite(sig) & (window < 1.0)  # else every independent column is a candidate
    key = np.where(np.isfinite(sig), sig, np.inf)
    order = np.argsort(key, kind="stable")
    ssorted = key[order]
    pos = np.full(size, -1, dtype=np.int64)  # a column's index in prim, -1 for a copy or a constant
    prim = np.zeros(size, dtype=np.int64)  # the independent columns (the first n_prim), their largest rows
    pivot = np.zeros((size, G), dtype=np.int64)  # per set
    n_prim = 0
    src = np.zeros(size, dtype=np.int64)
    alpha = np.ones((G, size))
    beta = np.zeros((G, size))
    sets = np.arange(G)
    for d in range(size):
        if (absmax[d] <= tol[d]).all():  # a constant in every set (its own in each)
            src[d], alpha[:, d], beta[:, d] = 0, 0.0, c[:, d]
            continue
        found = False
        if n_prim:
            if narrow[d]:
                lo = np.searchsorted(ssorted, sig[d] - window[d], side="left")
                hi = np.searchsorted(ssorted, sig[d] + window[d], side="right")
                cand = pos[order[lo:hi]]
                cand = np.sort(cand[cand >= 0])
            else:
                cand = np.arange(n_prim)
            if cand.size:
                cols, piv = prim[cand], pivot[cand]  # (n,), (n, G)
                P = At[cols]  # (n, G, m)
                with np.errstate(divide="ignore", invalid="ignore"):  # a pivot of 0 (a constant in a set): no match
                    al = At[d][sets, piv] / P[np.arange(len(cand))[:, None], sets, piv]  # (n, G)
                    resid = np.abs(At[d] - P * al[:, :, None]).max(axis=2)  # (m = 0: every column a constant)
                    be = c[:, d] - c[:, cols].T * al  # (n, G)
                    good = np.flatnonzero((resid <= tol[d]).all(axis=1))
                if good.size:
                    j = int(good[0])
                    src[d], alpha[:, d], beta[:, d] = int(cand[j]), al[j], be[j]
                    found = True
        if not found:
            src[d] = pos[d] = n_prim
            prim[n_prim], pivot[n_prim] = d, np.argmax(np.abs(At[d]), axis=1)
            n_prim += 1
    return prim[:n_prim].copy(), src, alpha, beta


def sparse_table(avg: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The non-zeros of the averaging table ``avg (rows, means)``, row by row: (rows, columns, values)."""
    rows, cols = np.nonzero(avg)
    return rows.astype(np.int64), cols.astype(np.int64), avg[rows, cols].astype(np.float64)


#: The heights of a row block of :func:`row_blocks` (the products of :func:`_blocks_lanes` have one loop each)
BLOCK_ROWS = (1, 2, 4, 8)


def row_blocks(Ms: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The one-matrix products' tables ``Ms (G, m_in, w)`` as blocks of consecutive rows, for :func:`_blocks_lanes`.

    About half the entries are zero in every parameter set, by structure: a sample's output does not read the road
    at later samples, a comfort filter's state only its own channel, the previous force nothing without an
    actuator lag. A block holds rows ``j .. j + nj - 1`` (``nj`` of :data:`BLOCK_ROWS`) and the columns where one
    of them is not zero in some set; rows zero everywhere are in no block. The blocks are those of least cost,
    ``(nj + 2)`` per column of a block (a lane's partial sum loaded and stored once, one load, one multiply and one
    add per row), found by dynamic programming over the rows. Returns ``blocks (n, 5)``: per block its first row,
    ``nj``, the span ``[c0, c1)`` of its columns in ``cols`` and the start of its values; ``cols``; ``values
    (G, n_values)``: column ``cols[q]`` of a block has its ``nj`` entries at ``start + (q - c0) * nj``."""
    G, m, w = Ms.shape
    nz = (Ms != 0.0).any(axis=0)
    best, arg = np.full(m + 1, np.inf), np.zeros(m + 1, dtype=np.int64)
    best[0] = 0.0
    for e in range(1, m + 1):
        for nj in BLOCK_ROWS:
            if nj <= e:
                cost = best[e - nj] + float(nz[e - nj : e].any(axis=0).sum()) * (nj + 2)
                if cost < best[e]:
                    best[e], arg[e] = cost, nj
    spans, e = [], m
    while e > 0:
        spans.append((e - int(arg[e]), int(arg[e])))
        e -= int(arg[e])
    blocks, cols, vals = [], [], []
    c, v = 0, 0
    for j, nj in reversed(spans):
        q = np.flatnonzero(nz[j : j + nj].any(axis=0))
        if q.size == 0:
            continue
        blocks.append((j, nj, c, c + q.size, v))
        cols.append(q)
        vals.append(Ms[:, j : j + nj, q].transpose(0, 2, 1).reshape(G, -1))  # (G, columns x rows)
        c, v = c + q.size, v + q.size * nj
    if not blocks:
        return np.zeros((0, 5), dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros((G, 0))
    return np.array(blocks, dtype=np.int64), np.concatenate(cols).astype(np.int64), np.concatenate(vals, axis=1)


class Ip(IntEnum):
    """The slots of the kernels' integer parameters ``ip`` (the head of the integer arena), in order: the output
    row's layout, the sizes, the per-call settings and the offsets of the arrays packed in the arenas (see
    :func:`pack` and :func:`run`). A slot's value is its position; ``ip[Ip.K]`` reads it in compiled code as a
    constant index."""

    # the layout of the output row (OutputLayout's column starts) and the settings of the configuration
    MODE = 0  # the actuator: MODE_ACTIVE, MODE_RATE or MODE_SEMI
    K = auto()  # physics steps per control period
    NS = auto()  # augmented state size
    NC = auto()  # corners
    NWARM = auto()  # warm-up samples
    STOPS = auto()  # 1: some corner has bump stops (check the travel)
    FAST = auto()  # 1: take the one-matrix path where it applies
    NCTRL = auto()  # control steps of an episode
    Z = auto()  # the output row's blocks: the state at the end,
    FEND = auto()  # the actuator force at the end,
    OBS = auto()  # the measured observation channels (scaled),
    NOBS = auto()  # (their number)
    ACC = auto()  # the comfort channels' accelerations (channel-major),
    AW = auto()  # their weighted values,
    SQ0 = auto()  # the squared reward signals,
    MAX = auto()  # the records' maxima (corner-major),
    CHK0 = auto()  # the contact check (from,
    CHK1 = auto()  # to),
    TRAVEL = auto()  # the travel (sample-major),
    RATIO = auto()  # the tire load ratio,
    RATE = auto()  # the travel rate,
    FORCE = auto()  # the device force,
    AIR = auto()  # the airborne flags,
    WACC = auto()  # the wheel accelerations at the end
    SIZE = auto()  # the output row's size
    NCH = auto()  # comfort channels
    NT = auto()  # reward terms
    NPREV = auto()  # preview distances
    # the starts of the compact info row's blocks (see info_layout)
    INFO_BUMP = auto()
    INFO_ACC = auto()
    INFO_SAMPLES = auto()
    INFO_AW = auto()
    INFO_ROT = auto()
    INFO_CORNERS = auto()
    DONE = auto()  # out: periods completed by the last call of run
    # sizes: batch, road samples per env, seat samples per env, preview steps, per-step means, info row,
    # rows of the fast matrix, parameter sets
    N = auto()
    NZR = auto()
    NSEAT = auto()
    NPVS = auto()
    NM = auto()
    NINFO = auto()
    MIN = auto()
    G = auto()
    # per call: the action checks, the flags of finish, the number of periods, the number of envs (their indices:
    # O_IDX, their actions: O_ACTION)
    CHECK = auto()
    FLAGS = auto()
    REPEAT = auto()
    NIDX = auto()
    # a part's rows among those of the call's output buffer (run_parts, which writes them in each part's header):
    # the first (a multiple of CHUNK) and the buffer's rows (its layout, out_offsets); the offset of the work space
    # of the part's thread in the buffer's work block
    ROW0 = auto()
    NOUT = auto()
    O_WORK = auto()
    # run_parts: the number of parts, of threads, the size of a thread's work space, and (in each part's header) the
    # part's code
    NPARTS = auto()
    NTHREADS = auto()
    WORKSIZE = auto()
    CODE = auto()
    # offsets in the integer arena: the indices of the call's envs (N), the per-env integers (N each)
    O_IDX = auto()
    O_K = auto()  # the control step
    O_PATTERN = auto()  # the contact pattern
    O_GROUP = auto()  # the parameter set
    O_STEPS = auto()  # the episode's recorded steps
    # offsets in the state arena: the actions of the call's envs (N, nc), the per-env arrays
    O_ACTION = auto()
    O_Z = auto()
    O_FORCE = auto()
    O_COMMAND = auto()
    O_LAST = auto()
    O_ZR = auto()
    O_PREVIEW = auto()
    O_SEAT = auto()
    O_RMEANS = auto()
    O_RMAX = auto()
    O_RPOWER = auto()
    # offsets in the table arena (per parameter set)
    O_MS = auto()
    O_T = auto()
    O_LO = auto()
    O_HI = auto()
    O_STATICS = auto()
    O_FULL = auto()
    O_FASTOK = auto()
    # offsets in the table arena of the constants
    O_FP = auto()
    O_WEIGHTS = auto()
    O_PREVINV = auto()
    # the independent columns of the fast matrix (see column_basis; O_COLS: the output columns and the
    # independent column each follows from, (2, size)) and the averaging table's non-zeros
    NPRIM = auto()
    O_COLS = auto()
    O_ALPHA = auto()
    O_BETA = auto()
    NNZ = auto()
    O_SQROW = auto()
    O_SQCOL = auto()
    O_SQVAL = auto()
    # counter: env-periods taken by the one-matrix path
    KROWS = auto()
    # the lean periods (see run): per call whether its periods are lean; the number of lean columns and of the
    # independent columns they follow from; the offsets of the lean columns with their positions among those
    # (2, n_lean) and of those columns of the fast matrices (G, m_in, n_lean_prim)
    LEAN = auto()
    NLEAN = auto()
    NLPRIM = auto()
    O_LEAN = auto()
    O_ML = auto()
    # the row blocks of the products (row_blocks) of the independent columns (P) and of those of the lean columns
    # (L), in the tables arena: the number of blocks, of their columns' entries and of values per parameter set,
    # and the offsets of the blocks (n, 5), of the columns and of the values (G, n_values)
    NPBLK = auto()
    NPCOL = auto()
    NPVAL = auto()
    O_PBLK = auto()
    O_PCOL = auto()
    O_PVAL = auto()
    NLBLK = auto()
    NLCOL = auto()
    NLVAL = auto()
    O_LBLK = auto()
    O_LCOL = auto()
    O_LVAL = auto()


N_IP = len(Ip)
# the integer arena: ``ip``, then the arrays whose offsets ``ip`` holds (k, pattern, group, steps, cols, sq_row,
# sq_col, lean)
#: the blocks of a call's output buffer ``O``, in order; their layout: :func:`out_offsets`
OUT_BLOCKS = ("Y", "target", "prev", "clipped", "ok", "reward", "info", "means", "work")
#: Rows of a chunk of the output rows (:func:`out_offsets`): the kernels run a chunk's rows together, each row a
#: lane of the innermost loops (contiguous: vector operations over the rows; 64 rows of the quarter car's 171
#: columns are 88 kB, in the core's L2 cache)
CHUNK = 64
#: The fewest rows of a chunk whose one-matrix product runs them as lanes (fewer: row by row, faster there)
LANES_MIN = 16
#: Rows ahead whose road :func:`begin` prefetches (:func:`~suspension_env.jit.prefetch`; with each row's road at its
#: next period): at N = 1024 a period takes 0.88 / 0.91 / 0.91 of its time without (quarter / half / full car; paired,
#: one period a call, 41 rounds), a lean warm-up period 0.83 / 0.86 / 0.95; 4 or 16 rows ahead: the same
PREFETCH_AHEAD = 8


class Fp(IntEnum):
    """The slots of the kernels' float parameters ``fp``."""

    MAX_FORCE = 0  # N
    RATE_STEP = auto()  # the rate limit's step per control period, N
    C_MIN = auto()  # semi-active coefficient range, N*s/m
    C_MAX = auto()


N_FP = len(Fp)

#: The per-corner signals of the compact info row, in order (after its scalar signals; see :func:`info_layout`).
CORNER_SIGNALS = ("wheel_acceleration", "tire_force", "travel", "travel_rate", "actuator_force", "contact")
#: The records' maxima per corner, in order: travel, -travel (compression), 1 - tire force / static load.
N_MAXIMA = 3


def info_layout(n_terms: int, K: int, n_channels: int, nc: int) -> dict[str, slice]:
    """The blocks of an env's compact info row (written by :func:`finish`), in order: the reward terms, the
    bump-stop fraction, the seat acceleration at the last sample, its weighted value, the other comfort
    channels' accelerations at the last sample (the step's compact info: the single env reads that head of the
    row, after the reward, which precedes the row in :data:`OUT_BLOCKS`), the seat acceleration at every sample,
    then per signal of :data:`CORNER_SIGNALS` its value at each corner. ``"end"`` is the row's width."""
    widths = {"terms": n_terms, "bump_stop": 1, "body_acceleration": 1, "weighted_acceleration": 1,
              "rotational": n_channels - 1, "body_acceleration_samples": K, "corners": len(CORNER_SIGNALS) * nc}
    out, o = {}, 0
    for name, w in widths.items():
        out[name] = slice(o, o + w)
        o += w
    out["end"] = slice(o, o)
    return out
MODE_ACTIVE, MODE_RATE, MODE_SEMI = 0, 1, 2
# the codes of run and begin
OK_DONE, BAD_ACTION, PAST_ROAD, NON_FINITE = 0, -1, -2, -3
# flags of :func:`finish`
WRITE_STATE, INC_K, WRITE_OBS, LEAN, SKIP_BAD = 1, 2, 4, 8, 16

#: The kernels' arrays, views of the packed buffers (built by :func:`_arenas` once per call): one structure
#: handed to :func:`begin` and :func:`finish` (inlined: its fields are the views themselves, no copy).
Arenas = namedtuple("Arenas", [
    "ip",  # the integer parameters (Ip)
    "idx", "a",  # the call's envs (n,) and their actions (n, nc)
    # per env
    "k", "pattern", "group", "steps",  # control step, contact pattern, parameter set, recorded steps (N,)
    "z", "force", "command", "last",  # state (N, ns); actuator force, last command, last action (N, nc)
    "zr", "preview",  # road under each wheel (N, samples, nc), preview heights (N, steps + 1, nc, n_preview)
    "seat", "rmeans", "rmax", "rpower",  # records: seat acceleration, sums of means, maxima (N, 3, nc), energy
    # per parameter set
    "Mp", "Ml",  # the independent columns of the fast matrices, and those the lean columns read (G, m_in, .)
    "pblk", "pcol", "pval", "lblk", "lcol", "lval",  # their row blocks (row_blocks: blocks, columns, values)
    "T", "lo", "hi", "statics", "full", "fastok",  # travel map, bump-stop limits, static loads, full contact
    # the output columns from the independent ones, and the averaging table
    "cols", "lean_cols", "alpha", "beta", "sq_row", "sq_col", "sq_val",
    # constants
    "fp", "weights", "prev_inv",
    # the call's output blocks (OUT_BLOCKS)
    "Y", "target", "prev", "clipped", "ok", "info", "means", "reward", "work",
])


@_jit(inline="always")
def begin(idx, a, v, Mp, cols, blocks, bcols, values, check):  # pragma: no cover - compiled
    """Validate and clip the actions ``a (n, nc)`` of envs ``idx``, command the actuators and compute the
    one-matrix output rows ``Y`` (in chunks of :data:`CHUNK` rows, column-major: :func:`out_offsets`) with their
    ``ok`` flags (every tire in contact, no bump stop touched). Returns the number of rows that need the exact
    physics steps, or ``BAD_ACTION`` (a non-finite action; nothing changed) or ``PAST_ROAD`` (an env is at the end
    of its road).

    A chunk's rows are the lanes of its loops: its inputs ``V (m_in, lanes)``, their product with the independent
    columns of the tables ``Mp (G, m_in, n)`` (by their row blocks ``blocks``, ``bcols`` and ``values``,
    :func:`_blocks_lanes`, where the chunk's rows share one parameter set and are at least :data:`LANES_MIN`, else
    row by row, :func:`_vecmat`: the same sums either way) and the
    row's columns ``cols[0]``, column ``cols[0, q]`` from the independent column ``cols[1, q]``: the whole row from
    every independent column, or the lean columns of :func:`run` from those they follow from (each the same sum in
    the same order as in the whole row). The other arrays are the fields of ``v`` (:data:`Arenas`)."""
    ip, fp, z, force, command, last_action, zr = v.ip, v.fp, v.z, v.force, v.command, v.last, v.zr
    k, pattern, group, T, lo, hi, full, fastok = v.k, v.pattern, v.group, v.T, v.lo, v.hi, v.full, v.fastok
    Y, ok, target, prev, clipped, alpha, beta, work = v.Y, v.ok, v.target, v.prev, v.clipped, v.alpha, v.beta, v.work
    n = idx.shape[0]
    K, ns, nc, size = ip[Ip.K], ip[Ip.NS], ip[Ip.NC], ip[Ip.SIZE]
    if check:
        code = _check(idx, a, k, ip[Ip.NCTRL])
        if code != 0:
            return code
    mode = ip[Ip.MODE]
    for r in range(n):
        i = idx[r]
        for c in range(nc):
            x = a[r, c]
            y = min(max(x, -1.0), 1.0)
            clipped[r, c] = x - y
            last_action[i, c] = y
            prev[r, c] = force[i, c]
            if mode == MODE_SEMI:
                target[r, c] = fp[Fp.C_MIN] + (y + 1.0) * 0.5 * (fp[Fp.C_MAX] - fp[Fp.C_MIN])
            else:
                t = y * fp[Fp.MAX_FORCE]
                if mode == MODE_RATE:
                    t = min(max(t, command[i, c] - fp[Fp.RATE_STEP]), command[i, c] + fp[Fp.RATE_STEP])
                    command[i, c] = t
                target[r, c] = t
    n_bad = 0
    stops = ip[Ip.STOPS] != 0
    fast = ip[Ip.FAST] != 0
    m_in, w = Mp.shape[1], Mp.shape[2]
    vrow, yp = work[:m_in], work[m_in : m_in + w]  # one row's inputs and independent columns (row by row)
    o = m_in + size  # the work space: those, then a chunk's inputs V and independent columns P
    for r0 in range(0, n, CHUNK):
        nl = min(CHUNK, n - r0)
        # the chunk's rows, inputs and independent columns
        Yc, V, P = view(Y, r0 * size, (size, nl)), view(work, o, (m_in, nl)), view(work, o + m_in * nl, (w, nl))
        g0 = group[idx[r0]]
        same = True
        for lane in range(nl):  # the inputs: z, target, prev, the road at the K + 1 samples, 1
            r = r0 + lane
            i = idx[r]
            if group[i] != g0:
                same = False
            j = 0
            for q in range(ns):
                V[j, lane] = z[i, q]
                j += 1
            for c in range(nc):
                V[j, lane] = target[r, c]
                j += 1
            for c in range(nc):
                V[j, lane] = prev[r, c]
                j += 1
            b = ip[Ip.NWARM] + k[i] * K
            for s in range(K + 1):
                for c in range(nc):
                    V[j, lane] = zr[i, b + s, c]
                    j += 1
            # the road of the row PREFETCH_AHEAD rows on, and this row's at the next period, a cache line (8 values)
            # at a time: each row's road is a stream of its own, more than the hardware prefetchers follow
            if r + PREFETCH_AHEAD < n:
                i2 = idx[r + PREFETCH_AHEAD]
                b2 = ip[Ip.NWARM] + k[i2] * K
                for e in range(0, (K + 1) * nc, 8):
                    prefetch(zr, (i2, b2 + e // nc, e % nc))
            if b + 2 * K < zr.shape[1]:
                for e in range(0, (K + 1) * nc, 8):
                    prefetch(zr, (i, b + K + e // nc, e % nc))
            V[j, lane] = 1.0
        if same and nl >= LANES_MIN and fast and fastok[g0]:
            _blocks_lanes(P, V, blocks, bcols, values[g0])
        elif nl == 1 and fast and fastok[g0]:  # one row: V and P are its vectors
            _vecmat(view(work, o + m_in, (w,)), view(work, o, (m_in,)), Mp[g0])
        else:  # few rows, rows of several parameter sets, or some off the one-matrix path: row by row
            for lane in range(nl):
                g = group[idx[r0 + lane]]
                if fast and fastok[g]:
                    for j in range(m_in):
                        vrow[j] = V[j, lane]
                    _vecmat(yp, vrow, Mp[g])
                    for s in range(w):
                        P[s, lane] = yp[s]
                else:
                    for s in range(w):
                        P[s, lane] = 0.0
        # the copies, each row with its parameter set's alpha and beta
        if nl == 1:  # one row: the same columns without the loops over one lane (see finish)
            for q in range(cols.shape[1]):
                s, p = cols[0, q], cols[1, q]
                Yc[s, 0] = alpha[g0, s] * P[p, 0] + beta[g0, s]
        elif same:
            for q in range(cols.shape[1]):
                s, p = cols[0, q], cols[1, q]
                al, be = alpha[g0, s], beta[g0, s]
                for lane in range(nl):
                    Yc[s, lane] = al * P[p, lane] + be
        else:  # rows of several parameter sets
            for q in range(cols.shape[1]):
                s, p = cols[0, q], cols[1, q]
                for lane in range(nl):
                    g = group[idx[r0 + lane]]
                    Yc[s, lane] = alpha[g, s] * P[p, lane] + beta[g, s]
        for lane in range(nl):
            r = r0 + lane
            i = idx[r]
            g = group[i]
            if not fast or not fastok[g]:
                ok[r] = False
                n_bad += 1
                continue
            good = pattern[i] == full[g]
            if good:
                for s in range(ip[Ip.CHK0], ip[Ip.CHK1]):
                    if not Yc[s, lane] > 0.0:  # a NaN fails too
                        good = False
                        break
            if good and stops:
                for c in range(nc):
                    s0 = 0.0
                    for q in range(ns):
                        s0 += z[i, q] * T[g, c, q]
                    if not (s0 > lo[g, c] and s0 < hi[g, c]):
                        good = False
                t0 = ip[Ip.TRAVEL]
                for s in range(K):
                    for c in range(nc):
                        t = Yc[t0 + s * nc + c, lane]
                        if not (t > lo[g, c] and t < hi[g, c]):
                            good = False
            ok[r] = good
            if not good:
                n_bad += 1
    return n_bad


@_jit(inline="always")
def _check(idx, a, k, n_ctrl):  # pragma: no cover - compiled
    """``PAST_ROAD`` where an env of ``idx`` is at the end of its road (``k >= n_ctrl``), ``BAD_ACTION`` where an
    action of ``a`` is not finite, else 0."""
    for r in range(idx.shape[0]):
        if k[idx[r]] >= n_ctrl:
            return PAST_ROAD
        for c in range(a.shape[1]):
            if not np.isfinite(a[r, c]):
                return BAD_ACTION
    return 0


@_jit(inline="always")
def _vecmat(y, v, M):  # pragma: no cover - compiled
    """``y = v @ M``: each ``y[s]`` summed from 0.0 over the rows of ``M`` in their order, four rows a pass over
    ``y`` (the same sums as one row a pass, in a third less time: fewer loads and stores of ``y``, measured);
    no test for ``v[j] == 0``: the branch costs more than the zeros (measured)."""
    w, m = M.shape[1], M.shape[0]
    for s in range(w):
        y[s] = 0.0
    j = 0
    while j + 4 <= m:
        a0, a1, a2, a3 = v[j], v[j + 1], v[j + 2], v[j + 3]
        x0, x1, x2, x3 = M[j], M[j + 1], M[j + 2], M[j + 3]
        for s in range(w):
            y[s] = (((y[s] + a0 * x0[s]) + a1 * x1[s]) + a2 * x2[s]) + a3 * x3[s]
        j += 4
    while j < m:
        a0, x0 = v[j], M[j]
        for s in range(w):
            y[s] += a0 * x0[s]
        j += 1


@_jit(inline="always")
def _blocks_lanes(P, V, blocks, cols, values):  # pragma: no cover - compiled
    """``P[:, l] = V[:, l] @ M`` for every lane ``l`` of a chunk (its rows: the lanes are the innermost loop,
    contiguous, vector operations over the rows), ``M`` given by its row blocks (:func:`row_blocks`: ``blocks``
    and ``cols`` as floats of the tables arena, ``values`` the set's): the sums of :func:`_vecmat`, to the bit.
    The entries left out are zero in every set, and a zero term changes no sum: ``x * 0`` is a zero for the
    finite inputs the kernels take (the state is checked finite, the actions too), ``p + 0 = p`` for every partial
    sum ``p`` but ``-0``, and a sum started at ``0.0`` is never ``-0`` in round-to-nearest. Each block's rows are
    added to a lane's partial sum in their order, as :func:`_vecmat` adds four rows a pass."""
    w, nl = P.shape[0], P.shape[1]
    for s in range(w):
        for lane in range(nl):
            P[s, lane] = 0.0
    for b in range(blocks.shape[0]):
        j, nj, c0, c1, o = int(blocks[b, 0]), int(blocks[b, 1]), int(blocks[b, 2]), int(blocks[b, 3]), \
            int(blocks[b, 4])
        if nj == 8:
            for q in range(c0, c1):
                s = int(cols[q])
                m0, m1, m2, m3 = values[o], values[o + 1], values[o + 2], values[o + 3]
                m4, m5, m6, m7 = values[o + 4], values[o + 5], values[o + 6], values[o + 7]
                o += 8
                for lane in range(nl):
                    P[s, lane] = (((((((P[s, lane] + V[j, lane] * m0) + V[j + 1, lane] * m1) + V[j + 2, lane] * m2)
                                     + V[j + 3, lane] * m3) + V[j + 4, lane] * m4) + V[j + 5, lane] * m5)
                                  + V[j + 6, lane] * m6) + V[j + 7, lane] * m7
        elif nj == 4:
            for q in range(c0, c1):
                s = int(cols[q])
                m0, m1, m2, m3 = values[o], values[o + 1], values[o + 2], values[o + 3]
                o += 4
                for lane in range(nl):
                    P[s, lane] = (((P[s, lane] + V[j, lane] * m0) + V[j + 1, lane] * m1) + V[j + 2, lane] * m2) \
                        + V[j + 3, lane] * m3
        elif nj == 2:
            for q in range(c0, c1):
                s = int(cols[q])
                m0, m1 = values[o], values[o + 1]
                o += 2
                for lane in range(nl):
                    P[s, lane] = (P[s, lane] + V[j, lane] * m0) + V[j + 1, lane] * m1
        else:  # nj == 1 (BLOCK_ROWS)
            for q in range(c0, c1):
                s = int(cols[q])
                m0 = values[o]
                o += 1
                for lane in range(nl):
                    P[s, lane] += V[j, lane] * m0


@_jit(inline="always")
def finish(idx, v, obs, flags):  # pragma: no cover - compiled
    """From the output rows ``Y`` of envs ``idx``: the new state and actuator force, the per-step means,
    the rewards, the compact info rows, the episode records (the seat acceleration during the warm-up,
    ``k < 0``); with the ``flags`` ``WRITE_STATE`` the new state, ``INC_K`` the step counter ``k += 1``,
    ``WRITE_OBS`` the observations (without noise). ``LEAN`` (a lean warm-up period, whose rows hold only the
    lean columns): the state, the force and the seat acceleration only. ``SKIP_BAD``: the rows whose ``ok`` is
    False (those that take the exact steps, finished after them on their own rows) are left as they are.
    The sums over a row's columns (the means, the reward, the records' power) run a chunk's rows together; the
    arrays are the fields of ``v`` (:data:`Arenas`). Returns False where a state is not finite (nothing changed
    then)."""
    ip, Y, sq_row, sq_col, sq_val, weights, group, statics = v.ip, v.Y, v.sq_row, v.sq_col, v.sq_val, v.weights, \
        v.group, v.statics
    ok, skip = v.ok, (flags & SKIP_BAD) != 0
    lo, hi, z, force, k, seat = v.lo, v.hi, v.z, v.force, v.k, v.seat
    rec_means, rec_max, rec_power, rec_steps = v.rmeans, v.rmax, v.rpower, v.steps
    info, means, reward, last_action, preview, prev_inv = v.info, v.means, v.reward, v.last, v.preview, v.prev_inv
    work = v.work
    n = idx.shape[0]
    K, ns, nc, nch, nt, size = ip[Ip.K], ip[Ip.NS], ip[Ip.NC], ip[Ip.NCH], ip[Ip.NT], ip[Ip.SIZE]
    z0, fe = ip[Ip.Z], ip[Ip.FEND]
    for r0 in range(0, n, CHUNK):
        nl = min(CHUNK, n - r0)
        Yc = view(Y, r0 * size, (size, nl))
        for q in range(ns):
            for lane in range(nl):
                if not np.isfinite(Yc[z0 + q, lane]) and not (skip and not ok[r0 + lane]):
                    return False
    sq0 = ip[Ip.SQ0]
    nm = ip[Ip.NM]
    acc, aw = ip[Ip.ACC], ip[Ip.AW]
    n_warm = ip[Ip.NWARM]
    stops = ip[Ip.STOPS] != 0
    lean = (flags & LEAN) != 0
    f0, q0 = ip[Ip.FORCE], ip[Ip.RATE]
    for r0 in range(0, n, CHUNK):
        nl = min(CHUNK, n - r0)
        Yc, Mn = view(Y, r0 * size, (size, nl)), view(work, 0, (nm, nl))  # the chunk's rows and means
        rw, pw = work[nm * nl : (nm + 1) * nl], work[(nm + 1) * nl : (nm + 2) * nl]
        # one row (the single env): the sums of the chunk below, row by row; loops over one lane cost a third of
        # a period more (measured)
        if not lean and nl == 1:
            for m in range(nm):
                Mn[m, 0] = 0.0
            for e in range(sq_row.shape[0]):  # the non-zeros of the averaging table, row by row
                y = Yc[sq0 + sq_row[e], 0]
                Mn[sq_col[e], 0] += y * y * sq_val[e]
            x = 0.0
            for m in range(nt):
                x += Mn[m, 0] * weights[m]
            rw[0] = x
            x = 0.0
            for s in range(K * nc):
                x += Yc[f0 + s, 0] * Yc[q0 + s, 0]
            pw[0] = x
        elif not lean:  # the chunk's sums, its rows together
            for m in range(nm):
                for lane in range(nl):
                    Mn[m, lane] = 0.0
            for e in range(sq_row.shape[0]):
                y0, mc, val = sq0 + sq_row[e], sq_col[e], sq_val[e]
                for lane in range(nl):
                    Mn[mc, lane] += Yc[y0, lane] * Yc[y0, lane] * val
            for lane in range(nl):
                rw[lane] = 0.0
                pw[lane] = 0.0
            for m in range(nt):
                wm = weights[m]
                for lane in range(nl):
                    rw[lane] += Mn[m, lane] * wm
            for s in range(K * nc):
                for lane in range(nl):
                    pw[lane] += Yc[f0 + s, lane] * Yc[q0 + s, lane]
        for lane in range(nl):
            r = r0 + lane
            if skip and not ok[r]:
                continue
            i = idx[r]
            g = group[i]
            if flags & WRITE_STATE:
                for q in range(ns):
                    z[i, q] = Yc[z0 + q, lane]
                for c in range(nc):
                    force[i, c] = Yc[fe + c, lane]
            kk = k[i]
            if lean:
                c0 = n_warm + kk * K + 1
                for s in range(K):
                    seat[i, c0 + s] = Yc[acc + s, lane]
                if flags & INC_K:
                    k[i] = kk + 1
                continue
            for m in range(nm):
                means[r, m] = Mn[m, lane]
            reward[r] = -rw[lane]
            # the compact info row
            inf = info[r]
            for m in range(nt):
                inf[m] = Mn[m, lane]
            bump = 0.0
            if stops:
                t0 = ip[Ip.TRAVEL]
                for s in range(K):
                    for c in range(nc):
                        t = Yc[t0 + s * nc + c, lane]
                        if t > hi[g, c] or t < lo[g, c]:
                            bump += 1.0
                            break
                bump /= K
            inf[ip[Ip.INFO_BUMP]] = bump
            inf[ip[Ip.INFO_ACC]] = Yc[acc + K - 1, lane]
            o = ip[Ip.INFO_SAMPLES]
            for s in range(K):
                inf[o + s] = Yc[acc + s, lane]
            inf[ip[Ip.INFO_AW]] = Yc[aw + K - 1, lane]
            o = ip[Ip.INFO_ROT]
            for j in range(1, nch):
                inf[o + j - 1] = Yc[acc + (j + 1) * K - 1, lane]
            o = ip[Ip.INFO_CORNERS]
            for c in range(nc):
                inf[o + c] = Yc[ip[Ip.WACC] + c, lane]
                inf[o + nc + c] = statics[g, c] * Yc[ip[Ip.RATIO] + (K - 1) * nc + c, lane]
                inf[o + 2 * nc + c] = Yc[ip[Ip.TRAVEL] + (K - 1) * nc + c, lane]
                inf[o + 3 * nc + c] = Yc[q0 + (K - 1) * nc + c, lane]
                inf[o + 4 * nc + c] = Yc[f0 + (K - 1) * nc + c, lane]
                inf[o + 5 * nc + c] = 1.0 if Yc[ip[Ip.AIR] + (K - 1) * nc + c, lane] < 0.5 else 0.0
            # the episode records
            if n_warm + kk * K >= 0:
                c0 = n_warm + kk * K + 1
                for s in range(K):
                    seat[i, c0 + s] = Yc[acc + s, lane]
            if kk >= 0:
                for m in range(nm):
                    rec_means[i, m] += Mn[m, lane]
                mx = ip[Ip.MAX]
                for b3 in range(N_MAXIMA):
                    for c in range(nc):
                        base = mx + (b3 * nc + c) * K
                        best = Yc[base, lane]
                        for s in range(1, K):
                            if Yc[base + s, lane] > best:
                                best = Yc[base + s, lane]
                        rec_max[i, b3, c] = max(rec_max[i, b3, c], best)
                rec_power[i] += pw[lane]
                rec_steps[i] += 1
            if flags & INC_K:
                k[i] = kk + 1
            if flags & WRITE_OBS:
                ob0 = ip[Ip.OBS]
                for q in range(ip[Ip.NOBS]):
                    obs[i, q] = Yc[ob0 + q, lane]
                w = ip[Ip.NOBS]
                for c in range(nc):
                    obs[i, w + c] = last_action[i, c]
                npv = ip[Ip.NPREV]
                if npv:
                    kp = min(kk + 1, preview.shape[1] - 1)
                    w += nc
                    for c in range(nc):
                        for d in range(npv):
                            obs[i, w + c * npv + d] = preview[i, kp, c, d] * prev_inv[c * npv + d]
    return True


@_jit(inline="always")
def _arenas(ints, state, tables, out, h, rows):  # pragma: no cover - compiled
    """The kernels' arrays (:data:`Arenas`) as views of the packed buffers (offsets and sizes in the :data:`N_IP`
    integers ``ip`` at ``ints[h]``: the call's header, 0, or a part's of :func:`run_parts`). With ``rows`` (a
    constant: a part's) the call's rows are rows ``ROW0 .. ROW0 + NIDX`` of the ``NOUT`` rows of ``out``, its envs,
    actions and output blocks those rows', its work space at ``O_WORK`` in the work block; without (the call's own
    header), all of them (compiled without the offsets, which cost the single env's call 4-11 %, measured).
    Every array is a :func:`~suspension_env.jit.view`, which holds no reference: a slice (``ints[a:b]``) holds one,
    and each function its fields are handed to (inlined) takes and drops it, an atomic count each way (with the 22
    slices this made before, 14 % of a single quarter car's kernel call: 2023 -> 1738 ns, measured)."""
    ip = view(ints, h, (N_IP,))
    N, nc, ns, nm, size, npr = ip[Ip.N], ip[Ip.NC], ip[Ip.NS], ip[Ip.NM], ip[Ip.SIZE], ip[Ip.NPRIM]
    nzr, npv, nps, ng, m_in, nlp = ip[Ip.NZR], ip[Ip.NPREV], ip[Ip.NPVS], ip[Ip.G], ip[Ip.MIN], ip[Ip.NLPRIM]
    n, nnz, ninfo, nlean = ip[Ip.NIDX], ip[Ip.NNZ], ip[Ip.NINFO], ip[Ip.NLEAN]
    r0, nr, ow = (ip[Ip.ROW0], ip[Ip.NOUT], ip[Ip.O_WORK]) if rows else (0, n, 0)
    o = 0  # the blocks of OUT_BLOCKS, in order, each of nr rows
    Y = view(out, o + r0 * size, (n * size,))  # in chunks (see out_offsets; r0 is a chunk's first row)
    o += nr * size
    target = view(out, o + r0 * nc, (n, nc))
    o += nr * nc
    prev = view(out, o + r0 * nc, (n, nc))
    o += nr * nc
    clipped = view(out, o + r0 * nc, (n, nc))
    o += nr * nc
    ok = view(out, o + r0, (n,))
    o += nr
    reward = view(out, o + r0, (n,))
    o += nr
    info = view(out, o + r0 * ninfo, (n, ninfo))
    o += nr * ninfo
    means = view(out, o + r0 * nm, (n, nm))
    o += nr * nm
    o += ow
    work = view(out, o, (out.shape[0] - o,))  # the work space (work_size): the buffer ends with its work block
    return Arenas(
        ip=ip,
        idx=view(ints, ip[Ip.O_IDX] + r0, (n,)),
        a=view(state, ip[Ip.O_ACTION] + r0 * nc, (n, nc)),
        k=view(ints, ip[Ip.O_K], (N,)),
        pattern=view(ints, ip[Ip.O_PATTERN], (N,)),
        group=view(ints, ip[Ip.O_GROUP], (N,)),
        steps=view(ints, ip[Ip.O_STEPS], (N,)),
        z=view(state, ip[Ip.O_Z], (N, ns)),
        force=view(state, ip[Ip.O_FORCE], (N, nc)),
        command=view(state, ip[Ip.O_COMMAND], (N, nc)),
        last=view(state, ip[Ip.O_LAST], (N, nc)),
        zr=view(state, ip[Ip.O_ZR], (N, nzr, nc)),
        preview=view(state, ip[Ip.O_PREVIEW], (N, nps, nc, npv)),
        seat=view(state, ip[Ip.O_SEAT], (N, ip[Ip.NSEAT])),
        rmeans=view(state, ip[Ip.O_RMEANS], (N, nm)),
        rmax=view(state, ip[Ip.O_RMAX], (N, N_MAXIMA, nc)),
        rpower=view(state, ip[Ip.O_RPOWER], (N,)),
        Mp=view(tables, ip[Ip.O_MS], (ng, m_in, npr)),
        Ml=view(tables, ip[Ip.O_ML], (ng, m_in, nlp)),
        pblk=view(tables, ip[Ip.O_PBLK], (ip[Ip.NPBLK], 5)),
        pcol=view(tables, ip[Ip.O_PCOL], (ip[Ip.NPCOL],)),
        pval=view(tables, ip[Ip.O_PVAL], (ng, ip[Ip.NPVAL])),
        lblk=view(tables, ip[Ip.O_LBLK], (ip[Ip.NLBLK], 5)),
        lcol=view(tables, ip[Ip.O_LCOL], (ip[Ip.NLCOL],)),
        lval=view(tables, ip[Ip.O_LVAL], (ng, ip[Ip.NLVAL])),
        T=view(tables, ip[Ip.O_T], (ng, nc, ns)),
        lo=view(tables, ip[Ip.O_LO], (ng, nc)),
        hi=view(tables, ip[Ip.O_HI], (ng, nc)),
        statics=view(tables, ip[Ip.O_STATICS], (ng, nc)),
        full=view(tables, ip[Ip.O_FULL], (ng,)),
        fastok=view(tables, ip[Ip.O_FASTOK], (ng,)),
        cols=view(ints, ip[Ip.O_COLS], (2, size)),
        lean_cols=view(ints, ip[Ip.O_LEAN], (2, nlean)),
        alpha=view(tables, ip[Ip.O_ALPHA], (ng, size)),
        beta=view(tables, ip[Ip.O_BETA], (ng, size)),
        sq_row=view(ints, ip[Ip.O_SQROW], (nnz,)),
        sq_col=view(ints, ip[Ip.O_SQCOL], (nnz,)),
        sq_val=view(tables, ip[Ip.O_SQVAL], (nnz,)),
        fp=view(tables, ip[Ip.O_FP], (N_FP,)),
        weights=view(tables, ip[Ip.O_WEIGHTS], (ip[Ip.NT],)),
        prev_inv=view(tables, ip[Ip.O_PREVINV], (nc * npv,)),
        Y=Y, target=target, prev=prev, clipped=clipped, ok=ok, info=info, means=means, reward=reward, work=work,
    )


@_jit(inline="always")
def _periods(ints, state, tables, out, obs, h, rows):  # pragma: no cover - compiled
    """The body of :func:`run` on the call whose header is at ``ints[h]`` (:func:`_arenas`, with ``rows``)."""
    v = _arenas(ints, state, tables, out, h, rows)
    ip, idx, a = v.ip, v.idx, v.a
    check, flags, repeat, thin = ip[Ip.CHECK] != 0, ip[Ip.FLAGS], ip[Ip.REPEAT], ip[Ip.LEAN] != 0
    if thin:
        flags |= LEAN
    for it in range(repeat):
        ip[Ip.DONE] = it
        n_bad = begin(idx, a, v, v.Ml if thin else v.Mp, v.lean_cols if thin else v.cols, v.lblk if thin else v.pblk,
                      v.lcol if thin else v.pcol, v.lval if thin else v.pval, check)
        if n_bad != 0:
            if n_bad > 0:  # the rows on the one-matrix path are finished; the others take the exact steps
                ip[Ip.KROWS] += idx.shape[0] - n_bad
                if n_bad < idx.shape[0] and not finish(idx, v, obs, flags | SKIP_BAD):
                    return NON_FINITE
            return n_bad
        ip[Ip.KROWS] += idx.shape[0]
        if not finish(idx, v, obs, flags):
            return NON_FINITE
    ip[Ip.DONE] = repeat
    return OK_DONE


@_jit()
def run(ints, state, tables, out, obs):  # pragma: no cover - compiled
    """``ip[Ip.REPEAT]`` control periods of the ``ip[Ip.NIDX]`` envs ``idx`` with the actions ``a``, on the packed
    buffers: the integer arena ``ints`` (``ip``, the indices ``idx`` of the call's envs, the per-env integers), the
    state arena ``state`` (the call's actions ``a``, the per-env arrays), the tables ``tables`` (of the parameter
    sets, and the constants), the call's output buffer ``out`` and the observations (``ip[Ip.CHECK]`` and
    ``ip[Ip.FLAGS]`` are the call's other settings). Five arrays: Numba's call costs about 55 ns an array (measured;
    the single env calls this once a step). Each period is :func:`begin`, then
    :func:`finish` while every row takes the one-matrix path (one call per control period, or per warm-up, in
    the common case; both inlined here: a call between compiled functions costs about 20 ns per array).
    With ``ip[Ip.LEAN]`` (the warm-up's periods before its last) the periods are lean: they compute only what
    the next period and the records read (the lean columns: the state, the end force, the contact and bump-stop
    checks, the seat acceleration), to the bit as the whole row has them, and no reward, info or observation.
    Returns :func:`begin`'s code of the period that stopped (``ip[Ip.DONE]`` periods were completed before it; of
    that period the rows on the one-matrix path are finished, unless none is: the others' rows are left for the
    exact steps), or ``NON_FINITE``."""
    return _periods(ints, state, tables, out, obs, 0, False)


@_jit()
def run_at(ints, state, tables, out, obs, h):  # pragma: no cover - compiled
    """:func:`run` of the call whose header is at ``ints[h]`` (a part of :func:`run_parts`, which calls it: its
    parallel loop's body stays small, and compiles in a fraction of the time with the periods inlined)."""
    return _periods(ints, state, tables, out, obs, h, True)


@_jit(parallel=True)
def run_parts(ints, state, tables, out, obs):  # pragma: no cover - compiled
    """:func:`run` of the call in ``ip`` (header 0) as ``ip[Ip.NPARTS]`` parts on ``ip[Ip.NTHREADS]`` of Numba's
    threads (the caller sets Numba's thread count to it: ``numba.set_num_threads`` here would keep the function out of
    the cache; each thread a contiguous run of the parts, one after the other: a part that stops early, for the exact
    steps, leaves its thread to the next): part ``t`` takes the call's rows ``t * m .. (t + 1) * m`` (``m`` the rows
    over the parts, rounded up to whole chunks, so each part's rows are whole chunks of the call's output rows but
    the last; parts past the rows take none), with a header of its own at ``ints[(t + 1) * N_IP]`` (its rows, the
    work space of its thread in the buffer's work block of ``NTHREADS`` work spaces of ``WORKSIZE``, its counters)
    and its code in its ``CODE`` slot. Each car's period is the same whichever part runs it: the parts share no row
    and no counter, the threads no work space, only the tables they read. The action checks run on every row before
    any part (an error leaves every env as it was). Returns ``BAD_ACTION`` or ``PAST_ROAD``, 1 where some part
    stopped (its code and its ``DONE``: its header), or ``OK_DONE``; the one-matrix rows of every part are counted in
    header 0's ``KROWS``."""
    ip = view(ints, 0, (N_IP,))
    n, parts = ip[Ip.NIDX], ip[Ip.NPARTS]
    if ip[Ip.CHECK] != 0:
        v = _arenas(ints, state, tables, out, 0, False)
        code = _check(v.idx, v.a, v.k, ip[Ip.NCTRL])
        if code != 0:
            return code
    m = ((n + parts - 1) // parts + CHUNK - 1) // CHUNK * CHUNK
    for t in range(parts):
        h = (t + 1) * N_IP
        for q in range(N_IP):
            ints[h + q] = ip[q]
        lo = min(t * m, n)
        ints[h + Ip.ROW0] = lo
        ints[h + Ip.NIDX] = min(lo + m, n) - lo
        ints[h + Ip.NOUT] = n
        ints[h + Ip.KROWS] = 0
        ints[h + Ip.CHECK] = 0
        ints[h + Ip.CODE] = OK_DONE
        ints[h + Ip.DONE] = ip[Ip.REPEAT]
    for t in prange(parts):
        h = (t + 1) * N_IP
        if ints[h + Ip.NIDX] > 0:
            ints[h + Ip.O_WORK] = get_thread_id() * ip[Ip.WORKSIZE]
            ints[h + Ip.CODE] = run_at(ints, state, tables, out, obs, h)
    code = OK_DONE
    for t in range(parts):
        h = (t + 1) * N_IP
        ip[Ip.KROWS] += ints[h + Ip.KROWS]
        if ints[h + Ip.CODE] != OK_DONE:
            code = 1
    return code


@_jit()
def run_finish(ints, state, tables, out, obs):  # pragma: no cover - compiled
    """:func:`finish` of the envs ``idx`` of :func:`run` on the packed buffers, from the output rows ``Y`` already
    in ``out``."""
    v = _arenas(ints, state, tables, out, 0, False)
    return finish(v.idx, v, obs, v.ip[Ip.FLAGS])


def entry_point(dispatcher: Any, args: tuple[Any, ...]) -> Any:
    """The compiled function of the Numba ``dispatcher`` (called before with arguments of ``args``' types) for
    those types, called without the dispatcher's resolution of the types (0.35 us less a call, measured with the
    eight arrays :func:`run` took then; the single env calls :func:`run` once a step); the dispatcher itself where
    it has none (``NUMBA_DISABLE_JIT``, or no such overload)."""
    try:
        return dispatcher.overloads[tuple(dispatcher.typeof_pyval(a) for a in args)].entry_point
    except (AttributeError, KeyError):
        return dispatcher
