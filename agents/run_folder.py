"""A training run's folder: the one writer of its files, for every engine (SB3's and RLlib's).

Run folder::

    config.yaml          the resolved config (what ``--resume`` and reproductions read)
    command.txt          the command line (one line per start and resume)
    versions.json        Python and package versions, git commit
    checkpoints/         the engine's checkpoints and manifest.json: each checkpoint's files with sizes and
                         SHA-256 (:mod:`suspension_env.agents.manifest`); SB3: model_<steps>.zip (+
                         _vecnormalize.pkl, _normalization.npz, _replay_buffer.pkl), RLlib: rllib_<steps>/
    best/                the best model by periodic evaluation (+ its normalization), evaluations.npz
    final/               the model at the end (+ normalization)
    logs/                progress.csv (continued across resumes; SB3: and TensorBoard events)
    evaluation/          the table against the baselines (evaluation tool): CSV, JSON, plots
    status.json          completed, interrupted by SIGINT/SIGTERM, or stopped (diverged, a folder not writable, a
                         full disk), timesteps; a resume removes the previous one (kept in resumes.json)
    resumes.json         each resume: the checkpoint read, those skipped and why, the changes it made
    train.lock           held (fcntl.flock) by the process training in the folder, with its pid

:class:`RunFolder` writes the files of the run itself (everything but the checkpoints, the models and the
logs, which the engines write through :func:`atomic_write` and :func:`suspension_env.agents.manifest.record`),
each atomically; :class:`RunLock` is its lock. This module imports nothing of the package but the manifest.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import platform
import shlex
import subprocess
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import yaml

from . import manifest

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: no lock
    fcntl = None  # type: ignore[assignment]

LOCK = "train.lock"
STATUS = "status.json"
RESUMES = "resumes.json"


@dataclass
class RunResult:
    run_dir: Path
    status: str  # "completed" or "interrupted by SIGINT/SIGTERM"
    timesteps: int
    model_path: Path
    evaluation: Any = None  # suspension_env.evaluation.Evaluation, when run
    seconds: float = 0.0
    interrupted: str | None = None  # the signal that stopped the run ("SIGINT", "SIGTERM"), None: it ran to its end


class TrainingStopped(RuntimeError):
    """A training that could not go on (its policy diverged, its folder could not be written); the message
    says what was kept and what to do."""


def temporary(path: Path) -> Path:
    """A temporary name beside ``path`` for this process only (with its pid; the suffix kept, as SB3 and NumPy
    add theirs to a name without one): two processes never write the same temporary file."""
    return path.with_name(f"{path.name}.{os.getpid()}.tmp{path.suffix}")


def atomic_write(path: Path, write: Callable[[Path], Any]) -> None:
    """``write(tmp)`` then rename ``tmp`` over ``path``: a crash leaves the previous file intact. An ``OSError``
    (a read-only folder, a full disk) removes the temporary file and is raised again naming ``path``."""
    tmp = temporary(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from exc


def say(message: str) -> None:
    """A message of the training run, on stderr."""
    print(f"train: {message}", file=sys.stderr, flush=True)


def write_json(path: Path, data: Any) -> None:
    """``data`` as JSON in ``path``, atomically."""
    atomic_write(path, lambda p: p.write_text(json.dumps(data, indent=2), encoding="utf-8"))


def versions() -> dict[str, Any]:
    """Python, the platform, the versions of the packages a run depends on, and the checkout's git commit."""
    out: dict[str, Any] = {"python": platform.python_version(), "platform": platform.platform()}
    for pkg in ("suspension-env", "numpy", "scipy", "numba", "gymnasium", "stable-baselines3", "torch", "ray"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    try:
        root = Path(__file__).resolve().parents[1]
        out["git_commit"] = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True,
                                           timeout=10).stdout.strip() or None
        dirty = subprocess.run(["git", "status", "--porcelain"], cwd=root, capture_output=True, text=True, timeout=10)
        out["git_dirty"] = bool(dirty.stdout.strip())
    except (OSError, subprocess.SubprocessError):
        out["git_commit"] = None
    return out


class RunLock:
    """The exclusive lock of a run folder (``fcntl.flock`` on its ``train.lock``, which holds the holder's pid),
    held from before the first write to the end of the training: a second process is refused naming the
    folder and the pid. The kernel drops the lock when the process ends, however it ends."""

    def __init__(self, run: Path, flag: str) -> None:
        self.run, self.flag = run, flag
        self.fd: int | None = None

    def __enter__(self) -> RunLock:
        path = self.run / LOCK
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise ValueError(f"{self.flag}: cannot write in the run folder {str(self.run)!r} ({exc.strerror}); "
                             "give a folder you can write to") from None
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "unknown"
                os.close(fd)
                raise ValueError(f"{self.flag}: the run folder {str(self.run)!r} is in use by another training "
                                 f"(pid {holder}, holding {LOCK}); wait for it to end, or give another folder") \
                    from None
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        except OSError as exc:
            os.close(fd)
            raise ValueError(f"{self.flag}: cannot write in the run folder {str(self.run)!r} ({exc.strerror}); "
                             "give a folder you can write to") from None
        self.fd = fd
        return self

    def __exit__(self, *exc: object) -> None:
        if self.fd is not None:
            os.close(self.fd)  # the file stays: removing it would let a third process lock a new file meanwhile
            self.fd = None


def read_resumes(path: Path) -> list[Any]:
    """The resumes recorded in ``path`` (none when it does not exist); ``ValueError`` naming it when it is not a
    JSON list (it is never silently replaced)."""
    if not path.exists():
        return []
    try:
        history = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        history, why = None, f"{type(exc).__name__}: {str(exc)[:120]}"
    else:
        why = f"a JSON {type(history).__name__}"
    if not isinstance(history, list):
        raise ValueError(f"--resume: {str(path)!r} is not the run's list of resumes ({why}); restore it, or move it "
                         "aside to resume with a new one")
    return history


#: what to do about an OSError of the run folder, by errno
_ADVICE = {errno.ENOSPC: "free disk space", errno.EDQUOT: "free disk space (the disk quota is reached)",
           errno.EACCES: "make {folder!r} writable", errno.EPERM: "make {folder!r} writable",
           errno.EROFS: "give a run folder on a writable file system"}


class RunFolder:
    """The folder of one training run (module docstring): its paths, its lock, and the writing of its files.

    ``writing`` turns true with :meth:`begin`, the first write of a run: from then on an interruption is
    recorded in ``status.json`` (:meth:`interrupted`) rather than leaving no trace."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.writing = False

    def __repr__(self) -> str:
        return f"RunFolder({str(self.path)!r})"

    @property
    def checkpoints(self) -> Path:
        return self.path / "checkpoints"

    @property
    def best(self) -> Path:
        return self.path / "best"

    @property
    def final(self) -> Path:
        return self.path / "final"

    @property
    def logs(self) -> Path:
        return self.path / "logs"

    @property
    def evaluation(self) -> Path:
        return self.path / "evaluation"

    def holds_a_run(self) -> bool:
        """Whether a run has written a checkpoint here."""
        return self.checkpoints.is_dir() and any(self.checkpoints.iterdir())

    def check_new(self) -> None:
        """``ValueError`` naming ``--run-dir`` when a new run cannot start here (a file, or a run already)."""
        if self.path.exists() and not self.path.is_dir():
            raise ValueError(f"--run-dir: {str(self.path)!r} exists and is not a folder; give a folder")
        if self.holds_a_run():
            raise ValueError(f"--run-dir: {str(self.path)!r} already holds a run; use --resume to continue it")

    def create(self) -> None:
        """Make the folder (``ValueError`` naming ``--run-dir`` when it cannot be made)."""
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ValueError(f"--run-dir: cannot create the run folder {str(self.path)!r} ({exc.strerror}); give a "
                             "folder you can write to") from None

    def lock(self, flag: str) -> RunLock:
        """The folder's :class:`RunLock` (a context manager); ``flag`` names the option in its errors."""
        return RunLock(self.path, flag)

    def begin(self, config: Mapping[str, Any], command: list[str], write_config: bool) -> str | None:
        """The first writes of a run or a resume: the previous ``status.json`` removed (its status returned:
        it is kept in the resume's record), ``config.yaml`` (when ``write_config``: a new run, or a resume
        that changed it), a line of ``command.txt``, ``versions.json``, and the ``logs``, ``best`` and
        ``checkpoints`` folders."""
        self.writing = True
        previous = None
        status = self.path / STATUS
        if status.exists():  # it describes the run before this resume
            with contextlib.suppress(OSError, ValueError):
                previous = json.loads(status.read_text(encoding="utf-8")).get("status")
            status.unlink()
        if write_config:
            atomic_write(self.path / "config.yaml",
                         lambda p: p.write_text(yaml.safe_dump(dict(config), sort_keys=False), encoding="utf-8"))
        with open(self.path / "command.txt", "a", encoding="utf-8") as fh:
            fh.write(shlex.join(command) + "\n")
        write_json(self.path / "versions.json", versions())
        for folder in (self.logs, self.best, self.checkpoints):
            folder.mkdir(parents=True, exist_ok=True)
        return previous

    def write_status(self, status: str, timesteps: int, seconds: float, **details: Any) -> None:
        """``status.json``: the run's status, its timesteps, its seconds and ``details``."""
        write_json(self.path / STATUS, {"status": status, "timesteps": int(timesteps), **details,
                                        "seconds": round(seconds, 1)})

    def read_resumes(self) -> list[Any]:
        return read_resumes(self.path / RESUMES)

    def record_resume(self, entry: Mapping[str, Any]) -> None:
        """Append one resume (the checkpoint it read, what it skipped, the changes it made) to ``resumes.json``
        (``ValueError`` naming it when it is not a JSON list: never silently replaced)."""
        history = self.read_resumes()
        history.append({"time": time.strftime("%Y-%m-%dT%H:%M:%S%z"), **entry})
        write_json(self.path / RESUMES, history)

    def latest_checkpoint(self) -> tuple[Path, int]:
        """The most advanced intact SB3 checkpoint (checked against the manifest when there is one)."""
        ckpt, _ = manifest.newest_intact(self.checkpoints, ())
        return ckpt.model, ckpt.timesteps

    def last_good(self) -> tuple[Path | None, int]:
        """:meth:`latest_checkpoint`, or ``(None, 0)`` when there is none."""
        try:
            return self.latest_checkpoint()
        except (ValueError, OSError):
            return None, 0

    def interrupted(self, signal_name: str, seconds: float, model_path: Path | None = None) -> RunResult:
        """Record a run stopped by ``signal_name`` in ``status.json`` (when it can be written), at its newest
        checkpoint."""
        ckpt, steps = self.last_good()
        status = f"interrupted by {signal_name}"
        with contextlib.suppress(OSError):
            self.write_status(status, steps, seconds, checkpoint=None if ckpt is None else str(ckpt))
        return RunResult(self.path, status, steps, model_path or ckpt or self.path, seconds=seconds,
                         interrupted=signal_name)

    def stopped(self, status: str, good: tuple[Path | None, int], seconds: float, **details: Any) -> None:
        """Record a run that could not go on in ``status.json``, with its last good checkpoint ``good``
        (:meth:`last_good`)."""
        self.write_status(status, good[1], seconds, last_good_checkpoint=None if good[0] is None else str(good[0]),
                          **details)

    def folder_stop(self, exc: OSError, seconds: float) -> TrainingStopped:
        """A run stopped by an ``OSError`` writing its folder (read-only, a full disk): recorded in
        ``status.json`` when that can still be written; the message names the path, what to do, and the
        checkpoint to resume."""
        run = self.path
        path = Path(exc.filename) if exc.filename else run
        folder = path.parent if path != run else run
        advice = _ADVICE.get(exc.errno or 0, "check {folder!r}").format(folder=str(folder))
        why = exc.strerror or type(exc).__name__
        good, steps = self.last_good()
        try:
            self.stopped(f"stopped: could not write {path}", (good, steps), seconds, error=why)
            recorded = ""
        except OSError:
            recorded = " (status.json could not be written either)"
        then = (f"then resume it (--resume {str(run)!r}) from {good.name} ({steps} timesteps)" if good is not None else
                "then start it again (no checkpoint had been written)")
        return TrainingStopped(f"could not write {str(path)!r} ({why}){recorded}: {advice}, {then}")
