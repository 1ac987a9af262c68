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

import itertools
import math
from collections.abc import Iterable, Sequence

import numpy as np

from .geometry import Array, disk_union_distance, union_union_distance
from .local_planner import Motion
from .params import PlanParams
from .run import PlanResult
from .scene import Scene
from .world import World

#: slack for floating-point noise on top of the tolerance
_SLACK = 1e-7


def _samples(path: Sequence[tuple[float, float]], max_step: float) -> Iterable[Array]:
    pts = np.asarray(path, dtype=np.float64)
    yield pts[0]
    for a, b in itertools.pairwise(pts):
        n = max(1, math.ceil(float(np.hypot(*(b - a))) / max_step))
        for k in range(1, n + 1):
            yield a + (b - a) * (k / n)


def check_motions(
    scene: Scene,
    motions: Sequence[Motion],
    params: PlanParams,
    *,
    refine: int = 4,
) -> tuple[list[str], Array, Array]:
    """Replay ``motions``; return the violations, the final offsets and the robot position."""
    world = World(scene)
    tol = params.contact_tolerance + _SLACK
    robot = np.array(scene.robot.start, dtype=np.float64)
    problems: list[str] = []
    for m_index, m in enumerate(motions):
        where = f"motion {m_index} ({m.kind}{' ' + m.id if m.id else ''})"
        start = np.asarray(m.path[0], dtype=np.float64)
        if m.kind == "robot":
            if float(np.hypot(*(start - robot))) > 1e-9:
                problems.append(f"{where}: starts at {tuple(start)}, robot is at {tuple(robot)}")
            for p in _samples(m.path, params.step / refine):
                if world.n:
                    d = world.robot_distances(p[None, :])[0]
                    k = int(np.argmin(d))
                    if d[k] < -tol:
                        problems.append(
                            f"{where}: robot penetrates {world.ids[k]!r} by {-d[k]:.4f} at "
                            f"({p[0]:.3f}, {p[1]:.3f})"
                        )
                        break
                if world.robot_border_penetration(p[None, :])[0] > _SLACK:
                    problems.append(f"{where}: robot leaves the workspace at {tuple(p)}")
                    break
            robot = np.asarray(m.path[-1], dtype=np.float64)
            continue
        if m.kind != "object" or m.id not in world.ids:
            problems.append(f"{where}: unknown motion")
            continue
        i = world.ids.index(m.id)
        if not world.movable[i]:
            problems.append(f"{where}: immovable object {m.id!r} moved")
        if float(np.hypot(*(start - world.offsets[i]))) > 1e-9:
            problems.append(
                f"{where}: starts at offset {tuple(start)}, object is at {tuple(world.offsets[i])}"
            )
        bad = False
        for off in _samples(m.path, params.shove_step / refine):
            pd = world.padded(i, off)
            pts = pd.start.reshape(-1, 2)
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            if world.border_penetration(lo, hi) > tol:
                problems.append(f"{where}: penetrates the border at offset {tuple(off)}")
                bad = True
            d_r = disk_union_distance(robot, world.radius, pd).distance
            if d_r < -tol:
                problems.append(f"{where}: penetrates the robot by {-d_r:.4f}")
                bad = True
            for j in world.near(lo, hi, 0.0):
                j = int(j)
                if j == i:
                    continue
                d = union_union_distance(pd, world.padded(j)).distance
                if d < -tol:
                    problems.append(f"{where}: penetrates {world.ids[j]!r} by {-d:.4f}")
                    bad = True
                    break
            if bad:
                break
        world.offsets[i] = np.asarray(m.path[-1], dtype=np.float64)
    return problems, world.offsets, robot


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
