"""Import time (issue 26): ``import suspension_env`` against ``import gymnasium``, measured in the same run.

Each measurement is a fresh child process of the same Python that times the one ``import`` statement with
``time.perf_counter`` (the interpreter's own start-up is not counted). A round runs one child per target:
``gymnasium``, then ``suspension_env`` from this tree (``PYTHONPATH`` at it), and with ``--before REV`` also
``suspension_env`` as of that revision (``git archive`` of its ``suspension_env/`` into a temporary folder,
removed at the end; the repository and its worktrees are not touched). The order of the targets alternates
from round to round, so a change in the machine's load falls on all of them; one warm-up round (bytecode
written, files in the page cache) is not counted. The medians over ``--rounds`` rounds and the ratio of each
median to gymnasium's are printed; the target is ``suspension_env`` at most 2x ``gymnasium``.

Run: ``.venv/bin/python benchmarks/import_time.py [--rounds 9] [--before REV] [--json OUT]`` (about 1 s a child).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TARGET_RATIO = 2.0  # issue 26: import suspension_env takes at most 2x import gymnasium

CHILD = "import time; t = time.perf_counter(); import {module}; print(time.perf_counter() - t)"


def import_seconds(module: str, pythonpath: Path | None) -> float:
    """Seconds of ``import module`` in a fresh child process (``PYTHONPATH`` at ``pythonpath`` if given)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    done = subprocess.run([sys.executable, "-c", CHILD.format(module=module)], env=env, cwd=tempfile.gettempdir(),
                          capture_output=True, text=True, check=True)
    return float(done.stdout.strip().splitlines()[-1])


def extract(rev: str, into: Path) -> Path:
    """``suspension_env/`` as of ``rev`` (``git archive``) under ``into``; the folder to put on ``PYTHONPATH``."""
    archive = into / "tree.tar"
    with archive.open("wb") as out:
        subprocess.run(["git", "-C", str(REPO), "archive", "--format=tar", rev, "suspension_env"], stdout=out, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(into / "tree", filter="data")
    return into / "tree"


def measure(targets: dict[str, tuple[str, Path | None]], rounds: int) -> dict[str, list[float]]:
    """{label: seconds per round} over ``rounds`` counted rounds (plus one warm-up), the order alternating."""
    times: dict[str, list[float]] = {label: [] for label in targets}
    labels = list(targets)
    for r in range(rounds + 1):
        order = labels if r % 2 == 0 else labels[::-1]
        for label in order:
            module, path = targets[label]
            t = import_seconds(module, path)
            if r > 0:  # round 0 is the warm-up
                times[label].append(t)
    return times


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=9, help="counted rounds (default 9)")
    parser.add_argument("--before", metavar="REV", help="also time suspension_env as of this git revision")
    parser.add_argument("--json", type=Path, help="write the times and medians to this file")
    args = parser.parse_args(argv)
    if args.rounds < 1:
        parser.error(f"--rounds must be >= 1, got {args.rounds}")
    with tempfile.TemporaryDirectory(prefix="import_time-") as tmp:
        targets: dict[str, tuple[str, Path | None]] = {"gymnasium": ("gymnasium", None),
                                                       "suspension_env": ("suspension_env", REPO)}
        if args.before:
            targets[f"suspension_env@{args.before}"] = ("suspension_env", extract(args.before, Path(tmp)))
        times = measure(targets, args.rounds)
    medians = {label: statistics.median(ts) for label, ts in times.items()}
    load = os.getloadavg()[0]
    print(f"import time, median of {args.rounds} rounds in fresh processes (load average {load:.1f}, "
          f"{os.cpu_count()} cores, Python {sys.version.split()[0]}):")
    for label, median in medians.items():
        ratio = median / medians["gymnasium"]
        spread = f"{min(times[label]) * 1e3:.0f}-{max(times[label]) * 1e3:.0f}"
        print(f"  {label:<28} {median * 1e3:7.0f} ms  (range {spread} ms)  {ratio:5.2f}x gymnasium")
    ratio = medians["suspension_env"] / medians["gymnasium"]
    verdict = "meets" if ratio <= TARGET_RATIO else "misses"
    print(f"suspension_env / gymnasium = {ratio:.2f}: {verdict} the target of at most {TARGET_RATIO:g}x")
    if args.json:
        args.json.write_text(json.dumps({"rounds": args.rounds, "load_average": load, "times_s": times,
                                         "medians_s": medians, "ratio": ratio}, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
