"""Structure rules: message order, sequence numbers, steps, and every message against its schema."""

from __future__ import annotations

import json
from typing import Any

import jsonschema

from movplan.codec import schema_bytes
from movplan.events import (
    BY_NAME,
    RunManifest,
    RunResult,
    SceneLoaded,
)
from movplan.log_format import SCHEMA_PREFIX, clock_of, known_schemas

from ..reader import Log
from .report import Checker


def check_structure(log: Log, ck: Checker) -> None:
    msgs = log.messages
    if not isinstance(msgs[0].event, RunManifest):
        ck.add(msgs[0].sequence, f"first message is {msgs[0].topic}, not /run/manifest")
    if len(msgs) < 2 or not isinstance(msgs[1].event, SceneLoaded):
        ck.add(msgs[min(1, len(msgs) - 1)].sequence, "second message is not /scene")
    if not log.partial and not isinstance(msgs[-1].event, RunResult):
        ck.add(msgs[-1].sequence, f"last message is {msgs[-1].topic}, not /result")
    for kind in (RunManifest, SceneLoaded, RunResult):
        n = sum(isinstance(m.event, kind) for m in msgs)
        if n > 1:
            ck.add(msgs[-1].sequence, f"{n} messages of {kind.topic}, expected one")
    # every other topic's schema is generated from the same annotations as the strict
    # decoder, which has already held each message to it (the event round-trip test checks
    # that the two agree): once the file's schema is shown to be byte for byte this reader's,
    # jsonschema adds nothing there. The contract topics' schemas say more (the plan's
    # motions, the statuses, the scene), so their messages go through jsonschema as well.
    for name, data in log.schemas.items():
        short = name.removeprefix(SCHEMA_PREFIX)
        if short in BY_NAME and data not in known_schemas(short):
            ck.add(0, f"the file's schema {name} is not this reader's")
    validators: dict[str, Any] = {}
    prev_step = -1
    clock = clock_of(msgs[0].event.step, msgs[0].log_time)
    if clock is None:
        ck.add(msgs[0].sequence, "log_time is not the logical step on either clock")
        clock = (0, 0)
    epoch, per_step = clock
    for i, m in enumerate(msgs):
        if m.sequence != i:
            ck.add(m.sequence, f"message {i} has sequence {m.sequence}: sequence broken")
        if m.event.step <= prev_step:
            ck.add(m.sequence, f"step {m.event.step} does not follow step {prev_step}")
        prev_step = m.event.step
        if clock != (0, 0) and m.log_time != epoch + m.event.step * per_step:
            ck.add(m.sequence, "log_time is not the logical step")
        if not isinstance(m.event, RunManifest | SceneLoaded | RunResult):
            continue
        v = validators.get(m.schema)
        if v is None:
            v = jsonschema.Draft202012Validator(inline_refs(json.loads(log.schemas[m.schema])))
            validators[m.schema] = v
        doc = json.loads(m.data)
        if isinstance(m.event, RunResult) and log.schemas[m.schema] == schema_bytes("RunResult"):
            doc = thin_paths(doc)
        err = next(iter(v.iter_errors(doc)), None)
        if err is not None:
            ck.add(m.sequence, f"does not match schema {m.schema}: {err.message}")


def is_point(p: Any) -> bool:
    """The RunResult schema's ``point``: an array of two numbers (JSON booleans are not)."""
    return (
        type(p) is list
        and len(p) == 2
        and type(p[0]) in (int, float)
        and type(p[1]) in (int, float)
    )


def thin_paths(doc: Any) -> Any:
    """The /result document for jsonschema with each motion's path cut to its first point
    once the points after it are seen to be points; as it was where one is not, for
    jsonschema to report. Those points are all one sub-schema (``point``, which a test holds
    this to), and walking them one by one is most of a small log's validation."""
    plan = doc.get("plan") if isinstance(doc, dict) else None
    if not isinstance(plan, list):
        return doc
    thin = []
    for motion in plan:
        path = motion.get("path") if isinstance(motion, dict) else None
        if isinstance(path, list) and len(path) > 1:
            if not all(is_point(p) for p in path[1:]):
                return doc
            motion = {**motion, "path": path[:1]}
        thin.append(motion)
    return {**doc, "plan": thin}


def inline_refs(schema: Any) -> Any:
    """The schema with its local ``#/$defs/...`` references replaced by what they name: the
    same constraints, without a reference lookup per point of a large scene (most of its
    validation time). A reference that would recurse is left as it is."""
    defs = schema.get("$defs", {}) if isinstance(schema, dict) else {}

    def walk(node: Any, seen: frozenset[str]) -> Any:
        if isinstance(node, dict):
            ref = node.get("$ref")
            if isinstance(ref, str) and ref.startswith("#/$defs/") and len(node) == 1:
                name = ref.removeprefix("#/$defs/")
                if name in defs and name not in seen:
                    return walk(defs[name], seen | {name})
            return {k: walk(v, seen) for k, v in node.items()}
        if isinstance(node, list):
            return [walk(v, seen) for v in node]
        return node

    return walk(schema, frozenset())
