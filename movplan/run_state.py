"""The one fold of a run's events into its state: what validate, render, the rerun drawer and
``replay.state.Replay`` all read.

The rules are the planner's, read off the events: each call of L starts from the state stored
with the first node of its edge; its slides and object moves change that working copy; the
state is stored with the second node only when the attempt ends ``reached``. Between calls the
world shown is the state of the node most recently reached. Only events are read: no scene
file, no planner code.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .events import (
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
    PlanMotion,
    Point,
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
from .run import GOAL, START, ExecutableCounters, zero_counts


@dataclass
class Attempt:
    """One call of L as far as its events go."""

    edge: tuple[int, int]
    start_seq: int
    robot: Point
    #: the working copy of the objects' offsets
    offsets: dict[str, Point]
    #: (seq, motion): its slides and object moves, in ``/result``'s plan form; a slide that
    #: made no step is no motion
    motions: list[tuple[int, PlanMotion]] = field(default_factory=list)


@dataclass
class RunState:
    """Feed it events in order (``apply``); it keeps the world, graph and attempt current."""

    document: dict[str, Any] | None = None
    manifest: RunManifest | None = None
    initial: dict[str, Point] = field(default_factory=dict)
    positions: dict[int, Point] = field(default_factory=dict)
    node_cost: dict[int, float] = field(default_factory=dict)
    edges: dict[tuple[int, int], float] = field(default_factory=dict)
    deleted: list[tuple[int, int]] = field(default_factory=list)
    reached: list[int] = field(default_factory=lambda: [START])
    #: the offsets stored with each reached node
    states: dict[int, dict[str, Point]] = field(default_factory=dict)
    #: each reached node: the node it was reached from and the motions of that call
    came_from: dict[int, tuple[int, list[tuple[int, PlanMotion]]]] = field(default_factory=dict)
    candidate: tuple[int, ...] = ()
    attempt: Attempt | None = None
    robot: Point = (0.0, 0.0)
    offsets: dict[str, Point] = field(default_factory=dict)
    #: the Voronoi diagram of the current level, its edges deleted so far (each (u, v) with
    #: u < v), and the weights deleted so far
    diagram: VoronoiBuilt | None = None
    diagram_deleted: list[tuple[int, int]] = field(default_factory=list)
    deleted_weights: list[float] = field(default_factory=list)
    #: what the run counted so far, as its counters name it
    counts: dict[str, int] = field(
        default_factory=lambda: dict.fromkeys(
            (
                "local_calls",
                "deletions",
                "dijkstra_repairs",
                "shove_aside_calls",
                "candidates",
                "diagram_edges_deleted",
            ),
            0,
        )
    )
    #: costs of the reached calls so far (the result's once it is in)
    robot_length: float = 0.0
    work: float = 0.0
    result: RunResult | None = None
    seq: int = -1
    #: the executable mode's: its motions as executed (seq, motion), the current route and
    #: the push (or pull) under way
    executed: list[tuple[int, PlanMotion]] = field(default_factory=list)
    route: tuple[Point, ...] = ()
    push: PushMade | PullMade | None = None
    #: the proof that ended the run before its search, if one did
    confined: ObjectConfined | None = None
    #: where movables cover the robot's way at every offset they can reach
    covered: list[AlwaysCovered] = field(default_factory=list)
    executable: dict[str, int] = field(default_factory=lambda: zero_counts(ExecutableCounters))

    def apply(self, seq: int, ev: Event) -> None:
        self.seq = seq
        _APPLY[type(ev)](self, seq, ev)

    def live_edges(self) -> dict[tuple[int, int], float]:
        gone = {(min(e), max(e)) for e in self.deleted}
        return {e: g for e, g in self.edges.items() if (min(e), max(e)) not in gone}

    def chain(self) -> list[int]:
        """s ... t through the nodes each reached node was reached from (empty if t wasn't)."""
        if GOAL not in self.came_from:
            return []
        out = [GOAL]
        while out[-1] != START:
            out.append(self.came_from[out[-1]][0])
        return out[::-1]


def _manifest(st: RunState, seq: int, ev: RunManifest) -> None:
    st.manifest = ev


def _scene(st: RunState, seq: int, ev: SceneLoaded) -> None:
    st.document = ev.document
    st.initial = {o["id"]: (0.0, 0.0) for o in ev.document["objects"]}
    st.offsets = dict(st.initial)
    st.states[START] = dict(st.initial)
    start = ev.document["robot"]["start"]
    st.robot = (float(start[0]), float(start[1]))


def _subgoal(st: RunState, seq: int, ev: SubgoalSampled) -> None:
    st.positions[ev.node] = ev.position
    st.node_cost[ev.node] = ev.node_cost


def _edges(st: RunState, seq: int, ev: EdgesAdded) -> None:
    st.edges = {(u, v): g for u, v, g in ev.edges}


def _dijkstra(st: RunState, seq: int, ev: DijkstraRun) -> None:
    if ev.kind == "repair":
        st.counts["dijkstra_repairs"] += 1


def _candidate(st: RunState, seq: int, ev: CandidateSequence) -> None:
    st.counts["candidates"] += 1
    st.candidate = ev.nodes


def _voronoi_path(st: RunState, seq: int, ev: VoronoiPath) -> None:
    st.counts["candidates"] += 1
    st.candidate = ev.nodes


def _diagram(st: RunState, seq: int, ev: VoronoiBuilt) -> None:
    st.diagram = ev
    st.diagram_deleted = []


def _diagram_edges_deleted(st: RunState, seq: int, ev: VoronoiEdgesDeleted) -> None:
    st.diagram_deleted.extend(ev.edges)
    st.counts["diagram_edges_deleted"] += len(ev.edges)


def _objects_deleted(st: RunState, seq: int, ev: VoronoiObjectsDeleted) -> None:
    st.deleted_weights.append(ev.weight)


def _started(st: RunState, seq: int, ev: LocalMoveStarted) -> None:
    st.counts["local_calls"] += 1
    base = st.states.get(ev.edge[0], st.initial)
    st.attempt = Attempt(ev.edge, seq, ev.start, dict(base))
    st.robot = ev.start
    st.offsets = dict(base)


def _slide(st: RunState, seq: int, ev: SlideProgress) -> None:
    if st.attempt is not None:
        if len(ev.path) > 1:
            st.attempt.motions.append((seq, RobotMotion(ev.path)))
        st.attempt.robot = ev.path[-1]
    st.robot = ev.path[-1]


def _moved(st: RunState, seq: int, ev: ObjectMoved) -> None:
    if isinstance(st.push, PullMade):
        # the object a pull drags moves last: the pull is over
        st.push = None
    if st.attempt is not None:
        st.attempt.motions.append((seq, ObjectMotion(ev.object_id, ev.path)))
        st.attempt.offsets[ev.object_id] = ev.path[-1]
    else:
        st.executed.append((seq, ObjectMotion(ev.object_id, ev.path)))
    st.offsets[ev.object_id] = ev.path[-1]


def _confined(st: RunState, seq: int, ev: ObjectConfined) -> None:
    st.confined = ev


def _covered(st: RunState, seq: int, ev: AlwaysCovered) -> None:
    st.covered.append(ev)


def _route(st: RunState, seq: int, ev: TaskRoute) -> None:
    st.executable["routes"] += 1
    st.route = ev.path


def _clear(st: RunState, seq: int, ev: ClearTask) -> None:
    n = st.executable
    n["clear_tasks"] += 1
    n["push_candidates"] += ev.candidates
    n["cleared"] += ev.outcome == "cleared"
    n["cannot_clear"] += ev.outcome == "cannot_clear"


def _push(st: RunState, seq: int, ev: PushMade) -> None:
    st.push = ev
    st.executable["pushes"] += 1
    st.executable["longest_chain"] = max(st.executable["longest_chain"], len(ev.chain))


def _pull(st: RunState, seq: int, ev: PullMade) -> None:
    st.push = ev
    st.executable["pulls"] += 1


def _robot_moved(st: RunState, seq: int, ev: RobotMoved) -> None:
    st.executed.append((seq, RobotMotion(ev.path)))
    st.robot = ev.path[-1]
    if ev.purpose == "push":
        st.push = None


def _shove(st: RunState, seq: int, ev: ShoveAsideCall) -> None:
    st.counts["shove_aside_calls"] += 1


def _attempted(st: RunState, seq: int, ev: LocalMoveAttempt) -> None:
    att = st.attempt
    if att is not None and ev.outcome == "reached":
        st.states[att.edge[1]] = dict(att.offsets)
        st.came_from[att.edge[1]] = (att.edge[0], list(att.motions))
        st.robot_length += ev.robot_length
        st.work += ev.work
    elif att is not None:
        # a failed call leaves no trace in the world
        last = st.reached[-1]
        st.offsets = dict(st.states.get(last, st.initial))
        st.robot = st.positions.get(last, st.robot)


def _promoted(st: RunState, seq: int, ev: SubgoalPromoted) -> None:
    st.reached.append(ev.node)


def _deleted(st: RunState, seq: int, ev: EdgeDeleted) -> None:
    st.counts["deletions"] += 1
    st.deleted.append(ev.edge)


def _result(st: RunState, seq: int, ev: RunResult) -> None:
    st.result = ev
    st.robot_length = float(ev.cost.get("robot_length", st.robot_length))
    st.work = float(ev.cost.get("work", st.work))


def _nothing(st: RunState, seq: int, ev: Event) -> None:
    """An event that changes no state the fold keeps (it is drawn or checked elsewhere)."""


_APPLY: dict[type[Event], Callable[[RunState, int, Any], None]] = {
    RunManifest: _manifest,
    SceneLoaded: _scene,
    GridBuilt: _nothing,
    SubgoalSampled: _subgoal,
    EdgesAdded: _edges,
    DijkstraRun: _dijkstra,
    CandidateSequence: _candidate,
    LocalMoveStarted: _started,
    LocalMoveAttempt: _attempted,
    SlideProgress: _slide,
    ShoveAsideCall: _shove,
    ObjectMoved: _moved,
    EdgeDeleted: _deleted,
    SubgoalPromoted: _promoted,
    VoronoiBuilt: _diagram,
    VoronoiPath: _voronoi_path,
    VoronoiEdgesDeleted: _diagram_edges_deleted,
    VoronoiObjectsDeleted: _objects_deleted,
    ObjectConfined: _confined,
    AlwaysCovered: _covered,
    TaskRoute: _route,
    ClearTask: _clear,
    PushMade: _push,
    PullMade: _pull,
    RobotMoved: _robot_moved,
    RunResult: _result,
}
#: every event type the fold has a rule for (a test holds it to EVENT_TYPES)
HANDLED: frozenset[type[Event]] = frozenset(_APPLY)
