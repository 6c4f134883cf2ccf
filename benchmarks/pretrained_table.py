"""The README's results table: the shipped pretrained policies against the baselines on held-out seeds.

Each task is evaluated with the evaluation tool on its own env config (``configs/envs``), every policy
on the same seeded episodes (seeds from ``--seed``, never used in training or its periodic
evaluation), and printed as Markdown: mean and 95 % confidence interval of the weighted RMS
acceleration, the changes against passive, RMS tire load and travel, airborne time and the return.

The hard tasks (saturation, bump stops, one-sided contact, a semi-active damper: quarter_severe,
quarter_semi_active, quarter_course), with three training seeds each and the MPC, are in the sibling
script ``benchmarks/hard_tasks.py``.

Run: ``.venv/bin/python benchmarks/pretrained_table.py`` (a few minutes).
"""

from __future__ import annotations

import argparse

from suspension_env.evaluation import evaluate
from suspension_env.evaluation.policies import pretrained_names

TASKS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("quarter_active", "quarter_class_c", ("passive", "skyhook", "lqr")),
    ("quarter_preview", "quarter_preview", ("passive", "lqr", "lqr_preview")),
    ("half_active", "half_class_c", ("passive", "skyhook", "lqr", "lqr_wheelbase")),
    ("full_active", "full_class_c", ("passive", "skyhook", "lqr", "lqr_wheelbase")),
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=32, help="episodes per policy (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=200_000, help="first held-out seed (default: %(default)s)")
    args = ap.parse_args()
    shipped = set(pretrained_names())
    print(f"{args.episodes} episodes per policy, seeds {args.seed}..{args.seed + args.episodes - 1}\n")
    print("| task (env config) | policy | a_w RMS m/s^2 [95 % CI] | a_w vs passive | tire load vs passive | "
          "RMS travel vs passive | airborne % | return [95 % CI] |")
    print("|---|---|---|---|---|---|---|---|")
    for name, env, baselines in TASKS:
        if name not in shipped:
            print(f"| {name} | (not shipped) | | | | | | |")
            continue
        ev = evaluate(env, [*baselines, f"pretrained:{name}"], episodes=args.episodes, seed=args.seed, progress=False)
        for r in ev.rows:
            pol = "**PPO (pretrained)**" if r["policy"].startswith("pretrained:") else r["policy"]

            def pct(key: str, row: dict = r) -> str:
                v = row[f"{key}_change_pct"]
                return "-" if v is None or row["policy"] == "passive" else f"{v:+.1f} %"

            print(f"| {name} ({env}) | {pol} | {r['weighted_rms_mean']:.3f} [{r['weighted_rms_ci_low']:.3f}, "
                  f"{r['weighted_rms_ci_high']:.3f}] | {pct('weighted_rms')} | {pct('tire_load')} | "
                  f"{pct('rms_travel')} | {r['airborne_mean']:.2f} | {r['return_mean']:.0f} "
                  f"[{r['return_ci_low']:.0f}, {r['return_ci_high']:.0f}] |")


if __name__ == "__main__":
    main()
