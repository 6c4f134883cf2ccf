"""The optional extras of the package and the one check that names a missing one.

A command or function that needs an extra calls :func:`require_extra` before importing it, so a user without
it is told which extra to install (``pip install "suspension-env[train]"``) instead of meeting a
``ModuleNotFoundError`` from deep inside; the CLI prints the message and exits 2.
"""

from __future__ import annotations

import importlib.util

#: the modules each extra of ``pyproject.toml`` brings (what :func:`require_extra` looks for)
EXTRAS: dict[str, tuple[str, ...]] = {
    "train": ("stable_baselines3", "sb3_contrib", "torch"),
    "app": ("dash", "plotly", "waitress"),
    "video": ("moviepy",),
    "ray": ("ray", "optuna"),
    "tune": ("optuna",),
    "zoo": ("rl_zoo3",),
}


class MissingExtra(ImportError):
    """An optional extra that a command needs is not installed; the message names it and how to install it."""


def install_hint(extra: str) -> str:
    """``pip install "suspension-env[<extra>]"``."""
    return f'pip install "suspension-env[{extra}]"'


def missing_modules(extra: str) -> list[str]:
    """The modules of ``extra`` that cannot be imported here."""
    if extra not in EXTRAS:
        raise ValueError(f"unknown extra {extra!r}; the extras are {sorted(EXTRAS)}")
    return [m for m in EXTRAS[extra] if importlib.util.find_spec(m) is None]


def require_extra(what: str, *extras: str) -> None:
    """Raise :class:`MissingExtra` naming ``what`` needs, the first of ``extras`` that is missing and the command
    that installs it."""
    for extra in extras:
        missing = missing_modules(extra)
        if missing:
            raise MissingExtra(f"{what} needs the {extra} extra: {install_hint(extra)} "
                               f"(not installed: {', '.join(missing)})")
