"""The Dash application: the layout of :mod:`.layout`, and callbacks that call :func:`.compute.analyze`.

An input the package cannot use shows its message above the results and leaves the last valid results
in place; nothing on the page is computed in the browser.
"""

from __future__ import annotations

import logging
import traceback
from typing import Any

import dash
from dash import Input, Output, State, html, no_update

from .compute import analyze
from .figures import ANIMATION_FPS, animation_figure, comparison_figure, response_figure, transmissibility_figure
from .inputs import (
    HEIGHT,
    ISO_ROAD,
    LENGTH,
    MODELS,
    SEED,
    InputError,
    choice_keys,
    parse_scenario,
    preset_values,
    road_fields,
    road_name,
    tab_fields,
    tab_vehicle,
    text_fields,
)
from .layout import page
from .results import comparison_rows, mode_rows, panel_row_specs, panel_rows

log = logging.getLogger(__name__)

_HIDDEN, _SHOWN = {"display": "none"}, {"display": "block"}


def _keys(model: str) -> list[str]:
    """The tab's inputs in callback order: its choices, then its typed fields."""
    return [*choice_keys(model), *(f.key for f in text_fields(model))]


def update(model: str, preset: str, values: dict[str, Any]) -> tuple[Any, ...]:
    """Everything a tab shows for one form (``values``: input key -> raw value):
    (error, panel cells..., modes, figures, table, notes)."""
    n_out = 1 + len(panel_row_specs(tab_vehicle(model))) + 7  # error, panel cells, modes, 4 figures, table, notes
    form = {"model": model, "preset": preset, **values, "controllers": values.get("controllers") or []}
    try:
        a = analyze(parse_scenario(form))
        figures = (animation_figure(a), response_figure(a), transmissibility_figure(a), comparison_figure(a))
    except InputError as exc:
        return (str(exc),) + (no_update,) * (n_out - 1)
    except ValueError as exc:  # the package's own checks (they name the parameter)
        return (f"Cannot compute this case: {exc}",) + (no_update,) * (n_out - 1)
    except Exception as exc:  # noqa: BLE001 - the page must show a message, never a blank plot
        log.error("analysis failed:\n%s", traceback.format_exc())
        return (f"Internal error ({type(exc).__name__}: {exc}); the results shown are for the last valid inputs",) \
            + (no_update,) * (n_out - 1)
    cells = [text for _, _, text in panel_rows(a.panel.values, a.vehicle)]
    modes = [html.Tr([html.Th(h) for h in ("mode", "fn", "fd", "ζ")])] + \
            [html.Tr([html.Td(c) for c in row]) for row in mode_rows(a.panel.values)]
    table = [html.Tr([html.Td(c) for c in row]) for row in comparison_rows(a.comparison.get("rows", []))]
    notes = [html.Li(n) for n in a.notes]
    return ("", *cells, modes, *figures, table, notes)


def _register(app: dash.Dash, model: str) -> None:
    keys = _keys(model)
    fields = [f.key for f in tab_fields(model)]

    @app.callback([Output(f"{model}-{k}", "value") for k in fields], Input(f"{model}-preset", "value"),
                  prevent_initial_call=True)
    def _preset(preset: str) -> list[Any]:
        try:
            values = preset_values(model, preset)
        except InputError:
            return [no_update] * len(fields)
        return [str(values[k]) for k in fields]

    # the rows that depend on the road type: its event arguments, or the random road's class and seed
    rows = [HEIGHT.key, LENGTH.key, "road_class", SEED.key, *(["side"] if "side" in keys else [])]

    @app.callback([Output(f"{model}-row-{k}", "style") for k in rows], Input(f"{model}-road_type", "value"))
    def _visible(road_type: str) -> list[Any]:
        try:
            iso = road_name(road_type) == ISO_ROAD
            used = {f.key for f in road_fields(road_type).values()}
        except InputError:
            return [no_update] * len(rows)
        shown = {HEIGHT.key: HEIGHT.key in used, LENGTH.key: LENGTH.key in used, "road_class": iso, SEED.key: iso,
                 "side": not iso}
        return [_SHOWN if shown[k] else _HIDDEN for k in rows]

    outputs = [Output(f"{model}-error", "children")]
    outputs += [Output(f"{model}-value-{key}", "children") for key, _ in panel_row_specs(tab_vehicle(model))]
    outputs += [Output(f"{model}-modes", "children"), Output(f"{model}-animation", "figure"),
                Output(f"{model}-response", "figure"), Output(f"{model}-transmissibility", "figure"),
                Output(f"{model}-comparison", "figure"), Output(f"{model}-comparison-table", "children"),
                Output(f"{model}-notes", "children")]
    inputs = [Input(f"{model}-{k}", "value") for k in keys]

    # play the bump animation once whenever it is redrawn (playback of the frames computed above)
    frame_ms = round(1000 / ANIMATION_FPS)
    app.clientside_callback(
        """function(fig, id) {
            // play a new animation once (the graph also reports the frames' layout changes as figure updates)
            var run = fig && fig.layout && fig.layout.meta ? fig.layout.meta.run : null;
            window._suspensionPlayed = window._suspensionPlayed || {};
            if (run === null || window._suspensionPlayed[id] === run) {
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

    @app.callback(outputs, inputs, State(f"{model}-preset", "value"))
    def _update(*values: Any) -> tuple[Any, ...]:
        *vals, preset = values
        return update(model, preset, dict(zip(keys, vals, strict=True)))


def create_app() -> dash.Dash:
    """The Dash app (not started): ``create_app().run(host=..., port=...)``."""
    app = dash.Dash(__name__, title="suspension-env analysis")
    app.layout = page()
    for model in MODELS:
        _register(app, model)
    return app


def serve(host: str = "127.0.0.1", port: int = 8050, debug: bool = False) -> None:
    """Serve the page on ``http://host:port/`` until interrupted."""
    create_app().run(host=host, port=port, debug=debug)
