"""Reading YAML config files (``yaml.safe_load``, refusing duplicate keys: :func:`safe_load`): a shipped config by
name, or a path; and the one-key JSON records kept beside model files."""

from __future__ import annotations

import dataclasses
import json
import typing
from pathlib import Path
from typing import Any

import yaml


class UniqueKeyLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses a key written twice in one mapping (``safe_load`` keeps the last one
    silently): a ``ConstructorError`` marking the second occurrence, naming the key and the line of the first.
    Keys merged in with ``<<`` may still be overridden, as YAML intends."""


def _unique_mapping(loader: UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node, deep=True)  # type: ignore[no-untyped-call]
        try:
            first = seen.get(key)
        except TypeError:  # an unhashable key: construct_mapping refuses it below
            continue
        if first is not None:
            raise yaml.constructor.ConstructorError(
                "while reading a mapping", node.start_mark,
                f"duplicate key {key!r} (first given at line {first}); a key may appear once", key_node.start_mark)
        seen[key] = key_node.start_mark.line + 1
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _unique_mapping)


def safe_load(stream: Any) -> Any:
    """``yaml.safe_load`` (plain mappings, lists, strings and numbers; no tags) refusing duplicate keys
    (:class:`UniqueKeyLoader`)."""
    return yaml.load(stream, Loader=UniqueKeyLoader)  # noqa: S506 - a SafeLoader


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
            loaded = safe_load(fh)
    except yaml.YAMLError as exc:  # malformed YAML, a tag safe_load refuses (!!python/object, ...), a duplicate key
        problem = _problem(exc)
        hint = "" if "duplicate key" in problem else " (plain YAML mappings, lists, strings and numbers only; no tags)"
        raise ValueError(f"{what} file {str(path)!r} is not valid YAML{_where(exc)}: {problem}{hint}") from None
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
