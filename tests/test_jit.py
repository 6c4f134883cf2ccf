"""suspension_env/jit.py: :func:`~suspension_env.jit.view`, the compiled code's views of a packed buffer, are the
views NumPy's ``reshape`` makes of the same slice (same elements, writes reach the buffer), in compiled code and in
plain Python, and one past the buffer's end is refused. :func:`~suspension_env.jit.prefetch`, a cache hint, changes
no value (compiled or not), and an index of the wrong length is refused when the call is compiled."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit
from numba.core.errors import TypingError

from suspension_env.jit import prefetch, view


@njit
def _compiled(buf, start, a, b, c):  # type: ignore[no-untyped-def]
    v2, v3 = view(buf, start, (a, b * c)), view(buf, start, (a, b, c))
    v3[a - 1, b - 1, c - 1] = -1.0  # the last element, through the view
    return v2.copy(), v3.copy(), view(buf, start, (a * b * c,)).sum()


@pytest.mark.parametrize(("start", "shape"), [(0, (2, 3, 4)), (7, (1, 5, 2)), (3, (4, 1, 1))])
def test_a_view_is_reshape_of_the_slice(start, shape):
    buf = np.arange(40.0)
    want = buf.copy()
    size = int(np.prod(shape))
    want[start + size - 1] = -1.0
    v2, v3, total = _compiled(buf, start, *shape)
    np.testing.assert_array_equal(buf, want)  # the write reached the buffer, nothing else changed
    np.testing.assert_array_equal(v3, want[start : start + size].reshape(shape))
    np.testing.assert_array_equal(v2, want[start : start + size].reshape(shape[0], -1))
    assert total == want[start : start + size].sum()
    np.testing.assert_array_equal(view(want, start, shape), want[start : start + size].reshape(shape))  # Python


def test_a_view_past_the_end_is_refused():
    with pytest.raises(IndexError, match="past the end"):
        _compiled(np.zeros(10), 5, 2, 3, 1)
    with pytest.raises(ValueError):
        view(np.zeros(10), 5, (2, 3))


@njit
def _hinted_sum(arr3, arr1):  # type: ignore[no-untyped-def]
    total = 0.0
    for i in range(arr3.shape[0]):
        for j in range(arr3.shape[1]):
            prefetch(arr3, (i, j, 0))
            prefetch(arr1, (j,))
            for c in range(arr3.shape[2]):
                total += arr3[i, j, c] * arr1[j]
    return total


@njit
def _wrong_rank(arr3):  # type: ignore[no-untyped-def]
    prefetch(arr3, (0, 0))


def test_a_prefetch_changes_no_value():
    arr3, arr1 = np.arange(60.0).reshape(3, 4, 5), np.linspace(-1.0, 2.0, 4)
    before3, before1 = arr3.copy(), arr1.copy()
    want = float((arr3 * arr1[None, :, None]).sum())  # NumPy's, in another order: to rounding
    assert _hinted_sum(arr3, arr1) == pytest.approx(want, rel=1e-15)
    np.testing.assert_array_equal(arr3, before3)
    np.testing.assert_array_equal(arr1, before1)
    assert prefetch(arr3, (2, 3, 4)) is None  # plain Python: nothing


def test_a_prefetch_index_must_name_every_axis():
    with pytest.raises(TypingError):
        _wrong_rank(np.zeros((2, 2, 2)))
