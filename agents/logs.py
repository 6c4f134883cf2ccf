"""A run's logs across resumes: ``logs/progress.csv`` continued, not overwritten, and the periodic
evaluations (``best/evaluations.npz``, the best mean return) carried over.

SB3's CSV writer opens its file with ``"w+"``, which empties it: a resumed run would lose every row written
before the interruption. :class:`ContinuedCSV` opens the existing file, keeps its rows up to the step the run
resumes from (rows past it describe training that the resume discards, and would otherwise appear twice),
and goes on with SB3's own writing (which rewrites the header when new columns appear).

A resume checks both files before it writes anything (:func:`check_progress`, :func:`check_evaluations`): a
damaged one is an error naming it and what to do, never a traceback in the middle of a run.
"""

from __future__ import annotations

import csv
import io
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.logger import CSVOutputFormat, Logger, TensorBoardOutputFormat

STEP_COLUMN = "time/total_timesteps"


def _rows(path: Path) -> list[list[str]]:
    """The CSV rows of ``path`` (none when it does not exist); ``ValueError`` naming it when it is not UTF-8
    CSV text."""
    if not path.exists():
        return []
    try:
        return list(csv.reader(io.StringIO(path.read_text(encoding="utf-8"))))
    except UnicodeDecodeError as exc:
        problem = f"is not UTF-8 text (byte {exc.start})"
    except csv.Error as exc:
        problem = f"is not CSV ({exc})"
    except OSError as exc:
        problem = f"cannot be read ({exc.strerror or exc})"
    raise ValueError(f"--resume: {str(path)!r} {problem}: the run's progress log is damaged; restore it, or move "
                     "it aside to resume with a new progress.csv (its rows are then not continued)")


def check_progress(path: Path) -> None:
    """``ValueError`` naming ``path`` when the progress log a resume would continue cannot be read."""
    _rows(path)


def kept_rows(path: Path, upto: int) -> tuple[list[str], list[list[str]], int]:
    """The header and the rows of ``path`` whose step is at most ``upto``, and how many rows were dropped."""
    rows = _rows(path)
    if not rows:
        return [], [], 0
    header, body = rows[0], [r for r in rows[1:] if r]
    if STEP_COLUMN not in header:
        return header, body, 0
    col = header.index(STEP_COLUMN)

    def step(row: list[str]) -> float:
        try:
            return float(row[col])
        except (IndexError, ValueError):
            return -1.0

    kept = [r for r in body if step(r) <= upto]
    return header, kept, len(body) - len(kept)


class ContinuedCSV(CSVOutputFormat):
    """SB3's CSV output on an existing ``progress.csv``: its rows up to ``upto`` timesteps are kept."""

    def __init__(self, filename: str, upto: int) -> None:  # noqa: D107 - SB3's __init__ would empty the file
        path = Path(filename)
        header, kept, self.dropped = kept_rows(path, upto)
        tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")  # this process's own temporary file
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            out = csv.writer(fh, lineterminator="\n")
            if header:
                out.writerow(header)
                out.writerows(kept)
        os.replace(tmp, path)  # the kept rows replace the file at once: an interruption here loses nothing
        self.file = open(path, "r+", encoding="utf-8")  # noqa: SIM115 - SB3's writer owns and closes it
        self.file.seek(0, os.SEEK_END)
        self.keys = list(header)
        self.separator = ","
        self.quotechar = '"'


def progress_csv(path: Path, resume_from: int | None) -> CSVOutputFormat:
    """SB3's CSV writer on a run's ``progress.csv``: a new file, or with ``resume_from`` (the checkpoint's
    timesteps) the existing file continued (:class:`ContinuedCSV`). Every engine writes its progress so."""
    return ContinuedCSV(str(path), resume_from) if resume_from is not None else CSVOutputFormat(str(path))


def configure_logger(folder: Path, resume_from: int | None) -> tuple[Logger, int]:
    """SB3's logger writing CSV and TensorBoard to ``folder``; with ``resume_from`` (the checkpoint's
    timesteps) the CSV continues the existing file. Returns the logger and the number of rows dropped."""
    folder.mkdir(parents=True, exist_ok=True)
    writer = progress_csv(folder / "progress.csv", resume_from)
    dropped = getattr(writer, "dropped", 0)
    return Logger(str(folder), [writer, TensorBoardOutputFormat(str(folder))]), dropped


def read_evaluations(path: Path, upto: int) -> dict[str, list[Any]]:
    """The periodic evaluations in ``path`` (SB3's ``evaluations.npz`` layout) made at or before ``upto``
    timesteps: ``timesteps``, ``results`` (returns per episode) and ``ep_lengths`` as lists."""
    out: dict[str, list[Any]] = {"timesteps": [], "results": [], "ep_lengths": []}
    if not path.exists():
        return out
    try:
        with np.load(path, allow_pickle=False) as data:
            steps, results, lengths = (np.asarray(data[k]) for k in ("timesteps", "results", "ep_lengths"))
    except Exception as exc:  # noqa: BLE001 - whatever NumPy makes of a damaged file: name it
        detail = "not an .npz archive of arrays" if "pickle" in str(exc).lower() else str(exc)[:200]
        problem = f"cannot be read as the periodic evaluations ({type(exc).__name__}: {detail})"
    else:
        n = len(steps) if steps.ndim == 1 else -1
        if n >= 0 and results.ndim == 2 and lengths.ndim == 2 and len(results) == len(lengths) == n \
                and np.issubdtype(steps.dtype, np.number) and np.issubdtype(results.dtype, np.number):
            keep = steps <= upto
            out["timesteps"] = [int(s) for s in steps[keep]]
            out["results"] = [list(r) for r in results[keep]]
            out["ep_lengths"] = [list(n) for n in lengths[keep]]
            return out
        problem = (f"does not hold the periodic evaluations (timesteps {steps.shape}, results {results.shape}, "
                   f"ep_lengths {lengths.shape})")
    raise ValueError(f"--resume: {str(path)!r} {problem}: restore it, or move it aside to resume without the "
                     "earlier evaluations (the learning curve and the best return so far then start again)")


def check_evaluations(path: Path) -> None:
    """``ValueError`` naming ``path`` when the periodic evaluations a resume would continue cannot be read."""
    read_evaluations(path, 0)


def best_mean(evaluations: dict[str, list[Any]]) -> float:
    """The best mean return of the evaluations (-inf when there are none)."""
    return max((float(np.mean(r)) for r in evaluations["results"]), default=-math.inf)


def restore_evaluations(callback: Any, path: Path, upto: int) -> int:
    """Give SB3's ``EvalCallback`` the evaluations of ``path`` made at or before ``upto`` timesteps (so it
    appends to them, and a new best must beat the best so far); returns how many were restored."""
    evals = read_evaluations(path, upto)
    callback.evaluations_timesteps = evals["timesteps"]
    callback.evaluations_results = evals["results"]
    callback.evaluations_length = evals["ep_lengths"]
    if evals["results"]:
        callback.best_mean_reward = best_mean(evals)
    return len(evals["timesteps"])
