"""The built documentation site in headless Chromium (Debian's package, driven by Playwright), as a reader uses it.

The site is served over HTTP from this process (Sphinx's search loads its index with JavaScript); the search
page finds the env, each env's section shows its observation table, whose sensor rows index every channel of
the env's own observation space, and every picture of the pages that have them loads. The site comes from the
``built_site`` fixture (tests/docs/conftest.py): ``make test`` builds it beside the main suite and runs this
module on that build (``make site-test``, a few seconds); alone it builds the site first (about 1-2 minutes on
this machine), hence ``extended``. Without Chromium or Playwright it skips, saying why (a failure under CI).
"""

from __future__ import annotations

import functools
import http.server
import threading
from collections.abc import Iterator
from pathlib import Path

import gymnasium as gym
import pytest

import suspension_env  # noqa: F401  (registers the env ids)

from ..app.test_browser import chromium_page

pytestmark = pytest.mark.extended

#: env class (its section's id on envs.html) -> registered id
ENVS = {
    "suspension_env.envs.quarter_car.QuarterCarEnv": "suspension_env/QuarterCar-v0",
    "suspension_env.envs.half_car.HalfCarEnv": "suspension_env/HalfCar-v0",
    "suspension_env.envs.full_car.FullCarEnv": "suspension_env/FullCar-v0",
}


@pytest.fixture(scope="module")
def site_url(built_site: Path) -> Iterator[str]:
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(built_site))
    handler.log_message = lambda *args: None  # type: ignore[method-assign]
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


@pytest.fixture(scope="module")
def page(site_url: str) -> Iterator[object]:
    with chromium_page() as pg:
        yield pg


def _indices(cell: str) -> list[int]:
    """The observation indices of a table cell: ``"4"`` or ``"0-3"``."""
    first, _, last = cell.partition("-")
    return list(range(int(first), int(last or first) + 1))


def test_the_search_finds_the_env(page, site_url):
    page.goto(f"{site_url}search.html?q=QuarterCar")
    page.wait_for_selector("#search-results ul.search li a", timeout=120_000)  # against a hang only
    links = page.eval_on_selector_all("#search-results ul.search li a", "els => els.map(e => e.getAttribute('href'))")
    assert any(href.split("#", 1)[0].endswith("envs.html") for href in links), links


def test_each_env_section_shows_its_observation_table(page, site_url):
    page.goto(f"{site_url}envs.html")
    for section, env_id in ENVS.items():
        n_obs = gym.make(env_id).observation_space.shape[0]  # the default observation: the sensors
        table = page.locator(f"dl:has(> dt[id='{section}']) table").first
        assert table.is_visible(), section
        header = table.locator("thead th").all_inner_texts()
        assert {"index", "unit"} <= {h.strip() for h in header}, (section, header)
        rows = [[cell.strip() for cell in row.split("\t")] for row in table.locator("tbody tr").all_inner_texts()]
        indices = [i for mode, index, *_ in rows if mode == "sensors" for i in _indices(index)]
        assert indices == list(range(n_obs)), (section, rows)  # a row for every channel, in order


@pytest.mark.parametrize("name", ["index.html", "envs.html", "benchmark.html", "vehicles.html"])
def test_every_picture_of_the_page_loads(page, site_url, name):
    page.goto(f"{site_url}{name}")
    page.wait_for_load_state("load")
    images = page.eval_on_selector_all(
        "article img", "els => els.map(e => [e.getAttribute('src'), e.complete, e.naturalWidth])")
    assert images, f"{name} has no picture"
    broken = [src for src, complete, width in images if not (complete and width > 0)]
    assert not broken, f"{name}: pictures that did not load: {broken}"
