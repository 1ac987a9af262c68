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
from numpy.typing import NDArray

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
from .voronoi_sites import Triangulation
from .world import World


@dataclass
class Diagram:
    nodes: Array  # (n, 2) junctions and ends
    adj: list[dict[int, tuple[float, list[tuple[float, float]]]]]  # node -> (length, polyline)
    objects: tuple[str, ...]  # the objects the diagram was built around


def _outline_samples(polys: list[Array], spacing: float) -> tuple[Array, NDArray[np.intp]]:
    """Points along every ring of ``polys``, every ``spacing`` at most: each edge from its
    first corner in equal parts. Also how many points each edge has, edges in order."""
    if not polys:
        return np.zeros((0, 2)), np.zeros(0, dtype=np.intp)
    a = np.concatenate(polys)
    sizes = np.array([len(p) for p in polys])
    ends = np.cumsum(sizes)
    nxt = np.arange(1, len(a) + 1)
    nxt[ends - 1] = ends - sizes
    d = a[nxt] - a
    parts = np.maximum(1, np.ceil(np.hypot(d[:, 0], d[:, 1]) / spacing)).astype(np.intp)
    edge = np.repeat(np.arange(len(a)), parts)
    k = np.arange(len(edge)) - np.repeat(np.cumsum(parts) - parts, parts)
    pts = a[edge] + d[edge] * (k / parts[edge])[:, None]
    return pts, parts


class Solid:
    """What diagram edges and links may not cross: the objects a diagram is built around,
    as an STR tree of their convex parts. A line meets the objects exactly when it meets
    one of their parts, so their union is never built (on a 200 m warehouse building it
    and asking it took 1.9 s a diagram, the tree 0.3 s)."""

    def __init__(self, parts: list[shapely.Polygon]) -> None:
        self.tree = shapely.STRtree(parts)

    def meets(self, lines: NDArray[np.object_]) -> NDArray[np.bool_]:
        """Whether each line meets an object."""
        hit = np.zeros(len(lines), dtype=bool)
        if len(lines):
            which, _ = self.tree.query(lines, predicate="intersects")
            hit[which] = True
        return hit


def part_polygons(scene: Scene) -> list[list[shapely.Polygon]]:
    """Each object's convex parts as polygons, made in one call (one a part took 0.14 s on
    a 200 m warehouse's 12,000 parts, and each weight level asked again)."""
    parts = [np.asarray(p, dtype=np.float64) for o in scene.objects for p in o.parts]
    if not parts:
        return [[] for _ in scene.objects]
    rings = np.repeat(np.arange(len(parts)), [len(p) for p in parts])
    flat = shapely.polygons(shapely.linearrings(np.concatenate(parts), indices=rings)).tolist()
    out, at = [], 0
    for o in scene.objects:
        out.append(flat[at : at + len(o.parts)])
        at += len(o.parts)
    return out


def solid_of(
    scene: Scene, keep: list[int], polygons: list[list[shapely.Polygon]] | None = None
) -> Solid | None:
    """The objects ``keep``, as what diagram edges and links may not cross (``polygons``:
    ``part_polygons(scene)``, when the caller has them)."""
    if not keep:
        return None
    if polygons is None:
        polygons = part_polygons(scene)
    return Solid([p for i in keep for p in polygons[i]])


class Sites:
    """A diagram's sites: points along the border's ring (its four sides four sites: the
    room's walls are different walls) and every object's outline, each labelled with its
    object, triangulated. The diagram of fewer objects deletes their sites
    (``voronoi_sites``), which rebuilds the triangulation only around them."""

    def __init__(self, scene: Scene, keep: list[int], spacing: float) -> None:
        lo = np.array(scene.workspace.min, dtype=np.float64)
        hi = np.array(scene.workspace.max, dtype=np.float64)
        corners = np.array([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]])
        outlines = [_outlines(scene, i) for i in keep]
        pts, parts = _outline_samples([corners, *(r for rs in outlines for r in rs)], spacing)
        corners_of = [sum(len(r) for r in rs) for rs in outlines]
        edge_site = np.concatenate(
            [np.arange(-1, -5, -1), np.repeat(np.array(keep, dtype=np.intp), corners_of)]
        )
        self.points = pts
        #: the object each point is a site of (-1 to -4: the border's sides)
        self.label = np.repeat(edge_site, parts)
        self.lo, self.hi = lo, hi
        self.triangulation = Triangulation(pts)

    def delete(self, gone: list[int]) -> None:
        """The sites of objects ``gone`` taken out."""
        self.triangulation.delete(np.isin(self.label, gone))


def build_diagram(
    scene: Scene,
    keep: list[int],
    params: PlanParams,
    solid: Solid | None = None,
    sites: Sites | None = None,
) -> Diagram:
    """The diagram around objects ``keep`` (indices into the scene's objects) and the border;
    ``solid`` is ``solid_of(scene, keep)`` and ``sites`` the sites of ``keep`` when the
    caller has them already."""
    if sites is None:
        sites = Sites(scene, keep, params.voronoi_spacing)
    pts, lab, lo, hi = sites.points, sites.label, sites.lo, sites.hi
    vx, ridges, verts = sites.triangulation.dual()
    inside = np.asarray(((vx >= lo) & (vx <= hi)).all(axis=1), dtype=bool)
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
        verts = verts[~solid.meets(lines)]
    return _contract(vx, verts, tuple(scene.objects[i].id for i in keep))


def _outlines(scene: Scene, i: int) -> list[Array]:
    """The outer rings of object i: its one convex part as it is, or its parts' union."""
    parts = scene.objects[i].parts
    if len(parts) == 1:
        return [np.asarray(parts[0], dtype=np.float64)]
    union = shapely.union_all([shapely.Polygon(p) for p in parts])
    return [np.asarray(g.exterior.coords)[:-1] for g in getattr(union, "geoms", [union])]


def _contract(vx: Array, edges: Array, objects: tuple[str, ...]) -> Diagram:
    """Merge chains of degree-2 vertices into single edges carrying their polylines.

    Every chain from a junction or end (a vertex of degree other than 2) is walked at once,
    a numpy step per vertex along them; each is kept from whichever of its two ends comes
    first in the order (end, next vertex), and of several chains between the same two
    nodes the shortest (the first of equals)."""
    e = np.asarray(edges, dtype=np.intp).reshape(-1, 2)
    e = e[e[:, 0] != e[:, 1]]
    if not len(e):
        return Diagram(np.zeros((0, 2)), [], objects)
    # both directions of each distinct edge, sorted: each vertex's neighbours in order
    n = len(vx)
    both = np.sort(np.concatenate([e[:, 0] * n + e[:, 1], e[:, 1] * n + e[:, 0]]))
    both = both[np.concatenate([[True], both[1:] != both[:-1]])]
    frm, to = both // n, both % n
    degree = np.bincount(frm, minlength=n)
    keep = (degree > 0) & (degree != 2)
    if not keep.any():
        # a lone cycle: the first vertex the edges name stands for it
        keep[int(e[0, 0])] = True
    kept = np.nonzero(keep)[0]
    index = np.full(n, -1, dtype=np.intp)
    index[kept] = np.arange(len(kept))
    first_row = np.searchsorted(frm, np.arange(n))
    # the two neighbours of each degree-2 vertex (only those are walked through)
    one = to[np.minimum(first_row, len(to) - 1)]
    two = to[np.minimum(first_row + 1, len(to) - 1)]
    rows = np.nonzero(keep[frm])[0]
    start, head = frm[rows], to[rows]
    end, before_end = head.copy(), start.copy()
    walked_ids, walked_nodes = [], []
    ids = np.nonzero(~keep[head])[0]
    prev, cur = start[ids], head[ids]
    while len(ids):
        nxt = np.where(one[cur] != prev, one[cur], two[cur])
        prev, cur = cur, nxt
        walked_ids.append(ids)
        walked_nodes.append(cur)
        done = keep[cur]
        end[ids[done]] = cur[done]
        before_end[ids[done]] = prev[done]
        ids, prev, cur = ids[~done], prev[~done], cur[~done]
    # the chain walked from its other end: its start pair (end, vertex before it)
    key = start * n + head
    walk = np.nonzero(np.searchsorted(key, end * n + before_end) >= np.arange(len(rows)))[0]
    # every chain kept as one run of vertices: its start, its head, the vertices walked
    inner_count = np.zeros(len(rows), dtype=np.intp)
    if walked_ids:
        chain_of = np.concatenate(walked_ids)
        order = np.argsort(chain_of, kind="stable")
        inner, chain_of = np.concatenate(walked_nodes)[order], chain_of[order]
        inner_count = np.bincount(chain_of, minlength=len(rows))
    sizes = 2 + inner_count[walk]
    at = np.concatenate([[0], np.cumsum(sizes)])
    flat = np.empty(int(at[-1]), dtype=np.intp)
    flat[at[:-1]] = start[walk]
    flat[at[:-1] + 1] = head[walk]
    if walked_ids:
        slot = np.full(len(rows), -1, dtype=np.intp)
        slot[walk] = at[:-1]
        mine = slot[chain_of] >= 0
        first_inner = np.concatenate([[0], np.cumsum(inner_count)])[chain_of]
        rank = np.arange(len(chain_of)) - first_inner
        flat[(slot[chain_of] + 2 + rank)[mine]] = inner[mine]
    coords = vx[flat]
    lengths = np.hypot(*np.diff(coords, axis=0).T)
    points = list(zip(coords[:, 0].tolist(), coords[:, 1].tolist(), strict=True))
    # each chain's length as numpy sums its pieces (not ``sum``: Python 3.12's compensates):
    # in order for fewer than 8, a column of them at a time for every such chain at once,
    # and by numpy itself (pairwise) from 8 on: the lengths of every diagram before, to
    # the bit
    starts, ends = at[:-1], at[1:]
    count = ends - starts - 1
    total = np.zeros(len(starts))
    for j in range(7):
        has = count > j
        total[has] += lengths[starts[has] + j]
    for c in np.flatnonzero(count >= 8).tolist():
        total[c] = lengths[starts[c] : ends[c] - 1].sum()
    adj: list[dict[int, tuple[float, list[tuple[float, float]]]]] = [{} for _ in kept]
    ends_a = index[flat[starts]].tolist()
    ends_b = index[flat[ends - 1]].tolist()
    for lo, hi, a, b, length in zip(
        starts.tolist(), ends.tolist(), ends_a, ends_b, total.tolist(), strict=True
    ):
        if a != b and (b not in adj[a] or adj[a][b][0] > length):
            line = points[lo:hi]
            adj[a][b] = (length, line)
            adj[b][a] = (length, line[::-1])
    nodes = np.array([vx[v] for v in kept.tolist()]).reshape(-1, 2)
    return Diagram(nodes, adj, objects)


def _with_ends(
    d: Diagram, start: Array, goal: Array, links: int, solid: Solid | None = None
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
                order = _nearest_clear(p, d.nodes, order, links, solid)
            for k in order[:links]:
                q = d.nodes[k]
                line = [(float(p[0]), float(p[1])), (float(q[0]), float(q[1]))]
                adj[end][int(k) + 2] = (float(dist[k]), line)
                adj[int(k) + 2][end] = (float(dist[k]), line[::-1])
    return Diagram(nodes, adj, d.objects)


def _nearest_clear(
    p: Array, nodes: Array, order: NDArray[np.intp], links: int, solid: Solid
) -> NDArray[np.intp]:
    """The first ``links`` of ``order`` (nodes nearest p first) whose segment from p crosses
    none of ``solid``, or all of ``order`` if none does: asked of the nearest first, in
    blocks that double, not of every node of the diagram (400,000 on a 200 m warehouse)."""
    found: list[NDArray[np.intp]] = []
    have, lo, size = 0, 0, max(4 * links, 16)
    while lo < len(order) and have < links:
        block = order[lo : lo + size]
        segs = shapely.linestrings(
            np.stack([np.broadcast_to(p, nodes[block].shape), nodes[block]], axis=1)
        )
        clear = block[~solid.meets(segs)]
        found.append(clear)
        have += len(clear)
        lo, size = lo + size, 2 * size
    if not have:
        return order
    return np.concatenate(found)[:links]


#: a shortest-path search towards a fixed t: (source, banned nodes, banned edges) -> path
Search = Callable[[int, set[int], set[tuple[int, int]]], tuple[float, list[int]] | None]


def searcher(
    adj: list[dict[int, tuple[float, list[tuple[float, float]]]]],
    t: int,
    positions: Array | None = None,
) -> Search:
    """Shortest paths to t on the diagram's graph, avoiding the nodes and edges given. With
    the nodes' ``positions`` each search is A* towards t (an edge is a polyline between its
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

    return search


def k_shortest_paths(
    adj: list[dict[int, tuple[float, list[tuple[float, float]]]]],
    s: int,
    t: int,
    k: int,
    positions: Array | None = None,
) -> list[tuple[float, list[int]]]:
    """Yen's algorithm: the ``k`` shortest simple paths from s to t, shortest first, each
    search a ``searcher``'s (A* towards t with the nodes' ``positions``)."""
    search = searcher(adj, t, positions)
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
        self._search = searcher(d.adj, GOAL, d.nodes)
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
        return self._search(START, set(), self.deleted)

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
    polygons = part_polygons(scene)
    # every object's sites, triangulated once: each level deletes the lightest ones' sites
    sites = Sites(scene, list(range(len(scene.objects))), prm.voronoi_spacing)
    for level in range(len(weights) + 1):
        if status is not None:
            break
        if level > 0:
            lightest = [i for i in movable if scene.objects[i].weight == weights[level - 1]]
            gone = [scene.objects[i].id for i in lightest]
            counters["objects_deleted"] += len(gone)
            out.emit(VoronoiObjectsDeleted(ctx.tick(), tuple(gone), float(weights[level - 1])))
            sites.delete(lightest)
        keep = immovable + [
            i for i in movable if level == 0 or scene.objects[i].weight > weights[level - 1]
        ]
        solid = solid_of(scene, sorted(keep), polygons)
        diagram = _with_ends(
            build_diagram(scene, sorted(keep), prm, solid, sites),
            start,
            goal,
            prm.voronoi_links,
            solid,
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
