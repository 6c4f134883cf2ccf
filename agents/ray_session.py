"""Starting Ray for the package's Ray users (sweeps, the RLlib engine): embedded on this machine by default,
or a running cluster; the workers import the package from where this driver imports it."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any


def start_ray(address: str | None = None, num_cpus: int | None = None, log_to_driver: bool = True) -> bool:
    """``ray.init`` unless Ray is running: an embedded Ray on ``num_cpus`` (default: all of this machine's),
    or the cluster at ``address`` (``"auto"``, ``HEAD:6379``; ``RAY_ADDRESS`` set counts as one). Returns
    whether this call started it (the caller then shuts it down)."""
    import ray

    if ray.is_initialized():
        return False
    kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": log_to_driver}
    if address is not None:
        kwargs["address"] = address
    elif not os.environ.get("RAY_ADDRESS"):
        kwargs["num_cpus"] = num_cpus or os.cpu_count() or 1
    root = str(Path(__file__).resolve().parents[1])
    kwargs["runtime_env"] = {"env_vars": {"PYTHONPATH": os.pathsep.join(
        [root, *filter(None, [os.environ.get("PYTHONPATH")])])}}
    ray.init(**kwargs)
    return True
