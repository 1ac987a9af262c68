"""The executable mode's search widens its branching when it runs dry (``SearchBroadened``):
it solves what the narrow search exhausts, goes over exactly the states it expanded, and a
log that claims a widening the search did not make is caught."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import pytest

from movplan import MemorySink, load_scene, plan, resolve_params
from movplan import task_planner as tp
from movplan.events import ClearTask, Event, RunResult, SearchBroadened, TaskRoute
from movplan.scene import Scene, oriented, parse_scene, reversed_task
from recorder.mcap_sink import McapSink
from replay.reader import read_log
from replay.validate import validate

from .conftest import SCENES


def run(scene: Scene, **params: Any) -> tuple[Any, list[Event]]:
    sink = MemorySink()
    res = plan(scene, resolve_params(scene.planner, mode="executable", **params), sink=sink)
    return res, sink.events


def violations(events: list[Event], path: Path) -> list[str]:
    with McapSink(path) as sink:
        for e in events:
            sink.emit(e)
    return [str(v) for v in validate(read_log(path), physical=True).violations]


def mog17_reversed() -> Scene:
    """Moghaddam's world 17 turned (transposed, mirrored both ways) with start and goal
    swapped: the narrow search expands all 25 states it makes and finds no plan."""
    doc = json.loads((SCENES / "bench" / "moghaddam-2016" / "mog17.json").read_text())
    return parse_scene(oriented(reversed_task(doc), "txy"), "mog17-reversed-txy")


@pytest.fixture(scope="module")
def widened() -> tuple[Any, list[Event]]:
    return run(mog17_reversed())


def test_the_widened_search_solves_what_the_narrow_one_exhausts(
    widened: tuple[Any, list[Event]], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setattr(tp, "BROADEN", 0)
    narrow, narrow_events = run(mog17_reversed())
    assert narrow.status == "no_path"
    assert not [e for e in narrow_events if isinstance(e, SearchBroadened)]
    res, events = widened
    assert res.status == "success"
    (wide,) = [e for e in events if isinstance(e, SearchBroadened)]
    assert wide.breadth == 1
    # the first pass is the narrow search itself, event for event
    before = events[: events.index(wide)]
    assert [e for e in before if isinstance(e, ClearTask)] == [
        e for e in narrow_events if isinstance(e, ClearTask)
    ]
    assert violations(events, tmp_path / "wide.mcap") == []


def test_the_widening_goes_over_the_states_expanded_and_makes_only_new_ones(
    widened: tuple[Any, list[Event]],
) -> None:
    _, events = widened
    (wide,) = [e for e in events if isinstance(e, SearchBroadened)]
    at = events.index(wide)
    first = [e for e in events[:at] if isinstance(e, ClearTask)]
    assert list(wide.states) == [e.node for e in first]
    made = {c for e in first for c in e.children}
    again = [e for e in events[at:] if isinstance(e, ClearTask) and e.node in wide.states]
    assert again, "no state was expanded again"
    for e in again:
        assert not made & set(e.children)
    # every state routed before the widening was expanded: the search had run dry
    routed = {e.node for e in events[:at] if isinstance(e, TaskRoute) and e.path}
    assert routed <= set(wide.states)


def test_a_search_that_finds_a_plan_never_widens() -> None:
    _, events = run(load_scene(SCENES / "examples" / "dead-end.json"))
    assert next(e for e in events if isinstance(e, RunResult)).status == "success"
    assert not [e for e in events if isinstance(e, SearchBroadened)]


def _forge(events: list[Event], f: Any) -> list[Event]:
    out = []
    for e in events:
        g = f(e)
        if g is not None:
            out.append(g)
    return out


def test_a_state_expanded_twice_without_a_widening_is_caught(
    widened: tuple[Any, list[Event]], tmp_path: Path
) -> None:
    _, events = widened
    found = violations(
        _forge(events, lambda e: None if isinstance(e, SearchBroadened) else e),
        tmp_path / "twice.mcap",
    )
    assert any("expanded without a route, or twice" in v for v in found), found


def test_a_widening_with_the_wrong_breadth_or_states_is_caught(
    widened: tuple[Any, list[Event]], tmp_path: Path
) -> None:
    _, events = widened

    def skip_a_breadth(e: Event) -> Event:
        return dataclasses.replace(e, breadth=2) if isinstance(e, SearchBroadened) else e

    found = violations(_forge(events, skip_a_breadth), tmp_path / "breadth.mcap")
    assert any("widened to breadth 2 from breadth 0" in v for v in found), found

    wide = next(e for e in events if isinstance(e, SearchBroadened))
    at = events.index(wide)
    again = next(e.node for e in events[at:] if isinstance(e, ClearTask) and e.node in wide.states)

    def drop_a_state(e: Event) -> Event:
        if isinstance(e, SearchBroadened):
            return dataclasses.replace(e, states=tuple(n for n in e.states if n != again))
        return e

    found = violations(_forge(events, drop_a_state), tmp_path / "states.mcap")
    assert any("not those it expanded since" in v for v in found), found
    # and the state left out, expanded again all the same
    assert any("expanded without a route, or twice" in v for v in found), found


def test_a_widening_before_the_search_ran_dry_is_caught(
    widened: tuple[Any, list[Event]], tmp_path: Path
) -> None:
    """The widening moved before the first pass's last expansion, naming the states
    expanded by then: a state routed and waiting in the queue had not been expanded."""
    _, events = widened
    wide = next(e for e in events if isinstance(e, SearchBroadened))
    rest = [e for e in events if e is not wide]
    last = max(i for i, e in enumerate(rest[: events.index(wide)]) if isinstance(e, ClearTask))
    early = [e.node for e in rest[:last] if isinstance(e, ClearTask)]
    forged = [*rest[:last], dataclasses.replace(wide, states=tuple(early)), *rest[last:]]
    found = violations(forged, tmp_path / "early.mcap")
    assert any("never expanded" in v for v in found), found


def test_every_view_says_the_search_widened(
    widened: tuple[Any, list[Event]], tmp_path: Path
) -> None:
    """rerun's text log, Foxglove's log topic and the filmstrip's last caption each say it."""
    from recorder.foxglove_view import LOG_TOPIC, View
    from recorder.rerun_drawer import RerunDrawer
    from replay.render import frames_of

    from .test_consumers import _Recording

    _, events = widened
    drawer = RerunDrawer(_Recording(), live=False)  # type: ignore[arg-type]
    said: list[str] = []
    drawer.text = lambda msg, level="INFO": said.append(msg)  # type: ignore[method-assign]
    for ev in events:
        drawer.draw(ev)
    assert any("widens to breadth 1" in t for t in said), said[-5:]
    view = View()
    logged = [m.message for ev in events for topic, m in view.draw(ev) if topic == LOG_TOPIC]
    assert any("widens to breadth 1" in t for t in logged)
    with McapSink(tmp_path / "run.mcap") as sink:
        for e in events:
            sink.emit(e)
    _, frames = frames_of(read_log(tmp_path / "run.mcap"))
    assert frames[-1].caption.endswith("(search widened 1x)"), frames[-1].caption
