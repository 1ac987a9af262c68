"""Rules on /result: its plan, final offsets, costs, status and counters, recomputed."""

from __future__ import annotations

import math
from typing import Any

from movplan.events import RobotMotion, RunResult
from movplan.motion_check import path_length
from movplan.params import EXECUTABLE_MODE, PlanParams
from movplan.scene import Scene

from ..state import GOAL, Reconstruction
from .calls import GeometryCheck
from .report import Checker, close, same

#: counters added by a later revision (r4: ``pulls``; r5: ``diagram_edges_deleted``), absent
#: from earlier logs (and from the runs that cannot count them)
LATER_COUNTERS = frozenset({"pulls", "diagram_edges_deleted"})


def check_result(
    rec: Reconstruction,
    seq: int,
    res: RunResult,
    scene: Scene,
    params: PlanParams,
    counts: dict[str, int],
    geo: GeometryCheck,
    ck: Checker,
) -> None:
    executable = params.mode == EXECUTABLE_MODE
    if executable:
        reached_goal = bool(rec.executed) and same(rec.robot, scene.robot.goal)
        reached_goal = reached_goal or (
            same(scene.robot.start, scene.robot.goal) and not rec.executed
        )
        if res.status == "success" and not reached_goal:
            ck.add(seq, "result claims success, but the robot's motions do not reach the goal")
        if res.status != "success" and reached_goal:
            ck.add(seq, f"result says {res.status}, but the robot reached the goal")
        if res.status == "success" and list(res.plan) != [mm for _, mm in rec.executed]:
            ck.add(seq, "the plan is not the motions the run executed, in order")
        if res.subgoals:
            ck.add(seq, "an executable run has no chain of subgoals")
    else:
        reached_goal = GOAL in rec.came_from
        if res.status == "success" and not reached_goal:
            ck.add(seq, "result claims success, but no call of L reached t")
        if res.status != "success" and reached_goal:
            ck.add(seq, f"result says {res.status}, but t was reached")
        expected_plan = []
        if reached_goal:
            for node in rec.chain()[1:]:
                expected_plan += [mm for _, mm in rec.came_from[node][1]]
        if res.status == "success" and list(res.plan) != expected_plan:
            ck.add(seq, "the plan is not the reached calls' motions along the chain of subgoals")
        if reached_goal and list(res.subgoals) != rec.chain():
            ck.add(seq, "the result's chain of subgoals is not the one the calls reached")
    # replay the plan itself from the initial state
    offsets: dict[str, Any] = {o.id: (0.0, 0.0) for o in scene.objects}
    robot: Any = scene.robot.start
    robot_len = work = 0.0
    for i, mm in enumerate(res.plan):
        path = mm.path
        if len(path) < 2:
            ck.add(seq, f"plan motion {i} is a motion of one point (the plan holds only moves)")
        if isinstance(mm, RobotMotion):
            if not same(path[0], robot):
                ck.add(seq, f"plan motion {i} starts at {path[0]}, robot is at {tuple(robot)}")
            robot_len += path_length(path)
            robot = path[-1]
        else:
            oid = mm.id
            if oid not in offsets:
                ck.add(seq, f"plan motion {i} moves unknown object {oid!r}")
                continue
            if not same(path[0], offsets[oid]):
                ck.add(seq, f"plan motion {i} ({oid}) starts away from where {oid} is")
            work += scene.object(oid).weight * path_length(path)
            offsets[oid] = path[-1]
    if res.status == "success" and not same(robot, scene.robot.goal):
        ck.add(seq, f"plan ends at {tuple(robot)}, not at the goal {scene.robot.goal}")
    for oid, off in res.final_offsets.items():
        if oid not in offsets or not same(off, offsets[oid]):
            ck.add(seq, f"final offset of {oid!r} {off} is not the replayed {offsets.get(oid)}")
    if reached_goal and executable:
        for oid, off in rec.offsets.items():
            if not same(off, res.final_offsets.get(oid, (math.nan, math.nan))):
                ck.add(
                    seq,
                    f"the pushes move {oid!r} to {off}, result says {res.final_offsets.get(oid)}",
                )
    elif reached_goal:
        for oid, off in rec.states[GOAL].items():
            if not same(off, res.final_offsets.get(oid, (math.nan, math.nan))):
                ck.add(
                    seq,
                    f"object moves replay {oid!r} to {off}, result says "
                    f"{res.final_offsets.get(oid)}",
                )
    cost = res.cost
    if not close(cost.get("robot_length", math.nan), robot_len):
        ck.add(seq, f"cost.robot_length {cost.get('robot_length')} != recomputed {robot_len}")
    if not close(cost.get("work", math.nan), work):
        ck.add(seq, f"cost.work {cost.get('work')} != recomputed {work}")
    if not close(cost.get("total", math.nan), robot_len + work):
        ck.add(seq, f"cost.total {cost.get('total')} != recomputed {robot_len + work}")
    for k, n in counts.items():
        # a counter added after a log was written reads as none made
        if res.counters.get(k, 0 if k in LATER_COUNTERS else None) != n:
            ck.add(seq, f"counters.{k} is {res.counters.get(k)}, the log holds {n}")
    if executable:
        if res.status == "budget_exhausted" and counts["clear_tasks"] < params.max_subtasks:
            ck.add(seq, "budget_exhausted before max_subtasks subtasks")
        return
    if res.status == "budget_exhausted" and counts["local_calls"] < params.max_local_calls:
        ck.add(seq, "budget_exhausted before max_local_calls calls of L")
    voronoi = params.global_planner == "voronoi"
    if res.status == "no_path" and not voronoi and rec.distances().get(GOAL, math.inf) < math.inf:
        ck.add(seq, "result says no_path, but t is still reachable in the logged graph")
