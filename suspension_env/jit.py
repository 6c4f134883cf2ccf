"""The package's one way to compile a function with Numba: ``njit(nogil=True)`` with the on-disk cache.

Used by the compiled control period (:mod:`suspension_env.envs.kernels`) and the compiled exact physics
steps (:mod:`suspension_env.models.exact`). With ``NUMBA_DISABLE_JIT=1`` the functions run as plain Python
(slow, for debugging).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

from numba import njit

_UNCACHED: list[str] = []  # the functions compiled without the cache (warned once)


def jit(**options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``njit(nogil=True)`` with Numba's on-disk cache (``cache=True``: compiled once per machine, in the
    package's ``__pycache__`` or, on a read-only install, the user's cache directory); where neither is
    writable and ``NUMBA_CACHE_DIR`` is not set, without the cache (a warning says so: every process compiles)."""
    def wrap(f: Callable[..., Any]) -> Any:
        try:
            return njit(cache=True, nogil=True, **options)(f)
        except RuntimeError as exc:  # Numba: "cannot cache function ...: no locator available for file ..."
            if "no locator available" not in str(exc):
                raise
            if not _UNCACHED:
                _UNCACHED.append(f.__name__)
                warnings.warn(f"suspension_env: no writable cache directory for the compiled kernels ({exc}); they "
                              "compile in every process: set NUMBA_CACHE_DIR to a writable folder", stacklevel=2)
            return njit(nogil=True, **options)(f)
    return wrap
