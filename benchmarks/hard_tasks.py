"""The hard tasks' results: the shipped policies (three training seeds each; residual policies, and on the
semi-active task a policy trained by DAgger on the lookahead) against passive, skyhook, the saturated or
clipped LQR, the constrained MPC and (semi-active) the lookahead, on held-out seeds; and the learning curves.

For each task every policy is rolled out on the same seeded episodes (seeds from ``--seed``, never used
in training or its periodic evaluation) in one evaluation run. Printed as Markdown:

- one row per policy (the three seeds of the trained policy each on its own row);
- the trained policy over its seeds: mean and spread (min .. max) of the return, and, per seed, the
  paired difference of return against each baseline with its 95 % confidence interval (Student t over
  the same episodes) and the fraction of the MPC's improvement over passive that it reaches;
- the checks of issue 11 per seed;
- for the tasks in ``BOUNDS`` (the semi-active one), a bound row on the same episodes: the LQR of the same
  cost with the constraint removed, and the headroom from the task's LQR up to it.

The learning curves (return of the periodic evaluation, which re-seeds its episodes every time,
against environment steps; mean and min-max band over the seeds) are drawn from the evaluation logs
shipped beside the models (``<name>_evaluations.npz``), with the baselines' returns on the same
evaluation episodes as horizontal lines, to ``docs/learning_curves.png``; ``CURVES`` adds the linear
task's policies shipped with three seeds for its travel target (state observation: PPO and DAgger on the
LQR; sensors: DAgger on the LQR with the last 4 observations).

Run: ``.venv/bin/python benchmarks/hard_tasks.py`` (some minutes: the MPC solves one QP per car and step).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import yaml

from suspension_env.evaluation import evaluate
from suspension_env.evaluation.policies import PRETRAINED_DIR, training_seeds
from suspension_env.evaluation.report import confidence_interval

ROOT = Path(__file__).resolve().parents[1]
#: (task = shipped policy name, env config, baselines)
TASKS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("quarter_severe", "quarter_severe", ("passive", "skyhook", "lqr", "mpc")),
    ("quarter_semi_active", "quarter_semi_active", ("passive", "skyhook", "lqr", "mpc", "lookahead")),
    ("quarter_course", "quarter_course", ("passive", "skyhook", "lqr", "mpc")),
)
#: a bound on what any policy can reach on a task: the LQR of the same cost on the same car and roads with the
#: constraint removed (task -> (label, env config overrides)). A semi-active damper's force is one an active
#: actuator could apply, so the unconstrained active LQR at the same control period bounds every damper policy
#: (but for the damper force's variation within a period, which a force held over the period does not have).
BOUNDS: dict[str, tuple[str, dict[str, dict[str, float | str]]]] = {
    "quarter_semi_active": ("bound: unconstrained active LQR (+-100 kN, no effort cost)",
                            {"actuator": {"mode": "active", "max_force": 1.0e5}, "reward": {"effort": 1.0e-6}}),
}
#: the learning curves also show the linear task's policies shipped with three seeds each for issue 11's travel
#: target: PPO and PPO's network by DAgger on the LQR on the state observation, and PPO's network by DAgger on
#: the LQR on the last 4 sensor observations (their table is benchmarks/pretrained_table.py's)
CURVES: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    *TASKS, ("quarter_active_state", "quarter_class_c_state", ("passive", "skyhook", "lqr")),
    ("quarter_active_state_dagger", "quarter_class_c_state", ("passive", "skyhook", "lqr")),
    ("quarter_active_dagger", "quarter_class_c", ("passive", "skyhook", "lqr")))
CHECKED = ("weighted_rms", "tire_load", "rms_travel", "airborne")
#: the baselines a trained policy must beat (issue 11); the MPC and the lookahead are references it is measured
#: against (the share of their gain over passive), not bars
TO_BEAT = ("passive", "skyhook", "lqr")


def paired(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float]:
    return confidence_interval(np.asarray(a) - np.asarray(b))


def task_table(task: str, env: str, baselines: tuple[str, ...], episodes: int, seed: int) -> list[str]:
    names = training_seeds(task)
    ev = evaluate(env, [*baselines, *(f"pretrained:{n}" for n in names)], episodes=episodes, seed=seed,
                  progress=False)
    lines = [f"#### {task} (`configs/envs/{env}.yaml`), {episodes} held-out episodes, seeds {seed}..{seed + episodes - 1}",
             "", "| policy | a_w RMS m/s^2 [95 % CI] | a_w | tire load | RMS travel | airborne % | return [95 % CI] |",
             "|---|---|---|---|---|---|---|"]
    rows: list[tuple[str, dict]] = []
    for r in ev.rows:
        pol = r["policy"]
        if pol.startswith("pretrained:"):
            card = yaml.safe_load((PRETRAINED_DIR / f"{pol.split(':', 1)[1]}.yaml").read_text())
            how = (f"DAgger on {card['imitation']}" if card.get("imitation")
                   else f"residual on {card.get('policy_base') or 'nothing'}")
            pol = f"{card['algorithm']} {how}: {pol.split(':', 1)[1]}"
        rows.append((pol, r))
    bound = None
    if task in BOUNDS:
        label, overrides = BOUNDS[task]
        bev = evaluate(env, ["passive", "lqr"], episodes=episodes, seed=seed, env_kwargs=overrides, progress=False)
        # the same roads give the same passive car; a passive damper held by a semi-active device is integrated
        # by the predictor-corrector, which differs from the exact linear step by about 1e-9 of the return
        if not np.allclose(bev.results["passive"].returns, ev.results["passive"].returns, rtol=1e-6, atol=0.0):
            raise RuntimeError(f"{task}: the bound's env does not drive the same roads as the task's")
        bound = bev.results["lqr"].returns
        rows.append((label, bev.row("lqr")))
    for pol, r in rows:
        def pct(key: str, row: dict = r) -> str:
            v = row[f"{key}_change_pct"]
            return "-" if v is None or row["policy"] == "passive" else f"{v:+.1f} %"
        lines.append(f"| {pol} | {r['weighted_rms_mean']:.3f} [{r['weighted_rms_ci_low']:.3f}, "
                     f"{r['weighted_rms_ci_high']:.3f}] | {pct('weighted_rms')} | {pct('tire_load')} | "
                     f"{pct('rms_travel')} | {r['airborne_mean']:.2f} | {r['return_mean']:.0f} "
                     f"[{r['return_ci_low']:.0f}, {r['return_ci_high']:.0f}] |")
    timing = getattr(ev.results.get("mpc"), "extras", {}).get("timing") if "mpc" in ev.results else None
    if timing:
        lines.append("")
        lines.append(f"MPC solve time per car and control period: median {timing['median_ms']:.2f} ms, p95 "
                     f"{timing['p95_ms']:.2f} ms (control period 10 ms; {timing['solves']} solves, "
                     f"{timing['fallbacks']} fallbacks to the saturated LQR).")
    if not names:
        lines.append("")
        lines.append("(no trained policy shipped for this task)")
        return lines
    R = {name: ev.results[name].returns for name in ev.results}
    pas = R["passive"]
    if bound is not None:
        m, lo, hi = paired(bound, R["lqr"])
        share = float(np.mean(R["lqr"] - pas)) / float(np.mean(bound - pas))
        lines += ["", f"Headroom from the task's LQR (`lqr`) up to the bound: {m:+.0f} [{lo:+.0f}, {hi:+.0f}] in "
                  f"return; the task's LQR has {100 * share:.0f} % of the bound's gain over passive."]
    pols = [f"pretrained:{n}" for n in names]
    means = [float(np.mean(R[p])) for p in pols]
    lines += ["", f"Trained policy over {len(pols)} training seeds: return {np.mean(means):.0f} (seeds "
              f"{min(means):.0f} .. {max(means):.0f}).", "",
              "| seed | " + " | ".join(f"return - {b} [95 % CI]" for b in baselines)
              + " | share of the MPC's gain | checks |",
              "|---|" + "---|" * (len(baselines) + 2)]
    for n, p in zip(names, pols, strict=True):
        cells, ok = [], []
        for b in baselines:
            m, lo, hi = paired(R[p], R[b])
            cells.append(f"{m:+.0f} [{lo:+.0f}, {hi:+.0f}]")
            if b in TO_BEAT:
                ok.append(lo > 0)
        share = float("nan")
        if "mpc" in R:
            gain = float(np.mean(R["mpc"] - pas))
            share = float(np.mean(R[p] - pas)) / gain if gain > 0 else float("nan")
        row = ev.row(p)
        worse_all = all(row[f"{k}_change_pct"] > 0 for k in CHECKED if np.isfinite(row[f"{k}_change_pct"]))
        mpc_check = ("the MPC gains nothing over passive" if not np.isfinite(share)
                     else ">= 90 % of the MPC's gain" if share >= 0.9 else "< 90 % of the MPC's gain")
        checks = ["beats passive, skyhook and the LQR" if all(ok) else "does NOT beat passive, skyhook and the LQR",
                  mpc_check, "worse than passive on all four" if worse_all else "not worse than passive on all four"]
        if "lookahead" in R:
            checks.append(f"{100 * float(np.mean(R[p] - pas)) / float(np.mean(R['lookahead'] - pas)):.0f} % of the "
                          "lookahead's gain")
        shown = f"{100 * share:.0f} %" if np.isfinite(share) else "-"
        lines.append(f"| {n} | " + " | ".join(cells) + f" | {shown} | {'; '.join(checks)} |")
    return lines


def curve_files(task: str, runs: Path | None) -> list[Path]:
    """The periodic-evaluation logs of a task's seeds: from the training run folders ``runs/<task>_seed<k>``
    when given (the policies that were not shipped included), else the ones shipped beside the models."""
    if runs is not None:
        return sorted(p for p in runs.glob(f"{task}_seed*/best/evaluations.npz"))
    return [f for f in (PRETRAINED_DIR / f"{n}_evaluations.npz" for n in training_seeds(task)) if f.is_file()]


def learning_curves(out: Path, episodes_cache: dict[str, dict[str, float]], runs: Path | None = None) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(CURVES), figsize=(4.5 * len(CURVES), 3.8), squeeze=False)
    algorithms = {}
    for task, *_ in CURVES:
        files = curve_files(task, runs)
        cfg = files[0].parents[1] / "config.yaml" if files else None
        if cfg is not None and cfg.is_file():
            card = yaml.safe_load(cfg.read_text())
        elif training_seeds(task):
            card = yaml.safe_load((PRETRAINED_DIR / f"{training_seeds(task)[0]}.yaml").read_text())
        else:
            continue
        im = card.get("imitation")  # a card's teacher name, or a run config's imitation section
        teacher = im.get("teacher") if isinstance(im, dict) else im
        algorithms[task] = card["algorithm"] + (f" by DAgger on {teacher}" if teacher
                                                else " residual" if card.get("policy_base") else "")
        if card.get("frame_stack", 1) > 1:
            algorithms[task] += f", last {card['frame_stack']} obs."
    drawn = False
    for ax, (task, *_) in zip(axes[0], CURVES, strict=True):
        curves = []
        for f in curve_files(task, runs):
            with np.load(f) as d:
                curves.append((d["timesteps"], d["results"].mean(axis=1)))
        ax.set_title(task)
        ax.set_xlabel("environment steps (thousands)")
        ax.set_ylabel("evaluation return")
        if not curves:
            continue
        drawn = True
        n = min(len(t) for t, _ in curves)
        t = curves[0][0][:n] / 1e3
        y = np.stack([c[1][:n] for c in curves])
        label = f"{algorithms.get(task, 'trained')} (mean of {len(curves)} seeds)"
        ax.plot(t, y.mean(axis=0), color="C0", label=label)
        ax.fill_between(t, y.min(axis=0), y.max(axis=0), color="C0", alpha=0.25, label="min-max over seeds")
        lines = episodes_cache[task]
        # the scale: the curves, passive and the LQR; a baseline more than 3 times that span away is named, not drawn
        kept = [float(y.min()), float(y.max()), *(v for b, v in lines.items() if b in ("passive", "lqr"))]
        lo, hi = min(kept), max(kept)
        span = max(hi - lo, 1.0)
        for i, (b, v) in enumerate(lines.items()):
            if lo - 3 * span <= v <= hi + 3 * span:
                ax.axhline(v, color=f"C{i + 1}", ls="--", lw=1, label=b)
                lo, hi = min(lo, v), max(hi, v)
            else:
                ax.plot([], [], " ", label=f"{b}: {v:.0f} (off the scale)")
        pad = 0.08 * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)
        ax.legend(fontsize=7, loc="lower right")
        ax.grid(alpha=0.3)
    if not drawn:
        plt.close(fig)
        return None
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def curve_baselines(task: str, env: str, baselines: tuple[str, ...]) -> dict[str, float]:
    """The baselines' mean return on the periodic evaluation's own episodes (the train config's eval seeds)."""
    cfg = yaml.safe_load((ROOT / "configs" / "train" / f"{task}.yaml").read_text())
    n, s = int(cfg["eval"]["episodes"]), int(cfg["eval"]["seed"])
    ev = evaluate(env, list(baselines), episodes=n, seed=s, progress=False)
    return {r["policy"]: float(r["return_mean"]) for r in ev.rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=32, help="held-out episodes per policy (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=200_000, help="first held-out seed (default: %(default)s)")
    ap.add_argument("--figure", type=Path, default=ROOT / "docs" / "learning_curves.png",
                    help="learning-curve figure (default: docs/learning_curves.png)")
    ap.add_argument("--task", action="append", choices=[t for t, *_ in TASKS], help="only these tasks")
    ap.add_argument("--runs", type=Path, help="draw the curves from the training run folders DIR/<task>_seed<k> "
                    "(default: the logs shipped beside the models)")
    ap.add_argument("--no-tables", action="store_true", help="only the learning curves")
    args = ap.parse_args()
    tasks = [t for t in TASKS if not args.task or t[0] in args.task]
    for task, env, baselines in [] if args.no_tables else tasks:
        print("\n".join(task_table(task, env, baselines, args.episodes, args.seed)) + "\n", flush=True)
    cache = {task: curve_baselines(task, env, baselines) for task, env, baselines in CURVES
             if curve_files(task, args.runs)}
    fig = learning_curves(args.figure, cache, args.runs)
    print(f"learning curves: {fig}" if fig else "learning curves: no shipped evaluation logs")


if __name__ == "__main__":
    main()
