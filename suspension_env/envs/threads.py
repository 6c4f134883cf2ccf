"""Python-level work of a wide reset on several threads: the episodes' roads (:func:`.scenario.realize`) in parts.

NumPy's inverse FFTs, trigonometry and random fills and the compiled interpolation release the GIL, so the roads of
two halves of a batch are made in about half the time on two cores (measured: 1024 quarter cars 307 -> 159 ms,
full cars 895 -> 416 ms). Each episode's road is made from its own generator, the same to the bit whichever part
makes it. The compiled step's parts run on Numba's threads instead (:func:`.kernels.run_parts`).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from typing import TypeVar

_T = TypeVar("_T")
_POOL: ThreadPoolExecutor | None = None
_POOL_LOCK = threading.Lock()


def _pool() -> ThreadPoolExecutor:
    """The process's pool for the parts after the first (one worker fewer than Numba's threads), made on first use."""
    global _POOL
    with _POOL_LOCK:
        if _POOL is None:
            import numba

            workers = max(1, int(numba.config.NUMBA_NUM_THREADS) - 1)  # type: ignore[attr-defined]
            _POOL = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="suspension_env")
        return _POOL


def at_once(calls: list[Callable[[], _T]]) -> list[_T]:
    """The results of ``calls``, run at once: the first in this thread, the others on the pool. Every call has
    ended when this returns or raises (the first call's exception, else the first other one's)."""
    futures: list[Future[_T]] = [_pool().submit(c) for c in calls[1:]]
    try:
        first = calls[0]()
    finally:
        for f in futures:
            f.exception()  # waits for it: no part is left writing
    return [first, *(f.result() for f in futures)]
