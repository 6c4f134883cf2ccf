"""The package's small dense linear algebra with OpenBLAS's default threads against one thread, side by side.

In one process, interleaved over ``--repeats`` rounds (medians): 72 matrix exponentials of 12 x 12 (the size of
a quarter car's discretisation, :func:`suspension_env.models.stepper.discrete_tables` of its 72 patterns and
levels), a discrete Riccati solution of 12 states, the transition tables of ``quarter_severe``'s car (bump stops
and lift-off: every contact pattern and sub-step level) and the LQR design of the full car. The default is what
NumPy's and SciPy's OpenBLAS start with (one thread per core); the one-thread rounds run inside threadpoolctl's
``threadpool_limits(1, "blas")``, what :func:`suspension_env.blas.one_blas_thread` sets for a process. The
machine is shared: the load average is printed with the figures (the cost of the second thread is its wait to
be scheduled, so it grows with the load).

Run: ``.venv/bin/python benchmarks/blas_threads.py [--repeats 5] [--out docs/measured/blas_threads.md]`` (``--out``: the
table also written to a file, which ``docs/performance.md`` includes).
"""

from __future__ import annotations

import argparse
import datetime
import os
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np
import scipy.linalg
from threadpoolctl import threadpool_info, threadpool_limits

from suspension_env.blas import leave_blas_threads

if TYPE_CHECKING:  # for the type checker only: nothing more imported at run time
    from suspension_env.envs import QuarterCarEnv


def cases() -> dict[str, Callable[[], object]]:
    import gymnasium as gym

    import suspension_env  # noqa: F401  (registers the envs)
    from suspension_env.controllers import LQR
    from suspension_env.models.stepper import discrete_tables

    rng = np.random.default_rng(0)
    mats = rng.normal(size=(72, 12, 12)) * 0.05
    a, b = mats[0] * 0.5, np.eye(12)[:, :2]
    severe = cast("QuarterCarEnv",
                  gym.make("suspension_env/QuarterCar-v0", config="quarter_severe").unwrapped).core.phys[0].stepper
    full = gym.make("suspension_env/FullCar-v0", config="full_class_c", observation={"mode": "state"})
    full.reset(seed=0)

    def tables() -> object:
        discrete_tables.cache_clear()
        return discrete_tables(severe.model, severe.dt, severe.levels)

    return {
        "72 expm, 12 x 12": lambda: [scipy.linalg.expm(m) for m in mats],
        "discrete Riccati, 12 states": lambda: scipy.linalg.solve_discrete_are(a, b, np.eye(12), np.eye(2)),
        "quarter_severe's transition tables": tables,
        "full car LQR design": lambda: LQR(full),
    }


def timed(f: Callable[[], object]) -> float:
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeats", type=int, default=5, help="interleaved rounds (default 5)")
    p.add_argument("--out", type=Path, metavar="FILE", help="also write the table (Markdown) to FILE")
    args = p.parse_args(argv)
    if args.repeats < 1:
        p.error("--repeats must be >= 1")
    leave_blas_threads()  # this script sets the threads itself
    work = cases()
    blas = [(i["filepath"].rsplit("/", 1)[-1], i["num_threads"]) for i in threadpool_info() if i["user_api"] == "blas"]
    load = os.getloadavg()[0]
    print(f"BLAS libraries (default threads): {blas}; load average {load:.1f}")
    times: dict[str, dict[str, list[float]]] = {name: {"default": [], "one": []} for name in work}
    for _ in range(args.repeats):
        for name, f in work.items():
            times[name]["default"].append(timed(f))
            with threadpool_limits(limits=1, user_api="blas"):
                times[name]["one"].append(timed(f))
    lines = [f"| medians of {args.repeats} | default threads | one thread | default / one |", "|---|---|---|---|"]
    for name, t in times.items():
        d, o = statistics.median(t["default"]), statistics.median(t["one"])
        lines.append(f"| {name} | {d * 1e3:.2f} ms | {o * 1e3:.2f} ms | {d / o:.1f} x |")
    table = "\n".join(lines)
    print("\n" + table + f"\n\nload average after: {os.getloadavg()[0]:.1f}")
    if args.out:
        threads = ", ".join(f"{name} {n}" for name, n in blas)
        args.out.write_text(f"`benchmarks/blas_threads.py --repeats {args.repeats}`, {datetime.date.today()}, 2 cores, "
                            f"load average {load:.1f} to {os.getloadavg()[0]:.1f}; default threads: {threads}\n\n"
                            + table + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
