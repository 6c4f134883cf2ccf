"""Generate the leaderboard (every tuned reference and every shipped policy family on every task's held-out
episodes) and, with ``--readme``, put it into the README between its leaderboard markers.

    .venv/bin/python benchmarks/leaderboard.py --out docs/leaderboard --readme README.md

The table is ``suspension-env benchmark --leaderboard``'s Markdown; the README block is replaced whole, so the
README's results are regenerated, never typed.
"""

from __future__ import annotations

import argparse
import re
import time
from pathlib import Path

from suspension_env.benchmark import leaderboard as board

START, END = "<!-- leaderboard:start (benchmarks/leaderboard.py writes this block) -->", "<!-- leaderboard:end -->"


def put_into_readme(readme: Path, table: str, image: Path) -> None:
    text = readme.read_text(encoding="utf-8")
    pattern = re.compile(re.escape(START) + ".*?" + re.escape(END), re.S)
    if not pattern.search(text):
        raise SystemExit(f"{readme}: no leaderboard block ({START} ... {END}) to replace")
    rel = image.relative_to(readme.parent) if image.is_relative_to(readme.parent) else image
    block = f"{START}\n\n![the leaderboard's scores per task]({rel.as_posix()})\n\n{table}\n{END}"
    readme.write_text(pattern.sub(lambda _: block, text), encoding="utf-8")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="docs/leaderboard", help="folder for leaderboard.json, .md and .png")
    ap.add_argument("--tasks", default=None, help="comma-separated tasks (default: the whole suite)")
    ap.add_argument("--readme", default=None, help="README to update (its leaderboard block)")
    args = ap.parse_args()
    t0 = time.perf_counter()
    tasks = [t.strip() for t in args.tasks.split(",")] if args.tasks else None
    data = board.leaderboard(tasks, out=args.out, progress=True)
    table = board.markdown(data)
    print(table)
    print(f"leaderboard written to {args.out} in {time.perf_counter() - t0:.0f} s")
    if args.readme:
        put_into_readme(Path(args.readme), table, Path(args.out) / "leaderboard.png")
        print(f"{args.readme}: leaderboard block replaced")


if __name__ == "__main__":
    main()
