"""Confinement: the executable mode's proof, before its search, that one object closes the
way wherever it can be pushed; sound on scenes it must not claim, caught when forged."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from movplan import MemorySink, load_scene, plan, resolve_params
from movplan import task_planner as tp
from movplan.confinement import confinement
from movplan.events import ClearTask, Event, ObjectConfined, RunResult, TaskRoute
from movplan.push import Space
from movplan.scene import Scene, parse_scene
from recorder.mcap_sink import McapSink
from replay.reader import read_log
from replay.validate import validate

from .conftest import SCENES


def run(scene: Scene, **params: Any) -> tuple[Any, list[Event]]:
    sink = MemorySink()
    res = plan(scene, resolve_params(scene.planner, mode="executable", **params), sink=sink)
    return res, sink.events


def report_of(events: list[Event], path: Path) -> list[str]:
    with McapSink(path) as sink:
        for e in events:
            sink.emit(e)
    return [str(v) for v in validate(read_log(path), physical=True).violations]


def room(travel: float, length: float = 7.96) -> Scene:
    """An 8 x 6 room crossed by a bar (left end at 0.02, ``length`` long), its ends held
    in guides ``travel`` above and below it; the robot below, the goal above. A bar short
    of the right wall by more than the robot's diameter leaves a way past its end."""
    lo, hi = 2.8 - travel, 3.2 + travel
    guides = [
        [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
        for x0, x1 in ((0.0, 0.6), (7.4, 8.0))
        for y0, y1 in ((lo - 0.25, lo), (hi, hi + 0.25))
    ]
    doc = {
        "format": "movplan.scene/1",
        "name": "bar-room",
        "workspace": {"min": [0, 0], "max": [8, 6]},
        "robot": {"radius": 0.4, "start": [2, 1.2], "goal": [2, 4.8], "push_capacity": 20},
        "objects": [
            {"id": "guides", "movable": False, "parts": guides},
            {
                "id": "bar",
                "weight": 1.5,
                "parts": [[[0.02, 2.8], [0.02 + length, 2.8], [0.02 + length, 3.2], [0.02, 3.2]]],
            },
            {"id": "crate", "weight": 1.0, "parts": [[[5, 1], [6, 1], [6, 2], [5, 2]]]},
        ],
        "planner": {"cell_size": 0.8, "samples_per_cell": 8, "seed": 0},
    }
    return parse_scene(doc, "bar-room")


def proof(scene: Scene) -> Any:
    prm = resolve_params(scene.planner)
    return confinement(Space(scene, prm.contact_tolerance), scene.robot.start, scene.robot.goal)


def test_a_bar_held_in_its_guides_is_proved_to_close_the_room(tmp_path: Path) -> None:
    scene = load_scene(SCENES / "examples" / "jammed-bar.json")
    res, events = run(scene)
    assert res.status == "no_path"
    confined = [e for e in events if isinstance(e, ObjectConfined)]
    assert [e.object_id for e in confined] == ["bar"]
    # nothing searched: no task state, no subtask
    assert not [e for e in events if isinstance(e, TaskRoute | ClearTask)]
    # the hull holds the bar's own place and its few centimetres of play
    xs = [p[0] for p in confined[0].hull]
    ys = [p[1] for p in confined[0].hull]
    assert min(xs) < 0 < max(xs) and min(ys) < 0 < max(ys)
    assert max(ys) - min(ys) < 0.2
    assert report_of(events, tmp_path / "run.mcap") == []


def test_mog23s_bar_is_proved_to_span_the_room_wherever_it_goes() -> None:
    """The world the search spent its whole budget on (9 s): its L-shaped bar spans the
    room from wall to wall and can move a few decimetres at most."""
    scene = load_scene(SCENES / "bench" / "moghaddam-2016" / "mog23.json")
    got = proof(scene)
    assert got is not None
    assert Space(scene, resolve_params(scene.planner).contact_tolerance).ids[got.obj] == "path810"


def test_a_bar_that_can_be_pushed_out_of_the_way_is_not_claimed() -> None:
    """Without guides the bar can be pushed to the top wall, past the goal: the robot then
    goes under it. The test must see that (it examines every offset, not only the bar's)."""
    scene = load_scene(SCENES / "examples" / "jammed-bar.json")
    doc = dataclasses.replace(scene, objects=tuple(o for o in scene.objects if o.id != "guides"))
    assert proof(doc) is None
    res, _ = run(doc)
    assert res.status == "success"


@pytest.mark.parametrize("name", ["paper/fig2", "paper/fig5", "examples/filled-doorway"])
def test_solvable_scenes_are_not_claimed(name: str) -> None:
    assert proof(load_scene(SCENES / f"{name}.json")) is None


@settings(max_examples=12, deadline=None)
@given(
    # held fast, free to be pushed past the goal, or anywhere between
    travel=st.one_of(st.floats(0.0, 0.05), st.floats(2.3, 2.5), st.floats(0.0, 2.5)),
    length=st.floats(6.0, 7.96),
)
def test_a_claim_is_never_made_where_the_search_finds_a_plan(travel: float, length: float) -> None:
    """Soundness: bars of random length in guides of random play (from about 2.3 up the bar
    can be pushed past the goal, and the robot goes under it). Where the proof claims, the
    search with the proof switched off must find no plan either."""
    scene = room(travel, length)
    claimed = proof(scene) is not None
    with pytest.MonkeyPatch.context() as m:
        m.setattr(tp, "confinement", lambda *a: None)
        res, _ = run(scene, max_subtasks=40)
    if claimed:
        assert res.status != "success"
    if length > 7.96 - 1e-9 and travel < 0.01:
        # held fast: the proof is what makes it quick
        assert claimed


def _forge(events: list[Event], change: Any) -> list[Event]:
    return [c for c in (change(e) for e in events) if c is not None]


def test_a_confinement_claimed_of_a_scene_that_does_not_prove_it_is_caught(
    tmp_path: Path,
) -> None:
    """A doorway run cut after its scene, with a proof that its crate closes the way and a
    no_path result: consistent, and false."""
    scene = load_scene(SCENES / "examples" / "doorway.json")
    _, events = run(scene)
    head = [e for e in events if not isinstance(e, TaskRoute | ClearTask)][:2]
    result = next(e for e in events if isinstance(e, RunResult))
    lie = ObjectConfined(head[-1].step + 1, "crate", ((0.0, 0.0), (0.1, 0.0), (0.0, 0.1)), 1)
    fake = dataclasses.replace(
        result, step=lie.step + 1, status="no_path", plan=(), final_offsets={}
    )
    found = report_of([*head, lie, fake], tmp_path / "lie.mcap")
    assert any("does not prove 'crate' confined" in v for v in found), found


def test_a_plan_after_a_proof_that_there_is_none_is_caught(tmp_path: Path) -> None:
    """A proof inserted before a solved run's search: the task states after it, and its
    success, contradict it."""
    scene = load_scene(SCENES / "examples" / "doorway.json")
    _, events = run(scene)
    first = next(e for e in events if isinstance(e, TaskRoute))

    def insert(e: Event) -> Event:
        if e is first:
            return ObjectConfined(e.step, "crate", ((0.0, 0.0),), 1)
        return e

    found = report_of(_forge(events, insert), tmp_path / "both.mcap")
    assert any("does not prove" in v for v in found), found
    assert any("proved to have no plan" in v for v in found), found


def test_a_proof_naming_an_immovable_is_caught(tmp_path: Path) -> None:
    scene = load_scene(SCENES / "examples" / "jammed-bar.json")
    _, events = run(scene)

    def rename(e: Event) -> Event:
        return dataclasses.replace(e, object_id="guides") if isinstance(e, ObjectConfined) else e

    found = report_of(_forge(events, rename), tmp_path / "wall.mcap")
    assert any("not a movable object" in v for v in found), found


def test_every_view_draws_where_the_confined_object_can_go(tmp_path: Path) -> None:
    """rerun, Foxglove and the filmstrip each draw the proof: the object swept over the hull
    of its offsets, which holds the bar where it stands."""
    import xml.etree.ElementTree as ET

    import shapely

    from replay.render import frames_of, render_svg

    scene = load_scene(SCENES / "examples" / "jammed-bar.json")
    _, events = run(scene)
    paths, entities = _drawn(events)
    assert "/world/confined" in paths
    assert "confined/bar/0" in entities

    _, frames = frames_of(read_log(_record(events, tmp_path / "run.mcap")))
    proof = [f for f in frames if f.confined]
    assert len(proof) == 1 and "bar" in proof[0].caption
    outline = shapely.Polygon(proof[0].confined[0])
    bar = shapely.Polygon(next(o for o in scene.objects if o.id == "bar").parts[0])
    # the play: 5 cm each way in the guides, and the margins the pushes keep
    assert outline.covers(bar) and outline.area < bar.area * 1.5
    root = ET.fromstring(render_svg(read_log(tmp_path / "run.mcap")))
    assert any(
        p.get("stroke") == "#dc1e1e" for p in root.iter("{http://www.w3.org/2000/svg}polygon")
    )


def test_a_proof_naming_an_object_the_scene_lacks_is_drawn_as_nothing(tmp_path: Path) -> None:
    """A damaged log whose proof names no object of its scene: the validator says so, and
    the views draw the proof's caption but no outline, in place of a traceback."""
    import xml.etree.ElementTree as ET

    from recorder.foxglove_view import SCENE_TOPIC, View
    from replay.render import frames_of, render_svg

    scene = load_scene(SCENES / "examples" / "jammed-bar.json")
    _, events = run(scene)

    def rename(e: Event) -> Event:
        return dataclasses.replace(e, object_id="nope") if isinstance(e, ObjectConfined) else e

    forged = _forge(events, rename)
    found = report_of(forged, tmp_path / "nope.mcap")
    assert any("'nope' is confined, but it is not a movable object" in v for v in found), found
    log = read_log(tmp_path / "nope.mcap")
    _, frames = frames_of(log)
    proof = [f for f in frames if "nope" in f.caption]
    assert len(proof) == 1 and proof[0].confined == []
    root = ET.fromstring(render_svg(log))
    assert not any(
        p.get("stroke") == "#dc1e1e" for p in root.iter("{http://www.w3.org/2000/svg}polygon")
    )
    view = View()
    drawn = [msg for ev in forged for topic, msg in view.draw(ev) if topic == SCENE_TOPIC]
    assert not [e.id for m in drawn for e in m.entities if e.id.startswith("confined/")]


def _drawn(events: list[Event]) -> tuple[list[str], list[str]]:
    """The entity paths rerun's drawer logs and the entity ids of Foxglove's view."""
    from recorder.foxglove_view import SCENE_TOPIC, View
    from recorder.rerun_drawer import RerunDrawer

    from .test_consumers import _Recording

    rec = _Recording()
    drawer = RerunDrawer(rec, live=False)  # type: ignore[arg-type]
    for ev in events:
        drawer.draw(ev)
    view = View()
    drawn = [msg for ev in events for topic, msg in view.draw(ev) if topic == SCENE_TOPIC]
    return list(rec.paths), [e.id for m in drawn for e in m.entities]


def _record(events: list[Event], path: Path) -> Path:
    with McapSink(path) as sink:
        for e in events:
            sink.emit(e)
    return path


def test_the_summary_says_why_there_is_no_plan() -> None:
    """The proof's object on a confined run; on a search that ends without a plan, how
    many subtasks it made and the object that blocked its routes most."""
    from .conftest import movplan

    r = movplan("plan", str(SCENES / "examples" / "jammed-bar.json"), "--mode", "executable")
    assert r.returncode == 1
    assert "why        bar stands between the robot and the goal" in r.stdout
    fig5 = str(SCENES / "paper" / "fig5.json")
    r = movplan("plan", fig5, "--mode", "executable", "-p", "max_subtasks=5")
    assert r.returncode == 1 and "budget_exhausted" in r.stdout
    assert "why        5 subtasks found no plan" in r.stdout and "by t-shape" in r.stdout


# always-covered areas ------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(
    travel=st.floats(0.0, 0.6),
    length=st.one_of(st.just(7.96), st.floats(6.0, 7.96)),
    seed=st.integers(0, 2**32 - 1),
)
def test_an_always_covered_area_is_covered_at_every_offset_the_bar_can_reach(
    travel: float, length: float, seed: int
) -> None:
    """Soundness of ``always_covered``: at offsets drawn from those the bar can reach among
    the immovables, the bar grown (as the robot touches it) holds every area claimed."""
    import numpy as np
    import shapely

    from movplan.confinement import ROBOT_SLACK, always_covered, bounded_offsets

    scene = room(travel, length)
    sp = Space(scene, resolve_params(scene.planner).contact_tolerance)
    offsets = bounded_offsets(sp)
    covered = always_covered(sp, offsets)
    bar = sp.ids.index("bar")
    rng = np.random.default_rng(seed)
    for c in covered:
        reach = offsets[c.obj]
        x0, y0, x1, y1 = reach.bounds
        drawn = rng.uniform((x0, y0), (x1, y1), size=(200, 2))
        drawn = drawn[shapely.contains_xy(reach, drawn[:, 0], drawn[:, 1])][:20]
        grow = sp.r - ROBOT_SLACK * sp.tol
        for o in [*drawn, *shapely.get_coordinates(reach.exterior)]:
            grown = shapely.Polygon(sp.part_coords[c.obj][0] + o).buffer(grow, quad_segs=8)
            for area in c.areas:
                assert grown.buffer(1e-9).covers(shapely.Polygon(area))
    # wall to wall in guides of little play, the bar keeps a stretch of the room covered
    if length > 7.96 - 1e-9 and travel < 0.3:
        assert [c.obj for c in covered] == [bar]


def test_a_route_keeps_out_of_where_a_stuck_block_always_is(tmp_path: Path) -> None:
    """stuck-block: the heavy block in the U reaches across the top corridor wherever it is
    pushed. Its always-covered area is logged before the search, the first route goes
    under the U through the light box, and one subtask (push the box aside) is the plan.
    Routing through the block instead (``ALWAYS_COVERED`` off) takes four subtasks, the
    first three on the block. The log validates physically."""
    import shapely

    from movplan.events import AlwaysCovered

    scene = load_scene(SCENES / "examples" / "stuck-block.json")
    res, events = run(scene)
    covered = [e for e in events if isinstance(e, AlwaysCovered)]
    assert [e.object_id for e in covered] == ["block"]
    first = next(e for e in events if isinstance(e, TaskRoute))
    assert events.index(covered[0]) < events.index(first)
    areas = shapely.union_all([shapely.Polygon(a) for a in covered[0].areas])
    routes = [e for e in events if isinstance(e, TaskRoute) and e.path]
    assert not any(shapely.LineString(e.path).intersects(areas) for e in routes)
    assert first.blockers == ("box",)
    assert res.status == "success" and res.counters["clear_tasks"] == 1
    assert report_of(events, tmp_path / "run.mcap") == []
    with pytest.MonkeyPatch.context() as m:
        m.setattr(tp, "ALWAYS_COVERED", False)
        res, events = run(scene)
    assert not any(isinstance(e, AlwaysCovered) for e in events)
    subtasks = [e.object_id for e in events if isinstance(e, ClearTask)]
    assert res.status == "success" and subtasks[:3] == ["block"] * 3 and len(subtasks) == 4


def test_forged_always_covered_areas_are_caught(tmp_path: Path) -> None:
    """An area moved, one after the search began, one claimed of an immovable, a route
    through one, and one the scene does not give: each is a violation."""
    from movplan.events import AlwaysCovered

    scene = load_scene(SCENES / "examples" / "stuck-block.json")
    _, events = run(scene)
    cover = next(e for e in events if isinstance(e, AlwaysCovered))

    def shifted(e: Event) -> Event:
        if not isinstance(e, AlwaysCovered):
            return e
        area = tuple((x + 0.3, y) for x, y in e.areas[0])
        return dataclasses.replace(e, areas=(area, *e.areas[1:]))

    found = report_of(_forge(events, shifted), tmp_path / "moved.mcap")
    assert any("does not give the always-covered areas of 'block'" in v for v in found), found

    def late(e: Event) -> Event | None:
        return None if isinstance(e, AlwaysCovered) else e

    events_late = _forge(events, late)
    at = next(i for i, e in enumerate(events_late) if isinstance(e, ClearTask))
    events_late.insert(at, cover)
    found = report_of(events_late, tmp_path / "late.mcap")
    assert any("always-covered area after the search began" in v for v in found), found

    def wall(e: Event) -> Event:
        return dataclasses.replace(e, object_id="u-base") if isinstance(e, AlwaysCovered) else e

    found = report_of(_forge(events, wall), tmp_path / "wall.mcap")
    assert any("'u-base' covers areas, but it is not a movable object" in v for v in found)

    def entering(e: Event) -> Event:
        # the first route moved onto a straight line from s to t, through the block
        if isinstance(e, TaskRoute) and e.node == 0:
            return dataclasses.replace(e, path=(e.path[0], e.path[-1]))
        return e

    found = report_of(_forge(events, entering), tmp_path / "enters.mcap")
    assert any("task state 0's route enters where 'block' always stands" in v for v in found)

    doorway = load_scene(SCENES / "examples" / "doorway.json")
    _, plain = run(doorway)
    claimed = [plain[0], plain[1], dataclasses.replace(cover, object_id="box"), *plain[2:]]
    found = report_of(claimed, tmp_path / "claimed.mcap")
    assert any("does not give the always-covered areas of 'box'" in v for v in found), found


def test_every_view_draws_the_always_covered_areas(tmp_path: Path) -> None:
    import xml.etree.ElementTree as ET

    from replay.render import frames_of, render_svg

    scene = load_scene(SCENES / "examples" / "stuck-block.json")
    _, events = run(scene)
    paths, entities = _drawn(events)
    assert "/world/always_covered/block" in paths
    assert "always_covered/block/0" in entities
    log = read_log(_record(events, tmp_path / "run.mcap"))
    _, frames = frames_of(log)
    assert frames[0].covered and not any(f.covered for f in frames[1:])
    root = ET.fromstring(render_svg(log))
    assert any(p.get("fill") == "#b8860b" for p in root.iter("{http://www.w3.org/2000/svg}polygon"))


def test_a_route_does_not_step_over_an_area_thinner_than_the_lattice() -> None:
    """A covered strip 2 cm thick across most of a room, between two rows of the lattice:
    closing its points alone closes none, so the edges across it are closed too, and the
    route goes round its end."""
    import math

    import shapely

    from movplan.local_planner import Context

    doc = {
        "format": "movplan.scene/1",
        "name": "strip",
        "workspace": {"min": [0, 0], "max": [10, 6]},
        "robot": {"radius": 0.4, "start": [5.0, 1.0], "goal": [5.0, 5.0]},
        "objects": [],
    }
    scene = parse_scene(doc, "strip")
    prm = resolve_params(scene.planner, mode="executable")
    planner = tp.TaskPlanner(scene, prm, Context(prm, MemorySink(), math.inf))
    strip = shapely.box(0.0, 2.99, 8.0, 3.01)
    assert not shapely.contains_xy(strip, planner.map.pts[:, 0], planner.map.pts[:, 1]).any()
    planner.map.fix([strip])
    found = planner.route()
    assert found is not None
    path, _ = found
    assert not shapely.LineString(path).intersects(strip)
    assert max(x for x, _ in path) > 8.0


def test_mog23_has_no_plan_even_for_the_disk_inside_its_square_robot() -> None:
    """The Moghaddam worlds' robots are squares, converted to the disk about them
    (``../shared/corpus/README.md``). mog23's bar closes the way even for the disk inside
    the square (radius over sqrt 2): a square robot, which holds that disk, has no plan
    either while objects only translate. What would solve mog23 is turning the bar."""
    import math

    doc = load_scene(SCENES / "bench" / "moghaddam-2016" / "mog23.json").document
    doc["robot"]["radius"] /= math.sqrt(2.0)
    scene = parse_scene(doc, "mog23-inscribed")
    found = proof(scene)
    assert found is not None
    assert scene.objects[found.obj].movable
