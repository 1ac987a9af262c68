"""The one motion checker checks continuous motion: its verdicts against an independent
shapely sweep. A disk swept along a segment penetrates a union U past the tolerance exactly
when the segment meets U grown by the radius and shrunk by the tolerance; a translating union
B against a union O, when its offsets' segment meets O (+) -B shrunk by the tolerance (the
Minkowski sum built here from the parts' vertices, not by movplan)."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from movplan import parse_scene, resolve_params
from movplan.motion_check import MotionChecker

TOL = 0.01


def _scene() -> Any:
    doc = {
        "format": "movplan.scene/1",
        "name": "corner",
        "workspace": {"min": [-3.0, -3.0], "max": [3.0, 3.0]},
        "robot": {"radius": 0.2, "start": [-2.5, -2.5], "goal": [-2.5, 2.5]},
        "objects": [
            {
                "id": "ell",
                "movable": False,
                "parts": [
                    [[0, 0], [2, 0], [2, 0.3], [0, 0.3]],
                    [[0, 0.3], [0.3, 0.3], [0.3, 2], [0, 2]],
                ],
            },
            {
                "id": "box",
                "weight": 1.0,
                "parts": [
                    [[0.3, 0.3], [0.7, 0.3], [0.7, 0.7], [0.3, 0.7]],
                    [[0.7, 0.3], [0.9, 0.3], [0.9, 0.5], [0.7, 0.5]],
                ],
            },
            # a thin wall: what sampled checks tunnel through
            {"id": "wall", "movable": False, "parts": [[[-2, -1], [-1.9, -1], [-1.9, 1], [-2, 1]]]},
        ],
        "planner": {"contact_tolerance": TOL, "shove_step": TOL},
    }
    scene = parse_scene(doc)
    return scene, resolve_params(scene.planner)


def _union(parts: Any) -> Any:
    return shapely.union_all([shapely.Polygon(p) for p in parts])


def _verdicts(region: Any, segments: list[Any]) -> tuple[bool, bool]:
    """Whether some segment meets the region shrunk by the tolerance, asked just inside
    and just outside it (the two differ only for a sweep within rounding of the bar)."""
    outer, inner = region.buffer(-(TOL - 1e-4)), region.buffer(-(TOL + 1e-4))
    return any(s.intersects(outer) for s in segments), any(s.intersects(inner) for s in segments)


def _segments(path: list[Any]) -> list[Any]:
    return [shapely.LineString([a, b]) for a, b in itertools.pairwise(path)]


point = st.tuples(st.floats(-2.4, 2.4), st.floats(-2.4, 2.4)).map(
    lambda p: (round(p[0], 4), round(p[1], 4))
)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(point, min_size=2, max_size=4, unique=True))
def test_robot_sweeps_agree_with_shapely(path: list[Any]) -> None:
    scene, params = _scene()
    checker = MotionChecker(scene, params)
    found = [p for p in checker.robot(np.zeros((3, 2)), path) if "penetrates" in p]
    verdicts = [
        _verdicts(_union(scene.object(oid).parts).buffer(0.2, quad_segs=128), _segments(path))
        for oid in ("ell", "box", "wall")
    ]
    outer = any(v[0] for v in verdicts)
    inner = any(v[1] for v in verdicts)
    assume(outer == inner)
    assert bool(found) == outer, (found, path)


def _minkowski(o_parts: Any, b_parts: Any) -> Any:
    """O (+) -B: the offsets at which B meets O, each part pair's hull of vertex sums."""
    pieces = []
    for o in o_parts:
        for b in b_parts:
            sums = np.asarray(o)[:, None, :] - np.asarray(b)[None, :, :]
            pieces.append(shapely.MultiPoint(sums.reshape(-1, 2)).convex_hull)
    return shapely.union_all(pieces)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(point, min_size=2, max_size=4, unique=True))
def test_object_sweeps_agree_with_shapely(path: list[Any]) -> None:
    """The box (two parts) moved along random offsets against the L and the wall; the robot
    far away."""
    scene, params = _scene()
    checker = MotionChecker(scene, params)
    offsets = [(x * 0.5, y * 0.5) for x, y in path]
    found = checker.object(np.zeros((3, 2)), (-2.8, 2.8), 1, offsets)
    hits = [p for p in found if "penetrates" in p and "border" not in p and "robot" not in p]
    box = scene.object("box").parts
    verdicts = [
        _verdicts(_minkowski(scene.object(oid).parts, box), _segments(offsets))
        for oid in ("ell", "wall")
    ]
    outer = any(v[0] for v in verdicts)
    inner = any(v[1] for v in verdicts)
    assume(outer == inner)
    assert bool(hits) == outer, (found, offsets)


def test_a_thin_wall_is_not_tunnelled() -> None:
    """One long step straight through the 0.1 m wall: its ends are far from it."""
    scene, params = _scene()
    found = MotionChecker(scene, params).robot(np.zeros((3, 2)), [(-2.6, 0.0), (-1.3, 0.0)])
    assert any("robot penetrates 'wall' by 0.2500" in p for p in found), found


def test_a_tolerance_of_ones_own() -> None:
    """A log cannot prove its own tolerance: the user's bar decides."""
    scene, params = _scene()
    path = [(-1.72, 0.0), (-1.73, 0.0)]  # the disk 0.02 to 0.03 deep in the wall
    assert MotionChecker(scene, params).robot(np.zeros((3, 2)), path)
    assert not MotionChecker(scene, params, tolerance=0.05).robot(np.zeros((3, 2)), path)
