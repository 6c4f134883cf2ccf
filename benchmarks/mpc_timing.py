"""MPC time per control step, beside the LQR's time per step and the env's own step time; the MPC's returns.

Timing (the default): the sampling MPC (:class:`suspension_env.controllers.MPC`, ``mpc``) and its real-time
variant (:class:`~suspension_env.controllers.RealTimeMPC`, ``mpc_rt``: its defaults, the task's shipped tuned
design ``rt_tuned``, and ``rt_max``, the costliest corner of its tuning space) drive the single env of
``quarter_severe`` (bump stops, class D/E at 30 m/s: the nonlinearities bind and the probe takes the exact
physics steps) and of ``quarter_class_c`` (the one-matrix path) for ``--episodes`` episodes each. Per
env-step it prints the MPC's time (median, p95, max), the LQR's time per step on the same observations and
the env's step time (medians), and whether the p95 fits the control period.

``--returns TASK ...``: the paired returns of the default LQR, the LQR with the travel weight 40 (the tuned
reference of issue 24 until the shipped ones exist) and the MPC around each of them, on ``--returns-episodes``
episodes seeded from ``--returns-seed`` (development seeds; never the held-out 9 000 000 - 9 999 999), with the
paired differences and their 95 % intervals; ``quarter_preview`` compares ``lqr_preview`` and ``mpc_preview``.

``--compare`` measures the three QP formulations of the linear QP MPC (:class:`~suspension_env.controllers.
mpc_qp.LinearMPC`, OSQP) at H = 50 on quarter_severe with every step solved (``screen=False``): time per step,
and the first move's error (relative to max_force) against an accurate solve of the same QP (every 5th step)
and against the LQR on the steps where no constraint is active.

Run: ``.venv/bin/python benchmarks/mpc_timing.py [--returns quarter_severe ...] [--compare]``. The machine is
shared: read medians.
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import gymnasium as gym
import numpy as np
import osqp

import suspension_env  # noqa: F401
from suspension_env.controllers import LQR, MPC, PreviewLQR, PreviewMPC, RealTimeMPC
from suspension_env.controllers.mpc_qp import FORMULATIONS, KN, LinearMPC

TASKS = ("quarter_severe", "quarter_class_c")


def make_env(task: str) -> gym.Env:
    return gym.make("suspension_env/QuarterCar-v0", config=task, observation={"mode": "state"})


def run(task: str, episodes: int, seed: int, variant: type[MPC], **mpc_kw: object) -> dict[str, float]:
    """Drive the env with the MPC; time the MPC, the LQR (same observations) and the env's step."""
    env = make_env(task)
    mpc, lqr = variant(env, **mpc_kw), LQR(env)  # type: ignore[arg-type]
    t_lqr, t_env, stops = [], [], 0
    for e in range(episodes):
        obs, _ = env.reset(seed=seed + e)
        start, done = True, False
        while not done:
            t = time.perf_counter()
            lqr.predict(obs)
            t_lqr.append(time.perf_counter() - t)
            action, _ = mpc.predict(obs, episode_start=np.array([start]))
            start = False
            t = time.perf_counter()
            obs, _, term, trunc, info = env.step(action)
            t_env.append(time.perf_counter() - t)
            stops += int(info["cost"]["bump_stop"] > 0)
            done = term or trunc
    out: dict[str, float] = dict(mpc.timing())
    out.update(lqr_ms=1e3 * float(np.median(t_lqr)), env_ms=1e3 * float(np.median(t_env)), stop_steps=stops)
    return out


def variants(task: str) -> list[tuple[str, type[MPC], dict]]:
    """The MPCs timed on ``task``: the defaults of ``mpc`` and ``mpc_rt``, the task's shipped tuned ``mpc_rt`` (if
    any: ``rt_tuned``), and the corner of ``mpc_rt``'s tuning space that costs the most (``rt_max``: its largest
    horizon and samples), which must fit the control period for every tuned design to."""
    from suspension_env.benchmark.spaces import space_for  # noqa: PLC0415
    from suspension_env.tasks import get_task  # noqa: PLC0415
    from suspension_env.tasks.references import tuned_kwargs  # noqa: PLC0415

    space = {p.name: p for p in space_for("mpc_rt", semi_active=False)}
    out: list[tuple[str, type[MPC], dict]] = [("mpc", MPC, {}), ("mpc_rt", RealTimeMPC, {})]
    tuned = tuned_kwargs(get_task(task), "mpc_rt")
    if tuned is not None:
        out.append(("rt_tuned", RealTimeMPC, dict(tuned)))
    horizon, samples = space["horizon"].high, space["samples"].high
    assert horizon is not None and samples is not None  # numbers: a Param without choices has both bounds
    out.append(("rt_max", RealTimeMPC, {"horizon": int(horizon), "samples": int(samples)}))
    return out


def returns(task: str, episodes: int, seed: int) -> None:
    """Paired returns of the LQRs and the MPCs around them on ``task`` (development seeds)."""
    from suspension_env.envs.config import env_config  # noqa: PLC0415
    from suspension_env.evaluation.policies import observation_for  # noqa: PLC0415
    from suspension_env.evaluation.report import confidence_interval  # noqa: PLC0415
    from suspension_env.evaluation.rollout import rollout  # noqa: PLC0415

    if seed + episodes > 9_000_000 and seed < 10_000_000:
        raise SystemExit("--returns-seed: the seeds 9 000 000 - 9 999 999 are the held-out episodes; use others")
    cfg = env_config(task)
    preview = bool(cfg.observation.preview)
    obs = observation_for("mpc_preview" if preview else "mpc", cfg.observation, cfg.road.speed_range[0],
                          cfg.control_period)
    extra: dict[str, Any] = {"observation": obs} if obs else {}
    env = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=min(16, episodes),
                       vectorization_mode="vector_entry_point", config=task, info_signals=True, **extra)
    travel = {"travel": 40.0}
    if preview:
        policies = {"lqr_preview": lambda: PreviewLQR(env), "lqr_preview_t40": lambda: PreviewLQR(env, reward=travel),
                    "mpc_preview": lambda: PreviewMPC(env),
                    "mpc_preview_t40": lambda: PreviewMPC(env, lqr_reward=travel)}
    else:
        policies = {"lqr": lambda: LQR(env), "lqr_t40": lambda: LQR(env, reward=travel), "mpc": lambda: MPC(env),
                    "mpc_t40": lambda: MPC(env, lqr_reward=travel), "mpc_rt": lambda: RealTimeMPC(env)}
    print(f"{task}: {episodes} episodes, seeds {seed}..{seed + episodes - 1}")
    R = {}
    for name, make in policies.items():
        t = time.perf_counter()
        R[name] = rollout(env, make(), episodes, seed).returns
        print(f"  {name:16s} return {R[name].mean():10.1f}   ({time.perf_counter() - t:.0f} s)", flush=True)
    names = list(R)
    for a in names[2:]:
        for b in names[:2]:
            m, lo, hi = confidence_interval(R[a] - R[b])
            print(f"  {a:16s} - {b:16s} {m:+9.1f} [{lo:+.1f}, {hi:+.1f}]")
    env.close()


def compare(episodes: int, seed: int, horizon: int, formulations: list[str], **mpc_kw: object) -> None:
    """The formulations with every step solved: time and first-move error."""
    print(f"formulations, quarter_severe, H = {horizon}, every step solved (screen=False), {episodes} episode(s), "
          f"{mpc_kw or 'defaults'}")
    print(f"{'formulation':14s} {'vars':>5s} {'rows':>5s} {'nnz':>6s} {'median':>7s} {'p95':>7s} {'max':>7s} "
          f"{'fallbk':>6s} {'err/ref med':>11s} {'err/ref max':>11s} {'err/LQR max':>11s}")
    for form in formulations:
        env = make_env("quarter_severe")
        mpc, lqr = LinearMPC(env, horizon=horizon, formulation=form, screen=False, **mpc_kw), LQR(env)  # type: ignore[arg-type]
        qp = mpc.qp
        assert mpc.max_force is not None  # quarter_severe's actuator is active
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
    ap.add_argument("--episodes", type=int, default=2, help="episodes per task and variant (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=1_000_000, help="episode e is seeded seed + e (default: %(default)s)")
    ap.add_argument("--no-timing", action="store_true", help="skip the timing table")
    ap.add_argument("--tasks", default=",".join(TASKS), help="comma-separated tasks of the timing table (default: "
                    "%(default)s)")
    ap.add_argument("--returns", nargs="*", default=[], metavar="TASK",
                    help="paired returns on these env configs (quarter_severe, quarter_course, quarter_preview)")
    ap.add_argument("--returns-episodes", type=int, default=16, help="episodes of --returns (default: %(default)s)")
    ap.add_argument("--returns-seed", type=int, default=1_000_000, help="first seed of --returns (default: "
                    "%(default)s; development seeds, never the held-out 9 000 000 - 9 999 999)")
    ap.add_argument("--compare", action="store_true", help="also compare the linear QP MPC's formulations")
    ap.add_argument("--compare-episodes", type=int, default=2, help="episodes of the comparison (default: %(default)s)")
    ap.add_argument("--formulations", nargs="+", default=list(FORMULATIONS), choices=FORMULATIONS,
                    help="formulations compared (default: all)")
    ap.add_argument("--eps", type=float, nargs="+", default=[None], help="OSQP tolerances compared (default: the MPC's)")
    ap.add_argument("--polish", choices=["default", "on", "off"], default="default",
                    help="OSQP polishing in the comparison (default: the MPC's)")
    args = ap.parse_args()
    if args.compare:
        for eps in args.eps:
            kw: dict[str, Any] = {} if eps is None else {"eps": eps}
            if args.polish != "default":
                kw["solver_settings"] = {"polishing": args.polish == "on"}
            compare(args.compare_episodes, args.seed, 50, args.formulations, **kw)
    if not args.no_timing:
        print(f"the sampling MPC, single env, {args.episodes} episode(s) per row from seed {args.seed}; times per "
              "env-step in ms; control period 10 ms")
        print(f"{'task':16s} {'variant':8s} {'H':>3s} {'M':>3s} {'R':>3s} {'median':>7s} {'p95':>7s} {'max':>7s} "
              f"{'LQR':>6s} {'env':>6s} {'p95 fits':>8s} {'stop steps':>10s}")
        for task in [t.strip() for t in args.tasks.split(",") if t.strip()]:
            for label, variant, kw in variants(task):
                r = run(task, args.episodes, args.seed, variant, **kw)
                probe = variant(make_env(task), **kw)
                print(f"{task:16s} {label:8s} {probe.horizon:3d} {probe.samples:3d} {probe.road_samples:3d} "
                      f"{r['median_ms']:7.2f} {r['p95_ms']:7.2f} {r['max_ms']:7.1f} {r['lqr_ms']:6.3f} "
                      f"{r['env_ms']:6.3f} {'yes' if r['p95_ms'] <= 10.0 else 'no':>8s} {r['stop_steps']:10d}",
                      flush=True)
    for task in args.returns:
        returns(task, args.returns_episodes, args.returns_seed)


if __name__ == "__main__":
    main()
