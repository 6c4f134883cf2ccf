"""The package's one way to compile a function with Numba: ``njit(nogil=True)`` with the on-disk cache,
:func:`view`, the compiled code's cheap views of a packed buffer, and :func:`prefetch`, a cache hint.

Used by the compiled control period (:mod:`suspension_env.envs.kernels`) and the compiled exact physics
steps (:mod:`suspension_env.models.exact`). With ``NUMBA_DISABLE_JIT=1`` the functions run as plain Python
(slow, for debugging).

Numba's on-disk cache knows a compiled function's own file only: its index is dropped when that file's time
stamp or size changes, and otherwise holds whatever the function inlined from other files when it was
compiled (this file's decorator and intrinsics, another module's compiled functions). So every module that
compiles with :func:`jit` names those files in ``_COMPILED_WITH``, each with a digest of its text (the first 16
hex digits of the SHA-256 of its bytes, line ends as ``\n``): a change there must change the module too, and
``tests/test_jit.py`` fails, giving the new digests, until it does.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numba
import numpy as np
from llvmlite import ir as llvm_ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic, overload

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


def view(buf: np.ndarray, start: int, shape: tuple[int, ...]) -> np.ndarray:
    """``buf[start : start + prod(shape)]`` (``buf`` 1-D and contiguous) as a row-major array of ``shape``.

    In compiled code, a contiguous array at the element's address (``numba.carray``): the view ``reshape``
    makes, in 1 ns instead of ``reshape``'s 20 (its checks; measured: a step of one car makes about 40 such
    views), typed contiguous, so loops over it vectorize (``as_strided``'s views, as cheap, are not); it holds
    no reference to ``buf``, which the caller keeps alive. A view past the end of ``buf`` raises
    ``IndexError`` (plain Python: ``reshape``'s ``ValueError``)."""
    return buf[start : start + int(np.prod(shape))].reshape(shape)


def prefetch(arr: np.ndarray, index: tuple[int, ...]) -> None:
    """A hint that element ``arr[index]`` will be read soon: in compiled code, a prefetch of its cache line into
    every cache level (LLVM's ``llvm.prefetch``: no effect on any value, no fault off the array; the caller
    keeps ``index`` inside the array, for the hint to mean anything); plain Python: nothing. For reads the
    hardware prefetchers cannot foresee, such as one cache line from each of many streams (measured: with the road
    under the wheels of 1024 quarter cars prefetched, a lean warm-up period takes 0.83 x its time without)."""


@intrinsic
def _prefetch_line(typingctx: Any, arr: Any, index: Any) -> Any:  # pragma: no cover - compiled
    """``llvm.prefetch`` of the address of ``arr[index]`` (read, all cache levels, data)."""
    if isinstance(index, types.UniTuple):
        kinds = (index.dtype,) * index.count
    elif isinstance(index, types.Tuple):
        kinds = tuple(index.types)
    else:
        return None
    if not isinstance(arr, types.Array) or len(kinds) != arr.ndim or not all(isinstance(t, types.Integer)
                                                                              for t in kinds):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        idx = [context.cast(builder, v, t, types.intp)
               for v, t in zip(cgutils.unpack_tuple(builder, args[1]), kinds, strict=True)]
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, idx, wraparound=False)
        i32 = llvm_ir.IntType(32)
        # named for the pointer type: llvm.prefetch.p0 (LLVM's opaque pointers), .p0i8 (typed, older LLVM)
        fnty = llvm_ir.FunctionType(llvm_ir.VoidType(), [cgutils.voidptr_t, i32, i32, i32])
        fn = builder.module.declare_intrinsic("llvm.prefetch", [cgutils.voidptr_t], fnty)
        builder.call(fn, [builder.bitcast(ptr, cgutils.voidptr_t), llvm_ir.Constant(i32, 0), llvm_ir.Constant(i32, 3),
                          llvm_ir.Constant(i32, 1)])
        return context.get_dummy_value()

    return types.void(arr, index), codegen


@overload(prefetch, jit_options={"nogil": True})
def _prefetch_compiled(arr, index):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    if not isinstance(arr, types.Array):
        return None

    def impl(arr, index):  # type: ignore[no-untyped-def]
        _prefetch_line(arr, index)

    return impl


@intrinsic
def _address(typingctx: Any, arr: Any, start: Any) -> Any:  # pragma: no cover - compiled
    """The address of ``arr[start]`` (a 1-D array) as a void pointer."""
    if not isinstance(arr, types.Array) or arr.ndim != 1 or not isinstance(start, types.Integer):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        i = context.cast(builder, args[1], signature.args[1], types.intp)
        return builder.bitcast(cgutils.get_item_pointer(context, builder, aryty, ary, [i], wraparound=False),
                               cgutils.voidptr_t)

    return types.voidptr(arr, start), codegen


@overload(view, jit_options={"nogil": True})
def _view_compiled(buf, start, shape):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    # (no annotations: Numba requires the implementation's parameters to match these, names and annotations)
    if not isinstance(buf, types.Array) or buf.ndim != 1 or buf.layout != "C":
        return None
    dtype = numba.np.numpy_support.as_dtype(buf.dtype).type

    def impl(buf, start, shape):  # type: ignore[no-untyped-def]
        size = 1
        for d in shape:
            size *= d
        if start < 0 or start + size > buf.shape[0]:
            raise IndexError("view past the end of its buffer")
        return numba.carray(_address(buf, start), shape, dtype)

    return impl
