"""What the sensors hold of the LQR's information: the LQR's action fitted linearly on the last K observations.

The LQR reads the whole model state: the car, the road height under the wheel and the ISO 2631 filter
states. A policy on the sensors observation (body acceleration and velocity, travel and its rate, wheel
acceleration, its last action) sees none of them directly. Whether the channels hold what the LQR uses is
a question of linear estimation, answered here without any learning:

1. the sensors env is driven by the LQR, which reads the state from the simulator
   (:meth:`SuspensionCore.state_observation`: privileged, for the labels only), on training seeds;
2. the LQR's action is fitted by least squares (:func:`numpy.linalg.lstsq`, with a bias) on the last K
   observations (zeros before an episode's first, as SB3's ``VecFrameStack``);
3. the share of the action's variance each fit explains is measured on other seeds, and each fit drives
   the car in closed loop (the evaluation's :func:`rollout`, :class:`FrameStackPolicy`) on the held-out
   episodes of the README's table, against the LQR on the same episodes (paired differences relative to
   the LQR's mean, 95 % CI).

Run: ``.venv/bin/python benchmarks/sensor_information.py`` (about a minute).
"""

from __future__ import annotations

import argparse
from typing import Any

import gymnasium as gym
import numpy as np

import suspension_env  # noqa: F401 - registers the env ids
from suspension_env.controllers import make_controller
from suspension_env.evaluation import rollout
from suspension_env.evaluation.frames import FrameStackPolicy
from suspension_env.evaluation.report import confidence_interval, episode_values

ENV_ID = "suspension_env/QuarterCar-v0"


class LinearPolicy:
    """``clip([x, 1] @ W, -1, 1)`` on (stacked) observations ``x``."""

    def __init__(self, weights: np.ndarray) -> None:
        self.weights = weights

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        x = np.asarray(obs, dtype=float)
        return np.clip(x @ self.weights[:-1] + self.weights[-1], -1.0, 1.0).astype(np.float32), state


def lqr_driven(config: str, episodes: int, seed: int, frames: int, num_envs: int) -> tuple[np.ndarray, np.ndarray]:
    """The last ``frames`` sensor observations and the LQR's action at every control step of ``episodes``
    episodes with the LQR driving (``(samples, frames * n)``, ``(samples, nc)``)."""
    env = gym.make_vec(ENV_ID, num_envs=num_envs, vectorization_mode="vector_entry_point", config=config)
    twin = gym.make_vec(ENV_ID, num_envs=1, vectorization_mode="vector_entry_point", config=config,
                        observation={"mode": "state"})
    lqr = make_controller("lqr", twin)
    core = env.unwrapped.core
    obs_shape = env.single_observation_space.shape
    assert obs_shape is not None  # a Box
    stacker = FrameStackPolicy(LinearPolicy(np.zeros((1, 1))), frames, obs_shape[0])
    X, Y = [], []
    for start in range(seed, seed + episodes, num_envs):
        obs, _ = env.reset(seed=start)
        stack = None
        for t in range(env.unwrapped.max_episode_steps):
            stack = stacker.stack(obs, stack, np.full(num_envs, t == 0))
            action = lqr.predict(core.state_observation())[0]
            X.append(stack)
            Y.append(action)
            obs = env.step(action)[0]
    env.close()
    twin.close()
    return np.concatenate(X), np.concatenate(Y)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--env", default="quarter_class_c", help="env config with the sensors observation "
                    "(default: %(default)s)")
    ap.add_argument("--frames", default="1,2,4,8,16", help="observations stacked, comma-separated "
                    "(default: %(default)s)")
    ap.add_argument("--fit-episodes", type=int, default=64, help="LQR-driven episodes of the fit, seeds from "
                    "1000 (default: %(default)s)")
    ap.add_argument("--episodes", type=int, default=32, help="held-out episodes of the closed loop "
                    "(default: %(default)s)")
    ap.add_argument("--seed", type=int, default=200_000, help="first held-out seed (default: %(default)s)")
    args = ap.parse_args()
    frames = [int(k) for k in args.frames.split(",")]
    kmax = max(frames)
    X, Y = lqr_driven(args.env, args.fit_episodes, 1000, kmax, 16)
    Xv, Yv = lqr_driven(args.env, 16, 5000, kmax, 16)
    n = X.shape[1] // kmax

    def runs(spec_env: Any, policy: Any) -> dict[str, np.ndarray]:
        res = rollout(spec_env, policy, args.episodes, seed=args.seed, record=0)
        return episode_values(res.metrics, res.returns)

    kw = dict(num_envs=16, vectorization_mode="vector_entry_point", config=args.env, info_signals=True)
    sensors = gym.make_vec(ENV_ID, **kw)
    state = gym.make_vec(ENV_ID, observation={"mode": "state"}, **kw)
    lqr = runs(state, make_controller("lqr", state))

    def rel(key: str, v: dict[str, np.ndarray]) -> str:
        m, lo, hi = confidence_interval((v[key] - lqr[key]) / lqr[key].mean())
        return f"{100 * m:+.2f} % [{100 * lo:+.2f}, {100 * hi:+.2f}]"

    print(f"{args.env}: the LQR's action fitted on the last K sensor observations ({args.fit_episodes} LQR-driven "
          f"episodes, {len(X)} steps); explained variance on 16 other episodes; closed loop on {args.episodes} "
          f"held-out episodes from seed {args.seed} against the LQR (a_w {lqr['weighted_rms'].mean():.3f} m/s^2, "
          f"RMS travel {1e3 * lqr['rms_travel'].mean():.2f} mm, return {lqr['return'].mean():.1f})\n")
    print("| K (ms) | explained variance | a_w vs LQR | RMS travel vs LQR | tire load vs LQR | return (LQR's) |")
    print("|---|---|---|---|---|---|")
    for k in frames:
        cols = slice((kmax - k) * n, kmax * n)  # the newest k observations
        A = np.c_[X[:, cols], np.ones(len(X))]
        w = np.linalg.lstsq(A, Y, rcond=None)[0]
        resid = Yv - np.c_[Xv[:, cols], np.ones(len(Xv))] @ w
        explained = 1.0 - resid.var() / Yv.var()
        v = runs(sensors, FrameStackPolicy(LinearPolicy(w), k, n))
        ms = 1e3 * k * sensors.unwrapped.config.control_period
        print(f"| {k} ({ms:.0f}) | {100 * explained:.2f} % | {rel('weighted_rms', v)} | {rel('rms_travel', v)} | "
              f"{rel('tire_load', v)} | {v['return'].mean():.1f} ({lqr['return'].mean():.1f}) |")
    sensors.close()
    state.close()


if __name__ == "__main__":
    main()
