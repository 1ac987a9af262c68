"""One encode/decode pair and one JSON Schema for every event type.

Events are plain data, so a single generic codec driven by the dataclass annotations serves
all of them: tuples travel as JSON arrays and come back as tuples, so ``decode(encode(e)) ==
e`` for every event. Non-finite numbers are refused (JSON has none).
"""

from __future__ import annotations

import dataclasses
import json
import types
import typing
from functools import cache
from importlib import resources
from typing import Any, Union

from .errors import MovplanError
from .events import BY_NAME, Event


class CodecError(MovplanError, ValueError):
    """A message that does not decode to its event type; ``field`` names where."""

    def __init__(self, event: str, field: str, message: str) -> None:
        self.event = event
        self.field = field
        super().__init__(f"{event}.{field}: {message}" if field else f"{event}: {message}")


_HINTS: dict[str, dict[str, Any]] = {}


def _hints(cls: type[Event]) -> dict[str, Any]:
    found = _HINTS.get(cls.__name__)
    if found is None:
        all_hints = typing.get_type_hints(cls)
        found = {f.name: all_hints[f.name] for f in dataclasses.fields(cls) if f.init}
        _HINTS[cls.__name__] = found
    return found


def encode(event: Event) -> bytes:
    """The event as compact JSON bytes (fields in declaration order)."""
    data = {name: getattr(event, name) for name in _hints(type(event))}
    try:
        return json.dumps(data, separators=(",", ":"), allow_nan=False).encode()
    except (TypeError, ValueError) as exc:
        raise CodecError(type(event).__name__, "", f"cannot encode: {exc}") from None


def to_json(event: Event) -> dict[str, Any]:
    out: dict[str, Any] = json.loads(encode(event))
    return out


def _convert(value: Any, hint: Any, where: str, name: str) -> Any:
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if hint is Any:
        return value
    if origin in (Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        rest = [a for a in args if a is not type(None)]
        return _convert(value, rest[0], where, name)
    if origin is tuple:
        if not isinstance(value, list):
            raise CodecError(name, where, f"expected an array, got {type(value).__name__}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(v, args[0], f"{where}[{i}]", name) for i, v in enumerate(value))
        if len(value) != len(args):
            raise CodecError(name, where, f"expected {len(args)} items, got {len(value)}")
        return tuple(
            _convert(v, a, f"{where}[{i}]", name)
            for i, (v, a) in enumerate(zip(value, args, strict=True))
        )
    if origin is dict:
        if not isinstance(value, dict):
            raise CodecError(name, where, f"expected an object, got {type(value).__name__}")
        return {k: _convert(v, args[1], f"{where}.{k}", name) for k, v in value.items()}
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise CodecError(name, where, f"expected a number, got {type(value).__name__}")
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise CodecError(name, where, f"expected an integer, got {type(value).__name__}")
        return value
    if hint is bool:
        if not isinstance(value, bool):
            raise CodecError(name, where, f"expected true or false, got {type(value).__name__}")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise CodecError(name, where, f"expected a string, got {type(value).__name__}")
        return value
    raise CodecError(name, where, f"unsupported field type {hint!r}")


def decode(name: str, data: bytes | str | dict[str, Any]) -> Event:
    """Rebuild an event of type ``name`` (e.g. ``"SubgoalSampled"``) from its JSON."""
    cls = BY_NAME.get(name)
    if cls is None:
        raise CodecError(name, "", "unknown event type")
    if isinstance(data, bytes | str):
        try:
            obj = json.loads(data)
        except (ValueError, UnicodeDecodeError) as exc:
            raise CodecError(name, "", f"not valid JSON: {exc}") from None
    else:
        obj = data
    if not isinstance(obj, dict):
        raise CodecError(name, "", "expected a JSON object")
    hints = _hints(cls)
    missing = [k for k in hints if k not in obj]
    if missing:
        raise CodecError(name, missing[0], "missing")
    extra = [k for k in obj if k not in hints]
    if extra:
        raise CodecError(name, extra[0], "unknown field")
    return cls(**{k: _convert(obj[k], h, k, name) for k, h in hints.items()})


def _schema_of(hint: Any) -> dict[str, Any]:
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if hint is Any:
        return {}
    if origin in (Union, types.UnionType):
        return {"anyOf": [_schema_of(a) for a in args]}
    if hint is type(None):
        return {"type": "null"}
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return {"type": "array", "items": _schema_of(args[0])}
        return {
            "type": "array",
            "prefixItems": [_schema_of(a) for a in args],
            "minItems": len(args),
            "maxItems": len(args),
        }
    if origin is dict:
        return {"type": "object", "additionalProperties": _schema_of(args[1])}
    simple = {float: "number", int: "integer", bool: "boolean", str: "string"}
    return {"type": simple[hint]}


_MOTION = {
    "oneOf": [
        {
            "type": "object",
            "required": ["kind", "path"],
            "additionalProperties": False,
            "properties": {
                "kind": {"const": "robot"},
                "path": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/point"}},
            },
        },
        {
            "type": "object",
            "required": ["kind", "id", "path"],
            "additionalProperties": False,
            "properties": {
                "kind": {"const": "object"},
                "id": {"type": "string"},
                "path": {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/point"}},
            },
        },
    ]
}


@cache
def _schema_text(name: str) -> str:
    cls = BY_NAME[name]
    hints = _hints(cls)
    props = {k: _schema_of(h) for k, h in hints.items()}
    props["step"] = {"type": "integer", "minimum": 0}
    defs: dict[str, Any] = {
        "point": {
            "type": "array",
            "prefixItems": [{"type": "number"}] * 2,
            "minItems": 2,
            "maxItems": 2,
        }
    }
    if name == "RunResult":
        props["plan"] = {"type": "array", "items": _MOTION}
        props["status"] = {"enum": ["success", "no_path", "budget_exhausted", "interrupted"]}
        props["cost"] = {
            "type": "object",
            "required": ["robot_length", "work", "total"],
            "properties": {k: {"type": "number"} for k in ("robot_length", "work", "total")},
            "additionalProperties": False,
        }
    if name == "SceneLoaded":
        text = resources.files("movplan").joinpath("schemas/scene-1.schema.json").read_text()
        # the scene schema's definitions move in with a prefix, their references with them
        scene = json.loads(text.replace("#/$defs/", "#/$defs/scene_"))
        defs.update({f"scene_{k}": v for k, v in scene.pop("$defs").items()})
        scene.pop("$schema", None)
        scene.pop("$id", None)
        props["document"] = scene
    schema = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": f"movplan.{name}",
        "description": (cls.__doc__ or name).strip().splitlines()[0],
        "type": "object",
        "required": list(hints),
        "additionalProperties": False,
        "properties": props,
        "$defs": defs,
    }
    return json.dumps(schema, sort_keys=True)


def schema(name: str) -> dict[str, Any]:
    """The JSON Schema of event type ``name``; its title is ``movplan.<name>``."""
    out: dict[str, Any] = json.loads(_schema_text(name))
    return out


def schema_bytes(name: str) -> bytes:
    return _schema_text(name).encode()
