"""The executable mode: a task level over executed pushes (``docs/executable-mode.md``).

The paper leaves what its heuristic cannot do to "a higher level task planner" (Sections
3.1 and 5). This is one, in the spirit of Stilman & Kuffner's and Moghaddam & Masehian's
recursive planners, and every object motion in it is driven by the robot (``movplan.push``).
It searches task states (where the robot is, every object's offset, the objects kept out of
routes), greedy best-first on the route's estimate (``GREED``):

1. **Route.** A roadmap of the free space (``Roadmap``: lattice points and points along the
   free space's edge, so that a narrow passage is kept) on which Dijkstra finds the
   cheapest route from the robot to the goal; inside each movable's reach a unit of length
   costs ``1 + CROSSING + weight`` (``TaskRoute``).
2. **Subtask.** The first movable the route meets is the object to clear: "clear X out of
   the rest of the route" (``ClearTask``). Candidate pushes: along 16 headings and X's
   edge normals, from the first contact behind X the robot can reach, driving X and the
   objects touching it ahead (a chain within the push capacity) as far as the sweeps stay
   clear. Children: the cheapest pushes that clear it, else those that most shorten its
   stretch of route, and the farthest pushes on other headings; the pushes of another
   object out of the way of a push it stopped (one level deeper); and the same state with
   X kept out of the routes.
3. **Execute.** The branch to the first state whose route meets no movable is executed:
   each push's approach (a free path, string-pulled), the push (``PushMade``, then an
   ``ObjectMoved`` per member, then the robot's ``push`` motion), and the route to the goal.

Budgets count iterations: ``max_subtasks`` states expanded. States equal in their objects'
offsets, the robot's nearest roadmap point and the closed objects are one; so are states
whose objects stand within a quarter step of another's, with the same closed objects and
the robot in the same part of the free space. Each state is routed when it is made.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph
import scipy.spatial
import shapely

from .confinement import always_covered, bounded_offsets, confinement
from .errors import ResourceError
from .events import (
    AlwaysCovered,
    ClearOutcome,
    ClearTask,
    ObjectConfined,
    ObjectMoved,
    PullMade,
    PushMade,
    RobotMoved,
    RobotPurpose,
    Sink,
    TaskRoute,
)
from .global_planner import default_memory_limit
from .local_planner import Context, Motion, Runs
from .params import PlanParams
from .push import Push, Space
from .run import (
    ExecutableCounters,
    PlanResult,
    Status,
    emit_run_start,
    finish_run,
    zero_counts,
)
from .scene import Scene
from .world import World

Point = tuple[float, float]
#: distances and predecessors over the free roadmap from the robot, and its roadmap point
WalkMap = tuple[np.ndarray, np.ndarray, int]
#: the robot's paths (and their lengths) to points, over one walk map
#: a path of the robot and its length
Walk = tuple[list[Point], float]
Walks = dict[Point, Walk | None]

#: lattice step, in robot radii
STEP_RADII = 0.5
#: how much farther than ``Space.d`` a lattice point keeps from what it avoids: a lattice
#: edge (at most sqrt 2 steps) between two points that keep it cuts a rounded corner of
#: radius r by at most r(1 - sqrt(1 - 1/8)) < 0.07 r
LATTICE_MARGIN = 0.07
#: how far (in lattice steps) a point off the lattice looks for the lattice point it joins,
#: nearest rings first: a goal in a pocket narrower than the lattice sees resolve is joined
#: by a longer straight segment
ATTACH_REACH = (2, 4, 8)
#: roadmap points a point joins by, cheapest first, whose segments are checked at once
#: before the rest are (the first mostly serves; an unreachable point asks them all)
ATTACH_FIRST = 4
#: the rings a contact point looks in for the walk map's roadmap point it joins
WALK_REACH = (2, 4)
#: headings tried for each push, evenly spaced, besides the object's edge normals
HEADINGS = 16
#: routes keep out of where a movable stands at every offset it can reach (session 17;
#: ``confinement.always_covered``): False routes through them as through any movable
ALWAYS_COVERED = True
#: route cost per unit length inside a movable's reach, on top of 1: ``1 + weight``
CROSSING = 1.0
#: a push's last part-step, found by halving, when it is at least this part of a step
BISECTIONS = 6
MIN_PART_STEP = 0.1
#: contacts per heading whose first step is checked for all headings at once (the rest of a
#: heading's only when the robot reaches none of these)
FIRST_CONTACTS = 8
#: contacts tried per heading (nearest the centroid's line first)
MAX_CONTACTS = 48
#: children of a subtask: the cheapest clearing pushes, or else the best advancing ones, on
#: headings at least ``DISTINCT_DEG`` apart
CLEARING = 3
ADVANCING = 2
#: and, where nothing clears, the farthest push on another heading (a push that neither
#: clears nor advances is the last resort: more of them widen the search, not deepen it)
DISPLACING = 1
#: subtasks within subtasks: clear Y out of the way of X's push (1 level), and how many such
#: objects Y per subtask
MAX_SUBTASK_DEPTH = 1
MAKING_WAY = 2
#: and how many contacts out of the robot's reach get a subtask clearing the way to them
ACCESS = 2
DISTINCT_DEG = 30.0
#: weight of the route's estimate against the cost so far. Infinite (since session 12):
#: greedy best-first, states ordered by their route's estimate alone, the cost so far only
#: breaking ties, and a state whose route meets no movable before every other. A finite
#: weight is weighted A* (10 in session 10, 5 before): the cost so far pulls the search back
#: to shallow states, and the puzzles that need a long run of small pushes of two objects in
#: turn (Fig. 5, mog15, mirrored mog05) run out of the budget; from 6.5 to 24 the 45
#: Moghaddam worlds as they are and mirrored gave 36-37 solved, infinite 40 and Fig. 5
GREED = math.inf
#: once a plan is found after ``IMPROVE_FROM`` expansions or more, the search goes on for
#: this many expansions again per expansion it took (at most ``IMPROVE_MAX``) and returns
#: the cheapest plan found by then: the first is the greedy search's, often not its best
#: (mog01 99.55 against 54.4 seven expansions on). A plan the first subtask finds (the
#: route's one blocker cleared) is returned as found: that is the paper's own choice on
#: Figs. 2-4, which a cheaper plan by this mode's costs would overturn on Fig. 4 (the
#: L-shape pushed, 9.12, against the wider passage's triangle, 12.13)
IMPROVE = 1.0
IMPROVE_MAX = 10
IMPROVE_FROM = 2
#: the weight the search takes once it has a plan, for the expansions it goes on for: 1,
#: A*'s order, so they go to the states cheapest by cost so far plus route (greedy to a
#: first plan, then by cost, as anytime searches do); negative keeps ``GREED``. On the 45
#: worlds the 37 plans both searches find cost 836.1 summed, against 863.9 kept greedy
#: (mog25 23.79 against 31.65, mirrored mog03 15.16 against 21.33; mog13 17.59 against
#: 11.12 the other way) and 820.2 in session 11's weighted search
IMPROVE_GREED = 1.0
#: a subtask that clears its object fewer ways than ``CLEARING`` also keeps the ``RESERVE``
#: farthest pushes that do not, their states waiting as if their routes were
#: ``RESERVE_HANDICAP`` times longer. With the clearing pushes alone, a world whose one way
#: to clear an object leads nowhere had nothing else to try, and whether the route let that
#: one push clear hung on where the lattice fell: at some of six lattice phases mog19 and
#: mog07 had no plan and mog17 ran out of budget. A handicap of infinity (the reserve only
#: once nothing else waits) left mog17 out of budget at three phases; 2 lost one run; 1.25
#: solves every Moghaddam world and Fig. 5 at all six
RESERVE = 1
RESERVE_HANDICAP = 1.25
#: where the lattice's first column and row stand, in steps from the workspace's lower left
#: corner (x, y): what the mode solves should not hang on it (``docs/executable-mode.md``)
LATTICE_PHASE = (0.5, 0.5)
#: bytes a roadmap point costs while planning (its coordinates, about 4 edges with their
#: lengths and exact checks, the sparse graph, the Dijkstras' arrays): the 50 m warehouse's
#: 57,477 points took 80 MB above the interpreter, rounded up
BYTES_PER_POINT = 1600
#: walk maps kept (two arrays of the roadmap's size each): more than a state's children
WALK_MAPS = 16
#: roadmap points within this many steps are joined (a lattice point's 8 neighbours)
NEIGHBOUR_STEPS = 1.5
#: how far inside the free space its edge points are, in tolerances
BOUNDARY_INSET = 0.05


class Roadmap:
    """Where the robot's centre may go, as a graph: the points of a lattice (step ``h``)
    clear of the immovables and the border, and points along the edge of that free space
    (every ``h``), which keep a passage the lattice's rows miss, however narrow; edges join
    points within ``NEIGHBOUR_STEPS`` steps whose straight segment clears the immovables and
    the border, checked exactly once. Each movable's reach (the points within ``Space.d``
    plus ``LATTICE_MARGIN`` of it) is kept per object and updated when it moves."""

    def __init__(self, space: Space, h: float) -> None:
        self.space, self.h = space, h
        x0, y0, x1, y1 = space.bounds
        xs = np.arange(x0 + LATTICE_PHASE[0] * h, x1, h)
        ys = np.arange(y0 + LATTICE_PHASE[1] * h, y1, h)
        xx, yy = np.meshgrid(xs, ys, indexing="ij")
        grid = np.column_stack([xx.ravel(), yy.ravel()])
        static = space.static
        inside = ~shapely.intersects_xy(static, grid[:, 0], grid[:, 1])
        pts = [grid[inside]]
        free = shapely.box(x0, y0, x1, y1).difference(static)
        rim = free.buffer(-BOUNDARY_INSET * space.tol).boundary
        if not rim.is_empty:
            n = max(1, int(rim.length / h))
            edge = shapely.get_coordinates(rim.interpolate(np.arange(n) * (rim.length / n)))
            pts.append(edge[~shapely.intersects_xy(static, edge[:, 0], edge[:, 1])])
        self.pts = np.concatenate(pts) if pts else np.zeros((0, 2))
        self.tree = scipy.spatial.cKDTree(self.pts)
        pairs = self.tree.query_pairs(NEIGHBOUR_STEPS * h, output_type="ndarray")
        if len(pairs):
            segs = shapely.linestrings(
                np.stack([self.pts[pairs[:, 0]], self.pts[pairs[:, 1]]], axis=1)
            )
            pairs = pairs[~shapely.intersects(static, segs)]
        self.edges = pairs.reshape(-1, 2)
        a, b = self.pts[self.edges[:, 0]], self.pts[self.edges[:, 1]]
        self.length = np.hypot(*(b - a).T)
        # the graph's structure, built once: each stored entry's edge and row, so that a
        # graph of new weights is the structure less its closed edges, not a new sort
        n, e = len(self.pts), len(self.edges)
        ids = scipy.sparse.csr_matrix(
            (
                np.concatenate([np.arange(e), np.arange(e)]) + 1.0,
                (
                    np.concatenate([self.edges[:, 0], self.edges[:, 1]]),
                    np.concatenate([self.edges[:, 1], self.edges[:, 0]]),
                ),
            ),
            shape=(n, n),
        )
        self._entry_edge = ids.data.astype(np.intp) - 1
        self._entry_row = np.repeat(np.arange(n), np.diff(ids.indptr))
        self._entry_col = ids.indices
        grow = space.r * LATTICE_MARGIN
        self.grown = [
            sh.buffer(space.d + grow, quad_segs=4) if m else None
            for sh, m in zip(space.shape, space.movable, strict=True)
        ]
        self.reach: dict[int, np.ndarray] = {}
        #: points a movable covers wherever it can go, and edges across them (``fix``)
        self.fixed = np.zeros(len(self.pts), dtype=bool)
        self.cut = np.zeros(len(self.edges), dtype=bool)
        self.covered: shapely.Geometry = shapely.Polygon()
        for i, m in enumerate(space.movable):
            if m:
                self.update(i)

    def __len__(self) -> int:
        return len(self.pts)

    def point(self, k: int) -> Point:
        return (float(self.pts[k, 0]), float(self.pts[k, 1]))

    def update(self, i: int) -> None:
        """Object ``i``'s reach where it stands now."""
        g = self.grown[i]
        assert g is not None
        dx, dy = self.space.offsets[i]
        x0, y0, x1, y1 = g.bounds
        lo = np.array([x0 + dx, y0 + dy])
        hi = np.array([x1 + dx, y1 + dy])
        centre, half = (lo + hi) / 2, float(np.hypot(*(hi - lo))) / 2
        near = np.asarray(self.tree.query_ball_point(centre, half), dtype=np.intp)
        if len(near):
            p = self.pts[near]
            near = near[shapely.contains_xy(g, p[:, 0] - dx, p[:, 1] - dy)]
        self.reach[i] = near

    def fix(self, cores: list[shapely.Geometry]) -> None:
        """Close the points in ``cores`` to every route, and the edges across them (an area
        thinner than a step lies between two lattice points): no push can ever let the
        robot stand there (``confinement.always_covered``)."""
        if not cores:
            return
        area = shapely.union_all([self.covered, *cores])
        shapely.prepare(area)
        self.covered = area
        self.fixed |= shapely.contains_xy(area, self.pts[:, 0], self.pts[:, 1])
        if len(self.edges):
            a, b = self.pts[self.edges[:, 0]], self.pts[self.edges[:, 1]]
            self.cut |= ~self.off_covered(a, b)

    def off_covered(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Whether each segment a[k]-b[k] keeps out of the areas ``fix`` closed."""
        if self.covered.is_empty:
            return np.ones(len(a), dtype=bool)
        out: np.ndarray = ~shapely.intersects(
            self.covered, shapely.linestrings(np.stack([a, b], axis=1))
        )
        return out

    def penalty(self, closed_objects: set[int]) -> np.ndarray:
        """Extra cost per unit length at each point (inf: closed)."""
        p = np.where(self.fixed, math.inf, 0.0)
        sp = self.space
        for i, near in self.reach.items():
            w = sp.weight[i]
            p[near] += math.inf if (i in closed_objects or w > sp.capacity) else CROSSING + w
        return p

    def free(self) -> np.ndarray:
        """Points clear of every movable too, where the robot walks without pushing."""
        return self._outside(self.reach)

    def clear_of_cores(self) -> np.ndarray:
        """Points outside every movable grown by ``Space.d`` itself, not by the reach's
        margin too: where the robot's centre may stand, though an edge from one in a
        margin may clip the object (asked only by the walk map through the margins, so
        found here, not kept up to date as each object moves)."""
        core: dict[int, np.ndarray] = {}
        for i, near in self.reach.items():
            g = self.space.inflated0[i]
            dx, dy = self.space.offsets[i]
            p = self.pts[near]
            core[i] = near[shapely.intersects_xy(g, p[:, 0] - dx, p[:, 1] - dy)]
        return self._outside(core)

    def _outside(self, sets: dict[int, np.ndarray]) -> np.ndarray:
        f = np.ones(len(self.pts), dtype=bool)
        for near in sets.values():
            f[near] = False
        return f

    def graph(self, pen: np.ndarray, veto: np.ndarray | None = None) -> scipy.sparse.csr_matrix:
        """The roadmap; an edge costs its length x (1 + its ends' mean penalty), and an
        edge of infinite cost (or ``veto``ed) is left out. The arrays are those a sparse
        matrix built from the finite edges would have (rows, then columns, in order)."""
        a, b = self.edges[:, 0], self.edges[:, 1]
        per_edge = self.length * (1.0 + 0.5 * (pen[a] + pen[b]))
        per_edge[self.cut] = np.inf
        if veto is not None:
            per_edge = np.where(veto, np.inf, per_edge)
        w = per_edge[self._entry_edge]
        ok = np.isfinite(w)
        n = len(self.pts)
        indptr = np.concatenate([[0], np.cumsum(np.bincount(self._entry_row[ok], minlength=n))])
        return scipy.sparse.csr_matrix((w[ok], self._entry_col[ok], indptr), shape=(n, n))

    def near(self, p: Point, radius: float) -> np.ndarray:
        return np.asarray(self.tree.query_ball_point(p, radius), dtype=np.intp)

    def back(self, k: int, pred: np.ndarray) -> list[Point]:
        """The points from ``k`` back to the source of the Dijkstra whose predecessors are
        ``pred``."""
        out = []
        while k >= 0:
            out.append(self.point(k))
            k = int(pred[k])
        return out


class TaskPlanner:
    def __init__(self, scene: Scene, prm: PlanParams, ctx: Context) -> None:
        self.scene, self.prm, self.ctx = scene, prm, ctx
        self.space = Space(scene, prm.contact_tolerance)
        sp = self.space
        h = scene.robot.radius * STEP_RADII
        self.h = h
        self.map = Roadmap(sp, h)
        #: the offsets each movable can reach among the immovables, where they are bounded
        self.offsets0 = bounded_offsets(sp)
        self.covered = always_covered(sp, self.offsets0) if ALWAYS_COVERED else []
        self.map.fix([shapely.Polygon(a) for c in self.covered for a in c.areas])
        self.robot: Point = (float(scene.robot.start[0]), float(scene.robot.start[1]))
        self.goal: Point = (float(scene.robot.goal[0]), float(scene.robot.goal[1]))
        self.motions: list[Motion] = []
        self.closed: set[int] = set()
        #: the last ``WALK_MAPS`` walk maps, each with the robot's paths to contact points
        #: from where it stands (``walk_to``): headings share most of an object's contact
        #: points, and a state is routed when it is made, then expanded later
        self._walk_maps: dict[tuple[object, ...], tuple[WalkMap | None, Walks]] = {}
        self._walks: Walks = {}
        self._wide: dict[tuple[object, ...], WalkMap | None] = {}
        self.counts = zero_counts(ExecutableCounters)
        self.headings = [np.array(u) for u in square_headings(HEADINGS)]

    # roadmap searches ---------------------------------------------------------------------

    def _attach(
        self,
        p: Point,
        dist: np.ndarray | None,
        usable: np.ndarray,
        *,
        static_only: bool = False,
        priced: set[int] | None = None,
        reaches: Sequence[int] = ATTACH_REACH,
    ) -> tuple[int, float] | None:
        """The roadmap point the robot at ``p`` joins (by a clear straight segment) at the
        least cost, and that cost: the segment's length, plus ``dist`` there if given.
        ``static_only``: the segment need only clear the immovables and the border (a
        route's ends may cross movables: they are what the route is to clear). ``priced``
        (the closed objects): as ``static_only``, the segment priced as the roadmap's edges
        are where it meets a movable (``_join_prices``)."""
        rm = self.map
        tried = 0.0
        for reach in reaches:
            ks = rm.near(p, reach * self.h)
            ks = ks[usable[ks]]
            if not len(ks):
                continue
            q = rm.pts[ks]
            seg = np.hypot(q[:, 0] - p[0], q[:, 1] - p[1])
            keep = seg >= tried
            ks, q, seg = ks[keep], q[keep], seg[keep]
            base = dist[ks] if dist is not None else 0.0
            if priced is not None:
                cost = seg * self._join_prices(p, q, priced) + base
            else:
                cost = seg + base
            order = np.lexsort((ks, cost))
            order = order[np.isfinite(cost[order])]
            if priced is not None and len(order):
                # the price holds the checks
                return int(ks[order[0]]), float(cost[order[0]])
            # the cheapest whose segment is clear: the first few asked at once, then the rest
            for lo, hi in ((0, ATTACH_FIRST), (ATTACH_FIRST, len(order))):
                chunk = order[lo:hi]
                if not len(chunk):
                    continue
                ends = rm.pts[ks[chunk]]
                starts = np.repeat(np.asarray([p], dtype=np.float64), len(chunk), 0)
                if static_only:
                    ok = self.space.segments_off_static(starts, ends)
                    ok &= self.map.off_covered(starts, ends)
                else:
                    ok = self.space.segments_clear(starts, ends)
                first = np.flatnonzero(ok)
                if len(first):
                    o = int(chunk[first[0]])
                    return int(ks[o]), float(cost[o])
            tried = reach * self.h
        return None

    def _join_prices(self, p: Point, q: np.ndarray, shut: set[int]) -> np.ndarray:
        """What a unit length of each segment from ``p`` to a point of ``q`` costs: inf
        through the immovables or the border, 1 where it meets no movable, and where it
        does ``1 + CROSSING + weight`` of the first it meets (inf if that one is ``shut``
        or too heavy), as the roadmap's edges are priced. A robot that has just pushed
        stands beside the object: unpriced, its route's first segment could cut through
        the object's reach and the search would clear the same object again."""
        sp = self.space
        a = np.repeat(np.asarray([p], dtype=np.float64), len(q), 0)
        ok = sp.segments_off_static(a, q) & self.map.off_covered(a, q)
        price = np.where(ok, 1.0, math.inf)
        # the segments clear of the solid: one tree query tells which meet no movable
        # (price 1) and which movable the others meet first
        inside = np.flatnonzero(ok)
        for o, hit in zip(inside.tolist(), sp.blockers(p, q[inside]), strict=True):
            if hit is not None:
                w = sp.weight[hit]
                price[o] = math.inf if hit in shut or w > sp.capacity else 1.0 + CROSSING + w
        out: np.ndarray = price
        return out

    def route(
        self, target: Point | None = None, closed: set[int] | None = None
    ) -> tuple[list[Point], float] | None:
        """The cheapest route from the robot to ``target`` (default the goal) over the
        roadmap, crossing the movables at their cost (``closed`` ones not at all, default
        the state's); None if the target is closed off."""
        end = self.goal if target is None else target
        shut = self.closed if closed is None else closed
        pen = self.map.penalty(shut)
        g = self.map.graph(pen)
        finite = np.isfinite(pen)
        end_at = self._attach(end, None, finite, static_only=True)
        if end_at is None:
            return None
        dist, pred = scipy.sparse.csgraph.dijkstra(
            g, directed=False, indices=end_at[0], return_predecessors=True
        )
        dist = dist + end_at[1]
        start_at = self._attach(self.robot, dist, finite, priced=shut)
        if start_at is None:
            return None
        path = [self.robot, *self.map.back(start_at[0], pred), end]
        return _dedupe(path), float(start_at[1])

    def walk_map(self) -> WalkMap | None:
        """Distances and predecessors over the free roadmap from the robot's point (kept
        for the last ``WALK_MAPS`` places of the robot and the objects)."""
        key = (self.robot, self.space.offsets.tobytes())
        got = self._walk_maps.pop(key, None)
        if got is None:
            got = (self._walk_map(), {})
            if len(self._walk_maps) >= WALK_MAPS:
                del self._walk_maps[next(iter(self._walk_maps))]
        self._walk_maps[key] = got
        self._walks = got[1]
        return got[0]

    def _walk_map(
        self, usable: np.ndarray | None = None, veto: np.ndarray | None = None
    ) -> WalkMap | None:
        """Dijkstra from the robot over the roadmap's ``usable`` points (default the free
        ones), less the ``veto``ed edges."""
        free = self.map.free() if usable is None else usable
        pen = np.where(free, 0.0, np.inf)
        at = self._attach(self.robot, None, free)
        if at is None:
            return None
        dist, pred = scipy.sparse.csgraph.dijkstra(
            self.map.graph(pen, veto), directed=False, indices=at[0], return_predecessors=True
        )
        return dist + at[1], pred, at[0]

    def _unmapped(self) -> WalkMap:
        """A walk map that reaches no roadmap point (where the robot joins none)."""
        n = len(self.map)
        return np.full(n, np.inf), np.full(n, -9999, dtype=np.int32), -1

    def _wide_walk_map(self) -> WalkMap | None:
        """The walk map through the reaches' margins too, each edge there checked against
        the movables: the robot passes between an object and a wall closer than the
        margin's lattice allows (kept per state as the walk map is)."""
        key = (self.robot, self.space.offsets.tobytes())
        if key in self._wide:
            return self._wide[key]
        rm = self.map
        free = rm.free()
        ok = rm.clear_of_cores()
        a, b = rm.edges[:, 0], rm.edges[:, 1]
        edgy = np.flatnonzero(ok[a] & ok[b] & ~(free[a] & free[b]))
        veto = np.zeros(len(rm.edges), dtype=bool)
        if len(edgy):
            veto[edgy] = ~self.space.segments_clear(rm.pts[a[edgy]], rm.pts[b[edgy]])
        got = self._walk_map(ok, veto)
        if len(self._wide) >= WALK_MAPS:
            del self._wide[next(iter(self._wide))]
        self._wide[key] = got
        return got

    def walk_to(self, maps: WalkMap, c: Point) -> tuple[list[Point], float] | None:
        """The robot's path to ``c`` through the free space, string-pulled, and its length."""
        if c not in self._walks:
            self._walks[c] = self._walk_to(maps, c)
        return self._walks[c]

    def _walk_to(self, maps: WalkMap, c: Point) -> tuple[list[Point], float] | None:
        dist, pred, _ = maps
        if self.space.segment_clear(self.robot, c):
            return [self.robot, c], math.dist(self.robot, c)
        free = np.isfinite(dist)
        at = self._attach(c, dist, free, reaches=WALK_REACH)
        if at is None:
            wide = self._wide_walk_map()
            if wide is None:
                return None
            dist, pred, _ = wide
            at = self._attach(c, dist, np.isfinite(dist), reaches=WALK_REACH)
        if at is None:
            return None
        back = [c, *self.map.back(at[0], pred), self.robot]
        path = self._pull(_dedupe(back[::-1]))
        return path, sum(map(math.dist, path[:-1], path[1:]))

    def settle_walks(self, maps: WalkMap, cs: Sequence[Point]) -> None:
        """Fill ``walk_to``'s answers, all at once, for the contacts of ``cs`` it answers
        without a search: one in plain sight of the robot (the straight walk), and one with
        no point of the walk map within ``WALK_REACH`` to join (unreachable: most contacts
        of a subtask). One segment query and one tree query for all, where ``walk_to``
        asks a segment and two ball queries per contact; the rest are left to it."""
        todo = [c for c in dict.fromkeys(cs) if c not in self._walks]
        if not todo:
            return
        pts = np.asarray(todo, dtype=np.float64)
        sight = self.space.segments_clear(np.repeat([self.robot], len(todo), 0), pts)
        dist = maps[0]
        rings = self.map.tree.query_ball_point(pts, max(WALK_REACH) * self.h)
        for c, seen, ks in zip(todo, sight.tolist(), rings, strict=True):
            if seen:
                self._walks[c] = ([self.robot, c], math.dist(self.robot, c))
                continue
            near = np.asarray(ks, dtype=np.intp)
            if np.isfinite(dist[near]).any():
                continue
            # nothing of the walk map to join: unreachable, unless through the margins
            wide = self._wide_walk_map()
            if wide is None or not np.isfinite(wide[0][near]).any():
                self._walks[c] = None

    def _pull(self, path: list[Point]) -> list[Point]:
        """String-pulling: from each kept point, the farthest later point in plain sight."""
        out = [path[0]]
        pts = np.asarray(path, dtype=np.float64)
        i = 0
        while i < len(path) - 1:
            later = pts[i + 2 :]
            clear = np.flatnonzero(
                self.space.segments_clear(np.repeat(pts[i : i + 1], len(later), 0), later)
            )
            j = i + 2 + int(clear[-1]) if len(clear) else i + 1
            out.append(path[j])
            i = j
        return out

    # the subtask ------------------------------------------------------------------------

    def first_blocker(self, path: list[Point]) -> tuple[int, int] | None:
        for s in range(len(path) - 1):
            b = self.space.blocker(path[s], path[s + 1])
            if b is not None:
                return s, b
        return None

    def clear(self, x: int, region: Region, depth: int = 0) -> Subtask:
        """Subtask: clear object ``x`` out of ``region``. Per heading, the shortest push that
        takes the chain out of it (clearing), or else the one that most shortens the chain's
        share of it (advancing); the ``CLEARING`` cheapest clearing pushes on distinct
        headings, else the ``ADVANCING`` best advancing ones. Where a heading's sweep is
        stopped by a movable object short of clearing, and ``depth`` allows, the sub-subtask
        "clear that object out of the sweep" adds its pushes (``Subtask.making_way``)."""
        sp = self.space
        out = Subtask("cannot_clear")
        maps = self.walk_map()
        if maps is None:
            # no roadmap point in the robot's pocket: it still reaches the contacts in
            # plain sight of where it stands (wedged against the object, the push from
            # there), and the margins' walk map may join it
            maps = self._unmapped()
        step = self.h
        shape = sp.placed(x)
        extent = math.dist(shape.bounds[:2], shape.bounds[2:])
        longest = extent + 4 * sp.r
        clearing: list[Option] = []
        advancing: list[tuple[float, Option]] = []
        farthest: list[Option] = []
        #: headings whose push something stopped short: (the walk's length, the heading,
        #: the chain, how far it went, the step it could not make, the region)
        stopped: list[tuple[float, np.ndarray, tuple[int, ...], float, float, Region]] = []
        #: contacts a push could start from that the robot cannot reach, with the chain
        #: and the heading (whether the chain can make its first step is asked later)
        unreached: list[tuple[Point, tuple[int, ...], np.ndarray]] = []
        share: dict[tuple[bool, tuple[int, ...]], float] = {}
        headings = self.headings + _normals(shape)
        pulls = self.prm.manipulation == "push-pull"
        whole = 0  # whole steps a push along u may take before it passes ``longest``
        while whole * step < longest:
            whole += 1
        for pull in (False, True) if pulls else (False,):
            if pull and clearing:
                # the robot grasps only where no push clears x
                break
            tries = self._tries(x, headings, maps, pull)
            reached = [t for t in tries if t.contact is not None and t.walk is not None]
            reach = iter(
                sp.reach(
                    [t.chain for t in reached],
                    np.array([t.contact for t in reached]).reshape(-1, 2),
                    np.array([t.heading for t in reached]).reshape(-1, 2),
                    (whole + 1) * step,
                    pull,
                ).tolist()
            )
            for t in tries:
                if pull and clearing:
                    break
                if t.contact is None or t.walk is None:
                    # a push from there would move: the robot is what cannot get there
                    if t.unreached is not None:
                        unreached.append((t.unreached, t.chain, t.heading))
                    continue
                far = next(reach)
                u, chain, c = t.heading, t.chain, t.contact
                approach, a_len = t.walk
                reg = region.pulled() if pull else region
                # the same chain on many headings: its share of the region is asked once
                before = share.get((pull, chain))
                if before is None:
                    before = share[(pull, chain)] = reg.covered(sp, chain)
                weight = sum(sp.weight[m] for m in chain)
                best: tuple[float, Option] | None = None
                steps: list[Option] = []
                done = False
                # how much of the region each whole step leaves the chain in, up to
                # the first that clears it or the first the push cannot make: only
                # that far is asked
                if not step < far:
                    asked = 0
                elif math.isfinite(far):
                    asked = min(whole, int(far // step) + 1)
                else:
                    asked = whole
                ks = np.arange(1, asked + 1)
                along = (
                    reg.covered_along(sp, chain, np.stack([u[0] * ks * step, u[1] * ks * step], 1))
                    if asked
                    else np.zeros(0)
                )
                clears = np.flatnonzero(along <= 1e-9)
                left = along[: clears[0] + 1 if len(clears) else asked].tolist()
                limit = len(left) if len(clears) or asked == whole else whole
                n, stop = _whole_steps(far, step, limit)
                dists = [(k * step, left[k - 1]) for k in range(1, n + 1)]
                if stop:
                    # what stopped it is asked only if a making-way subtask needs it
                    stopped.append((a_len, u, chain, n * step, (n + 1) * step, reg))
                    # the last part-step the sweeps allow: a push stops where it meets
                    # something, not at the last whole step before it
                    last = _as_far(far, n * step, (n + 1) * step)
                    if last - n * step >= MIN_PART_STEP * step:
                        to = (float(u[0] * last), float(u[1] * last))
                        dists.append((last, reg.covered(sp, chain, to)))
                for dist, after in dists:
                    out.candidates += 1
                    push = Push(chain, c, (float(u[0] * dist), float(u[1] * dist)), weight, pull)
                    option = Option(push, approach, a_len + push.distance * (1.0 + weight))
                    steps.append(option)
                    if after <= 1e-9:
                        clearing.append(option)
                        done = True
                        break
                    gain = before - after
                    if gain > 1e-6 and (best is None or gain > best[0] + 1e-9):
                        best = (gain, option)
                if best is not None and not done:
                    advancing.append(best)
                if steps and not done:
                    # the farthest push on this heading, and the one half as far
                    for o in {id(o): o for o in (steps[-1], steps[(len(steps) - 1) // 2])}.values():
                        if best is None or best[1] is not o:
                            farthest.append(o)
        # pushes that only move the object elsewhere, farthest first: the next state's
        # route judges them
        far = sorted(farthest, key=lambda o: (-o.push.distance, o.cost))
        if clearing:
            out.outcome = "cleared"
            out.options = _distinct(sorted(clearing, key=lambda o: o.cost), CLEARING)
            if RESERVE and len(out.options) < CLEARING:
                # fewer ways to clear it than asked for: the farthest push that does not,
                # kept in reserve, in case every way that clears it leads nowhere
                out.reserve = _distinct(far, RESERVE, taken=out.options)
            return out
        if advancing:
            ranked = [o for _, o in sorted(advancing, key=lambda go: (-go[0], go[1].cost))]
            out.outcome = "advanced"
            out.options = _distinct(ranked, ADVANCING)
        out.options += _distinct(far, DISPLACING, taken=out.options)
        if depth < MAX_SUBTASK_DEPTH:
            tried: set[int] = set()
            for _, u, chain, s0, s1, reg in sorted(stopped, key=lambda t: t[0]):
                y = sp.sweep_hit(chain, u * s1)
                if y is None or y in tried or not sp.movable[y] or sp.weight[y] > sp.capacity:
                    continue
                tried.add(y)
                way = self._needed(chain, u, s0, reg, longest)
                sub = self.clear(y, Region(way, by_reach=False), depth + 1)
                out.candidates += sub.candidates
                out.making_way += [o for o in sub.options if not set(o.push.chain) & set(chain)]
                if len(tried) == MAKING_WAY:
                    break
            # the objects in the way of the robot to a contact it cannot reach
            # those a push from would move its chain by a step: asked until ACCESS are found
            movable_from = (c for c, chain, u in unreached if sp.sweep_clear(chain, u * step))
            for c in itertools.islice(movable_from, ACCESS):
                found = self.route(target=c, closed=self.closed | {x})
                if found is None:
                    continue
                path, _ = found
                way_hit = self.first_blocker(path)
                if way_hit is None or way_hit[1] == x or way_hit[1] in tried:
                    continue
                at, y = way_hit
                tried.add(y)
                sub = self.clear(y, Region(_line(path[at:]), by_reach=True), depth + 1)
                out.candidates += sub.candidates
                out.making_way += sub.options
        return out

    def _tries(
        self, x: int, headings: Sequence[np.ndarray], maps: WalkMap, pull: bool
    ) -> list[Try]:
        """For each heading x may be pushed (or pulled) on: the chain, and the first
        contact the robot reaches and can push from by one step with the walk there
        ((approach, length)); or, when it reaches none, no contact and the first one it
        could push from were it there (None if none), which an access subtask may open if
        the chain's first step is clear (asked there, for the few it takes).
        A pull holds x on the side it goes to and drags x alone (nothing it would drive
        ahead follows the robot)."""
        sp, step = self.space, self.h
        asked: list[tuple[np.ndarray, tuple[int, ...], list[Point]]] = []
        for u in headings:
            chain = (
                ((x,) if sp.weight[x] <= sp.capacity + 1e-9 else None) if pull else sp.chain(x, u)
            )
            if chain is not None:
                way = -u if pull else u
                asked.append((u, chain, sp.contacts(x, way, 0.5 * step, MAX_CONTACTS, self.robot)))
        # whether a push from each contact would move the chain by one step: the first few
        # of every heading at once (the robot mostly reaches one of them), the rest of a
        # heading's only if it needs them
        found: list[tuple[Point | None, Walk | None, Point | None]] = [(None, None, None)] * len(
            asked
        )
        pending = list(range(len(asked)))
        for lo, hi in ((0, FIRST_CONTACTS), (FIRST_CONTACTS, MAX_CONTACTS)):
            oks = self._movable_from([asked[h] for h in pending], lo, hi)
            # each heading's contacts a push from would move the chain, in order
            cans = [
                [c for c, can in zip(asked[h][2][lo:hi], ok, strict=True) if can]
                for h, ok in zip(pending, oks, strict=True)
            ]
            self.settle_walks(maps, [c for cs in cans for c in cs])
            still = []
            for h, cs in zip(pending, cans, strict=True):
                pushable, walk, at = found[h]
                for c in cs:
                    pushable = pushable or c
                    walk = self.walk_to(maps, c)
                    if walk is not None:
                        at = c
                        break
                found[h] = (pushable, walk, at)
                if walk is None:
                    still.append(h)
            pending = still
        out: list[Try] = []
        for (u, chain, _), (pushable, walk, at) in zip(asked, found, strict=True):
            if walk is not None:
                out.append(Try(u, chain, at, walk, None))
            else:
                out.append(Try(u, chain, None, None, pushable))
        return out

    def _movable_from(
        self, asked: list[tuple[np.ndarray, tuple[int, ...], list[Point]]], lo: int, hi: int
    ) -> list[list[bool]]:
        """For each heading asked, whether the robot at each of its contacts lo..hi-1 would
        move the chain by one step (one segment query for all)."""
        step = self.h
        segs = [(c, u, chain) for u, chain, cs in asked for c in cs[lo:hi]]
        starts = np.array([c for c, _, _ in segs], dtype=np.float64).reshape(-1, 2)
        ahead = np.array([u for _, u, _ in segs]).reshape(-1, 2)
        flat = iter(
            self.space.segments_clear_each(
                starts, starts + ahead * step, [chain for _, _, chain in segs]
            ).tolist()
        )
        return [[next(flat) for _ in cs[lo:hi]] for _, _, cs in asked]

    def _needed(
        self, chain: tuple[int, ...], u: np.ndarray, s0: float, region: Region, longest: float
    ) -> shapely.Geometry:
        """The sweep a push of ``chain`` along ``u`` needs from ``s0`` on to clear
        ``region`` (as far as ``longest`` if it never would), as an area other objects must
        leave."""
        sp = self.space
        step = self.h
        saved = sp.offsets.copy()
        s = max(s0, step)
        while s < longest:
            sp.set_offsets(saved)
            sp.apply(Push(chain, (0.0, 0.0), (float(u[0] * s), float(u[1] * s)), 0.0))
            if region.covered(sp, chain) <= 1e-9:
                break
            s += step
        sp.set_offsets(saved)
        return shapely.union_all(sp.sweep(chain, u * s0, u * s))

    # the search --------------------------------------------------------------------------

    def load(self, node: Node) -> None:
        """Make ``node``'s state the current one."""
        sp = self.space
        changed = np.nonzero((sp.offsets != node.offsets).any(axis=1))[0]
        sp.set_offsets(node.offsets)
        for i in changed.tolist():
            self.map.update(i)
        self.robot = node.robot
        self.closed = set(node.closed)

    def evaluate(self, node: Node) -> None:
        """The node's route and its first blocker; emits ``TaskRoute``."""
        ctx, sp = self.ctx, self.space
        self.load(node)
        found = self.route()
        self.counts["routes"] += 1
        if found is None:
            ctx.sink.emit(TaskRoute(ctx.tick(), node.id, node.parent, (), None, ()))
            return
        path, cost = found
        node.route, node.estimate = path, cost
        node.blocker = self.first_blocker(path)
        crossed = self._crossed(path)
        ctx.sink.emit(
            TaskRoute(
                ctx.tick(),
                node.id,
                node.parent,
                tuple(path),
                cost,
                tuple(sp.ids[i] for i in crossed),
            )
        )

    def run(self, cancel: Callable[[], bool] | None) -> tuple[Status, list[Node]]:
        """Best-first over task states in ``_rank``'s order (greedy on the route's
        estimate). A state is evaluated (its route found) when it is made, so that it waits
        in the queue with its own estimate: a push that lets the robot walk on, or opens a
        shorter way, ranks by the route it opens, not by its parent's. After the first plan
        the search goes on a while (``IMPROVE``) and returns the cheapest plan found.
        First, where one object confines the robot away from the goal wherever it can be
        pushed (``movplan.confinement``), there is nothing to search: ``no_path`` at once."""
        ctx, sp = self.ctx, self.space
        proof = confinement(sp, self.robot, self.goal, self.offsets0)
        if proof is not None:
            ctx.sink.emit(ObjectConfined(ctx.tick(), sp.ids[proof.obj], proof.hull, proof.cells))
            return "no_path", []
        for c in self.covered:
            ctx.sink.emit(AlwaysCovered(ctx.tick(), sp.ids[c.obj], c.hull, c.areas))
        root = Node(0, -1, self.robot, sp.offsets.copy(), frozenset(), 0.0)
        nodes = [root]
        heap: list[tuple[tuple[int, float, float], int]] = []
        seen = {self._key(root)}
        regions: set[tuple[object, ...]] = set()
        greed = GREED

        def admit(node: Node) -> None:
            self.load(node)
            same = self._region_key(node)
            if same in regions:
                # the objects where another state had them, the robot free to walk to
                # where it stood there: nothing new to try
                return
            regions.add(same)
            self.evaluate(node)
            if node.route:
                heapq.heappush(heap, (_rank(node, greed), node.id))

        admit(root)
        expansions = 0
        best: Node | None = None
        stop_at = 0
        exhausted = False
        while heap:
            _, nid = heapq.heappop(heap)
            node = nodes[nid]
            if node.blocker is None:
                # a plan, at its exact cost: kept if the cheapest yet
                if best is None:
                    more = min(int(IMPROVE * expansions), IMPROVE_MAX)
                    stop_at = expansions + (more if expansions >= IMPROVE_FROM else 0)
                    if IMPROVE_GREED >= 0:
                        greed = IMPROVE_GREED
                        heap = [(_rank(nodes[i], greed), i) for _, i in heap]
                        heapq.heapify(heap)
                if best is None or node.cost + node.estimate < best.cost + best.estimate:
                    best = node
                continue
            if best is not None:
                if expansions >= stop_at:
                    break
                if node.cost + node.estimate >= best.cost + best.estimate:
                    # its route alone costs what the best plan does
                    continue
            if expansions >= self.prm.max_subtasks:
                exhausted = True
                break
            if cancel is not None and cancel():
                return "interrupted", []
            expansions += 1
            self.load(node)
            x, rest = self.subtask(node)
            task = self.clear(x, rest)
            outcome, n = task.outcome, task.candidates
            self.counts["clear_tasks"] += 1
            self.counts["cleared"] += outcome == "cleared"
            self.counts["cannot_clear"] += outcome == "cannot_clear"
            self.counts["push_candidates"] += n
            children: list[Node] = []
            kept = len(task.options) + len(task.making_way)
            for k, opt in enumerate(task.options + task.making_way + task.reserve):
                offsets = sp.offsets.copy()
                for m in opt.push.chain:
                    offsets[m] += np.asarray(opt.push.shift)
                children.append(
                    Node(
                        0,
                        nid,
                        opt.push.end,
                        offsets,
                        node.closed,
                        node.cost + opt.cost,
                        opt,
                        reserve=k >= kept,
                    )
                )
            # and the same state with x kept out of the routes: go around it instead
            children.append(Node(0, nid, node.robot, node.offsets, node.closed | {x}, node.cost))
            fresh = []
            for child in children:
                key = self._key(child)
                if key in seen:
                    continue
                seen.add(key)
                child.id = len(nodes)
                nodes.append(child)
                fresh.append(child)
            ctx.sink.emit(
                ClearTask(
                    ctx.tick(),
                    nid,
                    sp.ids[x],
                    node.blocker[0],
                    outcome,
                    tuple(c.id for c in fresh),
                    n,
                )
            )
            for child in fresh:
                admit(child)
        if best is not None:
            return "success", self._branch(nodes, best)
        return ("budget_exhausted" if exhausted else "no_path"), []

    def subtask(self, node: Node) -> tuple[int, Region]:
        """An evaluated state's subtask: its route's first blocker, and the route from
        where it meets it on (with the whole route, for pulls)."""
        assert node.blocker is not None
        seg, x = node.blocker
        return x, Region(_line(node.route[seg:]), by_reach=True, whole=_line(node.route))

    def _region_key(self, node: Node) -> tuple[object, ...]:
        """A loaded state as the search tells states apart once evaluated: the objects'
        offsets to a quarter step, the closed objects, and the part of the free space the
        robot stands in (its lowest roadmap point)."""
        maps = self.walk_map()
        part = -1
        if maps is not None:
            reach = np.flatnonzero(np.isfinite(maps[0]))
            part = int(reach.min()) if len(reach) else -1
        grid = np.round(node.offsets / (0.25 * self.h)).astype(np.int64)
        return (part, grid.tobytes(), node.closed)

    def _key(self, node: Node) -> tuple[object, ...]:
        cell = int(self.map.tree.query(node.robot)[1]) if len(self.map) else -1
        return (cell, tuple(np.round(node.offsets, 6).ravel().tolist()), node.closed)

    def _branch(self, nodes: list[Node], last: Node) -> list[Node]:
        out = [last]
        while out[-1].parent >= 0:
            out.append(nodes[out[-1].parent])
        return out[::-1]

    # execution ---------------------------------------------------------------------------

    def execute(self, branch: list[Node]) -> None:
        """The plan along the branch found: each push's approach and push, then the last
        node's route to the goal."""
        self.load(branch[0])
        for node in branch[1:]:
            if node.option is not None:
                self.push(node.id, node.option)
        last = branch[-1]
        self.load(last)
        self.move_robot(self._pull(last.route), "travel")

    def move_robot(self, path: list[Point], purpose: RobotPurpose) -> None:
        if len(path) < 2:
            return
        pts = tuple(path)
        self.ctx.sink.emit(RobotMoved(self.ctx.tick(), purpose, pts))
        self.motions.append(Motion("robot", pts))
        self.robot = path[-1]

    def push(self, node: int, opt: Option) -> None:
        """One push (or pull) of the plan: the approach, then the motions in the order the
        robot meets nothing: a push moves the chain, front first, then the robot behind it;
        a pull moves the robot, then the object it drags."""
        sp, ctx, push = self.space, self.ctx, opt.push
        self.move_robot(opt.approach, "approach")
        ids = tuple(sp.ids[m] for m in push.chain)
        if push.pull:
            ctx.sink.emit(PullMade(ctx.tick(), node, ids[0], push.contact, push.shift, push.weight))
            self.move_robot([push.contact, push.end], "pull")
        else:
            ctx.sink.emit(PushMade(ctx.tick(), node, ids, push.contact, push.shift, push.weight))
        for m in reversed(push.chain):
            o0 = (float(sp.offsets[m][0]), float(sp.offsets[m][1]))
            o1 = (o0[0] + push.shift[0], o0[1] + push.shift[1])
            path = (o0, o1)
            ctx.sink.emit(
                ObjectMoved(ctx.tick(), sp.ids[m], path, math.dist(o0, o1), float(sp.weight[m]))
            )
            self.motions.append(Motion("object", path, id=sp.ids[m], weight=float(sp.weight[m])))
        sp.apply(push)
        for m in push.chain:
            self.map.update(m)
        if push.pull:
            self.counts["pulls"] += 1
            return
        self.move_robot([push.contact, push.end], "push")
        self.counts["pushes"] += 1
        self.counts["longest_chain"] = max(self.counts["longest_chain"], len(push.chain))

    def _crossed(self, path: list[Point]) -> list[int]:
        """The movables the route crosses, in the order it meets them."""
        line = _line(path)
        tree, idx = self.space.tree()
        hits = [idx[k] for k in tree.query(line, predicate="intersects")]
        where = {}
        for i in hits:
            cut = self.space.inflated(i).intersection(line)
            where[i] = (
                line.project(shapely.Point(shapely.get_coordinates(cut)[0]))
                if not cut.is_empty
                else 0.0
            )
        return sorted(hits, key=lambda i: (where[i], i))


@dataclass(frozen=True, slots=True)
class Region:
    """What a subtask clears an object out of: the rest of a route (``by_reach``: the
    object is in it while its reach, the offset shape, meets the line), or the sweep of
    another push (the object's shape must leave the area)."""

    geom: shapely.Geometry
    by_reach: bool
    #: the whole route, the stretch that leads to the object as well: what a pull must
    #: clear it out of, since a pull drags it back the way the robot came
    whole: shapely.Geometry | None = None

    def pulled(self) -> Region:
        """The region a pull clears the object out of."""
        return self if self.whole is None else Region(self.whole, self.by_reach)

    def covered(self, sp: Space, members: tuple[int, ...], shift: Point = (0.0, 0.0)) -> float:
        """How much of it the members take, moved on by ``shift``: route length, or area
        (measured with the region moved back instead, which measures the same)."""
        return float(self.covered_along(sp, members, np.array([shift]))[0])

    def covered_along(self, sp: Space, members: tuple[int, ...], shifts: np.ndarray) -> np.ndarray:
        """``covered`` for each of many shifts (K x 2) at once (a push's every whole step
        in one call of each shapely function, not one call a step)."""
        k = len(shifts)
        many = np.full(k, self.geom, dtype=object)
        coords = shapely.get_coordinates(many)
        many = shapely.set_coordinates(
            many.copy(), coords - np.repeat(shifts, len(coords) // max(k, 1), axis=0)
        )
        total = np.zeros(k)
        for m in members:
            if self.by_reach:
                total = total + shapely.length(shapely.intersection(many, sp.inflated(m)))
            else:
                total = total + shapely.area(shapely.intersection(many, sp.placed(m)))
        return total


class Try(NamedTuple):
    """A heading tried in a subtask."""

    heading: np.ndarray
    chain: tuple[int, ...]
    #: the first contact the robot reaches and can push (or pull) from, and the walk there
    contact: Point | None
    walk: Walk | None
    #: when it reaches none: the first contact a push would move the chain from, were the
    #: robot there, or None (an access subtask may open the way to it if the chain's first
    #: step is clear, asked only then: ``Subtask.unreached``)
    unreached: Point | None


@dataclass
class Subtask:
    outcome: ClearOutcome
    options: list[Option] = field(default_factory=list)
    #: pushes of other objects out of the way of this one's pushes
    making_way: list[Option] = field(default_factory=list)
    #: pushes that do not clear it, kept where few do (``RESERVE_HANDICAP``)
    reserve: list[Option] = field(default_factory=list)
    candidates: int = 0


@dataclass(frozen=True, slots=True)
class Option:
    """A push worth trying, with the robot's approach to its contact point and its cost
    (approach length + push distance x (1 + chain weight))."""

    push: Push
    approach: list[Point]
    cost: float


@dataclass(eq=False)
class Node:
    """A task state: where the robot is, every offset, the objects kept out of its routes,
    the cost of getting there, and the push that did (None: the same state, one more
    object kept out)."""

    id: int
    parent: int
    robot: Point
    offsets: np.ndarray
    closed: frozenset[int]
    cost: float
    option: Option | None = None
    route: list[Point] = field(default_factory=list)
    estimate: float = math.inf
    blocker: tuple[int, int] | None = None
    #: made by a reserve push: it waits as if its route were ``RESERVE_HANDICAP`` longer
    reserve: bool = False


def _rank(node: Node, greed: float) -> tuple[int, float, float]:
    """An evaluated state's place in the search's queue, least first. A route that meets no
    movable is the plan's last leg, its cost exact: the state stands for the goal reached,
    at the plan's whole cost, and with ``greed`` infinite comes before every state still
    blocked; those are ordered by their route's estimate, then by their cost so far. A
    finite ``greed`` ranks every state by cost so far plus ``greed`` x its estimate (x 1 for
    a free route). A reserve state's estimate counts ``RESERVE_HANDICAP`` times."""
    whole = node.cost + node.estimate
    if node.blocker is None:
        return (0, whole, 0.0)
    estimate = node.estimate * (RESERVE_HANDICAP if node.reserve else 1.0)
    if math.isinf(greed):
        return (1, estimate, node.cost)
    return (0, node.cost + greed * estimate, 0.0)


def square_headings(n: int) -> list[Point]:
    """``n`` unit headings evenly spaced from +x, counter-clockwise, closed under the
    square's eight symmetries exactly: each is its angle's cosine and sine folded into the
    first octant, swapped and signed back (cos(pi/2) is 6e-17 in doubles, and cos(pi/4)
    and sin(pi/4) differ in the last bit, so headings computed directly are not one
    another's mirror images, and a world turned would meet other headings). ``n`` a
    multiple of 8."""
    if n % 8:
        raise ValueError(f"headings must be a multiple of 8, got {n}")
    eighth = n // 8
    out: list[Point] = []
    for k in range(n):
        octant, j = divmod(k, eighth)
        # the angle's offset into its octant, from the octant's nearer axis
        fold = j if octant % 2 == 0 else eighth - j
        a = 0.25 * math.pi * fold / eighth
        c, s = (math.sqrt(0.5), math.sqrt(0.5)) if fold == eighth else (math.cos(a), math.sin(a))
        # the first octant's point, mapped into this octant: swap in the odd ones, then
        # the signs of the quadrant
        x, y = (s, c) if octant % 2 else (c, s)
        quadrant = octant // 2
        x, y = [(x, y), (-y, x), (-x, -y), (y, -x)][quadrant]
        out.append((x + 0.0, y + 0.0))
    return out


def _distinct(options: list[Option], k: int, taken: Sequence[Option] = ()) -> list[Option]:
    """The first ``k`` options whose headings differ by more than ``DISTINCT_DEG`` (from
    each other and from ``taken``)."""
    out: list[Option] = []
    for o in options:
        u = np.asarray(o.push.shift) / max(o.push.distance, 1e-12)
        if all(
            float(np.dot(u, np.asarray(p.push.shift) / max(p.push.distance, 1e-12)))
            < math.cos(math.radians(DISTINCT_DEG))
            or p.push.chain != o.push.chain
            for p in [*taken, *out]
        ):
            out.append(o)
        if len(out) == k:
            break
    return out


def _line(path: list[Point]) -> shapely.Geometry:
    return shapely.LineString(path) if len(path) > 1 else shapely.Point(path[0])


def _whole_steps(reach: float, step: float, limit: int) -> tuple[int, bool]:
    """How many whole steps (at most ``limit``) a push that can go less than ``reach``
    takes, and whether something stops it short of ``limit``. Asked as the probes of a
    sweep would be (steps 1, 2, 4, ... until one is not possible, then halving), so that
    the answer is the probes' to the last bit."""
    if limit == 0:
        return 0, False
    if not step < reach:
        return 0, True
    lo, probe = 1, 2
    while lo < limit:
        at = min(probe, limit)
        if not at * step < reach:
            hi = at
            break
        lo, probe = at, probe * 2
    else:
        return limit, False
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if mid * step < reach:
            lo = mid
        else:
            hi = mid
    return lo, True


def _as_far(reach: float, lo: float, hi: float) -> float:
    """The farthest push in [lo, hi) less than ``reach``, to ``BISECTIONS`` halvings (lo is
    known to be possible, hi not)."""
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        if mid < reach:
            lo = mid
        else:
            hi = mid
    return lo


def _normals(shape: shapely.Geometry) -> list[np.ndarray]:
    """Inward normals of the hull's edges: pushing along them presses an edge face on."""
    hull = np.asarray(shapely.get_coordinates(shapely.orient_polygons(shape.convex_hull)))
    out = []
    for a, b in itertools.pairwise(hull):
        e = b - a
        n = float(np.hypot(*e))
        if n > 1e-9:
            # counter-clockwise hull: the outward normal is (e_y, -e_x); push inward
            out.append(np.array([-e[1], e[0]]) / n)
    return out


def _dedupe(path: list[Point]) -> list[Point]:
    out = [path[0]]
    for p in path[1:]:
        if p != out[-1]:
            out.append(p)
    return out


def roadmap_memory(scene: Scene) -> tuple[float, float, float]:
    """The roadmap's lattice step, its points at most (the whole workspace's lattice) and an
    estimate of the bytes planning on it needs."""
    h = scene.robot.radius * STEP_RADII
    (x0, y0), (x1, y1) = scene.workspace.min, scene.workspace.max
    points = ((x1 - x0) / h + 1) * ((y1 - y0) / h + 1)
    return h, points, points * BYTES_PER_POINT


def check_roadmap_memory(scene: Scene, limit: int | None) -> None:
    """Refuse, before allocating, a roadmap that would need more than ``limit`` bytes."""
    h, points, need = roadmap_memory(scene)
    cap = default_memory_limit() if limit is None else limit
    if not need <= cap:
        raise ResourceError(
            f"the executable mode's roadmap of up to {points:,.0f} points (every {h:g} m, half "
            f"the robot's radius) needs about {need / 2**30:.3g} GiB, more than the limit of "
            f"{cap / 2**30:.3g} GiB (--max-memory)"
        )


def plan_executable(
    scene: Scene,
    prm: PlanParams,
    out: Sink,
    *,
    cancel: Callable[[], bool] | None = None,
    runs: Runs = Runs(),
    max_memory: int | None = None,
) -> PlanResult:
    """The executable mode's run: the task level of the module's docstring. A roadmap that
    would need more than ``max_memory`` bytes (default half the machine's) is refused
    before anything is allocated."""
    check_roadmap_memory(scene, max_memory)
    t0 = time.perf_counter()
    ctx = Context(prm, out, scene.robot.push_capacity, runs=runs)
    world0 = World(scene)
    emit_run_start(out, ctx, scene, prm)
    tp = TaskPlanner(scene, prm, ctx)
    status, branch = tp.run(cancel)
    if status == "success":
        tp.execute(branch)
    motions = tp.motions if status == "success" else []
    final = tp.space.offsets if status == "success" else world0.offsets.copy()
    return finish_run(out, ctx, world0, status, motions, final, tp.counts, [], t0)
