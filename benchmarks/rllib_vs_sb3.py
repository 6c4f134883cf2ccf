"""RLlib's PPO against SB3's PPO on ``quarter_active``, side by side in one run: env-steps per second and
the wall time to the same periodic-evaluation return.

Both engines run the package's training pipeline (:func:`suspension_env.agents.run.train`) on the shipped
``configs/train/quarter_active.yaml`` (same env, network, PPO hyperparameters, rollout size, periodic
evaluation on the evaluation seeds 10000.. every 40960 steps), for ``--timesteps`` each, one after the
other in this process: SB3 with its one process (16 native vector envs, VecNormalize), RLlib with
``--runners`` env runners (16 / runners envs each; no observation or reward normalization: RLlib has no
VecNormalize). The target return is the lower of the two engines' best periodic evaluations, so both
reach it; the time to it is read from each run's own logs (``progress.csv`` elapsed time at the
evaluation's step). Passive and the LQR on the same evaluation episodes are printed as anchors, with the
time at which each engine's periodic evaluation first beats passive.

Run: ``.venv/bin/python benchmarks/rllib_vs_sb3.py [--timesteps 655360] [--runners 2] [--engines sb3,rllib]``
(about 8 minutes on 2 idle cores). Prints a table and writes ``runs/bench-rllib-vs-sb3/summary.json``;
``--engines rllib`` reruns one engine into its own folder, keeping the other's run.
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
import time
from pathlib import Path

import numpy as np
from suspension_env.agents.config import train_config
from suspension_env.agents.run import train

OUT = Path("runs/bench-rllib-vs-sb3")


def curve(run: Path) -> list[tuple[int, float, float]]:
    """(timesteps, elapsed s, mean return) at each periodic evaluation of a run."""
    with np.load(run / "best" / "evaluations.npz") as d:
        evals = [(int(t), float(np.mean(r))) for t, r in zip(d["timesteps"], d["results"], strict=True)]
    with open(run / "logs" / "progress.csv", newline="") as fh:
        rows = [(int(float(r["time/total_timesteps"])), float(r["time/time_elapsed"])) for r in csv.DictReader(fh)
                if r.get("time/time_elapsed")]
    out = []
    for steps, ret in evals:
        after = [e for s, e in rows if s >= steps]
        out.append((steps, after[0] if after else rows[-1][1], ret))
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--timesteps", type=int, default=655_360, help="environment steps per engine")
    p.add_argument("--runners", type=int, default=2, help="RLlib env runners")
    p.add_argument("--engines", default="sb3,rllib", help="which engines to train (comma-separated: sb3, rllib)")
    args = p.parse_args()
    chosen = {e.strip() for e in args.engines.split(",") if e.strip()}
    if not chosen or chosen - {"sb3", "rllib"}:
        p.error(f"--engines: sb3 and/or rllib, got {args.engines!r}")
    base = train_config("quarter_active", timesteps=args.timesteps).to_dict()
    results = {}
    for engine, cfg in (("SB3 PPO", base),
                        ("RLlib PPO", {**base, "algorithm": "rllib_ppo", "num_env_runners": args.runners})):
        folder = OUT / engine.split()[0].lower()
        if engine.split()[0].lower() not in chosen:
            continue
        if folder.exists():
            shutil.rmtree(folder)
        t0 = time.perf_counter()
        r = train(cfg, run_dir=folder, progress_bar=False, evaluate_at_end=False,
                  command=["benchmarks/rllib_vs_sb3.py"])
        wall = time.perf_counter() - t0
        results[engine] = {"run": str(r.run_dir), "timesteps": r.timesteps, "wall_s": wall,
                           "steps_per_s": r.timesteps / wall, "curve": curve(r.run_dir)}
    from suspension_env.evaluation import evaluate

    cfg = train_config("quarter_active")
    anchors = evaluate(cfg.env_id, ["passive", "lqr"], episodes=cfg.eval.episodes, seed=cfg.eval.seed,
                       env_kwargs=dict(cfg.env), progress=False)
    passive, lqr = (float(anchors.row(n)["return_mean"]) for n in ("passive", "lqr"))
    for v in results.values():
        above = [c for c in v["curve"] if c[2] > passive]
        v["beats_passive_at_s"], v["beats_passive_at_steps"] = (above[0][1], above[0][0]) if above else (None, None)
    target = min(max(c[2] for c in v["curve"]) for v in results.values())
    for v in results.values():
        hit = [c for c in v["curve"] if c[2] >= target]
        v["to_target_s"], v["to_target_steps"] = (hit[0][1], hit[0][0]) if hit else (None, None)
    sb3 = results.get("SB3 PPO")
    print(f"quarter_active, {args.timesteps} steps per engine; RLlib with {args.runners} env runners; target return "
          f"{target:.1f} (the lower of the engines' best periodic evaluations)")
    print(f"on the same evaluation episodes: passive {passive:.1f}, LQR {lqr:.1f}")
    print(f"{'engine':10s} {'env-steps/s':>12s} {'x SB3':>6s} {'wall s':>8s} {'to target s':>12s} {'at steps':>9s} "
          f"{'beats passive s':>16s} {'best return':>12s}")
    for name, v in results.items():
        best = max(c[2] for c in v["curve"])
        bp = v["beats_passive_at_s"]
        ratio = v["steps_per_s"] / sb3["steps_per_s"] if sb3 else float("nan")
        print(f"{name:10s} {v['steps_per_s']:12.0f} {ratio:6.2f} {v['wall_s']:8.1f} "
              f"{v['to_target_s'] or float('nan'):12.1f} {v['to_target_steps'] or 0:9d} "
              f"{'never' if bp is None else f'{bp:.1f}':>16s} {best:12.1f}")
    name = "summary.json" if chosen == {"sb3", "rllib"} else f"summary_{'_'.join(sorted(chosen))}.json"
    (OUT / name).write_text(json.dumps({"target": target, "passive": passive, "lqr": lqr, **results}, indent=2))


if __name__ == "__main__":
    main()
