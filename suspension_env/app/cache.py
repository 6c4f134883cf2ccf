"""A bounded, thread-safe cache of results that computes each key once, even under concurrent requests.

:class:`ResultCache` keeps the last ``size`` results by key (least recently used dropped first). A request
for a key that is being computed waits for that computation instead of starting another one (a
"single flight"); a computation that raises is not kept, so the next request computes again.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

V = TypeVar("V")


class _Flight(Generic[V]):
    """One computation in progress: its waiters block on ``done`` until ``value`` or ``error`` is set."""

    def __init__(self) -> None:
        self.done = threading.Event()
        self.value: V | None = None
        self.error: BaseException | None = None


class ResultCache(Generic[V]):
    """At most ``size`` results by key; :meth:`get_or_compute` computes a missing key once.

    Parameters
    ----------
    size : int
        How many results are kept (at least 1).
    """

    def __init__(self, size: int) -> None:
        if isinstance(size, bool) or not isinstance(size, int):
            raise TypeError(f"size must be an int, got {type(size).__name__} {size!r}")
        if size < 1:
            raise ValueError(f"size must be >= 1, got {size}")
        self.size = size
        self._lock = threading.Lock()
        self._values: OrderedDict[Hashable, V] = OrderedDict()
        self._flights: dict[Hashable, _Flight[V]] = {}
        self.computed = 0  # computations started (each key once while it stays cached)
        self.hits = 0  # requests answered from a kept result
        self.joined = 0  # requests that waited for another request's computation

    def __len__(self) -> int:
        with self._lock:
            return len(self._values)

    def get(self, key: Hashable) -> V | None:
        """The kept result of ``key`` (now the most recently used), or ``None``."""
        with self._lock:
            if key not in self._values:
                return None
            self._values.move_to_end(key)
            self.hits += 1
            return self._values[key]

    def in_flight(self, key: Hashable) -> bool:
        """Whether ``key`` is being computed now."""
        with self._lock:
            return key in self._flights

    def get_or_compute(self, key: Hashable, compute: Callable[[], V], timeout: float | None = None) -> V:
        """The result of ``key``: kept, or being computed by another request (waited for, at most ``timeout``
        seconds: then ``TimeoutError``), or computed here by ``compute()`` and kept.

        ``compute`` runs outside the lock; an exception it raises reaches every request waiting for it and
        nothing is kept.
        """
        with self._lock:
            if key in self._values:
                self._values.move_to_end(key)
                self.hits += 1
                return self._values[key]
            flight = self._flights.get(key)
            leader = flight is None
            if flight is None:
                flight = self._flights[key] = _Flight()
                self.computed += 1
            else:
                self.joined += 1
        if not leader:
            if not flight.done.wait(timeout):
                raise TimeoutError(f"the computation of this request took longer than {timeout:g} s")
            if flight.error is not None:
                raise flight.error
            return flight.value  # type: ignore[return-value]
        try:
            value = compute()
        except BaseException as exc:
            flight.error = exc
            with self._lock:
                del self._flights[key]
            flight.done.set()
            raise
        flight.value = value
        with self._lock:
            self._values[key] = value
            self._values.move_to_end(key)
            while len(self._values) > self.size:
                self._values.popitem(last=False)
            del self._flights[key]
        flight.done.set()
        return value
