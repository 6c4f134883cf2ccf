"""How close the wide batch is to this machine's arithmetic: the native vector env at N cars against the
one-matrix product it computes, done by BLAS, and against CartPole's vector env, in one process.

Per vehicle (the default env of each id, N = 1024 cars, zero actions): the wall time of one vector step; the
one-matrix path's product per car (the inputs of a car times its independent output columns,
``kernels.column_basis``), timed over the N cars with the kernel's own routine (``kernels._blocks_lanes`` on the
tables' row blocks, ``kernels.row_blocks``: the entries zero by structure left out; chunks of ``kernels.CHUNK``
cars, a car a lane of its loops) and with NumPy's BLAS on the whole table (one thread); the step's time without
any product (the bound a faster product could reach); and CartPoleVectorEnv's step at the same N.
Printed: env-steps/s, the multiply-adds a car (the whole table's, the row blocks'), the ratios to CartPole today and
without the product, and issue 25's targets (0.3 / 0.15 / 0.08 x). Medians of ``--repeats`` interleaved rounds;
the machine is shared.

Run: ``.venv/bin/python benchmarks/arithmetic_limit.py [--cars 1024] [--repeats 7] [--out FILE]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from typing import TYPE_CHECKING, cast

import gymnasium as gym
import numpy as np

import suspension_env
from suspension_env.blas import one_blas_thread
from suspension_env.envs import kernels
from suspension_env.jit import jit

if TYPE_CHECKING:  # for the type checker only: nothing more imported at run time
    from suspension_env.envs.vector import SuspensionVectorEnv

TARGETS = {"suspension_env/QuarterCar-v0": 0.3, "suspension_env/HalfCar-v0": 0.15, "suspension_env/FullCar-v0": 0.08}


@jit()
def _rows(V: np.ndarray, blocks: np.ndarray, cols: np.ndarray, values: np.ndarray,
          Y: np.ndarray) -> None:  # pragma: no cover - compiled
    """The kernel's product of every chunk of rows, as the step computes it: ``Y[c] = (V[c].T @ M).T`` for the
    chunks ``V (chunks, m_in, CHUNK)`` (a chunk's rows are the lanes) by ``kernels._blocks_lanes`` on ``M``'s row
    blocks."""
    for c in range(V.shape[0]):
        kernels._blocks_lanes(Y[c], V[c], blocks, cols, values)


def step_seconds(env: gym.vector.VectorEnv, action: np.ndarray, steps: int) -> float:
    t = time.perf_counter()
    for _ in range(steps):
        env.step(action)
    return (time.perf_counter() - t) / steps


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cars", type=int, default=1024, help="cars N (default 1024)")
    p.add_argument("--repeats", type=int, default=7, help="interleaved rounds (default 7)")
    p.add_argument("--out", metavar="FILE", help="also write the Markdown table to FILE")
    args = p.parse_args(argv)
    if args.cars < 1 or args.repeats < 1:
        p.error("--cars and --repeats must be >= 1")
    one_blas_thread()
    n = args.cars
    cart = gym.make_vec("CartPole-v1", num_envs=n, vectorization_mode="vector_entry_point")
    cart.reset(seed=0)
    cart_a = np.zeros(n, dtype=np.int64)
    envs, products = {}, {}
    for env_id in suspension_env.ENV_IDS:
        # the registered vector entry point of every id (suspension_env.envs.registration): a SuspensionVectorEnv
        env = cast("SuspensionVectorEnv", gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point"))
        env.reset(seed=0)
        tab = env.core._kb.tables  # the kernel's own tables: the independent columns it multiplies, their blocks
        M = np.ascontiguousarray(tab["Ms"][0])
        tables = (tab["pblk"], tab["pcol"], np.ascontiguousarray(tab["pval"][0]))
        V = np.random.default_rng(0).standard_normal((n, M.shape[0]))
        chunks = -(-n // kernels.CHUNK)  # the kernel's chunks of cars (the last one padded here)
        Vc = np.zeros((chunks * kernels.CHUNK, M.shape[0]))
        Vc[:n] = V
        Vc = np.ascontiguousarray(Vc.reshape(chunks, kernels.CHUNK, M.shape[0]).transpose(0, 2, 1))
        shape = env.action_space.shape
        assert shape is not None  # a Box
        envs[env_id] = (env, np.zeros(shape, dtype=np.float32))
        products[env_id] = (V, M, np.empty((n, M.shape[1])), Vc, np.empty((chunks, M.shape[1], kernels.CHUNK)),
                            tables)
    for _, _, _, Vc, Yc, tables in products.values():
        _rows(Vc, *tables, Yc)  # compiles
    times: dict[str, list[float]] = {k: [] for k in ("cart", *(f"{e}:{w}" for e in envs
                                                               for w in ("env", "blas", "loop")))}
    for _ in range(args.repeats):
        times["cart"].append(step_seconds(cart, cart_a, 200))
        for env_id, (env, a) in envs.items():
            times[f"{env_id}:env"].append(step_seconds(env, a, 30))
            V, M, Y, Vc, Yc, tables = products[env_id]
            t = time.perf_counter()
            for _ in range(100):
                np.matmul(V, M, out=Y)
            times[f"{env_id}:blas"].append((time.perf_counter() - t) / 100)
            t = time.perf_counter()
            for _ in range(20):
                _rows(Vc, *tables, Yc)
            times[f"{env_id}:loop"].append((time.perf_counter() - t) / 20)
    cart_s = statistics.median(times["cart"])
    lines = ["| vehicle | product a car (MAC): whole table, row blocks | step of N cars | the kernel's product of N "
             "cars (GMAC/s of its MAC) | BLAS's, whole table (GMAC/s) | x CartPoleVectorEnv | without the product | "
             "target |",
             "|---|---|---|---|---|---|---|---|"]
    for env_id in envs:
        M, (blocks, _, _) = products[env_id][1], products[env_id][5]
        mac = M.shape[0] * M.shape[1]
        mac_blocks = int(sum((c1 - c0) * nj for _, nj, c0, c1, _ in blocks.astype(int)))
        step = statistics.median(times[f"{env_id}:env"])
        blas = statistics.median(times[f"{env_id}:blas"])
        loop = statistics.median(times[f"{env_id}:loop"])
        lines.append(f"| {env_id.split('/')[-1]} | {M.shape[0]} x {M.shape[1]} = {mac}, {mac_blocks} | "
                     f"{1e6 * step:.0f} us ({n / step / 1e6:.2f} M env-steps/s) | {1e6 * loop:.0f} us "
                     f"({mac_blocks * n / loop / 1e9:.1f}) | {1e6 * blas:.0f} us ({mac * n / blas / 1e9:.1f}) | "
                     f"{cart_s / step:.3f} x | {cart_s / max(step - loop, 1e-12):.3f} x | {TARGETS[env_id]} x |")
    head = (f"N = {n}; CartPoleVectorEnv {1e6 * cart_s:.0f} us a step ({n / cart_s / 1e6:.1f} M env-steps/s); medians of "
            f"{args.repeats} interleaved rounds")
    print(head + "\n\n" + "\n".join(lines))
    if args.out:
        command = " ".join(["benchmarks/arithmetic_limit.py", *(argv if argv is not None else sys.argv[1:])])
        with open(args.out, "w", encoding="utf-8") as fh:
            fh.write(f"`{command}`, {time.strftime('%Y-%m-%d')}; {head}\n\n" + "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
