"""The vehicle is data: outside ``models/`` (and the reproduction of the two source documents, which are
about their own vehicles) no module names a vehicle parameter class or asks a vehicle's kind; every
consumer reads the description. Checked on the code itself (names in the syntax tree, not in comments)."""

from __future__ import annotations

import ast
from pathlib import Path

import suspension_env

PACKAGE = Path(suspension_env.__file__).parent
REPO = PACKAGE.parent
ALLOWED = {"models", "reproduction"}  # the vehicles' own home; the source documents' vehicles
CLASSES = {"QuarterCarParams", "HalfCarParams", "FullCarParams", "AxleVehicle"}
KIND_FLAGS = {"half", "is_half", "is_full", "is_quarter"}
KINDS = {"quarter_car", "half_car", "full_car"}  # a comparison with one of them is a branch on the kind


def _offences(path: Path, stores: bool = True) -> list[str]:
    """The kind branches of a file; ``stores``: also a flag-named variable assigned (``half = ...``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and node.id in CLASSES:
            out.append(f"{node.lineno}: {node.id}")
        elif isinstance(node, ast.alias) and node.name in CLASSES:
            out.append(f"{node.lineno}: import {node.name}")
        elif isinstance(node, ast.Attribute) and node.attr in KIND_FLAGS:
            out.append(f"{node.lineno}: .{node.attr}")
        elif stores and isinstance(node, ast.Name) and node.id in KIND_FLAGS and isinstance(node.ctx, ast.Store):
            out.append(f"{node.lineno}: {node.id} =")
        elif isinstance(node, ast.Compare):
            for side in (node.left, *node.comparators):
                if isinstance(side, ast.Constant) and side.value in KINDS:
                    out.append(f"{node.lineno}: == {side.value!r}")
    return out


def test_no_consumer_names_a_vehicle_class_or_asks_its_kind():
    offences = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE)
        if rel.parts[0] in ALLOWED:
            continue
        found = _offences(path)
        if found:
            offences[str(rel)] = found
    assert offences == {}


def test_agents_and_benchmarks_do_not_ask_a_vehicle_its_kind():
    """Scripts may name a vehicle variable ``half`` (benchmarks/accuracy.py's half car); no class or kind test."""
    offences = {}
    for folder in ("agents", "benchmarks"):
        for path in sorted((REPO / folder).rglob("*.py")):
            found = _offences(path, stores=False)
            if found:
                offences[str(path.relative_to(REPO))] = found
    assert offences == {}


def test_the_checker_finds_a_kind_branch(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("from x import HalfCarParams\nhalf = isinstance(p, HalfCarParams)\nif core.half: pass\n"
                   "if v.kind == 'full_car': pass\n")
    assert len(_offences(bad)) == 5
