"""End to end, as a person uses it: ``suspension-env app`` in headless Chromium (Debian's package).

The test starts the app on a free localhost port, opens the page, changes the damping coefficient,
and checks that the results panel shows what the package computes for the new damping (and what a
hand-written 2-DOF eigenvalue calculation gives), that a negative mass shows a message and leaves
the plots in place, and saves a screenshot; then that the half-car and full-car tabs render their
panels (the full car's roll, seven modes, the rear view of the animation, and the package's seat
message for a seat outside the footprint). Without Chromium it skips, saying why; under CI
(``CI`` set) a missing browser is a failure, because ``make test`` installs it there.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

from suspension_env.analysis.panel import results_panel
from suspension_env.models import QuarterCarParams
from suspension_env.roads import HalfSineBump

from .test_compute import body_mode_damping

#: how long a wait for the page may take, against a hang only: on a machine loaded to 4x its cores the app's first
#: analysis (it loads every shipped pretrained policy) took over 90 s, a full-page screenshot over 30 s
WAIT_S = 300

CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]


def _missing(reason: str) -> None:
    if os.environ.get("CI"):
        pytest.fail(f"{reason}; under CI `make test` installs it, so this is a set-up failure")
    pytest.skip(reason)


def _chromium() -> str:
    path = os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if not path:
        _missing("Chromium not found (Debian: apt-get install chromium; `make test` as root installs it)")
    return str(path)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def app_url() -> Iterator[str]:
    pytest.importorskip("dash", reason="the app extra (dash, plotly) is not installed")
    port = _free_port()
    # the app's own wait for an analysis as long as the test's (its 120 s default is near what the first analysis
    # took under load 9)
    proc = subprocess.Popen([sys.executable, "-m", "suspension_env.cli", "app", "--port", str(port),
                             "--analysis-timeout", str(WAIT_S)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    url = f"http://127.0.0.1:{port}/"
    try:
        deadline = time.monotonic() + WAIT_S
        while True:
            try:
                with urllib.request.urlopen(url, timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                if proc.poll() is not None:
                    raise RuntimeError(f"the app exited: {proc.stdout.read() if proc.stdout else ''}") from None
                if time.monotonic() > deadline:
                    raise RuntimeError(f"the app did not answer within {WAIT_S} s") from None
                time.sleep(0.3)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()


@contextmanager
def chromium_page(url: str | None = None) -> Iterator[object]:
    """A page of headless Chromium (Debian's, driven by Playwright), at ``url`` if given; skips, saying why,
    without either."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _missing("Playwright for Python is not installed (pip install playwright; it drives the system Chromium)")
    exe = _chromium()
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        try:
            pg = browser.new_page(viewport={"width": 1400, "height": 1000})
            pg.set_default_timeout(WAIT_S * 1000)  # every wait, the screenshot's too (Playwright's default is 30 s)
            if url is not None:
                pg.goto(url)
            yield pg
        finally:
            browser.close()


@pytest.fixture(scope="module")
def page(app_url: str) -> Iterator[object]:
    with chromium_page(app_url) as pg:
        yield pg


def _text_when(pg: object, element_id: str, predicate: str) -> str:
    """The text of ``#element_id`` once the JavaScript ``predicate`` of its text ``t`` holds."""
    pg.wait_for_function(  # type: ignore[attr-defined]
        f"(e => e !== null && (t => {predicate})(e.textContent))(document.getElementById('{element_id}'))",
        timeout=WAIT_S * 1000)
    return str(pg.inner_text(f"#{element_id}"))  # type: ignore[attr-defined]


def _motion(pg: object, reduced: bool) -> None:
    """The page's CSS media feature prefers-reduced-motion: the bump animation plays by itself only without it.
    The first test checks the playback without it; the tests after it ask for reduced motion, and the negative-mass
    test checks that a redrawn animation then waits for its Play button."""
    pg.emulate_media(reduced_motion="reduce" if reduced else "no-preference")  # type: ignore[attr-defined]


def test_changing_the_damping_updates_the_panel(page: object, tmp_path: Path) -> None:
    pg = page
    _motion(pg, reduced=False)
    first = _text_when(pg, "quarter-value-damping_ratio", "t !== '…'")
    # the page opens on the sedan (zeta 0.35 by the 1-DOF formula; its body mode has 0.303)
    assert first == f"{body_mode_damping(350, 50, 20_000, 180_000, 2 * 0.35 * (20_000 * 350) ** 0.5)[1]:.3f}"

    pg.fill("#quarter-cs", "3.2")  # type: ignore[attr-defined]
    pg.press("#quarter-cs", "Enter")  # type: ignore[attr-defined]
    params = QuarterCarParams(ms=350.0, mu=50.0, ks=20_000.0, kt=180_000.0, cs=3200.0)
    _, zeta = body_mode_damping(350, 50, 20_000, 180_000, 3200)
    shown = _text_when(pg, "quarter-value-damping_ratio", f"t === '{zeta:.3f}'")
    assert shown == f"{zeta:.3f}"
    # the weighted acceleration of the default road (50 mm half-sine bump, 2.5 m long, 2 m ahead, 36 km/h, 3 s)
    expected = results_panel(params, HalfSineBump(0.05, 2.5, start=2.0), 10.0, 3.0).values
    aw = _text_when(pg, "quarter-value-weighted_rms_m_s2", f"t.startsWith('{expected['weighted_rms_m_s2']:.3f}')")
    assert aw.startswith(f"{expected['weighted_rms_m_s2']:.3f} m/s²")
    stroke = pg.inner_text("#quarter-value-max_stroke_mm")  # type: ignore[attr-defined]
    assert stroke == f"{expected['max_stroke_mm']:.1f} mm"

    # the bump animation plays by itself after a redraw: its slider leaves t = 0
    pg.wait_for_function(  # type: ignore[attr-defined]
        "(e => e !== null && e.textContent.startsWith('t = ') && e.textContent !== 't = 0.00 s')"
        "(document.querySelector('#quarter-animation g.slider-container text'))", timeout=WAIT_S * 1000)
    shot = tmp_path / "app.png"
    pg.screenshot(path=str(shot), full_page=True)  # type: ignore[attr-defined]
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 50_000
    out = os.environ.get("SUSPENSION_ENV_SCREENSHOT")
    if out:
        shutil.copy(shot, out)


def test_negative_mass_shows_a_message_and_keeps_the_plots(page: object) -> None:
    pg = page
    _motion(pg, reduced=True)
    _text_when(pg, "quarter-value-damping_ratio", "t !== '…'")
    pg.fill("#quarter-ms", "-350")  # type: ignore[attr-defined]
    pg.press("#quarter-ms", "Enter")  # type: ignore[attr-defined]
    msg = _text_when(pg, "quarter-error", "t.length > 0")
    assert msg == "Sprung mass ms (kg): must be > 0, got -350"
    # the last valid plots stay: the response figure still has its curves
    assert pg.locator("#quarter-response .scatterlayer .trace").count() > 0  # type: ignore[attr-defined]
    pg.fill("#quarter-ms", "")  # type: ignore[attr-defined]
    pg.press("#quarter-ms", "Enter")  # type: ignore[attr-defined]
    assert _text_when(pg, "quarter-error", "t.includes('enter a number')") == "Sprung mass ms (kg): enter a number"
    pg.fill("#quarter-ms", "350")  # type: ignore[attr-defined]
    pg.press("#quarter-ms", "Enter")  # type: ignore[attr-defined]
    assert _text_when(pg, "quarter-error", "t.length === 0") == ""
    # with reduced motion asked for, a redrawn animation (a new mass: a new analysis) waits for its Play button: its
    # drawing is recorded as still, and the one played stays the earlier one
    pg.fill("#quarter-ms", "360")  # type: ignore[attr-defined]
    pg.press("#quarter-ms", "Enter")  # type: ignore[attr-defined]
    still = "window._suspensionStill && window._suspensionStill['quarter-animation'] !== undefined"
    pg.wait_for_function(still, timeout=WAIT_S * 1000)  # type: ignore[attr-defined]
    runs = pg.evaluate("[window._suspensionPlayed['quarter-animation'], window._suspensionStill['quarter-animation']]")  # type: ignore[attr-defined]
    assert runs[1] > runs[0], runs


def test_half_car_tab(page: object) -> None:
    pg = page
    _motion(pg, reduced=True)
    pg.click("text=Half car (4-DOF pitch plane)")  # type: ignore[attr-defined]
    # the student report's vehicle: bounce 1.124 Hz (shown by the package; cf. the reproduction report)
    hz = _text_when(pg, "half-value-body_frequency_hz", "t !== '…'")
    assert hz.endswith(" Hz") and 0.9 < float(hz.split()[0]) < 1.4
    assert pg.locator("#half-comparison-table tr").count() == 4  # type: ignore[attr-defined]


def test_full_car_tab(page: object) -> None:
    from suspension_env.app.inputs import pretrained_models
    from suspension_env.app.layout import DEFAULT_CONTROLLERS

    pg = page
    _motion(pg, reduced=True)
    pg.click("text=Full car (7-DOF)")  # type: ignore[attr-defined]
    # the sedan on a bump under its left wheels only: the panel shows the roll it causes
    hz = _text_when(pg, "full-value-body_frequency_hz", "t !== '…'")
    assert hz.endswith(" Hz") and 0.9 < float(hz.split()[0]) < 1.4
    roll = _text_when(pg, "full-value-max_roll", "t !== '…'")
    assert roll.endswith("rad/s²") and float(roll.split()[0]) > 0.1
    stroke = pg.inner_text("#full-value-max_stroke_per_corner_mm")  # type: ignore[attr-defined]
    assert stroke.endswith("(front left / front right / rear left / rear right)")
    # seven named modes, and the animation's rear view beside the side view
    assert pg.locator("#full-modes tr").count() == 1 + 7  # type: ignore[attr-defined]
    assert "roll" in pg.inner_text("#full-modes")  # type: ignore[attr-defined]
    assert pg.locator("#full-animation .subplot.x2y2").count() == 1  # type: ignore[attr-defined]
    runs = sum(len(pretrained_models("full")) if c == "pretrained" else 1 for c in DEFAULT_CONTROLLERS)
    _text_when(pg, "full-comparison-table", "t.length > 0")
    assert pg.locator("#full-comparison-table tr").count() == 1 + runs  # type: ignore[attr-defined]
    out = os.environ.get("SUSPENSION_ENV_SCREENSHOT_FULL")  # docs/images/app_full.png, as app.png above
    if out:
        pg.screenshot(path=out, full_page=True)  # type: ignore[attr-defined]
    # a seat outside the footprint: the package's message, the results stay
    pg.fill("#full-point_y", "2")  # type: ignore[attr-defined]
    pg.press("#full-point_y", "Enter")  # type: ignore[attr-defined]
    msg = _text_when(pg, "full-error", "t.length > 0")
    assert msg.startswith("Seat position (m): seat must lie within the full car's corners")
    assert pg.inner_text("#full-value-max_roll") == roll  # type: ignore[attr-defined]
