"""Argument types for the command lines: clear messages naming what is allowed."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable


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


def positive_float(unit: str) -> Callable[[str], float]:
    """An ``argparse`` type accepting finite numbers > 0 (``unit`` in the message)."""

    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number > 0 ({unit}), got {text!r}") from None
        if not math.isfinite(v) or v <= 0:
            raise argparse.ArgumentTypeError(f"must be a number > 0 ({unit}), got {text!r}")
        return v

    return parse
