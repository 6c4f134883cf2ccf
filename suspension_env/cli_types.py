"""Argument types for the command lines: clear messages naming what is allowed."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

from .validation import MAX_SPEED, check_real


def int_at_least(minimum: int, maximum: int | None = None, what: str = "an integer") -> Callable[[str], int]:
    """An ``argparse`` type accepting integers >= ``minimum`` (and <= ``maximum`` when given)."""
    allowed = f"{what} >= {minimum}" if maximum is None else f"{what} {minimum}-{maximum}"

    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {allowed}, got {text!r}") from None
        if n < minimum or (maximum is not None and n > maximum):
            raise argparse.ArgumentTypeError(f"must be {allowed}, got {text!r}")
        return n

    return parse


def _real(text: str, allowed: str, minimum: float, maximum: float | None = None, open_min: bool = False) -> float:
    """``text`` read as a number and checked by :func:`~suspension_env.validation.check_real`; text that is not a
    number, NaN, an infinity or a number out of bounds is an ``argparse.ArgumentTypeError`` saying ``allowed``
    (the validator's own phrase) and quoting the text as typed."""
    try:
        return check_real("the value", float(text), minimum, maximum, open_min=open_min, allowed=allowed)
    except ValueError:  # float() of text that is not a number, or check_real of a bad number
        raise argparse.ArgumentTypeError(f"must be {allowed}, got {text!r}") from None


def positive_float(unit: str) -> Callable[[str], float]:
    """An ``argparse`` type accepting finite numbers > 0 (``unit`` in the message)."""

    def parse(text: str) -> float:
        return _real(text, f"a number > 0 ({unit})", 0.0, open_min=True)

    return parse


def float_in(unit: str, maximum: float, why: str) -> Callable[[str], float]:
    """An ``argparse`` type accepting finite numbers > 0 and <= ``maximum`` (``unit`` and the reason for the
    bound, ``why``, in the message)."""

    def parse(text: str) -> float:
        return _real(text, f"a number > 0 and <= {maximum:.4g} {unit} ({why})", 0.0, maximum * (1 + 1e-12),
                     open_min=True)

    return parse


def fraction_at_most(maximum: float, what: str) -> Callable[[str], float]:
    """An ``argparse`` type accepting finite numbers in ``[0, maximum]`` (``what`` they are, in the message)."""

    def parse(text: str) -> float:
        return _real(text, f"a number in [0, {maximum:g}] ({what})", 0.0, maximum)

    return parse


def speed_kmh(text: str) -> float:
    """An ``argparse`` type for a speed in km/h: > 0 and at most :data:`~suspension_env.validation.MAX_SPEED`."""
    return float_in("km/h", MAX_SPEED * 3.6, "validation.MAX_SPEED, above any road vehicle")(text)


def _folder_problem(folder: Path, text: str) -> str | None:
    if folder.is_dir():
        return None
    what = "is not a folder" if folder.exists() else "does not exist"
    return f"the folder {str(folder)!r} of {text!r} {what}; create it first (missing folders are not created)"


def _file_problem(text: str) -> str | None:
    if not str(text).strip():
        return "must be a file path, got an empty one"
    path = Path(text)
    if path.is_dir():
        return f"must be a file path, got the folder {str(text)!r}"
    return _folder_problem(path.parent, str(text))


def _dir_problem(text: str) -> str | None:
    if not str(text).strip():
        return "must be a folder path, got an empty one"
    path = Path(text)
    if path.exists() and not path.is_dir():
        return f"{str(text)!r} exists and is not a folder; give a folder"
    return None if path.exists() else _folder_problem(path.parent, str(text))


def check_output_file(flag: str, text: str | Path) -> Path:
    """The file ``flag`` names to write, as a Path; ``ValueError`` naming ``flag`` when its folder is missing
    (a mistyped folder is an error, not a new folder) or the path is a folder."""
    problem = _file_problem(str(text))
    if problem:
        raise ValueError(f"{flag}: {problem}")
    return Path(text)


def check_output_dir(flag: str, text: str | Path) -> Path:
    """The output folder ``flag`` names, as a Path (created later if missing); ``ValueError`` naming ``flag``
    when it is a file or its parent folder is missing."""
    problem = _dir_problem(str(text))
    if problem:
        raise ValueError(f"{flag}: {problem}")
    return Path(text)


def output_file(text: str) -> Path:
    """An ``argparse`` type for a file to write: :func:`check_output_file`'s rule."""
    problem = _file_problem(text)
    if problem:
        raise argparse.ArgumentTypeError(problem)
    return Path(text)


def output_dir(text: str) -> Path:
    """An ``argparse`` type for an output folder: :func:`check_output_dir`'s rule."""
    problem = _dir_problem(text)
    if problem:
        raise argparse.ArgumentTypeError(problem)
    return Path(text)
