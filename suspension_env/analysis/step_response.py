"""Body response to a road step under every wheel: overshoot, 2 % settling time, response type."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..models import Stepper, VehicleParams, describe
from ..validation import check_memory
from ._common import positive
from .modes import bounce_mode


@dataclass(frozen=True)
class StepResponse:
    """Step response of the body's heave (the centre of gravity) to a road step of ``height``."""

    t: np.ndarray  # s
    body_displacement: np.ndarray  # m
    height: float  # m
    overshoot: float  # %, peak above the final value relative to the step
    settling_time: float  # s, last time outside +-2 % of the final value
    response_type: str  # "underdamped", "critically damped", "overdamped" (body mode)
    body_damping_ratio: float  # -, of the body (bounce) mode, from the eigenvalues


def response_type(zeta: float, tol: float = 0.02) -> str:
    """Classify a damping ratio; within ``tol`` of 1 counts as critically damped."""
    if abs(zeta - 1.0) <= tol:
        return "critically damped"
    return "underdamped" if zeta < 1.0 else "overdamped"


@lru_cache(maxsize=128)
def step_response(params: VehicleParams, height: float = 0.01, dt: float = 1e-3, band: float = 0.02) -> StepResponse:
    """Simulate a road step of ``height`` (m) under every wheel at t = 0 (linear tire contact).

    The duration is ten body-mode time constants (at least 5 s); the step is ramped over one ``dt``.
    """
    height = positive("height", height, "m")
    dt = positive("dt", dt, "s")
    body = bounce_mode(params)
    tau = 1.0 / max(body.damping_ratio * body.natural_frequency * 2 * math.pi, 1e-6)
    duration = min(max(5.0, 10.0 * tau), 60.0)
    # the heave and time series, the samples outside the band and their comparison: 4 values per sample
    check_memory([(f"duration {duration:g} s / dt", duration / dt + 1, "samples", 4)], remedy="raise dt")
    stepper = Stepper(params, dt=dt, contact="linear")
    heave = describe(params).dof_index("heave")
    n = int(round(duration / dt))
    nc = stepper.n_corners
    x, pat = stepper.equilibrium(1)
    zs = np.empty(n + 1)
    zs[0] = 0.0
    chunk = 4096  # samples a compiled call; its temporaries stay a fixed size, not per sample of the run
    for k0 in range(0, n, chunk):
        m = min(chunk, n - k0)
        zr = np.full((1, m + 1, nc), float(height))  # the road steps up by height at t = 0 (first-order held)
        if k0 == 0:
            zr[0, 0] = 0.0
        Z, P = stepper.steps(x, pat, zr)
        zs[k0 + 1 : k0 + m + 1] = Z[0, :, heave]
        x, pat = Z[:, -1], P[:, -1]
    t = np.arange(n + 1) * dt
    overshoot = max(0.0, (zs.max() - height) / height * 100.0)
    outside = np.flatnonzero(np.abs(zs - height) > band * height)
    settling = float(t[outside[-1] + 1]) if outside.size and outside[-1] + 1 < t.size else float("nan")
    return StepResponse(
        t=t, body_displacement=zs, height=height, overshoot=float(overshoot), settling_time=settling,
        response_type=response_type(body.damping_ratio), body_damping_ratio=body.damping_ratio,
    )
