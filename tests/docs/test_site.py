"""The documentation site (``make docs``: Sphinx, MyST, furo) and the README as its landing page (issue 26)."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
README = ROOT / "README.md"
ENV_IDS = ("suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0", "suspension_env/FullCar-v0")

# [text](target) and ![alt](target), the target up to a space (a title) or the closing parenthesis
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")


def _requires_sphinx() -> None:
    for module in ("sphinx", "myst_parser", "furo"):
        pytest.importorskip(module, reason="the docs extra (pip install -e '.[docs]') builds the site")


def _conf():
    """docs/conf.py as a module (its docstring helpers are tested without a build)."""
    _requires_sphinx()
    spec = importlib.util.spec_from_file_location("suspension_env_docs_conf", DOCS / "conf.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _relative_links(text: str) -> list[str]:
    code_free = re.sub(r"```.*?```", "", text, flags=re.S)  # links inside code blocks are not links
    code_free = re.sub(r"`[^`\n]*`", "", code_free)
    return [t for t in LINK.findall(code_free) if not re.match(r"[a-z][a-z0-9+.-]*:", t) and not t.startswith("#")]


def test_readme_is_a_landing_page_of_at_most_200_lines():
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 200, f"README.md has {len(lines)} lines; its long sections belong in docs/"


def test_every_relative_link_in_the_readme_is_a_file_of_the_repository():
    links = _relative_links(README.read_text(encoding="utf-8"))
    assert len(links) >= 10, links  # the docs pages, the pictures
    missing = [t for t in links if not (ROOT / t.split("#", 1)[0]).is_file()]
    assert not missing, f"README.md links to files that do not exist: {missing}"


def test_the_link_check_reads_links_and_skips_code_and_urls():
    text = ("[a](docs/a.md) ![b](docs/b.png) [c](https://x.org/y.md) [d](#anchor) [e](docs/e.md#part) `[f](g.md)`\n"
            "```\n[h](i.md)\n```\n")
    assert _relative_links(text) == ["docs/a.md", "docs/b.png", "docs/e.md#part"]


def test_the_api_reference_documents_every_public_module():
    documented = set()
    for page in (DOCS / "api").glob("*.rst"):
        documented |= set(re.findall(r"^\.\. automodule:: (\S+)", page.read_text(encoding="utf-8"), flags=re.M))
    public = set()
    for folder, package in (("suspension_env", "suspension_env"), ("agents", "suspension_env.agents")):
        for path in (ROOT / folder).rglob("*.py"):  # agents/ installs as suspension_env.agents (package-dir)
            parts = (package, *path.relative_to(ROOT / folder).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            if any(part.startswith("_") for part in parts):
                continue
            public.add(".".join(parts))
    assert not public - documented, f"modules missing from docs/api/*.rst: {sorted(public - documented)}"
    assert not documented - public, f"docs/api/*.rst names modules that do not exist: {sorted(documented - public)}"


def test_gymnasium_style_docstrings_become_rubrics_and_tables():
    conf = _conf()
    lines = ["## Observation Space", "", "| mode | index | unit |", "|------|-------|------|", "| sensors | 0 | - |",
             "| + preview | ... | m |", "", "text"]
    conf._gymnasium_docstrings(None, "class", "X", None, None, lines)
    assert lines[0] == ".. rubric:: Observation Space"
    assert ".. list-table::" in lines and "   * - sensors" in lines and "     - \\-" in lines
    assert "   * - \\+ preview" in lines and lines[-1] == "text"


def test_descriptions_in_the_type_slot_become_descriptions():
    conf = _conf()
    lines = ["Parameters", "----------", "speed : forward speed, m/s (> 0)", "fs : float", "    Sampling frequency.",
             "workers : int, optional", "", "Attributes", "----------", "muf, mur : unsprung masses, kg", "",
             "The corners are, in order, front_left, front_right."]
    conf._numpydoc_descriptions(lines)
    assert lines[2:4] == ["speed", "    forward speed, m/s (> 0)"]
    assert "fs : float" in lines and "workers : int, optional" in lines
    assert lines[lines.index("muf,mur") + 1] == "    unsprung masses, kg"
    assert lines[-3:] == ["Notes", "-----", "The corners are, in order, front_left, front_right."]


def test_absolute_value_bars_are_text_not_substitutions():
    conf = _conf()
    lines = ["|xs/xr| and |xu/xr| against frequency", "gamma^2 = |G_LR|^2 / (G_LL G_RR)", "| a | b |",
             "``|x|`` stays"]
    conf._absolute_values(lines)
    assert lines == ["\\|xs/xr\\| and \\|xu/xr\\| against frequency", "gamma^2 = \\|G_LR\\|^2 / (G_LL G_RR)",
                     "| a | b |", "``|x|`` stays"]


@pytest.mark.extended
def test_the_site_builds_without_a_warning(built_site):
    """``make docs``'s build (``sphinx-build -W --keep-going -n -b html docs ...``, tests/docs/conftest.py): every
    warning and every broken cross-reference fails it. A clean build took 54-105 s on this machine (2 cores shared
    with other work; some 11 s of it import the modules autodoc documents), hence extended: ``make test`` builds the
    site beside the main suite and runs this test on that build (``make site-test``); ``make test-extended`` builds it
    here."""
    out = built_site
    index, envs = out / "index.html", out / "envs.html"
    assert index.is_file() and envs.is_file()
    index_html, envs_html = index.read_text(encoding="utf-8"), envs.read_text(encoding="utf-8")
    for env_id in ENV_IDS:
        assert env_id in index_html and env_id in envs_html, env_id
    for cls in ("quarter_car.QuarterCarEnv", "half_car.HalfCarEnv", "full_car.FullCarEnv"):
        assert f'id="suspension_env.envs.{cls}"' in envs_html, cls  # the env's docstring, from autodoc
    assert "Observation Space" in envs_html
    for page in ("getting_started", "benchmark", "vehicles", "controllers", "training", "ray_cluster", "reproduction",
                 "physics", "performance", "changelog", "api/index", "api/suspension_env.envs"):
        assert (out / f"{page}.html").is_file(), page
    # the generated leaderboard is included, not retyped
    assert "quarter_severe-v1" in (out / "benchmark.html").read_text(encoding="utf-8")


def test_the_api_reference_layout_names_every_subpackage():
    """docs/api/index.md's layout block against the tree: every folder of ``suspension_env/`` that is a package or
    holds package data is named in it."""
    text = (DOCS / "api" / "index.md").read_text(encoding="utf-8")
    layout = re.search(r"## Layout\n\n```\n(.*?)```", text, flags=re.S)
    assert layout is not None, "docs/api/index.md has no layout block"
    named = set(re.findall(r"^\s+([a-z_0-9]+)/", layout.group(1), flags=re.M))
    folders = {p.name for p in (ROOT / "suspension_env").iterdir() if p.is_dir() and not p.name.startswith(("_", "."))}
    assert folders, "suspension_env/ has no folder"
    assert not folders - named, f"docs/api/index.md's layout lacks {sorted(folders - named)}"
