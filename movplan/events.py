"""Typed, frozen events of every planner stage, and the small sink Protocol they go to.

The planner core emits these to an injected sink and knows nothing of files or viewers; the
``recorder`` package turns them into MCAP and rerun. Every field is plain JSON data (numbers,
strings, lists) so one generic encoder serves every event type.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, Protocol, get_args

from .log_format import LOG_FORMAT

Point = tuple[float, float]

#: how a run ends
Status = Literal["success", "no_path", "budget_exhausted", "interrupted"]
#: how a call of L ends: only ``reached`` keeps the state it reached
LocalOutcome = Literal[
    "reached", "shove_rounds_exhausted", "blocked_without_obstacle", "cannot_clear"
]
#: how a call of shove_aside ends for one object; ``blocked_by`` names the object in the way
#: (on the wire ``blocked_by:<id>``, see ``ShoveAsideCall.blocked_by``)
ShoveOutcome = Literal[
    "separated",
    "not_separated",
    "immovable",
    "over_capacity",
    "too_deep",
    "step_budget",
    "blocked_by_border",
    "blocked_by_robot",
    "blocked_by",
]
#: the outcomes that refuse an object before it moves (nothing of it is in the chain)
SHOVE_REFUSALS: frozenset[ShoveOutcome] = frozenset({"immovable", "over_capacity", "too_deep"})
DijkstraKind = Literal["full", "repair"]
STATUSES: tuple[Status, ...] = get_args(Status)
LOCAL_OUTCOMES: tuple[LocalOutcome, ...] = get_args(LocalOutcome)
SHOVE_OUTCOMES: tuple[ShoveOutcome, ...] = get_args(ShoveOutcome)
BLOCKED_BY = "blocked_by:"


def blocked_by(object_id: str) -> str:
    """The shove outcome ``blocked_by`` as it travels: ``blocked_by:<id>``."""
    return BLOCKED_BY + object_id


@dataclass(frozen=True, slots=True)
class RobotMotion:
    """The robot along ``path`` (positions), in ``/result``'s plan."""

    kind: Literal["robot"] = field(default="robot", init=False)
    path: tuple[Point, ...]

    @property
    def length(self) -> float:
        return math.fsum(map(math.dist, self.path[:-1], self.path[1:]))


@dataclass(frozen=True, slots=True)
class ObjectMotion:
    """Object ``id`` along ``path`` (offsets from its scene position), in ``/result``'s plan."""

    kind: Literal["object"] = field(default="object", init=False)
    id: str
    path: tuple[Point, ...]

    @property
    def length(self) -> float:
        return math.fsum(map(math.dist, self.path[:-1], self.path[1:]))


PlanMotion = RobotMotion | ObjectMotion


@dataclass(frozen=True, slots=True)
class Event:
    topic: ClassVar[str] = "/event"
    #: logical time: advances with the planner's work, never with the wall clock
    step: int


@dataclass(frozen=True, slots=True)
class RunManifest(Event):
    """First message of every run: what produced it and from what."""

    topic: ClassVar[str] = "/run/manifest"
    log_format: str
    movplan_version: str
    scene_name: str
    scene_digest: str
    params: dict[str, Any]
    seed: int
    libraries: dict[str, str]


@dataclass(frozen=True, slots=True)
class SceneLoaded(Event):
    """The scene as loaded, in the same JSON structure as the scene file."""

    topic: ClassVar[str] = "/scene"
    document: dict[str, Any]


@dataclass(frozen=True, slots=True)
class GridBuilt(Event):
    topic: ClassVar[str] = "/global/grid"
    origin: Point
    cell_size: float
    nx: int
    ny: int


@dataclass(frozen=True, slots=True)
class SubgoalSampled(Event):
    topic: ClassVar[str] = "/global/subgoal"
    node: int
    cell: tuple[int, int]
    position: Point
    node_cost: float
    admissible_samples: int


@dataclass(frozen=True, slots=True)
class EdgesAdded(Event):
    """Every edge of the initial graph G, in one message: (u, v, edge_cost) triples."""

    topic: ClassVar[str] = "/global/edges"
    edges: tuple[tuple[int, int, float], ...]


@dataclass(frozen=True, slots=True)
class DijkstraRun(Event):
    topic: ClassVar[str] = "/global/dijkstra"
    kind: DijkstraKind
    sources: tuple[int, ...]
    settled: int
    changed: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class CandidateSequence(Event):
    topic: ClassVar[str] = "/global/candidate"
    nodes: tuple[int, ...]
    cost: float


@dataclass(frozen=True, slots=True)
class LocalMoveStarted(Event):
    """L is called on ``edge`` from the state associated with its first node."""

    topic: ClassVar[str] = "/local/start"
    edge: tuple[int, int]
    start: Point
    goal: Point


@dataclass(frozen=True, slots=True)
class LocalMoveAttempt(Event):
    """The end of one call of L: the state it reached is kept only when ``outcome`` is
    ``"reached"``."""

    topic: ClassVar[str] = "/local/attempt"
    edge: tuple[int, int]
    outcome: LocalOutcome
    slide_steps: int
    shove_rounds: int
    robot_length: float
    work: float


@dataclass(frozen=True, slots=True)
class SlideProgress(Event):
    topic: ClassVar[str] = "/local/slide"
    path: tuple[Point, ...]
    steps: int
    reached: bool


@dataclass(frozen=True, slots=True)
class ShoveAsideCall(Event):
    topic: ClassVar[str] = "/local/shove_aside"
    depth: int
    object_id: str
    #: the object shoved away from: ``None`` for the fictitious rectangle W
    from_object: str | None
    w: tuple[Point, ...]
    #: a ``ShoveOutcome``, with ``blocked_by`` written ``blocked_by:<id>``
    outcome: str
    #: weight of the recursion chain with this object in it (what push_capacity bounds);
    #: calls are emitted when they end, so a call's inner calls come before it
    chain_weight: float

    @property
    def kind(self) -> ShoveOutcome:
        """The outcome without the blocking object's id."""
        if self.outcome.startswith(BLOCKED_BY):
            return "blocked_by"
        return self.outcome  # type: ignore[return-value]

    @property
    def blocked_by(self) -> str | None:
        """The object that blocked the shove, when ``kind`` is ``blocked_by``."""
        if self.outcome.startswith(BLOCKED_BY):
            return self.outcome[len(BLOCKED_BY) :]
        return None


@dataclass(frozen=True, slots=True)
class ObjectMoved(Event):
    """One object's motion, as offsets from its scene position."""

    topic: ClassVar[str] = "/local/object_move"
    object_id: str
    path: tuple[Point, ...]
    path_length: float
    weight: float


@dataclass(frozen=True, slots=True)
class EdgeDeleted(Event):
    topic: ClassVar[str] = "/global/edge_deleted"
    edge: tuple[int, int]


@dataclass(frozen=True, slots=True)
class SubgoalPromoted(Event):
    topic: ClassVar[str] = "/global/promoted"
    node: int
    position: Point
    reached_from: int


@dataclass(frozen=True, slots=True)
class RunResult(Event):
    """Last message of every run. ``plan`` holds the ordered motions, each
    ``{"kind": "robot", "path": [[x, y], ...]}`` or ``{"kind": "object", "id": ID,
    "path": [[dx, dy], ...]}``."""

    topic: ClassVar[str] = "/result"
    status: Status
    plan: tuple[PlanMotion, ...]
    final_offsets: dict[str, Point]
    cost: dict[str, float]
    counters: dict[str, int]
    subgoals: tuple[int, ...]
    #: wall clock: the one field two identical runs do not share
    planning_time_s: float
    wall_clock_fields: ClassVar[tuple[str, ...]] = ("planning_time_s",)


@dataclass(frozen=True, slots=True)
class VoronoiBuilt(Event):
    """A Voronoi diagram built around ``objects`` (the Voronoi global planner)."""

    topic: ClassVar[str] = "/voronoi/diagram"
    level: int
    objects: tuple[str, ...]
    #: the diagram's graph with s (node 0) and t (node 1) joined: node positions, and
    #: (u, v, length) edges, each a chain of Voronoi edges between junctions
    nodes: tuple[Point, ...]
    edges: tuple[tuple[int, int, float], ...]


@dataclass(frozen=True, slots=True)
class VoronoiPath(Event):
    """A candidate path through the diagram, as the subgoals L is called on."""

    topic: ClassVar[str] = "/voronoi/path"
    level: int
    rank: int
    #: the path through the diagram's graph (its node ids, s = 0 to t = 1)
    route: tuple[int, ...]
    length: float
    #: the subgoals L is called on along it (their ids, s = 0 ... t = 1, and positions)
    nodes: tuple[int, ...]
    points: tuple[Point, ...]


@dataclass(frozen=True, slots=True)
class VoronoiEdgesDeleted(Event):
    """Edges of the current diagram that no later candidate path of it takes
    (``voronoi_candidates`` ``distinct``, format r5): those under a ``stretch`` where L
    failed, from one subgoal of a path to the next. Not ``carried``: the failure was on
    this diagram's last path, and the edges are that path's whose length along it overlaps
    the stretch's. ``carried``: the failure was on an earlier diagram's path, and the edges
    are this diagram's that pass within ``voronoi_spacing`` of the stretch (the same
    passage: L would fail there again)."""

    topic: ClassVar[str] = "/voronoi/edges_deleted"
    level: int
    edges: tuple[tuple[int, int], ...]
    stretch: tuple[Point, Point]
    carried: bool


@dataclass(frozen=True, slots=True)
class VoronoiObjectsDeleted(Event):
    """The lightest objects left, deleted from the next diagram (they stay in the world)."""

    topic: ClassVar[str] = "/voronoi/deleted"
    objects: tuple[str, ...]
    weight: float


#: how a clearing subtask of the executable mode ends: ``cleared`` takes the object out of
#: the route's way, ``advanced`` only shortens its stretch of the route, ``cannot_clear``
#: found no push that does either (the object is then kept out of the next routes)
ClearOutcome = Literal["cleared", "advanced", "cannot_clear"]
CLEAR_OUTCOMES: tuple[ClearOutcome, ...] = get_args(ClearOutcome)
#: why the robot moves in the executable mode: to a contact point, with a push, to the goal
RobotPurpose = Literal["approach", "push", "pull", "travel"]
ROBOT_PURPOSES: tuple[RobotPurpose, ...] = get_args(RobotPurpose)


@dataclass(frozen=True, slots=True)
class ObjectConfined(Event):
    """Executable mode, before the search: ``object_id`` separates the robot's start from
    the goal at every offset translations can take it to among the immovables alone, so no
    plan of the mode exists (``movplan.confinement``): the run ends ``no_path`` without a
    task state. ``hull`` is the convex hull of those offsets (counter-clockwise, relative
    to where the object stands), ``cells`` the cells of offsets the proof examined."""

    topic: ClassVar[str] = "/task/confined"
    object_id: str
    hull: tuple[Point, ...]
    cells: int


@dataclass(frozen=True, slots=True)
class AlwaysCovered(Event):
    """Executable mode, before the search: movable ``object_id`` covers ``areas`` at every
    offset translations can take it to among the immovables alone (``hull``, as in
    ``ObjectConfined``), so the robot's centre can never stand there, whatever is pushed
    (``movplan.confinement.always_covered``): every route keeps out of them. ``areas``
    are convex polygons, counter-clockwise, in the scene's coordinates."""

    topic: ClassVar[str] = "/task/always_covered"
    object_id: str
    hull: tuple[Point, ...]
    areas: tuple[tuple[Point, ...], ...]


@dataclass(frozen=True, slots=True)
class TaskRoute(Event):
    """Executable mode: a task state of the search (``node``, reached from ``parent``; the
    root's is -1) and its route for the robot from where it stands there to the goal
    (``cost`` its length weighted by the objects it crosses, the search's estimate), with
    the movables it crosses in order: the first is the object to clear. No route: an empty
    path and no cost."""

    topic: ClassVar[str] = "/task/route"
    node: int
    parent: int
    path: tuple[Point, ...]
    cost: float | None
    blockers: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class ClearTask(Event):
    """Executable mode: the expansion of task state ``node``, the subtask "clear
    ``object_id`` out of its route from segment ``from_segment`` on": how it ended and the
    task states it made (one per push worth trying, and one with the object kept out of
    the routes), each then evaluated by its ``TaskRoute``."""

    topic: ClassVar[str] = "/task/clear"
    node: int
    object_id: str
    from_segment: int
    outcome: ClearOutcome
    children: tuple[int, ...]
    #: pushes evaluated
    candidates: int


@dataclass(frozen=True, slots=True)
class PushMade(Event):
    """Executable mode: the robot, at ``contact``, drives ``chain`` (the object it touches
    first, then those each touches ahead) by ``shift``; the chain's ``ObjectMoved`` events
    (front first) and the robot's ``push`` motion follow. The pushes of the plan are
    executed after the search, along the branch to the state it found."""

    topic: ClassVar[str] = "/push/push"
    #: the task state this push leads to
    node: int
    chain: tuple[str, ...]
    contact: Point
    shift: Point
    chain_weight: float


@dataclass(frozen=True, slots=True)
class PullMade(Event):
    """Executable mode: the robot, at ``contact``, holds ``object_id`` and drags it by
    ``shift``: the robot's ``pull`` motion (from the contact by the shift) follows, then the
    object's ``ObjectMoved``. Nothing else moves: what stands behind the object stays."""

    topic: ClassVar[str] = "/push/pull"
    #: the task state this pull leads to
    node: int
    object_id: str
    contact: Point
    shift: Point
    weight: float


@dataclass(frozen=True, slots=True)
class RobotMoved(Event):
    """Executable mode: one motion of the robot, continuous along ``path``."""

    topic: ClassVar[str] = "/push/robot"
    purpose: RobotPurpose
    path: tuple[Point, ...]


EVENT_TYPES: tuple[type[Event], ...] = (
    RunManifest,
    SceneLoaded,
    GridBuilt,
    SubgoalSampled,
    EdgesAdded,
    DijkstraRun,
    CandidateSequence,
    LocalMoveStarted,
    LocalMoveAttempt,
    SlideProgress,
    ShoveAsideCall,
    ObjectMoved,
    EdgeDeleted,
    SubgoalPromoted,
    VoronoiBuilt,
    VoronoiPath,
    VoronoiEdgesDeleted,
    VoronoiObjectsDeleted,
    ObjectConfined,
    AlwaysCovered,
    TaskRoute,
    ClearTask,
    PushMade,
    PullMade,
    RobotMoved,
    RunResult,
)
BY_TOPIC: dict[str, type[Event]] = {t.topic: t for t in EVENT_TYPES}
BY_NAME: dict[str, type[Event]] = {t.__name__: t for t in EVENT_TYPES}


class Sink(Protocol):
    """Where events go. Implementations: ``NullSink``, ``MemorySink`` here; MCAP and rerun in
    the ``recorder`` package."""

    def emit(self, event: Event) -> None: ...


class NullSink:
    """Drops everything: planning at full speed."""

    def emit(self, event: Event) -> None:
        pass


class MemorySink:
    """Keeps every event in order: for tests and in-process analysis."""

    def __init__(self) -> None:
        self.events: list[Event] = []

    def emit(self, event: Event) -> None:
        self.events.append(event)

    def of(self, kind: type[Event]) -> list[Any]:
        return [e for e in self.events if isinstance(e, kind)]


__all__ = [
    "BLOCKED_BY",
    "BY_NAME",
    "BY_TOPIC",
    "CLEAR_OUTCOMES",
    "EVENT_TYPES",
    "LOCAL_OUTCOMES",
    "LOG_FORMAT",
    "ROBOT_PURPOSES",
    "SHOVE_OUTCOMES",
    "SHOVE_REFUSALS",
    "STATUSES",
    "AlwaysCovered",
    "CandidateSequence",
    "ClearOutcome",
    "ClearTask",
    "DijkstraKind",
    "DijkstraRun",
    "EdgeDeleted",
    "EdgesAdded",
    "Event",
    "GridBuilt",
    "LocalMoveAttempt",
    "LocalMoveStarted",
    "LocalOutcome",
    "MemorySink",
    "NullSink",
    "ObjectConfined",
    "ObjectMotion",
    "ObjectMoved",
    "PlanMotion",
    "Point",
    "PullMade",
    "PushMade",
    "RobotMotion",
    "RobotMoved",
    "RobotPurpose",
    "RunManifest",
    "RunResult",
    "SceneLoaded",
    "ShoveAsideCall",
    "ShoveOutcome",
    "Sink",
    "SlideProgress",
    "Status",
    "SubgoalPromoted",
    "SubgoalSampled",
    "TaskRoute",
    "VoronoiBuilt",
    "VoronoiEdgesDeleted",
    "VoronoiObjectsDeleted",
    "VoronoiPath",
    "blocked_by",
]
