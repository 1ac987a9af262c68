"""Confinement: before the executable mode's search, a proof that no plan of the mode exists,
because one object, wherever translations can take it, stands between the robot and the goal.

The mode moves an object only by translations that keep its convex parts, shrunk by
``Space.shrink``, off the solid (``Space.solid``: the immovables and the outside), and the
robot's centre only outside ``Space.static``. Take one movable X and forget every other
movable: X can then reach at most T, the offsets connected to 0 that keep it off the solid
(the plane less the C-obstacles, each the convex hull of a solid piece's vertices less a
part's), and the robot is at most where X at some offset leaves it room. Other movables
only take room away, so a plan of this mode is, in this relaxation, a continuous path of
(robot, offset) pairs from (start, 0) to (goal, any offset).

Cover T by square cells of offsets (side ``CELL_RADII`` robot radii, offset 0 at a cell's
centre). While X's offset stays in cell c the robot's centre stays out of K_c, the points
every offset of c keeps it from: each convex part grown by less than the robot's radius
(``ROBOT_SLACK`` tolerances less, the contact's own allowance), its four translates by the
cell's corners intersected. So the robot stays in one component of the free space less K_c
while the offset stays in c, and passes to a neighbouring cell (sharing a side or a
corner) only at a point of a component of each. If no chain of such components leads from
the start's to one holding the goal, no plan of the mode exists: the run ends ``no_path``
at once (``ObjectConfined``) instead of spending its budget on pushes that cannot matter.

Cost: per movable, one convex hull per pair of its parts and the solid pieces within its
reach; for one whose offsets stay within its own diagonal plus the robot's diameter, one
polygon difference of the free space per cell (at most ``MAX_CELLS``) and an intersection
test per pair of neighbouring cells' components.

Sound (each cell stands for more room than the robot has), not complete: an object that can
travel farther is not examined (it can leave where it stood), nor is one whose offsets need
more than ``MAX_CELLS`` cells, nor a set of objects that block only together.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from shapely.geometry.polygon import orient

from .push import Point, Space, moved

#: a cell of offsets, in robot radii: finer cells prove more and cost more
CELL_RADII = 0.5
#: cells an object's offsets may need before it is left unexamined
MAX_CELLS = 400
#: how much nearer than its radius (in contact tolerances) the robot's centre is taken to
#: come to an object: a push touches within the tolerance
ROBOT_SLACK = 2.0


@dataclass(frozen=True, slots=True)
class Confinement:
    """Object ``obj`` separates the start from the goal at every offset it can reach."""

    obj: int
    #: the convex hull of the offsets it can reach, counter-clockwise
    hull: tuple[Point, ...]
    #: cells of offsets examined
    cells: int


def confinement(
    sp: Space, start: Point, goal: Point, offsets: dict[int, shapely.Polygon] | None = None
) -> Confinement | None:
    """The first movable (by index) that confines the robot away from the goal, if any.
    Objects stand at their offsets in ``sp`` (the run's start); ``offsets`` is
    ``bounded_offsets(sp)`` when the caller has it."""
    free = _component(shapely.box(*sp.bounds).difference(sp.static), start)
    if free is None or not free.intersects(shapely.Point(goal)):
        # the immovables alone decide: the search finds no route at once
        return None
    if offsets is None:
        offsets = bounded_offsets(sp)
    for i, reach in sorted(offsets.items()):
        cells = _separating_cells(sp, i, reach, free, start, goal)
        if cells is not None:
            hull = shapely.get_coordinates(shapely.convex_hull(reach).exterior)[:-1]
            return Confinement(i, tuple((float(x), float(y)) for x, y in hull), cells)
    return None


@dataclass(frozen=True, slots=True)
class Covered:
    """Where the robot's centre can never be because movable ``obj`` covers it at every
    offset it can reach (``hull``, as ``Confinement.hull``): ``areas``, convex polygons
    (counter-clockwise, where the scene stands), one per part that keeps some."""

    obj: int
    hull: tuple[Point, ...]
    areas: tuple[tuple[Point, ...], ...]


def bounded_offsets(sp: Space) -> dict[int, shapely.Polygon]:
    """``reachable_offsets`` of every movable whose offsets stay bounded, by index."""
    solid = shapely.STRtree([shapely.Polygon(c) for c in sp.solid_parts])
    out = {}
    for i, movable in enumerate(sp.movable):
        if movable:
            got = reachable_offsets(sp, i, solid)
            if got is not None:
                out[i] = got
    return out


def always_covered(sp: Space, offsets: dict[int, shapely.Polygon] | None = None) -> list[Covered]:
    """Where no push can ever let the robot's centre stand: per movable whose offsets stay
    bounded (``offsets``: ``bounded_offsets(sp)``, when the caller has them), the points
    each of its parts, grown as ``_separating_cells`` grows them (the robot touches within
    the tolerance), covers at every offset it can reach. A convex part grown covers a point
    at every offset of the offsets' hull exactly when it does at the hull's corners, and the
    hull holds every offset: the part moved to each corner, intersected, is sound. Objects
    stand at their offsets in ``sp``."""
    if offsets is None:
        offsets = bounded_offsets(sp)
    out = []
    for i, reach in sorted(offsets.items()):
        corners = shapely.get_coordinates(shapely.convex_hull(reach).exterior)[:-1]
        areas = []
        for core in blocked_at_every(sp, i, corners):
            if isinstance(core, shapely.Polygon) and core.area > 0:
                ring = shapely.get_coordinates(orient(core, 1.0).exterior)[:-1]
                areas.append(tuple((float(x), float(y)) for x, y in ring))
        if areas:
            hull = tuple((float(x), float(y)) for x, y in corners)
            out.append(Covered(i, hull, tuple(areas)))
    return out


def blocked_at_every(sp: Space, i: int, corners: Any) -> list[shapely.Geometry]:
    """Per convex part of object ``i``, where the robot's centre is kept out at every
    offset of the convex hull of ``corners`` (relative to where it stands): the part grown
    by the robot's radius less ``ROBOT_SLACK`` tolerances (a push touches within the
    tolerance), moved to each corner, intersected. For a convex part that is every offset
    of the hull, not only its corners."""
    grow = sp.r - ROBOT_SLACK * sp.tol
    out = []
    for coords in sp.part_coords[i]:
        grown = shapely.Polygon(coords + sp.offsets[i]).buffer(grow, quad_segs=8)
        out.append(shapely.intersection_all([moved(grown, c) for c in corners]))
    return out


def reachable_offsets(sp: Space, i: int, solid: shapely.STRtree) -> shapely.Polygon | None:
    """The offsets (relative to where object ``i`` stands) connected to 0 at which its
    parts, shrunk by twice ``Space.shrink``, stay off the solid; None where they reach
    farther than its diagonal plus the robot's diameter (it can then leave where it stood,
    and no point is out of the robot's reach at every offset)."""
    x0, y0, x1, y1 = sp.placed(i).bounds
    reach = math.hypot(x1 - x0, y1 - y0) + 2 * sp.r + sp.tol
    window = shapely.box(-reach, -reach, reach, reach)
    hulls = []
    for coords, k in zip(sp.part_coords[i], sp.shrink[i], strict=True):
        part = shapely.Polygon(coords + sp.offsets[i]).buffer(-2 * k, join_style="mitre")
        if part.is_empty:
            return None
        p = shapely.get_coordinates(part.exterior)[:-1]
        near = shapely.box(*part.bounds).buffer(reach, join_style="mitre")
        for j in solid.query(near).tolist():
            o = sp.solid_parts[j]
            diff = (o[:, None, :] - p[None, :, :]).reshape(-1, 2)
            hulls.append(shapely.convex_hull(shapely.multipoints(diff)))
    free = window.difference(shapely.union_all(hulls)) if hulls else window
    got = _component(free, (0.0, 0.0))
    if got is None or got.exterior.intersects(window.exterior):
        return None
    return got


def _separating_cells(
    sp: Space,
    i: int,
    offsets: shapely.Polygon,
    free: shapely.Polygon,
    start: Point,
    goal: Point,
) -> int | None:
    """The cells examined, if no chain of the cells' free components joins the start (at
    offset 0) to the goal (at any offset); None if one does. Cells grow (coarser, so
    weaker, still sound) until the offsets need at most ``MAX_CELLS``; the chains are
    followed from the start's, each cell's components made when a chain first reaches
    it, so that an object that does not confine is dismissed after few cells."""
    s = CELL_RADII * sp.r
    while True:
        gx, gy = _cells(offsets, s)
        if len(gx) <= MAX_CELLS:
            break
        s *= 1.01 * math.sqrt(len(gx) / MAX_CELLS)
    cells = set(zip(gx.tolist(), gy.tolist(), strict=True))
    # what every offset of a cell centred on 0 keeps the robot's centre from: per part,
    # the four corner translates of the part grown, intersected (for a convex part, that
    # is every offset of the cell)
    corners = [np.array([dx * 0.5 * s, dy * 0.5 * s]) for dx in (-1, 1) for dy in (-1, 1)]
    core = shapely.union_all(blocked_at_every(sp, i, corners))
    made: dict[tuple[int, int], list[shapely.Geometry]] = {}

    def rooms(c: tuple[int, int]) -> list[shapely.Geometry]:
        if c not in made:
            room = free.difference(moved(core, np.array([c[0] * s, c[1] * s])))
            made[c] = [g for g in shapely.get_parts(room).tolist() if g.area > 0]
        return made[c]

    at, to = shapely.Point(start), shapely.Point(goal)
    first = [(0, 0, k) for k, g in enumerate(rooms((0, 0))) if g.intersects(at)]
    if not first:
        # the robot is not where the relaxation says it can be: no claim
        return None
    seen = {first[0]}
    todo = [first[0]]
    while todo:
        a, b, k = todo.pop()
        here = made[(a, b)][k]
        if here.intersects(to):
            return None
        for n in ((a + da, b + db) for da in (-1, 0, 1) for db in (-1, 0, 1)):
            if n not in cells:
                continue
            for q, g in enumerate(rooms(n)):
                if (*n, q) not in seen and g.intersects(here):
                    seen.add((*n, q))
                    todo.append((*n, q))
    return len(made)


def _cells(offsets: shapely.Polygon, s: float) -> tuple[np.ndarray, np.ndarray]:
    """The cells of side ``s`` (indexed by their centres over ``s``) that meet ``offsets``."""
    x0, y0, x1, y1 = offsets.bounds
    ax = np.arange(math.floor(x0 / s + 0.5), math.floor(x1 / s + 0.5) + 1)
    ay = np.arange(math.floor(y0 / s + 0.5), math.floor(y1 / s + 0.5) + 1)
    gx, gy = (g.ravel() for g in np.meshgrid(ax, ay, indexing="ij"))
    boxes = shapely.box((gx - 0.5) * s, (gy - 0.5) * s, (gx + 0.5) * s, (gy + 0.5) * s)
    inside = shapely.intersects(boxes, offsets)
    return gx[inside], gy[inside]


def _component(geom: shapely.Geometry, p: Point) -> shapely.Polygon | None:
    """The polygon of ``geom`` that holds ``p`` (on its boundary counts)."""
    at = shapely.Point(p)
    for g in shapely.get_parts(geom).tolist():
        if g.intersects(at):
            return g
    return None


def confined_outlines(
    objects: Sequence[Mapping[str, Any]], object_id: str, hull: Sequence[Point]
) -> list[np.ndarray]:
    """Where a confined object can be, as the views draw it: per convex part of the object
    ``object_id`` of a scene document's ``objects``, the hull of the part moved to every
    corner of its offsets' hull (the part swept over the hull); nothing for an object the
    scene does not have (a damaged log's)."""
    parts: Sequence[Any] = next((o["parts"] for o in objects if o["id"] == object_id), [])
    if not hull:
        return []
    h = np.asarray(hull, dtype=np.float64).reshape(-1, 2)
    out = []
    for part in parts:
        p = np.asarray(part, dtype=np.float64).reshape(-1, 2)
        swept = shapely.convex_hull(
            shapely.multipoints((p[:, None, :] + h[None, :, :]).reshape(-1, 2))
        )
        out.append(
            shapely.get_coordinates(shapely.get_exterior_ring(swept))
            if isinstance(swept, shapely.Polygon)
            else shapely.get_coordinates(swept)
        )
    return out
