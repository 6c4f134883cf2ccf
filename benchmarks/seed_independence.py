"""The shipped multi-seed policies before and after the independent training seeds (issue 28).

Until the change, env ``i`` of a training run seeded ``s`` was seeded ``s + i``: runs seeded 0, 1 and 2 shared
15 of their 16 env streams, so their spread understated the seed-to-seed variation. Each family was retrained
on ``SeedSequence(s).spawn`` streams with its own config and command (the cards' ``retrain``). This script
evaluates the old models (a folder of the previous release's ``suspension_env/pretrained`` files, e.g.
``git archive <commit> suspension_env/pretrained | tar -x -C OLD``) and the shipped ones on the same held-out
episodes, the LQR (or the task's named reference) beside them as the anchor, and prints per seed the mean
return, its paired difference against the anchor with a 95 % interval, and the spread over the seeds.

Run: ``.venv/bin/python benchmarks/seed_independence.py --old OLD/suspension_env/pretrained [--family NAME]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from suspension_env.evaluation import evaluate
from suspension_env.evaluation.policies import PRETRAINED_DIR
from suspension_env.evaluation.report import confidence_interval

#: (family, env config, anchor controller)
FAMILIES: tuple[tuple[str, str, str], ...] = (
    ("quarter_active_dagger", "quarter_class_c", "lqr"),
    ("quarter_active_state_dagger", "quarter_class_c_state", "lqr"),
    ("quarter_semi_active", "quarter_semi_active", "lqr"),
    ("quarter_active_state", "quarter_class_c_state", "lqr"),
    ("quarter_course", "quarter_course", "lqr"),
    ("quarter_severe", "quarter_severe", "lqr"),
)
SUFFIXES = ("", "_seed1", "_seed2")


def family_rows(family: str, env: str, anchor: str, old: Path, episodes: int, seed: int) -> list[str]:
    specs = {}
    for which, folder in (("old", old), ("new", PRETRAINED_DIR)):
        for sfx in SUFFIXES:
            path = folder / f"{family}{sfx}.zip"
            if path.is_file():
                specs[(which, sfx)] = str(path) if which == "old" else f"pretrained:{family}{sfx}"
    if not specs:
        return [f"| {family} | (not shipped) | | | |"]
    old_paths = [s for (w, _), s in specs.items() if w == "old"]
    new_specs = [s for (w, _), s in specs.items() if w == "new"]
    # the old and the new models have the same stems: two evaluations on the same episodes
    evs = {"old": evaluate(env, [anchor, *old_paths], episodes=episodes, seed=seed, progress=False, plots=False),
           "new": evaluate(env, [anchor, *new_specs], episodes=episodes, seed=seed, progress=False, plots=False)}
    base = np.asarray(evs["new"].results[anchor].returns)
    assert np.array_equal(base, np.asarray(evs["old"].results[anchor].returns)), "the anchor must see the same episodes"
    rows: list[str] = []
    means: dict[str, list[float]] = {"old": [], "new": []}
    for (which, sfx), spec in specs.items():
        name = Path(spec).stem if which == "old" else spec
        r = np.asarray(evs[which].results[name].returns)
        d, lo, hi = confidence_interval(r - base)
        means[which].append(r.mean())
        rows.append(f"| {family}{sfx or ''} | {which} | {r.mean():.1f} | {d:+.1f} [{lo:+.1f}, {hi:+.1f}] | |")
    for which in ("old", "new"):
        m = np.asarray(means[which])
        if m.size:
            rows.append(f"| {family} | {which}, over {m.size} seeds | {m.mean():.1f} ({m.min():.1f} .. {m.max():.1f}) "
                        f"| | spread {m.max() - m.min():.1f} |")
    rows.append(f"| {family} | anchor {anchor} | {base.mean():.1f} | | |")
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--old", type=Path, required=True, help="the previous release's pretrained folder")
    ap.add_argument("--episodes", type=int, default=32, help="held-out episodes (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=200_000, help="first held-out seed (default: %(default)s)")
    ap.add_argument("--family", action="append", choices=[f for f, *_ in FAMILIES], help="only these families")
    args = ap.parse_args()
    print(f"{args.episodes} held-out episodes from seed {args.seed}; paired differences against the anchor\n")
    print("| policy | seeding | return | vs anchor [95 % CI] | seeds |")
    print("|---|---|---|---|---|")
    for family, env, anchor in FAMILIES:
        if args.family and family not in args.family:
            continue
        print("\n".join(family_rows(family, env, anchor, args.old, args.episodes, args.seed)), flush=True)


if __name__ == "__main__":
    main()
