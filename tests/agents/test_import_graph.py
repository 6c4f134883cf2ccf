"""The import graph of the training code (``agents/``, installed as ``suspension_env.agents``) has no cycle.

The graph is built from the source with :mod:`ast`, not by importing it: an edge ``a -> b`` for every
``import``/``from ... import`` in ``a`` that names a module ``b`` of the package (relative imports, and
absolute ones through ``suspension_env.agents`` or the old top-level ``agents``). Imports at module level
(run when ``a`` is imported, including those under ``try``/``if``) and imports inside functions (run when the
function is called) are counted apart: the module-level graph must be acyclic, and so must the graph of
both, so that no module needs a function-level import to hide a cycle. The implicit import of the package's
``__init__`` by each of its modules is not an edge.
"""

from __future__ import annotations

import ast
import importlib
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

AGENTS_DIR = Path(__file__).resolve().parents[2] / "agents"
PACKAGE = "suspension_env.agents"
#: the absolute names a module of the package may be imported by (the old top-level name, to catch its return)
ROOTS = (PACKAGE, "agents")


@dataclass(frozen=True)
class Edge:
    source: str
    target: str
    line: int
    module_level: bool


def modules(folder: Path = AGENTS_DIR) -> dict[str, Path]:
    """The package's modules by their name inside the package (``__init__`` for the package itself)."""
    return {p.stem: p for p in sorted(folder.glob("*.py"))}


def _function_nodes(tree: ast.AST) -> set[int]:
    """The ids of the import nodes inside a function (or lambda) body."""
    inside: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            inside.update(id(n) for n in ast.walk(node) if isinstance(n, (ast.Import, ast.ImportFrom)))
    return inside


def _targets(node: ast.Import | ast.ImportFrom, known: set[str]) -> list[str]:
    """The package's modules an import statement names."""
    names: list[str] = []
    if isinstance(node, ast.Import):
        dotted = [alias.name for alias in node.names]
    elif node.level == 1:  # from . import x / from .x import y
        if node.module is None:
            return [alias.name for alias in node.names if alias.name in known]
        dotted = [f"{PACKAGE}.{node.module}"]
    elif node.level == 0 and node.module is not None:
        dotted = [node.module] + [f"{node.module}.{alias.name}" for alias in node.names]
    else:  # a relative import above the package: not the package's
        return []
    for name in dotted:
        for root in ROOTS:
            if name.startswith(root + "."):
                first = name[len(root) + 1:].split(".")[0]
                if first in known:
                    names.append(first)
            elif name == root:
                names.append("__init__")
    return sorted(set(names))


def import_edges(folder: Path = AGENTS_DIR) -> list[Edge]:
    """Every import edge between the package's modules, module-level or inside a function."""
    found = modules(folder)
    known = set(found)
    edges = []
    for name, path in found.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        in_function = _function_nodes(tree)
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                for target in _targets(node, known):
                    if target != name:
                        edges.append(Edge(name, target, node.lineno, id(node) not in in_function))
    return edges


def cycles(edges: list[Edge]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted: every import cycle."""
    graph: dict[str, set[str]] = {}
    for e in edges:
        graph.setdefault(e.source, set()).add(e.target)
        graph.setdefault(e.target, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


def describe(edges: list[Edge], component: list[str]) -> str:
    inside = [e for e in edges if e.source in component and e.target in component]
    return ", ".join(f"{e.source}:{e.line} -> {e.target} ({'module' if e.module_level else 'function'})"
                     for e in sorted(inside, key=lambda e: (e.source, e.line)))


def test_the_graph_sees_the_package():
    edges = import_edges()
    assert len(modules()) > 15
    assert any(e.module_level for e in edges) and any(not e.module_level for e in edges)
    print(f"agents/: {len(modules())} modules, {sum(e.module_level for e in edges)} module-level and "
          f"{sum(not e.module_level for e in edges)} function-level import edges")


def test_the_module_level_imports_have_no_cycle():
    edges = [e for e in import_edges() if e.module_level]
    found = cycles(edges)
    assert not found, "module-level import cycles: " + " | ".join(describe(edges, c) for c in found)


def test_the_imports_have_no_cycle_with_the_function_level_ones():
    edges = import_edges()
    found = cycles(edges)
    assert not found, "import cycles (module and function level): " + " | ".join(describe(edges, c) for c in found)


def test_the_check_finds_a_cycle(tmp_path):
    """The checker itself: a three-module cycle through a relative, an absolute and a function-level import."""
    (tmp_path / "__init__.py").write_text("")
    (tmp_path / "a.py").write_text("from .b import x\n")
    (tmp_path / "b.py").write_text("from suspension_env.agents import c\nx = 1\n")
    (tmp_path / "c.py").write_text("def f():\n    from .a import x\n    return x\n")
    edges = import_edges(tmp_path)
    assert cycles(edges) == [["a", "b", "c"]]
    assert cycles([e for e in edges if e.module_level]) == []


def test_no_module_of_the_package_is_imported_as_top_level_agents():
    """Every module imports as ``suspension_env.agents.<name>`` and nothing makes a second, top-level ``agents``
    copy of it (its ``__init__`` refuses that name)."""
    for name in modules():
        if name != "__init__":
            importlib.import_module(f"{PACKAGE}.{name}")
    assert sorted(m for m in sys.modules if m == "agents" or m.startswith("agents.")) == []
    assert Path(sys.modules[PACKAGE].__file__).resolve().parent == AGENTS_DIR
    with pytest.raises(ImportError, match="suspension_env.agents"):
        importlib.import_module("agents")
    sys.modules.pop("agents", None)
