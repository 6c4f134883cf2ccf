"""What a tab's analysis callback answers: its outputs (ids, in order) and the JSON body the page receives.

:func:`compute_answer` runs one analysis (:func:`.compute.analyze`) and draws its figures; it is what
the server's workers run, so it takes and returns only picklable values and renders the whole
callback response itself (the server then sends the stored bytes as they are, however many requests
ask for the same scenario). :func:`message_answer` is the answer that only shows a message above the
results and leaves everything else on the page as it is.

The body is Dash's own callback response (``{"multi": true, "response": {id: {property: value}}}``,
serialized with Plotly's JSON encoder, as Dash does); outputs the answer does not update are left out.
"""

from __future__ import annotations

import json
import logging
import traceback
from dataclasses import dataclass
from typing import Any

from plotly.io.json import to_json_plotly

from .compute import analyze
from .inputs import InputError, Scenario, tab_vehicle
from .results import comparison_rows, mode_rows, panel_row_specs, panel_rows

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Answer:
    """One callback answer: the JSON ``body`` the page receives and the ``message`` it shows ("" for results).

    ``failed`` marks an internal error (a bug, not a property of the inputs): it is shown, logged and
    never cached; ``details`` then holds its traceback.
    """

    body: bytes
    message: str = ""
    failed: bool = False
    details: str = ""

    @property
    def is_result(self) -> bool:
        """Whether the answer carries results (and no message)."""
        return not self.message


def outputs(model: str) -> list[tuple[str, str]]:
    """``(component id, property)`` of every output of the tab's analysis callback, in callback order:
    the message, the panel cells, the modes table, the four figures, the comparison table, the notes."""
    out = [(f"{model}-error", "children")]
    out += [(f"{model}-value-{key}", "children") for key, _ in panel_row_specs(tab_vehicle(model))]
    out += [(f"{model}-modes", "children"), (f"{model}-animation", "figure"), (f"{model}-response", "figure"),
            (f"{model}-transmissibility", "figure"), (f"{model}-comparison", "figure"),
            (f"{model}-comparison-table", "children"), (f"{model}-notes", "children")]
    return out


def body(updates: dict[tuple[str, str], Any]) -> bytes:
    """Dash's JSON callback response that sets each ``(id, property)`` of ``updates`` to its value."""
    response: dict[str, dict[str, Any]] = {}
    for (cid, prop), value in updates.items():
        response.setdefault(cid, {})[prop] = value
    return to_json_plotly({"multi": True, "response": response}).encode("utf-8")


def message_answer(model: str, message: str, failed: bool = False, details: str = "") -> Answer:
    """The answer that shows ``message`` above the results and leaves every other output as it is."""
    return Answer(body({(f"{model}-error", "children"): message}), message, failed, details)


def result_values(model: str, scenario: Scenario, run: int) -> list[Any]:
    """The values of :func:`outputs` for the analysis of ``scenario``: ``""`` for the message, then the
    results. ``run`` tags the animation (the page plays each new one once, see :mod:`.server`)."""
    from dash import html  # noqa: PLC0415

    from .figures import animation_figure, comparison_figure, response_figure, transmissibility_figure  # noqa: PLC0415

    a = analyze(scenario)
    animation = animation_figure(a)
    animation.update_layout(meta={"run": run})
    figures = [f.to_plotly_json() for f in (animation, response_figure(a), transmissibility_figure(a),
                                            comparison_figure(a))]
    cells = [text for _, _, text in panel_rows(a.panel.values, a.vehicle)]
    modes = [html.Tr([html.Th(h) for h in ("mode", "fn", "fd", "ζ")])] + \
            [html.Tr([html.Td(c) for c in row]) for row in mode_rows(a.panel.values)]
    table = [html.Tr([html.Td(c) for c in row]) for row in comparison_rows(a.comparison.get("rows", []))]
    notes = [html.Li(n) for n in a.notes]
    return ["", *cells, modes, *figures, table, notes]


def compute_answer(scenario: Scenario, run: int) -> Answer:
    """The answer to ``scenario``: its results, or the message of the package's check that refused it.

    Never raises: an unexpected error becomes a ``failed`` answer with its traceback.
    """
    model = scenario.model
    try:
        values = result_values(model, scenario, run)
    except InputError as exc:
        return message_answer(model, str(exc))
    except ValueError as exc:  # the package's own checks (they name the parameter)
        return message_answer(model, f"Cannot compute this case: {exc}")
    except Exception as exc:  # noqa: BLE001 - the page must show a message, never a blank plot
        return message_answer(model, f"Internal error ({type(exc).__name__}: {exc}); the results shown are for "
                                     "the last valid inputs", failed=True, details=traceback.format_exc())
    names = outputs(model)
    if len(values) != len(names):
        return message_answer(model, f"Internal error (the analysis gave {len(values)} outputs for the page's "
                                     f"{len(names)}); the results shown are for the last valid inputs", failed=True)
    return Answer(body(dict(zip(names, values, strict=True))))


def decode(model: str, answer: Answer) -> dict[tuple[str, str], Any]:
    """``(id, property)`` -> value of every output the answer sets (JSON data, as the page receives it)."""
    response = json.loads(answer.body)["response"]
    return {(cid, prop): response[cid][prop] for cid, prop in outputs(model) if prop in response.get(cid, {})}
