"""A bound on the analysis requests the server holds at once: past it, a request is refused at once.

An analysis takes seconds of CPU. Without a bound, a burst of requests queues for minutes and every
waiting request holds a server thread, so that even the page itself (``GET /``) waits behind them.
:class:`Admission` lets in at most ``computing + waiting`` requests that start an analysis (those
computing, and those waiting for a free worker) and at most ``following`` requests that wait for an
analysis another request already started (the same scenario: they cost a waiting thread, no CPU).
Any further request gets :class:`Busy` immediately, never a place in a queue. Requests answered from
the cache need no admission.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

BUSY_MESSAGE = ("The server is busy with other analyses ({held} requests in progress or waiting, at most {limit}); "
                "try again in a few seconds. The results shown are for the last inputs computed.")


class Busy(RuntimeError):
    """The server holds as many analysis requests as it may; try again in a few seconds."""


def _count(name: str, value: int, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise TypeError(f"{name} must be an int, got {type(value).__name__} {value!r}")
    if value < low:
        raise ValueError(f"{name} must be >= {low}, got {value}")
    return value


class Admission:
    """Places for requests that start an analysis and for those that follow one (see the module docstring).

    Parameters
    ----------
    computing : int
        How many analyses run at once (the workers; about the number of CPUs), at least 1.
    waiting : int
        How many more analyses may wait for a worker, at least 0.
    following : int
        How many requests may wait for an analysis that another request started, at least 0.
    """

    def __init__(self, computing: int, waiting: int, following: int) -> None:
        self.computing = _count("computing", computing, 1)
        self.waiting = _count("waiting", waiting, 0)
        self.following = _count("following", following, 0)
        self._limits = {True: computing + waiting, False: following}
        self._held = {True: 0, False: 0}
        self._lock = threading.Lock()
        self.refused = 0  # requests answered with Busy so far

    @property
    def limit(self) -> int:
        """The most requests admitted at once (each holds a server thread)."""
        return self._limits[True] + self._limits[False]

    @property
    def held(self) -> int:
        """Requests admitted now."""
        with self._lock:
            return self._held[True] + self._held[False]

    @contextmanager
    def admit(self, starts: bool) -> Iterator[None]:
        """Hold a place while the block runs: one that starts an analysis (``starts``) or follows one; or
        raise :class:`Busy` at once when every such place is held."""
        with self._lock:
            if self._held[starts] >= self._limits[starts]:
                self.refused += 1
                raise Busy(BUSY_MESSAGE.format(held=self._held[True] + self._held[False], limit=self.limit))
            self._held[starts] += 1
        try:
            yield
        finally:
            with self._lock:
                self._held[starts] -= 1
