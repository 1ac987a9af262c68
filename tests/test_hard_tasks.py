"""Hard tasks drawn in a world: the start and goal need a push, the immovables alone do not
part them, and the same seed draws the same task."""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from movplan.hard_tasks import QUAD_SEGS, hard_task
from movplan.scene import load_scene, parse_scene

from .conftest import SCENES

WORLD = load_scene(SCENES / "bench" / "moghaddam-2016" / "mog09.json").document


def _parts(doc: dict[str, Any], keep: Callable[[Any], bool]) -> list[shapely.Geometry]:
    r = doc["robot"]["radius"]
    (x0, y0), (x1, y1) = doc["workspace"]["min"], doc["workspace"]["max"]
    shapes = [shapely.Polygon(p) for o in doc["objects"] if keep(o) for p in o["parts"]]
    room = shapely.box(x0 + r, y0 + r, x1 - r, y1 - r)
    return list(shapely.get_parts(room.difference(shapely.union_all(shapes).buffer(r, QUAD_SEGS))))


def _part(parts: list[shapely.Geometry], p: list[float]) -> int:
    return next(k for k, g in enumerate(parts) if g.contains(shapely.Point(p)))


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31))
def test_a_drawn_task_needs_a_push_and_the_walls_alone_do_not_decide_it(seed: int) -> None:
    task = hard_task(WORLD, seed)
    assert task is not None
    start, goal = task["robot"]["start"], task["robot"]["goal"]
    every = _parts(task, lambda o: True)
    walls = _parts(task, lambda o: o.get("movable", True) is False)
    assert _part(every, start) != _part(every, goal)
    assert _part(walls, start) == _part(walls, goal)
    assert task["objects"] == WORLD["objects"] and task["workspace"] == WORLD["workspace"]
    # it loads as plan would load it, and the same seed draws it again
    parse_scene(task, "task")
    assert json.dumps(hard_task(WORLD, seed)) == json.dumps(task)


def test_a_world_with_one_free_space_has_no_hard_task() -> None:
    """Without a movable there is nothing to push: every draw has start and goal together."""
    open_room = {**WORLD, "objects": [o for o in WORLD["objects"] if o.get("movable") is False]}
    assert hard_task(open_room, 0) is None
