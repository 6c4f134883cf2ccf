"""suspension_env.blas: the first design of a process leaves its BLAS libraries at one thread, and a process that
set its BLAS threads keeps them. Each case is a fresh interpreter (a process's BLAS threads are its own), and what
is checked is what threadpoolctl reads from the libraries themselves."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from suspension_env.blas import USER_SETTINGS

CHILD = r"""
import json
from threadpoolctl import threadpool_info

def threads():
    return sorted({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})

import gymnasium as gym
import suspension_env
from suspension_env.controllers import LQR
before = threads()
LQR(gym.make("suspension_env/QuarterCar-v0", observation={"mode": "state"}))
print("RESULT " + json.dumps({"before": before, "after": threads()}))
"""


def child(**settings: str) -> dict[str, list[int]]:
    env = {k: v for k, v in os.environ.items() if k not in USER_SETTINGS}
    proc = subprocess.run([sys.executable, "-c", CHILD], env={**env, **settings}, capture_output=True, text=True,
                          timeout=600)  # against a hang only
    assert proc.returncode == 0, proc.stderr[-3000:]
    (line,) = [ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT ")]
    return json.loads(line.removeprefix("RESULT "))


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="OpenBLAS starts with one thread on one core: nothing to set")
def test_the_first_design_sets_the_blas_libraries_to_one_thread():
    seen = child()
    assert seen["before"] and max(seen["before"]) > 1  # OpenBLAS starts with a thread per core
    assert seen["after"] == [1]


def test_a_process_that_set_its_blas_threads_keeps_them():
    assert child(OPENBLAS_NUM_THREADS="2") == {"before": [2], "after": [2]}
