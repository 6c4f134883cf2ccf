"""The analyses behind the page: workers, a cache by scenario, and the bound on waiting requests.

:class:`AnalysisService` answers one tab's form (:meth:`~AnalysisService.answer`):

1. the form is parsed (:func:`.inputs.parse_scenario`); a bad input is answered at once with its message;
2. a scenario answered before is answered from the cache (:class:`.cache.ResultCache`, keyed by the parsed
   scenario, so that "350" and "350.0" kg are one entry): no computation, no waiting;
3. otherwise the request must be admitted (:class:`.admission.Admission`): at most ``workers`` analyses
   computing and ``waiting`` more waiting for a worker, and at most ``following`` requests waiting for an
   analysis that an identical request already started; past that bound it is answered at once with "busy,
   try again in a few seconds" (an HTTP 200 whose message shows above the results, like any other
   message: a 503 would leave the page without a word, Dash shows no text for a failed callback);
4. an admitted request computes on a worker, or waits for the identical request that already does
   (each scenario is computed once).

Whether a request starts or follows an analysis is read from the cache just before it is admitted; in the
moment between, the other request may finish (the follower is then answered from the cache) or fail (the
follower then computes, in a follower's place). The workers bound the CPU either way.

The workers are processes (``processes=True``, what :func:`.server.serve` uses: an analysis is seconds of
Python, and threads would share one core), started at a lower priority so that the page, the cache
and the messages stay quick while they compute; or threads in this process (the default, for tests and
``create_app().run()``).
"""

from __future__ import annotations

import itertools
import logging
import multiprocessing
import os
import pickle
import signal
import threading
import time
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures import TimeoutError as FutureTimeout
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from ..validation import check_real
from .admission import Admission, Busy
from .answer import Answer, compute_answer, message_answer
from .cache import ResultCache
from .inputs import InputError, Scenario, parse_scenario

log = logging.getLogger(__name__)

CACHE_SIZE = 64  # scenarios kept; an answer is about 1 MB of JSON
TIMEOUT = 120.0  # s a request waits for its analysis before it is told so (default)
TIMEOUT_ENV = "SUSPENSION_ENV_APP_TIMEOUT"  # the environment variable that sets it for `suspension-env app`
WORKER_NICENESS = 5  # the workers' priority below the server's (os.nice increment)


def default_workers() -> int:
    """Analyses computed at once by default: the CPUs this process may use (at least 1)."""
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        n = os.cpu_count() or 1
    return max(1, n)


def _start_worker() -> None:
    """A worker process: below the server's priority, Ctrl+C left to the server, the analysis imported (with
    the pretrained policies' libraries when installed: seconds of imports, paid here rather than by a request)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        os.nice(WORKER_NICENESS)
    except (AttributeError, OSError):
        pass
    from .. import evaluation  # noqa: F401, PLC0415
    from . import figures  # noqa: F401, PLC0415

    try:
        import stable_baselines3  # noqa: F401, PLC0415
    except ImportError:
        pass


def timeout_from_env() -> float:
    """The analysis timeout in seconds that ``SUSPENSION_ENV_APP_TIMEOUT`` sets (unset or empty: 120 s,
    ``TIMEOUT``); ``ValueError`` naming the variable for anything but a finite number of seconds > 0."""
    raw = os.environ.get(TIMEOUT_ENV, "").strip()
    if not raw:
        return TIMEOUT
    try:
        return check_timeout(TIMEOUT_ENV, float(raw))
    except ValueError:
        raise ValueError(f"{TIMEOUT_ENV} must be a number of seconds > 0, got {raw!r}") from None


def check_timeout(name: str, value: Any) -> float:
    """``value`` as a finite float of seconds > 0 (``TypeError`` for a wrong type, ``ValueError`` otherwise)."""
    try:
        seconds = check_real(name, value)
    except TypeError:
        raise TypeError(f"{name} must be a number of seconds, got {type(value).__name__} {value!r}") from None
    if not seconds > 0:
        raise ValueError(f"{name} must be a number of seconds > 0, got {value!r}")
    return seconds


def _ready() -> bool:
    return True


class AnalysisFailed(RuntimeError):
    """An analysis failed with an internal error (shown, logged, not cached)."""


class AnalysisService:
    """Answers the page's analysis requests (see the module docstring).

    Parameters
    ----------
    workers : int, optional
        Analyses computed at once (default :func:`default_workers`).
    waiting : int, optional
        Further analyses that may wait for a worker (default ``2 * workers``).
    following : int, optional
        Requests that may wait for an analysis an identical request started (default ``8 * workers``).
        A request past these bounds is answered "busy" at once.
    processes : bool
        Compute in worker processes (True) or in threads of this process (False).
    cache_size : int
        Scenarios whose answers are kept.
    timeout : float
        Seconds a request waits for its analysis (a finite number > 0; default ``TIMEOUT``, 120 s; ``suspension-env
        app`` sets it with ``--analysis-timeout`` or ``SUSPENSION_ENV_APP_TIMEOUT``).
    """

    def __init__(self, workers: int | None = None, waiting: int | None = None, following: int | None = None,
                 processes: bool = False, cache_size: int = CACHE_SIZE, timeout: float = TIMEOUT) -> None:
        workers = default_workers() if workers is None else workers
        if isinstance(workers, bool) or not isinstance(workers, int):
            raise TypeError(f"workers must be an int, got {type(workers).__name__} {workers!r}")
        waiting = 2 * workers if waiting is None else waiting
        following = 8 * workers if following is None else following
        self.admission = Admission(workers, waiting, following)  # checks the values
        if not isinstance(processes, bool):
            raise TypeError(f"processes must be a bool, got {type(processes).__name__} {processes!r}")
        self.timeout = check_timeout("timeout", timeout)
        self.workers = workers
        self.processes = processes
        self.cache: ResultCache[Answer] = ResultCache(cache_size)
        self._executor: Executor | None = None
        self._lock = threading.Lock()
        self._runs = itertools.count(1)

    # ---- the workers -----------------------------------------------------------------------------
    def _pool(self) -> Executor:
        with self._lock:
            if self._executor is None:
                if self.processes:
                    self._executor = ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"),
                                                         initializer=_start_worker)
                else:
                    self._executor = ThreadPoolExecutor(self.workers, thread_name_prefix="analysis")
            return self._executor

    def start(self) -> None:
        """Start the workers now and wait until they are ready (worker processes take seconds to import)."""
        pool = self._pool()
        for f in [pool.submit(_ready) for _ in range(self.workers)]:
            f.result(timeout=self.timeout)

    def close(self) -> None:
        """Stop the workers (analyses in progress are abandoned)."""
        with self._lock:
            pool, self._executor = self._executor, None
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)

    def _compute(self, scenario: Scenario) -> Answer:
        started = time.monotonic()
        try:
            answer = self._pool().submit(compute_answer, scenario, next(self._runs)).result(self.timeout)
        except FutureTimeout:
            raise TimeoutError(f"the analysis took longer than {self.timeout:g} s") from None
        except BrokenProcessPool:
            self.close()  # a worker died (out of memory?): the next request starts new ones
            raise AnalysisFailed("Internal error (an analysis worker stopped unexpectedly); the results shown are "
                                 "for the last valid inputs") from None
        if answer.failed:
            log.error("analysis failed:\n%s", answer.details or answer.message)
            raise AnalysisFailed(answer.message)
        log.info("analysed a %s car scenario in %.2f s (%s)", scenario.model, time.monotonic() - started,
                 "results" if answer.is_result else answer.message)
        return answer

    # ---- requests --------------------------------------------------------------------------------
    def answer(self, model: str, preset: Any, values: dict[str, Any]) -> Answer:
        """The answer to one tab's form (``values``: input key -> raw value, as the page sends them)."""
        form = {**values, "model": model, "preset": preset}
        try:
            scenario = parse_scenario(form)
        except InputError as exc:
            return message_answer(model, str(exc))
        except Exception as exc:  # noqa: BLE001 - a bug in the checks: a message, never an HTTP 500
            log.exception("parsing the form failed")
            return message_answer(model, f"Internal error ({type(exc).__name__}) reading the form; the results "
                                         "shown are for the last valid inputs", failed=True)
        key = pickle.dumps(scenario)  # all of the scenario's values: equal scenarios, equal keys
        cached = self.cache.get(key)
        if cached is not None:
            return cached
        try:
            with self.admission.admit(starts=not self.cache.in_flight(key)):
                return self.cache.get_or_compute(key, lambda: self._compute(scenario), timeout=self.timeout)
        except Busy as exc:
            return message_answer(model, str(exc))
        except TimeoutError as exc:
            return message_answer(model, f"No results: {exc}; the results shown are for the last inputs computed")
        except AnalysisFailed as exc:
            return message_answer(model, str(exc), failed=True)

    def stats(self) -> dict[str, int]:
        """Counts so far: analyses computed, requests answered from the cache or by joining a computation,
        requests refused as busy, and requests admitted now."""
        return {"computed": self.cache.computed, "cached": self.cache.hits, "joined": self.cache.joined,
                "busy": self.admission.refused, "admitted": self.admission.held}
