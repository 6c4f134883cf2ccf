"""Compiled (Numba) kernels of one control period for a batch of envs.

The kernels read the same precomputed one-matrix maps as the NumPy formulation
(:func:`~suspension_env.envs.outputs.fast_matrix`: the linear sub-steps, comfort filters and every
output multiplied out, derived from the stepper's exact discretization tables); they do not derive the
dynamics a second time. One call per control period does, for every env of the batch: the action
checks and clipping, the actuator command (rate limit), the output row ``Y = v @ M``, the contact and
bump-stop checks (the dispatch between the one-matrix path and the exact physics steps), and, where
every row took the one-matrix path, the reward terms, the info signals, the episode records and the
observation (:func:`finish`). Rows that fail the checks are stepped by the exact NumPy path
(:meth:`SuspensionCore._slow`), then :func:`finish` runs on all rows.

Loops are batch-major (one env's row at a time, contiguous), compiled once per machine (``cache=True``;
Numba falls back to a user cache directory on a read-only install) and release the GIL; they use no BLAS.
With ``NUMBA_DISABLE_JIT=1`` they run as plain Python (slow, for debugging).
"""

from __future__ import annotations

import numpy as np
from numba import njit

# integer parameters (``ip``) of the kernels, by index
(I_MODE, I_K, I_NS, I_NC, I_NWARM, I_STOPS, I_FAST, I_NCTRL, I_Z, I_FEND, I_OBS, I_NOBS, I_ACC, I_AW, I_SQ0,
 I_SQ1, I_MAX, I_CHK0, I_CHK1, I_TRAVEL, I_RATIO, I_RATE, I_FORCE, I_AIR, I_WACC, I_SIZE, I_NCH, I_NT,
 I_NPREV, I_DONE, I_AIRBORNE) = range(31)
N_IP = 31
# float parameters (``fp``)
F_MAXF, F_RSTEP, F_CMIN, F_CMAX = range(4)
N_FP = 4
MODE_ACTIVE, MODE_RATE, MODE_SEMI = 0, 1, 2
# columns of the compact info row after the reward terms: bump_stop, body_acceleration, then blocks
OK_DONE, BAD_ACTION, PAST_ROAD, NON_FINITE = 0, -1, -2, -3
# flags of :func:`finish`
WRITE_STATE, INC_K, WRITE_OBS = 1, 2, 4


@njit(cache=True, nogil=True)
def begin(idx, a, ip, fp, z, force, command, last_action, zr, k, pattern, group, Ms, T, lo, hi, full,
          fastok, Y, ok, target, prev, clipped, check):  # pragma: no cover - compiled
    """Validate and clip the actions ``a (n, nc)`` of envs ``idx``, command the actuators and compute the
    one-matrix output rows ``Y (n, size)`` with their ``ok`` flags (every tire in contact, no bump stop
    touched). Returns the number of rows that need the exact physics steps, or ``BAD_ACTION`` (a
    non-finite action; nothing changed) or ``PAST_ROAD`` (an env is at the end of its road)."""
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
    size = ip[I_SIZE]
    stops = ip[I_STOPS] != 0
    for r in range(n):
        i = idx[r]
        g = group[i]
        if ip[I_FAST] == 0 or not fastok[g]:
            ok[r] = False
            n_bad += 1
            continue
        M = Ms[g]
        yr = Y[r]
        for s in range(size):
            yr[s] = 0.0
        j = 0
        for q in range(ns):
            _axpy(yr, z[i, q], M[j])
            j += 1
        for c in range(nc):
            _axpy(yr, target[r, c], M[j])
            j += 1
        for c in range(nc):
            _axpy(yr, prev[r, c], M[j])
            j += 1
        b = ip[I_NWARM] + k[i] * K
        for s in range(K + 1):
            for c in range(nc):
                _axpy(yr, zr[i, b + s, c], M[j])
                j += 1
        _axpy(yr, 1.0, M[j])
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


@njit(cache=True, nogil=True, inline="always")
def _axpy(y, a, x):  # pragma: no cover - compiled
    if a != 0.0:
        for s in range(y.shape[0]):
            y[s] += a * x[s]


@njit(cache=True, nogil=True)
def finish(idx, Y, ip, avg, weights, group, statics, lo, hi, z, force, k, seat, rec_means, rec_max, rec_power,
           rec_steps, info, means, reward, obs, last_action, preview, prev_inv, flags):  # pragma: no cover
    """From the output rows ``Y`` of envs ``idx``: the new state and actuator force, the per-step means,
    the rewards, the compact info rows, the episode records (the seat acceleration during the warm-up,
    ``k < 0``); with the ``flags`` ``WRITE_STATE`` the new state, ``INC_K`` the step counter ``k += 1``,
    ``WRITE_OBS`` the observations (without noise).
    Returns False where a state is not finite (nothing changed then)."""
    n = idx.shape[0]
    K, ns, nc, nch, nt = ip[I_K], ip[I_NS], ip[I_NC], ip[I_NCH], ip[I_NT]
    z0, fe = ip[I_Z], ip[I_FEND]
    for r in range(n):
        for q in range(ns):
            if not np.isfinite(Y[r, z0 + q]):
                return False
    sq0, sq1 = ip[I_SQ0], ip[I_SQ1]
    nm = avg.shape[1]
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
        for m in range(nm):
            means[r, m] = 0.0
        for s in range(sq0, sq1):
            y2 = yr[s] * yr[s]
            row = avg[s - sq0]
            for m in range(nm):
                if row[m] != 0.0:
                    means[r, m] += y2 * row[m]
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
        kk = k[i]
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


@njit(cache=True, nogil=True)
def period(idx, a, ip, fp, z, force, command, last_action, zr, k, pattern, group, Ms, T, lo, hi, full, fastok, Y,
           ok, target, prev, clipped, check, avg, weights, statics, seat, rec_means, rec_max, rec_power, rec_steps,
           info, means, reward, obs, preview, prev_inv, flags, repeat):  # pragma: no cover - compiled
    """``repeat`` control periods with the same action: :func:`begin`, then :func:`finish` while every row
    takes the one-matrix path (one call per control period, or per warm-up, in the common case). Returns
    :func:`begin`'s code of the period that stopped (``ip[I_DONE]`` periods were completed before it), or
    ``NON_FINITE``."""
    for it in range(repeat):
        ip[I_DONE] = it
        n_bad = begin(idx, a, ip, fp, z, force, command, last_action, zr, k, pattern, group, Ms, T, lo, hi, full,
                      fastok, Y, ok, target, prev, clipped, check)
        if n_bad != 0:
            return n_bad
        if not finish(idx, Y, ip, avg, weights, group, statics, lo, hi, z, force, k, seat, rec_means, rec_max,
                      rec_power, rec_steps, info, means, reward, obs, last_action, preview, prev_inv, flags):
            return NON_FINITE
    ip[I_DONE] = repeat
    return OK_DONE
