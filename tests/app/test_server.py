"""The Dash app's callbacks without a browser: messages for bad inputs, results for good ones."""

from __future__ import annotations

import pytest

pytest.importorskip("dash", reason="the app extra (dash, plotly) is not installed")

from dash import no_update  # noqa: E402

from suspension_env.app.inputs import MODELS, component_id, tab_fields, tab_vehicle, text_fields  # noqa: E402
from suspension_env.app.results import PANEL_ROWS, panel_row_specs  # noqa: E402
from suspension_env.app.server import create_app, update  # noqa: E402

from .test_compute import body_mode_damping  # noqa: E402

VALUES = {"road_type": "bump", "road_class": "C", "controllers": [],
          "ms": "350", "mu": "50", "ks": "20", "kt": "180", "cs": "2", "ct": "0", "height": "50", "length": "2.5",
          "seed": "0", "speed": "36", "duration": "2", "max_force": "2500"}


def test_layout_has_an_input_per_field_and_a_cell_per_panel_row() -> None:
    app = create_app()
    text = str(app.layout)
    assert MODELS == ("quarter", "half", "full", "truck")
    for model in MODELS:
        for f in text_fields(model):
            assert f"'{component_id(model, f.key)}'" in text
        for key, _ in panel_row_specs(tab_vehicle(model)):
            assert f"'{model}-value-{key}'" in text
    # the full car's form: every scalar field of FullCarParams but gravity, and the seat's x and y
    assert [f.key for f in tab_fields("full")] == ["ms", "ix", "iy", "muf", "mur", "kf", "kr", "cf", "cr", "ktf",
                                                   "ktr", "ctf", "ctr", "lf", "lr", "tf", "tr", "karb_f", "karb_r"]
    assert "'full-point_y'" in text and "'full-side'" in text and "'half-side'" not in text


def test_update_shows_the_panel_of_the_typed_vehicle() -> None:
    out = update("quarter", "sedan_quarter", VALUES)
    assert out[0] == ""
    cells = dict(zip((k for k, _ in PANEL_ROWS), out[1 : 1 + len(PANEL_ROWS)], strict=True))
    _, zeta = body_mode_damping(350, 50, 20_000, 180_000, 2000)
    assert cells["damping_ratio"] == f"{zeta:.3f}"
    assert cells["response_type"] == "underdamped"


@pytest.mark.parametrize(("key", "value", "message"), [
    ("ms", "-350", "Sprung mass ms (kg): must be > 0, got -350"),
    ("cs", "", "Damping coefficient c (N·s/mm): enter a number"),
    ("duration", "100", "Duration (s): must be <= 10, got 100"),
])
def test_bad_input_gives_a_message_and_keeps_the_last_results(key: str, value: str, message: str) -> None:
    out = update("quarter", "sedan_quarter", {**VALUES, key: value})
    assert out[0] == message
    assert all(o is no_update for o in out[1:])


def _layout_values(node: object, out: dict[str, object]) -> dict[str, object]:
    """id -> value of every input in a serialized Dash layout."""
    if isinstance(node, list):
        for n in node:
            _layout_values(n, out)
    elif isinstance(node, dict):
        props = node.get("props", {})
        if "id" in props and "value" in props:
            out[props["id"]] = props["value"]
        for v in props.values():
            _layout_values(v, out)
    return out


@pytest.mark.parametrize("model", MODELS)
def test_every_tab_answers_over_http_with_its_own_form(model: str) -> None:
    # what the browser does on page load, without a browser: the tab's update callback with the layout's values
    client = create_app().server.test_client()
    values = _layout_values(client.get("/_dash-layout").get_json(), {})
    dep = next(d for d in client.get("/_dash-dependencies").get_json() if f"{model}-error.children" in d["output"])
    outputs = [dict(zip(("id", "property"), o.split("."), strict=True)) for o in dep["output"].strip(".").split("...")]
    body = {"output": dep["output"], "outputs": outputs, "changedPropIds": [],
            "inputs": [{**i, "value": values[i["id"]]} for i in dep["inputs"]],
            "state": [{**s, "value": values[s["id"]]} for s in dep["state"]]}
    r = client.post("/_dash-update-component", json=body)
    assert r.status_code == 200
    response = r.get_json()["response"]
    assert response[f"{model}-error"]["children"] == ""
    for key, _ in panel_row_specs(tab_vehicle(model)):
        assert response[f"{model}-value-{key}"]["children"].strip()
    assert len(response[f"{model}-modes"]["children"]) == 1 + len(tab_vehicle(model).dofs) + tab_vehicle(model).n_corners
