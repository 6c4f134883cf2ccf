"""The tuning curves of every tuned reference: the best tuning return so far against the trial, as the gain over
the textbook design (trial 0) in % of its return, one panel per task.

    .venv/bin/python benchmarks/tuning_curves.py [--runs runs/tune] [--out docs/leaderboard/tuning.png]

Reads the ``tuning.csv`` files ``suspension-env tune`` writes (``runs/tune/<task>/<controller>/``).
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default="runs/tune")
    ap.add_argument("--out", default="docs/leaderboard/tuning.png")
    args = ap.parse_args()
    tasks = sorted(p for p in Path(args.runs).iterdir() if p.is_dir())
    fig, axes = plt.subplots(len(tasks), 1, figsize=(7, 2.2 * len(tasks)), squeeze=False)
    for ax, task in zip(axes[:, 0], tasks, strict=True):
        for f in sorted(task.glob("*/tuning.csv")):
            with open(f, encoding="utf-8") as fh:
                rows = list(csv.DictReader(fh))
            best = [float(r["best_so_far"]) for r in rows]
            start = float(rows[0]["return"])
            gain = [100.0 * (b - start) / abs(start) for b in best]
            ax.plot(range(len(gain)), gain, label=f"{f.parent.name} ({gain[-1]:+.2f} %)")
            print(f"{task.name} {f.parent.name}: {len(rows)} trials, textbook {start:.1f}, tuned {best[-1]:.1f} "
                  f"({gain[-1]:+.2f} %)")
        ax.set_title(task.name, fontsize=9, loc="left")
        ax.set_ylabel("gain, %")
        ax.legend(fontsize=7, loc="lower right")
    axes[-1, 0].set_xlabel("trial (Optuna TPE from the textbook design, then coordinate polishing)")
    fig.tight_layout()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=100)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()
