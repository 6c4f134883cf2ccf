"""The page's layout: one tab per vehicle (:data:`~suspension_env.app.inputs.TABS`), inputs on the left,
results on the right.

Every element of a tab has the id ``"<model>-<name>"``: the inputs ``<model>-<field key>`` (e.g.
``quarter-cs``, the damping coefficient; ``truck-axles-front-k`` for the dotted key ``axles.front.k``, see
:func:`~.inputs.component_id`), the results panel cells ``<model>-value-<row key>`` (e.g.
``quarter-value-damping_ratio``), the error message ``<model>-error``. Which inputs and rows a tab has
is read from its vehicle's description and the fields of its parameters and their parts (:mod:`.inputs`,
:mod:`.editable`, :mod:`.results`), so the tabs share this code.
"""

from __future__ import annotations

from typing import Any

from dash import dcc, html

from ..envs.rendering import rear_corners
from ..roads import ROAD_CLASSES, SIDES
from .inputs import (
    DURATION,
    HEIGHT,
    LENGTH,
    MAX_FORCE,
    PRETRAINED,
    ROAD_TYPES,
    SEED,
    SIDE_LABEL,
    SPEED,
    TABS,
    Field,
    component_id,
    controller_choices,
    preset_values,
    pretrained_metadata,
    pretrained_models,
    seat_fields,
    tab_fields,
    tab_presets,
    tab_vehicle,
    two_track,
)
from .results import COMPARISON_COLUMNS, panel_row_specs

DEFAULT_CONTROLLERS = ["skyhook", "lqr", PRETRAINED]
CONTROLLER_LABELS = {"skyhook": "skyhook", "groundhook": "groundhook", "hybrid": "hybrid sky/groundhook",
                     "lqr": "LQR", "lqr_wheelbase": "LQR + wheelbase preview"}

_LABEL = {"display": "block", "fontSize": "0.85em", "marginTop": "6px"}
_INPUT = {"width": "100%", "boxSizing": "border-box"}


def _field(model: str, f: Field, value: Any) -> html.Div:
    return html.Div([
        html.Label(f.title, htmlFor=component_id(model, f.key), style=_LABEL),
        dcc.Input(id=component_id(model, f.key), type="text", value=str(value), debounce=True, style=_INPUT),
    ], id=component_id(model, f.key, "row"))


def _controller_options(model: str) -> list[dict[str, str]]:
    meta = pretrained_metadata()
    shipped = ", ".join(f"{meta[n].get('algorithm', 'RL')} {n}" for n in pretrained_models(model))
    labels = {**CONTROLLER_LABELS, PRETRAINED: f"pretrained ({shipped})"}
    return [{"label": labels[c], "value": c} for c in controller_choices(model)]


def inputs_column(model: str) -> html.Div:
    tab = TABS[model]
    presets = tab_presets(model)
    values = preset_values(model, presets[0])
    road = tab.road
    vehicle = tab_vehicle(model)
    seat = dict(zip(("point", "point_y"), tab.seat, strict=True))
    children: list[Any] = [
        html.Label("Preset", htmlFor=f"{model}-preset", style=_LABEL),
        dcc.Dropdown(id=f"{model}-preset", options=list(presets), value=presets[0], clearable=False),
        html.H4("Vehicle", style={"marginBottom": "0"}),
        *[_field(model, f, values[f.key]) for f in tab_fields(model)],
        *[_field(model, f, seat[f.key]) for f in seat_fields(vehicle)],
        html.H4("Road and speed", style={"marginBottom": "0"}),
        html.Label("Road profile", htmlFor=f"{model}-road_type", style=_LABEL),
        dcc.Dropdown(id=f"{model}-road_type", options=[{"label": v, "value": k} for k, v in ROAD_TYPES.items()],
                     value=road["road_type"], clearable=False),
        _field(model, HEIGHT, road["height"]),
        _field(model, LENGTH, road["length"]),
    ]
    if two_track(vehicle):
        children.append(html.Div([
            html.Label(SIDE_LABEL, htmlFor=f"{model}-side", style=_LABEL),
            dcc.Dropdown(id=f"{model}-side", value=road.get("side", "both"), clearable=False,
                         options=[{"label": s, "value": s} for s in sorted(SIDES, key=lambda s: s != "both")]),
        ], id=f"{model}-row-side"))
    children += [
        html.Div([
            html.Label("ISO 8608 class", htmlFor=f"{model}-road_class", style=_LABEL),
            dcc.Dropdown(id=f"{model}-road_class", options=list(ROAD_CLASSES), value="C", clearable=False),
        ], id=f"{model}-row-road_class"),
        _field(model, SEED, 0),
        _field(model, SPEED, road["speed"]),
        _field(model, DURATION, road["duration"]),
        html.H4("Controllers against passive", style={"marginBottom": "0"}),
        dcc.Checklist(id=f"{model}-controllers", options=_controller_options(model),
                      value=[c for c in DEFAULT_CONTROLLERS if c in controller_choices(model)],
                      labelStyle={"display": "block"}),
        _field(model, MAX_FORCE, 2500.0),
    ]
    return html.Div(children, style={"flex": "0 0 270px", "paddingRight": "16px"})


def panel_table(model: str) -> html.Table:
    rows = [html.Tr([html.Th(label, style={"textAlign": "left", "fontWeight": "normal"}),
                     html.Td("…", id=f"{model}-value-{key}", style={"fontWeight": "bold"})])
            for key, label in panel_row_specs(tab_vehicle(model))]
    return html.Table(rows, id=f"{model}-panel")


def results_column(model: str) -> html.Div:
    headers = ["policy"] + [f"{h} ({u})" if u else h for _, h, u, _, _ in COMPARISON_COLUMNS]
    views = "side view and, from behind, the leading axle" if rear_corners(tab_vehicle(model)) else "side view"
    return html.Div([
        html.Div(id=f"{model}-error", role="alert",
                 style={"color": "#a00", "fontWeight": "bold", "minHeight": "1.2em", "whiteSpace": "pre-wrap"}),
        html.Div([
            html.Div([html.H3("Results panel (passive)"), panel_table(model),
                      html.H4("Vibration modes"), html.Table(id=f"{model}-modes")],
                     style={"flex": "0 0 420px"}),
            html.Div([html.H3("Passive car, drawn to scale"),
                      html.Div(f"{views}; metres; the leading wheel at 0; the view follows the car up and down",
                               style={"fontSize": "0.85em", "color": "#555"}),
                      dcc.Graph(id=f"{model}-animation", config={"displayModeBar": False}),
                      dcc.Store(id=f"{model}-animation-played")], style={"flex": "1", "minWidth": "480px"}),
        ], style={"display": "flex", "gap": "16px", "flexWrap": "wrap"}),
        dcc.Graph(id=f"{model}-response"),
        dcc.Graph(id=f"{model}-transmissibility"),
        html.H3("Controllers against passive"),
        html.Table([html.Thead(html.Tr([html.Th(h) for h in headers])), html.Tbody(id=f"{model}-comparison-table")],
                   style={"borderSpacing": "12px 2px"}),
        html.Ul(id=f"{model}-notes", style={"fontSize": "0.85em", "color": "#555"}),
        dcc.Graph(id=f"{model}-comparison"),
    ], style={"flex": "1", "minWidth": "0"})


def model_tab(model: str) -> dcc.Tab:
    return dcc.Tab(label=TABS[model].title, value=model, children=[
        html.Div([inputs_column(model), results_column(model)], style={"display": "flex", "padding": "12px"}),
    ])


def page() -> html.Div:
    return html.Div([
        html.H2("suspension-env: suspension analysis"),
        html.P("Every number on this page is computed by the suspension_env package (exact discretization of the "
               "linear car, one-sided tire contact, ISO 2631-1 Wk weighting). Change an input and press Enter or "
               "leave the field to update.", style={"color": "#555"}),
        dcc.Tabs(id="model", value=next(iter(TABS)), children=[model_tab(m) for m in TABS]),
    ], style={"fontFamily": "sans-serif", "margin": "0 16px"})
