"""The planner reproduces the paper's examples and keeps every invariant."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from movplan import MemorySink, PlanParams, load_scene, parse_scene, plan, resolve_params
from movplan.check import check_plan
from movplan.events import (
    CandidateSequence,
    EdgeDeleted,
    ObjectMoved,
    ShoveAsideCall,
    SubgoalSampled,
)
from movplan.run import PlanResult
from movplan.testing import assert_runs_equal, first_difference

from .conftest import PAPER, SCENES, convex_polygons


def run(name: str, **overrides: Any) -> tuple[Any, PlanResult, MemorySink, PlanParams]:
    scene = load_scene(SCENES / "paper" / f"{name}.json")
    params = resolve_params(scene.planner, **overrides)
    sink = MemorySink()
    return scene, plan(scene, params, sink), sink, params


def moved(result: PlanResult, oid: str) -> float:
    return math.hypot(*result.final_offsets[oid])


def test_fig2_pushes_the_lighter_triangle_not_the_heavy_rectangle() -> None:
    scene, result, _, params = run("fig2")
    assert result.status == "success"
    assert moved(result, "rectangle") == 0.0
    assert moved(result, "triangle") > 0.0
    robot_x = [x for m in result.motions if m.kind == "robot" for x, _ in m.path]
    # the right corridor lies between the middle and right walls (x in [7, 10])
    assert max(robot_x) > 7.0
    assert check_plan(scene, result, params) == []


def test_fig3_s_shaped_path_keeps_the_heavy_l_shapes_nearly_still() -> None:
    scene, result, _, params = run("fig3")
    assert result.status == "success"
    assert "at most 0.1" in scene.description
    for oid in ("l-top", "l-bottom"):
        assert moved(result, oid) <= 0.1
    ys = [y for m in result.motions if m.kind == "robot" for _, y in m.path]
    xs = [x for m in result.motions if m.kind == "robot" for x, _ in m.path]
    # S-shaped: under the hanging L (y < 2.5 near x = 4), over the standing one (y > 5.5 at x = 8)
    at = dict(zip(np.round(xs, 1), ys, strict=False))
    assert min(y for x, y in zip(xs, ys, strict=True) if 3.3 <= x <= 4.7) < 2.5
    assert max(y for x, y in zip(xs, ys, strict=True) if 7.3 <= x <= 8.7) > 5.5
    assert at
    assert check_plan(scene, result, params) == []


def test_fig4_passes_between_square_and_l_shape_with_two_shoves() -> None:
    scene, result, sink, params = run("fig4")
    assert result.status == "success"
    assert result.counters["shove_aside_calls"] == 2
    shoved = {e.object_id for e in sink.of(ShoveAsideCall)}
    assert shoved == {"square", "l-shape"}
    assert moved(result, "triangle") == 0.0
    # where the robot crosses the barrier (y = 5) it is between the L (x < 3.3) and the square
    crossing = [x for m in result.motions if m.kind == "robot" for x, y in m.path if 4.9 < y < 5.1]
    assert crossing
    assert all(3.3 < x < 4.0 + 0.3 for x in crossing)
    assert check_plan(scene, result, params) == []


def test_fig5_fails_cleanly_within_the_budget() -> None:
    scene, result, _, params = run("fig5")
    assert result.status in {"no_path", "budget_exhausted", "success"}
    assert result.counters["local_calls"] <= params.max_local_calls
    if result.status != "success":
        assert result.motions == ()
    assert check_plan(scene, result, params) == []


@pytest.mark.parametrize("path", PAPER, ids=lambda p: p.stem)
def test_same_scene_params_and_seed_give_identical_runs(path: Any) -> None:
    scene = load_scene(path)
    a, b = MemorySink(), MemorySink()
    ra, rb = plan(scene, sink=a), plan(scene, sink=b)
    assert ra == rb  # planning_time_s is excluded from equality
    assert_runs_equal(a.events, b.events)
    assert first_difference(a.events, b.events) is None


def test_another_seed_samples_other_subgoals() -> None:
    _, _, a, _ = run("fig2")
    _, _, b, _ = run("fig2", seed=1)
    pa = [e.position for e in a.of(SubgoalSampled)]
    pb = [e.position for e in b.of(SubgoalSampled)]
    assert pa[:2] == pb[:2]  # s and t
    assert pa[2:] != pb[2:]


def test_budget_exhausted_is_reported() -> None:
    _, result, _, _params = run("fig5", max_local_calls=3)
    assert result.status == "budget_exhausted"
    assert result.counters["local_calls"] == 3


def test_failed_edges_are_deleted_and_candidates_change() -> None:
    _, result, sink, _ = run("fig5")
    deleted = sink.of(EdgeDeleted)
    cands = sink.of(CandidateSequence)
    assert len(deleted) == result.counters["deletions"] > 0
    assert len({c.nodes for c in cands}) == len(cands)


def test_no_path_when_an_immovable_wall_seals_the_goal() -> None:
    doc = {
        "format": "movplan.scene/1",
        "name": "sealed",
        "workspace": {"min": [0, 0], "max": [6, 6]},
        "robot": {"radius": 0.3, "start": [1, 1], "goal": [5, 5]},
        "objects": [
            {"id": "wall", "movable": False, "parts": [[[0, 3], [6, 3], [6, 3.5], [0, 3.5]]]}
        ],
    }
    result = plan(parse_scene(doc))
    assert result.status == "no_path"


def test_interrupt_ends_with_status_interrupted() -> None:
    scene = load_scene(SCENES / "paper" / "fig2.json")
    calls = iter(range(100))
    result = plan(scene, cancel=lambda: next(calls) >= 2)
    assert result.status == "interrupted"


@st.composite
def random_scenes(draw: st.DrawFn) -> dict[str, Any]:
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    objects = []
    placed: list[tuple[float, float, float]] = []
    for i in range(draw(st.integers(2, 10))):
        for _ in range(20):
            cx, cy = rng.uniform(1.5, 6.5, size=2)
            s = rng.uniform(0.3, 0.8)
            if (
                all(math.hypot(cx - x, cy - y) > (s + t) * 1.5 for x, y, t in placed)
                and math.hypot(cx - 1, cy - 1) > s * 1.5 + 0.5
                and math.hypot(cx - 7, cy - 7) > s * 1.5 + 0.5
            ):
                break
        else:
            continue
        placed.append((cx, cy, s))
        n = int(rng.integers(3, 7))
        ang = np.sort(rng.uniform(0, 2 * math.pi, size=n))
        poly = [[float(cx + s * math.cos(a)), float(cy + s * math.sin(a))] for a in ang]
        movable = bool(rng.random() < 0.75)
        obj: dict[str, Any] = {"id": f"o{i}", "parts": [poly]}
        if movable:
            obj["weight"] = float(rng.uniform(0.5, 5))
        else:
            obj["movable"] = False
        objects.append(obj)
    return {
        "format": "movplan.scene/1",
        "name": f"random-{seed}",
        "workspace": {"min": [0, 0], "max": [8, 8]},
        "robot": {"radius": 0.35, "start": [1, 1], "goal": [7, 7], "push_capacity": 8},
        "objects": objects,
        "planner": {"cell_size": 1.0, "seed": seed % 1000, "max_local_calls": 60},
    }


@settings(
    max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)
@given(random_scenes())
def test_invariants_hold_on_random_scenes(doc: dict[str, Any]) -> None:
    scene = parse_scene(doc)
    params = resolve_params(scene.planner)
    result = plan(scene, params)
    assert result.status in {"success", "no_path", "budget_exhausted"}
    assert check_plan(scene, result, params) == []


def test_pure_gradient_shove_is_kept_as_the_papers_mode() -> None:
    # shove_headings=1 is the paper's steepest-ascent step alone; on Fig. 2 the triangle's
    # steepest way out of W runs into the robot, which the heading search gets around
    scene, result, _, params = run("fig2", shove_headings=1)
    assert result.status == "no_path"
    assert check_plan(scene, result, params) == []
    _, default, _, _ = run("fig2")
    assert default.status == "success"


def test_recursive_shove_moves_the_second_crate_and_keeps_invariants() -> None:
    scene = load_scene(SCENES / "examples" / "chain.json")
    params = resolve_params(scene.planner)
    sink = MemorySink()
    result = plan(scene, params, sink)
    assert result.status == "success"
    assert result.counters["deepest_recursion"] >= 1
    nested = [e for e in sink.of(ShoveAsideCall) if e.depth == 1]
    assert nested and all(e.from_object is not None for e in nested)
    assert moved(result, "crate-a") > 0 and moved(result, "crate-b") > 0
    assert all(e.chain_weight <= scene.robot.push_capacity for e in sink.of(ShoveAsideCall))
    assert check_plan(scene, result, params) == []


def test_push_capacity_refuses_a_chain_too_heavy() -> None:
    doc = json.loads((SCENES / "examples" / "chain.json").read_text())
    doc["robot"]["push_capacity"] = 1.5  # one crate, not both
    scene = parse_scene(doc)
    sink = MemorySink()
    result = plan(scene, sink=sink)
    refused = [e for e in sink.of(ShoveAsideCall) if e.outcome == "over_capacity"]
    assert refused
    assert all(e.chain_weight > 1.5 for e in refused)
    moved_ok = [e for e in sink.of(ShoveAsideCall) if e.outcome not in ("over_capacity",)]
    assert all(e.chain_weight <= 1.5 for e in moved_ok if e.outcome != "immovable")
    assert check_plan(scene, result, resolve_params(scene.planner)) == []


def _contact_world(other_parts: list[list[list[float]]], movable: bool = True) -> Any:
    from movplan.world import World

    other: dict[str, Any] = {"id": "other", "parts": other_parts}
    other.update({"weight": 1} if movable else {"movable": False})
    doc = {
        "format": "movplan.scene/1",
        "name": "contact",
        "workspace": {"min": [0, 0], "max": [10, 10]},
        "robot": {"radius": 0.3, "start": [0.5, 0.5], "goal": [9.5, 9.5]},
        "objects": [
            {"id": "box", "weight": 1, "parts": [[[4, 4], [5, 4], [5, 5], [4, 5]]]},
            other,
        ],
    }
    return World(parse_scene(doc))


def _steps(w: Any, news: np.ndarray, robot: np.ndarray) -> tuple[list[str], list[list[int]]]:
    """Steps of object 0 from where it stands, tolerance 0.01."""
    from movplan.local_planner import step_checks

    heres = np.repeat(w.offsets[0][None, :], len(news), axis=0)
    return step_checks(w, 0, heres, news, (), robot, 0.01)


def test_a_step_of_the_tolerance_from_touching_asks_the_other_to_move() -> None:
    """The paper's contact: one step (= the tolerance) into a shape the box only touched is a
    contact the other must clear, even into the inner corner of a union, where the depth is
    exactly the tolerance and the deepest part alone would say less."""
    # an L whose inner corner holds the box's top-left corner
    ell = [[[3, 5], [6, 5], [6, 6], [3, 6]], [[3, 2], [4, 2], [4, 5], [3, 5]]]
    w = _contact_world(ell)
    diag = np.array([-math.sqrt(0.5), math.sqrt(0.5)])
    robot = np.array([1.0, 1.0])
    whys, hits = _steps(w, 0.01 * diag[None, :], robot)
    assert whys == [""] and hits == [[1]]
    # a step on from inside goes past the tolerance (0.012 deep, though each part is only
    # 0.0085 deep): blocked, and nothing is asked to move
    w.offsets[0] = 0.005 * diag
    whys, hits = _steps(w, 0.012 * diag[None, :], robot)
    assert whys == ["blocked_by:other"] and hits == [[]]
    # an immovable shape cannot give way at all
    w = _contact_world(ell, movable=False)
    whys, _ = _steps(w, 0.01 * diag[None, :], robot)
    assert whys == ["blocked_by:other"]


def test_step_checks_judge_each_heading_on_its_own() -> None:
    w = _contact_world([[[5, 4], [6, 4], [6, 5], [5, 5]]])  # touching the box's right side
    news = np.array([[0.01, 0.0], [-0.01, 0.0], [0.0, 0.01], [0.006, 0.008]])
    whys, hits = _steps(w, news, np.array([1.0, 1.0]))
    assert whys == ["", "", "", ""]
    assert hits == [[1], [], [], [1]]
    # the robot already 0.005 inside the box's left side: a step toward it goes past the
    # tolerance, a step along it does not
    robot = np.array([4.0 - 0.3 + 0.005, 4.5])
    whys, _ = _steps(w, np.array([[-0.01, 0.0], [0.0, 0.01]]), robot)
    assert whys == ["blocked_by_robot", ""]
    # touching the robot, one step toward it is a contact it may make
    robot = np.array([4.0 - 0.3, 4.5])
    whys, _ = _steps(w, np.array([[-0.01, 0.0]]), robot)
    assert whys == [""]


@pytest.mark.parametrize(
    "name", ["paper/fig2", "paper/fig4", "paper/fig5", "examples/chain", "examples/doorway"]
)
def test_batched_runs_take_the_steps_single_steps_take(name: str) -> None:
    """slide and shove_aside check runs of steps in one call; checking each step on its own
    must give the same run (numbers to rounding: a run reuses its first step's gradient)."""
    from movplan.local_planner import ONE_STEP_PER_CALL

    scene = load_scene(SCENES / f"{name}.json")
    batched, single = MemorySink(), MemorySink()
    plan(scene, sink=batched)
    plan(scene, sink=single, runs=ONE_STEP_PER_CALL)
    assert_runs_equal(batched.events, single.events, rel_tol=1e-9, abs_tol=1e-12)
    assert sum(isinstance(e, ObjectMoved) for e in batched.events) > 0


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)
@given(random_scenes(), st.floats(1.0, 1.9))
def test_batched_runs_agree_on_random_scenes(doc: dict[str, Any], grow: float) -> None:
    """The same agreement on random scenes, their objects grown so that paths are blocked
    and L has to push (scenes whose grown objects overlap are left out)."""
    from movplan.errors import SceneError
    from movplan.local_planner import ONE_STEP_PER_CALL

    for obj in doc["objects"]:
        for part in obj["parts"]:
            c = np.mean(part, axis=0)
            part[:] = (c + grow * (np.asarray(part) - c)).tolist()
    try:
        scene = parse_scene(doc)
    except SceneError:
        assume(False)
    batched, single = MemorySink(), MemorySink()
    plan(scene, sink=batched)
    plan(scene, sink=single, runs=ONE_STEP_PER_CALL)
    event("objects moved" if any(isinstance(e, ObjectMoved) for e in batched.events) else "none")
    assert_runs_equal(batched.events, single.events, rel_tol=1e-9, abs_tol=1e-12)


def _swept(parts_way: list, target: Any, allowed: float, length: float) -> tuple[float, bool]:
    """The distance at the way's end, and whether the way goes deeper into ``target`` than
    ``allowed`` (or than where it starts, if deeper)."""
    from movplan.geometry import Disk, generalized_distance

    ds = [
        generalized_distance(target, ps).distance
        if isinstance(target, Disk)
        else generalized_distance(ps, target).distance
        for ps in parts_way
    ]
    floor = max(allowed, -ds[0])
    deepest = -min(ds)
    assume(not (deepest - 1e-9 <= floor < deepest + length / 64 + 1e-7))
    return ds[-1], deepest > floor


def _reference_steps(
    world: Any, news: np.ndarray, chain: tuple[int, ...], robot: np.ndarray, tol: float
) -> list[tuple[str, list[int]]]:
    """What a step of object 0 from where it stands to each of ``news`` must give, by
    definition, object by object with the generalized distance (the separating-axis
    formulation, not the planner's collision sets), at the step's end and along it (33
    points: a lower bound within a 64th of the step of the sweep's deepest, steps nearer a
    threshold than that left out): blocked by the border, the robot, or the first object
    penetrated past the tolerance (or at all, when it cannot give way) anywhere on the way;
    otherwise the movable objects penetrated at the end give way."""
    from movplan.geometry import Disk
    from movplan.local_planner import ROUNDING

    bar = tol + ROUNDING
    here = world.offsets[0].copy()
    along = np.linspace(0.0, 1.0, 33)
    disk = Disk((float(robot[0]), float(robot[1])), world.radius)
    out = []
    for new in news:
        length = float(np.hypot(*(new - here)))
        way = [here + u * (new - here) for u in along]
        parts_way = [world.parts(0, x) for x in way]
        parts_new = parts_way[-1]
        boxes = [
            (
                np.min([p.min(axis=0) for p in ps], axis=0),
                np.max([p.max(axis=0) for p in ps], axis=0),
            )
            for ps in (parts_way[0], parts_new)
        ]
        lo = np.minimum(boxes[0][0], boxes[1][0])
        hi = np.maximum(boxes[0][1], boxes[1][1])

        d_robot, robot_swept = _swept(parts_way, disk, bar, length)
        assume(abs(d_robot + bar) > 1e-7)
        want, colliders = "", []
        end_lo = boxes[1][0]
        end_hi = boxes[1][1]
        if max(*(world.ws_min - end_lo), *(end_hi - world.ws_max)) > bar:
            want = "blocked_by_border"
        elif d_robot < -bar or robot_swept:
            want = "blocked_by_robot"
        else:
            for o in range(1, world.n):
                if chain and o == chain[-1]:
                    continue
                parts_o = world.parts(o)
                o_lo = np.min([p.min(axis=0) for p in parts_o], axis=0)
                o_hi = np.max([p.max(axis=0) for p in parts_o], axis=0)
                if (o_lo > hi).any() or (o_hi < lo).any():
                    continue
                gives = bool(world.movable[o]) and o not in chain
                d, too_deep = _swept(parts_way, parts_o, bar if gives else ROUNDING, length)
                assume(abs(d) > 1e-9 and abs(d + bar) > 1e-7)
                if too_deep or (d < 0 and (d < -bar or not gives)):
                    want, colliders = f"blocked_by:{world.ids[o]}", []
                    break
                if d < 0:
                    colliders.append(o)
        event(want.split(":")[0] or ("give way" if colliders else "free"))
        out.append((want, colliders))
    return out


def _apart_world(objects: list, movable: list[bool], spread: float = 20.0) -> Any:
    """A world of ``objects`` (lists of parts), kept apart in the scene, offsets all zero."""
    from movplan.world import World

    doc: dict[str, Any] = {
        "format": "movplan.scene/1",
        "name": "steps",
        "workspace": {"min": [-4.0, -4.0], "max": [spread * len(objects) + 4.0, 4.0]},
        "robot": {"radius": 0.3, "start": [-3.5, -3.5], "goal": [-3.5, 3.5]},
        "objects": [],
    }
    for i, parts in enumerate(objects):
        obj: dict[str, Any] = {
            "id": f"o{i}",
            "parts": [(np.asarray(p, dtype=float) + [spread * i, 0.0]).tolist() for p in parts],
        }
        obj.update({"weight": 1.0} if movable[i] else {"movable": False})
        doc["objects"].append(obj)
    world = World(parse_scene(doc))
    world.offsets[:, 0] = -spread * np.arange(len(objects))
    return world


#: two to four random unions of one or two parts
_UNIONS = st.lists(
    st.lists(convex_polygons(center=1.0, size=1.0), min_size=1, max_size=2),
    min_size=2,
    max_size=4,
)


def _random_meeting(objects: list, data: st.DataObject) -> tuple[Any, np.ndarray]:
    """The objects brought together at random (the first movable, the others drawn), and a
    robot somewhere about them."""
    world = _apart_world(objects, [True] + [data.draw(st.booleans()) for _ in objects[1:]])
    jitter = st.floats(-1.0, 1.0).map(lambda v: round(v, 4))
    for i in range(len(objects)):
        world.offsets[i] += [data.draw(jitter), data.draw(jitter)]
    return world, np.array([data.draw(jitter) * 2.5, data.draw(jitter) * 2.5])


def _steps_from_here(data: st.DataObject, here: np.ndarray, tol: float) -> np.ndarray:
    steps = []
    for _ in range(3):
        angle = data.draw(st.floats(0.0, 2 * math.pi))
        length = data.draw(st.floats(0.01, tol))
        steps.append(here + length * np.array([math.cos(angle), math.sin(angle)]))
    return np.array(steps)


@settings(max_examples=200, deadline=None)
@given(_UNIONS, st.data())
def test_step_checks_agree_with_the_generalized_distance(
    objects: list, data: st.DataObject
) -> None:
    """The batched step check against ``_reference_steps`` on random unions brought
    together at random."""
    from movplan.local_planner import step_checks

    tol = 0.3  # large, so that contacts within it are common
    world, robot = _random_meeting(objects, data)
    chain: tuple[int, ...] = tuple(data.draw(st.sampled_from([(), (1,), (2, 1)][: len(objects)])))
    news = _steps_from_here(data, world.offsets[0], tol)
    heres = np.repeat(world.offsets[0][None, :], len(news), axis=0)
    whys, hits = step_checks(world, 0, heres, news, chain, robot, tol)
    assert list(zip(whys, hits, strict=True)) == _reference_steps(world, news, chain, robot, tol)


@settings(max_examples=200, deadline=None)
@given(
    st.floats(0.3, 1.5), st.floats(0.3, 1.5), st.floats(0.2, 0.8), st.floats(0.2, 0.8), st.data()
)
def test_step_checks_in_the_inner_corner_of_an_l(
    arm_x: float, arm_y: float, w: float, h: float, data: st.DataObject
) -> None:
    """Where a union is deeper than its parts: a box stepping about in the inner corner of an
    L, from inside it or not, against ``_reference_steps``."""
    from movplan.local_planner import step_checks

    tol = 0.1
    # the L's arms meet at the origin and reach right and up; its inner corner is (t, t)
    t = 0.3
    ell = [
        [[0, 0], [arm_x + t, 0], [arm_x + t, t], [0, t]],
        [[0, t], [t, t], [t, arm_y + t], [0, arm_y + t]],
    ]
    box = [[t, t], [t + w, t], [t + w, t + h], [t, t + h]]
    world = _apart_world([[box], ell], [True, data.draw(st.booleans())])
    near = st.floats(-0.12, 0.12).map(lambda v: round(v, 5))
    world.offsets[0] += [data.draw(near), data.draw(near)]
    robot = np.array([3.0, 3.0])
    news = _steps_from_here(data, world.offsets[0], tol)
    heres = np.repeat(world.offsets[0][None, :], len(news), axis=0)
    whys, hits = step_checks(world, 0, heres, news, (), robot, tol)
    assert list(zip(whys, hits, strict=True)) == _reference_steps(world, news, (), robot, tol)


@settings(max_examples=100, deadline=None)
@given(_UNIONS, st.data())
def test_a_run_asked_once_per_position_is_its_steps_asked_one_by_one(
    objects: list, data: st.DataObject
) -> None:
    """shove_aside checks a straight run with each position's distances computed once
    (``_steps``): the same answers as each step checked in a call of its own."""
    from movplan.local_planner import check_steps, step_checks

    tol = 0.3
    world, robot = _random_meeting(objects, data)
    angle = data.draw(st.floats(0.0, 2 * math.pi))
    step = data.draw(st.floats(0.01, tol)) * np.array([math.cos(angle), math.sin(angle)])
    n = data.draw(st.integers(1, 8))
    pts = np.cumsum(np.vstack([world.offsets[0][None, :], np.repeat(step[None, :], n, 0)]), 0)
    whys, hits = check_steps(world, 0, pts, np.arange(n), np.arange(1, n + 1), (), robot, tol)
    for i in range(n):
        one = step_checks(world, 0, pts[i : i + 1], pts[i + 1 : i + 2], (), robot, tol)
        assert (whys[i], hits[i]) == (one[0][0], one[1][0])
