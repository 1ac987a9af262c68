"""Global planner rules: each candidate a shortest path in the logged graph (our own
Dijkstra), the Voronoi diagrams and the paths along them."""

from __future__ import annotations

import itertools
import math

import numpy as np

from movplan.events import (
    CandidateSequence,
    EdgesAdded,
    GridBuilt,
    Point,
    SubgoalSampled,
    VoronoiBuilt,
    VoronoiEdgesDeleted,
    VoronoiObjectsDeleted,
    VoronoiPath,
)
from movplan.geometry import point_signed_distances, union_point_separations
from movplan.params import PlanParams
from movplan.scene import Scene
from movplan.world import World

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
    deleted: frozenset[tuple[int, int]] = frozenset(),
) -> None:
    """A candidate path runs along the diagram's edges from s to t with the logged length;
    rank 0 (with ``voronoi_candidates`` ``distinct``, every rank) is a shortest path (our
    own Dijkstra) of the diagram less the edges ``deleted`` before it, and ranks never get
    shorter; its subgoals are the logged ones and no farther apart than a cell."""
    distinct = params.voronoi_candidates == "distinct"
    if diagram is None or diagram.level != ev.level:
        ck.add(seq, "path without its diagram")
        return
    edges = {_edge((u, v)): g for u, v, g in diagram.edges}
    route = ev.route
    if not route or route[0] != 0 or route[-1] != GOAL:
        ck.add(seq, "path does not run from s to t")
        return
    if len(set(route)) != len(route):
        ck.add(seq, "path is not simple")
    length = 0.0
    for a, b in itertools.pairwise(route):
        g = edges.get(_edge((a, b)))
        if g is None:
            ck.add(seq, f"path uses ({a}, {b}), not an edge of the diagram")
            return
        length += g
    if not close(length, ev.length):
        ck.add(seq, f"path length {ev.length} is not the sum of its edges {length}")
    if ev.rank == 0 or distinct:
        # each of a distinct run's paths (a k-shortest run's first) is a shortest path of
        # the diagram less the edges deleted before it
        live = {e: g for e, g in edges.items() if e not in deleted}
        used = [e for e in map(_edge, itertools.pairwise(route)) if e in deleted]
        if used:
            ck.add(seq, f"path uses {used[0]}, an edge deleted before it")
        best = shortest_paths(dict.fromkeys(range(len(diagram.nodes)), 0.0), live, 0)[0]
        if not close(best.get(GOAL, math.inf), ev.length):
            which = "first path" if ev.rank == 0 else f"path of rank {ev.rank}"
            ck.add(
                seq,
                f"the {which} ({ev.length}) is not a shortest one ({best.get(GOAL, math.inf)})"
                + (" of the diagram less its deleted edges" if deleted else ""),
            )
    if ev.rank > 0 and last[0] == ev.level and ev.length + 1e-9 < last[1]:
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


def _edge(e: tuple[int, int]) -> tuple[int, int]:
    return (e[0], e[1]) if e[0] < e[1] else (e[1], e[0])


class DeletionCheck:
    """The Voronoi planner's edge deletions (``voronoi_candidates`` ``distinct``, r5): each
    follows a call of L that failed on the level's last path, names that call's stretch,
    and deletes exactly the path's edges whose length along it overlaps the stretch's; or,
    carried, comes before the level's first path, names a stretch an earlier level's
    deletion named, and deletes edges of the diagram. A k-shortest run deletes none. The
    edges deleted so far in the level are what ``check_voronoi_path`` holds paths to."""

    def __init__(self, params: PlanParams, ck: Checker) -> None:
        self.distinct = params.voronoi_candidates == "distinct"
        self.ck = ck
        self.deleted: set[tuple[int, int]] = set()
        #: the stretches named so far, by level
        self.named: list[tuple[int, tuple[Point, Point]]] = []
        self.path: VoronoiPath | None = None
        #: the level's last path failed on its stretch k (1-based): k and the stretch
        self.failure: tuple[int, tuple[Point, Point]] | None = None

    def built(self) -> None:
        """A new diagram: nothing of it deleted, no path of it tested yet."""
        self.deleted, self.path, self.failure = set(), None, None

    def path_tested(self, ev: VoronoiPath) -> None:
        self.path, self.failure = ev, None

    def call_failed(self, k: int) -> None:
        """L failed on the current path's stretch ``k`` (its end is the path's subgoal k)."""
        if self.path is not None and 0 < k < len(self.path.points):
            self.failure = (k, (self.path.points[k - 1], self.path.points[k]))

    def deleted_edges(
        self, seq: int, ev: VoronoiEdgesDeleted, diagram: VoronoiBuilt | None
    ) -> None:
        ck = self.ck
        if not self.distinct:
            ck.add(seq, "edges deleted in a run whose candidates are the k shortest paths")
            return
        if diagram is None or ev.level != diagram.level:
            ck.add(seq, f"edges deleted from diagram {ev.level}, which is not the current one")
            return
        have = {_edge((u, v)) for u, v, _g in diagram.edges}
        edges = [_edge((u, v)) for u, v in ev.edges]
        missing = [e for e in edges if e not in have]
        if missing or not edges:
            ck.add(seq, f"deleted edge {missing[0] if missing else None} is not the diagram's")
            return
        if ev.carried:
            if self.path is not None:
                ck.add(seq, "a carried deletion after the level's first path")
            if not any(lv < ev.level and same_stretch(s, ev.stretch) for lv, s in self.named):
                ck.add(seq, f"carried stretch {ev.stretch} was never named on an earlier level")
        elif self.failure is None or not same_stretch(self.failure[1], ev.stretch):
            ck.add(seq, f"stretch {ev.stretch} is not where L last failed on the path")
        else:
            assert self.path is not None
            expect = _under(self.path, self.failure[0], diagram)
            if set(edges) != expect:
                ck.add(
                    seq,
                    f"deleted {sorted(edges)}, the path's edges under the stretch are "
                    f"{sorted(expect)}",
                )
            self.named.append((ev.level, ev.stretch))
            self.failure = None
        self.deleted.update(edges)


def same_stretch(a: tuple[Point, Point], b: tuple[Point, Point]) -> bool:
    return same(a[0], b[0]) and same(a[1], b[1])


def _under(path: VoronoiPath, k: int, diagram: VoronoiBuilt) -> set[tuple[int, int]]:
    """The path's edges whose length along it overlaps its stretch k of equal stretches."""
    lengths = {_edge((u, v)): g for u, v, g in diagram.edges}
    steps = list(itertools.pairwise(path.route))
    arc = [0.0]
    for e in steps:
        arc.append(arc[-1] + lengths.get(_edge(e), 0.0))
    n = len(path.points) - 1
    lo, hi = arc[-1] * (k - 1) / n, arc[-1] * k / n
    return {_edge(e) for i, e in enumerate(steps) if arc[i] < hi and arc[i + 1] > lo}


class GraphCheck:
    """The grid planner's subgoal graph re-derived from the scene: node ids in order, one
    subgoal per cell in row-major order and inside its cell, each admissible, its node cost
    f recomputed, and the edges exactly the pairs of the same or 8-adjacent cells with their
    Euclidean lengths. Checked when the edges arrive (the graph is complete then)."""

    def __init__(
        self, scene: Scene, params: PlanParams, ck: Checker, world: World | None = None
    ) -> None:
        self.scene = scene
        self.params = params
        self.ck = ck
        self.grid: GridBuilt | None = None
        #: the scene's world; only its geometry is asked, never its offsets
        self.world = world if world is not None else World(scene)
        self.nodes: list[tuple[int, SubgoalSampled]] = []

    def grid_built(self, ev: GridBuilt) -> None:
        self.grid = ev

    def sampled(self, seq: int, ev: SubgoalSampled) -> None:
        self.nodes.append((seq, ev))

    def edges(self, seq: int, ev: EdgesAdded) -> None:
        if self.grid is None:
            return
        nodes = [n for _, n in self.nodes]
        for i, (s, n) in enumerate(self.nodes):
            if n.node != i:
                self.ck.add(s, f"subgoal {n.node} logged as node {i}: ids out of order")
                return
        self._cells(nodes)
        self._costs(nodes)
        self._samples()
        self._edges(seq, nodes, ev)

    def _cells(self, nodes: list[SubgoalSampled]) -> None:
        g = self.grid
        assert g is not None
        hi = np.array(self.scene.workspace.max)
        last: tuple[int, int] | None = None
        for s, n in self.nodes[2:]:
            i, j = n.cell
            if not (0 <= i < g.nx and 0 <= j < g.ny):
                self.ck.add(s, f"subgoal {n.node} in cell {n.cell}, outside the grid")
                continue
            if last is not None and (j, i) <= (last[1], last[0]):
                self.ck.add(s, f"subgoal {n.node} in cell {n.cell} out of row-major order")
            last = (i, j)
            c_lo = np.array(g.origin) + np.array([i, j]) * g.cell_size
            c_hi = np.minimum(c_lo + g.cell_size, hi)
            p = np.array(n.position)
            if (p < c_lo - 1e-9).any() or (p > c_hi + 1e-9).any():
                self.ck.add(s, f"subgoal {n.node} at {n.position} is not in its cell {n.cell}")

    def _node_costs(
        self, pos: np.ndarray, per_cell: int | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """f at each robot position and whether the robot may stand there, from the scene
        with the exact distance. With ``per_cell``, the positions are the grid's samples,
        that many per cell in row-major order: each object is then asked about the samples
        of the cells its box reaches only."""
        world = self.world
        f = np.zeros(len(pos))
        ok = world.robot_border_penetration(pos) <= 1e-9
        r = world.radius
        g = self.grid
        for k in range(world.n):
            x0, y0, x1, y1 = world.base_bounds[k]
            cand: np.ndarray | None = None
            if per_cell is not None and g is not None:
                i0, j0 = (np.floor((np.array([x0, y0]) - r - g.origin) / g.cell_size)).astype(int)
                i1, j1 = (np.floor((np.array([x1, y1]) + r - g.origin) / g.cell_size)).astype(int)
                i0, i1 = max(i0, 0), min(i1, g.nx - 1)
                j0, j1 = max(j0, 0), min(j1, g.ny - 1)
                if i0 > i1 or j0 > j1:
                    continue
                cells = (np.arange(j0, j1 + 1)[:, None] * g.nx + np.arange(i0, i1 + 1)).ravel()
                cand = (cells[:, None] * per_cell + np.arange(per_cell)).ravel()
            sub = pos if cand is None else pos[cand]
            hit = np.nonzero(
                (sub[:, 0] >= x0 - r)
                & (sub[:, 0] <= x1 + r)
                & (sub[:, 1] >= y0 - r)
                & (sub[:, 1] <= y1 + r)
            )[0]
            near = hit if cand is None else cand[hit]
            if not len(near):
                continue
            pads = world.pads[k]
            if len(pads.count) == 1:
                d = point_signed_distances(pos[near], pads)[:, 0] - r  # exact for one piece
            else:
                d = union_point_separations(pos[near], r, pads)[0]
            if world.movable[k]:
                f[near] -= np.minimum(0.0, world.weight[k] * d)
            else:
                ok[near] &= d >= -1e-9
        return f, ok

    def _costs(self, nodes: list[SubgoalSampled]) -> None:
        pos = np.array([n.position for n in nodes], dtype=np.float64).reshape(-1, 2)
        f, ok = self._node_costs(pos)
        for (s, n), want, fine in zip(self.nodes, f.tolist(), ok.tolist(), strict=True):
            if not math.isclose(n.node_cost, want, rel_tol=1e-7, abs_tol=1e-7):
                self.ck.add(s, f"subgoal {n.node}: node cost {n.node_cost}, the scene gives {want}")
            if n.node >= 2 and not fine:
                self.ck.add(s, f"subgoal {n.node} at {n.position} is not admissible")

    def _samples(self) -> None:
        """The samples drawn, re-drawn from the logged seed by the documented scheme (one
        ``Generator.random((cells, samples_per_cell, 2))`` over the cells in row-major
        order): each cell with an admissible sample has a subgoal, one of least node cost
        (to 1e-9), and its count of admissible samples; a cell
        with none has no subgoal."""
        g = self.grid
        assert g is not None
        prm = self.params
        lo, hi = np.array(self.scene.workspace.min), np.array(self.scene.workspace.max)
        ii, jj = np.meshgrid(np.arange(g.nx), np.arange(g.ny), indexing="xy")
        cells = np.stack([ii.ravel(), jj.ravel()], axis=1)
        cell_lo = lo + cells * g.cell_size
        cell_hi = np.minimum(cell_lo + g.cell_size, hi)
        k = prm.samples_per_cell
        u = np.random.default_rng(prm.seed).random((len(cells), k, 2))
        pts = cell_lo[:, None, :] + u * (cell_hi - cell_lo)[:, None, :]
        f, ok = self._node_costs(pts.reshape(-1, 2), per_cell=k)
        f, ok = f.reshape(-1, k), ok.reshape(-1, k)
        # all cells at once; only the cells with a problem are looked at one by one
        index = {(int(i), int(j)): c for c, (i, j) in enumerate(cells.tolist())}
        has = np.zeros(len(cells), dtype=bool)
        where = np.zeros((len(cells), 2))
        logged_count = np.zeros(len(cells), dtype=np.int64)
        seq_of: dict[int, tuple[int, SubgoalSampled]] = {}
        for s_, n in self.nodes[2:]:
            c = index.get((int(n.cell[0]), int(n.cell[1])))
            if c is None:
                continue  # outside the grid: reported by _cells
            has[c] = True
            where[c] = n.position
            logged_count[c] = n.admissible_samples
            seq_of[c] = (s_, n)
        any_ok = ok.any(axis=1)
        count = ok.sum(axis=1)
        best = np.where(ok, f, np.inf).min(axis=1)
        # equal costs computed by two kernels differ in their last bits, so any sample
        # within 1e-9 of the least is the planner's to choose
        ties = ok & (f <= best[:, None] + 1e-9)
        at = (np.abs(pts - where[:, None, :]).max(axis=2) <= 1e-9) & ties
        for c in np.nonzero(has & ~any_ok)[0].tolist():
            s_, n = seq_of[c]
            self.ck.add(s_, f"cell {tuple(n.cell)} has a subgoal but no admissible sample")
        for c in np.nonzero(~has & any_ok)[0].tolist():
            i, j = cells[c].tolist()
            self.ck.add(0, f"cell ({i}, {j}) has admissible samples but no subgoal")
        judged = has & any_ok
        for c in np.nonzero(judged & ~at.any(axis=1))[0].tolist():
            s_, n = seq_of[c]
            self.ck.add(s_, f"subgoal {n.node} is not its cell's sample of least node cost")
        for c in np.nonzero(judged & (logged_count != count))[0].tolist():
            s_, n = seq_of[c]
            self.ck.add(
                s_,
                f"subgoal {n.node}: {n.admissible_samples} admissible samples logged, "
                f"the scene gives {int(count[c])}",
            )

    def _edges(self, seq: int, nodes: list[SubgoalSampled], ev: EdgesAdded) -> None:
        by_cell: dict[tuple[int, int], list[int]] = {}
        for n in nodes:
            by_cell.setdefault(n.cell, []).append(n.node)
        want: dict[tuple[int, int], float] = {}
        for (ci, cj), members in by_cell.items():
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    for u in members:
                        for v in by_cell.get((ci + di, cj + dj), ()):
                            if u < v:
                                want[(u, v)] = math.dist(nodes[u].position, nodes[v].position)
        got = {(u, v): g for u, v, g in ev.edges}
        if set(got) != set(want):
            extra = sorted(set(got) - set(want))[:3]
            missing = sorted(set(want) - set(got))[:3]
            self.ck.add(
                seq, f"the edges are not the 8-adjacent pairs (extra {extra}, missing {missing})"
            )
            return
        for e, g in got.items():
            if not math.isclose(g, want[e], rel_tol=1e-9, abs_tol=1e-9):
                self.ck.add(seq, f"edge {e} has cost {g}, its length is {want[e]}")
                return
