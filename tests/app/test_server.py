"""The Dash app's callbacks without a browser: messages for bad inputs, results for good ones."""

from __future__ import annotations

import pytest

pytest.importorskip("dash", reason="the app extra (dash, plotly) is not installed")

from dash import no_update  # noqa: E402

from suspension_env.app.inputs import VEHICLE_FIELDS  # noqa: E402
from suspension_env.app.results import PANEL_ROWS  # noqa: E402
from suspension_env.app.server import create_app, update  # noqa: E402

from .test_compute import body_mode_damping  # noqa: E402

VALUES = {"ms": "350", "mu": "50", "ks": "20", "kt": "180", "cs": "2", "ct": "0", "height": "50", "length": "2.5",
          "seed": "0", "speed": "36", "duration": "2", "max_force": "2500"}


def test_layout_has_an_input_per_field_and_a_cell_per_panel_row() -> None:
    app = create_app()
    text = str(app.layout)
    for model, fields in VEHICLE_FIELDS.items():
        for f in fields:
            assert f"'{model}-{f.key}'" in text
        for key, _ in PANEL_ROWS:
            assert f"'{model}-value-{key}'" in text


def test_update_shows_the_panel_of_the_typed_vehicle() -> None:
    out = update("quarter", "sedan_quarter", "bump", "C", [], VALUES)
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
    out = update("quarter", "sedan_quarter", "bump", "C", [], {**VALUES, key: value})
    assert out[0] == message
    assert all(o is no_update for o in out[1:])
