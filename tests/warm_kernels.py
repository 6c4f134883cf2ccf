"""Compile the package's Numba kernels once, into their on-disk cache, while ``make test`` starts its workers.

``python tests/warm_kernels.py [--done FILE]``: on a fresh clone the kernels (``suspension_env.envs.kernels``,
``.envs.outputs``, ``.models.exact``) are not cached yet, and each of the suite's two workers, and every process a
test starts before the cache is written (``train.py``, the app, Ray's workers), would compile the same kernels at
once (about a minute of CPU each). Compiled here once, they all load them from the package's ``__pycache__``
(``cache=True``, :mod:`suspension_env.jit`). Nothing is asserted: the tests check what the kernels compute (and
``tests/envs/test_kernel_cache.py`` the cache itself, in a copy of the package with a cold cache of its own).

``make test`` runs this beside pytest's start and collection: it sets ``SUSPENSION_ENV_WARMING_KERNELS`` to this
process's id and the ``--done`` file, which is written when the warm-up ends (however it ends), and each worker
waits for it before its first test (``tests/conftest.py``), so no two processes compile a kernel into the cache at
the same time. Numba writes each cache file whole (a temporary file, then a rename), so a process that loads a
kernel while it is being written reads the old file or the new one, never a torn one; the wait saves the second
compilation's CPU, and the index entry lost when two processes add a compiled signature to one function's index at
once (each rewrites the index it read).
"""

from __future__ import annotations

import argparse
import sys
import time
import traceback
from pathlib import Path


def warm() -> float:
    """Step each car, actively and semi-actively, through a short episode with its signals, and a wide batch in two
    parts on two threads; then the exact steps of the models' stepper and an ISO 8608 road's heights. Returns the
    seconds it took."""
    t0 = time.perf_counter()
    import gymnasium as gym
    import numpy as np

    import suspension_env  # noqa: F401  (registers the envs)
    from suspension_env.analysis.simulate import simulate
    from suspension_env.models import load_vehicle
    from suspension_env.roads import ISO8608, HalfSineBump

    for env_id in ("suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0", "suspension_env/FullCar-v0"):
        for mode in ("active", "semi_active"):
            env = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point", info_signals=True,
                               actuator={"mode": mode}, episode_duration=0.2)
            env.reset(seed=0)
            for _ in range(60):  # past the episode's end: its finish and the next reset
                env.step(env.action_space.sample())
            env.close()
    import numba

    from suspension_env.envs.core import PARTS_MIN

    if numba.config.NUMBA_NUM_THREADS >= 2:  # a wide call in parts (kernels.run_parts, run_at)
        env = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=PARTS_MIN, vectorization_mode="vector_entry_point",
                           num_threads=2, episode_duration=0.2)
        env.reset(seed=0)
        env.step(env.action_space.sample())
        env.close()
    ISO8608("C", 50.0, seed=0).height(np.linspace(0.0, 50.0, 11))
    for car in ("sedan_quarter", "sedan_full"):
        simulate(load_vehicle(car), HalfSineBump(0.05, 2.5, start=2.0), 10.0, 0.5)
    return time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="compile the package's Numba kernels into their on-disk cache")
    parser.add_argument("--done", type=Path, metavar="FILE",
                        help="write FILE when the warm-up ends, however it ends (what the test workers wait for)")
    args = parser.parse_args(argv)
    status = 1
    try:
        print(f"compiled the kernels into their cache in {warm():.1f} s", flush=True)
        status = 0
    except Exception:  # noqa: BLE001 - reported; the tests then compile what is missing themselves
        print("the kernels' warm-up failed (the tests compile the kernels themselves):", file=sys.stderr)
        traceback.print_exc()
    finally:  # also when interrupted
        if args.done is not None:
            args.done.write_text("ok\n" if status == 0 else "failed\n")
    return status


if __name__ == "__main__":
    raise SystemExit(main())
