"""A run's logs across resumes: ``logs/progress.csv`` continued, not overwritten, and the periodic
evaluations (``best/evaluations.npz``, the best mean return) carried over.

SB3's CSV writer opens its file with ``"w+"``, which empties it: a resumed run would lose every row written
before the interruption. :class:`ContinuedCSV` opens the existing file, keeps its rows up to the step the run
resumes from (rows past it describe training that the resume discards, and would otherwise appear twice),
and goes on with SB3's own writing (which rewrites the header when new columns appear).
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


def kept_rows(path: Path, upto: int) -> tuple[list[str], list[list[str]], int]:
    """The header and the rows of ``path`` whose step is at most ``upto``, and how many rows were dropped."""
    text = path.read_text(encoding="utf-8") if path.is_file() else ""
    rows = list(csv.reader(io.StringIO(text)))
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
        tmp = path.with_name(path.name + ".tmp")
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


def configure_logger(folder: Path, resume_from: int | None) -> tuple[Logger, int]:
    """SB3's logger writing CSV and TensorBoard to ``folder``; with ``resume_from`` (the checkpoint's
    timesteps) the CSV continues the existing file. Returns the logger and the number of rows dropped."""
    folder.mkdir(parents=True, exist_ok=True)
    csv_path = str(folder / "progress.csv")
    writer = ContinuedCSV(csv_path, resume_from) if resume_from is not None else CSVOutputFormat(csv_path)
    dropped = getattr(writer, "dropped", 0)
    return Logger(str(folder), [writer, TensorBoardOutputFormat(str(folder))]), dropped


def read_evaluations(path: Path, upto: int) -> dict[str, list[Any]]:
    """The periodic evaluations in ``path`` (SB3's ``evaluations.npz`` layout) made at or before ``upto``
    timesteps: ``timesteps``, ``results`` (returns per episode) and ``ep_lengths`` as lists."""
    out: dict[str, list[Any]] = {"timesteps": [], "results": [], "ep_lengths": []}
    if not path.is_file():
        return out
    with np.load(path) as data:
        keep = np.asarray(data["timesteps"]) <= upto
        out["timesteps"] = [int(s) for s in np.asarray(data["timesteps"])[keep]]
        out["results"] = [list(r) for r in np.asarray(data["results"])[keep]]
        out["ep_lengths"] = [list(n) for n in np.asarray(data["ep_lengths"])[keep]]
    return out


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
