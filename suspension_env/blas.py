"""One BLAS thread for the package's small dense linear algebra (threadpoolctl).

The models' matrix exponentials (:mod:`suspension_env.models.stepper`, Van Loan's discretisation of the LQR
costs) and the Riccati and Lyapunov solutions of the LQR and the MPC (:mod:`scipy.linalg`) work on matrices of a
few dozen rows, on OpenBLAS, which NumPy and SciPy ship with one thread per core. A threaded call on such a
matrix waits for a second thread to be scheduled, and on a busy machine that wait is most of its cost:
``benchmarks/blas_threads.py`` (one process, default threads and one thread interleaved; its tables are in
``docs/performance.md``) measured at a load average of 12 on 2 cores ``quarter_severe``'s transition tables in 219 ms
with OpenBLAS's two threads against 1.2 ms with one, 72 matrix exponentials of 12 x 12 in 883 ms against 9.7 ms. On
a quiet machine one thread is as fast on these sizes (1.0-1.1 x): no product of the package's own is large enough to
gain from a second (its batched physics runs in Numba).

So the first design or discretisation of a process calls :func:`one_blas_thread`, which sets every OpenBLAS
(and other BLAS) that threadpoolctl finds loaded to one thread for the rest of the process, once. A process
that chose its BLAS threads keeps its choice: nothing is changed when ``OPENBLAS_NUM_THREADS``,
``OMP_NUM_THREADS`` or ``MKL_NUM_THREADS`` is set, nor after :func:`leave_blas_threads`. Setting and restoring
the threads around each call instead costs about 15 ms a call on the same busy machine (OpenBLAS wakes its
pool when the second thread comes back).
"""

from __future__ import annotations

import os

#: environment variables by which a process sets its BLAS threads itself (then left as they are)
USER_SETTINGS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")

_done = False


def one_blas_thread() -> None:
    """Set the process's BLAS libraries to one thread, the first time it is called (cheap afterwards); nothing
    when one of :data:`USER_SETTINGS` is set or :func:`leave_blas_threads` was called."""
    global _done
    if _done:
        return
    _done = True
    if any(os.environ.get(name) for name in USER_SETTINGS):
        return
    from threadpoolctl import threadpool_limits  # noqa: PLC0415  (finds the loaded libraries: a few ms, once)

    threadpool_limits(limits=1, user_api="blas")


def leave_blas_threads() -> None:
    """Keep the process's BLAS threads as they are: :func:`one_blas_thread` will change nothing."""
    global _done
    _done = True
