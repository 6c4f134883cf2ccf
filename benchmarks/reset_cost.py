"""The cost of a vector env's reset, today's road synthesis against the road bank, side by side.

For the quarter, half and full car at N cars (default 1024): the wall time of ``reset(seed=s)`` (and of
``reset()``, whose generators go on as an autoreset's: "no seed") of the native vector env with
``road.synthesis: fft`` (today's, every task's) and ``road.synthesis: bank`` (:mod:`suspension_env.roads.bank`),
interleaved, medians over ``--repeats``, their ratio and the 20 ms target (issue 25); then one cProfile'd reset
of each, split into the road making (the synthesis function), the heights under the wheels
(``sample_moving``), the 2 s warm-up (``SuspensionCore._warm_up``), the generators made from the seeds
(Gymnasium's ``np_random``) and the rest; and the bank's one-time synthesis per process. The machine is
shared: the load average is printed with the figures. ``--threads 2``: the envs' ``num_threads`` (the roads and the
warm-up in two parts at once; the profile's parts then count the calling thread's share only).

Run: ``.venv/bin/python benchmarks/reset_cost.py [--repeats 5] [--cars 1024] [--threads 1]``.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import statistics
import time

import gymnasium as gym

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.roads.bank import _bank, road_bank

ENVS = {"quarter": "suspension_env/QuarterCar-v0", "half": "suspension_env/HalfCar-v0",
        "full": "suspension_env/FullCar-v0"}
SYNTHESES = ("fft", "bank")
TARGET = 0.020  # s, issue 25: 1024 quarter cars
#: cProfile parts: name -> the functions (file suffix, function name) whose cumulative time it is
PARTS = {
    "roads": (("batch.py", "iso8608_roads"), ("batch.py", "iso8608_pairs"), ("bank.py", "bank_roads"),
              ("bank.py", "bank_pairs")),
    "wheels": (("iso8608.py", "sample_moving"), ("bank.py", "sample_moving")),
    "warm-up": (("core.py", "_warm_up"),),
    "seeds": (("seeding.py", "np_random"),),
}


def make(kind: str, synthesis: str, cars: int, threads: int = 1) -> gym.vector.VectorEnv:
    env = gym.make_vec(ENVS[kind], num_envs=cars, vectorization_mode="vector_entry_point", num_threads=threads,
                       config={"road": {"synthesis": synthesis}})
    env.reset(seed=0)  # compiles, allocates, builds the bank
    return env


def timed_reset(env: gym.vector.VectorEnv, seed: int | None) -> float:
    """Seconds of one ``reset(seed=seed)`` (``None``: the generators go on, as an autoreset's)."""
    t = time.perf_counter()
    env.reset(seed=seed)
    return time.perf_counter() - t


def profile(env: gym.vector.VectorEnv, seed: int) -> dict[str, float]:
    """One reset under cProfile: the seconds of each of :data:`PARTS`, the rest and the total."""
    prof = cProfile.Profile()
    prof.enable()
    env.reset(seed=seed)
    prof.disable()
    stats = pstats.Stats(prof).stats  # type: ignore[attr-defined]
    total = max(ct for (_, _, name), (_, _, _, ct, _) in stats.items() if name == "reset")
    out = {part: sum(ct for (file, _, name), (_, _, _, ct, _) in stats.items()
                     if any(file.endswith(f) and name == n for f, n in funcs))
           for part, funcs in PARTS.items()}
    out["rest"] = total - sum(out.values())
    out["total"] = total
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5, help="timed resets per env (default: %(default)s)")
    ap.add_argument("--cars", type=int, default=1024, help="cars N of each vector env (default: %(default)s)")
    ap.add_argument("--kinds", default="quarter,half,full", help="vehicles, comma-separated (default: %(default)s)")
    ap.add_argument("--threads", type=int, default=1, help="the vector envs' num_threads (default: %(default)s)")
    args = ap.parse_args()
    kinds = args.kinds.split(",")
    if args.repeats < 1 or args.cars < 1 or args.threads < 1 or not set(kinds) <= set(ENVS):
        ap.error(f"--repeats, --cars and --threads must be >= 1, --kinds from {list(ENVS)}")

    _bank.cache_clear()
    t = time.perf_counter()
    road_bank()
    single = time.perf_counter() - t
    t = time.perf_counter()
    road_bank(track_width=1.5)
    pair = time.perf_counter() - t
    bank = road_bank()
    size = (bank.heights.nbytes + bank.slopes.nbytes) / 1e6  # MB: heights and cell slopes
    print(f"the bank, once per process: {1e3 * single:.0f} ms single-track ({size:.0f} MB), "
          f"{1e3 * pair:.0f} ms a pair bank of one track width; load average {os.getloadavg()[0]:.1f}")

    print(f"\nreset(seed) of the native vector env, N = {args.cars}, num_threads = {args.threads}, median of "
          f"{args.repeats} interleaved (target {1e3 * TARGET:.0f} ms)")
    print(f"{'vehicle':<8s} {'synthesis':<9s} {'reset':>9s} {'a car':>9s} {'speed-up':>8s} {'no seed':>9s}   "
          + " ".join(f"{p:>8s}" for p in (*PARTS, "rest")) + "   load   (the parts: ms of one cProfile'd reset)")
    for kind in kinds:
        envs = {s: make(kind, s, args.cars, args.threads) for s in SYNTHESES}
        runs: dict[str, list[float]] = {s: [] for s in SYNTHESES}
        unseeded: dict[str, list[float]] = {s: [] for s in SYNTHESES}
        for r in range(args.repeats):
            for s in SYNTHESES:
                runs[s].append(timed_reset(envs[s], 1 + r))
                unseeded[s].append(timed_reset(envs[s], None))
        base = statistics.median(runs["fft"])
        for s in SYNTHESES:
            med = statistics.median(runs[s])
            parts = profile(envs[s], 1000)
            split = " ".join(f"{1e3 * parts[p]:8.0f}" for p in (*PARTS, "rest"))
            print(f"{kind:<8s} {s:<9s} {1e3 * med:7.0f} ms {1e6 * med / args.cars:6.0f} us {base / med:7.1f}x "
                  f"{1e3 * statistics.median(unseeded[s]):6.0f} ms   {split}   {os.getloadavg()[0]:4.1f}")
        del envs


if __name__ == "__main__":
    main()
