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
