"""Starting Ray for the package's Ray users (sweeps, the RLlib engine): a local instance of its own on this
machine by default, or a running cluster; the workers import the package from where this driver imports it.

The default never joins a cluster that ``ray start`` left on this machine (``ray.init(address="local")``):
only an ``address`` (or ``RAY_ADDRESS``) joins one. See ``docs/ray_cluster.md`` for a cluster.
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path
from typing import Any

from suspension_env.validation import check_real

#: seconds to wait for the local Ray's processes to come up (a loaded machine needs more than Ray's 30 s)
TIMEOUT_ENV = "SUSPENSION_ENV_RAY_TIMEOUT"
STATE_DUMP_INTERVAL_MS = 86_400_000
"""The period of the GCS's debug-state dumps: a day, i.e. one (at start) in a run of this project."""
DEFAULT_TIMEOUT = 180.0


class RayStartError(ValueError):
    """Ray could not be started or joined; the message says why and what to set (a ``ValueError``, so the
    command lines print it as an error, not as a traceback)."""


def start_timeout() -> float:
    """The start-up timeout in seconds: ``SUSPENSION_ENV_RAY_TIMEOUT``, default :data:`DEFAULT_TIMEOUT`."""
    raw = os.environ.get(TIMEOUT_ENV)
    if raw is None or raw == "":
        return DEFAULT_TIMEOUT
    try:
        return check_real(TIMEOUT_ENV, float(raw), 0.0, open_min=True)
    except ValueError:  # not a number (float()), or NaN, an infinity or <= 0 (check_real)
        raise RayStartError(f"{TIMEOUT_ENV} must be a number of seconds > 0, got {raw!r}") from None


def prepare_environment(dedup_logs: bool = True) -> None:
    """Set the environment variables Ray reads when it is imported (log deduplication) or when it starts its
    processes (the GCS start-up wait, the raylet's periodic state dumps); call before ``import ray``.

    ``RAY_event_stats=0``: no ``[state-dump]`` blocks in raylet.out (the raylet's, core workers' and object
    store's dumps are gated by it), whose last 20 lines Ray prints on the driver when a raylet dies.
    ``RAY_event_stats_print_interval_ms`` = :data:`STATE_DUMP_INTERVAL_MS` (a day): the GCS's debug state, which
    ignores ``event_stats``, once at start and never again in a run. Not ``-1``, which turns the raylet's dumps
    off: Ray 2.61's GCS then prints its debug state without pause (1.5 GB of gcs_server.out in 15 s, measured;
    it filled CI's disk). ``RAY_worker_niceness=0``: Ray starts its workers at nice 15, so a sweep's trials (the
    work itself) starve beside any process of normal priority: on 2 cores beside one busy process, a trial's
    actor took 2.5 min to start and a 2-trial sweep of 512 steps 5 min. Variables already set are kept."""
    os.environ.setdefault("RAY_gcs_server_port_wait_time_s", str(math.ceil(start_timeout())))
    os.environ.setdefault("RAY_event_stats", "0")
    os.environ.setdefault("RAY_worker_niceness", "0")
    os.environ.setdefault("RAY_event_stats_print_interval_ms", str(STATE_DUMP_INTERVAL_MS))
    if not dedup_logs:
        os.environ.setdefault("RAY_DEDUP_LOGS", "0")
        logging = sys.modules.get("ray._private.ray_logging")
        if logging is not None and os.environ["RAY_DEDUP_LOGS"] == "0":
            logging.RAY_DEDUP_LOGS = False  # type: ignore[attr-defined]  # Ray was imported first: it read the variable


def start_ray(address: str | None = None, num_cpus: int | None = None, log_to_driver: bool = True,
              dedup_logs: bool = True) -> bool:
    """``ray.init`` unless Ray is running: a local Ray of this process on ``num_cpus`` (default: all of this
    machine's), or the cluster at ``address`` (``HEAD_IP:6379``, or ``"auto"``: the cluster ``ray start``
    recorded on this machine; ``RAY_ADDRESS`` set counts as an address). Returns whether this call started
    it (the caller then shuts it down). A failure raises :class:`RayStartError` saying what to do."""
    prepare_environment(dedup_logs)
    timeout = start_timeout()
    import ray

    if ray.is_initialized():
        return False
    kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": log_to_driver}
    joined = address or os.environ.get("RAY_ADDRESS") or None
    if joined is not None:
        kwargs["address"] = joined
    else:  # never the cluster a `ray start` left on this machine (it refuses num_cpus, and is not ours)
        kwargs["address"] = "local"
        kwargs["num_cpus"] = num_cpus or os.cpu_count() or 1
    import suspension_env

    root = str(Path(suspension_env.__file__).resolve().parents[1])  # the folder holding the package
    kwargs["runtime_env"] = {"env_vars": {"PYTHONPATH": os.pathsep.join(
        [root, *filter(None, [os.environ.get("PYTHONPATH")])])}}
    try:
        ray.init(**kwargs)
    except Exception as exc:  # noqa: BLE001 - Ray raises bare Exceptions, TimeoutError, ConnectionError, ...
        ray.shutdown()
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        if joined is not None:
            raise RayStartError(
                f"could not join the Ray cluster at {joined!r} ({type(exc).__name__}: {first}); is it running, "
                "and does this machine have the cluster's token (RAY_AUTH_TOKEN or ~/.ray/auth_token; see "
                "docs/ray_cluster.md)?") from None
        raise RayStartError(
            f"the local Ray did not start ({type(exc).__name__}: {first}); on a loaded machine give it longer: "
            f"{TIMEOUT_ENV}=<seconds> (now {timeout:g} s; Ray's own raylet wait stays 30 s), or free CPU "
            "first") from None
    return True
