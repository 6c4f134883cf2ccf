"""suspension_env/jit.py: :func:`~suspension_env.jit.view`, the compiled code's views of a packed buffer, are the
views NumPy's ``reshape`` makes of the same slice (same elements, writes reach the buffer), in compiled code and in
plain Python, and one past the buffer's end is refused. :func:`~suspension_env.jit.prefetch`, a cache hint, changes
no value (compiled or not), and an index of the wrong length is refused when the call is compiled."""

from __future__ import annotations

import ast
import hashlib
from pathlib import Path

import numpy as np
import pytest
from numba import njit
from numba.core.errors import TypingError

import suspension_env
from suspension_env.jit import prefetch, view


@njit
def _compiled(buf, start, a, b, c):  # type: ignore[no-untyped-def]
    v2, v3 = view(buf, start, (a, b * c)), view(buf, start, (a, b, c))
    v3[a - 1, b - 1, c - 1] = -1.0  # the last element, through the view
    return v2.copy(), v3.copy(), view(buf, start, (a * b * c,)).sum()


@pytest.mark.parametrize(("start", "shape"), [(0, (2, 3, 4)), (7, (1, 5, 2)), (3, (4, 1, 1))])
def test_a_view_is_reshape_of_the_slice(start, shape):
    buf = np.arange(40.0)
    want = buf.copy()
    size = int(np.prod(shape))
    want[start + size - 1] = -1.0
    v2, v3, total = _compiled(buf, start, *shape)
    np.testing.assert_array_equal(buf, want)  # the write reached the buffer, nothing else changed
    np.testing.assert_array_equal(v3, want[start : start + size].reshape(shape))
    np.testing.assert_array_equal(v2, want[start : start + size].reshape(shape[0], -1))
    assert total == want[start : start + size].sum()
    np.testing.assert_array_equal(view(want, start, shape), want[start : start + size].reshape(shape))  # Python


def test_a_view_past_the_end_is_refused():
    with pytest.raises(IndexError, match="past the end"):
        _compiled(np.zeros(10), 5, 2, 3, 1)
    with pytest.raises(ValueError):
        view(np.zeros(10), 5, (2, 3))


@njit
def _hinted_sum(arr3, arr1):  # type: ignore[no-untyped-def]
    total = 0.0
    for i in range(arr3.shape[0]):
        for j in range(arr3.shape[1]):
            prefetch(arr3, (i, j, 0))
            prefetch(arr1, (j,))
            for c in range(arr3.shape[2]):
                total += arr3[i, j, c] * arr1[j]
    return total


@njit
def _wrong_rank(arr3):  # type: ignore[no-untyped-def]
    prefetch(arr3, (0, 0))


def test_a_prefetch_changes_no_value():
    arr3, arr1 = np.arange(60.0).reshape(3, 4, 5), np.linspace(-1.0, 2.0, 4)
    before3, before1 = arr3.copy(), arr1.copy()
    want = float((arr3 * arr1[None, :, None]).sum())  # NumPy's, in another order: to rounding
    assert _hinted_sum(arr3, arr1) == pytest.approx(want, rel=1e-15)
    np.testing.assert_array_equal(arr3, before3)
    np.testing.assert_array_equal(arr1, before1)
    assert prefetch(arr3, (2, 3, 4)) is None  # plain Python: nothing


def test_a_prefetch_index_must_name_every_axis():
    with pytest.raises(TypingError):
        _wrong_rank(np.zeros((2, 2, 2)))


# --- every compiled module names the files its compiled code inlines (Numba's cache keys on its own file) ---

PACKAGE = Path(suspension_env.__file__).resolve().parent
JIT_MODULE = "suspension_env.jit"


def _digest(path: Path) -> str:
    """The first 16 hex digits of the SHA-256 of the file's bytes, line ends as ``\\n`` (jit.py's docstring)."""
    return hashlib.sha256(path.read_bytes().replace(b"\r\n", b"\n")).hexdigest()[:16]


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _module_file(name: str) -> Path | None:
    base = PACKAGE.parent.joinpath(*name.split("."))
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _imported(path: Path, tree: ast.Module) -> dict[str, Path]:
    """The names a module imports from the package's own modules, each with the file it comes from (the
    module itself where the name is a submodule)."""
    package = _module_name(path) if path.name == "__init__.py" else _module_name(path).rpartition(".")[0]
    out: dict[str, Path] = {}
    for node in tree.body:  # module level only: the compiled functions' globals
        if not isinstance(node, ast.ImportFrom):
            continue
        base = node.module or ""
        if node.level:
            anchor = package.split(".")[: len(package.split(".")) - (node.level - 1)]
            base = ".".join([*anchor, *([base] if base else [])])
        if not base.startswith("suspension_env"):
            continue
        for alias in node.names:
            source = _module_file(f"{base}.{alias.name}") or _module_file(base)
            if source is not None:
                out[alias.asname or alias.name] = source
    return out


def _compiled_deps() -> dict[Path, dict[str, str]]:
    """Every module that compiles with ``suspension_env.jit.jit``: the files (package-relative, ``/``) whose
    names its compiled functions use (the decorator included), each with its digest now."""
    jit_file = _module_file(JIT_MODULE)
    found: dict[Path, dict[str, str]] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        if path == jit_file:
            continue
        tree = ast.parse(path.read_text())
        names = _imported(path, tree)
        decorators = {n for n, f in names.items() if f == jit_file and n in ("jit", "_jit")}
        if not decorators:
            continue
        used: set[Path] = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef) and any(
                    isinstance(d, ast.Call) and isinstance(d.func, ast.Name) and d.func.id in decorators
                    for d in node.decorator_list):
                used |= {names[n.id] for n in ast.walk(node) if isinstance(n, ast.Name) and n.id in names}
        if used:
            found[path] = {p.relative_to(PACKAGE).as_posix(): _digest(p) for p in sorted(used)}
    return found


def test_the_compiled_modules_are_found():
    """The scan finds the package's compiled modules and what they inline (the imports read by hand)."""
    deps = {p.relative_to(PACKAGE).as_posix(): sorted(d) for p, d in _compiled_deps().items()}
    assert deps["envs/kernels.py"] == ["jit.py"]  # _jit, prefetch, view
    assert deps["envs/outputs.py"] == ["jit.py", "models/exact.py"]  # jit; state_force, tire_force, ...
    assert deps["models/exact.py"] == ["jit.py"]
    assert {"roads/interpolation.py", "roads/iso8608.py"} <= set(deps)


def test_every_compiled_module_names_what_it_inlines():
    """A file that a compiled module's cached code inlines changed: the module must change with it (its
    ``_COMPILED_WITH`` digests), or Numba's on-disk cache would keep the old code."""
    stale = {}
    for path, want in _compiled_deps().items():
        tree = ast.parse(path.read_text())
        got = next((ast.literal_eval(node.value) for node in tree.body if isinstance(node, ast.Assign)
                    and any(isinstance(t, ast.Name) and t.id == "_COMPILED_WITH" for t in node.targets)), None)
        if got != want:
            stale[path.relative_to(PACKAGE).as_posix()] = want
    assert not stale, "".join(f"\n{p}: _COMPILED_WITH = {w!r}" for p, w in stale.items())
