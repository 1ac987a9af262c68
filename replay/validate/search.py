"""Global planner rules: each candidate a shortest path in the logged graph (our own
Dijkstra), the Voronoi diagrams and the paths along them."""

from __future__ import annotations

import itertools
import math

from movplan.events import (
    CandidateSequence,
    VoronoiBuilt,
    VoronoiObjectsDeleted,
    VoronoiPath,
)
from movplan.params import PlanParams
from movplan.scene import Scene

from ..state import GOAL, Reconstruction, shortest_paths
from .report import Checker, close, same


def check_candidate(rec: Reconstruction, ev: CandidateSequence, seq: int, ck: Checker) -> None:
    nodes = ev.nodes
    if not nodes or nodes[-1] != GOAL:
        ck.add(seq, "candidate does not end at t")
        return
    if nodes[0] not in rec.reached:
        ck.add(seq, f"candidate starts at {nodes[0]}, which is not reached")
    if any(n in rec.reached for n in nodes[1:]):
        ck.add(seq, "candidate runs through a reached subgoal")
    live = rec.live_edges()
    dist = rec.distances()
    if not close(dist.get(GOAL, math.inf), ev.cost):
        ck.add(
            seq,
            f"candidate cost {ev.cost} is not the shortest distance to t "
            f"{dist.get(GOAL, math.inf)} in the logged graph",
        )
    for a, b in itertools.pairwise(nodes):
        g = live.get((min(a, b), max(a, b)))
        if g is None:
            ck.add(seq, f"candidate uses edge ({a}, {b}), not in the graph")
            return
        if not math.isclose(dist[b], dist[a] + g + rec.node_cost[b], rel_tol=1e-9, abs_tol=1e-9):
            ck.add(seq, f"candidate step ({a}, {b}) is not on a shortest path")
            return


def check_diagram(
    ev: VoronoiBuilt, seq: int, scene: Scene, deleted: list[float], ck: Checker
) -> None:
    """The diagram is built around the immovable objects and the movable ones heavier than
    every weight deleted so far; its edges' lengths are at least their ends' distance."""
    lightest = max(deleted, default=-math.inf)
    expect = {o.id for o in scene.objects if not o.movable or o.weight > lightest}
    if set(ev.objects) != expect:
        ck.add(
            seq,
            f"diagram {ev.level} is built around {sorted(ev.objects)}, expected {sorted(expect)}",
        )
    for u, v, g in ev.edges:
        if not (0 <= u < len(ev.nodes) and 0 <= v < len(ev.nodes)):
            ck.add(seq, f"diagram edge ({u}, {v}) names a node it does not have")
            break
        if g + 1e-9 < math.dist(ev.nodes[u], ev.nodes[v]):
            ck.add(seq, f"diagram edge ({u}, {v}) is shorter than the distance of its ends")
            break


def check_deleted(
    ev: VoronoiObjectsDeleted, seq: int, scene: Scene, deleted: list[float], ck: Checker
) -> None:
    left = sorted(
        {
            o.weight
            for o in scene.objects
            if o.movable and o.weight > max(deleted, default=-math.inf)
        }
    )
    if not left or ev.weight != left[0]:
        ck.add(seq, f"deleted weight {ev.weight} is not the lightest left {left[:1]}")
    expect = {o.id for o in scene.objects if o.movable and o.weight == ev.weight}
    if set(ev.objects) != expect:
        ck.add(seq, f"deleted {sorted(ev.objects)}, the lightest set is {sorted(expect)}")


def check_voronoi_path(
    ev: VoronoiPath,
    seq: int,
    diagram: VoronoiBuilt | None,
    rec: Reconstruction,
    params: PlanParams,
    last: tuple[int, float],
    ck: Checker,
) -> None:
    """A candidate path runs along the diagram's edges from s to t with the logged length;
    rank 0 is a shortest path (our own Dijkstra) and ranks never get shorter; its subgoals
    are the logged ones and no farther apart than a cell."""
    if diagram is None or diagram.level != ev.level:
        ck.add(seq, "path without its diagram")
        return
    edges = {(min(u, v), max(u, v)): g for u, v, g in diagram.edges}
    route = ev.route
    if not route or route[0] != 0 or route[-1] != GOAL:
        ck.add(seq, "path does not run from s to t")
        return
    if len(set(route)) != len(route):
        ck.add(seq, "path is not simple")
    length = 0.0
    for a, b in itertools.pairwise(route):
        g = edges.get((min(a, b), max(a, b)))
        if g is None:
            ck.add(seq, f"path uses ({a}, {b}), not an edge of the diagram")
            return
        length += g
    if not close(length, ev.length):
        ck.add(seq, f"path length {ev.length} is not the sum of its edges {length}")
    if ev.rank == 0:
        best = shortest_paths(dict.fromkeys(range(len(diagram.nodes)), 0.0), edges, 0)[0]
        if not close(best.get(GOAL, math.inf), ev.length):
            ck.add(
                seq,
                f"the first path ({ev.length}) is not a shortest one ({best.get(GOAL, math.inf)})",
            )
    elif last[0] == ev.level and ev.length + 1e-9 < last[1]:
        ck.add(seq, f"path of rank {ev.rank} is shorter than the one before it")
    if len(ev.nodes) != len(ev.points) or ev.nodes[0] != 0 or ev.nodes[-1] != GOAL:
        ck.add(seq, "path subgoals do not run from s to t")
        return
    for n, p in zip(ev.nodes, ev.points, strict=True):
        if n in rec.positions and not same(rec.positions[n], p):
            ck.add(seq, f"subgoal {n} is at {p} on the path, {rec.positions[n]} in the log")
    for p, q in itertools.pairwise(ev.points):
        if math.dist(p, q) > params.cell_size + 1e-9:
            ck.add(seq, "path subgoals farther apart than a cell")
            break
