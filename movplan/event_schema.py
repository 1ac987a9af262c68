"""The JSON Schema of every event type, generated from the event annotations (the same the
strict decoder is built from). The schemas a log carries must equal the frozen files under
``movplan/schemas/log-1`` (``movplan.log_format``); a test holds them equal."""

from __future__ import annotations

import dataclasses
import json
import types
import typing
from functools import cache
from importlib import resources
from typing import Any, Literal, Union

from .events import BLOCKED_BY, BY_NAME, SHOVE_OUTCOMES, Event, PlanMotion

_HINTS: dict[str, dict[str, Any]] = {}


def field_hints(cls: type[Event]) -> dict[str, Any]:
    """Each init field's resolved annotation, in declaration order (resolved once)."""
    found = _HINTS.get(cls.__name__)
    if found is None:
        all_hints = typing.get_type_hints(cls)
        found = {f.name: all_hints[f.name] for f in dataclasses.fields(cls) if f.init}
        _HINTS[cls.__name__] = found
    return found


def _schema_of(hint: Any) -> dict[str, Any]:
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if hint is Any:
        return {}
    if hint == PlanMotion:
        return _MOTION
    if origin in (Union, types.UnionType):
        return {"anyOf": [_schema_of(a) for a in args]}
    if hint is type(None):
        return {"type": "null"}
    if origin is Literal:
        return {"enum": list(args)}
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return {"type": "array", "items": _schema_of(args[0])}
        if len(set(args)) == 1:
            # a homogeneous tuple: "items" says the same as prefixItems, and validators
            # check it several times faster
            return {
                "type": "array",
                "items": _schema_of(args[0]),
                "minItems": len(args),
                "maxItems": len(args),
            }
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


# the point is spelt out rather than referenced: a $ref per point costs a lookup each
_POINT = {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
_PATH = {"type": "array", "minItems": 1, "items": _POINT}
# if/then rather than oneOf: a validator then checks each motion against one branch only
_MOTION = {
    "type": "object",
    "required": ["kind", "path"],
    "properties": {"kind": {"enum": ["robot", "object"]}},
    "if": {"properties": {"kind": {"const": "robot"}}},
    "then": {
        "additionalProperties": False,
        "properties": {"kind": {"const": "robot"}, "path": _PATH},
    },
    "else": {
        "required": ["id"],
        "additionalProperties": False,
        "properties": {"kind": {"const": "object"}, "id": {"type": "string"}, "path": _PATH},
    },
}


@cache
def _schema_text(name: str) -> str:
    cls = BY_NAME[name]
    hints = field_hints(cls)
    props = {k: _schema_of(h) for k, h in hints.items()}
    props["step"] = {"type": "integer", "minimum": 0}
    defs: dict[str, Any] = {
        "point": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
    }
    if name == "RunResult":
        props["cost"] = {
            "type": "object",
            "required": ["robot_length", "work", "total"],
            "properties": {k: {"type": "number"} for k in ("robot_length", "work", "total")},
            "additionalProperties": False,
        }
    if name == "ShoveAsideCall":
        # the outcomes, with blocked_by carrying the blocking object's id
        props["outcome"] = {
            "anyOf": [
                {"enum": [o for o in SHOVE_OUTCOMES if o != "blocked_by"]},
                {"type": "string", "pattern": f"^{BLOCKED_BY}"},
            ]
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
