"""The package's module-level import graph (``suspension_env`` and its subpackages) has no cycle.

Built from the source with :mod:`ast`, as ``tests/agents/test_import_graph.py`` builds the training code's: an
edge ``a -> b`` for each module-level ``import`` / ``from ... import`` in ``a`` naming a module ``b`` of the package
(relative or absolute; ``from .x import y`` names ``x.y`` when that is a module, else ``x``). Imports inside
functions are the package's lazy imports (SciPy's signal module, the app, the trainers) and ``if TYPE_CHECKING:``
blocks never run: neither is an edge. A module's import of a package that contains it is not an edge (Python
imports the package first anyway). ``suspension_env.agents`` (the top-level ``agents/`` folder) has its own test.
"""

from __future__ import annotations

import ast
from pathlib import Path

from tests.agents.test_import_graph import Edge, cycles, describe

PACKAGE_DIR = Path(__file__).resolve().parents[1] / "suspension_env"


def package_modules(root: Path) -> dict[str, Path]:
    """Dotted module name -> file, for every module under ``root`` (a package ``__init__`` named as its package)."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = (root.name, *path.relative_to(root).with_suffix("").parts)
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _runs_at_import(tree: ast.Module) -> list[ast.Import | ast.ImportFrom]:
    """The import statements that run when the module is imported: outside functions, classes' methods and
    ``if TYPE_CHECKING:`` blocks."""
    found: list[ast.Import | ast.ImportFrom] = []

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                continue
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                for orelse in child.orelse:
                    visit(ast.Module(body=[orelse], type_ignores=[]))
                continue
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                found.append(child)
            visit(child)

    visit(tree)
    return found


def import_edges(root: Path = PACKAGE_DIR) -> list[Edge]:
    mods = package_modules(root)
    edges = []
    for name, path in mods.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in _runs_at_import(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            else:
                base = node.module or ""
                if node.level:
                    up = package.split(".")
                    base = ".".join(up[: len(up) - node.level + 1] + ([node.module] if node.module else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base for a in node.names]
            for target in targets:
                while target and target not in mods:  # a name inside a module: the module
                    target = target.rpartition(".")[0]
                if target and target != name and not name.startswith(target + "."):
                    edges.append(Edge(name, target, node.lineno, True))
    return edges


def test_the_package_has_no_module_level_import_cycle():
    edges = import_edges()
    assert len(package_modules(PACKAGE_DIR)) > 100 and len(edges) > 200  # the graph sees the package
    found = cycles(edges)
    assert not found, "import cycles: " + "; ".join(describe(edges, c) for c in found)


def test_a_cycle_through_a_subpackage_is_found(tmp_path):
    root = tmp_path / "pkg"
    (root / "sub").mkdir(parents=True)
    (root / "__init__.py").write_text("")
    (root / "sub" / "__init__.py").write_text("from .b import f\n")
    (root / "a.py").write_text("from .sub import f\n\ndef g():\n    from . import late\n")
    (root / "sub" / "b.py").write_text("from typing import TYPE_CHECKING\nfrom ..a import g\n"
                                      "if TYPE_CHECKING:\n    from ..late import h\n")
    (root / "late.py").write_text("import pkg.a\n")
    edges = import_edges(root)
    assert cycles(edges) == [["pkg.a", "pkg.sub", "pkg.sub.b"]]  # late is imported in a function and for typing only
