"""What each shipped training config costs: the wall clock of its shipped runs, read from their cards.

Every shipped policy's card (``suspension_env/pretrained/<name>.yaml``) records the run it came from: the
config (``retrain``), the steps (``timesteps``), the wall clock of the training on this 2-core machine
(``training_seconds``, measured by the run itself: start to the last checkpoint, periodic evaluations included)
and, for the runs that keep their best evaluation, the step of that checkpoint (``best_model_timesteps``). This
prints, per config: the runs, the steps, the seconds (median and range over the seeds), the training rate and the
seconds until the best checkpoint (at that rate), against issue 25's budget of 60 s per shipped config. Configs
with no shipped run are listed without numbers. Nothing is run.

Run: ``.venv/bin/python benchmarks/training_cost.py`` (``--markdown`` for a table).
"""

from __future__ import annotations

import argparse
import re
import statistics
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
CARDS = ROOT / "suspension_env" / "pretrained"
CONFIGS = ROOT / "configs" / "train"
BUDGET = 60.0  # s, issue 25: each shipped training config within a minute, or its header says why not


def runs_by_config() -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {p.stem: [] for p in sorted(CONFIGS.glob("*.yaml"))}
    for card in sorted(CARDS.glob("*.yaml")):
        data = yaml.safe_load(card.read_text(encoding="utf-8"))
        if not isinstance(data, dict) or "training_seconds" not in data:
            continue
        m = re.search(r"configs/train/([\w.-]+)\.yaml", str(data.get("retrain", "")))
        if m and m.group(1) in out:
            out[m.group(1)].append({"card": card.stem, **data})
    return out


def rows() -> list[list[str]]:
    table = []
    for config, runs in runs_by_config().items():
        if not runs:
            table.append([config, "0", "", "", "", "", "no shipped run"])
            continue
        secs = [float(r["training_seconds"]) for r in runs]
        steps = [int(r["timesteps"]) for r in runs]
        rate = statistics.median(s / t for s, t in zip(steps, secs, strict=True))
        best = [r.get("best_model_timesteps") for r in runs]
        to_best = [b / s * t for b, s, t in zip(best, steps, secs, strict=True) if b]
        table.append([
            config, str(len(runs)), f"{statistics.median(steps):,.0f}",
            f"{statistics.median(secs):.0f} ({min(secs):.0f}-{max(secs):.0f})", f"{rate:,.0f}",
            f"{statistics.median(to_best):.0f} ({min(to_best):.0f}-{max(to_best):.0f})" if to_best else "",
            "within" if max(secs) <= BUDGET else "over",
        ])
    return table


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = p.parse_args()
    head = ["config", "runs", "steps", "seconds, median (range)", "steps/s", "s to the best checkpoint",
            f"{BUDGET:.0f} s budget"]
    table = rows()
    if args.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in table:
            print("| " + " | ".join(r) + " |")
        return
    widths = [max(len(x) for x in col) for col in zip(head, *table, strict=True)]
    for r in (head, *table):
        print("  ".join(x.ljust(w) for x, w in zip(r, widths, strict=True)))


if __name__ == "__main__":
    main()
