"""Episode metrics of the environments, computed by the same functions as the analysis tools."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import iso2631
from .reward import REWARD_TERMS


class EpisodeRecorder:
    """Physics-rate records and accumulators for N envs.

    The seat acceleration is kept at the physics rate, the warm-up's ``n_warm`` samples included, so
    that the comfort metrics (Wk-weighted RMS, MTVV, VDV) come from :mod:`suspension_env.iso2631`
    exactly as in :meth:`suspension_env.analysis.SimulationResult.metrics` with ``settle`` = the
    warm-up: the weighting filter runs through the warm-up and only the episode is measured, so the
    episode starts with the filter settled. The other metrics are accumulated over the episode.
    Sample ``n_warm`` is the state at the start of the episode.
    """

    def __init__(self, num_envs: int, n_samples: int, nc: int, dt: float, travel_limit: float, n_warm: int = 0,
                 channel_terms: tuple[str, ...] = ("comfort",)) -> None:
        self.dt = dt
        self.channel_terms = channel_terms
        self.nc = nc
        self.travel_limit = travel_limit
        self.n_warm = int(n_warm)
        self.seat = np.zeros((num_envs, self.n_warm + n_samples + 1))
        self.nt = len(REWARD_TERMS)
        self.means = np.zeros((num_envs, self.nt + 2 * nc))  # sums over steps of the per-step means
        self.maxima = np.zeros((num_envs, 3, nc))  # max travel, max compression, max (1 - Ft/Fs)
        self.power = np.zeros(num_envs)
        self.steps = np.zeros(num_envs, dtype=np.int64)

    def reset(self, idx: np.ndarray, initial_seat: np.ndarray | float = 0.0) -> None:
        """Start the episodes of envs ``idx`` (after their warm-up, whose seat samples are kept). The samples after
        the episode's start keep the last episode's values until the steps write them: :meth:`metrics` reads only
        the samples recorded (zeroing them took 3.2-3.7 ms of a 1024-car reset, measured)."""
        w = self.n_warm
        self.seat[idx, w] = initial_seat
        for arr in (self.means, self.power, self.steps):
            arr[idx] = 0
        self.maxima[idx] = -np.inf

    def metrics(self, i: int, n: int, statics: np.ndarray) -> dict[str, Any]:
        """Metrics of env ``i`` over its first ``n`` physics samples (SI units)."""
        steps = int(self.steps[i])
        if n <= 0 or steps == 0:
            raise ValueError("no samples recorded in this episode yet")
        fs = 1.0 / self.dt
        w = self.n_warm
        aw_series = iso2631.weight(self.seat[i, : w + n + 1], fs, "Wk")[w:]  # filter settled by the warm-up
        aw = float(np.sqrt(np.mean(aw_series**2)))
        mean = self.means[i] / steps
        mx = self.maxima[i]
        return {
            "weighted_rms": aw,
            "comfort": list(iso2631.comfort_reactions(aw)),
            "mtvv": float(iso2631.mtvv(aw_series, fs, weighting=None)),
            "vdv": float(iso2631.vdv(aw_series, fs, weighting=None)),
            "peak_body_acceleration": float(np.abs(self.seat[i, w : w + n + 1]).max()),
            "weighted_rms_streaming": float(np.sqrt(mean[0])),
            # the rotational comfort channels (We-weighted angular acceleration RMS, rad/s^2)
            **{f"weighted_rms_{term}": float(np.sqrt(mean[REWARD_TERMS.index(term)])) for term in self.channel_terms[1:]},
            "rms_dynamic_tire_load_ratio": np.sqrt(mean[self.nt : self.nt + self.nc]).tolist(),
            "rms_travel": (np.sqrt(mean[self.nt + self.nc :]) * self.travel_limit).tolist(),
            "max_travel": np.maximum(mx[0], mx[1]).clip(min=0).tolist(),
            "max_compression": mx[1].clip(min=0).tolist(),
            "max_extension": mx[0].clip(min=0).tolist(),
            "min_tire_force": (statics * (1.0 - mx[2])).tolist(),
            "airborne_fraction": float(mean[REWARD_TERMS.index("airborne")]),
            "mean_actuator_power": float(self.power[i] / n),
            "mean_reward_terms": dict(zip(REWARD_TERMS, mean[: self.nt].tolist(), strict=True)),
            "duration": n * self.dt,
        }
