"""Dijkstra over the subgoal graph with the paper's incremental repair.

Path cost is the sum of edge costs g plus the node cost f of every node entered, the source's
included. After an edge of the tree T is deleted only the subtree below it is stale, so the
repair re-runs Dijkstra on that subtree alone, seeded from its neighbours outside it (the
paper's "neighboring nodes of G' in G as the new multiple source").
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Container, Iterable
from dataclasses import dataclass

from .events import DijkstraKind


@dataclass(frozen=True, slots=True)
class DijkstraStats:
    kind: DijkstraKind
    sources: tuple[int, ...]
    settled: int
    changed: tuple[int, ...]


class SubgoalGraph:
    """Undirected graph with node costs, edge costs and a shortest-path tree kept current."""

    def __init__(self, node_cost: list[float]) -> None:
        self.node_cost = list(node_cost)
        self.adj: list[dict[int, float]] = [{} for _ in node_cost]
        self.dist: list[float] = [math.inf] * len(node_cost)
        self.parent: list[int] = [-1] * len(node_cost)
        self.children: list[set[int]] = [set() for _ in node_cost]
        self.sources: tuple[int, ...] = ()

    def __len__(self) -> int:
        return len(self.node_cost)

    def add_edge(self, u: int, v: int, cost: float) -> None:
        self.adj[u][v] = cost
        self.adj[v][u] = cost

    def edge_count(self) -> int:
        return sum(len(a) for a in self.adj) // 2

    def _set_parent(self, x: int, p: int) -> None:
        old = self.parent[x]
        if old >= 0:
            self.children[old].discard(x)
        self.parent[x] = p
        if p >= 0:
            self.children[p].add(x)

    def _run(self, heap: list[tuple[float, int]], allowed: set[int] | None) -> int:
        settled = 0
        done: set[int] = set()
        dist, adj, f = self.dist, self.adj, self.node_cost
        while heap:
            d, x = heapq.heappop(heap)
            if x in done or d > dist[x]:
                continue
            done.add(x)
            settled += 1
            for y, g in adj[x].items():
                if allowed is not None and y not in allowed:
                    continue
                nd = d + g + f[y]
                if nd < dist[y]:
                    dist[y] = nd
                    self._set_parent(y, x)
                    heapq.heappush(heap, (nd, y))
        return settled

    def full(self, sources: Iterable[int]) -> DijkstraStats:
        """Shortest paths from scratch."""
        before = list(self.dist)
        self.sources = tuple(sources)
        for x in range(len(self)):
            self.dist[x] = math.inf
            self._set_parent(x, -1)
        heap = []
        for s in self.sources:
            self.dist[s] = self.node_cost[s]
            heap.append((self.dist[s], s))
        heapq.heapify(heap)
        settled = self._run(heap, None)
        changed = tuple(i for i, (a, b) in enumerate(zip(before, self.dist, strict=True)) if a != b)
        return DijkstraStats("full", self.sources, settled, changed)

    def subtree(self, root: int) -> list[int]:
        out, stack = [], [root]
        while stack:
            x = stack.pop()
            out.append(x)
            stack.extend(self.children[x])
        return out

    def delete_edge(self, u: int, v: int) -> DijkstraStats | None:
        """Remove edge (u, v) and repair T; ``None`` when the edge was not in T."""
        self.adj[u].pop(v, None)
        self.adj[v].pop(u, None)
        if self.parent[v] == u:
            child = v
        elif self.parent[u] == v:
            child = u
        else:
            return None
        stale = self.subtree(child)
        stale_set = set(stale)
        before = {x: self.dist[x] for x in stale}
        for x in stale:
            self.dist[x] = math.inf
            self._set_parent(x, -1)
        seeds: set[int] = set()
        f = self.node_cost
        for x in stale:
            for y, g in self.adj[x].items():
                if y in stale_set or self.dist[y] == math.inf:
                    continue
                nd = self.dist[y] + g + f[x]
                if nd < self.dist[x]:
                    self.dist[x] = nd
                    self._set_parent(x, y)
                seeds.add(y)
        heap = [(self.dist[x], x) for x in stale if self.dist[x] < math.inf]
        heapq.heapify(heap)
        settled = self._run(heap, stale_set)
        changed = tuple(sorted(x for x in stale if self.dist[x] != before[x]))
        return DijkstraStats("repair", tuple(sorted(seeds)), settled, changed)

    def trace(self, target: int, stop: set[int]) -> list[int] | None:
        """The tree path from the first node of ``stop`` met going back from ``target``."""
        if self.dist[target] == math.inf:
            return None
        path = [target]
        x = target
        while x not in stop:
            x = self.parent[x]
            if x < 0:
                return None
            path.append(x)
        path.reverse()
        return path


def shortest_path(
    neighbours: Callable[[int], Iterable[tuple[int, float]]],
    s: int,
    t: int,
    *,
    banned_nodes: Container[int] = frozenset(),
    banned_edges: Container[tuple[int, int]] = frozenset(),
    heuristic: Callable[[int], float] | None = None,
) -> tuple[float, list[int]] | None:
    """The shortest path from ``s`` to ``t`` (edge costs only) and its length, ``None`` when
    there is none: the one plain Dijkstra of the planner side, used by the Voronoi planner's
    k shortest paths and by the cost's lower bound. ``neighbours(x)`` gives (y, cost) pairs.

    ``heuristic(x)``, a consistent lower bound on the cost from x to t (the straight-line
    distance, for edges at least as long as their chords), makes it A*: the same length,
    found after settling the nodes towards t only."""
    dist = {s: 0.0}
    prev: dict[int, int] = {}
    h = heuristic if heuristic is not None else (lambda _x: 0.0)
    heap = [(h(s), 0.0, s)]
    while heap:
        _f, d, x = heapq.heappop(heap)
        if x == t:
            path = [t]
            while path[-1] != s:
                path.append(prev[path[-1]])
            return d, path[::-1]
        if d > dist.get(x, math.inf):
            continue
        for y, g in neighbours(x):
            if y in banned_nodes or (x, y) in banned_edges:
                continue
            nd = d + g
            if nd < dist.get(y, math.inf):
                dist[y] = nd
                prev[y] = x
                heapq.heappush(heap, (nd + h(y), nd, y))
    return None
