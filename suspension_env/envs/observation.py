"""Observation layouts, scales and noise, derived from the vehicle description.

``sensors`` (what a production car measures), per corner (quarter car: one; half car: front, rear;
full car: front_left, front_right, rear_left, rear_right), then the rate of each rotational body dof:

=======================  ==================  =========
channel                  unit                scale
=======================  ==================  =========
body acceleration        m/s^2 (body point)  5
body velocity            m/s (body point)    0.5
suspension travel        m (extension > 0)   0.05
travel rate              m/s                 0.5
wheel acceleration       m/s^2               50
pitch, roll rate         rad/s               0.5
last action              -                   1
=======================  ==================  =========

``state``: the car state (displacements 0.05 m / 0.05 rad, velocities 0.5 m/s / 0.5 rad/s), the road
height under each wheel (0.05 m), the comfort-filter states (scale 1) and the last action.
Road preview (``preview`` distances ahead of each wheel, on the wheel's own track) appends heights
with scale 0.05 m. Observed value = physical value / scale (+ noise * N(0, 1) on every channel but the
last action).
"""

from __future__ import annotations

import numpy as np

from ..models import BODY_DOFS, Vehicle
from .config import EnvConfig

#: the scales of the per-corner and state channels; a rotational dof's rate has its own (its ``rate_scale``,
#: :data:`~suspension_env.models.dofs.BODY_DOF_TABLE`)
SCALES = {"acc": 5.0, "vel": 0.5, "travel": 0.05, "rate": 0.5, "wheel_acc": 50.0,
          "disp": 0.05, "road": 0.05, "filter": 1.0, "action": 1.0}


class ObservationBuilder:
    """Builds observation vectors; ``names`` and ``scales`` describe every channel.

    Parameters
    ----------
    config : the env config (observation mode, preview, noise)
    vehicle : the vehicle description (corners, dofs)
    n_filter_states : number of comfort-filter states (state mode)
    """

    def __init__(self, config: EnvConfig, vehicle: Vehicle, n_filter_states: int) -> None:
        self.config = config
        self.mode = config.observation.mode
        sfx = vehicle.suffixes
        names: list[str] = []
        scales: list[float] = []

        def add(name: str, scale: float) -> None:
            names.append(name)
            scales.append(scale)

        if self.mode == "sensors":
            for key, label in (("acc", "body_acceleration"), ("vel", "body_velocity"), ("travel", "travel"),
                               ("rate", "travel_rate"), ("wheel_acc", "wheel_acceleration")):
                for s in sfx:
                    add(label + s, SCALES[key])
            for dof in vehicle.rotational_dofs:
                add(f"{dof}_rate", BODY_DOFS[dof].rate_scale)  # a gyro: each rotational dof's own scale
        else:
            dofs = [BODY_DOFS[d].symbol for d in vehicle.dofs] + ["z_wheel" + s for s in sfx]
            for d in dofs:
                add(d, SCALES["disp"])
            for d in dofs:
                add("d_" + d, SCALES["vel"])
            for s in sfx:
                add("z_road" + s, SCALES["road"])
            for j in range(n_filter_states):
                add(f"filter_state_{j}", SCALES["filter"])
        self.n_noisy = len(names)
        for s in sfx:
            add("last_action" + s, SCALES["action"])
        for s in sfx:
            for dist in config.observation.preview:
                add(f"preview{s}_{dist:g}m", SCALES["road"])
        self.names = tuple(names)
        self.scales = np.asarray(scales)
        self._inv = 1.0 / self.scales
        self.size = len(names)

    def build(self, measured: np.ndarray, last_action: np.ndarray, preview: np.ndarray | None,
              rngs: list[np.random.Generator] | None = None) -> np.ndarray:
        """Observations from the scaled measured channels ``(n, n_noisy)``, the last actions ``(n, nc)``,
        the preview heights ``(n, nc, n_preview)`` (m) and each env's generator (sensor noise; needed
        when ``observation.noise > 0``)."""
        parts = [measured, last_action]
        if preview is not None and preview.shape[-1]:
            n_prev = preview.shape[1] * preview.shape[2]  # corners x distances
            parts.append(preview.reshape(len(measured), -1) * self._inv[-n_prev:])
        obs = np.concatenate(parts, axis=1)
        noise = self.config.observation.noise
        if noise > 0:
            if rngs is None or len(rngs) != len(obs):
                raise ValueError("sensor noise needs one generator per observation row (rngs)")
            for row, rng in enumerate(rngs):
                obs[row, : self.n_noisy] += noise * rng.standard_normal(self.n_noisy)
        return obs
