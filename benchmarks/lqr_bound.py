"""What an optimal linear controller can gain in ride comfort: the LQR bound, measured in the env.

Scenario: the sedan quarter car (``sedan_quarter``) on ISO 8608 class C roads at 72 km/h (the default
env), active actuator of +-2.5 kN (saturated as in the env), ``--episodes`` seeded 10 s episodes
(seeds 0, 1, ...; the same roads for every controller). For each control period (10 ms, 1 ms) and
preview (none, 2 m ahead of the wheel), the discrete LQR of :mod:`suspension_env.controllers.lqr`
(comfort weight 1, effort weight ``--effort``) has its tire-load and travel weights tuned (Newton
iteration on their logarithms) until its RMS dynamic tire load and RMS travel equal the passive
car's; the table then gives its weighted RMS acceleration against passive.

The project owners' reference: about 9 % at 10 ms and 15 % at 1 ms without preview, near 50 % with
2 m of preview.

A second table shows the trade-off of each env's default reward weights (:class:`RewardConfig`, or the
env's own defaults): the 10 ms LQR designed on them against passive, for every registered car (class C,
72 km/h).

Run: ``.venv/bin/python benchmarks/lqr_bound.py`` (a few minutes; ``--quick`` for 4 episodes and the
10 ms rows only). ``--cars`` adds the same tuning for the half car and the full car at 10 ms.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from typing import Any, cast

import gymnasium as gym
import numpy as np

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.controllers import LQR, Passive, PreviewLQR
from suspension_env.envs.config import RewardConfig
from suspension_env.evaluation import rollout

SPEED = 20.0  # m/s (72 km/h)
DURATION = 10.0  # s per episode
PREVIEW = 2.0  # m


def env_kwargs(period: float, preview: bool) -> dict[str, Any]:
    obs: dict[str, Any] = {"mode": "state"}
    if preview:
        step = SPEED * period
        obs["preview"] = [round(step * (i + 1), 9) for i in range(int(round(PREVIEW / step)))]
    return {"control_period": period, "episode_duration": DURATION, "max_episode_steps": int(round(DURATION / period)),
            "observation": obs, "road": {"classes": ["C"], "speed_range": [SPEED, SPEED]}}


def measure(env_id: str, kwargs: dict[str, Any], factory: Any, episodes: int, n_envs: int) -> dict[str, Any]:
    env = gym.make_vec(env_id, num_envs=min(n_envs, episodes), vectorization_mode="vector_entry_point",
                       info_signals=True, **kwargs)
    try:
        res = rollout(env, factory(env), episodes, seed=0)
    finally:
        env.close()
    m = res.metrics
    load = np.mean([x["rms_dynamic_tire_load_ratio"] for x in m], axis=0)  # per corner
    travel = np.mean([x["rms_travel"] for x in m], axis=0)
    return {"aw": float(np.mean([x["weighted_rms"] for x in m])), "load": load, "travel": travel,
            "power": float(np.mean([x["mean_actuator_power"] for x in m])), "return": float(np.mean(res.returns))}


def tune(env_id: str, kwargs: dict[str, Any], passive: dict[str, Any], weights: RewardConfig, preview: bool,
         episodes: int, n_envs: int, iterations: int = 8, tol: float = 0.005) -> tuple[RewardConfig, dict[str, Any], int]:
    """Tire-load and travel weights that put the LQR's RMS tire load and RMS travel at passive (worst corner)."""
    cls = PreviewLQR if preview else LQR

    def g(x: np.ndarray) -> tuple[np.ndarray, dict[str, Any], RewardConfig]:
        # RewardConfig is a dataclass at run time (make_dataclass); the class type checkers see is not one
        w: RewardConfig = dataclasses.replace(cast(Any, weights), tire_load=float(np.exp(x[0])),
                                              travel=float(np.exp(x[1])))
        r = measure(env_id, kwargs, lambda e: cls(e, reward=w), episodes, n_envs)
        return np.array([np.log(np.max(r["load"] / passive["load"])),
                         np.log(np.max(r["travel"] / passive["travel"]))]), r, w

    x = np.log([max(weights.tire_load, 1e-3), max(weights.travel, 1e-3)])
    evals = 0
    J = None
    for _ in range(iterations):
        gx, r, w = g(x)
        evals += 1
        if np.all(np.abs(gx) < tol):
            return w, r, evals
        if J is None:  # finite-difference Jacobian in log space, then Broyden updates
            h = 0.5
            J = np.zeros((2, 2))
            for j in range(2):
                xp = x.copy()
                xp[j] += h
                J[:, j] = (g(xp)[0] - gx) / h
                evals += 1
        step = -np.linalg.solve(J, gx)
        step = np.clip(step, -2.0, 2.0)
        x_new = x + step
        g_new = g(x_new)[0]
        evals += 1
        dx, dg = x_new - x, g_new - gx
        J = J + np.outer(dg - J @ dx, dx) / (dx @ dx)
        x = x_new
    gx, r, w = g(x)
    return w, r, evals + 1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=16, help="seeded 10 s episodes per evaluation (default 16)")
    ap.add_argument("--effort", type=float, default=0.0, help="effort weight of the design (default 0)")
    ap.add_argument("--quick", action="store_true", help="4 episodes, 10 ms rows only")
    ap.add_argument("--cars", action="store_true", help="also tune the other registered cars (half, full) at 10 ms "
                    "(no preview)")
    args = ap.parse_args()
    episodes = 4 if args.quick else args.episodes
    n_envs = 16
    periods = (0.01,) if args.quick else (0.01, 0.001)
    # the rotational comfort terms at their defaults (ISO 2631-1 factors squared; zero on a car without them)
    base = RewardConfig(comfort=1.0, tire_load=20.0, travel=20.0, effort=args.effort, airborne=0.0)
    cases = [("suspension_env/QuarterCar-v0", p, pv) for p in periods for pv in (False, True)]
    if args.cars:
        cases += [(env_id, 0.01, False) for env_id in suspension_env.ENV_IDS if env_id != "suspension_env/QuarterCar-v0"]
    rows = []
    passive_cache: dict[tuple[str, float], dict[str, Any]] = {}
    for env_id, period, preview in cases:
        t0 = time.perf_counter()
        kw = env_kwargs(period, preview)
        w0 = base
        key = (env_id, period)
        if key not in passive_cache:
            passive_cache[key] = measure(env_id, kw, Passive, episodes, n_envs)
        p = passive_cache[key]
        w, r, evals = tune(env_id, kw, p, w0, preview, episodes, n_envs)
        rows.append((env_id.split("/")[1], period, preview, w, p, r, evals, time.perf_counter() - t0))
        print(f"done {env_id} {1e3 * period:g} ms preview={preview}: {evals} evaluations, {rows[-1][-1]:.0f} s", flush=True)
    print(f"\nLQR bound, class C, 72 km/h, {episodes} x {DURATION:g} s episodes, effort weight {args.effort:g}, "
          "RMS tire load and RMS travel held at passive (worst corner)\n")
    head = (f"{'env':<14} {'period':>7} {'preview':>8} {'w_tire':>8} {'w_travel':>9} {'aw passive':>11} {'aw LQR':>8} "
            f"{'gain %':>7} {'load/pass':>10} {'travel/pass':>12} {'power W':>8}")
    print(head)
    print("-" * len(head))
    for name, period, preview, w, p, r, _, _ in rows:
        gain = 100.0 * (1.0 - r["aw"] / p["aw"])
        print(f"{name:<14} {1e3 * period:>5g}ms {PREVIEW if preview else 0:>7g}m {w.tire_load:>8.2f} {w.travel:>9.2f} "
              f"{p['aw']:>11.3f} {r['aw']:>8.3f} {gain:>7.1f} {np.max(r['load'] / p['load']):>10.3f} "
              f"{np.max(r['travel'] / p['travel']):>12.3f} {r['power']:>8.1f}")
    print("\nreference (project owners): about 9 % at 10 ms and 15 % at 1 ms without preview, near 50 % with 2 m preview")
    print(f"\nEach env's default reward weights: 10 ms LQR against passive ({episodes} episodes, seeds from 0)\n")
    head = f"{'env':<14} {'aw passive':>11} {'aw LQR':>8} {'aw %':>7} {'tire load %':>20} {'RMS travel %':>20}"
    print(head)
    print("-" * len(head))
    for env_id in suspension_env.ENV_IDS:
        kw = env_kwargs(0.01, False)
        p = measure(env_id, kw, Passive, episodes, n_envs)
        r = measure(env_id, kw, LQR, episodes, n_envs)
        load = " / ".join(f"{100 * (a / b - 1):+.1f}" for a, b in zip(r["load"], p["load"], strict=True))
        trav = " / ".join(f"{100 * (a / b - 1):+.1f}" for a, b in zip(r["travel"], p["travel"], strict=True))
        print(f"{env_id.split('/')[1]:<14} {p['aw']:>11.3f} {r['aw']:>8.3f} {100 * (r['aw'] / p['aw'] - 1):>+7.1f} "
              f"{load:>20} {trav:>20}")
    print("(per corner, in each vehicle's corner order: half car front / rear; full car FL / FR / RL / RR)")


if __name__ == "__main__":
    main()
