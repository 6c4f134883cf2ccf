"""Reading YAML config files (``yaml.safe_load``): a shipped config by name, or a path; and the one-key JSON
records kept beside model files."""

from __future__ import annotations

import dataclasses
import json
import typing
from pathlib import Path
from typing import Any

import yaml


def load_mapping(source: str | Path, config_dir: Path, what: str) -> dict[str, Any]:
    """The mapping in ``source``: a YAML path, or the name of a file ``<config_dir>/<name>.yaml``.

    ``what`` names the kind of config in the error messages (an unknown name lists the shipped ones).
    """
    path = Path(source)
    if path.suffix not in (".yaml", ".yml"):
        names = sorted(p.stem for p in config_dir.glob("*.yaml"))
        if str(source) not in names:
            raise ValueError(f"unknown {what} {str(source)!r}; shipped: {names} (or the path of a YAML file)")
        path = config_dir / f"{source}.yaml"
    if not path.is_file():
        raise ValueError(f"{what} file {str(path)!r} does not exist")
    try:
        with open(path, encoding="utf-8") as fh:
            loaded = yaml.safe_load(fh)
    except yaml.YAMLError as exc:  # malformed YAML, or a tag safe_load refuses (!!python/object, ...)
        raise ValueError(f"{what} file {str(path)!r} is not valid YAML{_where(exc)}: {_problem(exc)} "
                         "(plain YAML mappings, lists, strings and numbers only; no tags)") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{what} file {str(path)!r} is not UTF-8 text: {exc.reason} at byte {exc.start}") from None
    except OSError as exc:
        raise ValueError(f"{what} file {str(path)!r} cannot be read: {exc.strerror or exc}") from None
    if loaded is None:
        loaded = {}
    if not isinstance(loaded, dict):
        raise ValueError(f"{what} file {str(path)!r} must hold a mapping (key: value lines), "
                         f"got a {type(loaded).__name__}")
    return loaded


def read_record(path: Path, key: str, what: str, shape: str) -> Any:
    """The value of the one-key JSON record ``{key: value}`` at ``path`` (a file beside a model: the base of a
    residual policy, the frame stack of a policy). A file that is not such a record is a ValueError naming it,
    ``what`` it should be and its ``shape``."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{str(path)!r}: not a {what} record ({exc})") from None
    if not isinstance(data, dict) or set(data) != {key}:
        raise ValueError(f"{str(path)!r}: expected {{\"{key}\": {shape}}}, got {data!r}")
    return data[key]


def _where(exc: yaml.YAMLError) -> str:
    """`` at line L, column C`` where yaml marks the problem (1-based), else nothing."""
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    if mark is None:
        return ""
    return f" at line {mark.line + 1}, column {mark.column + 1}"


def _problem(exc: yaml.YAMLError) -> str:
    problem = getattr(exc, "problem", None)
    context = getattr(exc, "context", None)
    if problem:
        return f"{context}: {problem}" if context else str(problem)
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def check_keys(value: dict[str, Any], cls: type, name: str) -> None:
    """Reject keys of ``value`` that are not fields of the dataclass ``cls`` (naming them and the valid ones)."""
    valid = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(value) - set(valid))
    if unknown:
        raise ValueError(f"unknown key(s) {[f'{name}.{k}' for k in unknown]}; valid keys of {name}: {valid}")


def build_section(cls: type, value: Any, name: str) -> Any:
    """A config section: ``value`` if already a ``cls``, else ``cls(**value)`` from a mapping whose keys are
    checked; YAML lists become tuples where the field is a tuple."""
    if isinstance(value, cls):
        return value
    if not isinstance(value, dict):
        raise ValueError(f"{name} must be a mapping, got {value!r}")
    check_keys(value, cls, name)
    hints = typing.get_type_hints(cls)
    kw = {}
    for k, v in value.items():
        if "tuple" in str(hints[k]) and isinstance(v, list):
            v = tuple(tuple(x) if isinstance(x, list) else x for x in v)
        kw[k] = v
    try:
        return cls(**kw)
    except TypeError as exc:
        raise ValueError(f"{name}: {exc}") from None
