"""Every event type encodes, validates against its JSON Schema and decodes back equal."""

from __future__ import annotations

import json

import jsonschema
import pytest

from movplan import MemorySink, load_scene, plan
from movplan.codec import CodecError, decode, encode, schema
from movplan.events import EVENT_TYPES, Event

from .conftest import SCENES


def recorded_events() -> list[Event]:
    from movplan import resolve_params

    events: list[Event] = []
    runs = (
        ("paper/fig4", "grid", "chen-hwang"),
        ("paper/fig5", "grid", "chen-hwang"),
        ("paper/fig5", "voronoi", "chen-hwang"),
        ("examples/doorway", "grid", "executable"),
        ("examples/dead-end", "grid", "executable"),  # a pull
        ("examples/jammed-bar", "grid", "executable"),  # a proof that there is no plan
        ("examples/stuck-block", "grid", "executable"),  # an always-covered area
    )
    for name, planner, mode in runs:
        sink = MemorySink()
        scene = load_scene(SCENES / f"{name}.json")
        plan(scene, resolve_params(scene.planner, global_planner=planner, mode=mode), sink=sink)
        events += sink.events
    return events


EVENTS = recorded_events()


def test_the_runs_cover_every_event_type() -> None:
    assert {type(e) for e in EVENTS} == set(EVENT_TYPES)


@pytest.mark.parametrize("kind", EVENT_TYPES, ids=lambda t: t.__name__)
def test_round_trip_and_schema(kind: type[Event]) -> None:
    sch = schema(kind.__name__)
    jsonschema.Draft202012Validator.check_schema(sch)
    assert sch["title"] == f"movplan.{kind.__name__}"
    validator = jsonschema.Draft202012Validator(sch)
    for event in (e for e in EVENTS if type(e) is kind):
        data = encode(event)
        validator.validate(json.loads(data))
        assert decode(kind.__name__, data) == event


def test_schema_rejects_a_wrong_field() -> None:
    event = next(e for e in EVENTS if type(e).__name__ == "SubgoalSampled")
    doc = json.loads(encode(event))
    doc["node_cost"] = "cheap"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(doc, schema("SubgoalSampled"))


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        ('{"step": 1}', "SubgoalPromoted.node: missing"),
        (
            '{"step": 1, "node": 2, "position": [1, 2], "reached_from": 0, "x": 1}',
            "x: unknown field",
        ),
        (
            '{"step": 1, "node": "2", "position": [1, 2], "reached_from": 0}',
            "node: expected an integer",
        ),
        (
            '{"step": 1, "node": 2, "position": [1], "reached_from": 0}',
            "position: expected 2 items",
        ),
        (
            '{"step": 1, "node": 2, "position": [1, true], "reached_from": 0}',
            "position[1]: expected a number",
        ),
        ("[1, 2]", "expected a JSON object"),
        ("{not json", "not valid JSON"),
    ],
)
def test_decode_names_the_offending_field(doc: str, message: str) -> None:
    with pytest.raises(CodecError, match=message.replace("[", r"\[").replace("]", r"\]")):
        decode("SubgoalPromoted", doc)


def test_unknown_event_type_and_non_finite_numbers() -> None:
    with pytest.raises(CodecError, match="unknown event type"):
        decode("Nope", "{}")
    event = next(e for e in EVENTS if type(e).__name__ == "CandidateSequence")
    bad = type(event)(event.step, event.nodes, float("inf"))  # type: ignore[call-arg]
    with pytest.raises(CodecError, match="cannot encode"):
        encode(bad)
    # a NaN deep in a tuple, next to a legitimate null, is refused too
    from movplan.events import ShoveAsideCall

    nested = ShoveAsideCall(3, 0, "box", None, ((0.0, 1.0), (float("nan"), 2.0)), "ok", 1.0)
    with pytest.raises(CodecError, match="cannot encode"):
        encode(nested)
    fine = ShoveAsideCall(3, 0, "box", None, ((0.0, 1.0), (1.5, 2.0)), "ok", 1.0)
    assert decode("ShoveAsideCall", encode(fine)) == fine
