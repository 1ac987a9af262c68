"""Executed pushes (the ``executable`` mode): the robot at a contact point, and the chain of
objects it drives, translated together along one straight line.

A push is possible from a state when:

- the robot's centre reaches the contact point ``c`` through the free space (what reaches
  is the task level's question, ``movplan.task_planner``);
- at ``c`` the robot touches the first object of the chain, each further object touches one
  before it (within the contact tolerance), and the chain's weights sum to at most the push
  capacity: the paper's contact model and push capacity, held from the push's start, so an
  object never joins a push half-way (the push stops at the contact, the next push takes it);
- robot and chain translated by the same ``shift`` meet nothing else: each chain member's
  sweep (the hull of each convex part with its moved copy) clears the immovables, the border
  and every other object; the robot's capsule clears everything but the chain.

Geometry here is shapely's, for planning only: shapes are offset by the robot radius with
``QUAD_SEGS`` segments a quarter circle (inside the true rounded shape by at most
``INSCRIBED`` of the radius, allowed for in ``Space.d``), and every executed motion is
re-checked by the validator's exact continuous-motion rules (``movplan.motion_check``).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from .geometry import Padded, ccw, concat, pad, translate
from .reach import first_contacts
from .scene import Scene

#: segments per quarter circle of every offset shape
QUAD_SEGS = 8
#: how far inside the true rounded offset an offset polygon's edge may lie, per unit radius
INSCRIBED = 1.0 - math.cos(math.pi / (4 * QUAD_SEGS))

Point = tuple[float, float]
#: how far off the push's heading the robot's way into the object at a contact may be:
#: within it the object goes where it is pushed (no slipping off the robot's front)
CONTACT_CONE = 45.0
#: how far a contact's way in may fall short of the cone's edge in cosine and count as on it:
#: the 16 headings' diagonals meet an axis-parallel face exactly on the edge, and their sine
#: and cosine round apart (sin(pi/4) < cos(pi/4) in doubles), which without it would accept
#: a diagonal push from a face on one side of an object and refuse its mirror image
CONE_SLACK = 1e-9
#: offset outlines kept (their points and ways in) before the cache starts again
RIM_CACHE = 4096
#: shrunk sweeps kept before the cache starts again: a state's subtask probes the pushes
#: its siblings' did wherever the chain stands where it stood (2 of 3 on mog05)
SWEEP_CACHE = 8192
#: overlap (in squared tolerances) a member moved on by twice the tolerance must make with
#: another object for that one to be ahead of it: touching side by side makes none
AHEAD_AREA = 0.01


@dataclass(frozen=True, slots=True)
class Push:
    """The robot at ``contact`` drives ``chain`` (object indices, the one it touches first)
    by ``shift``; or, ``pull``, holds the chain's one object there and drags it by ``shift``
    (the robot goes first, the object follows)."""

    chain: tuple[int, ...]
    contact: Point
    shift: Point
    weight: float
    pull: bool = False

    @property
    def distance(self) -> float:
        return math.hypot(*self.shift)

    @property
    def end(self) -> Point:
        return (self.contact[0] + self.shift[0], self.contact[1] + self.shift[1])


def moved(geom: Any, by: np.ndarray) -> Any:
    """``geom`` translated by ``by``: the coordinates affinity.translate gives, in a
    quarter of its time (one call into shapely, not a Python affine transform)."""
    return shapely.transform(geom, lambda xy: xy + by)


def segment(a: Point, b: Point) -> Any:
    """The robot centre's straight path from a to b (a point when it does not move)."""
    # shapely.linestrings makes the same line in about half LineString's time
    return shapely.linestrings([a, b]) if a != b else shapely.Point(a)


def segments(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``segment`` of each a[k] to b[k] (K x 2 each), made at once."""
    segs: np.ndarray = shapely.linestrings(np.stack([a, b], axis=1))
    still = (a == b).all(axis=1)
    if still.any():
        segs[still] = shapely.points(a[still])
    return segs


class Space:
    """The scene in shapely, with every movable object's current offset.

    ``d``: the distance the robot's centre keeps from every object in a planned motion,
    the radius less half the tolerance, plus the polygon offset's inscribed error (so the
    exact penetration stays under half the tolerance). ``solid``: what a pushed object may
    not enter (the immovables less half the tolerance, and the outside of the workspace).
    """

    def __init__(self, scene: Scene, tol: float) -> None:
        r = scene.robot.radius
        self.r, self.tol = r, tol
        self.d = r - 0.5 * tol + r * INSCRIBED * 1.01
        (x0, y0), (x1, y1) = scene.workspace.min, scene.workspace.max
        self.bounds = (x0, y0, x1, y1)
        self.capacity = scene.robot.push_capacity
        self.ids = [o.id for o in scene.objects]
        self.movable = [o.movable for o in scene.objects]
        self.weight = [o.weight if o.movable else math.inf for o in scene.objects]
        self.parts = [[shapely.Polygon(p) for p in o.parts] for o in scene.objects]
        self.part_coords = [
            [np.asarray(p, dtype=np.float64) for p in o.parts] for o in scene.objects
        ]
        self.shape = [shapely.unary_union(ps) for ps in self.parts]
        #: how far each convex part is shrunk where a push may touch others with it: half
        #: the tolerance times sin(half its sharpest angle), since shrinking a polygon moves
        #: a corner of angle t in by d / sin(t / 2), and the validator measures how deep the
        #: corner goes, not how far its faces moved
        self.shrink = [[0.5 * tol * _corner_factor(c) for c in parts] for parts in self.part_coords]
        walls = [self.shape[i] for i, m in enumerate(self.movable) if not m]
        walls_in = [
            shapely.Polygon(c).buffer(-k)
            for i, m in enumerate(self.movable)
            if not m
            for c, k in zip(self.part_coords[i], self.shrink[i], strict=True)
        ]
        box = shapely.box(x0, y0, x1, y1)
        outside = box.buffer(4 * r + 1.0, join_style="mitre").difference(box)
        self.solid = shapely.unary_union([*walls_in, outside])
        # the solid (its frame as four slabs, as ``outside`` is) and the movables' parts as
        # padded convex polygons, for ``reach``
        m_out = 4 * r + 1.0
        frame = [
            shapely.box(x0 - m_out, y0 - m_out, x0, y1 + m_out),
            shapely.box(x1, y0 - m_out, x1 + m_out, y1 + m_out),
            shapely.box(x0, y0 - m_out, x1, y0),
            shapely.box(x0, y1, x1, y1 + m_out),
        ]
        #: the solid as convex pieces (ccw vertices): the shrunk immovables' parts, then the
        #: four slabs of the frame
        self.solid_parts = [
            ccw(np.asarray(g.exterior.coords)[:-1]) for g in [*walls_in, *frame] if not g.is_empty
        ]
        solid_parts = self.solid_parts
        movable_parts = [
            (i, c) for i, m in enumerate(self.movable) if m for c in self.part_coords[i]
        ]
        k = max(len(c) for c in [*solid_parts, *(c for _, c in movable_parts)])
        self._solid_pieces = pad(solid_parts, k)
        self._part_owner = np.array([i for i, _ in movable_parts], dtype=np.intp)
        self._movable_pieces = pad([c for _, c in movable_parts], k) if movable_parts else None
        self._reach_parts = [[pad([c]) for c in parts] for parts in self.part_coords]
        shapely.prepare(self.solid)
        # the robot's centre keeps the radius from the border (the validator allows no
        # penetration of it) and ``d`` from the immovables
        inner = shapely.box(x0 + r - 1e-9, y0 + r - 1e-9, x1 - r + 1e-9, y1 - r + 1e-9)
        ring = box.buffer(4 * r + 1.0, join_style="mitre").difference(inner)
        self.static = shapely.unary_union(
            [w.buffer(self.d, quad_segs=QUAD_SEGS) for w in walls] + [ring]
        )
        shapely.prepare(self.static)
        self.inflated0 = [
            s.buffer(self.d, quad_segs=QUAD_SEGS) if m else None
            for s, m in zip(self.shape, self.movable, strict=True)
        ]
        #: each object grown by the tolerance: what touches it
        self.near0 = [s.buffer(tol) for s in self.shape]
        self.offsets = np.zeros((len(self.ids), 2))
        self._tree: Any = None
        self._placed_tree: Any = None
        self._reach_pieces: tuple[Padded, np.ndarray] | None = None
        self._touch: dict[int, list[int]] = {}
        self._rims: dict[tuple[int, float, float, float], Any] = {}
        self._standing: tuple[tuple[object, ...], tuple[Point, np.ndarray] | None] | None = None
        self._swept: dict[tuple[tuple[int, ...], bytes, bytes], Any] = {}
        self._placed_at: dict[int, tuple[tuple[float, float], Any]] = {}
        self._inflated_at: dict[int, tuple[tuple[float, float], Any]] = {}
        self._near_at: dict[int, tuple[tuple[float, float], Any]] = {}

    # the movables where they stand -------------------------------------------------------

    def at(self, geom: Any, i: int) -> Any:
        dx, dy = self.offsets[i]
        return moved(geom, np.array([dx, dy])) if dx or dy else geom

    def inflated(self, i: int) -> Any:
        g = self.inflated0[i]
        assert g is not None
        return self._cached(self._inflated_at, g, i)

    def placed(self, i: int) -> Any:
        return self._cached(self._placed_at, self.shape[i], i)

    def _cached(self, cache: dict[int, tuple[tuple[float, float], Any]], g: Any, i: int) -> Any:
        """``g`` at object ``i``'s offset, kept until the offset changes (states come back
        to the same offsets often, and translating a shape is most of a query's cost)."""
        off = (float(self.offsets[i][0]), float(self.offsets[i][1]))
        got = cache.get(i)
        if got is None or got[0] != off:
            got = (off, self.at(g, i))
            cache[i] = got
        return got[1]

    def set_offsets(self, offsets: np.ndarray) -> None:
        self.offsets = np.asarray(offsets, dtype=np.float64).copy()
        self._moved()

    def _moved(self) -> None:
        """Forget what holds only while every object stands where it stood."""
        self._tree = self._placed_tree = self._reach_pieces = None
        self._touch = {}

    def tree(self) -> tuple[Any, list[int]]:
        """An STR tree of the movables' offset shapes where they stand, and its indices."""
        if self._tree is None:
            idx = [i for i, m in enumerate(self.movable) if m]
            shapes = [self.inflated(i) for i in idx]
            shapely.prepare(shapes)
            self._tree = (shapely.STRtree(shapes), idx)
        tree: tuple[Any, list[int]] = self._tree
        return tree

    def meets(self, lines: np.ndarray) -> tuple[np.ndarray, list[int]]:
        """The pairs of a line and an offset shape it meets: the lines' indices and the
        objects'. The tree answers for the boxes and each shape, prepared, for itself: a
        predicate query prepares the lines instead, of two points each, and asks every
        shape unprepared (half again the time, on the subtasks' many short segments)."""
        tree, idx = self.tree()
        line_i, shape_k = tree.query(lines)
        hit = shapely.intersects(tree.geometries.take(shape_k), lines[line_i])
        return line_i[hit], [idx[k] for k in shape_k[hit].tolist()]

    def placed_tree(self) -> tuple[Any, list[int]]:
        """An STR tree of the movables' shapes where they stand (not offset), and its
        indices: what a sweep must not meet."""
        if self._placed_tree is None:
            idx = [i for i, m in enumerate(self.movable) if m]
            self._placed_tree = (shapely.STRtree([self.placed(i) for i in idx]), idx)
        tree: tuple[Any, list[int]] = self._placed_tree
        return tree

    def segment_clear(self, a: Point, b: Point, ignore: Sequence[int] = ()) -> bool:
        """Whether the robot's centre may move straight from a to b: clear of the immovables,
        the border and every movable not in ``ignore``."""
        seg = segment(a, b)
        if self.static.intersects(seg):
            return False
        return all(i in ignore for i in self.meets(np.array([seg]))[1])

    def segments_clear(
        self, a: np.ndarray, b: np.ndarray, ignore: Sequence[int] = ()
    ) -> np.ndarray:
        """``segment_clear`` of many segments a[k]-b[k] at once."""
        return self.segments_clear_each(a, b, [ignore] * len(a))

    def segments_clear_each(
        self, a: np.ndarray, b: np.ndarray, ignores: Sequence[Sequence[int]]
    ) -> np.ndarray:
        """``segment_clear`` of many segments a[k]-b[k] at once, each with its own
        ``ignores[k]``."""
        if not len(a):
            return np.zeros(0, dtype=bool)
        segs = segments(a, b)
        ok = ~shapely.intersects(self.static, segs)
        seg_i, objs = self.meets(segs)
        for si, i in zip(seg_i.tolist(), objs, strict=True):
            if i not in ignores[si]:
                ok[si] = False
        result: np.ndarray = ok
        return result

    def segments_off_static(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Whether each robot centre's segment a[k]-b[k] clears the immovables and the
        border (the movables aside)."""
        result: np.ndarray = ~shapely.intersects(self.static, segments(a, b))
        return result

    def blocker(self, a: Point, b: Point) -> int | None:
        """The movable the robot's segment a-b meets first (or None)."""
        return self.blockers(a, np.asarray([b], dtype=np.float64))[0]

    def blockers(self, a: Point, bs: np.ndarray) -> list[int | None]:
        """``blocker`` of each segment from ``a`` to a point of ``bs`` (K x 2), in one tree
        query: the movable nearest ``a`` of those each meets."""
        segs = segments(np.broadcast_to(np.asarray(a, dtype=np.float64), bs.shape), bs)
        seg_i, objs = self.meets(segs)
        out: list[int | None] = [None] * len(bs)
        if not len(seg_i):
            return out
        start = shapely.Point(a)
        near: dict[int, float] = {}
        for si, i in zip(seg_i.tolist(), objs, strict=True):
            d = near.get(i)
            if d is None:
                d = near[i] = float(self.inflated(i).distance(start))
            got = out[si]
            if got is None or (d, i) < (near[got], got):
                out[si] = i
        return out

    # pushes ------------------------------------------------------------------------------

    def _rim(self, i: int, spacing: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Points of object ``i``'s offset outline where it stands (every ``spacing``),
        the robot's way into the object at each, and the centroid; cached per offset."""
        key = (i, float(self.offsets[i][0]), float(self.offsets[i][1]), spacing)
        got = self._rims.get(key)
        if got is None:
            shape = self.placed(i)
            c = np.asarray(shape.centroid.coords[0])
            rim = shape.buffer(self.r + 0.25 * self.tol, quad_segs=QUAD_SEGS * 2).exterior
            n = max(8, int(rim.length / spacing))
            pts = shapely.get_coordinates(rim.interpolate(np.arange(n) * (rim.length / n)))
            foot = shapely.get_coordinates(
                shapely.shortest_line(shapely.points(pts), shape)
            ).reshape(-1, 2, 2)[:, 1]
            inward = foot - pts
            inward /= np.maximum(np.hypot(*inward.T), 1e-12)[:, None]
            got = (pts, inward, c)
            if len(self._rims) > RIM_CACHE:
                self._rims.clear()
            self._rims[key] = got
        return got

    def contacts(
        self,
        i: int,
        u: np.ndarray,
        spacing: float,
        limit: int | None = None,
        robot: Point | None = None,
    ) -> list[Point]:
        """Where the robot's centre may touch object ``i`` to push it along ``u``: points of
        the offset outline (every ``spacing``) whose way into the object is within
        ``CONTACT_CONE`` of ``u``, nearest the line along ``u`` through the centroid first
        (the push that turns an object least, were it free to turn); the first ``limit``.
        Where the ``robot`` stands within ``spacing`` of the outline, the outline's point
        nearest it comes last: wedged in a pocket narrower than ``spacing``, it may be the
        one contact the robot can reach."""
        pts, inward, c = self._rim(i, spacing)
        n = len(pts)
        cone = math.cos(math.radians(CONTACT_CONE)) - CONE_SLACK
        ok = inward @ u >= cone
        across = np.abs((pts - c) @ np.array([-u[1], u[0]]))
        order = np.lexsort((np.arange(n), across))
        order = order[ok[order]][:limit]
        out = [(float(x), float(y)) for x, y in pts[order].tolist()]
        if robot is not None:
            at = self._standing_contact(i, robot, spacing)
            if at is not None and at[1] @ u >= cone and at[0] not in out:
                out.append(at[0])
        return out

    def _standing_contact(
        self, i: int, robot: Point, spacing: float
    ) -> tuple[Point, np.ndarray] | None:
        """The point of object ``i``'s offset outline nearest the ``robot`` and the way into
        the object there, when the robot is within ``spacing`` of the outline."""
        # every heading of a subtask asks for the same object and robot
        key = (i, float(self.offsets[i][0]), float(self.offsets[i][1]), robot, spacing)
        if self._standing is not None and self._standing[0] == key:
            return self._standing[1]
        got = self._standing_at(i, robot, spacing)
        self._standing = (key, got)
        return got

    def _standing_at(self, i: int, robot: Point, spacing: float) -> tuple[Point, np.ndarray] | None:
        shape = self.placed(i)
        p = shapely.Point(robot)
        if shape.distance(p) > self.r + 0.25 * self.tol + spacing:
            return None
        foot = np.asarray(shapely.shortest_line(p, shape).coords[1])
        away = np.asarray(robot) - foot
        gap = float(np.hypot(*away))
        if gap <= 1e-12:
            return None
        inward = -away / gap
        at = foot - inward * (self.r + 0.25 * self.tol)
        return (float(at[0]), float(at[1])), inward

    def chain(self, first: int, u: np.ndarray) -> tuple[int, ...] | None:
        """The objects a push of ``first`` along ``u`` drives from its start: the movables
        ahead that touch a member (within the tolerance); None if their weights exceed the
        capacity. Immovables ahead are not members: ``sweep_clear`` refuses the push."""
        members = [first]
        weight = self.weight[first]
        k = 0
        while k < len(members):
            m = members[k]
            k += 1
            pushed = None
            for j in self._touching(m):
                if j in members:
                    continue
                # ahead: moving m on along u (twice the tolerance) runs it into j
                if pushed is None:
                    pushed = moved(self.placed(m), u * (2 * self.tol))
                if pushed.intersection(self.placed(j)).area > AHEAD_AREA * self.tol**2:
                    members.append(j)
                    weight += self.weight[j]
                    if weight > self.capacity + 1e-9:
                        return None
        return tuple(members)

    def _touching(self, m: int) -> list[int]:
        """The movables that touch movable ``m`` where they stand (within the tolerance),
        in index order; kept until an object moves (every heading of a subtask asks)."""
        got = self._touch.get(m)
        if got is None:
            tree, idx = self.tree()
            near = self._cached(self._near_at, self.near0[m], m)
            got = [
                j
                for j in sorted(idx[q] for q in tree.query(near, predicate="intersects"))
                if j != m and near.intersects(self.placed(j))
            ]
            self._touch[m] = got
        return got

    def sweep(self, chain: Sequence[int], a: np.ndarray, b: np.ndarray) -> Any:
        """The area the chain's members cover translated from ``a`` to ``b``: each convex
        part's hull with its moved copy, as an array of convex polygons."""
        verts = [v + self.offsets[m] for m in chain for v in self.part_coords[m]]
        both = np.array([shapely.multipoints(np.vstack([v + a, v + b])) for v in verts])
        return shapely.convex_hull(both)

    def _swept_inside(self, chain: Sequence[int], shift: np.ndarray) -> Any:
        """The sweep by ``shift``, each piece shrunk by half the tolerance (the depth a
        push may touch others to); kept per chain, where it stands, and shift."""
        members = tuple(chain)
        key = (members, self.offsets[list(members)].tobytes(), np.asarray(shift).tobytes())
        got = self._swept.get(key)
        if got is None:
            by = [-k for m in members for k in self.shrink[m]]
            got = shapely.buffer(self.sweep(members, np.zeros(2), shift), np.asarray(by))
            if len(self._swept) > SWEEP_CACHE:
                self._swept.clear()
            self._swept[key] = got
        return got

    def _met(self, chain: Sequence[int], swept: Any) -> Iterator[int]:
        """The movables outside the chain the swept pieces meet, in index order."""
        tree, idx = self.placed_tree()
        _, found = tree.query(swept, predicate="intersects")
        yield from sorted({idx[q] for q in found.tolist()} - set(chain))

    def sweep_hit(self, chain: Sequence[int], shift: np.ndarray) -> int | None:
        """The movable outside the chain a sweep by ``shift`` meets, nearest the chain's
        start (None if only the solid stops it)."""
        hits = list(self._met(chain, self._swept_inside(chain, shift)))
        if not hits:
            return None
        start = shapely.union_all(self.sweep(chain, np.zeros(2), np.zeros(2)))
        return int(min(hits, key=lambda j: (float(start.distance(self.placed(j))), j)))

    def sweep_clear(self, chain: Sequence[int], shift: np.ndarray) -> bool:
        """Whether every chain member's sweep by ``shift`` clears the solid and the objects
        outside the chain."""
        swept = self._swept_inside(chain, shift)
        if shapely.intersects(self.solid, swept).any():
            return False
        return next(self._met(chain, swept), None) is None

    def stays_off_robot(
        self, chain: Sequence[int], c: Point, shift: np.ndarray, pull: bool = False
    ) -> bool:
        """Whether the chain moved by ``shift`` keeps off the robot the way the motions
        are made (and validated) one after the other: a push moves the chain while the
        robot stands at ``c``, then the robot; a pull moves the robot, then the object up
        to it. Relative to the chain the robot's centre goes from ``c`` by ``-shift`` (a
        push) or ``+shift`` (a pull): a convex chain never meets it, a non-convex one's
        other arm may (the robot in an L's inner corner, pushing it along the corner's
        bisector, is swept over by the L's upright)."""
        way = 1.0 if pull else -1.0
        seg = segment(c, (c[0] + way * float(shift[0]), c[1] + way * float(shift[1])))
        return not any(self.inflated(m).intersects(seg) for m in chain)

    def _pieces(self) -> tuple[Padded, np.ndarray]:
        """The solid's pieces and the movables' parts where they stand, and the object
        each is a part of (-1: the solid)."""
        if self._reach_pieces is None:
            owner = self._part_owner
            solid = self._solid_pieces
            if self._movable_pieces is not None:
                there = translate(self._movable_pieces, self.offsets[owner])
                solid = concat([solid, there])
            self._reach_pieces = (
                solid,
                np.concatenate([np.full(len(self._solid_pieces.count), -1), owner]),
            )
        return self._reach_pieces

    def reach(
        self,
        chains: Sequence[tuple[int, ...]],
        cs: np.ndarray,
        us: np.ndarray,
        most: float,
        pull: bool = False,
    ) -> np.ndarray:
        """How far the robot at ``cs[h]`` can push (or pull) ``chains[h]`` along unit
        ``us[h]``, for each h: a push by ``dist`` (at most ``most``) is possible, its
        sweeps clear (``sweep_clear``), the robot's capsule clear (``segment_clear``) and
        the chain off the robot (``stays_off_robot``), exactly when ``dist`` is less than
        the answer (inf: possible all the way to ``most``). Each of the three is a first
        contact found at once (``movplan.reach``), not a sweep asked at each probed
        length, and every heading of a subtask is asked in one go."""
        h_count = len(chains)
        best = np.full(h_count, np.inf)
        if not h_count:
            return best
        pieces, owner = self._pieces()
        groups: dict[tuple[int, ...], list[int]] = {}
        for h, chain in enumerate(chains):
            groups.setdefault(chain, []).append(h)
        for chain, hs in groups.items():
            if not self.sweep_clear(chain, np.zeros(2)):
                best[hs] = 0.0
                continue
            skip = np.isin(owner, chain) if len(chain) > 1 else owner == chain[0]
            for m in chain:
                for part, k in zip(self._reach_parts[m], self.shrink[m], strict=True):
                    got = first_contacts(
                        translate(part, self.offsets[m]), k, us[hs], most, pieces, skip
                    )
                    best[hs] = np.minimum(best[hs], got)
        # the robot's centre: ahead along the push, clear of all but the chain; and,
        # relative to the chain, the way it goes while the other moves
        ahead = shapely.linestrings(np.stack([cs, cs + most * us], axis=1))
        best = np.minimum(best, _entries(np.full(h_count, self.static), ahead, cs, us))
        ray_i, objs = self.meets(ahead)
        keep = [(r, i) for r, i in zip(ray_i.tolist(), objs, strict=True) if i not in chains[r]]
        way = 1.0 if pull else -1.0
        back = shapely.linestrings(np.stack([cs, cs + way * most * us], axis=1))
        own = [(h, m) for h, chain in enumerate(chains) for m in chain]
        for rays, found, sign in ((ahead, keep, 1.0), (back, own, way)):
            if not found:
                continue
            r_idx = np.array([f[0] for f in found], dtype=np.intp)
            geoms = np.array([self.inflated(f[1]) for f in found], dtype=object)
            got = _entries(geoms, rays[r_idx], cs[r_idx], sign * us[r_idx])
            np.minimum.at(best, r_idx, got)
        result: np.ndarray = best
        return result

    def apply(self, push: Push) -> None:
        for m in push.chain:
            self.offsets[m] = self.offsets[m] + np.asarray(push.shift)
        self._moved()


def _entries(geoms: np.ndarray, rays: np.ndarray, cs: np.ndarray, us: np.ndarray) -> np.ndarray:
    """How far along each ray (from ``cs[i]`` along unit ``us[i]``) it first meets
    ``geoms[i]``; inf where it does not."""
    met = shapely.intersection(geoms, rays)
    pts, which = shapely.get_coordinates(met, return_index=True)
    out = np.full(len(rays), np.inf)
    if len(which):
        along = np.einsum("kd,kd->k", pts - cs[which], us[which])
        np.minimum.at(out, which, np.maximum(along, 0.0))
    return out


def _corner_factor(coords: np.ndarray) -> float:
    """sin(half the sharpest interior angle) of a convex polygon (its ring, closed or not)."""
    pts = np.asarray(coords, dtype=np.float64)
    if len(pts) > 1 and np.allclose(pts[0], pts[-1]):
        pts = pts[:-1]
    if len(pts) < 3:
        return 1.0
    a = np.roll(pts, 1, axis=0) - pts
    b = np.roll(pts, -1, axis=0) - pts
    na, nb = np.hypot(*a.T), np.hypot(*b.T)
    ok = (na > 1e-12) & (nb > 1e-12)
    if not ok.any():
        return 1.0
    cos = np.clip((a[ok] * b[ok]).sum(axis=1) / (na[ok] * nb[ok]), -1.0, 1.0)
    return float(np.sin(np.arccos(cos).min() / 2))
