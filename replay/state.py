"""Rebuild a run from its events alone: the world, the subgoal graph and the tree at any event.

The rules are the planner's, read off the log: each call of L starts from the state stored
with the first node of its edge; its slides and object moves change that working copy; the
state is stored with the second node only when the attempt ends ``reached``. Between calls the
world shown is the state of the node most recently reached.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field
from typing import Any

from movplan.events import (
    CandidateSequence,
    EdgeDeleted,
    EdgesAdded,
    Event,
    LocalMoveAttempt,
    LocalMoveStarted,
    ObjectMotion,
    ObjectMoved,
    PlanMotion,
    RobotMotion,
    SceneLoaded,
    SlideProgress,
    SubgoalPromoted,
    SubgoalSampled,
)

Point = tuple[float, float]
START, GOAL = 0, 1


@dataclass
class Attempt:
    edge: tuple[int, int]
    start_seq: int
    robot: Point
    offsets: dict[str, Point]
    #: (seq, motion) with motion in the log's ``/result`` plan form
    motions: list[tuple[int, PlanMotion]] = field(default_factory=list)


@dataclass(frozen=True, slots=True)
class WorldState:
    """The run as it stood right after event ``seq``."""

    seq: int
    robot: Point
    offsets: dict[str, Point]
    reached: tuple[int, ...]
    deleted: tuple[tuple[int, int], ...]
    candidate: tuple[int, ...]
    #: shortest-path distances in the graph as it stood (node costs on entry)
    distances: dict[int, float]
    #: the shortest-path tree T as it stood: each node's parent (s and unreachable: -1)
    parents: dict[int, int] = field(default_factory=dict)


class Reconstruction:
    """Feed it events in order; it keeps the world, graph and attempt state current."""

    def __init__(self) -> None:
        self.document: dict[str, Any] | None = None
        self.initial: dict[str, Point] = {}
        self.positions: dict[int, Point] = {}
        self.node_cost: dict[int, float] = {}
        self.edges: dict[tuple[int, int], float] = {}
        self.deleted: list[tuple[int, int]] = []
        self.reached: list[int] = [START]
        self.states: dict[int, dict[str, Point]] = {}
        self.came_from: dict[int, tuple[int, list[tuple[int, PlanMotion]]]] = {}
        self.candidate: tuple[int, ...] = ()
        self.attempt: Attempt | None = None
        self.robot: Point = (0.0, 0.0)
        self.offsets: dict[str, Point] = {}
        self.seq = -1

    def apply(self, seq: int, ev: Event) -> None:
        self.seq = seq
        if isinstance(ev, SceneLoaded):
            self.document = ev.document
            self.initial = {o["id"]: (0.0, 0.0) for o in ev.document["objects"]}
            self.offsets = dict(self.initial)
            self.states[START] = dict(self.initial)
            start = ev.document["robot"]["start"]
            self.robot = (float(start[0]), float(start[1]))
        elif isinstance(ev, SubgoalSampled):
            self.positions[ev.node] = ev.position
            self.node_cost[ev.node] = ev.node_cost
        elif isinstance(ev, EdgesAdded):
            self.edges = {(u, v): g for u, v, g in ev.edges}
        elif isinstance(ev, CandidateSequence):
            self.candidate = ev.nodes
        elif isinstance(ev, LocalMoveStarted):
            u = ev.edge[0]
            base = self.states.get(u, self.initial)
            self.attempt = Attempt(ev.edge, seq, ev.start, dict(base))
            self.robot = ev.start
            self.offsets = dict(base)
        elif isinstance(ev, SlideProgress):
            # the plan's rule: a motion moves, so a slide that made no step is no motion
            if self.attempt is not None and len(ev.path) > 1:
                self.attempt.motions.append((seq, RobotMotion(ev.path)))
                self.attempt.robot = ev.path[-1]
            self.robot = ev.path[-1]
        elif isinstance(ev, ObjectMoved):
            if self.attempt is not None:
                self.attempt.motions.append((seq, ObjectMotion(ev.object_id, ev.path)))
                self.attempt.offsets[ev.object_id] = ev.path[-1]
            self.offsets[ev.object_id] = ev.path[-1]
        elif isinstance(ev, LocalMoveAttempt):
            att = self.attempt
            if att is not None and ev.outcome == "reached":
                self.states[att.edge[1]] = dict(att.offsets)
                self.came_from[att.edge[1]] = (att.edge[0], list(att.motions))
            elif att is not None:
                # a failed call leaves no trace in the world
                last = self.reached[-1]
                self.offsets = dict(self.states.get(last, self.initial))
                self.robot = self.positions.get(last, self.robot)
        elif isinstance(ev, SubgoalPromoted):
            self.reached.append(ev.node)
        elif isinstance(ev, EdgeDeleted):
            self.deleted.append(ev.edge)

    def live_edges(self) -> dict[tuple[int, int], float]:
        gone = {(min(e), max(e)) for e in self.deleted}
        return {e: g for e, g in self.edges.items() if (min(e), max(e)) not in gone}

    def distances(self) -> dict[int, float]:
        return shortest_paths(self.node_cost, self.live_edges(), START)[0]

    def tree(self) -> tuple[dict[int, float], dict[int, int]]:
        return shortest_paths(self.node_cost, self.live_edges(), START)

    def chain(self) -> list[int]:
        """s ... t through the nodes each reached node was reached from (empty if t wasn't)."""
        if GOAL not in self.came_from:
            return []
        out = [GOAL]
        while out[-1] != START:
            out.append(self.came_from[out[-1]][0])
        return out[::-1]

    def snapshot(self) -> WorldState:
        dist, parents = self.tree() if self.edges else ({}, {})
        return WorldState(
            self.seq,
            self.robot,
            dict(self.offsets),
            tuple(self.reached),
            tuple(self.deleted),
            self.candidate,
            dist,
            parents,
        )


def shortest_paths(
    node_cost: dict[int, float], edges: dict[tuple[int, int], float], source: int
) -> tuple[dict[int, float], dict[int, int]]:
    """Dijkstra with node costs counted on entry: written here again, apart from the
    planner's, so the check does not share the planner's code."""
    adj: dict[int, list[tuple[int, float]]] = {n: [] for n in node_cost}
    for (u, v), g in edges.items():
        adj.setdefault(u, []).append((v, g))
        adj.setdefault(v, []).append((u, g))
    dist = {n: math.inf for n in adj}
    parent = dict.fromkeys(adj, -1)
    dist[source] = node_cost.get(source, 0.0)
    heap = [(dist[source], source)]
    while heap:
        d, x = heapq.heappop(heap)
        if d > dist[x]:
            continue
        for y, g in adj[x]:
            nd = d + g + node_cost[y]
            if nd < dist[y]:
                dist[y] = nd
                parent[y] = x
                heapq.heappush(heap, (nd, y))
    return dist, parent


class Replay:
    """A log's events with the state at any of them: the API for your own analyses."""

    def __init__(self, events: list[Event]) -> None:
        self.events = events

    def __iter__(self) -> Any:
        return iter(self.events)

    def state_at(self, seq: int) -> WorldState:
        rec = Reconstruction()
        for i, ev in enumerate(self.events[: seq + 1]):
            rec.apply(i, ev)
        return rec.snapshot()
