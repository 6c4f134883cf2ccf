"""The built documentation site, shared by the build test and the browser test.

``make test`` builds the site beside the main suite (``make site-test``) and points ``SUSPENSION_ENV_SITE`` at the
build; without it the fixture builds the site into a temporary folder with ``make docs``'s command (every warning
and broken cross-reference fails it).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


@pytest.fixture(scope="session")
def built_site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The folder of the built site's HTML (``index.html`` in it)."""
    given = os.environ.get("SUSPENSION_ENV_SITE")
    if given:
        out = Path(given)
        assert (out / "index.html").is_file(), f"SUSPENSION_ENV_SITE={given}: no index.html there"
        return out
    for module in ("sphinx", "myst_parser", "furo"):
        pytest.importorskip(module, reason="the docs extra (pip install -e '.[docs]') builds the site")
    tmp = tmp_path_factory.mktemp("site")
    out = tmp / "html"
    result = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-n", "-b", "html", str(DOCS), str(out),
                             "-d", str(tmp / "doctrees")], cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-8000:]
    return out
