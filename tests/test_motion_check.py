"""The one motion checker: its fast path against its reference (every sample asked the exact
public distance), and against shapely where the answer is a plain penetration."""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from movplan import parse_scene, resolve_params
from movplan.motion_check import MotionChecker, densify


def _scene(tol: float = 0.01) -> Any:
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
        ],
        "planner": {"contact_tolerance": tol, "shove_step": tol},
    }
    scene = parse_scene(doc)
    return scene, resolve_params(scene.planner)


point = st.tuples(st.floats(-0.6, 0.6), st.floats(-0.6, 0.6))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(point, min_size=2, max_size=4), st.sampled_from([0.01, 0.05]))
def test_fast_path_reports_what_the_reference_reports(path: list[Any], tol: float) -> None:
    """The box moved along random paths around the L's inner corner (unions on both sides),
    and the robot along the same paths near it: the same problems, word for word."""
    scene, params = _scene(tol)
    fast, ref = MotionChecker(scene, params), MotionChecker(scene, params, reference=True)
    offsets = np.zeros((2, 2))
    robot = (-2.5, -2.5)
    assert fast.object(offsets, robot, 1, path) == ref.object(offsets, robot, 1, path)
    robot_path = [(x + 0.35, y + 0.35) for x, y in path]
    assert fast.robot(offsets, robot_path) == ref.robot(offsets, robot_path)


@settings(max_examples=40, deadline=None)
@given(st.lists(point, min_size=2, max_size=3))
def test_robot_penetration_agrees_with_shapely(path: list[Any]) -> None:
    """The penetration of the robot into the L and the box at the samples, against shapely:
    a disk's depth in a union U is its centre's depth in U grown by the radius (the shortest
    translation that frees it), not the radius less its distance to U."""
    scene, params = _scene()
    checker = MotionChecker(scene, params)
    robot_path = [(x + 0.35, y + 1.0) for x, y in path]
    found = checker.robot(np.zeros((2, 2)), robot_path)
    grown = [
        shapely.union_all([shapely.Polygon(p) for p in scene.object(oid).parts]).buffer(
            0.2, quad_segs=256
        )
        for oid in ("ell", "box")
    ]
    deepest = 0.0
    for x, y in densify(robot_path, checker.robot_step):
        c = shapely.Point(x, y)
        for body in grown:
            if body.contains(c):
                deepest = max(deepest, body.boundary.distance(c))
    says = any("penetrates" in p for p in found)
    assert says == (deepest > checker.tol), (found, deepest)
    if says:
        got = float(next(p for p in found if "penetrates" in p).split(" by ")[1].split()[0])
        # the first sample past the tolerance is reported, not necessarily the deepest
        assert checker.tol - 1e-4 < got <= deepest + 1e-4
