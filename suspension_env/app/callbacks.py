"""The callback route (``POST /_dash-update-component``): bounded, checked, and the analyses answered from the cache.

:func:`install` adds to a Dash app's Flask server:

* a bound on request bodies (:data:`MAX_BODY` bytes, also once a gzip body is inflated): a longer one gets
  HTTP 413 before anything parses it;
* a check of every callback payload before Dash reads it: a body not sent as JSON gets HTTP 415 (as Dash
  answers it; a web page of another site cannot send JSON here without the browser asking first, so it
  cannot start analyses); a body that is not JSON, not the shape of a
  Dash callback request, or names outputs, inputs or state that no server callback has, gets HTTP 400
  with a short message (Dash itself answers such payloads with a 500);
* the tabs' analysis callbacks answered by an :class:`~.service.AnalysisService`: the response is the
  service's stored JSON (:mod:`.answer`), sent as it is, so that a scenario asked for again costs no
  computation and no serialization of its megabyte of figures.
"""

from __future__ import annotations

import json
import zlib
from collections.abc import Mapping
from typing import Any

import dash
import flask

from .inputs import input_key, shown
from .service import AnalysisService

MAX_BODY = 1 << 20  # bytes of a request body; the page's largest callback request is a few kB
ROUTE = "_dash-update-component"


class BadPayload(ValueError):
    """A callback request the server cannot use; the message says what is wrong (HTTP 400)."""


def _specs(items: Any) -> list[dict[str, Any]]:
    """``[{"id": ..., "property": ...}]`` of Dash dependency objects (one, or a list)."""
    items = items if isinstance(items, list) else [items]
    return [{"id": i.component_id, "property": i.component_property} for i in items]


def server_callbacks(app: dash.Dash) -> dict[str, dict[str, list[dict[str, Any]]]]:
    """Output key -> the ``outputs``, ``inputs`` and ``state`` of every callback run on the server."""
    out = {}
    for key, cb in app.callback_map.items():
        if "callback" in cb:  # clientside callbacks run in the browser
            out[key] = {"outputs": _specs(cb["output"]), "inputs": list(cb["inputs"]), "state": list(cb["state"])}
    return out


def _check_list(body: Mapping[str, Any], name: str, expected: list[dict[str, Any]], output: str) -> None:
    items = body.get(name, [])
    if not isinstance(items, list):
        raise BadPayload(f"'{name}' must be a list, got {type(items).__name__}")
    if len(items) != len(expected):
        raise BadPayload(f"'{name}' of the callback {shown(output)} must have {len(expected)} items, got {len(items)}")
    for i, (item, spec) in enumerate(zip(items, expected, strict=True)):
        if not isinstance(item, dict):
            raise BadPayload(f"'{name}'[{i}] must be an object, got {type(item).__name__}")
        if (item.get("id"), item.get("property")) != (spec["id"], spec["property"]):
            raise BadPayload(f"'{name}'[{i}] must be {spec['id']}.{spec['property']}, got "
                             f"{shown(item.get('id'))}.{shown(item.get('property'))}")


def check_payload(body: Any, callbacks: Mapping[str, Mapping[str, list[dict[str, Any]]]]) -> str:
    """The output key of a well-formed callback request ``body`` (parsed JSON), or :class:`BadPayload`."""
    if not isinstance(body, dict):
        raise BadPayload(f"the body must be a JSON object, got {type(body).__name__}")
    output = body.get("output")
    if not isinstance(output, str):
        raise BadPayload(f"'output' must be a string, got {shown(output)}")
    cb = callbacks.get(output)
    if cb is None:
        raise BadPayload(f"no callback of this page has the outputs {shown(output)}")
    outputs = body.get("outputs")
    expected = cb["outputs"]
    given = outputs if isinstance(outputs, list) else [outputs]
    if len(given) != len(expected) or any(
            not isinstance(o, dict) or (o.get("id"), o.get("property")) != (e["id"], e["property"])
            for o, e in zip(given, expected, strict=False)):
        raise BadPayload(f"'outputs' must be the callback's {len(expected)} outputs {shown(output)}")
    if len(expected) == 1 and isinstance(outputs, list):
        raise BadPayload("'outputs' of a single-output callback must be an object, not a list")
    _check_list(body, "inputs", cb["inputs"], output)
    _check_list(body, "state", cb["state"], output)
    changed = body.get("changedPropIds", [])
    if not isinstance(changed, list) or not all(isinstance(c, str) for c in changed):
        raise BadPayload("'changedPropIds' must be a list of strings")
    return output


def read_body(request: flask.Request) -> Any:
    """The parsed JSON of a callback request: at most :data:`MAX_BODY` bytes (413), inflated from gzip when
    so encoded (at most :data:`MAX_BODY` bytes once inflated, 413), valid JSON (400)."""
    data = request.get_data(cache=True)  # Flask's MAX_CONTENT_LENGTH raises 413 past the bound
    if len(data) > MAX_BODY:
        flask.abort(413)
    if "gzip" in request.headers.get("Content-Encoding", ""):
        try:
            inflater = zlib.decompressobj(zlib.MAX_WBITS | 16)
            data = inflater.decompress(data, MAX_BODY + 1)
        except zlib.error as exc:
            raise BadPayload(f"the body is not valid gzip ({exc})") from None
        if len(data) > MAX_BODY:
            flask.abort(413)
        if not inflater.eof:
            raise BadPayload("the gzip body is incomplete")
    try:
        return json.loads(data)
    except (ValueError, RecursionError) as exc:  # UnicodeDecodeError is a ValueError
        raise BadPayload(f"the body is not JSON ({str(exc)[:80]})") from None


def _analysis_outputs(app: dash.Dash, models: tuple[str, ...]) -> dict[str, str]:
    """Output key of each tab's analysis callback -> its model (the callback whose first output is the message)."""
    out = {}
    for key, cb in server_callbacks(app).items():
        first = cb["outputs"][0]["id"]
        for model in models:
            if first == f"{model}-error":
                out[key] = model
    return out


def install(app: dash.Dash, service: AnalysisService, models: tuple[str, ...]) -> None:
    """Bound and check the callback route of ``app`` and answer the analysis callbacks of ``models`` with
    ``service`` (see the module docstring). Call after every callback is registered."""
    server = app.server
    server.config["MAX_CONTENT_LENGTH"] = MAX_BODY
    path = f"{app.config.routes_pathname_prefix}{ROUTE}"
    callbacks = server_callbacks(app)
    analyses = _analysis_outputs(app, models)

    def bad(message: str) -> flask.Response:
        return flask.Response(json.dumps({"error": message}), status=400, mimetype="application/json")

    @server.before_request
    def _guard() -> flask.Response | None:
        request = flask.request
        if request.path != path or request.method != "POST":
            return None
        if not request.is_json:  # as Dash requires; a cross-site form or text/plain post cannot start analyses
            return flask.Response(json.dumps({"error": "the body must be sent as application/json"}), status=415,
                                  mimetype="application/json")
        try:
            body = read_body(request)
            output = check_payload(body, callbacks)
        except BadPayload as exc:
            return bad(str(exc))
        model = analyses.get(output)
        if model is None:
            if "gzip" in request.headers.get("Content-Encoding", ""):
                return bad("gzip request bodies are accepted for the analysis callbacks only")
            return None  # Dash runs the callback (the payload is checked)
        keys = [input_key(model, item["id"]) for item in body["inputs"]]
        values = dict(zip(keys, (item.get("value") for item in body["inputs"]), strict=True))
        preset = body["state"][0].get("value") if body["state"] else None
        answer = service.answer(model, preset, values)
        return flask.Response(answer.body, mimetype="application/json")
