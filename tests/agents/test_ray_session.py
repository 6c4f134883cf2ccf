"""The Ray session's environment (``suspension_env.agents.ray_session.prepare_environment``): a Ray started with it keeps its
logs small and runs its workers at normal priority. With ``RAY_event_stats_print_interval_ms=-1`` Ray 2.61's
GCS printed its debug state without pause (1.5 GB of gcs_server.out in 15 s) and filled CI's disk; at Ray's
default worker niceness (15) a sweep's trials starved beside any busy process."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = """
import sys, time
from suspension_env.agents.ray_session import prepare_environment, start_ray
prepare_environment()
import ray
start_ray(num_cpus=1, log_to_driver=False)
time.sleep(5)
import os
print(ray.get(ray.remote(lambda: os.nice(0)).remote()))
print(ray._private.worker.global_worker.node.get_session_dir_path())
ray.shutdown()
"""

#: bytes: a GCS that starts, registers one node and one driver writes about 20 kB; the runaway wrote ~100 MB/s
LIMIT = 2_000_000


def test_a_ray_started_with_the_sessions_environment_writes_small_logs_and_runs_its_workers_at_normal_priority():
    tmp = tempfile.mkdtemp(prefix="rs", dir="/tmp")  # short: Ray's socket paths live under it (107 characters)
    try:
        env = {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}
        env["RAY_TMPDIR"] = tmp
        res = subprocess.run([sys.executable, "-c", SCRIPT], cwd=ROOT, env=env, capture_output=True, text=True,
                             timeout=600)
        assert res.returncode == 0, res.stderr[-3000:]
        *_, nice, session = res.stdout.strip().splitlines()
        assert int(nice) == 0  # Ray's default worker niceness is 15: its workers starve beside a busy process
        logs = Path(session) / "logs"
        assert logs.is_relative_to(tmp), logs
        sizes = {name: (logs / name).stat().st_size for name in ("gcs_server.out", "raylet.out")}
        assert all(size < LIMIT for size in sizes.values()), sizes
        assert "[state-dump]" not in (logs / "raylet.out").read_text()  # what Ray prints when a raylet dies
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
