"""MPC solve time per control step, beside the LQR's time per step and the env's own step time.

In one process: the MPC (:class:`suspension_env.controllers.MPC`, OSQP) drives the single env of
``quarter_severe`` (bump stops, class D/E at 30 m/s: the constraints bite) and of ``quarter_class_c``
(they rarely do) for ``--episodes`` episodes at each horizon of ``--horizons``. Per env-step it prints the
MPC's time (median, p95, max; the steps screened as unconstrained included), the QP solves' own median
and p95, the numbers of QP solves and fallbacks, the LQR's time per step on the same observations and the
env's step time (medians), and the ratios of the medians. ``--compare`` first measures the three QP
formulations at H = 50 on quarter_severe with every step solved (``screen=False``): time per step, and
the first move's error (relative to max_force) against an accurate solve of the same QP (every 5th step)
and against the LQR on the steps where no constraint is active.

Run: ``.venv/bin/python benchmarks/mpc_timing.py [--compare]``. The machine is shared: read medians.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
import osqp

import suspension_env  # noqa: F401
from suspension_env.controllers import LQR, MPC
from suspension_env.controllers.mpc import FORMULATIONS, KN

TASKS = ("quarter_severe", "quarter_class_c")


def make_env(task: str) -> gym.Env:
    return gym.make("suspension_env/QuarterCar-v0", config=task, observation={"mode": "state"})


def run(task: str, episodes: int, seed: int, **mpc_kw: object) -> dict[str, float]:
    """Drive the env with the MPC; time the MPC, the LQR (same observations) and the env's step."""
    env = make_env(task)
    mpc, lqr = MPC(env, **mpc_kw), LQR(env)  # type: ignore[arg-type]
    t_lqr, t_env, stops = [], [], 0
    for e in range(episodes):
        obs, _ = env.reset(seed=seed + e)
        state, start, done = None, True, False
        while not done:
            t = time.perf_counter()
            lqr.predict(obs)
            t_lqr.append(time.perf_counter() - t)
            action, state = mpc.predict(obs, state=state, episode_start=np.array([start]))
            start = False
            t = time.perf_counter()
            obs, _, term, trunc, info = env.step(action)
            t_env.append(time.perf_counter() - t)
            stops += int(info["cost"]["bump_stop"] > 0)
            done = term or trunc
    out = mpc.timing()
    out.update(lqr_ms=1e3 * float(np.median(t_lqr)), env_ms=1e3 * float(np.median(t_env)), stop_steps=stops)
    return out


def compare(episodes: int, seed: int, horizon: int, formulations: list[str], **mpc_kw: object) -> None:
    """The formulations with every step solved: time and first-move error."""
    print(f"formulations, quarter_severe, H = {horizon}, every step solved (screen=False), {episodes} episode(s), "
          f"{mpc_kw or 'defaults'}")
    print(f"{'formulation':14s} {'vars':>5s} {'rows':>5s} {'nnz':>6s} {'median':>7s} {'p95':>7s} {'max':>7s} "
          f"{'fallbk':>6s} {'err/ref med':>11s} {'err/ref max':>11s} {'err/LQR max':>11s}")
    for form in formulations:
        env = make_env("quarter_severe")
        mpc, lqr = MPC(env, horizon=horizon, formulation=form, screen=False, **mpc_kw), LQR(env)  # type: ignore[arg-type]
        qp = mpc.qp
        ref = osqp.OSQP()
        ref.setup(qp.P, qp.q0, qp.A, np.maximum(qp.lo, -1e30), np.minimum(qp.hi, 1e30), verbose=False, eps_abs=1e-9,
                  eps_rel=1e-9, max_iter=200_000, polishing=True)
        err_ref, err_lqr, k = [], [], 0
        for e in range(episodes):
            obs, _ = env.reset(seed=seed + e)
            done = False
            while not done:
                action, _ = mpc.predict(obs)
                phys = mpc.reader.physical(obs[None])
                z = np.concatenate([mpc.exogenous(phys)[0], np.zeros(mpc.nc)])
                row = mpc.qp.screen @ z
                if np.all((row >= qp.lo - 1e-9) & (row <= qp.hi + 1e-9)):  # no active constraint: the LQR's optimum
                    err_lqr.append(float(np.max(np.abs(action - lqr.predict(obs)[0]))))
                elif k % 5 == 0:
                    kw = {"l": np.maximum(qp.lo - qp.Lz @ z, -1e30), "u": np.minimum(qp.hi - qp.Lz @ z, 1e30)}
                    if qp.Qz is not None:
                        kw["q"] = qp.q0 + qp.Qz @ z
                    ref.update(**kw)
                    r = ref.solve(raise_error=False)
                    f = (qp.WU[: mpc.nc] @ r.x + qp.WUz[: mpc.nc] @ z) * KN
                    f = np.clip(f, -mpc.max_force, mpc.max_force) / mpc.max_force
                    err_ref.append(float(np.max(np.abs(action - f))))
                k += 1
                obs, _, term, trunc, _ = env.step(action)
                done = term or trunc
        t = mpc.timing()
        print(f"{form:14s} {qp.A.shape[1]:5d} {qp.A.shape[0]:5d} {qp.A.nnz + qp.P.nnz:6d} {t['median_ms']:7.2f} "
              f"{t['p95_ms']:7.2f} {t['max_ms']:7.1f} {t['fallbacks']:6d} {np.median(err_ref):11.1e} "
              f"{np.max(err_ref):11.1e} {np.max(err_lqr) if err_lqr else float('nan'):11.1e}", flush=True)
    print()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=3, help="episodes per task and horizon (default: %(default)s)")
    ap.add_argument("--horizons", type=int, nargs="+", default=[20, 50, 100], help="MPC horizons, control periods")
    ap.add_argument("--seed", type=int, default=0, help="episode e is seeded seed + e (default: %(default)s)")
    ap.add_argument("--compare", action="store_true", help="also compare the QP formulations (screen off)")
    ap.add_argument("--compare-episodes", type=int, default=2, help="episodes of the comparison (default: %(default)s)")
    ap.add_argument("--formulations", nargs="+", default=list(FORMULATIONS), choices=FORMULATIONS,
                    help="formulations compared (default: all)")
    ap.add_argument("--eps", type=float, nargs="+", default=[None], help="OSQP tolerances compared (default: the MPC's)")
    ap.add_argument("--polish", choices=["default", "on", "off"], default="default",
                    help="OSQP polishing in the comparison (default: the MPC's)")
    args = ap.parse_args()
    if args.compare:
        for eps in args.eps:
            kw: dict[str, object] = {} if eps is None else {"eps": eps}
            if args.polish != "default":
                kw["solver_settings"] = {"polishing": args.polish == "on"}
            compare(args.compare_episodes, args.seed, 50, args.formulations, **kw)
    print(f"the shipped MPC, single env, {args.episodes} episode(s) per row; times per env-step in ms")
    print(f"{'task':16s} {'H':>4s} {'median':>7s} {'p95':>7s} {'max':>7s} {'QP med':>7s} {'QP p95':>7s} {'solves':>7s} "
          f"{'fallbk':>6s} {'LQR':>6s} {'env':>6s} {'MPC/LQR':>8s} {'MPC/env':>8s} {'stop steps':>10s}")
    for task in TASKS:
        for H in args.horizons:
            r = run(task, args.episodes, args.seed, horizon=H)
            print(f"{task:16s} {H:4d} {r['median_ms']:7.3f} {r['p95_ms']:7.2f} {r['max_ms']:7.1f} {r['qp_median_ms']:7.2f} "
                  f"{r['qp_p95_ms']:7.2f} {r['solves']:7d} {r['fallbacks']:6d} {r['lqr_ms']:6.3f} {r['env_ms']:6.3f} "
                  f"{r['median_ms'] / r['lqr_ms']:8.1f} {r['median_ms'] / r['env_ms']:8.1f} {r['stop_steps']:10d}",
                  flush=True)


if __name__ == "__main__":
    main()
