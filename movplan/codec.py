"""One encode/decode pair and one JSON Schema for every event type.

Events are plain data, so a single generic codec driven by the dataclass annotations serves
all of them: tuples travel as JSON arrays and come back as tuples, so ``decode(encode(e)) ==
e`` for every event. Non-finite numbers are refused (JSON has none).
"""

from __future__ import annotations

import json
import types
import typing
from typing import Any, Literal, Union

import orjson

from . import event_schema
from .errors import MovplanError
from .events import (
    BY_NAME,
    Event,
    ObjectMotion,
    PlanMotion,
    RobotMotion,
)


class CodecError(MovplanError, ValueError):
    """A message that does not decode to its event type; ``field`` names where."""

    def __init__(self, event: str, field: str, message: str) -> None:
        self.event = event
        self.field = field
        super().__init__(f"{event}.{field}: {message}" if field else f"{event}: {message}")


def _hints(cls: type[Event]) -> dict[str, Any]:
    return event_schema.field_hints(cls)


def encode(event: Event) -> bytes:
    """The event as compact JSON bytes (fields in declaration order)."""
    data = {name: getattr(event, name) for name in _hints(type(event))}
    try:
        out = orjson.dumps(data)
    except TypeError:
        out = b"null"  # what orjson cannot take, the standard library explains below
    # orjson writes a non-finite number as null: where more nulls come out than None went
    # in, the standard library's strict encoder decides (and refuses NaN and infinity)
    if out.count(b"null") > sum(v is None for v in data.values()):
        try:
            return json.dumps(data, separators=(",", ":"), allow_nan=False).encode()
        except (TypeError, ValueError) as exc:
            raise CodecError(type(event).__name__, "", f"cannot encode: {exc}") from None
    return out


def to_json(event: Event) -> dict[str, Any]:
    out: dict[str, Any] = json.loads(encode(event))
    return out


Converter = typing.Callable[[Any, str, str], Any]
_CONVERTERS: dict[str, Converter] = {}


def _converter(hint: Any) -> Converter:
    """A checking converter for one annotation, built once: decoding is the hot path of
    reading a log, so the type dispatch happens here rather than per value."""
    key = repr(hint)
    found = _CONVERTERS.get(key)
    if found is None:
        found = _build(hint)
        _CONVERTERS[key] = found
    return found


def _build(hint: Any) -> Converter:
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if hint is Any:
        return lambda v, where, name: v
    if origin is Literal:
        allowed = frozenset(args)

        def one_of(v: Any, where: str, name: str) -> Any:
            if type(v) is not str or v not in allowed:
                raise CodecError(name, where, f"expected one of {sorted(allowed)}, got {v!r}")
            return v

        return one_of
    if hint == PlanMotion:
        return _plan_motion
    if origin in (Union, types.UnionType):
        inner = _converter(next(a for a in args if a is not type(None)))
        nullable = type(None) in args

        def union(v: Any, where: str, name: str) -> Any:
            return None if v is None and nullable else inner(v, where, name)

        return union
    if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
        if args[0] == tuple[float, float]:
            return _points
        if args[0] == tuple[int, int, float]:
            return _triples
        item = _converter(args[0])

        def many(v: Any, where: str, name: str) -> Any:
            if type(v) is not list:
                raise CodecError(name, where, f"expected an array, got {type(v).__name__}")
            return tuple(item(x, f"{where}[{i}]", name) for i, x in enumerate(v))

        return many
    if origin is tuple and args == (int, int):
        return _int_pair
    if origin is tuple and args == (float, float):
        return _point
    if origin is tuple:
        items = [_converter(a) for a in args]

        def fixed(v: Any, where: str, name: str) -> Any:
            if type(v) is not list:
                raise CodecError(name, where, f"expected an array, got {type(v).__name__}")
            if len(v) != len(items):
                raise CodecError(name, where, f"expected {len(items)} items, got {len(v)}")
            return tuple(
                c(x, f"{where}[{i}]", name) for i, (c, x) in enumerate(zip(items, v, strict=True))
            )

        return fixed
    if origin is dict:
        value = _converter(args[1])

        def mapping(v: Any, where: str, name: str) -> Any:
            if type(v) is not dict:
                raise CodecError(name, where, f"expected an object, got {type(v).__name__}")
            return {k: value(x, f"{where}.{k}", name) for k, x in v.items()}

        return mapping
    if hint is float:
        return _number
    if hint in _EXACT:
        return _exact(hint, _EXACT[hint])
    raise CodecError("", "", f"unsupported field type {hint!r}")


#: JSON types held to exactly one Python type, and what the error calls them
_EXACT: dict[type, str] = {int: "an integer", bool: "true or false", str: "a string"}


def _exact(kind: type, expected: str) -> Converter:
    def check(v: Any, where: str, name: str) -> Any:
        if type(v) is not kind:
            raise CodecError(name, where, f"expected {expected}, got {type(v).__name__}")
        return v

    return check


def _number(v: Any, where: str, name: str) -> float:
    t = type(v)
    if t is float:
        return v  # type: ignore[no-any-return]
    if t is int:
        return float(v)
    raise CodecError(name, where, f"expected a number, got {t.__name__}")


def _point(v: Any, where: str, name: str) -> tuple[float, float]:
    if type(v) is not list:
        raise CodecError(name, where, f"expected an array, got {type(v).__name__}")
    if len(v) != 2:
        raise CodecError(name, where, f"expected 2 items, got {len(v)}")
    x, y = v
    tx, ty = type(x), type(y)
    if (tx is not float and tx is not int) or (ty is not float and ty is not int):
        bad = 0 if tx is not float and tx is not int else 1
        raise CodecError(name, f"{where}[{bad}]", "expected a number")
    return (float(x), float(y))


def _plan_motion(v: Any, where: str, name: str) -> PlanMotion:
    if type(v) is not dict:
        raise CodecError(name, where, f"expected an object, got {type(v).__name__}")
    kind = v.get("kind")
    keys = {"kind", "path"} if kind == "robot" else {"kind", "id", "path"}
    if kind not in ("robot", "object") or v.keys() != keys:
        raise CodecError(name, where, "expected a robot or an object motion")
    path = _points(v["path"], f"{where}.path", name)
    if not path:
        raise CodecError(name, f"{where}.path", "expected at least one point")
    if kind == "robot":
        return RobotMotion(path)
    if type(v["id"]) is not str:
        raise CodecError(name, f"{where}.id", "expected a string")
    return ObjectMotion(v["id"], path)


def _int_pair(v: Any, where: str, name: str) -> tuple[int, int]:
    if type(v) is not list or len(v) != 2 or type(v[0]) is not int or type(v[1]) is not int:
        raise CodecError(name, where, "expected [int, int]")
    return (v[0], v[1])


def _triples(v: Any, where: str, name: str) -> tuple[tuple[int, int, float], ...]:
    """The graph's edges, (u, v, cost): thousands in one message."""
    if type(v) is not list:
        raise CodecError(name, where, f"expected an array, got {type(v).__name__}")
    out = []
    for i, e in enumerate(v):
        if type(e) is not list or len(e) != 3:
            raise CodecError(name, f"{where}[{i}]", "expected [u, v, cost]")
        a, b, g = e
        if type(a) is not int or type(b) is not int or type(g) not in (float, int):
            raise CodecError(name, f"{where}[{i}]", "expected [int, int, number]")
        out.append((a, b, float(g)))
    return tuple(out)


def _points(v: Any, where: str, name: str) -> tuple[tuple[float, float], ...]:
    """Paths are most of a log's bytes: a tight loop for arrays of [x, y]."""
    if type(v) is not list:
        raise CodecError(name, where, f"expected an array, got {type(v).__name__}")
    out = []
    for i, p in enumerate(v):
        if type(p) is not list or len(p) != 2:
            raise CodecError(name, f"{where}[{i}]", "expected a point [x, y]")
        x, y = p
        tx, ty = type(x), type(y)
        if (tx is not float and tx is not int) or (ty is not float and ty is not int):
            bad = 0 if tx is not float and tx is not int else 1
            raise CodecError(name, f"{where}[{i}][{bad}]", "expected a number")
        out.append((float(x), float(y)))
    return tuple(out)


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
    fast = _fast_decoder(cls)(obj)
    if fast is not None:
        return fast
    fields = _decoders(cls)
    if len(obj) != len(fields) or any(k not in obj for k, _ in fields):
        hints = _hints(cls)
        missing = [k for k in hints if k not in obj]
        if missing:
            raise CodecError(name, missing[0], "missing")
        raise CodecError(name, next(k for k in obj if k not in hints), "unknown field")
    return cls(*[conv(obj[k], k, name) for k, conv in fields])


_FAST: dict[str, typing.Callable[[dict[str, Any]], Event | None]] = {}

_INLINE = {
    int: "if type({v}) is not int: return None",
    str: "if type({v}) is not str: return None",
    bool: "if type({v}) is not bool: return None",
    float: (
        "if type({v}) is not float:\n"
        "        if type({v}) is not int: return None\n"
        "        {v} = float({v})"
    ),
}


def _fast_decoder(cls: type[Event]) -> typing.Callable[[dict[str, Any]], Event | None]:
    """A decoder written out for one event type: plain fields are checked inline, the
    rest by their converters. It returns ``None`` on anything unexpected, and the general
    path then names the problem. Reading a log spends most of its time here."""
    found = _FAST.get(cls.__name__)
    if found is not None:
        return found
    hints = _hints(cls)
    lines = ["def fast(obj):", f"    if len(obj) != {len(hints)}: return None", "    try:"]
    names = [f"f{i}" for i in range(len(hints))]
    for var, key in zip(names, hints, strict=True):
        lines.append(f"        {var} = obj[{key!r}]")
    lines += ["    except KeyError:", "        return None", "    try:"]
    env: dict[str, Any] = {"cls": cls, "CodecError": CodecError}
    for var, (key, hint) in zip(names, hints.items(), strict=True):
        if hint in _INLINE:
            lines.append("        " + _INLINE[hint].format(v=var).replace("\n", "\n    "))
        else:
            env[f"c_{var}"] = _converter(hint)
            lines.append(f"        {var} = c_{var}({var}, {key!r}, {cls.__name__!r})")
    lines += [
        "    except CodecError:",
        "        return None",
        f"    return cls({', '.join(names)})",
    ]
    # the source is built above from the annotations alone, never from a log
    exec("\n".join(lines), env)
    found = env["fast"]
    _FAST[cls.__name__] = found
    return found  # type: ignore[no-any-return]


_DECODERS: dict[str, list[tuple[str, Converter]]] = {}


def _decoders(cls: type[Event]) -> list[tuple[str, Converter]]:
    found = _DECODERS.get(cls.__name__)
    if found is None:
        found = [(k, _converter(h)) for k, h in _hints(cls).items()]
        _DECODERS[cls.__name__] = found
    return found


def schema(name: str) -> dict[str, Any]:
    """The JSON Schema of event type ``name``; its title is ``movplan.<name>``."""
    return event_schema.schema(name)


def schema_bytes(name: str) -> bytes:
    """The schema as a log carries it (a test holds it to the frozen file)."""
    return event_schema.schema_bytes(name)
