"""The walk over the events that applies every rule family in order."""

from __future__ import annotations

from movplan.events import (
    AlwaysCovered,
    CandidateSequence,
    ClearTask,
    DijkstraRun,
    EdgeDeleted,
    EdgesAdded,
    Event,
    GridBuilt,
    LocalMoveAttempt,
    LocalMoveStarted,
    ObjectConfined,
    ObjectMotion,
    ObjectMoved,
    PullMade,
    PushMade,
    RobotMotion,
    RobotMoved,
    RunManifest,
    RunResult,
    SceneLoaded,
    ShoveAsideCall,
    SlideProgress,
    SubgoalPromoted,
    SubgoalSampled,
    TaskRoute,
    VoronoiBuilt,
    VoronoiEdgesDeleted,
    VoronoiObjectsDeleted,
    VoronoiPath,
)
from movplan.motion_check import path_length
from movplan.params import EXECUTABLE_MODE, PlanParams
from movplan.scene import Scene

from ..reader import Log
from ..state import Reconstruction
from .calls import DriverCheck, GeometryCheck, check_chain
from .pushes import PushCheck
from .report import Checker, Violation, close, same
from .result import check_result
from .search import (
    DeletionCheck,
    GraphCheck,
    check_candidate,
    check_deleted,
    check_diagram,
    check_voronoi_path,
)

#: where each event type is checked (a test holds the keys to EVENT_TYPES): the rest of what
#: every event says is folded into the shared state and checked where the state is used
RULES: dict[type[Event], str] = {
    RunManifest: "structure (first message), the manifest's parameters and digest",
    SceneLoaded: "structure (second message), the scene loads, its digest",
    GridBuilt: "folded only: the grid it describes is the subgoals' cells",
    SubgoalSampled: "folded: positions and node costs every candidate is checked against",
    EdgesAdded: "folded: the graph every candidate is checked against",
    DijkstraRun: "folded: repairs counted against the result's counters",
    CandidateSequence: "search.check_candidate",
    LocalMoveStarted: "on the next edge of the candidate, from a reached node",
    LocalMoveAttempt: "the call's costs and its end",
    SlideProgress: "continuity, calls.GeometryCheck.robot_motion",
    ShoveAsideCall: "calls.check_chain",
    ObjectMoved: "continuity, length, weight, calls.GeometryCheck.object_motion",
    EdgeDeleted: "folded: the live graph, deletions counted",
    SubgoalPromoted: "promoted only by a call that reached it",
    VoronoiBuilt: "search.check_diagram",
    VoronoiPath: "search.check_voronoi_path",
    VoronoiEdgesDeleted: "search.DeletionCheck.deleted_edges",
    VoronoiObjectsDeleted: "search.check_deleted",
    ObjectConfined: "pushes.PushCheck.confined: before the search, re-derived from the scene",
    AlwaysCovered: "pushes.PushCheck.covered: before the search, re-derived from the scene",
    TaskRoute: "pushes.PushCheck.route: from the robot to the goal, crossing movables",
    ClearTask: "pushes.PushCheck.clear; its outcomes counted against the result's counters",
    PushMade: "pushes.PushCheck.begin: contact, chain, weight, capacity",
    PullMade: "pushes.PushCheck.begin_pull: contact, weight, capacity; robot first",
    RobotMoved: "continuity, calls.GeometryCheck.robot_motion, pushes.PushCheck.robot",
    RunResult: "result.check_result",
}
#: the events of one mode only (``params.mode``): in a run of the other they are violations
EXECUTABLE_ONLY: frozenset[type[Event]] = frozenset(
    {ObjectConfined, AlwaysCovered, TaskRoute, ClearTask, PushMade, PullMade, RobotMoved}
)
#: the events both modes write; every other one belongs to the paper's
BOTH_MODES: frozenset[type[Event]] = frozenset({RunManifest, SceneLoaded, ObjectMoved, RunResult})
PAPER_ONLY: frozenset[type[Event]] = frozenset(RULES) - EXECUTABLE_ONLY - BOTH_MODES


def check_events(
    log: Log,
    scene: Scene,
    params: PlanParams,
    ck: Checker,
    *,
    tolerance: float | None = None,
    physical: bool = False,
) -> list[Violation]:
    """Apply every rule family in one walk; return the warnings (remote pushes)."""
    rec = Reconstruction()
    geo = GeometryCheck(scene, params, ck, tolerance)
    # one World of the scene for every checker: building it pads every object
    world = geo.motions.world
    drivers = DriverCheck(world, params, geo.motions.tol, ck, physical=physical)
    executable = params.mode == EXECUTABLE_MODE
    pushes = PushCheck(world, scene, geo.motions.tol, ck)
    foreign = PAPER_ONLY if executable else EXECUTABLE_ONLY
    graph = GraphCheck(scene, params, ck, world)
    deletions = DeletionCheck(params, ck)
    deepest = 0
    weights = {o.id: o.weight for o in scene.objects}
    candidate: list[int] = []
    cursor = 0  # next edge of the candidate that L must be called on
    pending: dict[int, list[ShoveAsideCall]] = {}
    result: tuple[int, RunResult] | None = None
    last_length: tuple[int, float] = (-1, 0.0)
    for m in log.messages:
        ev, seq = m.event, m.sequence
        ck.current = seq
        # the state before this event, from the shared fold
        robot = rec.robot
        attempt_offsets = rec.attempt.offsets if rec.attempt is not None else rec.offsets
        if type(ev) in foreign:
            mode = EXECUTABLE_MODE if executable else "chen-hwang"
            ck.add(seq, f"{ev.topic} is no event of a {mode} run")
        if isinstance(ev, GridBuilt):
            graph.grid_built(ev)
        elif isinstance(ev, SubgoalSampled):
            graph.sampled(seq, ev)
        elif isinstance(ev, EdgesAdded):
            graph.edges(seq, ev)
        elif isinstance(ev, CandidateSequence):
            check_candidate(rec, ev, seq, ck)
            candidate, cursor = list(ev.nodes), 0
        elif isinstance(ev, VoronoiBuilt):
            check_diagram(ev, seq, scene, rec.deleted_weights, ck)
            deletions.built()
        elif isinstance(ev, VoronoiEdgesDeleted):
            deletions.deleted_edges(seq, ev, rec.diagram)
        elif isinstance(ev, VoronoiObjectsDeleted):
            check_deleted(ev, seq, scene, rec.deleted_weights, ck)
        elif isinstance(ev, VoronoiPath):
            check_voronoi_path(
                ev, seq, rec.diagram, rec, params, last_length, ck, frozenset(deletions.deleted)
            )
            deletions.path_tested(ev)
            last_length = (ev.level, ev.length)
            candidate, cursor = list(ev.nodes), 0
        elif isinstance(ev, LocalMoveStarted):
            u, v = ev.edge
            if cursor + 1 >= len(candidate) or (candidate[cursor], candidate[cursor + 1]) != (u, v):
                ck.add(seq, f"L called on {ev.edge}, not on the next edge of the candidate")
            else:
                cursor += 1
            if u not in rec.reached:
                ck.add(seq, f"L starts from subgoal {u}, which was never reached")
            if v in rec.reached:
                ck.add(seq, f"L enters subgoal {v} again")
            pending = {}
        elif isinstance(ev, SlideProgress):
            if rec.attempt is not None and not same(ev.path[0], robot):
                ck.add(seq, f"slide starts at {ev.path[0]}, robot is at {robot}")
            geo.robot_motion(seq, attempt_offsets, ev.path)
            drivers.slide(seq, ev.path)
        elif isinstance(ev, ObjectMoved):
            if ev.object_id in attempt_offsets and not same(
                ev.path[0], attempt_offsets[ev.object_id]
            ):
                ck.add(
                    seq,
                    f"{ev.object_id!r} motion starts at {ev.path[0]}, object is at "
                    f"{attempt_offsets[ev.object_id]}",
                )
            if not close(ev.path_length, path_length(ev.path)):
                ck.add(seq, "object path length differs from its path")
            if ev.object_id in weights and ev.weight != weights[ev.object_id]:
                ck.add(
                    seq, f"{ev.object_id!r} weight {ev.weight}, scene says {weights[ev.object_id]}"
                )
            against = pushes.apart(ev.object_id, attempt_offsets) if executable else attempt_offsets
            geo.object_motion(seq, against, robot, ev.object_id, ev.path)
            if executable:
                pushes.moved(seq, ev.object_id, ev.path)
            else:
                drivers.moved(seq, ev.object_id, ev.path, attempt_offsets, robot)
        elif isinstance(ev, ObjectConfined):
            pushes.confined(seq, ev, params.contact_tolerance)
        elif isinstance(ev, AlwaysCovered):
            pushes.covered(seq, ev, params.contact_tolerance)
        elif isinstance(ev, TaskRoute):
            pushes.route(seq, ev)
        elif isinstance(ev, ClearTask):
            pushes.clear(seq, ev)
        elif isinstance(ev, PushMade):
            pushes.begin(seq, ev, robot, rec.offsets)
        elif isinstance(ev, PullMade):
            pushes.begin_pull(seq, ev, robot, rec.offsets)
        elif isinstance(ev, RobotMoved):
            if not same(ev.path[0], robot):
                ck.add(seq, f"robot motion starts at {ev.path[0]}, robot is at {robot}")
            geo.robot_motion(seq, rec.offsets, ev.path)
            pushes.robot(seq, ev)
        elif isinstance(ev, ShoveAsideCall):
            drivers.call(seq, ev)
            deepest = max(deepest, ev.depth)
            check_chain(ev, seq, pending, weights, scene.robot.push_capacity, ck)
        elif isinstance(ev, LocalMoveAttempt):
            drivers.finish(seq)
            if ev.outcome != "reached":
                deletions.call_failed(cursor)
            att = rec.attempt
            if att is not None:
                robot_len = sum(mm.length for _, mm in att.motions if isinstance(mm, RobotMotion))
                work = sum(
                    weights.get(mm.id, 0.0) * mm.length
                    for _, mm in att.motions
                    if isinstance(mm, ObjectMotion)
                )
                if not close(robot_len, ev.robot_length) or not close(work, ev.work):
                    ck.add(seq, "the call's costs are not the sums of its motions")
                goal = rec.positions.get(ev.edge[1])
                if ev.outcome == "reached" and goal is not None and not same(robot, goal):
                    ck.add(seq, f"call claims to reach {ev.edge[1]} but ends at {robot}")
        elif isinstance(ev, SubgoalPromoted) and rec.attempt is not None:
            if rec.attempt.edge[1] != ev.node:
                ck.add(seq, f"subgoal {ev.node} promoted without a call reaching it")
        elif isinstance(ev, RunResult):
            result = (seq, ev)
            if pushes.proof is not None and ev.status != "no_path":
                ck.add(seq, f"result says {ev.status}, but the run was proved to have no plan")
        rec.apply(seq, ev)
    if not log.partial:
        # a cut log may end inside a call, before the call's own event
        drivers.finish(rec.seq)
        pushes.finish(rec.seq)
    if result is not None:
        counts = dict(rec.counts, deepest_recursion=deepest)
        if executable:
            counts = dict(rec.executable)
        elif graph.grid is not None:
            counts.update(subgoals=len(graph.nodes) - 2, edges=len(rec.edges))
        check_result(rec, result[0], result[1], scene, params, counts, geo, ck)
    return drivers.remote
