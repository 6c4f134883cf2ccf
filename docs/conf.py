"""Sphinx configuration of the suspension-env documentation site (``make docs``).

The pages are MyST Markdown; the API reference is autodoc (numpydoc-style docstrings through napoleon).
The build runs with ``-W --keep-going -n``: every warning and every broken cross-reference fails it.
"""

from __future__ import annotations

import importlib
import re
import sys
from pathlib import Path

from sphinx.ext import napoleon

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the checkout's suspension_env, whatever else the environment has installed

import suspension_env  # noqa: E402

project = "suspension-env"
author = "suspension-env contributors"
copyright = "suspension-env contributors"
release = version = suspension_env.__version__

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
# docs/leaderboard/*.md are generated (benchmarks/leaderboard.py) and included by benchmark.md, and docs/measured/*.md
# by the benchmarks that measure them (each names its script) and included by the pages: not pages of their own
exclude_patterns = ["_build", "leaderboard/*.md", "measured/*.md"]

myst_enable_extensions = ["colon_fence"]
myst_heading_anchors = 3  # [text](page.md#a-heading) links, as GitHub renders them

html_theme = "furo"
html_title = f"suspension-env {release}"
html_static_path: list[str] = []

# autodoc: the docstrings are numpydoc-style; signatures carry no annotations (the docstrings say the types)
# every module documents what it defines (a re-export in its __all__ is documented where it is defined)
autodoc_default_options = {"members": True, "undoc-members": True, "show-inheritance": True, "ignore-module-all": True}
autodoc_inherit_docstrings = False  # Gymnasium's and SB3's docstrings of the methods we override are theirs
autodoc_member_order = "bysource"
autodoc_typehints = "none"
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_param = False  # "env : the environment (single or vector)": a description, not a type to link
napoleon_use_rtype = False
napoleon_use_ivar = True
napoleon_custom_sections = [("Parameters (search ranges for tuning in brackets)", "params_style"),
                            ("Parameters (the keys of ``road.events.random``)", "params_style")]

nitpicky = True
# what the site does not document: the libraries it builds on (no intersphinx: the build needs no network)
EXTERNAL = ("gymnasium", "gym", "numpy", "np", "npt", "scipy", "stable_baselines3", "sb3_contrib", "torch", "ray",
            "optuna", "dash", "plotly", "matplotlib", "waitress", "yaml", "numba", "osqp", "rl_zoo3", "moviepy",
            "tensorboard", "pandas", "typing", "collections", "abc", "enum", "dataclasses", "pathlib", "os",
            "argparse", "concurrent", "threading", "multiprocessing", "io", "json", "datetime", "logging", "tqdm",
            "importlib", "functools", "contextlib", "subprocess", "signal", "tempfile", "shutil", "hashlib")
nitpick_ignore_regex = [
    (r"py:.*", rf"({'|'.join(EXTERNAL)})(\..*)?"),
    (r"py:.*", r"(.*\.)?_[^.]*"),  # private names (a base class in "Bases:", a helper a docstring names)
    (r"py:.*", r".*\s.*"),  # not a Python name: prose napoleon read as a type (a paragraph after "Raises")
]
# numpydoc's type words that are not classes
nitpick_ignore = [("py:class", word) for word in ("array_like", "array-like", "optional", "mapping", "sequence",
                                                   "callable", "ndarray", "iterable", "path-like", "scalar")]
# Gymnasium's attributes of the envs (gymnasium.Env's, documented there)
nitpick_ignore += [("py:attr", name) for name in ("observation_space", "action_space", "np_random", "np_random_seed",
                                                  "metadata", "render_mode", "spec")]


# --- Gymnasium-style env docstrings --------------------------------------------------------------------------
# The env classes' docstrings are written as Gymnasium's are (Markdown "## Section" headings and pipe tables
# around reST inline markup); autodoc reads reST, so those two constructs are turned into a rubric and a
# list-table before the docstring is parsed.

_HEADING = re.compile(r"^(\s*)##\s+(.+?)\s*$")
_TABLE_ROW = re.compile(r"^\s*\|.*\|\s*$")
_SEPARATOR = re.compile(r"^\s*\|[\s|:-]+\|\s*$")


def _cells(row: str) -> list[str]:
    cells = [c.strip() for c in row.strip().strip("|").split("|")]
    # an empty cell, and a cell that reST would read as a bullet ("- ", "+ preview"), are escaped
    return [("\\" + c) if re.match(r"[-+*](\s|$)", c) else (c or "\\") for c in cells]


def _markdown_to_rst(lines: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        m = _HEADING.match(line)
        if m:
            out += [f"{m.group(1)}.. rubric:: {m.group(2)}", ""]
            i += 1
            continue
        if _TABLE_ROW.match(line) and i + 1 < len(lines) and _SEPARATOR.match(lines[i + 1]):
            rows = [_cells(line)]
            i += 2
            while i < len(lines) and _TABLE_ROW.match(lines[i]):
                rows.append(_cells(lines[i]))
                i += 1
            width = max(len(r) for r in rows)
            out += [".. list-table::", "   :header-rows: 1", ""]
            for row in rows:
                row = row + ["\\"] * (width - len(row))
                out.append(f"   * - {row[0]}")
                out += [f"     - {cell}" for cell in row[1:]]
            out.append("")
            continue
        out.append(line)
        i += 1
    return out


def _gymnasium_docstrings(app, what, name, obj, options, lines: list[str]) -> None:
    if any(_HEADING.match(line) for line in lines):
        lines[:] = _markdown_to_rst(lines)


# --- package-level names ---------------------------------------------------------------------------------------
# Each object is documented once, in the module that defines it; the docstrings also name it where users import
# it from (``suspension_env.roads.Road``, ``suspension_env.analysis.simulate``). Such a reference resolves to the
# object's own entry.


_MISSING, _DECLARED = object(), object()


def _lookup(target: str):
    """The object a dotted name imports as (``_MISSING`` if none; ``_DECLARED`` for an attribute a class declares
    without a class-level value, a dataclass field set in ``__init__``)."""
    parts = target.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for attr in parts[cut:]:
            if hasattr(obj, attr):
                obj = getattr(obj, attr)
            elif isinstance(obj, type) and any(attr in getattr(c, "__annotations__", {}) for c in obj.__mro__):
                return _DECLARED
            else:
                return _MISSING
        return obj
    return _MISSING


def _entries(domain, obj, target: str) -> list[str]:
    """The documented names of ``obj``: its module and qualified name, or (a constant) the entries of that
    last name that are the same object."""
    module, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
    if isinstance(module, str) and isinstance(qualname, str):
        return [f"{module}.{qualname}"]
    last = target.rsplit(".", 1)[-1]
    return [name for name in domain.objects if name.endswith("." + last) and _lookup(name) is obj]


def _missing_reference(app, env, node, contnode):
    """Resolve what the Python domain does not find by the name as written:

    - a name the docstring's module imports (``Stepper`` in ``suspension_env.envs.core``), one of a package above
      it (``QuarterCarEnv`` in ``suspension_env.envs.base``) or one a package exports
      (``suspension_env.roads.Road``): the entry of the module that defines it;
    - a member named alone in its module's docstring (``evaluate_candidates``): its one entry in that module;
    - a name that exists but has no entry (a constant without a docstring, a TypeVar): its text, unlinked.

    What is left is a name that does not exist (a typo, a renamed object) and fails the build.
    """
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    module, cls = node.get("py:module"), node.get("py:class")
    candidates = [target] if target.startswith("suspension_env.") else []
    if target.startswith("agents."):  # the training pipeline's folder name: it installs as suspension_env.agents
        candidates = [f"suspension_env.{target}"]
    if module:
        scopes = [f"{module}.{cls}"] if cls else []
        parts = module.split(".")
        scopes += [".".join(parts[:n]) for n in range(len(parts), 0, -1)]
        candidates += [f"{scope}.{target}" for scope in scopes]
    domain = env.get_domain("py")
    exists = False
    for candidate in candidates:
        obj = _lookup(candidate)
        if obj is _MISSING:
            continue
        exists = True
        for name in [] if obj is _DECLARED else _entries(domain, obj, candidate):
            if name == target:
                continue
            xref = node.deepcopy()
            xref["reftarget"] = name
            found = domain.resolve_xref(env, node["refdoc"], app.builder, node["reftype"], name, xref, contnode)
            if found is not None:
                return found
    if module:
        members = [name for name in domain.objects if name.startswith(module + ".") and name.endswith("." + target)]
        if len(members) == 1:
            xref = node.deepcopy()
            xref["reftarget"] = members[0]
            found = domain.resolve_xref(env, node["refdoc"], app.builder, node["reftype"], members[0], xref, contnode)
            if found is not None:
                return found
    return contnode if exists else None


# --- numpydoc sections whose entries are "name : description" ---------------------------------------------------
# Many docstrings put the description where numpydoc puts the type (``speed : forward speed, m/s``; the types are
# in the signatures). Napoleon would render that text as a type and link its words; such an entry becomes
# ``name`` with the text as its description. An entry whose text is a type (``fs : float``,
# ``rng : numpy.random.Generator``, ``workers : int, optional``) stays as it is.

_FIELD_SECTIONS = {"parameters", "other parameters", "attributes", "returns", "yields", "receives",
                   *(name.lower() for name, _ in napoleon_custom_sections)}
_TYPE_WORDS = {"str", "int", "float", "bool", "complex", "bytes", "None", "object", "array_like", "array-like",
               "ndarray", "array", "optional", "mapping", "sequence", "callable", "list", "tuple", "dict", "set",
               "iterable", "scalar", "path-like"}
_ENTRY = re.compile(r"^(?P<names>[*\w][\w, *]*?) : (?P<text>.+)$")
_NAME = re.compile(r"^[A-Za-z_][\w.]*(\[.*\])?$")


def _is_type(text: str) -> bool:
    tokens = [t.strip() for t in re.split(r",| or | of ", text)]
    for token in tokens:
        if token in _TYPE_WORDS or (token.startswith("{") and token.endswith("}")):
            continue
        if token.startswith("``") and token.endswith("``"):
            continue
        if _NAME.match(token) and ("." in token or token[0].isupper()):
            continue
        return False
    return True


def _plain(text: str) -> str:
    """``text`` with its asterisks outside ``literals`` escaped (a type read as prose: ``*batch_shape``)."""
    parts = re.split(r"(``.*?``)", text)
    return "".join(p if p.startswith("``") else p.replace("*", r"\*") for p in parts)


def _numpydoc_descriptions(lines: list[str]) -> None:
    out: list[str] = []
    section = None
    for i, line in enumerate(lines):
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        prev = lines[i - 1] if i else ""
        if line.strip() and re.fullmatch(r"\s*-{3,}\s*", nxt):
            section = line.strip().lower()
        elif (section in _FIELD_SECTIONS | {"raises"} and line[:1].strip() and not prev.strip()
              and not (_ENTRY.match(line) or re.fullmatch(r"[*\w.]+(, [*\w.]+)*", line.strip()))):
            # a paragraph after the entries (napoleon would read it as one more entry): a Notes section of its own
            out += ["Notes", "-----", line]
            section = "notes"
            continue
        elif section in _FIELD_SECTIONS and (m := _ENTRY.match(line)):
            # several names: "muf, mur" (Sphinx reads ":ivar muf, mur:" as the type "muf," of "mur")
            names = m["names"].replace(", ", ",") if section == "attributes" else m["names"]
            if _is_type(m["text"]):
                out.append(f"{names} : {m['text']}")
            else:
                out += [names, "    " + _plain(m["text"])]
            continue
        elif section in _FIELD_SECTIONS and (m := re.fullmatch(r"([*\w][\w, *]*)", line)) and section == "attributes":
            out.append(m[1].replace(", ", ","))
            continue
        out.append(line)
    lines[:] = out


# |x| in prose (absolute values: ``|xs/xr|``, ``|lambda|``) is reST's substitution syntax; no docstring defines a
# substitution, so every such pair of bars outside literals and tables is text
_BARS = re.compile(r"(?<![\w|`\\])\|(?=[^\s|])([^|`\n]*?[^\s|\\])\|(?![\w|])")


def _absolute_values(lines: list[str]) -> None:
    for i, line in enumerate(lines):
        if re.match(r"\s*\|(\s|.*\|\s*$)", line):  # a line block or a table row
            continue
        parts = re.split(r"(``.*?``|:\w+:`[^`]*`)", line)
        lines[i] = "".join(p if p.startswith(("``", ":")) else _BARS.sub(r"\|\1\|", p) for p in parts)


def _napoleon(app, what, name, obj, options, lines: list[str]) -> None:
    # Attribute, data and property docstrings here are prose: napoleon would read "text: more text" on their
    # first line as Google's "type: description"
    _absolute_values(lines)
    if what in {"attribute", "data", "property"}:
        return
    _numpydoc_descriptions(lines)
    napoleon._process_docstring(app, what, name, obj, options, lines)


def setup(app):
    for listener in list(app.events.listeners["autodoc-process-docstring"]):
        if listener.handler is napoleon._process_docstring:
            app.disconnect(listener.id)
    app.connect("autodoc-process-docstring", _gymnasium_docstrings, priority=400)
    app.connect("autodoc-process-docstring", _napoleon)
    app.connect("missing-reference", _missing_reference)
    return {"parallel_read_safe": True}


