"""The LQR that knows what its own front wheels have seen: wheelbase preview, with memory.

On a car with a wheelbase the rear wheel runs over the road the front wheel on its track crossed
``tau = (x_front - x_rear) / speed`` earlier, so the road velocities at the wheels are not the
independent white noise the plain LQR assumes: the recent history of the leading wheels' road heights
(which the ``state`` observation measures at every control step) is a preview of the trailing wheels'
coming road. This controller is the optimal linear controller for that information: the discrete
preview LQR (:func:`~suspension_env.controllers.lqr.lqr_design` with ``preview_steps``) fed, by
certainty equivalence, the conditional expectation of every wheel's road increments over the next
``N_p = ceil(max tau / T)`` periods: a trailing wheel's increments are its leader's recorded ones
(interpolated linearly between control samples at the fractional delay), and whatever lies in the
future of the leading wheels is expected to be zero (the white road velocity of ISO 8608, w = 2).
It needs no road sensor, only memory, so it bounds what a policy *without road preview* but with
memory can reach; a memoryless policy (an MLP on the current observation) can sit between the plain
LQR and this bound, because the current state itself carries part of that history.

The memory is the recurrent ``state`` of Stable-Baselines3's ``predict``: the road heights under every
wheel at the last ``N_p + 2`` control steps, ``(N, N_p + 2, nc)``, reset where ``episode_start`` is set
(filled from the wheels' current heights: the leader's line between the trailing wheel's height,
``tau`` ago, and its own, now).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..envs.config import RewardConfig
from .base import Controller
from .lqr import LQR, _reward


class WheelbaseLQR(LQR):
    """The preview LQR fed the leading wheels' recorded road as the trailing wheels' preview.

    Needs observation mode ``"state"`` (the road height under each wheel). Equal to :class:`LQR` on a
    vehicle whose wheels all lead their track (the quarter car).

    Parameters
    ----------
    env : the environment (single or vector)
    speed : vehicle speed, m/s (default: the env's fixed ``road.speed_range``; required when it is a range)
    reward : design weights (default: the env's)
    """

    name = "lqr_wheelbase"
    needs_speed = True
    recurrent = True

    def __init__(self, env: Any, speed: float | None = None, reward: RewardConfig | dict[str, float] | None = None) -> None:
        Controller.__init__(self, env)
        self._require(preview=False)
        L = self.layout
        self.reward = _reward(L.config.reward, reward)
        self.speed = self._episode_speed(speed)
        T = L.period
        v = L.vehicle
        lead: dict[str, int] = {}
        for c in v.corners:  # the leading corner of every track
            if c.track not in lead or c.x > v.corners[lead[c.track]].x:
                lead[c.track] = v.corner_names.index(c.name)
        self.leader = np.array([lead[c.track] for c in v.corners])
        self.delay = np.array([(v.corners[lead[c.track]].x - c.x) / self.speed / T for c in v.corners])  # periods
        self.steps = int(np.ceil(self.delay.max() - 1e-9))
        self.memory = self.steps + 2
        self.design = self._design(self.steps)

    def initial_memory(self, zr: np.ndarray) -> np.ndarray:
        """Memory ``(N, memory, nc)`` at an episode start: each leader's road as the straight line from its
        follower's height ``tau`` ago to its own now (leaders and vehicles without followers: constant)."""
        n, nc = zr.shape
        age = np.arange(self.memory)[::-1]  # periods ago of each memory slot (oldest first)
        out = np.repeat(zr[:, None, :], self.memory, axis=1)
        for c in range(nc):
            tau = self.delay[c]
            if tau > 0:
                lead = self.leader[c]
                frac = np.clip(age / tau, 0.0, 1.0)
                out[:, :, lead] = zr[:, None, lead] + (zr[:, None, c] - zr[:, None, lead]) * frac[None, :]
        return out

    def road_increments(self, memory: np.ndarray) -> np.ndarray:
        """``D = [d_k, d_(k+1), ...]`` (N, N_p * nc): the expected road increments under each wheel."""
        n, m, nc = memory.shape
        j = np.arange(self.steps + 1)
        heights = np.empty((n, nc, self.steps + 1))
        for c in range(nc):
            # the road under wheel c at period k + j is its leader's at k + j - tau (no later than now)
            ago = np.clip(self.delay[c] - j, 0.0, m - 1.0)
            pos = (m - 1.0) - ago  # fractional memory index
            lo = np.floor(pos).astype(int)
            hi = np.minimum(lo + 1, m - 1)
            w = pos - lo
            h = memory[:, :, self.leader[c]]
            heights[:, c] = h[:, lo] * (1.0 - w) + h[:, hi] * w
        d = np.diff(heights, axis=2)  # (N, nc, N_p)
        return d.transpose(0, 2, 1).reshape(n, -1)

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """As :meth:`Controller.predict`; ``state`` is the road memory (None: a new episode)."""
        single, phys = self.physical_batch(observation)
        x, zr = self.reader.state(phys, "LQR wheelbase preview")
        shape = (len(zr), self.memory, self.nc)
        if state is not None and (not isinstance(state, np.ndarray) or state.shape != shape):
            raise ValueError(f"state must be None (a new episode) or the road memory this controller returned, an "
                             f"array of shape {shape}; got {type(state).__name__} {getattr(state, 'shape', state)!r}")
        if state is None:
            memory = self.initial_memory(zr)
        else:
            memory = np.concatenate([state[:, 1:], zr[:, None, :]], axis=1)
            if episode_start is not None:
                new = np.asarray(episode_start, dtype=bool).reshape(-1)
                if new.any():
                    memory[new] = self.initial_memory(zr[new])
        force = self.design.force(x, zr, self.road_increments(memory) if self.steps else None)
        action = np.clip(self.realize(force, phys), -1.0, 1.0).astype(np.float32)
        return (action[0] if single else action), memory

    def describe(self) -> str:
        T = self.layout.period
        return f"wheelbase preview {self.steps} periods ({self.speed:g} m/s, period={T} s)"
