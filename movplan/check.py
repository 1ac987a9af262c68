"""Independent re-check of an executed plan: the invariants every plan must satisfy.

Shipped in the package so users' own tests can call it. It replays the motions from the
scene's initial state, re-checking each at a finer step than the planner took:

- the plan is continuous, starts at s and ends at t (on success);
- the robot never penetrates an object, and objects never penetrate each other, the robot or
  the border, by more than the contact tolerance;
- immovable objects never move;
- the reported cost equals the cost recomputed from the motions;
- the reported final offsets equal the replayed ones.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .geometry import Array
from .local_planner import Motion
from .motion_check import MotionChecker
from .params import PlanParams
from .run import PlanResult
from .scene import Scene


def check_motions(
    scene: Scene, motions: Sequence[Motion], params: PlanParams
) -> tuple[list[str], Array, Array]:
    """Replay ``motions``; return the violations, the final offsets and the robot position."""
    checker = MotionChecker(scene, params)
    ids = checker.world.ids
    offsets = checker.world.offsets.copy()
    robot = np.array(scene.robot.start, dtype=np.float64)
    problems: list[str] = []
    for m_index, m in enumerate(motions):
        where = f"motion {m_index} ({m.kind}{' ' + m.id if m.id else ''})"
        start = np.asarray(m.path[0], dtype=np.float64)
        if len(m.path) < 2:
            # the plan's rule: a motion moves (a slide that made no step is left out)
            problems.append(f"{where}: a motion of one point")
        if m.kind == "robot":
            if float(np.hypot(*(start - robot))) > 1e-9:
                problems.append(f"{where}: starts at {tuple(start)}, robot is at {tuple(robot)}")
            problems += [f"{where}: {p}" for p in checker.robot(offsets, m.path)]
            robot = np.asarray(m.path[-1], dtype=np.float64)
            continue
        if m.kind != "object" or m.id not in ids:
            problems.append(f"{where}: unknown motion")
            continue
        i = ids.index(m.id)
        if float(np.hypot(*(start - offsets[i]))) > 1e-9:
            problems.append(
                f"{where}: starts at offset {tuple(start)}, object is at {tuple(offsets[i])}"
            )
        problems += [f"{where}: {p}" for p in checker.object(offsets, robot, i, m.path)]
        offsets[i] = np.asarray(m.path[-1], dtype=np.float64)
    return problems, offsets, robot


def check_plan(scene: Scene, result: PlanResult, params: PlanParams) -> list[str]:
    """Every invariant violation of ``result``; empty when the plan is sound."""
    problems, offsets, robot = check_motions(scene, result.motions, params)
    if result.status == "success":
        if result.motions and result.motions[0].kind == "robot":
            first = np.asarray(result.motions[0].path[0])
            if float(np.hypot(*(first - np.asarray(scene.robot.start)))) > 1e-9:
                problems.append("plan does not start at s")
        if float(np.hypot(*(robot - np.asarray(scene.robot.goal)))) > 1e-9:
            problems.append(f"plan ends at {tuple(robot)}, not at t {scene.robot.goal}")
    robot_length = sum(m.length for m in result.motions if m.kind == "robot")
    work = sum(m.weight * m.length for m in result.motions if m.kind == "object")
    for m in result.motions:
        if m.kind == "object":
            w = scene.object(m.id or "").weight
            if m.weight != w:
                problems.append(f"object {m.id!r} moved with weight {m.weight}, scene says {w}")
    if not math.isclose(robot_length, result.cost.robot_length, rel_tol=1e-9, abs_tol=1e-9):
        problems.append(
            f"cost.robot_length {result.cost.robot_length} != recomputed {robot_length}"
        )
    if not math.isclose(work, result.cost.work, rel_tol=1e-9, abs_tol=1e-9):
        problems.append(f"cost.work {result.cost.work} != recomputed {work}")
    for k, oid in enumerate(o.id for o in scene.objects):
        got = np.asarray(result.final_offsets[oid])
        if float(np.hypot(*(got - offsets[k]))) > 1e-9:
            problems.append(f"final_offsets[{oid!r}] {tuple(got)} != replayed {tuple(offsets[k])}")
    return problems
