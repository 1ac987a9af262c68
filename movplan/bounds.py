"""A lower bound on any plan's cost: the robot's shortest path among the immovable objects.

Pushing movable objects costs work on top of the path, and the path can only be longer when
movable objects are in the way, so the shortest collision-free path for the disk among the
immovable objects alone bounds every plan's cost from below. It is computed exactly enough to
stay a bound: each immovable object is grown by the robot's radius with GEOS's buffer, whose
vertices lie on the true rounded outline and whose chords cut inside it, so the grown
obstacles are slightly smaller than the true ones and the visibility-graph path among them is
never longer than the true shortest path.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from .dijkstra import shortest_path
from .scene import Scene


def lower_bound_length(scene: Scene) -> float:
    """Shortest start-goal path length for the robot among immovable objects (inf if none)."""
    r = scene.robot.radius
    lo = np.array(scene.workspace.min) + r
    hi = np.array(scene.workspace.max) - r
    free = shapely.box(lo[0], lo[1], hi[0], hi[1])
    walls = [
        shapely.union_all([shapely.Polygon(p) for p in o.parts]).buffer(r, quad_segs=2)
        for o in scene.objects
        if not o.movable
    ]
    if walls:
        free = free.difference(shapely.union_all(walls))
    start = np.array(scene.robot.start, dtype=np.float64)
    goal = np.array(scene.robot.goal, dtype=np.float64)
    direct = shapely.LineString([start, goal])
    if free.covers(direct):
        return float(np.hypot(*(goal - start)))
    rings = []
    for poly in getattr(free, "geoms", [free]):
        rings.append(np.asarray(poly.exterior.coords)[:-1])
        rings += [np.asarray(i.coords)[:-1] for i in poly.interiors]
    nodes = np.vstack([start, goal, *rings])
    n = len(nodes)
    i, j = np.triu_indices(n, k=1)
    lines = shapely.linestrings(np.stack([nodes[i], nodes[j]], axis=1))
    shapely.prepare(free)
    ok = shapely.covers(free, lines)
    adj: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    lengths = np.hypot(*(nodes[i] - nodes[j]).T)
    for a, b, g in zip(i[ok], j[ok], lengths[ok], strict=True):
        adj[int(a)].append((int(b), float(g)))
        adj[int(b)].append((int(a), float(g)))
    found = shortest_path(adj.__getitem__, 0, 1)
    return math.inf if found is None else found[0]


def over_bound(status: str, cost: float, bound: float) -> tuple[float | None, float | None]:
    """A run's lower bound and its cost over it, as a suite row holds them: ``None`` for a
    bound that is no number (no path among the immovables) and for the ratio of a run
    without a plan or with a zero bound."""
    finite = math.isfinite(bound)
    ok = status == "success" and finite and bound > 0
    return (bound if finite else None), (cost / bound if ok else None)
