"""The Dash application: the layout of :mod:`.layout`, and callbacks that call :func:`.compute.analyze`.

An input the package cannot use shows its message above the results and leaves the last valid results
in place; nothing on the page is computed in the browser. The analyses run in an
:class:`~.service.AnalysisService` (workers, a cache by scenario, a bound on waiting requests), and
:func:`serve` serves the page with waitress (see its docstring).
"""

from __future__ import annotations

import signal
import sys
import threading
from types import FrameType
from typing import Any

import dash
from dash import Input, Output, State, no_update

from .answer import decode, outputs
from .callbacks import MAX_BODY, install
from .figures import ANIMATION_FPS
from .hosts import exposure_warning
from .inputs import (
    HEIGHT,
    ISO_ROAD,
    LENGTH,
    MODELS,
    SEED,
    InputError,
    choice_keys,
    component_id,
    preset_values,
    road_fields,
    road_name,
    tab_fields,
    text_fields,
)
from .layout import page
from .service import TIMEOUT, AnalysisService

_HIDDEN, _SHOWN = {"display": "none"}, {"display": "block"}
SPARE_THREADS = 4  # server threads beyond the admitted analysis requests: the page, its assets, cached answers
CONNECTION_LIMIT = 100  # open connections; further ones wait in the listen backlog
BACKLOG = 1024
CHANNEL_TIMEOUT = 60  # s an idle connection stays open
OUTBUF_OVERFLOW = 4 << 20  # bytes of a response kept in memory while sent (an analysis answer is about 1 MB)

_default_service: AnalysisService | None = None
_default_lock = threading.Lock()


def _keys(model: str) -> list[str]:
    """The tab's inputs in callback order: its choices, then its typed fields."""
    return [*choice_keys(model), *(f.key for f in text_fields(model))]


def _service() -> AnalysisService:
    global _default_service  # noqa: PLW0603 - one in-process service for update() calls without an app
    with _default_lock:
        if _default_service is None:
            _default_service = AnalysisService()
        return _default_service


def update(model: str, preset: str, values: dict[str, Any], service: AnalysisService | None = None) -> tuple[Any, ...]:
    """Everything a tab shows for one form (``values``: input key -> raw value), as the page receives it:
    (error, panel cells..., modes, figures, table, notes); ``no_update`` where the answer leaves the page as it is
    (everything but the message, when there is one)."""
    answer = (service or _service()).answer(model, preset, values)
    got = decode(model, answer)
    return tuple(got.get(name, no_update) for name in outputs(model))


def _register(app: dash.Dash, model: str, service: AnalysisService) -> None:
    keys = _keys(model)
    fields = [f.key for f in tab_fields(model)]

    @app.callback([Output(component_id(model, k), "value") for k in fields], Input(f"{model}-preset", "value"),
                  prevent_initial_call=True)
    def _preset(preset: str) -> list[Any]:
        try:
            values = preset_values(model, preset)
        except InputError:
            return [no_update] * len(fields)
        return [str(values[k]) for k in fields]

    # the rows that depend on the road type: its event arguments, or the random road's class and seed
    rows = [HEIGHT.key, LENGTH.key, "road_class", SEED.key, *(["side"] if "side" in keys else [])]

    @app.callback([Output(component_id(model, k, "row"), "style") for k in rows], Input(f"{model}-road_type", "value"))
    def _visible(road_type: str) -> list[Any]:
        try:
            iso = road_name(road_type) == ISO_ROAD
            used = {f.key for f in road_fields(road_type).values()}
        except InputError:
            return [no_update] * len(rows)
        shown = {HEIGHT.key: HEIGHT.key in used, LENGTH.key: LENGTH.key in used, "road_class": iso, SEED.key: iso,
                 "side": not iso}
        return [_SHOWN if shown[k] else _HIDDEN for k in rows]

    outs = [Output(cid, prop) for cid, prop in outputs(model)]
    inputs = [Input(component_id(model, k), "value") for k in keys]

    # play the bump animation once whenever it is redrawn (playback of the frames computed above), unless the
    # browser asks for reduced motion (the CSS media feature prefers-reduced-motion, WCAG 2.3.3): then it waits for
    # its Play button, and the redraw is recorded in window._suspensionStill instead
    frame_ms = round(1000 / ANIMATION_FPS)
    app.clientside_callback(
        """function(fig, id) {
            // play a new animation once (the graph also reports the frames' layout changes as figure updates)
            var run = fig && fig.layout && fig.layout.meta ? fig.layout.meta.run : null;
            window._suspensionPlayed = window._suspensionPlayed || {};
            window._suspensionStill = window._suspensionStill || {};
            if (run === null || window._suspensionPlayed[id] === run) {
                return window.dash_clientside.no_update;
            }
            if (window.matchMedia && window.matchMedia('(prefers-reduced-motion: reduce)').matches) {
                window._suspensionStill[id] = run;
                return window.dash_clientside.no_update;
            }
            window._suspensionPlayed[id] = run;
            setTimeout(function() {
                var gd = document.querySelector('#' + id + ' .js-plotly-plot');
                if (gd && window.Plotly) {
                    window.Plotly.animate(gd, null, {frame: {duration: FRAME_MS, redraw: true}, fromcurrent: false,
                                                     transition: {duration: 0}, mode: 'immediate'});
                }
            }, 300);
            return window.dash_clientside.no_update;
        }""".replace("FRAME_MS", str(frame_ms)),
        Output(f"{model}-animation-played", "data"),
        Input(f"{model}-animation", "figure"), State(f"{model}-animation", "id"),
        prevent_initial_call=True,
    )

    # answered by the service through the callback route's guard (.callbacks), which sends its stored JSON;
    # Dash calls this only for a request that bypasses the guard
    @app.callback(outs, inputs, State(f"{model}-preset", "value"))
    def _update(*values: Any) -> tuple[Any, ...]:
        *vals, preset = values
        return update(model, preset, dict(zip(keys, vals, strict=True)), service)


def create_app(service: AnalysisService | None = None) -> dash.Dash:
    """The Dash app (not started), its analyses answered by ``service`` (default: an in-process
    :class:`~.service.AnalysisService` with threads). :func:`serve` starts it."""
    service = service or AnalysisService()
    app = dash.Dash(__name__, title="suspension-env analysis")
    app.layout = page()
    for model in MODELS:
        _register(app, model, service)
    install(app, service, MODELS)
    return app


def _stop_on_sigterm() -> None:
    """``kill`` (SIGTERM) stops the server as Ctrl+C does: waitress returns, the workers are stopped."""
    def stop(signum: int, frame: FrameType | None) -> None:
        raise SystemExit(0)

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, stop)


def serve(host: str = "127.0.0.1", port: int = 8050, debug: bool = False, workers: int | None = None,
          waiting: int | None = None, following: int | None = None, timeout: float = TIMEOUT) -> None:
    """Serve the page on ``http://host:port/`` until interrupted (Ctrl+C or SIGTERM).

    The server is waitress with a thread for each request the analyses may hold plus ``SPARE_THREADS``; the
    analyses run in ``workers`` processes (default: one per CPU) at a lower priority, at most ``waiting`` more
    wait for a worker (default ``2 * workers``) and ``following`` requests for an identical request's analysis
    (default ``8 * workers``); further ones are answered "busy, try again in a few seconds" at once, and answers
    are cached by scenario (:mod:`.service`). So the page and cached answers never wait behind analyses. A
    request waits at most ``timeout`` seconds for its analysis (default 120 s). Request bodies are bounded
    (:data:`~.callbacks.MAX_BODY`, HTTP 413). A ``host`` other than a loopback address prints a warning first: the
    page has no authentication. ``debug`` runs Dash's development server instead (reloader, error pop-ups; one
    request at a time).
    """
    warning = exposure_warning(host, port)
    if warning:
        print(warning, file=sys.stderr, flush=True)
    service = AnalysisService(workers, waiting, following, processes=True, timeout=timeout)
    app = create_app(service)
    try:
        if debug:
            app.run(host=host, port=port, debug=True)
            return
        from waitress import create_server  # noqa: PLC0415

        server = create_server(app.server, host=host, port=port, threads=service.admission.limit + SPARE_THREADS,
                               connection_limit=CONNECTION_LIMIT, backlog=BACKLOG, channel_timeout=CHANNEL_TIMEOUT,
                               max_request_body_size=MAX_BODY, outbuf_overflow=OUTBUF_OVERFLOW,
                               ident="suspension-env")
        service.start()
        _stop_on_sigterm()
        print(f"suspension-env app: serving on http://{host}:{port}/ ({service.workers} analysis workers, "
              f"{service.admission.waiting} more analyses and {service.admission.following} requests may wait; "
              "Ctrl+C to stop)", flush=True)
        server.run()
    finally:
        service.close()
