"""The paper's alternative global planner (Section 3.3): candidate paths on a Voronoi diagram.

Which diagram. The paper weighs two definitions: points equidistant to two or more *edges*
of objects (sensitive to every wiggle of a shape, ill-defined for curved ones), or to two or
more *objects* (robust, but with no edge inside the region a single concave object encloses,
so a robot in a U has nothing to follow). We take the second and mend its weakness: the
diagram is built from points sampled along every object's outline (and the border), with the
edges between samples of *different* objects, which is the generalized Voronoi diagram of
the objects, plus the edges between samples of the *same* object that lie well away from its
outline (clearance of at least ``voronoi_pocket`` times the robot radius). Those are the
medial axis of the object's pockets: the paths into and out of a concave object's enclosure.

The search, as the paper describes it. Build the diagram of all objects, as if immovable;
test its candidate paths with the local planner L, from the initial state each time: the
shortest path, then (``voronoi_candidates``) the shortest avoiding the edges where L failed
(``distinct``), or the next of Yen's k shortest simple paths (``k-shortest``; see
``Candidates`` for why they are not distinct). When no untested path is left, delete
the lightest set of objects (all objects of the least weight still present) from the diagram
-- they stay in the world for L -- and build the next. The search ends with a path, or when
the diagram of the immovable objects alone has no untested path left.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.spatial import Voronoi

from .dijkstra import shortest_path
from .errors import ResourceError
from .events import (
    Point,
    Sink,
    SubgoalPromoted,
    SubgoalSampled,
    VoronoiBuilt,
    VoronoiEdgesDeleted,
    VoronoiObjectsDeleted,
    VoronoiPath,
)
from .geometry import Array
from .local_planner import Context, Motion, Runs
from .params import PlanParams
from .run import GOAL, START, PlanResult, Status, call_local, emit_run_start, finish_run
from .scene import Scene
from .world import World


@dataclass
class Diagram:
    nodes: Array  # (n, 2) junctions and ends
    adj: list[dict[int, tuple[float, list[tuple[float, float]]]]]  # node -> (length, polyline)
    objects: tuple[str, ...]  # the objects the diagram was built around


def _outline_samples(polys: list[Array], spacing: float) -> Array:
    pts = []
    for p in polys:
        q = np.vstack([p, p[:1]])
        for a, b in itertools.pairwise(q):
            n = max(1, math.ceil(float(np.hypot(*(b - a))) / spacing))
            t = np.arange(n)[:, None] / n
            pts.append(a + (b - a) * t)
    return np.concatenate(pts) if pts else np.zeros((0, 2))


def solid_of(scene: Scene, keep: list[int]) -> shapely.Geometry | None:
    """The objects ``keep`` as one prepared shape: what diagram edges and links may not cross."""
    if not keep:
        return None
    solid = shapely.union_all([shapely.Polygon(p) for i in keep for p in scene.objects[i].parts])
    shapely.prepare(solid)
    return solid


def build_diagram(
    scene: Scene, keep: list[int], params: PlanParams, solid: shapely.Geometry | None = None
) -> Diagram:
    """The diagram around objects ``keep`` (indices into the scene's objects) and the border;
    ``solid`` is ``solid_of(scene, keep)`` when the caller has it already."""
    spacing = params.voronoi_spacing
    lo = np.array(scene.workspace.min, dtype=np.float64)
    hi = np.array(scene.workspace.max, dtype=np.float64)
    sites: list[Array] = []
    labels: list[int] = []
    # the border's four sides are four sites: the room's walls are different walls
    corners = np.array([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]])
    for side in range(4):
        a, b = corners[side], corners[(side + 1) % 4]
        n = max(1, math.ceil(float(np.hypot(*(b - a))) / spacing))
        s = a + (b - a) * (np.arange(n)[:, None] / n)
        sites.append(s)
        labels += [-1 - side] * len(s)
    for i in keep:
        s = _outline_samples(
            [np.asarray(g.exterior.coords)[:-1] for g in _union_polygons(scene, i)], spacing
        )
        sites.append(s)
        labels += [i] * len(s)
    pts = np.concatenate(sites)
    lab = np.array(labels)
    vor = Voronoi(pts)
    ridges = np.array(vor.ridge_points)
    verts = np.array(vor.ridge_vertices)
    finite = (verts >= 0).all(axis=1)
    ridges, verts = ridges[finite], verts[finite]
    vx = vor.vertices
    inside = ((vx >= lo) & (vx <= hi)).all(axis=1)
    ok = inside[verts[:, 0]] & inside[verts[:, 1]]
    ridges, verts = ridges[ok], verts[ok]
    differ = lab[ridges[:, 0]] != lab[ridges[:, 1]]
    # same-object ridges far from the outline: the medial axis of the object's pockets
    mid = vx[verts].mean(axis=1)
    clearance = np.hypot(*(mid - pts[ridges[:, 0]]).T)
    pocket = ~differ & (clearance >= params.voronoi_pocket * scene.robot.radius)
    keep_ridge = differ | pocket
    ridges, verts = ridges[keep_ridge], verts[keep_ridge]
    # nothing of the diagram may cross an object it was built around
    if solid is None:
        solid = solid_of(scene, keep)
    if solid is not None and len(verts):
        lines = shapely.linestrings(np.stack([vx[verts[:, 0]], vx[verts[:, 1]]], axis=1))
        verts = verts[~shapely.intersects(solid, lines)]
    return _contract(vx, verts, tuple(scene.objects[i].id for i in keep))


def _union_polygons(scene: Scene, i: int) -> list[shapely.Polygon]:
    union = shapely.union_all([shapely.Polygon(p) for p in scene.objects[i].parts])
    return list(getattr(union, "geoms", [union]))


def _contract(vx: Array, edges: Array, objects: tuple[str, ...]) -> Diagram:
    """Merge chains of degree-2 vertices into single edges carrying their polylines."""
    nbrs: dict[int, set[int]] = {}
    for a, b in edges:
        if a == b:
            continue
        nbrs.setdefault(int(a), set()).add(int(b))
        nbrs.setdefault(int(b), set()).add(int(a))
    keep = {v for v, ns in nbrs.items() if len(ns) != 2}
    if not keep and nbrs:
        keep = {next(iter(nbrs))}
    index = {v: k for k, v in enumerate(sorted(keep))}
    adj: list[dict[int, tuple[float, list[tuple[float, float]]]]] = [{} for _ in index]
    seen: set[tuple[int, int]] = set()
    for v in sorted(keep):
        for w in sorted(nbrs[v]):
            if (v, w) in seen:
                continue
            chain = [v, w]
            prev, cur = v, w
            while cur not in keep:
                nxt = next(x for x in nbrs[cur] if x != prev)
                prev, cur = cur, nxt
                chain.append(cur)
            seen.add((chain[-1], chain[-2]))
            seen.add((v, w))
            line = [(float(vx[c][0]), float(vx[c][1])) for c in chain]
            length = float(np.hypot(*np.diff(np.array(line), axis=0).T).sum())
            a, b = index[v], index[chain[-1]]
            if a != b and (b not in adj[a] or adj[a][b][0] > length):
                adj[a][b] = (length, line)
                adj[b][a] = (length, line[::-1])
    nodes = np.array([vx[v] for v in sorted(keep)]).reshape(-1, 2)
    return Diagram(nodes, adj, objects)


def _with_ends(
    d: Diagram, start: Array, goal: Array, links: int, solid: shapely.Geometry | None = None
) -> Diagram:
    """The diagram with s and t joined to their nearest nodes by straight segments that,
    like the diagram's own edges, cross none of its objects (``solid``); only if no node can
    be joined so, to the nearest ones regardless, for L to try."""
    nodes = np.vstack([start, goal, d.nodes]) if len(d.nodes) else np.vstack([start, goal])
    adj: list[dict[int, tuple[float, list[tuple[float, float]]]]] = [{}, {}]
    for a in d.adj:
        adj.append({b + 2: v for b, v in a.items()})
    for end in (START, GOAL):
        p = nodes[end]
        if len(d.nodes):
            dist = np.hypot(*(d.nodes - p).T)
            order = np.argsort(dist, kind="stable")
            if solid is not None:
                segs = shapely.linestrings(
                    np.stack([np.broadcast_to(p, d.nodes[order].shape), d.nodes[order]], axis=1)
                )
                clear = order[~shapely.intersects(solid, segs)]
                order = clear if len(clear) else order
            for k in order[:links]:
                q = d.nodes[k]
                line = [(float(p[0]), float(p[1])), (float(q[0]), float(q[1]))]
                adj[end][int(k) + 2] = (float(dist[k]), line)
                adj[int(k) + 2][end] = (float(dist[k]), line[::-1])
    return Diagram(nodes, adj, d.objects)


def k_shortest_paths(
    adj: list[dict[int, tuple[float, list[tuple[float, float]]]]],
    s: int,
    t: int,
    k: int,
    positions: Array | None = None,
) -> list[tuple[float, list[int]]]:
    """Yen's algorithm: the ``k`` shortest simple paths from s to t, shortest first. With the
    nodes' ``positions`` each search is A* towards t (an edge is a polyline between its
    nodes, never shorter than the straight line): on a diagram of thousands of nodes it
    settles the nodes towards t, not the whole diagram."""
    # neighbour lists built once: the searches ask for them millions of times
    nbrs = [[(y, g) for y, (g, _line) in a.items()] for a in adj]
    heuristic = None
    if positions is not None:
        to_t = np.hypot(*(np.asarray(positions) - np.asarray(positions)[t]).T).tolist()
        heuristic = to_t.__getitem__

    def search(
        src: int, banned_nodes: set[int], banned_edges: set[tuple[int, int]]
    ) -> tuple[float, list[int]] | None:
        return shortest_path(
            nbrs.__getitem__,
            src,
            t,
            banned_nodes=banned_nodes,
            banned_edges=banned_edges,
            heuristic=heuristic,
        )

    first = search(s, set(), set())
    if first is None:
        return []
    found = [first]
    pool: list[tuple[float, list[int]]] = []
    while len(found) < k:
        _, last = found[-1]
        for i in range(len(last) - 1):
            spur, root = last[i], last[: i + 1]
            root_len = sum(adj[a][b][0] for a, b in itertools.pairwise(root))
            banned_edges = {
                (p[i], p[i + 1]) for _, p in found if len(p) > i + 1 and p[: i + 1] == root
            }
            banned_edges |= {(b, a) for a, b in banned_edges}
            rest = search(spur, set(root[:-1]), banned_edges)
            if rest is None:
                continue
            cand = (root_len + rest[0], root[:-1] + rest[1])
            if all(cand[1] != p for _, p in found) and all(cand[1] != p for _, p in pool):
                heapq.heappush(pool, cand)
        if not pool:
            break
        found.append(heapq.heappop(pool))
    return found


class Candidates:
    """A diagram's candidate paths, one after another (``voronoi_candidates``).

    ``k-shortest``: Yen's k shortest simple paths, in order of length, whatever L found on
    them. On a diagram sampled from outlines they are near copies of one another (on a
    25 m warehouse all six shortest paths of every diagram differ by a few tenths of a
    metre and fail in the same passage), and the paper prizes the diagram for the opposite:
    "it does not examine similar paths, because the edges of the Voronoi diagram are
    topologically distinct".

    ``distinct``: each path is the shortest of the diagram less the edges deleted so far:
    those under the stretch of a path where L failed (the paper's incremental repair of the
    grid, on the diagram), and, when the diagram is built, its edges that pass within
    ``width`` of a stretch where L failed on an earlier diagram (deleting the lightest
    objects reshapes the diagram elsewhere, not in a passage between two objects both
    kept). A path is then never a near copy of one that failed."""

    def __init__(
        self, d: Diagram, how: str, k: int, failed: list[tuple[Point, Point]], width: float
    ) -> None:
        self.d = d
        self.distinct = how == "distinct"
        #: the edges deleted so far, each both ways
        self.deleted: set[tuple[int, int]] = set()
        #: the deletions the diagram starts with: (stretch, edges) for each earlier failure
        self.carried: list[tuple[tuple[Point, Point], tuple[tuple[int, int], ...]]] = []
        self._yen: list[tuple[float, list[int]]] = []
        if not self.distinct:
            self._yen = k_shortest_paths(d.adj, START, GOAL, k, d.nodes)[::-1]
            return
        self._nbrs = [[(y, g) for y, (g, _line) in a.items()] for a in d.adj]
        self._to_t = np.hypot(*(d.nodes - d.nodes[GOAL]).T).tolist()
        if failed:
            pairs = [(a, b) for a, nb in enumerate(d.adj) for b in sorted(nb) if a < b]
            polylines = [d.adj[a][b][1] for a, b in pairs]
            lines = shapely.linestrings(
                np.concatenate([np.asarray(p) for p in polylines]),
                indices=np.repeat(np.arange(len(pairs)), [len(p) for p in polylines]),
            )
            tree = shapely.STRtree(lines)
            for stretch in failed:
                seg = shapely.LineString(stretch)
                hit = tree.query(seg, predicate="dwithin", distance=width)
                edges = tuple(sorted(pairs[int(i)] for i in hit))
                if edges:
                    self.carried.append((stretch, edges))
                    self._delete(edges)

    def next(self) -> tuple[float, list[int]] | None:
        """The next path to test, None when there is none."""
        if not self.distinct:
            return self._yen.pop() if self._yen else None
        return shortest_path(
            self._nbrs.__getitem__,
            START,
            GOAL,
            banned_edges=self.deleted,
            heuristic=self._to_t.__getitem__,
        )

    def failed(self, path: list[int], stretches: int, k: int) -> tuple[tuple[int, int], ...]:
        """L failed on stretch ``k`` (of ``stretches`` of equal length) of ``path``: the edges
        deleted for the paths after it (none for ``k-shortest``)."""
        if not self.distinct:
            return ()
        lens = [self.d.adj[a][b][0] for a, b in itertools.pairwise(path)]
        arc = np.concatenate([[0.0], np.cumsum(lens)]).tolist()
        lo, hi = arc[-1] * (k - 1) / stretches, arc[-1] * k / stretches
        edges = tuple(
            sorted(
                (min(a, b), max(a, b))
                for i, (a, b) in enumerate(itertools.pairwise(path))
                if arc[i] < hi and arc[i + 1] > lo
            )
        )
        self._delete(edges)
        return edges

    def _delete(self, edges: tuple[tuple[int, int], ...]) -> None:
        self.deleted.update(edges)
        self.deleted.update((b, a) for a, b in edges)


#: subgoals one Voronoi path may be cut into (each is a call of L)
MAX_WAYPOINTS = 100_000


def _waypoints(d: Diagram, path: list[int], spacing: float) -> list[tuple[float, float]]:
    """The path's polyline resampled every ``spacing`` at most: subgoals close enough for L."""
    line: list[tuple[float, float]] = []
    for a, b in itertools.pairwise(path):
        seg = d.adj[a][b][1]
        line.extend(seg if not line else seg[1:])
    # every ``spacing`` of arc length, and the end: chords never exceed the arc
    pts = np.array(line)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    total = float(arc[-1])
    pieces = total / spacing
    if not pieces < MAX_WAYPOINTS:
        raise ResourceError(
            f"cell_size {spacing:g} cuts a Voronoi path of {total:.3g} into more than "
            f"{MAX_WAYPOINTS:,} subgoals; choose a larger cell_size"
        )
    n = max(1, math.ceil(pieces - 1e-9))
    at = np.linspace(0.0, total, n + 1)
    xs = np.interp(at, arc, pts[:, 0])
    ys = np.interp(at, arc, pts[:, 1])
    out = [(float(x), float(y)) for x, y in zip(xs, ys, strict=True)]
    out[0], out[-1] = line[0], line[-1]
    return out


def plan_voronoi(
    scene: Scene,
    prm: PlanParams,
    out: Sink,
    *,
    cancel: Callable[[], bool] | None = None,
    runs: Runs = Runs(),
    max_memory: int | None = None,
) -> PlanResult:
    """G over the generalized Voronoi diagram (Section 3.3); the same result, events and log
    as the grid's (called through ``movplan.planner.plan``)."""
    t0 = time.perf_counter()
    world0 = World(scene)
    ctx = Context(prm, out, scene.robot.push_capacity, runs=runs)
    emit_run_start(out, ctx, scene, prm)
    start = np.array(scene.robot.start, dtype=np.float64)
    goal = np.array(scene.robot.goal, dtype=np.float64)
    out.emit(
        SubgoalSampled(ctx.tick(), START, (-1, -1), (float(start[0]), float(start[1])), 0.0, 1)
    )
    out.emit(SubgoalSampled(ctx.tick(), GOAL, (-1, -1), (float(goal[0]), float(goal[1])), 0.0, 1))
    movable = [i for i, o in enumerate(scene.objects) if o.movable]
    immovable = [i for i, o in enumerate(scene.objects) if not o.movable]
    weights = sorted({scene.objects[i].weight for i in movable})
    counters = {
        "diagrams": 0,
        "paths": 0,
        "local_calls": 0,
        "deletions": 0,
        "dijkstra_repairs": 0,
        "shove_aside_calls": 0,
        "deepest_recursion": 0,
        "candidates": 0,
        "objects_deleted": 0,
        "diagram_edges_deleted": 0,
        "subgoals": 0,
        "edges": 0,
    }
    next_node = 2
    status: Status | None = None
    chain: list[int] = []
    motions: list[Motion] = []
    final = world0.offsets.copy()
    #: the stretches (subgoal to subgoal) where L failed, for the diagrams after
    failed: list[tuple[Point, Point]] = []
    for level in range(len(weights) + 1):
        if status is not None:
            break
        if level > 0:
            gone = [
                scene.objects[i].id
                for i in movable
                if scene.objects[i].weight == weights[level - 1]
            ]
            counters["objects_deleted"] += len(gone)
            out.emit(VoronoiObjectsDeleted(ctx.tick(), tuple(gone), float(weights[level - 1])))
        keep = immovable + [
            i for i in movable if level == 0 or scene.objects[i].weight > weights[level - 1]
        ]
        solid = solid_of(scene, sorted(keep))
        diagram = _with_ends(
            build_diagram(scene, sorted(keep), prm, solid), start, goal, prm.voronoi_links, solid
        )
        counters["diagrams"] += 1
        graph_edges = tuple(
            (a, b, g)
            for a, nb in enumerate(diagram.adj)
            for b, (g, _l) in sorted(nb.items())
            if a < b
        )
        out.emit(
            VoronoiBuilt(
                ctx.tick(),
                level,
                diagram.objects,
                tuple((float(x), float(y)) for x, y in diagram.nodes),
                graph_edges,
            )
        )
        cands = Candidates(
            diagram, prm.voronoi_candidates, prm.voronoi_paths, failed, prm.voronoi_spacing
        )
        for stretch, edges in cands.carried:
            counters["diagram_edges_deleted"] += len(edges)
            out.emit(VoronoiEdgesDeleted(ctx.tick(), level, edges, stretch, True))
        for rank in range(prm.voronoi_paths):
            got = cands.next()
            if got is None:
                break
            length, path = got
            points = _waypoints(diagram, path, prm.cell_size)
            ids = [START] + list(range(next_node, next_node + len(points) - 2)) + [GOAL]
            for node, p in zip(ids[1:-1], points[1:-1], strict=True):
                out.emit(SubgoalSampled(ctx.tick(), node, (-1, -1), p, 0.0, 1))
            next_node += len(points) - 2
            counters["paths"] += 1
            counters["candidates"] += 1
            out.emit(
                VoronoiPath(ctx.tick(), level, rank, tuple(path), length, tuple(ids), tuple(points))
            )
            world = world0.copy()
            pieces: list[Motion] = []
            ok = True
            for k, (u, v, pu, pv) in enumerate(
                zip(ids, ids[1:], points, points[1:], strict=False), start=1
            ):
                if cancel is not None and cancel():
                    status = "interrupted"
                    break
                if counters["local_calls"] >= prm.max_local_calls:
                    status = "budget_exhausted"
                    break
                counters["local_calls"] += 1
                res = call_local(world, (u, v), pu, pv, ctx)
                if not res.reached:
                    ok = False
                    edges = cands.failed(path, len(points) - 1, k)
                    if edges:
                        failed.append((pu, pv))
                        counters["diagram_edges_deleted"] += len(edges)
                        out.emit(VoronoiEdgesDeleted(ctx.tick(), level, edges, (pu, pv), False))
                    break
                world.offsets = res.offsets.copy()
                pieces.extend(res.motions)
                out.emit(SubgoalPromoted(ctx.tick(), v, pv, u))
            if status is not None:
                break
            if ok:
                status = "success"
                chain, motions, final = ids, pieces, world.offsets
                break
    if status is None:
        status = "no_path"
    return finish_run(out, ctx, world0, status, motions, final, counters, chain, t0)
