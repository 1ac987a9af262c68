"""The executable mode (#18): its plans are executed pushes, its logs validate by their own
rules (plain and --physical), forged logs are caught, and the paper mode is untouched."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from movplan import MemorySink, load_scene, plan, resolve_params
from movplan.events import (
    ClearTask,
    Event,
    GridBuilt,
    ObjectMoved,
    PullMade,
    PushMade,
    RobotMoved,
    TaskRoute,
)
from movplan.geometry import generalized_distance
from movplan.local_planner import Context
from movplan.params import from_manifest
from movplan.push import CONTACT_CONE, Space
from movplan.scene import parse_scene
from movplan.task_planner import Node, Region, TaskPlanner
from movplan.testing import assert_runs_equal
from movplan.world import World
from recorder.mcap_sink import McapSink
from replay.reader import read_log
from replay.validate import remote_pushes, validate

from .conftest import SCENES

SOLVED = ["examples/doorway", "examples/filled-doorway", "paper/fig2", "paper/fig3", "paper/fig4"]


def run(name: str, **params: Any) -> tuple[Any, list[Event]]:
    scene = load_scene(SCENES / f"{name}.json")
    sink = MemorySink()
    res = plan(scene, resolve_params(scene.planner, mode="executable", **params), sink=sink)
    return res, sink.events


def record(events: list[Event], path: Path) -> Path:
    with McapSink(path) as sink:
        for e in events:
            sink.emit(e)
    return path


@pytest.mark.parametrize("name", SOLVED)
def test_solved_and_every_motion_is_a_push_the_robot_drives(name: str, tmp_path: Path) -> None:
    res, events = run(name)
    assert res.status == "success"
    log = read_log(record(events, tmp_path / "run.mcap"))
    report = validate(log, physical=True)
    assert report.ok, [str(v) for v in report.violations]
    assert remote_pushes(log) == []
    pushes = [e for e in events if isinstance(e, PushMade)]
    pulls = [e for e in events if isinstance(e, PullMade)]
    moves = [e for e in events if isinstance(e, ObjectMoved)]
    # every object motion belongs to a push or a pull, and the robot makes each one
    assert len(moves) == sum(len(p.chain) for p in pushes) + len(pulls) > 0
    robot = [e for e in events if isinstance(e, RobotMoved)]
    assert sum(e.purpose == "push" for e in robot) == len(pushes)
    assert sum(e.purpose == "pull" for e in robot) == len(pulls)
    assert res.counters["pushes"] == len(pushes) and res.counters["pulls"] == len(pulls)
    assert not any(isinstance(e, GridBuilt) for e in events)


def test_the_filled_doorway_box_leaves_the_doorway_and_stays_short_of_the_goal() -> None:
    res, _ = run("examples/filled-doorway")
    dx, dy = res.final_offsets["box"]
    assert res.status == "success"
    # out of the doorway (1 m deep), either way, and not pushed on past the goal's row (y 6)
    assert 1.0 < abs(dy) < 3.0 and abs(dx) < 1.5
    # a robot that only pushes does it too
    res, _ = run("examples/filled-doorway", manipulation="push")
    dx, dy = res.final_offsets["box"]
    assert res.status == "success" and 1.0 < dy < 3.0 and abs(dx) < 1.5


def run_closet(manipulation: str) -> tuple[Any, list[Event]]:
    """``examples/dead-end``: a box fills the mouth of a dead-end corridor with the goal at
    its end; pushed in, it only moves the dead end nearer."""
    return run("examples/dead-end", manipulation=manipulation)


def test_a_box_in_a_dead_end_is_dragged_out_by_a_robot_that_pulls(tmp_path: Path) -> None:
    res, _ = run_closet("push")
    assert res.status == "no_path"
    res, events = run_closet("push-pull")
    assert res.status == "success"
    pulls = [e for e in events if isinstance(e, PullMade)]
    assert pulls and res.counters["pulls"] == len(pulls)
    # out of the corridor (its mouth at x 4), towards the robot's side
    assert res.final_offsets["box"][0] < -1.0
    log = read_log(record(events, tmp_path / "run.mcap"))
    report = validate(log, physical=True)
    assert report.ok, [str(v) for v in report.violations]
    assert log.manifest is not None and log.manifest.params["manipulation"] == "push-pull"


def test_an_executable_manifest_from_before_pulls_reads_as_push_only() -> None:
    recorded = resolve_params({}, mode="executable").manifest()
    del recorded["manipulation"]
    assert from_manifest(recorded).manipulation == "push"
    paper = resolve_params({}).manifest()
    assert "manipulation" not in paper and from_manifest(paper).mode == "chen-hwang"


def test_the_paper_figures_keep_the_paper_choices() -> None:
    """Fig. 2: the lighter triangle is the one moved; Fig. 4: the robot pushes through the
    wider passage (the triangle), not the L-shaped object; Fig. 3: only light crates move."""
    res2, _ = run("paper/fig2")
    moved2 = {m.id for m in res2.motions if m.kind == "object"}
    assert moved2 == {"triangle"}
    res4, _ = run("paper/fig4")
    moved4 = {m.id for m in res4.motions if m.kind == "object"}
    assert moved4 == {"triangle"}
    # Fig. 3: the S-shaped path, the heavy L-shapes left where they stand
    res3, _ = run("paper/fig3")
    moved3 = {m.id for m in res3.motions if m.kind == "object"}
    assert moved3 and all(i.startswith("crate") for i in moved3)
    assert res3.final_offsets["l-top"] == res3.final_offsets["l-bottom"] == (0.0, 0.0)


def test_same_scene_and_seed_give_the_same_events() -> None:
    _, a = run("paper/fig4")
    _, b = run("paper/fig4")
    assert_runs_equal(a, b)  # exactly, the wall clock aside


def test_a_search_that_finds_nothing_ends_cleanly_and_validates(tmp_path: Path) -> None:
    res, events = run("paper/fig5", max_subtasks=5)
    assert res.status in ("no_path", "budget_exhausted")
    assert res.motions == ()
    report = validate(read_log(record(events, tmp_path / "run.mcap")), physical=True)
    assert report.ok, [str(v) for v in report.violations]


def test_the_paper_mode_manifest_has_no_executable_knobs() -> None:
    scene = load_scene(SCENES / "paper" / "fig2.json")
    sink = MemorySink()
    plan(scene, sink=sink)
    manifest = sink.events[0]
    assert "mode" not in manifest.params and "max_subtasks" not in manifest.params  # type: ignore[attr-defined]
    assert not any(
        isinstance(e, TaskRoute | PushMade | RobotMoved | ClearTask) for e in sink.events
    )


def test_global_with_the_executable_mode_is_refused() -> None:
    import subprocess
    import sys

    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "movplan",
            "plan",
            str(SCENES / "paper" / "fig2.json"),
            "--mode",
            "executable",
            "--global",
            "voronoi",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 2 and "--global" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


# forged logs ------------------------------------------------------------------------------


def forged(events: list[Event], tmp_path: Path, change: Any) -> list[str]:
    out = [change(e) for e in events]
    report = validate(read_log(record([e for e in out if e is not None], tmp_path / "f.mcap")))
    return [str(v) for v in report.violations]


def moved(p: tuple[float, float]) -> tuple[float, float]:
    """A point 0.5 back along x: where the forged remote pushes and pulls are made from."""
    return (p[0] - 0.5, p[1])


def test_a_push_from_away_is_a_remote_push(tmp_path: Path) -> None:
    """The robot's approach, the push's contact and its push motion all moved 0.5 back:
    consistent with each other, but the robot touches nothing it drives."""
    _, events = run("examples/doorway")

    def away(e: Event) -> Event:
        if isinstance(e, PushMade):
            return dataclasses.replace(e, contact=moved(e.contact))
        if isinstance(e, RobotMoved) and e.purpose == "approach":
            return dataclasses.replace(e, path=(*e.path[:-1], moved(e.path[-1])))
        if isinstance(e, RobotMoved) and e.purpose == "push":
            return dataclasses.replace(e, path=tuple(moved(p) for p in e.path))
        return e

    found = forged(events, tmp_path, away)
    assert any("remote push" in v for v in found), found


def test_a_pull_from_away_is_a_remote_pull(tmp_path: Path) -> None:
    _, events = run_closet("push-pull")
    first = next(e for e in events if isinstance(e, PullMade))

    def away(e: Event) -> Event:
        # the first pull's contact, the approach to it and its motion, 0.5 away: consistent
        # with each other, but the robot holds nothing
        if e is first:
            return dataclasses.replace(first, contact=moved(first.contact))
        if isinstance(e, RobotMoved) and e.step == first.step - 1 and e.purpose == "approach":
            return dataclasses.replace(e, path=(*e.path[:-1], moved(e.path[-1])))
        if isinstance(e, RobotMoved) and e.step == first.step + 1:
            return dataclasses.replace(e, path=tuple(moved(p) for p in e.path))
        return e

    found = forged(events, tmp_path, away)
    assert any("remote pull" in v for v in found), found


def test_a_pulled_object_moving_before_the_robot_is_caught(tmp_path: Path) -> None:
    _, events = run_closet("push-pull")
    k = next(i for i, e in enumerate(events) if isinstance(e, PullMade))
    robot, obj = events[k + 1], events[k + 2]
    assert isinstance(robot, RobotMoved) and robot.purpose == "pull"
    assert isinstance(obj, ObjectMoved)
    swapped = [*events[: k + 1], obj, robot, *events[k + 3 :]]
    found = forged(swapped, tmp_path, lambda e: e)
    assert any("before the robot that pulls it" in v for v in found), found


def test_an_object_moved_with_no_push_is_caught(tmp_path: Path) -> None:
    _, events = run("examples/doorway")
    found = forged(events, tmp_path, lambda e: None if isinstance(e, PushMade) else e)
    assert any("outside any push" in v for v in found), found


def test_a_member_moving_by_another_shift_is_caught(tmp_path: Path) -> None:
    _, events = run("examples/doorway")

    def skew(e: Event) -> Event:
        if isinstance(e, ObjectMoved):
            (x0, y0), (x1, y1) = e.path
            path = ((x0, y0), (x1 * 0.5, y1 * 0.5))
            return dataclasses.replace(e, path=path, path_length=math.dist(*path))
        return e

    found = forged(events, tmp_path, skew)
    assert any("by the push's shift" in v for v in found), found


def test_a_chain_over_the_push_capacity_is_caught(tmp_path: Path) -> None:
    _, events = run("examples/doorway")

    def heavy(e: Event) -> Event:
        if isinstance(e, PushMade):
            return dataclasses.replace(e, chain_weight=e.chain_weight + 100)
        return e

    found = forged(events, tmp_path, heavy)
    assert any("chain weighs" in v for v in found), found


def test_a_route_that_no_expansion_made_is_caught(tmp_path: Path) -> None:
    _, events = run("paper/fig2")
    later = [e for e in events if isinstance(e, TaskRoute)][1:]
    assert later

    def orphan(e: Event) -> Event:
        if isinstance(e, TaskRoute) and e is later[0]:
            return dataclasses.replace(e, parent=e.parent + 1000)
        return e

    found = forged(events, tmp_path, orphan)
    assert any("was not made by expanding" in v for v in found), found


def test_a_paper_event_in_an_executable_run_is_caught(tmp_path: Path) -> None:
    _, events = run("examples/doorway")
    grid = GridBuilt(0, (0.0, 0.0), 1.0, 1, 1)

    def insert(e: Event) -> Event:
        if isinstance(e, ClearTask):
            return dataclasses.replace(grid, step=e.step)  # the same step, in its place
        return e

    found = forged(events, tmp_path, insert)
    assert any("is no event of a executable run" in v for v in found), found


# the push geometry ------------------------------------------------------------------------


def room(name: str, objects: list[dict[str, Any]], goal: tuple[float, float] = (9, 9)) -> Any:
    """A 10 m square room with ``objects``, the robot (radius 0.3) from (1, 1) to ``goal``."""
    doc = {
        "format": "movplan.scene/1",
        "name": name,
        "workspace": {"min": [0, 0], "max": [10, 10]},
        "robot": {"radius": 0.3, "start": [1, 1], "goal": list(goal)},
        "objects": objects,
    }
    return parse_scene(json.loads(json.dumps(doc)), name)


def box_scene(w: float, h: float, angle: float) -> Any:
    poly = shapely.affinity.rotate(shapely.box(-w / 2, -h / 2, w / 2, h / 2), angle)
    pts = [list(map(float, p)) for p in shapely.get_coordinates(shapely.orient_polygons(poly))[:-1]]
    pts = [[x + 5.0, y + 5.0] for x, y in pts]
    return room("box", [{"id": "b", "weight": 1.0, "parts": [pts]}])


@settings(max_examples=40, deadline=None)
@given(
    w=st.floats(0.3, 2.0),
    h=st.floats(0.3, 2.0),
    angle=st.floats(0, 180),
    heading=st.floats(0, 2 * math.pi),
)
def test_contacts_touch_the_object_from_behind(
    w: float, h: float, angle: float, heading: float
) -> None:
    scene = box_scene(w, h, angle)
    space = Space(scene, 0.01)
    u = np.array([math.cos(heading), math.sin(heading)])
    shape = space.placed(0)
    for c in space.contacts(0, u, 0.05):
        gap = shape.distance(shapely.Point(c)) - 0.3
        # at the robot's radius, within the tolerance
        assert abs(gap) <= 0.01
        # and behind it: the way in is within the contact cone of the push
        foot = np.asarray(
            shapely.get_coordinates(shapely.shortest_line(shapely.Point(c), shape))[1]
        )
        way = (foot - np.asarray(c)) / np.hypot(*(foot - np.asarray(c)))
        assert float(way @ u) >= math.cos(math.radians(CONTACT_CONE)) - 1e-9


@pytest.mark.parametrize("n", [8, 16, 32, 48])
def test_the_headings_are_closed_under_the_squares_symmetries_exactly(n: int) -> None:
    """Mirrored along x, along y, and transposed, the headings are the headings, bit for
    bit: a world turned meets the same headings turned. Evenly spaced and unit long."""
    from movplan.task_planner import square_headings

    hs = square_headings(n)
    assert len(set(hs)) == n
    for f in (lambda x, y: (-x + 0.0, y), lambda x, y: (x, -y + 0.0), lambda x, y: (y, x)):
        assert {f(x, y) for x, y in hs} == set(hs)
    for k, (x, y) in enumerate(hs):
        assert math.hypot(x, y) == pytest.approx(1.0, abs=1e-15)
        assert math.atan2(y, x) % (2 * math.pi) == pytest.approx(2 * math.pi * k / n, abs=1e-12)
    with pytest.raises(ValueError):
        square_headings(12)


@pytest.mark.parametrize("k", [2, 6, 10, 14])
def test_a_diagonal_push_takes_both_faces_on_the_cones_edge_alike(k: int) -> None:
    """An axis-parallel box and a diagonal heading (k of 16): both faces behind it meet the
    push exactly on the cone's edge, and both give contacts, as many each (to the one the
    outline's sampling may add), as the box's mirror image would: sin(pi/4) and cos(pi/4)
    round apart in doubles."""
    space = Space(box_scene(1.0, 1.0, 0.0), 0.01)
    a = 2 * math.pi * k / 16
    # computed directly, not by square_headings, whose diagonals are exact: the cone must
    # take any heading on its edge alike, rounded either way
    u = np.array([math.cos(a), math.sin(a)])
    centre = np.array([5.0, 5.0])
    faces = {"x": 0, "y": 0}
    for c in space.contacts(0, u, 0.05):
        d = np.asarray(c) - centre
        # behind a face: outside the box along one axis, within its span along the other
        if abs(d[0]) > 0.5 and abs(d[1]) < 0.5:
            faces["x"] += 1
        elif abs(d[1]) > 0.5 and abs(d[0]) < 0.5:
            faces["y"] += 1
    assert min(faces.values()) > 0 and abs(faces["x"] - faces["y"]) <= 1, faces


@settings(max_examples=40, deadline=None)
@given(
    w=st.floats(0.3, 2.0),
    h=st.floats(0.3, 2.0),
    angle=st.floats(0, 180),
    heading=st.floats(0, 2 * math.pi),
    far=st.floats(0.1, 8.0),
)
def test_a_sweep_clear_that_far_is_clear_nearer(
    w: float, h: float, angle: float, heading: float, far: float
) -> None:
    space = Space(box_scene(w, h, angle), 0.01)
    u = np.array([math.cos(heading), math.sin(heading)])
    if space.sweep_clear((0,), u * far):
        for t in (0.25, 0.5, 0.9):
            assert space.sweep_clear((0,), u * far * t)


def clutter(boxes: list[tuple[float, float, float, float, float, bool]]) -> Any:
    """A room with an L (two parts) in the middle and the boxes (x, y, w, h, angle,
    movable) that do not overlap what is already there."""
    ell = [[[4, 4], [6, 4], [6, 4.6], [4, 4.6]], [[5.4, 4.6], [6, 4.6], [6, 6], [5.4, 6]]]
    objects: list[dict[str, Any]] = [{"id": "ell", "weight": 1.0, "parts": ell}]
    # and not on the robot's start and goal
    robot = [shapely.Point(1, 1).buffer(0.35), shapely.Point(9, 9).buffer(0.35)]
    taken = shapely.union_all([shapely.Polygon(p) for p in ell] + robot).buffer(0.02)
    for i, (x, y, w, h, angle, movable) in enumerate(boxes):
        poly = shapely.affinity.translate(
            shapely.affinity.rotate(shapely.box(-w / 2, -h / 2, w / 2, h / 2), angle), x, y
        )
        if poly.intersects(taken) or not shapely.box(0.05, 0.05, 9.95, 9.95).contains(poly):
            continue
        taken = taken.union(poly.buffer(0.02))
        pts = [list(map(float, q)) for q in shapely.get_coordinates(poly)[:-1]]
        obj: dict[str, Any] = {"id": f"b{i}", "parts": [pts]}
        obj.update({"weight": 1.0} if movable else {"movable": False})
        objects.append(obj)
    return room("clutter", objects)


@settings(max_examples=40, deadline=None)
@given(
    boxes=st.lists(
        st.tuples(
            st.floats(1.0, 9.0),
            st.floats(1.0, 9.0),
            st.floats(0.3, 1.5),
            st.floats(0.3, 1.5),
            st.floats(0, 180),
            st.booleans(),
        ),
        max_size=8,
    ),
    first=st.integers(0, 8),
    heading=st.floats(0, 2 * math.pi),
    pull=st.booleans(),
)
def test_a_push_is_possible_exactly_as_far_as_its_reach(
    boxes: list[tuple[float, float, float, float, float, bool]],
    first: int,
    heading: float,
    pull: bool,
) -> None:
    """``Space.reach``, a first contact found at once, against the three questions it
    stands for asked at many lengths: sweeps clear, the robot's capsule clear, the chain
    off the robot. A push of ``dist`` is possible exactly when ``dist`` is less than the
    reach."""
    space = Space(clutter(boxes), 0.01)
    movable = [i for i, m in enumerate(space.movable) if m]
    x = movable[first % len(movable)]
    u = np.array([math.cos(heading), math.sin(heading)])
    chain = (x,) if pull else space.chain(x, u)
    if chain is None:
        return
    contacts = space.contacts(x, -u if pull else u, 0.05)
    if not contacts:
        return
    c = contacts[0]
    most = 6.0
    got = float(space.reach([chain], np.array([c]), np.array([u]), most, pull)[0])
    for dist in np.linspace(0.01, most, 60).tolist():
        if math.isfinite(got) and abs(dist - got) < 1e-6:
            continue
        end = (c[0] + u[0] * dist, c[1] + u[1] * dist)
        possible = (
            space.sweep_clear(chain, u * dist)
            and space.segment_clear(c, end, chain)
            and space.stays_off_robot(chain, c, u * dist, pull)
        )
        assert possible == (dist < got), (dist, got)


@settings(max_examples=25, deadline=None)
@given(tip=st.floats(10.0, 150.0), tilt=st.floats(-30.0, 30.0))
def test_a_push_the_sweeps_allow_keeps_a_sharp_corner_within_half_the_tolerance(
    tip: float, tilt: float
) -> None:
    """A triangle whose corner has angle ``tip`` pushed at a box as far as the sweep check
    allows: the corner goes at most half the tolerance deep (the exact measure the validator
    takes), however sharp it is. Shrinking by half the tolerance alone let a 53-degree
    corner in 0.0112 deep (mog03)."""
    half = math.radians(tip) / 2
    tri = [[0.0, 0.0], [-math.cos(half), math.sin(half)], [-math.cos(half), -math.sin(half)]]
    rot = shapely.affinity.rotate(shapely.Polygon(tri), tilt, origin=(0, 0))
    pts = [[x + 5.0, y + 5.0] for x, y in shapely.get_coordinates(rot)[:-1].tolist()]
    scene = room(
        "tip",
        [
            {
                "id": "t",
                "weight": 1.0,
                "parts": [shapely.orient_polygons(shapely.Polygon(pts)).exterior.coords[:-1]],
            },
            {"id": "b", "weight": 1.0, "parts": [[[6, 3], [8, 3], [8, 7], [6, 7]]]},
        ],
    )
    tol = 0.01
    space = Space(scene, tol)
    u = np.array([1.0, 0.0])
    lo, hi = 0.0, 2.0
    assert not space.sweep_clear((0,), u * hi)
    for _ in range(30):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if space.sweep_clear((0,), u * mid) else (lo, mid)
    world = World(scene)
    moved = world.parts(0, np.array([lo, 0.0]))
    depth = -generalized_distance(moved[0], world.parts(1)[0]).distance
    assert depth <= 0.5 * tol + 1e-9


def test_a_pull_clears_only_off_the_whole_route() -> None:
    """A pull drags the object back the way the robot came: out of the route from the
    blocker on, it may still stand on the stretch that leads there (the dead end's box
    pulled straight out of the corridor's mouth is still on the robot's way in)."""
    scene = load_scene(SCENES / "examples/dead-end.json")
    prm = resolve_params(scene.planner, mode="executable")
    tp = TaskPlanner(scene, prm, Context(prm, MemorySink(), scene.robot.push_capacity))
    root = Node(0, -1, tp.robot, tp.space.offsets.copy(), frozenset(), 0.0)
    tp.evaluate(root)
    x, region = tp.subtask(root)
    assert region.whole is not None
    whole = region.whole
    task = tp.clear(x, region)
    pulls = [o for o in task.options if o.push.pull]
    assert pulls
    sp = tp.space
    for o in pulls:
        # a pull that is judged to clear leaves the object's reach off the whole route
        offsets = sp.offsets.copy()
        sp.apply(o.push)
        on_route = sp.inflated(x).intersection(whole).length
        sp.set_offsets(offsets)
        assert task.outcome != "cleared" or on_route <= 1e-9, (o.push.shift, on_route)
    # and by the stretch from the blocker on alone, one of them would have been
    rest_only = tp.clear(x, Region(region.geom, by_reach=True))
    assert rest_only.outcome == "cleared" and rest_only.options[0].push.pull


@settings(max_examples=30, deadline=None)
@given(
    shifts=st.lists(st.tuples(st.floats(-3, 3), st.floats(-3, 3)), min_size=1, max_size=12),
    by_reach=st.booleans(),
)
def test_a_region_measures_many_shifts_as_it_does_each(
    shifts: list[tuple[float, float]], by_reach: bool
) -> None:
    """The batched measure of a push's steps is the region moved back by each shift and
    intersected with the object, one at a time."""
    sp = Space(box_scene(1.0, 0.6, 30.0), 0.01)
    geom = (
        shapely.LineString([(1, 1), (5, 5.5), (9, 5)])
        if by_reach
        else shapely.box(4.0, 3.0, 7.0, 6.0).union(shapely.box(2.0, 5.0, 3.0, 8.0))
    )
    region = Region(geom, by_reach=by_reach)
    got = region.covered_along(sp, (0,), np.asarray(shifts, dtype=np.float64))
    for (dx, dy), g in zip(shifts, got.tolist(), strict=True):
        back = shapely.affinity.translate(geom, -dx, -dy)
        want = (
            back.intersection(sp.inflated(0)).length
            if by_reach
            else back.intersection(sp.placed(0)).area
        )
        assert g == pytest.approx(want, rel=1e-12, abs=1e-12)


def test_a_non_convex_object_is_not_pushed_over_the_robot() -> None:
    """The robot in an L's inner corner, pushing it down and to the left: the sweeps clear
    everything else and the robot's capsule clears everything else, but the L's upright
    moves onto the robot where it stands (the validator moves the chain first). Found on
    mog25 by ``validate --physical``."""
    ell = [[[3, 3], [7, 3], [7, 4], [3, 4]], [[6, 4], [7, 4], [7, 7], [6, 7]]]
    box = [[[1, 6], [2, 6], [2, 7], [1, 7]]]
    objects = [
        {"id": "ell", "weight": 1.0, "parts": ell},
        {"id": "box", "weight": 1.0, "parts": box},
    ]
    space = Space(room("ell", objects), 0.01)
    u = np.array([-0.5, -math.sqrt(3) / 2])
    # a contact on the bar's top face, next to the upright
    c = min(
        (p for p in space.contacts(0, u, 0.05) if p[1] < 4.5),
        key=lambda p: math.dist(p, (5.7, 4.3)),
    )
    shift = u * 0.3
    end = (c[0] + shift[0], c[1] + shift[1])
    assert space.sweep_clear((0,), shift) and space.segment_clear(c, end, (0,))
    upright = shapely.affinity.translate(shapely.box(6, 4, 7, 7), *shift)
    assert upright.distance(shapely.Point(c)) < 0.3 - 0.01
    assert not space.stays_off_robot((0,), c, shift)
    # the box, convex, pushed from behind keeps off the robot, and so does a pull of it
    cb = space.contacts(1, u, 0.05)[0]
    assert space.stays_off_robot((1,), cb, shift)
    assert space.stays_off_robot((1,), space.contacts(1, -u, 0.05)[0], shift, pull=True)


def test_a_route_from_beside_an_object_leaves_it_alone() -> None:
    """The robot where a push or pull leaves it, beside the box on the goal's side of it: its
    route to the goal does not cross the box. The segment that joins the robot to the
    roadmap is priced as the roadmap's edges are (it crossed the box's reach, unpriced, from
    4 of these 240 places, and the search cleared the same box again)."""
    box = [{"id": "box", "weight": 1.0, "parts": [[[4, 4], [6, 4], [6, 6], [4, 6]]]}]
    tried = 0
    for gx, gy in [(1, 5), (5, 1), (9, 5), (5, 9), (1, 1), (9, 9)]:
        scene = room("beside", box, goal=(gx, gy))
        prm = resolve_params(scene.planner, mode="executable")
        tp = TaskPlanner(scene, prm, Context(prm, MemorySink(), scene.robot.push_capacity))
        for k in range(16):
            a = 2 * math.pi * k / 16
            for c in tp.space.contacts(0, np.array([math.cos(a), math.sin(a)]), 0.05)[:5]:
                if (c[0] - 5) * (gx - 5) + (c[1] - 5) * (gy - 5) <= 0:
                    continue
                tp.robot = c
                found = tp.route()
                assert found is not None
                assert tp.first_blocker(found[0]) is None, (c, (gx, gy))
                tried += 1
    assert tried == 240


def test_every_state_is_routed_before_the_next_expansion() -> None:
    """A state is routed when its parent's expansion makes it, so that it waits in the queue
    with its own estimate: each expansion's routed children have their ``TaskRoute`` before
    the next ``ClearTask``, and each routed state was made by the expansion just before."""
    res, events = run("bench/moghaddam-2016/mog07")
    assert res.status == "success"
    expansions = [e for e in events if isinstance(e, ClearTask)]
    assert len(expansions) >= 3
    last: ClearTask | None = None
    routed = 0
    for e in events:
        if isinstance(e, ClearTask):
            last = e
        elif isinstance(e, TaskRoute) and e.parent >= 0:
            assert last is not None and e.node in last.children, (e.node, last)
            routed += 1
    assert routed > len(expansions)


def test_a_state_whose_route_is_free_ranks_by_its_whole_plan() -> None:
    """A state whose route meets no movable is one leg from the goal, that leg's cost exact:
    the plan found is the cheapest (cost so far + route) of all such states routed, not the
    one nearest the goal. On Fig. 2 the search weighted by ``GREED`` alone took a costlier
    push (15.99 against 12.93)."""
    scene = load_scene(SCENES / "paper/fig2.json")
    prm = resolve_params(scene.planner, mode="executable")
    tp = TaskPlanner(scene, prm, Context(prm, MemorySink(), scene.robot.push_capacity))
    routed: list[Node] = []
    evaluate = tp.evaluate

    def keep(node: Node) -> None:
        evaluate(node)
        routed.append(node)

    tp.evaluate = keep  # type: ignore[method-assign]
    status, branch = tp.run(None)
    assert status == "success"
    free = [n for n in routed if n.route and n.blocker is None]
    assert len(free) >= 2
    best = min(n.cost + n.estimate for n in free)
    assert branch[-1].cost + branch[-1].estimate == best
    assert any(n.cost + n.estimate > best + 1.0 for n in free)


@settings(max_examples=25, deadline=None)
@given(
    heading=st.floats(0, 2 * math.pi),
    far=st.floats(0.05, 3.0),
    moved=st.tuples(*[st.one_of(st.just(0.0), st.floats(0.01, 2.0), st.floats(-2.0, -0.01))] * 2),
)
def test_a_kept_sweep_is_the_sweep_from_where_the_chain_stands(
    heading: float, far: float, moved: tuple[float, float]
) -> None:
    """The shrunk sweeps a subtask's probes share are kept per chain, offset and shift: the
    one given after the chain has moved is the one made afresh there, not the one kept from
    before."""
    scene = room("two", [box("a", 3, 3), box("b", 6, 6)])
    space = Space(scene, 0.01)
    shift = np.array([math.cos(heading), math.sin(heading)]) * far
    before = space._swept_inside((0,), shift)
    space.offsets[0] += np.asarray(moved)
    space.offsets[1] -= np.asarray(moved)  # what is not in the chain does not matter
    kept = space._swept_inside((0,), shift)
    fresh = Space(scene, 0.01)
    fresh.set_offsets(space.offsets)
    made = fresh._swept_inside((0,), shift)
    assert all(shapely.equals_exact(kept, made, 0.0))
    assert bool(all(shapely.equals_exact(kept, before, 0.0))) == (moved == (0.0, 0.0))
    assert space._swept_inside((0,), shift) is kept


def box(name: str, x: float, y: float) -> dict[str, Any]:
    return {"id": name, "weight": 1.0, "parts": [[[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]]}


@settings(max_examples=40, deadline=None)
@given(
    a=st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 9.5)),
    bs=st.lists(st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 9.5)), min_size=1, max_size=12),
)
def test_the_blockers_of_many_segments_are_each_ones_nearest_movable(
    a: tuple[float, float], bs: list[tuple[float, float]]
) -> None:
    """``Space.blockers`` (one tree query for a fan of segments) gives, for each, the movable
    nearest its start of those whose reach it meets, as asking about each alone would."""
    scene = room("four", [box("a", 2, 2), box("b", 2.6, 3.4), box("c", 6, 6), box("d", 6, 2)])
    space = Space(scene, 0.01)
    ends = np.asarray([a, *bs], dtype=np.float64)  # the first: the segment that stands still
    got = space.blockers(a, ends)
    for b, hit in zip(ends.tolist(), got, strict=True):
        seg = shapely.LineString([a, b]) if tuple(b) != a else shapely.Point(a)
        met = [i for i in range(4) if space.inflated(i).intersects(seg)]
        want = min(
            met, key=lambda i: (space.inflated(i).distance(shapely.Point(a)), i), default=None
        )
        assert hit == want


@settings(max_examples=40, deadline=None)
@given(heading=st.floats(0, 2 * math.pi), far=st.floats(0.05, 4.0))
def test_a_sweep_meets_the_objects_whose_shapes_it_meets(heading: float, far: float) -> None:
    """``Space._met`` (a tree of the shapes where they stand) gives, in index order, the
    movables outside the chain whose shapes the shrunk sweep meets: each one asked alone."""
    scene = room("four", [box("a", 2, 2), box("b", 2.6, 3.4), box("c", 6, 6), box("d", 6, 2)])
    space = Space(scene, 0.01)
    swept = space._swept_inside((0,), np.array([math.cos(heading), math.sin(heading)]) * far)
    want = [j for j in (1, 2, 3) if shapely.intersects(swept, space.placed(j)).any()]
    assert list(space._met((0,), swept)) == want


def test_a_walk_map_is_kept_for_the_places_it_was_made_for() -> None:
    """The robot's walk maps are kept per place of the robot and the objects: back where it
    stood, the robot gets the map made there (and its paths to contacts), equal to one made
    afresh; past ``WALK_MAPS`` other places, the oldest is made again."""
    import movplan.task_planner as task_planner

    scene = room("two", [box("a", 3, 3), box("b", 6, 6)])
    prm = resolve_params(scene.planner, mode="executable")
    tp = TaskPlanner(scene, prm, Context(prm, MemorySink(), scene.robot.push_capacity))
    first = tp.walk_map()
    assert first is not None
    tp.walk_to(first, (4.5, 3.5))
    paths = tp._walks
    places = [(1.0 + 0.25 * k, 1.0) for k in range(1, task_planner.WALK_MAPS)]
    for p in places:
        tp.robot = p
        there = tp.walk_map()
        assert there is not None
        tp.walk_to(there, (4.5, 3.5))
    tp.robot = (1.0, 1.0)
    assert tp.walk_map() is first and tp._walks is paths
    fresh = TaskPlanner(scene, prm, Context(prm, MemorySink(), scene.robot.push_capacity))
    made = fresh.walk_map()
    assert made is not None and np.array_equal(made[0], first[0]) and made[2] == first[2]
    # the robot back at (1, 1) made its map the newest: two more places push out the two
    # oldest
    for p in [(8.0, 1.0), (8.0, 2.0)]:
        tp.robot = p
        tp.walk_map()
    tp.robot = places[2]
    assert tp.walk_map() is not None and (4.5, 3.5) in tp._walks  # still kept
    tp.robot = places[0]
    assert tp.walk_map() is not None and tp._walks == {}  # made again


@pytest.mark.parametrize("axis", ["x", "y", "xy", "t", "tx", "ty", "txy"])
def test_the_paper_figures_turned_keep_the_paper_choices(axis: str) -> None:
    """The same problems facing another way (``movplan.scene.oriented``: mirrored,
    transposed, or both): the roadmap's lattice meets them differently, the choices must
    not change. Fig. 2 and Fig. 4: the triangle; Fig. 3: only light crates."""
    from movplan.scene import oriented

    for name, check in [
        ("fig2", lambda moved: moved == {"triangle"}),
        ("fig4", lambda moved: moved == {"triangle"}),
        ("fig3", lambda moved: moved and all(i.startswith("crate") for i in moved)),
    ]:
        doc = json.loads((SCENES / "paper" / f"{name}.json").read_text())
        scene = parse_scene(oriented(doc, axis), name)
        sink = MemorySink()
        res = plan(scene, resolve_params(scene.planner, mode="executable"), sink=sink)
        assert res.status == "success", (name, axis)
        assert check({m.id for m in res.motions if m.kind == "object"}), (name, axis)


def test_after_the_first_plan_the_search_looks_on_for_a_cheaper_one(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """mog03: the greedy search's first plan, found after 6 expansions, costs 18.18; as many
    expansions again find one costing 14.98, which is returned (mog01's, 99.55 against 54.37
    until session 16, are now 56.34 and 55.88). With the improvement off the first plan is
    returned, after exactly the expansions that found it."""
    import movplan.task_planner as task_planner

    better, _ = run("bench/moghaddam-2016/mog03")
    monkeypatch.setattr(task_planner, "IMPROVE", 0.0)
    first, _ = run("bench/moghaddam-2016/mog03")
    assert better.status == first.status == "success"
    assert better.cost.total < first.cost.total - 1.0
    found = first.counters["clear_tasks"]
    assert found < better.counters["clear_tasks"] <= found + min(found, task_planner.IMPROVE_MAX)


def test_fig5_the_papers_failure_is_solved_by_pushes_the_robot_drives(tmp_path: Path) -> None:
    """Fig. 5, where the paper's planner fails by design, needs the U and the T raised in
    turns by small pushes: the greedy search reaches it within the default budget, and the
    plan validates, physically too."""
    res, events = run("paper/fig5")
    assert res.status == "success"
    assert res.counters["clear_tasks"] <= resolve_params({}, mode="executable").max_subtasks
    moved = {m.id for m in res.motions if m.kind == "object"}
    assert {"t-shape", "u-shape"} <= moved
    log = read_log(record(events, tmp_path / "run.mcap"))
    report = validate(log, physical=True)
    assert report.ok, [str(v) for v in report.violations]
    assert remote_pushes(log) == []


def test_the_robot_walks_between_an_object_and_a_wall_closer_than_the_margin(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """mog01 transposed and mirrored along y (``movplan.scene.oriented``): once table_01 is
    pulled, the way to table_02 passes between table_01's corner and a wall's, where no
    roadmap point lies outside table_01's reach with its margin. The walk map through the
    margins (each edge there checked against the movables) finds it, and the plan
    validates physically; without it (and without the push the first subtask keeps in
    reserve, which finds another way) no contact of table_02 is reached and the search
    ends at once with no plan."""
    import movplan.task_planner as task_planner
    from movplan.scene import oriented

    doc = json.loads((SCENES / "bench" / "moghaddam-2016" / "mog01.json").read_text())
    scene = parse_scene(oriented(doc, "ty"), "mog01-ty")
    prm = resolve_params(scene.planner, mode="executable")
    sink = MemorySink()
    res = plan(scene, prm, sink=sink)
    assert res.status == "success"
    log = read_log(record(sink.events, tmp_path / "run.mcap"))
    report = validate(log, physical=True)
    assert report.ok, [str(v) for v in report.violations]
    assert remote_pushes(log) == []
    monkeypatch.setattr(task_planner.TaskPlanner, "_wide_walk_map", lambda self: None)
    monkeypatch.setattr(task_planner, "RESERVE", 0)
    res = plan(scene, prm, sink=MemorySink())
    assert res.status == "no_path" and res.counters["clear_tasks"] == 2


def test_greedy_order_reaches_the_puzzle_the_weighted_order_runs_out_on(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """mog15: the wide box must be dragged over where the first push leaves the tall one.
    Ordered by route estimate alone the search solves it; weighted A* (``GREED`` 10, the
    order before session 12) keeps going back to cheap shallow states and spends its whole
    budget (150 expansions) without a plan."""
    import movplan.task_planner as task_planner

    greedy, _ = run("bench/moghaddam-2016/mog15")
    monkeypatch.setattr(task_planner, "GREED", 10.0)
    weighted, _ = run("bench/moghaddam-2016/mog15")
    assert greedy.status == "success"
    assert weighted.status == "budget_exhausted"
    assert weighted.counters["clear_tasks"] == resolve_params({}, mode="executable").max_subtasks


def test_once_a_plan_is_found_the_search_goes_on_in_cost_order(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """mog25: after the greedy first plan, the expansions left go to the states cheapest by
    cost so far plus route (``IMPROVE_GREED`` 1) and find a cheaper plan than the same
    number of expansions kept in the greedy order."""
    import movplan.task_planner as task_planner

    by_cost, _ = run("bench/moghaddam-2016/mog25")
    monkeypatch.setattr(task_planner, "IMPROVE_GREED", -1.0)
    kept_greedy, _ = run("bench/moghaddam-2016/mog25")
    monkeypatch.setattr(task_planner, "IMPROVE", 0.0)
    first, _ = run("bench/moghaddam-2016/mog25")
    assert by_cost.status == kept_greedy.status == first.status == "success"
    assert by_cost.cost.total < kept_greedy.cost.total - 1.0
    assert kept_greedy.cost.total <= first.cost.total


@pytest.mark.parametrize("name", ["paper/fig5", "bench/moghaddam-2016/mog23"])
def test_walks_settled_at_once_are_the_walks_walk_to_finds(name: str) -> None:
    """``settle_walks`` answers, all at once, the contacts in the robot's sight and those
    with no walk-map point to join: each answer is the one ``walk_to`` finds alone, and the
    contacts it leaves are those that need the search."""
    scene = load_scene(SCENES / f"{name}.json")
    prm = resolve_params(scene.planner, mode="executable")
    tp = TaskPlanner(scene, prm, Context(prm, MemorySink(), scene.robot.push_capacity))
    sp = tp.space
    maps = tp.walk_map()
    assert maps is not None
    contacts = [
        c
        for i, movable in enumerate(sp.movable)
        if movable
        for u in tp.headings
        for c in sp.contacts(i, u, 0.5 * tp.h, 12)
    ]
    tp.settle_walks(maps, contacts)
    settled = dict(tp._walks)
    left = [c for c in dict.fromkeys(contacts) if c not in settled]
    assert any(w is None for w in settled.values()) and left
    for c, walk in settled.items():
        assert walk == tp._walk_to(maps, c), c
    # what is left is what walk_to must search for: a joined roadmap point, or none
    # after trying to join one within reach
    assert all(not sp.segment_clear(tp.robot, c) for c in left)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.floats(0, 100, allow_nan=False),
            st.floats(0, 100, allow_nan=False),
            st.booleans(),
        ),
        min_size=2,
        max_size=12,
    )
)
def test_the_greedy_queue_puts_plans_first_then_orders_by_route_alone(
    states: list[tuple[float, float, bool]],
) -> None:
    """Ranked greedy (``greed`` infinite), every state whose route meets no movable comes
    before every blocked one, plans by their whole cost; blocked states by their route's
    estimate, their cost so far only breaking ties. A finite ``greed`` is weighted A*'s
    single key: cost so far plus ``greed`` x estimate (x 1 for a plan)."""
    from movplan.task_planner import _rank

    nodes = [
        Node(i, -1, (0.0, 0.0), np.zeros((0, 2)), frozenset(), g, estimate=h, blocker=b)
        for i, (g, h, free) in enumerate(states)
        for b in [None if free else (0, 0)]
    ]
    order = sorted(nodes, key=lambda n: (_rank(n, math.inf), n.id))
    plans = [n for n in order if n.blocker is None]
    assert order[: len(plans)] == plans
    wholes = [n.cost + n.estimate for n in plans]
    assert wholes == sorted(wholes)
    blocked = [(n.estimate, n.cost) for n in order[len(plans) :]]
    assert blocked == sorted(blocked)
    for n in nodes:
        weight = 1.0 if n.blocker is None else 10.0
        assert _rank(n, 10.0)[1] == n.cost + weight * n.estimate


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31), st.floats(0.0, 0.5))
def test_a_roadmap_graph_is_the_sparse_matrix_of_its_finite_edges(seed: int, closed: float) -> None:
    """The graph taken from the structure built once has the arrays (and so the Dijkstra)
    that a sparse matrix built from the finite edges alone has, closed points and all."""
    import scipy.sparse

    scene = load_scene(SCENES / "paper" / "fig5.json")
    prm = resolve_params(scene.planner, mode="executable")
    tp = TaskPlanner(scene, prm, Context(prm, MemorySink(), scene.robot.push_capacity))
    rm = tp.map
    rng = np.random.default_rng(seed)
    pen = rng.uniform(0, 3, len(rm.pts))
    pen[rng.random(len(rm.pts)) < closed] = math.inf
    a, b = rm.edges[:, 0], rm.edges[:, 1]
    w = rm.length * (1.0 + 0.5 * (pen[a] + pen[b]))
    ok = np.isfinite(w)
    a, b, w = a[ok], b[ok], w[ok]
    n = len(rm.pts)
    expect = scipy.sparse.csr_matrix(
        (np.concatenate([w, w]), (np.concatenate([a, b]), np.concatenate([b, a]))), shape=(n, n)
    )
    got = rm.graph(pen)
    assert np.array_equal(got.indptr, expect.indptr)
    assert np.array_equal(got.indices, expect.indices)
    assert np.array_equal(got.data, expect.data)


def test_a_world_cleared_one_way_only_keeps_a_push_in_reserve(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """mog17 with the lattice a quarter step from the corner (``LATTICE_PHASE``): its second
    subtask has two pushes that clear the object, and keeps the farthest push that does not
    in reserve; the plan is found in 36 subtasks and validates physically. Without the
    reserve, or with it waiting behind every other state, the budget runs out.

    (Until session 17 this was mog19 at phase 0.75, whose second state had no walk map and
    was dropped: the reserve had stood in for that bug there.)"""
    import movplan.task_planner as task_planner

    monkeypatch.setattr(task_planner, "LATTICE_PHASE", (0.25, 0.25))
    scene = load_scene(SCENES / "bench" / "moghaddam-2016" / "mog17.json")
    prm = resolve_params(scene.planner, mode="executable")

    def second_subtask(sink: MemorySink) -> ClearTask:
        return [e for e in sink.events if isinstance(e, ClearTask)][1]

    sink = MemorySink()
    res = plan(scene, prm, sink=sink)
    assert res.status == "success" and res.counters["clear_tasks"] == 36
    kept = second_subtask(sink)
    assert kept.outcome == "cleared" and len(kept.children) == 3  # two that clear, a reserve
    log = read_log(record(sink.events, tmp_path / "run.mcap"))
    assert validate(log, physical=True).ok
    monkeypatch.setattr(task_planner, "RESERVE_HANDICAP", math.inf)
    assert plan(scene, prm).status == "budget_exhausted"
    monkeypatch.setattr(task_planner, "RESERVE", 0)
    sink = MemorySink()
    assert plan(scene, prm, sink=sink).status == "budget_exhausted"
    assert len(second_subtask(sink).children) == 2


def test_a_reserve_state_waits_as_if_its_route_were_longer() -> None:
    from movplan.task_planner import RESERVE_HANDICAP, _rank

    def node(estimate: float, reserve: bool) -> Node:
        n = Node(0, -1, (0.0, 0.0), np.zeros((0, 2)), frozenset(), 1.0)
        n.estimate, n.blocker, n.reserve = estimate, (0, 0), reserve
        return n

    a, b = node(10.0, True), node(10.0 * RESERVE_HANDICAP - 0.01, False)
    assert _rank(b, math.inf) < _rank(a, math.inf)
    assert _rank(node(10.0, False), math.inf) < _rank(a, math.inf)
    assert _rank(a, 1.0) == (0, 1.0 + 10.0 * RESERVE_HANDICAP, 0.0)


def pocket(gap: float) -> dict[str, Any]:
    """A robot of radius 0.5 in a pocket ``gap`` wider than it on every side: walls left,
    right and below, and a light lid above, under the goal. The contacts sampled along the
    lid (every half a lattice step, 0.125) all miss the robot's few centimetres of room."""
    left, right, floor, top = 1.5 - gap, 2.5 + gap, 0.5 - gap, 1.5 + gap

    def box(x0: float, y0: float, x1: float, y1: float) -> list[list[list[float]]]:
        return [[[x0, y0], [x1, y0], [x1, y1], [x0, y1]]]

    return {
        "format": "movplan.scene/1",
        "name": f"pocket-{gap}",
        "workspace": {"min": [0, 0], "max": [4, 6]},
        "robot": {"radius": 0.5, "start": [2.0, 1.0], "goal": [2.0, 5.0]},
        "objects": [
            {"id": "left", "movable": False, "parts": box(0, 0, left, 1.5)},
            {"id": "right", "movable": False, "parts": box(right, 0, 4, 1.5)},
            {"id": "floor", "movable": False, "parts": box(left, 0, right, floor)},
            {"id": "lid", "weight": 1.0, "parts": box(1.0, top, 3.0, 1.9)},
        ],
    }


@pytest.mark.parametrize("gap", [0.015, 0.02, 0.03])
def test_a_robot_wedged_under_a_lid_pushes_it_from_where_it_stands(
    gap: float, tmp_path: Path
) -> None:
    """No sampled contact of the lid is within the robot's room, and at 0.015 and 0.02 no
    roadmap point is either: the contact nearest the robot is its one way out, reached in a
    straight walk; the log validates physically."""
    scene = parse_scene(pocket(gap))
    prm = resolve_params(scene.planner, mode="executable")
    tp = TaskPlanner(scene, prm, Context(prm, MemorySink(), math.inf))
    assert (tp.walk_map() is None) == (gap < 0.03)
    lid = 3
    sampled = tp.space.contacts(lid, np.array([0.0, 1.0]), 0.5 * tp.h)
    assert not any(1.5 - gap + 0.5 <= x <= 2.5 + gap - 0.5 for x, _ in sampled)
    sink = MemorySink()
    res = plan(scene, prm, sink=sink)
    assert res.status == "success"
    dx, dy = res.final_offsets["lid"]
    assert dx == 0.0 and dy > 0.5
    log = read_log(record(sink.events, tmp_path / "run.mcap"))
    assert validate(log, physical=True).ok


def test_a_subtask_without_a_walk_map_still_pushes_what_the_robot_sees(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """With no roadmap point to join, a subtask still has the contacts in plain sight of
    the robot (a state is not dropped for want of a walk map)."""
    monkeypatch.setattr(TaskPlanner, "_walk_map", lambda self, *a, **k: None)
    monkeypatch.setattr(TaskPlanner, "_wide_walk_map", lambda self: None)
    scene = parse_scene(pocket(0.03))
    res = plan(scene, resolve_params(scene.planner, mode="executable"))
    assert res.status == "success" and res.final_offsets["lid"][1] > 0.5
