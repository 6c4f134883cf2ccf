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
    core alone (bump stops not engaged), as the fast path assumes."""
    m, st = phys.model, phys.stepper
    n, K, ns = Z.shape
    nc = layout.nc
    L = layout
    Zf, Pf = Z.reshape(-1, ns), P.reshape(-1)
    zs = zr[:, 1:].reshape(-1, nc)
    dzs = (np.diff(zr, axis=1) / dt).reshape(-1, nc)
    if semi_active:
        force, damping = np.zeros_like(zs), (act[:, 1:] - phys.c_nominal).reshape(-1, nc)
    else:
        force, damping = act[:, 1:].reshape(-1, nc), None
    xdot = st.derivative(Zf, Pf, force, zs, dzs, damping, nonlinear=not linear)[:, : m.n_car]
    car = m.car
    nd, nb = car.n_dof, len(car.body_dofs)
    Y = np.zeros((n, L.size))
    Y[:, L.z] = Z[:, -1]
    Y[:, L.force_end] = act[:, -1]
    w = m.weighted(Zf, xdot)
    for j in range(len(m.channels)):
        Y[:, L.channel(L.acc, j)] = (xdot @ m.signal_row(j)).reshape(n, K)
        Y[:, L.channel(L.aw, j)] = w[:, j].reshape(n, K)
    on = ((Pf[:, None] >> np.arange(nc)) & 1).astype(bool)
    tire = np.where(on, m.tire_force_if_contact(Zf, zs, dzs), 0.0)
    if clip_tire:
        tire = np.maximum(tire, 0.0)
    ratio = (tire / m.static_loads).reshape(n, -1)
    Y[:, L.ratio] = ratio
    Y[:, L.load] = ratio - 1.0
    Y[:, L.negload] = corner_major(1.0 - ratio, K, nc)
    Y[:, L.pen] = m.tire_penetration(Zf, zs).reshape(n, -1)
    travel = m.travel(Zf).reshape(n, -1)
    rate = m.travel_rate(Zf).reshape(n, -1)
    Y[:, L.travel] = travel
    Y[:, L.ext] = corner_major(travel, K, nc)
    Y[:, L.comp] = -Y[:, L.ext]
    Y[:, L.travel_n] = travel / travel_limit
    Y[:, L.rate] = rate
    device = -act[:, 1:].reshape(n, -1) * rate if semi_active else act[:, 1:].reshape(n, -1)
    Y[:, L.force] = device
    if not semi_active:
        Y[:, L.effort] = device / max_force
    air = (~on).reshape(n, K, nc)
    Y[:, L.air] = air.reshape(n, -1)
    Y[:, L.airany] = air.any(axis=2)
    last = xdot.reshape(n, K, -1)[:, -1]
    Y[:, L.wheel_acc] = last[:, nd + nb :]
    bp = car.travel_map[:, :nb]  # body-point coefficients of each corner
    Y[:, L.bp_acc] = last[:, nd : nd + nb] @ bp.T
    Y[:, L.bp_vel] = Z[:, -1, nd : nd + nb] @ bp.T
    rot = [nd + car.body_dofs.index(d) for d in phys.vehicle.rotational_dofs]
    Y[:, L.rot_rate] = Z[:, -1, rot]
    if obs_mode == "sensors":
        parts = [Y[:, L.bp_acc], Y[:, L.bp_vel], travel[:, -nc:], rate[:, -nc:], Y[:, L.wheel_acc], Y[:, L.rot_rate]]
    else:
        parts = [Z[:, -1, : m.n_car], zr[:, -1], Z[:, -1, m.n_car :]]  # car, road under the wheels, filters
    Y[:, L.obs] = np.concatenate(parts, axis=1) * obs_inv_scale
    return Y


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
