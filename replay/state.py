"""Rebuild a run from its events alone: the world, the subgoal graph and the tree at any event
(the fold is ``movplan.run_state``, shared with the rerun drawer and the renderer).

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

from movplan.events import Event, Point
from movplan.run import GOAL, START
from movplan.run_state import Attempt, RunState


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


class Reconstruction(RunState):
    """The shared fold (``movplan.run_state.RunState``) with the graph questions answered by
    this package's own Dijkstra, written apart from the planner's."""

    def distances(self) -> dict[int, float]:
        return shortest_paths(self.node_cost, self.live_edges(), START)[0]

    def tree(self) -> tuple[dict[int, float], dict[int, int]]:
        return shortest_paths(self.node_cost, self.live_edges(), START)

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


__all__ = [
    "GOAL",
    "START",
    "Attempt",
    "Reconstruction",
    "Replay",
    "RunState",
    "WorldState",
    "shortest_paths",
]
