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

Loops are batch-major (one env's row at a time, contiguous), compiled once per machine (``cache=True``;
Numba falls back to a user cache directory on a read-only install) and release the GIL; they use no BLAS.
With ``NUMBA_DISABLE_JIT=1`` they run as plain Python (slow, for debugging).
"""

from __future__ import annotations

import numpy as np

from ..jit import jit as _jit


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
    """(start, width) of each block of :data:`OUT_BLOCKS` in the output buffer of a call on ``n`` envs."""
    out, o = {}, 0
    for name in OUT_BLOCKS:
        out[name] = (o, widths[name])
        o += n * widths[name]
    out["end"] = (o, 0)
    return out


def column_basis(Ms: np.ndarray, rtol: float = 1e-13) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The independent columns of the fast matrices ``Ms (G, m_in, size)`` (the last input row is the
    constant 1) and how every column follows from them: ``Y[:, c] = alpha[c] * Y[:, prim[src[c]]] + beta[c]``.

    Many outputs are scaled copies of others (travel / travel_limit, -travel, the load ratio minus one, the
    corner-major copies the records read) or constant where every tire is on the road (the airborne flags);
    found from the matrices themselves, they are filled by one gather instead of a product. A column is a
    copy only if it is one in every parameter set, with the same ``alpha`` and ``beta``, to ``rtol`` of its size;
    of several independent columns it copies, the first one found. Returns (prim, src, alpha, beta).

    Columns are taken in order; column ``d`` is tested (``alpha`` from the row where the candidate is largest,
    the residual of every row and the spread of ``beta`` over the parameter sets within ``rtol`` of its size)
    against the independent columns found before it that may be its copy: those whose scale-free signature
    ``s = r . (a / |a|)^2`` (``a`` the column's non-constant rows, ``r`` fixed weights in [0, 1)) is within
    ``w = 8 sqrt(m) tol / |a_d| + 1e-11`` of its own, where ``m`` is the number of rows and ``tol`` the
    allowed residual. A copy within ``tol`` has a signature within half of ``w`` of its source's
    (``|s_d - s_p| <= 2 |a_d/|a_d| - a_p/|a_p|| <= 4 |e| / |a_d| <= 4 sqrt(m) tol / |a_d|``), so no copy is missed,
    and the test on the few candidates is the full one: the cost grows as ``size x m``, not ``size x m x
    columns found``, which at fine physics steps (thousands of columns) was minutes."""
    G, m_in, size = Ms.shape
    # the non-constant rows of every parameter set, column by column (one copy: contiguous columns)
    At = np.ascontiguousarray(Ms[:, :-1, :].transpose(2, 0, 1)).reshape(size, G * (m_in - 1))
    c = Ms[:, -1, :]  # (G, size) the constant row
    m = At.shape[1]
    absmax = np.abs(At).max(axis=1) if m else np.zeros(size)
    scale = np.maximum(absmax, np.abs(c).max(axis=0))
    tol = rtol * np.maximum(scale, 1e-300)
    weights = np.random.default_rng(0).random(m)
    norm = np.sqrt(np.einsum("ij,ij->i", At, At))
    with np.errstate(divide="ignore", invalid="ignore"):
        sig = np.einsum("ij,ij,j->i", At, At, weights) / norm**2  # NaN for a zero column
        window = 8.0 * np.sqrt(m) * tol / norm + 1e-11
    narrow = np.isfinite(sig) & (window < 1.0)  # else every independent column is a candidate
    key = np.where(np.isfinite(sig), sig, np.inf)
    order = np.argsort(key, kind="stable")
    ssorted = key[order]
    pos = np.full(size, -1, dtype=np.int64)  # a column's index in prim, -1 for a copy or a constant
    prim = np.zeros(size, dtype=np.int64)  # the independent columns (the first n_prim), their largest rows
    pivot = np.zeros(size, dtype=np.int64)
    n_prim = 0
    src = np.zeros(size, dtype=np.int64)
    alpha = np.ones(size)
    beta = np.zeros(size)
    for d in range(size):
        if absmax[d] <= tol[d] and np.ptp(c[:, d]) <= tol[d]:  # a constant
            src[d], alpha[d], beta[d] = 0, 0.0, float(c[0, d])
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
                cols, piv = prim[cand], pivot[cand]
                P = At[cols]
                with np.errstate(divide="ignore", invalid="ignore"):  # a pivot of 0 (a constant per set): no match
                    al = At[d, piv] / P[np.arange(len(cand)), piv]
                    resid = np.abs(At[d] - P * al[:, None]).max(axis=1)
                    be = c[:, d : d + 1] - c[:, cols] * al
                    good = np.flatnonzero((resid <= tol[d]) & (np.ptp(be, axis=0) <= tol[d]))
                if good.size:
                    j = int(good[0])
                    src[d], alpha[d], beta[d] = int(cand[j]), float(al[j]), float(be[0, j])
                    found = True
        if not found:
            src[d] = pos[d] = n_prim
            prim[n_prim], pivot[n_prim] = d, int(np.argmax(np.abs(At[d])))
            n_prim += 1
    return prim[:n_prim].copy(), src, alpha, beta


def sparse_table(avg: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The non-zeros of the averaging table ``avg (rows, means)``, row by row: (rows, columns, values)."""
    rows, cols = np.nonzero(avg)
    return rows.astype(np.int64), cols.astype(np.int64), avg[rows, cols].astype(np.float64)

# integer parameters (``ip``) of the kernels, by index: the layout of the output row, the sizes, the
# per-call settings, and the offsets of the arrays packed in the arenas (see :func:`pack` and :func:`run`)
(I_MODE, I_K, I_NS, I_NC, I_NWARM, I_STOPS, I_FAST, I_NCTRL, I_Z, I_FEND, I_OBS, I_NOBS, I_ACC, I_AW, I_SQ0,
 I_MAX, I_CHK0, I_CHK1, I_TRAVEL, I_RATIO, I_RATE, I_FORCE, I_AIR, I_WACC, I_SIZE, I_NCH, I_NT,
 I_NPREV, I_DONE, I_AIRBORNE,
 # sizes: batch, road samples per env, seat samples per env, preview steps, per-step means, info row,
 # rows of the fast matrix, parameter sets
 I_N, I_NZR, I_NSEAT, I_NPVS, I_NM, I_NINFO, I_MIN, I_G,
 # per call: the action checks, the flags of :func:`finish`, the number of periods
 I_CHECK, I_FLAGS, I_REPEAT,
 # offsets in the state arena F
 O_Z, O_FORCE, O_COMMAND, O_LAST, O_ZR, O_PREVIEW, O_SEAT, O_RMEANS, O_RMAX, O_RPOWER,
 # offsets in the table arena G (per parameter set)
 O_MS, O_T, O_LO, O_HI, O_STATICS, O_FULL, O_FASTOK,
 # offsets in the constant arena C
 O_FP, O_WEIGHTS, O_PREVINV,
 # the independent columns of the fast matrix (see :func:`column_basis`; O_COLS: the output columns and the
 # independent column each follows from, (2, size)) and the averaging table's non-zeros
 I_NPRIM, O_COLS, O_ALPHA, O_BETA, I_NNZ, O_SQROW, O_SQCOL, O_SQVAL,
 # counter: env-periods taken by the one-matrix path
 I_KROWS,
 # the lean periods (see :func:`run`): per call whether its periods are lean; the number of
 # lean columns and of the independent columns they follow from; the offsets of the lean columns with their
 # positions among those (2, n_lean) and of those columns of the fast matrices (G, m_in, n_lean_prim)
 I_LEAN, I_NLEAN, I_NLPRIM, O_LEAN, O_ML) = range(75)
N_IP = 75
# the integer arena: ``ip``, then k, pattern, group and steps (N each, in that order), then the arrays whose
# offsets ``ip`` holds (cols, sq_row, sq_col, lean)
#: the blocks of a call's output buffer ``O`` (each ``n`` rows), in order; see :func:`out_offsets`
OUT_BLOCKS = ("Y", "target", "prev", "clipped", "ok", "info", "means", "reward", "prim")
# float parameters (``fp``)
F_MAXF, F_RSTEP, F_CMIN, F_CMAX = range(4)
N_FP = 4
MODE_ACTIVE, MODE_RATE, MODE_SEMI = 0, 1, 2
# columns of the compact info row after the reward terms: bump_stop, body_acceleration, then blocks
OK_DONE, BAD_ACTION, PAST_ROAD, NON_FINITE = 0, -1, -2, -3
# flags of :func:`finish`
WRITE_STATE, INC_K, WRITE_OBS, LEAN = 1, 2, 4, 8


@_jit(inline="always")
def begin(idx, a, ip, fp, z, force, command, last_action, zr, k, pattern, group, Mp, T, lo, hi, full,
          fastok, Y, ok, target, prev, clipped, check, P, cols, alpha, beta):  # pragma: no cover - compiled
    """Validate and clip the actions ``a (n, nc)`` of envs ``idx``, command the actuators and compute the
    one-matrix output rows ``Y (n, size)`` with their ``ok`` flags (every tire in contact, no bump stop
    touched). Returns the number of rows that need the exact physics steps, or ``BAD_ACTION`` (a
    non-finite action; nothing changed) or ``PAST_ROAD`` (an env is at the end of its road).

    The row gets the columns ``cols[0]``, column ``cols[0, q]`` from the independent column ``cols[1, q]`` of
    the tables ``Mp (G, m_in, n)``: the whole row from every independent column, or the lean columns of
    :func:`run` from those they follow from (each the same sum in the same order as in the whole row)."""
    n = idx.shape[0]
    K, ns, nc = ip[I_K], ip[I_NS], ip[I_NC]
    if check:
        for r in range(n):
            if k[idx[r]] >= ip[I_NCTRL]:
                return PAST_ROAD
            for c in range(nc):
                if not np.isfinite(a[r, c]):
                    return BAD_ACTION
    mode = ip[I_MODE]
    for r in range(n):
        i = idx[r]
        for c in range(nc):
            x = a[r, c]
            y = min(max(x, -1.0), 1.0)
            clipped[r, c] = x - y
            last_action[i, c] = y
            prev[r, c] = force[i, c]
            if mode == MODE_SEMI:
                target[r, c] = fp[F_CMIN] + (y + 1.0) * 0.5 * (fp[F_CMAX] - fp[F_CMIN])
            else:
                t = y * fp[F_MAXF]
                if mode == MODE_RATE:
                    t = min(max(t, command[i, c] - fp[F_RSTEP]), command[i, c] + fp[F_RSTEP])
                    command[i, c] = t
                target[r, c] = t
    n_bad = 0
    stops = ip[I_STOPS] != 0
    v = np.empty(Mp.shape[1])  # the inputs of a row: z, target, prev, the road at the K + 1 samples, 1
    for r in range(n):
        i = idx[r]
        g = group[i]
        if ip[I_FAST] == 0 or not fastok[g]:
            ok[r] = False
            n_bad += 1
            continue
        j = 0
        for q in range(ns):
            v[j] = z[i, q]
            j += 1
        for c in range(nc):
            v[j] = target[r, c]
            j += 1
        for c in range(nc):
            v[j] = prev[r, c]
            j += 1
        b = ip[I_NWARM] + k[i] * K
        for s in range(K + 1):
            for c in range(nc):
                v[j] = zr[i, b + s, c]
                j += 1
        v[j] = 1.0
        M = Mp[g]  # the independent columns: yp = v @ Mp, then Y = alpha * yp[src] + beta
        yp = P[r, : M.shape[1]]
        _vecmat(yp, v, M)
        yr = Y[r]
        for q in range(cols.shape[1]):
            s = cols[0, q]
            yr[s] = alpha[s] * yp[cols[1, q]] + beta[s]
        good = pattern[i] == full[g]
        if good:
            for s in range(ip[I_CHK0], ip[I_CHK1]):
                if not yr[s] > 0.0:  # a NaN fails too
                    good = False
                    break
        if good and stops:
            for c in range(nc):
                s0 = 0.0
                for q in range(ns):
                    s0 += z[i, q] * T[g, c, q]
                if not (s0 > lo[g, c] and s0 < hi[g, c]):
                    good = False
            t0 = ip[I_TRAVEL]
            for s in range(K):
                for c in range(nc):
                    t = yr[t0 + s * nc + c]
                    if not (t > lo[g, c] and t < hi[g, c]):
                        good = False
        ok[r] = good
        if not good:
            n_bad += 1
    return n_bad


@_jit(inline="always")
def _vecmat(y, v, M):  # pragma: no cover - compiled
    """``y = v @ M``: each ``y[s]`` summed from 0.0 over the rows of ``M`` in their order, four rows a pass over
    ``y`` (the same sums as one row a pass, in a third less time: fewer loads and stores of ``y``, measured);
    no test for ``v[j] == 0``: the branch costs more than the zeros (measured)."""
    w, m = y.shape[0], M.shape[0]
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
def finish(idx, Y, ip, sq_row, sq_col, sq_val, weights, group, statics, lo, hi, z, force, k, seat, rec_means,
           rec_max, rec_power, rec_steps, info, means, reward, obs, last_action, preview, prev_inv,
           flags):  # pragma: no cover
    """From the output rows ``Y`` of envs ``idx``: the new state and actuator force, the per-step means,
    the rewards, the compact info rows, the episode records (the seat acceleration during the warm-up,
    ``k < 0``); with the ``flags`` ``WRITE_STATE`` the new state, ``INC_K`` the step counter ``k += 1``,
    ``WRITE_OBS`` the observations (without noise). ``LEAN`` (a lean warm-up period, whose rows hold only the
    lean columns): the state, the force and the seat acceleration only.
    Returns False where a state is not finite (nothing changed then)."""
    n = idx.shape[0]
    K, ns, nc, nch, nt = ip[I_K], ip[I_NS], ip[I_NC], ip[I_NCH], ip[I_NT]
    z0, fe = ip[I_Z], ip[I_FEND]
    for r in range(n):
        for q in range(ns):
            if not np.isfinite(Y[r, z0 + q]):
                return False
    sq0 = ip[I_SQ0]
    nm = ip[I_NM]
    acc, aw = ip[I_ACC], ip[I_AW]
    n_warm = ip[I_NWARM]
    stops = ip[I_STOPS] != 0
    for r in range(n):
        i = idx[r]
        g = group[i]
        yr = Y[r]
        if flags & WRITE_STATE:
            for q in range(ns):
                z[i, q] = yr[z0 + q]
            for c in range(nc):
                force[i, c] = yr[fe + c]
        kk = k[i]
        if flags & LEAN:
            c0 = n_warm + kk * K + 1
            for s in range(K):
                seat[i, c0 + s] = yr[acc + s]
            if flags & INC_K:
                k[i] = kk + 1
            continue
        for m in range(nm):
            means[r, m] = 0.0
        for e in range(sq_row.shape[0]):  # the non-zeros of the averaging table, row by row
            y = yr[sq0 + sq_row[e]]
            means[r, sq_col[e]] += y * y * sq_val[e]
        rw = 0.0
        for m in range(nt):
            rw += means[r, m] * weights[m]
        reward[r] = -rw
        # the compact info row
        inf = info[r]
        for m in range(nt):
            inf[m] = means[r, m]
        bump = 0.0
        if stops:
            t0 = ip[I_TRAVEL]
            for s in range(K):
                for c in range(nc):
                    t = yr[t0 + s * nc + c]
                    if t > hi[g, c] or t < lo[g, c]:
                        bump += 1.0
                        break
            bump /= K
        inf[nt] = bump
        inf[nt + 1] = yr[acc + K - 1]
        o = nt + 2
        for s in range(K):
            inf[o + s] = yr[acc + s]
        o += K
        inf[o] = yr[aw + K - 1]
        o += 1
        for j in range(1, nch):
            inf[o] = yr[acc + (j + 1) * K - 1]
            o += 1
        for c in range(nc):
            inf[o + c] = yr[ip[I_WACC] + c]
            inf[o + nc + c] = statics[g, c] * yr[ip[I_RATIO] + (K - 1) * nc + c]
            inf[o + 2 * nc + c] = yr[ip[I_TRAVEL] + (K - 1) * nc + c]
            inf[o + 3 * nc + c] = yr[ip[I_RATE] + (K - 1) * nc + c]
            inf[o + 4 * nc + c] = yr[ip[I_FORCE] + (K - 1) * nc + c]
            inf[o + 5 * nc + c] = 1.0 if yr[ip[I_AIR] + (K - 1) * nc + c] < 0.5 else 0.0
        # the episode records
        if n_warm + kk * K >= 0:
            c0 = n_warm + kk * K + 1
            for s in range(K):
                seat[i, c0 + s] = yr[acc + s]
        if kk >= 0:
            for m in range(nm):
                rec_means[i, m] += means[r, m]
            mx = ip[I_MAX]
            for blk in range(3):
                for c in range(nc):
                    v = rec_max[i, blk, c]
                    base = mx + (blk * nc + c) * K
                    best = yr[base]
                    for s in range(1, K):
                        if yr[base + s] > best:
                            best = yr[base + s]
                    rec_max[i, blk, c] = max(v, best)
            p = 0.0
            for s in range(K * nc):
                p += yr[ip[I_FORCE] + s] * yr[ip[I_RATE] + s]
            rec_power[i] += p
            rec_steps[i] += 1
        if flags & INC_K:
            k[i] = kk + 1
        if flags & WRITE_OBS:
            ob0 = ip[I_OBS]
            for q in range(ip[I_NOBS]):
                obs[i, q] = yr[ob0 + q]
            w = ip[I_NOBS]
            for c in range(nc):
                obs[i, w + c] = last_action[i, c]
            npv = ip[I_NPREV]
            if npv:
                kp = min(kk + 1, preview.shape[1] - 1)
                w += nc
                for c in range(nc):
                    for d in range(npv):
                        obs[i, w + c * npv + d] = preview[i, kp, c, d] * prev_inv[c * npv + d]
    return True


@_jit(inline="always")
def _arenas(idx, ints, state, tables, consts, out):  # pragma: no cover - compiled
    """The kernels' arrays as views of the packed buffers (offsets and sizes in ``ip = ints[:N_IP]``)."""
    ip = ints[:N_IP]
    N, nc, ns, nm, size, npr = ip[I_N], ip[I_NC], ip[I_NS], ip[I_NM], ip[I_SIZE], ip[I_NPRIM]
    k = ints[N_IP : N_IP + N]
    pattern = ints[N_IP + N : N_IP + 2 * N]
    group = ints[N_IP + 2 * N : N_IP + 3 * N]
    steps = ints[N_IP + 3 * N : N_IP + 4 * N]
    cols = ints[ip[O_COLS] : ip[O_COLS] + 2 * size].reshape((2, size))
    sq_row = ints[ip[O_SQROW] : ip[O_SQROW] + ip[I_NNZ]]
    sq_col = ints[ip[O_SQCOL] : ip[O_SQCOL] + ip[I_NNZ]]
    z = state[ip[O_Z] : ip[O_Z] + N * ns].reshape((N, ns))
    force = state[ip[O_FORCE] : ip[O_FORCE] + N * nc].reshape((N, nc))
    command = state[ip[O_COMMAND] : ip[O_COMMAND] + N * nc].reshape((N, nc))
    last = state[ip[O_LAST] : ip[O_LAST] + N * nc].reshape((N, nc))
    nzr, npv, nps = ip[I_NZR], ip[I_NPREV], ip[I_NPVS]
    zr = state[ip[O_ZR] : ip[O_ZR] + N * nzr * nc].reshape((N, nzr, nc))
    preview = state[ip[O_PREVIEW] : ip[O_PREVIEW] + N * nps * nc * npv].reshape((N, nps, nc, npv))
    seat = state[ip[O_SEAT] : ip[O_SEAT] + N * ip[I_NSEAT]].reshape((N, ip[I_NSEAT]))
    rmeans = state[ip[O_RMEANS] : ip[O_RMEANS] + N * nm].reshape((N, nm))
    rmax = state[ip[O_RMAX] : ip[O_RMAX] + N * 3 * nc].reshape((N, 3, nc))
    rpower = state[ip[O_RPOWER] : ip[O_RPOWER] + N]
    ng, m_in = ip[I_G], ip[I_MIN]
    Mp = tables[ip[O_MS] : ip[O_MS] + ng * m_in * npr].reshape((ng, m_in, npr))
    T = tables[ip[O_T] : ip[O_T] + ng * nc * ns].reshape((ng, nc, ns))
    lo = tables[ip[O_LO] : ip[O_LO] + ng * nc].reshape((ng, nc))
    hi = tables[ip[O_HI] : ip[O_HI] + ng * nc].reshape((ng, nc))
    statics = tables[ip[O_STATICS] : ip[O_STATICS] + ng * nc].reshape((ng, nc))
    full = tables[ip[O_FULL] : ip[O_FULL] + ng]
    fastok = tables[ip[O_FASTOK] : ip[O_FASTOK] + ng]
    alpha = tables[ip[O_ALPHA] : ip[O_ALPHA] + size]
    beta = tables[ip[O_BETA] : ip[O_BETA] + size]
    fp = consts[ip[O_FP] : ip[O_FP] + N_FP]
    weights = consts[ip[O_WEIGHTS] : ip[O_WEIGHTS] + ip[I_NT]]
    prev_inv = consts[ip[O_PREVINV] : ip[O_PREVINV] + nc * npv]
    sq_val = consts[ip[O_SQVAL] : ip[O_SQVAL] + ip[I_NNZ]]
    nlp = ip[I_NLPRIM]
    Ml = tables[ip[O_ML] : ip[O_ML] + ng * m_in * nlp].reshape((ng, m_in, nlp))
    lean_cols = ints[ip[O_LEAN] : ip[O_LEAN] + 2 * ip[I_NLEAN]].reshape((2, ip[I_NLEAN]))
    n = idx.shape[0]
    o = 0  # the blocks of OUT_BLOCKS, in order
    Y = out[o : o + n * size].reshape((n, size))
    o += n * size
    target = out[o : o + n * nc].reshape((n, nc))
    o += n * nc
    prev = out[o : o + n * nc].reshape((n, nc))
    o += n * nc
    clipped = out[o : o + n * nc].reshape((n, nc))
    o += n * nc
    ok = out[o : o + n]
    o += n
    info = out[o : o + n * ip[I_NINFO]].reshape((n, ip[I_NINFO]))
    o += n * ip[I_NINFO]
    means = out[o : o + n * nm].reshape((n, nm))
    o += n * nm
    reward = out[o : o + n]
    o += n
    P = out[o : o + n * npr].reshape((n, npr))
    return (ip, k, pattern, group, steps, cols, sq_row, sq_col, z, force, command, last, zr, preview, seat, rmeans, rmax,
            rpower, Mp, T, lo, hi, statics, full, fastok, alpha, beta, fp, weights, prev_inv, sq_val, Y, target, prev,
            clipped, ok, info, means, reward, P, Ml, lean_cols)


@_jit()
def run(idx, a, ints, state, tables, consts, out, obs):  # pragma: no cover - compiled
    """``ip[I_REPEAT]`` control periods of envs ``idx`` with the actions ``a``, on the packed buffers: the
    integer arena ``ints`` (``ip`` and the per-env integers), the state arena ``state``, the parameter-set
    tables ``tables``, the constants ``consts``, the call's output buffer ``out`` and the observations
    (``ip[I_CHECK]`` and ``ip[I_FLAGS]`` are the call's other settings). Each period is :func:`begin`, then
    :func:`finish` while every row takes the one-matrix path (one call per control period, or per warm-up, in
    the common case; both inlined here: a call between compiled functions costs about 20 ns per array).
    With ``ip[I_LEAN]`` (the warm-up's periods before its last) the periods are lean: they compute only what the
    next period and the records read (the lean columns: the state, the end force, the contact and bump-stop
    checks, the seat acceleration), to the bit as the whole row has them, and no reward, info or observation.
    Returns :func:`begin`'s code of the period that stopped (``ip[I_DONE]`` periods were completed before it),
    or ``NON_FINITE``."""
    (ip, k, pattern, group, steps, cols, sq_row, sq_col, z, force, command, last, zr, preview, seat, rmeans, rmax,
     rpower, Mp, T, lo, hi, statics, full, fastok, alpha, beta, fp, weights, prev_inv, sq_val, Y, target, prev,
     clipped, ok, info, means, reward, P, Ml, lean_cols) = _arenas(idx, ints, state, tables, consts, out)
    check, flags, repeat, thin = ip[I_CHECK] != 0, ip[I_FLAGS], ip[I_REPEAT], ip[I_LEAN] != 0
    if thin:
        flags |= LEAN
    for it in range(repeat):
        ip[I_DONE] = it
        n_bad = begin(idx, a, ip, fp, z, force, command, last, zr, k, pattern, group, Ml if thin else Mp, T, lo, hi,
                      full, fastok, Y, ok, target, prev, clipped, check, P, lean_cols if thin else cols, alpha, beta)
        if n_bad != 0:
            if n_bad > 0:
                ip[I_KROWS] += idx.shape[0] - n_bad
            return n_bad
        ip[I_KROWS] += idx.shape[0]
        if not finish(idx, Y, ip, sq_row, sq_col, sq_val, weights, group, statics, lo, hi, z, force, k, seat, rmeans,
                      rmax, rpower, steps, info, means, reward, obs, last, preview, prev_inv, flags):
            return NON_FINITE
    ip[I_DONE] = repeat
    return OK_DONE


@_jit()
def run_finish(idx, ints, state, tables, consts, out, obs):  # pragma: no cover - compiled
    """:func:`finish` on the packed buffers, from the output rows ``Y`` already in ``out``."""
    (ip, k, pattern, group, steps, cols, sq_row, sq_col, z, force, command, last, zr, preview, seat, rmeans, rmax,
     rpower, Mp, T, lo, hi, statics, full, fastok, alpha, beta, fp, weights, prev_inv, sq_val, Y, target, prev,
     clipped, ok, info, means, reward, P, Ml, lean_cols) = _arenas(idx, ints, state, tables, consts, out)
    return finish(idx, Y, ip, sq_row, sq_col, sq_val, weights, group, statics, lo, hi, z, force, k, seat, rmeans,
                  rmax, rpower, steps, info, means, reward, obs, last, preview, prev_inv, ip[I_FLAGS])
