r"""One-step lookahead ("rollout") on the LQR's cost-to-go: the env's own step over a grid of actions.

Every control period, each candidate action is applied for one control period to the env's own car,
simulated from the current state with the package's compiled step (a *probe*
:class:`~suspension_env.envs.core.SuspensionCore` built from the env's config: the same kernels, the same
physics, the same reward), and scored by

    J(a) = -r(a) + x~_1(a)' P x~_1(a) / T,      x~_1 = x_1 - G z_r

with ``r`` the env's reward of that period (the mean over its physics samples of the weighted reward
terms), ``x_1`` the car-plus-filter state at its end, and ``P``, ``G`` the discrete LQR's Riccati solution
and static-deflection map (:class:`~.lqr.LQRDesign`; its cost is integrated over a period, hence ``/ T``).
The action is the candidate of least ``J``. On the linear model with every tire on the road, the LQR's
action minimizes ``J`` over unbounded actions (the Bellman equation of the same Riccati solution, up to
the env's per-sample mean against the design's exact integral), so the lookahead differs from the LQR
where the LQR's model is wrong about the next period: a saturated force, a damper that can only
dissipate, tire lift-off, bump stops.

Candidates: an even grid of ``candidates`` values over the action range ``[-1, 1]`` (semi-active: the
damper coefficient from ``c_min`` to ``c_max``; active: the force from ``-max_force`` to ``max_force``),
plus the (clipped) LQR's own action. On a vehicle with several corners the grid is applied to one corner
at a time, the others keeping the LQR's action (``1 + candidates * nc`` candidates).

Measured on quarter_semi_active (32 held-out episodes, seeds 200000..200031, 9-value grid): return
-2663.2 against the clipped LQR's -2684.5, +21 [95 % CI +18, +25].
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from ..envs.core import SuspensionCore
from ..validation import check_int
from .base import Controller
from .lqr import LQR

#: the largest grid a lookahead accepts (every candidate is one more car in the probe's batch)
MAX_CANDIDATES = 4096


class Lookahead(Controller):
    """One-step lookahead over a grid of actions, with the LQR's Riccati solution as the cost-to-go.

    Every control period, every candidate action is simulated for one period by the env's own compiled
    step (a probe core of the env's config, no second model of the dynamics) from the state read from the
    observation, and the candidate minimizing minus the period's reward plus ``x~' P x~ / T`` at its end
    is applied (see the module docstring). All envs of a batch and all their candidates are one probe step.

    Needs observation mode ``"state"`` (car states, road height under each wheel, comfort-filter states),
    like :class:`~.lqr.LQR`. Assumptions of the prediction:

    * the road is held at its current height under each wheel over the period (no road preview; the
      minimum-variance prediction of a road of waviness 2). On a road whose height does not change over
      the period the prediction is the env's step exactly;
    * the nominal vehicle (domain randomization and reset-time vehicle overrides are not seen);
    * the period's actuator force follows from its action alone, which holds without lag and rate limit: an
      env with either is refused.

    The action is an argmin over a finite set, so it is discontinuous in the observation (a small change
    of the state can switch the candidate), and no finer than the grid except where the LQR's action wins.

    Parameters
    ----------
    env : the environment (single or vector)
    candidates : number of grid values over the action range ``[-1, 1]`` (an integer, 2 to
        :data:`MAX_CANDIDATES`; default 9); the LQR's own action is a further candidate
    """

    name = "lookahead"
    needs_state = True

    def __init__(self, env: Any, candidates: int = 9) -> None:
        super().__init__(env)
        self.reader.state(np.zeros((1, self.reader.n_obs)), "lookahead control")  # the LQR's clear error
        act = self.layout.config.actuator
        if act.lag > 0 or act.rate_limit is not None:
            raise ValueError(f"lookahead control predicts the period from the last commanded force, exact only "
                             f"without an actuator lag or rate limit; this env has actuator.lag = {act.lag} s and "
                             f"actuator.rate_limit = {act.rate_limit} N/s (set lag 0 and rate_limit null)")
        candidates = check_int("candidates", candidates, minimum=2)
        if candidates > MAX_CANDIDATES:
            raise ValueError(f"candidates must be an integer from 2 to {MAX_CANDIDATES} (every candidate is one "
                             f"more car in the probe's batch), got {candidates!r}")
        self.candidates = candidates
        self.lqr = LQR(env)
        L = self.layout
        self.design = self.lqr.design
        self.P, self.G = self.design.P, self.design.G
        self.period = L.period
        self.grid = np.linspace(-1.0, 1.0, candidates)
        nc, M = self.nc, 1 + candidates * self.nc
        self.n_candidates = M
        # candidate j > 0 sets corner (j - 1) // candidates to grid[(j - 1) % candidates]
        self._corner = np.repeat(np.arange(nc), candidates)
        self._value = np.tile(self.grid, nc)
        cfg = L.config
        # the probe: the env's config (same vehicle, actuator, reward, physics) for one control period, no warm-up;
        # its road is set per call (held at the observed height), so the env's events are not its own (an event
        # farther than one period's travel would not even be a valid config for a one-period episode)
        self._probe_config = dataclasses.replace(
            cfg, episode_duration=cfg.control_period, warmup=0.0, info_signals=False,
            observation=dataclasses.replace(cfg.observation, noise=0.0),
            road=dataclasses.replace(cfg.road, kind="iso8608", events=()))
        self._probes: dict[int, SuspensionCore] = {}

    def _probe(self, rows: int) -> SuspensionCore:
        """The probe core for ``rows`` env-candidates (one per batch size seen, kept for the controller's life)."""
        core = self._probes.get(rows)
        if core is None:
            core = self._probes[rows] = SuspensionCore(self._probe_config, rows)
        return core

    def candidate_actions(self, phys: np.ndarray) -> np.ndarray:
        """The candidates ``(N, M, nc)`` of physical observations ``(N, n)``: the clipped LQR action first, then
        the grid, one corner at a time (the other corners at the LQR's action)."""
        base = np.clip(self.lqr.act(phys), -1.0, 1.0)
        M = self.n_candidates
        cand = np.repeat(base[:, None, :], M, axis=1)
        cand[:, 1 + np.arange(M - 1), self._corner] = self._value
        return cand

    def simulate(self, phys: np.ndarray, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One control period of the env's car from physical observations ``(N, n)`` for the actions
        ``(N, M, nc)``, the road held at its current height: ``(reward (N, M), state at the end (N, M, n_x))``
        (the env's reward of the period; the car-plus-filter state in the observation's order)."""
        x, zr = self.reader.state(phys, "lookahead control")
        actions = np.asarray(actions, dtype=float)
        N, M, nc = actions.shape
        if N != len(phys) or nc != self.nc:
            raise ValueError(f"actions must have shape ({len(phys)}, M, {self.nc}), got {actions.shape}")
        core = self._probe(N * M)
        ph = core.phys[0]
        # without lag and rate limit (refused at construction) the period's force follows from its action
        # alone: the previous force and command need no setting
        core.z[:] = np.repeat(x, M, axis=0)
        core.pattern[:] = np.repeat(ph.stepper.pattern(x, zr, np.zeros_like(zr)), M)
        core.k[:] = 0
        core.zr[:] = np.repeat(zr, M, axis=0)[:, None, :]  # the road held at its height over the period
        _, reward, _ = core.step(actions.reshape(N * M, nc), arrays=False)
        return reward.reshape(N, M).copy(), core.z.reshape(N, M, -1).copy()

    def scores(self, phys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(candidates (N, M, nc), J (N, M))``: the candidate actions of physical observations ``(N, n)`` and
        their costs ``-r + x~' P x~ / T`` (the action is the candidate of least cost)."""
        _, zr = self.reader.state(phys, "lookahead control")
        cand = self.candidate_actions(phys)
        reward, x1 = self.simulate(phys, cand)
        xt = x1 - (zr @ self.G.T)[:, None, :]
        return cand, -reward + np.einsum("nmi,ij,nmj->nm", xt, self.P, xt) / self.period

    def act(self, phys: np.ndarray) -> np.ndarray:
        """The candidate of least cost for each row of physical observations ``(N, n)``."""
        cand, J = self.scores(phys)
        return cand[np.arange(len(phys)), np.argmin(J, axis=1)]

    def describe(self) -> str:
        """The grid and the LQR it scores with (for evaluation reports)."""
        return f"candidates={self.candidates} per corner + the LQR's action, {self.lqr.describe()}"


__all__ = ["MAX_CANDIDATES", "Lookahead"]
