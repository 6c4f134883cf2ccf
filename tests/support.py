"""Helpers shared by tests that drive background processes."""

from __future__ import annotations

import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def wait_for(predicate: Callable[[], object], timeout: float = 180.0) -> None:
    """Poll ``predicate`` every 0.2 s until it is true; fail after ``timeout`` seconds."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return
        time.sleep(0.2)
    raise AssertionError(f"timed out after {timeout:g} s waiting")


def start_training(*args: str) -> subprocess.Popen:
    """``train.py *args --no-progress`` in the background, its output piped."""
    return subprocess.Popen([sys.executable, str(ROOT / "train.py"), *args, "--no-progress"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def checkpoint_steps(run: Path) -> list[int]:
    """The timesteps of the checkpoints ``model_<steps>.zip`` in a run folder, sorted."""
    return sorted(int(p.stem.split("_")[1]) for p in (run / "checkpoints").glob("model_*.zip")
                  if p.stem.split("_")[1].isdigit())


def textbook_lqr(env):
    """A policy factory (``tests.support:textbook_lqr``): the untuned LQR, which observes the model state."""
    from suspension_env.controllers import LQR

    return LQR(env)


textbook_lqr.needs_state = True


def not_a_policy(env):
    """A factory returning something without ``predict``."""
    return object()


NOT_CALLABLE = 3
