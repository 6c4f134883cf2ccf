"""The app's inputs under abuse (issue 14, "The app under load"): bounded bodies and fields, 4xx for malformed
callback payloads, the field's own message for a wrong type, and the warning for a host other than loopback.

Every request goes through the Flask server of the real app (``create_app().server.test_client()``), as a
browser's would, except for the host warning, which is the function that ``serve`` prints.
"""

from __future__ import annotations

import copy
import json
from typing import Any

import pytest

pytest.importorskip("dash", reason="the app extra (dash, plotly, waitress) is not installed")

from suspension_env.app.hosts import exposure_warning, is_loopback  # noqa: E402
from suspension_env.app.server import create_app  # noqa: E402
from tests.app.test_server import _layout_values  # noqa: E402 - the layout walker the app tests use

ROUTE = "/_dash-update-component"
KB = 1024


def callback_body(layout: Any, dependencies: list[dict[str, Any]], model: str,
                  changes: dict[str, Any] | None = None) -> dict[str, Any]:
    """The request the page sends for the tab's analysis callback, from the served layout and dependencies,
    with ``changes`` (input key -> value) applied: what the browser posts when a field changes."""
    values = _layout_values(layout, {})
    for key, value in (changes or {}).items():
        values[f"{model}-{key}"] = value
    dep = next(d for d in dependencies if f"{model}-error.children" in d["output"])
    outputs = [dict(zip(("id", "property"), o.split("."), strict=True)) for o in dep["output"].strip(".").split("...")]
    return {"output": dep["output"], "outputs": outputs, "changedPropIds": [],
            "inputs": [{**i, "value": values[i["id"]]} for i in dep["inputs"]],
            "state": [{**s, "value": values[s["id"]]} for s in dep["state"]]}


@pytest.fixture(scope="module")
def client() -> Any:
    return create_app().server.test_client()


@pytest.fixture(scope="module")
def body(client: Any) -> dict[str, Any]:
    return callback_body(client.get("/_dash-layout").get_json(), client.get("/_dash-dependencies").get_json(),
                         "quarter")


def _message(client: Any, body: dict[str, Any], changes: dict[str, Any]) -> str:
    """The message the quarter-car tab shows for its default form with ``changes`` (asserting that nothing
    else on the page is updated)."""
    b = copy.deepcopy(body)
    for item in b["inputs"]:
        key = item["id"].removeprefix("quarter-")
        if key in changes:
            item["value"] = changes[key]
    r = client.post(ROUTE, json=b)
    assert r.status_code == 200
    response = r.get_json()["response"]
    assert list(response) == ["quarter-error"], "a refused input must leave the results in place"
    return str(response["quarter-error"]["children"])


# ---- sizes ------------------------------------------------------------------------------------------
def test_an_oversize_body_is_refused_with_413_before_it_is_parsed(client: Any) -> None:
    r = client.post(ROUTE, data=b"[" + b"0," * (600 * KB) + b"0]", content_type="application/json")  # 1.2 MB
    assert r.status_code == 413
    assert len(r.data) < 1 * KB


def test_a_10_mb_field_is_refused_and_not_echoed(client: Any, body: dict[str, Any]) -> None:
    b = copy.deepcopy(body)
    next(i for i in b["inputs"] if i["id"] == "quarter-ms")["value"] = "3" * (10 * KB * KB)
    r = client.post(ROUTE, json=b)
    assert r.status_code == 413
    assert len(r.data) < 1 * KB


def test_a_long_field_within_the_body_bound_gets_the_fields_message_and_a_short_prefix(
        client: Any, body: dict[str, Any]) -> None:
    message = _message(client, body, {"ms": "3" * (500 * KB)})
    assert message.startswith("Sprung mass ms (kg): at most 200 characters, got 512000")
    assert len(message) < 200


def test_a_long_list_in_a_choice_is_not_echoed_whole(client: Any, body: dict[str, Any]) -> None:
    message = _message(client, body, {"controllers": ["skyhook" * 10] * 5000})  # 350 kB
    assert message.startswith("controllers must be among")
    assert len(message) < 400


# ---- malformed payloads -----------------------------------------------------------------------------
def _valid(body: dict[str, Any]) -> dict[str, Any]:
    return copy.deepcopy(body)


MALFORMED: dict[str, Any] = {
    "not JSON": b"output=quarter-error.children",
    "not UTF-8": b"\xff\xfe\x00",
    "JSON but a list": b"[1, 2]",
    "an empty object": b"{}",
    "output a number": b'{"output": 5}',
    "unknown output id": lambda b: {**b, "output": "..nobody.children..", "outputs": [{"id": "nobody",
                                                                                      "property": "children"}]},
    "a clientside callback's output": lambda b: {"output": "quarter-animation-played.data",
                                                 "outputs": {"id": "quarter-animation-played", "property": "data"},
                                                 "inputs": [{"id": "quarter-animation", "property": "figure"}],
                                                 "state": [{"id": "quarter-animation", "property": "id"}]},
    "outputs not the callback's": lambda b: {**b, "outputs": b["outputs"][:3]},
    "inputs missing": lambda b: {k: v for k, v in b.items() if k != "inputs"},
    "inputs an object": lambda b: {**b, "inputs": {"id": "quarter-ms"}},
    "an input dropped": lambda b: {**b, "inputs": b["inputs"][1:]},
    "an input renamed": lambda b: {**b, "inputs": [{**b["inputs"][0], "id": "quarter-nothing"}, *b["inputs"][1:]]},
    "an input a string": lambda b: {**b, "inputs": ["quarter-ms", *b["inputs"][1:]]},
    "state missing its preset": lambda b: {**b, "state": []},
    "changedPropIds a number": lambda b: {**b, "changedPropIds": 3},
    "deeply nested JSON": b"[" * 100_000 + b"]" * 100_000,
    "gzip that is not gzip": "gzip",
}


@pytest.mark.parametrize("case", list(MALFORMED))
def test_a_malformed_callback_payload_gets_a_4xx_never_a_500(client: Any, body: dict[str, Any], case: str) -> None:
    spec = MALFORMED[case]
    headers = {}
    if spec == "gzip":
        data, headers = json.dumps(body).encode(), {"Content-Encoding": "gzip"}
    elif isinstance(spec, bytes):
        data = spec
    else:
        data = json.dumps(spec(_valid(body))).encode()
    r = client.post(ROUTE, data=data, content_type="application/json", headers=headers)
    assert 400 <= r.status_code < 500, (case, r.status_code, r.data[:300])
    assert len(r.data) < 1 * KB


def test_a_body_not_sent_as_json_is_refused_with_415(client: Any, body: dict[str, Any]) -> None:
    # what a form or a text/plain fetch of another web site could send without the browser asking first
    r = client.post(ROUTE, data=json.dumps(body), content_type="text/plain")
    assert r.status_code == 415
    assert len(r.data) < 1 * KB


def test_the_checked_payload_still_reaches_the_other_callbacks(client: Any) -> None:
    # the road type's callback shows the random road's class and seed: Dash runs it after the check
    deps = client.get("/_dash-dependencies").get_json()
    dep = next(d for d in deps if "quarter-row-seed.style" in d["output"])
    outputs = [dict(zip(("id", "property"), o.split("."), strict=True)) for o in dep["output"].strip(".").split("...")]
    r = client.post(ROUTE, json={"output": dep["output"], "outputs": outputs, "changedPropIds": [],
                                 "inputs": [{**dep["inputs"][0], "value": "iso8608"}], "state": []})
    assert r.status_code == 200
    assert r.get_json()["response"]["quarter-row-seed"]["style"] == {"display": "block"}


# ---- wrong types: the field's own message -----------------------------------------------------------
@pytest.mark.parametrize(("case", "changes", "message"), [
    ("a list for the road type", {"road_type": ["bump"]}, "road type must be one of ("),
    ("an object for the road type", {"road_type": {"name": "bump"}}, "road type must be one of ("),
    ("a number for the road type", {"road_type": 3}, "road type must be one of ("),
    ("a number for the controller list", {"controllers": 5}, "controllers must be a list of names among ("),
    ("zero for the controller list", {"controllers": 0}, "controllers must be a list of names among ("),
    ("a string for the controller list", {"controllers": "skyhook"}, "controllers must be a list of names among ("),
    ("an object in the controller list", {"controllers": [{"a": 1}]}, "controllers must be a list of names among ("),
    ("a list in the controller list", {"controllers": [["lqr"]]}, "controllers must be a list of names among ("),
    ("JSON true for the speed", {"speed": True}, "Vehicle speed V (km/h): true is not a number"),
    ("JSON false for the damping", {"cs": False}, "Damping coefficient c (N·s/mm): false is not a number"),
    ("JSON true for the mass", {"ms": True}, "Sprung mass ms (kg): true is not a number"),
    ("an object for the mass", {"ms": {"value": 350}}, "Sprung mass ms (kg): {'value': 350} is not a number"),
    ("a list for the height", {"height": [50]}, "Height, depth or amplitude (mm): [50] is not a number"),
    ("a list for the road class", {"road_type": "iso8608", "road_class": ["C"]}, "ISO 8608 class: must be one of"),
    ("an object for the seed", {"road_type": "iso8608", "seed": {}}, "Road seed: {} is not a number"),
    ("a huge integer for the speed", {"speed": 10**400}, "Vehicle speed V (km/h): "),
])
def test_a_wrong_type_gets_the_fields_message(client: Any, body: dict[str, Any], case: str,
                                              changes: dict[str, Any], message: str) -> None:
    shown = _message(client, body, changes)
    assert shown.startswith(message), (case, shown)
    assert "Internal error" not in shown


def test_a_number_typed_as_a_json_number_is_still_accepted(client: Any, body: dict[str, Any]) -> None:
    # the page sends text; a JSON number is a number (only booleans, lists and objects are refused)
    b = copy.deepcopy(body)
    for item in b["inputs"]:
        if item["id"] == "quarter-controllers":
            item["value"] = []
        if item["id"] == "quarter-speed":
            item["value"] = 36
    response = client.post(ROUTE, json=b).get_json()["response"]
    assert response["quarter-error"]["children"] == ""


# ---- the speed limit, the env's own -----------------------------------------------------------------
def test_a_speed_above_300_km_h_is_refused_naming_the_field_and_the_limit(client: Any, body: dict[str, Any]) -> None:
    # suspension_env.validation.MAX_SPEED is 300 km/h (the figure)
    assert _message(client, body, {"speed": "300.5"}) == "Vehicle speed V (km/h): must be <= 300, got 300.5"


def test_300_km_h_itself_is_the_envs_limit_exactly() -> None:
    from suspension_env.app.inputs import SPEED
    from suspension_env.validation import MAX_SPEED

    assert SPEED.parse("300") == MAX_SPEED  # not one rounding step above it (300 * (1 / 3.6) would be)
    assert SPEED.parse("36") == 10.0


# ---- listening beyond this machine ------------------------------------------------------------------
@pytest.mark.parametrize("host", ["127.0.0.1", "127.0.0.2", "localhost", "::1", "[::1]"])
def test_a_loopback_host_prints_no_warning(host: str) -> None:
    assert is_loopback(host)
    assert exposure_warning(host, 8050) is None


@pytest.mark.parametrize("host", ["0.0.0.0", "::", "", "192.168.1.20", "10.0.0.1"])
def test_any_other_host_warns_that_the_page_has_no_authentication(host: str) -> None:
    warning = exposure_warning(host, 8050)
    assert warning is not None
    assert "no authentication" in warning and "CPU" in warning and "8050" in warning


def test_the_cli_prints_the_warning_for_host_0_0_0_0(monkeypatch: pytest.MonkeyPatch,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    # serve() as the CLI calls it, its binding replaced (nothing listens on 0.0.0.0 in a test)
    from suspension_env.app import server
    from suspension_env.cli import build_parser

    class Stop(Exception):
        pass

    def no_service(*args: object, **kwargs: object) -> None:
        raise Stop

    monkeypatch.setattr(server, "AnalysisService", no_service)
    args = build_parser().parse_args(["app", "--host", "0.0.0.0", "--port", "8123"])
    with pytest.raises(Stop):
        args.func(args)
    err = capsys.readouterr().err
    assert "WARNING" in err and "no authentication" in err and "0.0.0.0:8123" in err
