"""Lazy package attributes (PEP 562): a package's public names and submodules load on first use.

``import suspension_env`` registers the envs and must stay cheap (issue 26: at most twice ``import gymnasium``),
so the packages on that path import nothing heavy (SciPy's signal module, Numba, the env classes) until a name
is used. :func:`attach` gives a package the module-level ``__getattr__`` and ``__dir__`` that do it, the way
Scientific Python's SPEC 1 (``lazy_loader``) does: the package writes its imports once, as usual, under
``if TYPE_CHECKING:`` (type checkers and linters read them there), and :func:`attach` reads the same statements
from the package's source when a name is first asked for.
"""

from __future__ import annotations

import ast
import importlib
import sys
from collections.abc import Callable
from functools import cache
from typing import Any


@cache
def _exports(package: str) -> dict[str, tuple[str, str]]:
    """{name: (submodule, its name there)} of the ``from .submodule import name [as alias]`` statements under
    the package's ``if TYPE_CHECKING:``."""
    source = sys.modules[package].__file__
    assert source is not None
    with open(source, encoding="utf-8") as f:
        tree = ast.parse(f.read(), source)
    module_of: dict[str, tuple[str, str]] = {}
    for node in tree.body:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            for stmt in node.body:
                if isinstance(stmt, ast.ImportFrom) and stmt.level == 1 and stmt.module:
                    module_of.update({a.asname or a.name: (stmt.module, a.name) for a in stmt.names})
    return module_of


def attach(package: str) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package``: each name that the package imports under
    ``if TYPE_CHECKING:`` (``from .submodule import name``) is imported from its submodule when first read, and
    any other name that is a submodule of the package is imported as one. A name that is neither raises
    :class:`AttributeError`; a submodule that fails to import (a missing optional dependency) raises its own
    error. A loaded name is stored in the package, so it is loaded once."""

    def __getattr__(name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        source = _exports(package).get(name)
        if source is not None:
            value = getattr(importlib.import_module(f"{package}.{source[0]}"), source[1])
        else:
            try:
                value = importlib.import_module(f"{package}.{name}")
            except ModuleNotFoundError as error:
                if error.name != f"{package}.{name}":
                    raise  # the submodule exists and needs what is missing
                raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(_exports(package)))

    return __getattr__, __dir__
