"""``suspension-env app`` flags: clear errors naming the flag and what is allowed."""

from __future__ import annotations

import pytest

from suspension_env.cli import build_parser


@pytest.mark.parametrize("port", ["0", "70000", "http"])
def test_bad_port_is_refused_naming_the_flag(port: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["app", "--port", port])
    assert exc.value.code == 2
    assert f"argument --port: must be a TCP port number 1-65535, got '{port}'" in capsys.readouterr().err


def test_defaults_listen_on_this_machine_only() -> None:
    args = build_parser().parse_args(["app"])
    assert (args.host, args.port, args.debug) == ("127.0.0.1", 8050, False)


def test_help_speaks_engineering_units(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        build_parser().parse_args(["app", "--help"])
    out = capsys.readouterr().out
    assert "km/h" in out and "N/mm" in out


@pytest.mark.parametrize("value", ["0", "-5", "soon", "nan", "inf"])
def test_a_bad_analysis_timeout_is_refused_naming_the_flag_and_its_unit(value: str,
                                                                        capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["app", "--analysis-timeout", value])
    assert exc.value.code == 2
    assert f"argument --analysis-timeout: must be a number > 0 (seconds), got '{value}'" in capsys.readouterr().err


def test_help_gives_the_analysis_timeout_its_unit_default_and_variable(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        build_parser().parse_args(["app", "--help"])
    out = " ".join(capsys.readouterr().out.split())  # argparse wraps the help
    assert "--analysis-timeout SECONDS" in out and "SUSPENSION_ENV_APP_TIMEOUT, else 120 s" in out


class _Stop(Exception):
    pass


def _started_timeout(monkeypatch: pytest.MonkeyPatch, argv: list[str]) -> float:
    """The timeout ``suspension-env app`` gives its analysis service (which is stopped as it is made)."""
    from suspension_env.app import server

    seen: dict[str, object] = {}

    def service(*args: object, **kwargs: object) -> None:
        seen.update(kwargs)
        raise _Stop

    monkeypatch.setattr(server, "AnalysisService", service)
    args = build_parser().parse_args(["app", *argv])
    with pytest.raises(_Stop):
        args.func(args)
    return seen["timeout"]  # type: ignore[return-value]


def test_the_analysis_timeout_reaches_the_service_from_the_flag_or_the_environment(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SUSPENSION_ENV_APP_TIMEOUT", raising=False)
    assert _started_timeout(monkeypatch, []) == 120.0
    assert _started_timeout(monkeypatch, ["--analysis-timeout", "600"]) == 600.0
    monkeypatch.setenv("SUSPENSION_ENV_APP_TIMEOUT", "450.5")
    assert _started_timeout(monkeypatch, []) == 450.5
    assert _started_timeout(monkeypatch, ["--analysis-timeout", "30"]) == 30.0  # the flag wins


@pytest.mark.parametrize("value", ["soon", "0", "-1", "nan", "inf"])
def test_a_bad_timeout_variable_is_an_error_naming_it(value: str, monkeypatch: pytest.MonkeyPatch,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    from suspension_env.cli import main

    monkeypatch.setenv("SUSPENSION_ENV_APP_TIMEOUT", value)
    assert main(["app"]) == 2
    err = capsys.readouterr().err
    assert f"suspension-env app: error: SUSPENSION_ENV_APP_TIMEOUT must be a number of seconds > 0, got '{value}'" in err


@pytest.mark.parametrize("value, error, needle", [
    ("120", TypeError, "timeout must be a number of seconds, got str '120'"),
    (True, TypeError, "timeout must be a number of seconds, got bool True"),
    (0, ValueError, "timeout must be a number of seconds > 0, got 0"),
    (-1.0, ValueError, "timeout must be a number of seconds > 0, got -1.0"),
    (float("inf"), ValueError, "timeout must be finite"),
])
def test_the_service_refuses_a_bad_timeout(value: object, error: type, needle: str) -> None:
    from suspension_env.app.service import AnalysisService

    with pytest.raises(error, match=needle):
        AnalysisService(workers=1, timeout=value)  # type: ignore[arg-type]


def test_an_analysis_over_the_timeout_is_answered_with_a_message_and_not_cached(monkeypatch: pytest.MonkeyPatch) -> None:
    """The analysis (a stand-in held until released) outlasts the service's 0.2 s: the request is told so, and
    the same scenario asked again once the analysis can finish is computed and answered with its results."""
    import json
    import threading

    from suspension_env.app import service as service_module
    from suspension_env.app.answer import Answer

    release = threading.Event()
    calls: list[object] = []

    def analysis(scenario: object, run: int) -> Answer:
        calls.append(scenario)
        release.wait(60)  # against a hang only
        return Answer(json.dumps({"multi": True, "response": {"quarter-error": {"children": ""}}}).encode())

    monkeypatch.setattr(service_module, "compute_answer", analysis)
    svc = service_module.AnalysisService(workers=1, timeout=0.2)
    form = {"road_type": "bump", "road_class": "C", "controllers": [], "ms": "350", "mu": "50", "ks": "20",
            "kt": "180", "cs": "2", "ct": "0", "height": "50", "length": "2.5", "seed": "0", "speed": "36",
            "duration": "2", "max_force": "2500"}
    try:
        late = svc.answer("quarter", "sedan_quarter", form)
        assert late.message == "No results: the analysis took longer than 0.2 s; the results shown are for the last " \
                               "inputs computed"
        assert not late.is_result and not late.failed
        release.set()
        assert svc.answer("quarter", "sedan_quarter", form).is_result
    finally:
        release.set()
        svc.close()
    assert len(calls) == 2  # asked again, the scenario was computed again: the message was not kept as its answer
