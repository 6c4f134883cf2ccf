"""Everything the env needs from one control period, as one flat output row per env.

:func:`sample_outputs` computes the row from the states at the physics samples (any contact pattern,
any force law: the general path). Where the model is linear over the whole period (every tire on
the road, an active force that does not depend on the state) the same function, evaluated once on
the basis inputs, gives a matrix ``M`` with ``Y = [z0, F, f_prev, zr_0..zr_K, 1] @ M``
(:func:`fast_matrix`): the fast path is this function multiplied out, not a second formula.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..jit import jit
from ..models.exact import state_force, tire_force, tire_penetration

#: The files this module's compiled code inlines, with their digests (Numba's cache: suspension_env.jit)
_COMPILED_WITH = {"jit.py": "8e02e8a4bc298033", "models/exact.py": "98c6c419aa64ad54"}

if TYPE_CHECKING:
    from ..models import Physics


def actuator_samples(target: np.ndarray, previous: np.ndarray, decay: np.ndarray) -> np.ndarray:
    """Actuator output at the K+1 physics samples of a control period, ``(n, K+1, nc)``.

    First-order lag towards ``target`` from ``previous``: ``target + (previous - target) * decay`` with
    ``decay = exp(-t / lag)`` (all zeros without lag: the command acts at once and is held).
    """
    return target[:, None, :] + (previous - target)[:, None, :] * decay[None, :, None]


@dataclass(frozen=True)
class OutputLayout:
    """Column slices of an output row; per-sample blocks are sample-major (sample i, corner c), the
    comfort blocks channel-major (channel j, sample i).

    The squared reward signals are contiguous (``squared``: the weighted comfort channels, load,
    travel/limit, force/max_force, any-airborne), and so are the recorder's maxima (``maxima``: travel,
    -travel, -load, corner-major: corner c, sample i) and the contact check (``check``: tire force /
    static load, penetration).

    Parameters
    ----------
    n_state : augmented state size;  K : physics samples per control period;  nc : corners
    n_obs : measured (noisy) observation channels;  n_channels : comfort channels
    n_rot : rotational body dofs (their rates are sensor channels)
    """

    n_state: int
    K: int
    nc: int
    n_obs: int
    n_channels: int = 1
    n_rot: int = 0
    z: slice = field(init=False)
    force_end: slice = field(init=False)
    obs: slice = field(init=False)
    acc: slice = field(init=False)
    aw: slice = field(init=False)
    load: slice = field(init=False)
    travel_n: slice = field(init=False)
    effort: slice = field(init=False)
    airany: slice = field(init=False)
    travel: slice = field(init=False)
    ext: slice = field(init=False)
    comp: slice = field(init=False)
    negload: slice = field(init=False)
    ratio: slice = field(init=False)
    pen: slice = field(init=False)
    rate: slice = field(init=False)
    force: slice = field(init=False)
    air: slice = field(init=False)
    wheel_acc: slice = field(init=False)
    bp_acc: slice = field(init=False)
    bp_vel: slice = field(init=False)
    rot_rate: slice = field(init=False)
    squared: slice = field(init=False)
    maxima: slice = field(init=False)
    check: slice = field(init=False)
    size: int = field(init=False)

    def __post_init__(self) -> None:
        K, nc, nch = self.K, self.nc, self.n_channels
        sizes = {
            "z": self.n_state, "force_end": nc, "obs": self.n_obs, "acc": K * nch,
            "aw": K * nch, "load": K * nc, "travel_n": K * nc, "effort": K * nc, "airany": K,
            "ext": K * nc, "comp": K * nc, "negload": K * nc, "travel": K * nc,
            "ratio": K * nc, "pen": K * nc,
            "rate": K * nc, "force": K * nc, "air": K * nc, "wheel_acc": nc, "bp_acc": nc, "bp_vel": nc,
            "rot_rate": self.n_rot,
        }
        start = 0
        for name, size in sizes.items():
            object.__setattr__(self, name, slice(start, start + size))
            start += size
        object.__setattr__(self, "size", start)
        object.__setattr__(self, "squared", slice(self.aw.start, self.airany.stop))
        object.__setattr__(self, "maxima", slice(self.ext.start, self.negload.stop))
        object.__setattr__(self, "check", slice(self.ratio.start, self.pen.stop))

    def channel(self, block: slice, j: int) -> slice:
        """The K samples of comfort channel ``j`` in ``block`` (``acc`` or ``aw``)."""
        return slice(block.start + j * self.K, block.start + (j + 1) * self.K)

    @property
    def seat(self) -> slice:
        """The seat's vertical acceleration samples (comfort channel 0)."""
        return self.channel(self.acc, 0)

    def averaging(self, channel_terms: tuple[str, ...]) -> np.ndarray:
        """Matrix from the squared block to the per-step means: the reward terms of
        :data:`~suspension_env.envs.reward.REWARD_TERMS` (comfort channel ``j`` feeding the term
        ``channel_terms[j]``; a term the vehicle has no signal for stays 0), then per corner the mean
        squared dynamic load ratio, then per corner the mean squared travel / limit."""
        from .reward import REWARD_TERMS

        K, nc = self.K, self.nc
        off = self.aw.start
        sq = self.squared
        nt = len(REWARD_TERMS)
        avg = np.zeros((sq.stop - sq.start, nt + 2 * nc))
        for j, term in enumerate(channel_terms):
            blk = self.channel(self.aw, j)
            avg[blk.start - off : blk.stop - off, REWARD_TERMS.index(term)] = 1.0 / K
        for name, blk in (("tire_load", self.load), ("travel", self.travel_n), ("effort", self.effort),
                          ("airborne", self.airany)):
            avg[blk.start - off : blk.stop - off, REWARD_TERMS.index(name)] = 1.0 / K
        for j, blk in enumerate((self.load, self.travel_n)):
            for c in range(nc):
                avg[blk.start - off + c : blk.stop - off : nc, nt + j * nc + c] = 1.0 / K
        return avg


def corner_major(block: np.ndarray, K: int, nc: int) -> np.ndarray:
    """Reorder a sample-major ``(n, K*nc)`` block to corner-major (corner c, sample i)."""
    return block.reshape(-1, K, nc).transpose(0, 2, 1).reshape(-1, K * nc)


def sample_outputs(
    phys: Physics, Z: np.ndarray, P: np.ndarray, act: np.ndarray, zr: np.ndarray, *, dt: float,
    semi_active: bool, layout: OutputLayout, obs_mode: str, obs_inv_scale: np.ndarray, max_force: float,
    travel_limit: float, clip_tire: bool = True, linear: bool = False,
) -> np.ndarray:
    """Output rows ``(n, layout.size)`` from states ``Z (n, K, n_state)`` after each physics step,
    patterns ``P (n, K)``, actuator samples ``act (n, K+1, nc)`` (force in N, or the semi-active
    damping coefficient in N*s/m) and road samples ``zr (n, K+1, nc)``. ``linear=True``: the linear
    core alone (bump stops not engaged), as the fast path assumes. One compiled call
    (:func:`_outputs`) on the model's tables (:func:`_output_tables`, built once per model and layout)."""
    if obs_mode not in ("sensors", "state"):
        raise ValueError(f"obs_mode must be 'sensors' or 'state', got {obs_mode!r}")
    key = ("outputs", layout.n_state, layout.K, layout.nc, layout.n_obs, layout.n_channels, layout.n_rot, obs_mode,
           np.asarray(obs_inv_scale, dtype=float).tobytes())
    tables = phys.fast_cache.get(key)
    if tables is None:
        tables = phys.fast_cache[key] = _output_tables(phys, layout, obs_mode, obs_inv_scale)
    Y = np.zeros((Z.shape[0], layout.size))
    _outputs(np.ascontiguousarray(Z, dtype=float), np.ascontiguousarray(P, dtype=np.int64),
             np.ascontiguousarray(act, dtype=float), np.ascontiguousarray(zr, dtype=float), float(dt),
             bool(semi_active), bool(clip_tire), bool(linear), float(max_force), float(travel_limit), *tables, Y)
    return Y


#: The blocks of :class:`OutputLayout` whose start :func:`_outputs` reads, in the order of its ``lay`` argument.
_BLOCKS = ("z", "force_end", "obs", "acc", "aw", "load", "travel_n", "effort", "airany", "ext", "comp", "negload",
           "travel", "ratio", "pen", "rate", "force", "air", "wheel_acc", "bp_acc", "bp_vel", "rot_rate")


def _output_tables(phys: Physics, layout: OutputLayout, obs_mode: str, obs_inv_scale: np.ndarray) -> tuple[object, ...]:
    """What :func:`_outputs` reads of the model: the car rows of ``A_p, B_p`` per contact pattern, the comfort
    channels (signal rows, filter slices, ``C_w``, ``D_w``), the corner data and the layout's block starts."""
    m = phys.model
    car = m.car
    n_car, ns, nch = m.n_car, m.n_states, len(m.channels)
    Ac = np.zeros((m.n_patterns, n_car, ns))
    Bc = np.zeros((m.n_patterns, n_car, m.n_inputs))
    for p in range(m.n_patterns):
        A, B = m.continuous(p)
        Ac[p], Bc[p] = A[:n_car], B[:n_car]
    sig = np.array([m.signal_row(k) for k in range(nch)]).reshape(nch, n_car)
    fsl = np.array([[sl.start, sl.stop] for sl in m.filter_slices], dtype=np.int64).reshape(nch, 2)
    width = max([1] + [b - a for a, b in fsl])
    Cw, Dw = np.zeros((nch, width)), np.zeros(nch)
    for k, ch in enumerate(m.channels):
        _, _, C, D = m._filter_ss(ch.weighting)
        Cw[k, : C.shape[1]], Dw[k] = C[0], D[0, 0]
    rot = np.array([car.n_dof + car.body_dofs.index(d) for d in phys.vehicle.rotational_dofs], dtype=np.int64)
    lay = np.array([getattr(layout, b).start for b in _BLOCKS], dtype=np.int64)
    nb, nd, static, kt, ct, S, c_lin, dmp_on, dv, df, dn, stop_on, stops = phys.stepper.car_data
    return (Ac, Bc, sig, fsl, Cw, Dw, rot, lay, obs_mode == "sensors", np.ascontiguousarray(obs_inv_scale, dtype=float),
            nb, nd, static, kt, ct, S, c_lin, phys.c_nominal, dmp_on, dv, df, dn, stop_on, stops)


@jit()
def _outputs(Z, P, act, zr, dt, semi, clip_tire, linear, max_force, travel_limit, Ac, Bc, sig, fsl, Cw, Dw, rot, lay,
             sensors, inv_scale, nb, nd, static, kt, ct, S, c_lin, c_nom, dmp_on, dv, df, dn, stop_on, stops, Y
             ):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """The output rows ``Y`` (zeroed, ``(n, size)``) of :func:`sample_outputs`; ``lay`` holds the block starts
    in the order of :data:`_BLOCKS`. The car's state derivative at each sample is ``A_p z + B_p u`` with
    ``u = [f, z_r, z_r', 1]``, ``f`` the actuator force plus (unless ``linear``) the state-dependent force."""
    n, K, ns = Z.shape
    nc = zr.shape[2]
    n_car, nch, nrot = Ac.shape[1], sig.shape[0], rot.shape[0]
    o_z, o_fe, o_obs, o_acc, o_aw, o_load, o_tn, o_eff, o_any, o_ext, o_comp, o_neg, o_tr, o_ratio, o_pen, o_rate, \
        o_force, o_air, o_wacc, o_bpa, o_bpv, o_rot = (lay[0], lay[1], lay[2], lay[3], lay[4], lay[5], lay[6], lay[7],
                                                         lay[8], lay[9], lay[10], lay[11], lay[12], lay[13], lay[14],
                                                         lay[15], lay[16], lay[17], lay[18], lay[19], lay[20], lay[21])
    off = np.zeros(nc, dtype=np.bool_)
    curves = off if linear else dmp_on  # the linear core alone: no damper curve, no bump stop
    stopped = off if linear else stop_on
    f = np.empty(nc)
    fs = np.empty(nc)
    d = np.zeros(nc)
    u = np.empty(3 * nc + 1)
    xd = np.empty(n_car)
    tr = np.empty(nc)
    rt = np.empty(nc)
    for r in range(n):
        y = Y[r]
        for i in range(K):
            z = Z[r, i]
            p = P[r, i]
            for c in range(nc):
                a = act[r, i + 1, c]
                if semi:
                    d[c] = a - c_nom[c]
                    f[c] = 0.0
                else:
                    f[c] = a
            # the state-dependent force (the stepper's own law), then u = [f, z_r, z_r', 1]
            state_force(z, fs, d, semi, S, nd, c_lin, curves, dv, df, dn, stopped, stops)
            for c in range(nc):
                u[c] = f[c] + fs[c]
                u[nc + c] = zr[r, i + 1, c]
                u[2 * nc + c] = (zr[r, i + 1, c] - zr[r, i, c]) / dt
            u[3 * nc] = 1.0
            A, B = Ac[p], Bc[p]
            for q in range(n_car):
                acc = 0.0
                for j in range(ns):
                    acc += A[q, j] * z[j]
                for j in range(3 * nc + 1):
                    acc += B[q, j] * u[j]
                xd[q] = acc
            for k in range(nch):
                a = 0.0
                for q in range(n_car):
                    a += sig[k, q] * xd[q]
                w = Dw[k] * a
                for q in range(fsl[k, 1] - fsl[k, 0]):
                    w += Cw[k, q] * z[fsl[k, 0] + q]
                y[o_acc + k * K + i] = a
                y[o_aw + k * K + i] = w
            airany = 0.0
            for c in range(nc):
                s, v = 0.0, 0.0
                for q in range(nd):
                    s += S[c, q] * z[q]
                    v += S[c, q] * z[nd + q]
                tr[c], rt[c] = s, v
                zw, vw = z[nb + c], z[nd + nb + c]
                on = (p >> c) & 1
                tire = tire_force(static[c], kt[c], ct[c], u[nc + c], u[2 * nc + c], zw, vw) if on else 0.0
                if clip_tire:
                    tire = max(tire, 0.0)
                ratio = tire / static[c]
                e = i * nc + c  # sample-major
                cm = c * K + i  # corner-major
                y[o_ratio + e] = ratio
                y[o_load + e] = ratio - 1.0
                y[o_neg + cm] = 1.0 - ratio
                y[o_pen + e] = tire_penetration(static[c], kt[c], u[nc + c], zw)
                y[o_tr + e] = s
                y[o_ext + cm] = s
                y[o_comp + cm] = -s
                y[o_tn + e] = s / travel_limit
                y[o_rate + e] = v
                dev = -act[r, i + 1, c] * v if semi else act[r, i + 1, c]
                y[o_force + e] = dev
                if not semi:
                    y[o_eff + e] = dev / max_force
                if not on:
                    y[o_air + e] = 1.0
                    airany = 1.0
            y[o_any + i] = airany
        zl = Z[r, K - 1]
        for q in range(ns):
            y[o_z + q] = zl[q]
        for c in range(nc):
            y[o_fe + c] = act[r, K, c]
            y[o_wacc + c] = xd[nd + nb + c]
            ba, bv = 0.0, 0.0
            for b in range(nb):
                ba += xd[nd + b] * S[c, b]
                bv += zl[nd + b] * S[c, b]
            y[o_bpa + c] = ba
            y[o_bpv + c] = bv
        for j in range(nrot):
            y[o_rot + j] = zl[rot[j]]
        o = o_obs
        if sensors:
            for c in range(nc):
                y[o + c] = y[o_bpa + c]
                y[o + nc + c] = y[o_bpv + c]
                y[o + 2 * nc + c] = tr[c]
                y[o + 3 * nc + c] = rt[c]
                y[o + 4 * nc + c] = y[o_wacc + c]
            for j in range(nrot):
                y[o + 5 * nc + j] = y[o_rot + j]
        else:
            for q in range(n_car):
                y[o + q] = zl[q]
            for c in range(nc):
                y[o + n_car + c] = zr[r, K, c]
            for q in range(ns - n_car):
                y[o + n_car + nc + q] = zl[n_car + q]
        for q in range(inv_scale.shape[0]):
            y[o + q] *= inv_scale[q]


def fast_matrix(phys: Physics, decay: np.ndarray, *, layout: OutputLayout, **kw: object) -> np.ndarray:
    """``M`` with ``Y = [z0, F, f_prev, zr_0..zr_K, 1] @ M`` for every tire in contact and an active
    force (``F`` the commanded force, ``f_prev`` the actuator force at the start of the period)."""
    cmap = phys.control_map
    K, nc, ns = layout.K, layout.nc, layout.n_state
    m_in = ns + 2 * nc + (K + 1) * nc + 1
    V = np.vstack([np.eye(m_in), np.zeros((1, m_in))])  # basis inputs, then the zero input
    z0 = V[:, :ns]
    target, prev = V[:, ns : ns + nc], V[:, ns + nc : ns + 2 * nc]
    zr = V[:, ns + 2 * nc : ns + 2 * nc + (K + 1) * nc].reshape(-1, K + 1, nc)
    act = actuator_samples(target, prev, decay)
    v_map = np.concatenate([z0, act.reshape(len(V), -1), zr.reshape(len(V), -1), V[:, -1:]], axis=1)
    Z = (v_map @ cmap.matrix_T).reshape(-1, K, ns)
    P = np.full((len(V), K), phys.model.full_contact, dtype=np.int64)
    Yb = sample_outputs(phys, Z, P, act, zr, semi_active=False, layout=layout, clip_tire=False, linear=True,
                        **kw)  # type: ignore[arg-type]
    offset = Yb[-1]  # outputs at v = 0: the affine part
    M = Yb[:-1] - offset
    M[-1] = Yb[m_in - 1]  # the constant input carries the affine part
    return np.ascontiguousarray(M)
