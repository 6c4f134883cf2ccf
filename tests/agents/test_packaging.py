"""The wheel's package list (pyproject's ``[tool.setuptools]``): every package of the checkout, the training
pipeline under the package, no top-level ``agents``.

``agents/`` installs as ``suspension_env.agents`` through ``package-dir``; setuptools' ``find`` cannot discover
a package mapped so, so pyproject lists the packages, and this test keeps the list whole (a new subpackage, or
a new data folder, missing from it would be missing from the wheel). ``tests/installed`` checks the wheel.
"""

from __future__ import annotations

from pathlib import Path

import pytest

tomllib = pytest.importorskip("tomllib")  # Python 3.11+
ROOT = Path(__file__).resolve().parents[2]


def setuptools_config() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]


def checkout_packages() -> set[str]:
    """Every folder of suspension_env/ (packages and data folders) and the mapped suspension_env.agents."""
    folders = [ROOT / "suspension_env", *(p for p in (ROOT / "suspension_env").rglob("*")
                                           if p.is_dir() and "__pycache__" not in p.parts)]
    return {".".join(p.relative_to(ROOT).parts) for p in folders} | {"suspension_env.agents"}


def test_the_packages_are_every_package_of_the_checkout():
    listed = setuptools_config()["packages"]
    assert len(listed) == len(set(listed)), "a package is listed twice"
    assert set(listed) == checkout_packages()


def test_agents_installs_under_the_package_and_claims_no_top_level_name():
    config = setuptools_config()
    assert config["package-dir"] == {"suspension_env.agents": "agents"}
    assert (ROOT / config["package-dir"]["suspension_env.agents"] / "__init__.py").is_file()
    assert all(p == "suspension_env" or p.startswith("suspension_env.") for p in config["packages"])
    assert "find" not in config.get("packages", {})
