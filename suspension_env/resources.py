"""The data the package ships, found with :mod:`importlib.resources`: vehicle presets, env, train, sweep and
RL Zoo configs (``suspension_env/configs/<kind>/``) and the pretrained models (``suspension_env/pretrained/``).

The package folder is the one copy: the checkout's top-level ``configs`` is a symbolic link to
``suspension_env/configs``, so what users read and copy there is what an installed wheel reads.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def data_dir(*parts: str) -> Path:
    """The folder ``suspension_env/<parts...>`` of the installed package, as a filesystem path.

    The package is installed as files (a wheel or an editable install), so the resource is a real folder; an
    install that is not on a filesystem (a zip archive) is refused by name rather than read half-way."""
    node = resources.files("suspension_env").joinpath(*parts)
    path = Path(str(node))
    if not path.is_dir():
        raise FileNotFoundError(f"the package data folder {'/'.join(('suspension_env', *parts))!r} is missing from "
                                f"this install ({str(path)!r}); reinstall suspension-env from a wheel or a checkout")
    return path
