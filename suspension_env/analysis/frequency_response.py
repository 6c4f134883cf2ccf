"""Frequency responses of the linear model to road displacement (all tires in contact).

The road input is a harmonic ``z_r(t) = Z e^{j w t}`` under the leading wheels; a wheel
``vehicle.wheel_offsets`` behind sees it delayed by ``-offset / speed`` (so ``speed`` is needed
whenever the wheelbase is not zero), and the tire damper sees ``j w z_r``. A two-track vehicle
takes the input ``"heave"`` (the same on the left and the right track) or ``"roll"`` (``+Z`` on
the left track, ``-Z`` on the right). Responses are complex ratios per metre of road amplitude.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..models import BODY_DOF_TABLE, VehicleParams
from ..validation import check_finite_array
from ._common import positive, vehicle_at

#: the body dofs with outputs of their own (every dof but heave, which the body point's outputs report):
#: ``<dof>`` and ``<dof>_acceleration``
DOF_OUTPUTS: tuple[str, ...] = tuple(d.name for d in BODY_DOF_TABLE[1:])

OUTPUTS: tuple[str, ...] = (
    "body_displacement",
    "body_acceleration",
    "suspension_travel",
    "tire_force",
    "wheel_displacement",
    *DOF_OUTPUTS,
    *(f"{d}_acceleration" for d in DOF_OUTPUTS),
)

#: Road inputs: the sign of the road amplitude on each track.
ROAD_INPUTS: dict[str, dict[str, float]] = {
    "heave": {"center": 1.0, "left": 1.0, "right": 1.0},
    "roll": {"left": 1.0, "right": -1.0},
}


def frequency_response(
    params: VehicleParams,
    f_hz: np.ndarray,
    output: str = "body_displacement",
    speed: float | None = None,
    point: Any = 0.0,
    road_input: str = "heave",
) -> np.ndarray:
    """Complex response of ``output`` per metre of road displacement at frequencies ``f_hz``.

    Parameters
    ----------
    params : vehicle
    f_hz : frequencies, Hz (>= 0, finite)
    output : one of :data:`OUTPUTS`. ``body_displacement`` is the transmissibility ``xs/xr`` of the
        body point (its modulus), ``body_acceleration`` in (m/s^2)/m, ``suspension_travel`` in m/m
        (extension positive), ``tire_force`` the dynamic tire force in N/m, ``wheel_displacement``
        in m/m, ``pitch`` / ``roll`` (each dof of :data:`DOF_OUTPUTS`) the body angle in rad/m and
        ``pitch_acceleration`` / ``roll_acceleration`` in (rad/s^2)/m (for a vehicle with that dof)
    speed : forward speed, m/s (required when the wheelbase is not zero: sets the trailing wheels'
        delay)
    point : the body point of the body outputs, ``x`` or ``(x, y)`` m from the CG, within the wheels'
        footprint
    road_input : ``"heave"`` (the same road on every track) or ``"roll"`` (left track ``+Z``, right
        track ``-Z``; vehicles with left and right tracks only)

    Returns
    -------
    ndarray, shape ``(F,)`` for body outputs and ``(F, n_corners)`` for per-corner outputs

    Raises
    ------
    ValueError
        For an unknown ``output`` or ``road_input``, an output or input the vehicle cannot have, a
        missing ``speed``, or bad frequencies.
    """
    if output not in OUTPUTS:
        raise ValueError(f"output must be one of {OUTPUTS}, got {output!r}")
    if road_input not in ROAD_INPUTS:
        raise ValueError(f"road_input must be one of {tuple(ROAD_INPUTS)}, got {road_input!r}")
    f = np.asarray(f_hz, dtype=float)
    if f.ndim != 1 or np.any(check_finite_array("f_hz", f) < 0):
        raise ValueError("f_hz must be a 1-D array of finite frequencies >= 0 Hz")
    vehicle = vehicle_at(params, point)
    model = vehicle.model
    signs = ROAD_INPUTS[road_input]
    missing = sorted({t for t in vehicle.tracks if t not in signs})
    if missing:
        raise ValueError(f"road_input {road_input!r} needs left and right road tracks; this "
                         f"{vehicle.kind.replace('_', ' ')} runs on the {', '.join(missing)} track")
    nb = len(vehicle.dofs)
    dof = output.removesuffix("_acceleration")
    if dof in DOF_OUTPUTS and dof not in vehicle.dofs:
        raise ValueError(f"output {output!r}: this {vehicle.kind.replace('_', ' ')} has no {dof!r} dof; "
                         f"its dofs are {vehicle.dofs}")
    if vehicle.wheelbase > 0:
        if speed is None:
            raise ValueError("speed (m/s, > 0) is required for a vehicle with a wheelbase: it sets the "
                             "trailing wheels' delay")
        delays = -vehicle.wheel_offsets / positive("speed", speed, "m/s")
    else:
        delays = np.zeros(vehicle.n_corners)
    A, B = model.continuous()
    n, nc, nd = model.n_states, model.n_corners, model.n_dof
    w = 2 * np.pi * f
    sign = np.array([signs[t] for t in vehicle.tracks])
    zr = sign[None, :] * np.exp(-1j * w[:, None] * delays[None, :])  # (F, nc) road at each wheel per unit amplitude
    u = np.zeros((f.size, model.n_inputs), dtype=complex)
    u[:, nc : 2 * nc] = zr
    u[:, 2 * nc : 3 * nc] = 1j * w[:, None] * zr
    eye = np.eye(n)
    x = np.stack([np.linalg.solve(1j * wk * eye - A, B @ uk) for wk, uk in zip(w, u, strict=True)])
    q = x[:, :nd]
    if dof in DOF_OUTPUTS:
        angle = q[:, vehicle.dof_index(dof)]
        return -(w**2) * angle if output.endswith("_acceleration") else angle
    body = q[:, :nb] @ vehicle.point_row(vehicle.seat.x, vehicle.seat.y)
    if output == "body_displacement":
        return body
    if output == "body_acceleration":
        return -(w**2) * body
    if output == "suspension_travel":
        return q @ model.travel_map.T
    if output == "wheel_displacement":
        return q[:, nb:]
    # dynamic tire force kt (zr - zw) + ct (zr' - zw')
    zw = q[:, nb:]
    return model.kt * (zr - zw) + model.ct * 1j * w[:, None] * (zr - zw)
