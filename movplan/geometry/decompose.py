"""A polygon (holes allowed) as a union of convex parts, the form every object takes.

Hertel and Mehlhorn's method: a constrained Delaunay triangulation (shapely's, which keeps
every edge of the outline and the holes), then a greedy merge of neighbouring pieces across
their shared diagonal while the merged piece stays convex. The result has at most four times
the fewest convex parts possible and is found in O(n^2) for n triangles, which is small for
the shapes of a scene; it is not the minimum (that is cubic in the reflex vertices).
"""

from __future__ import annotations

from collections import defaultdict
from typing import Any

import numpy as np

from .shapes import Array

#: a vertex that turns less than this (relative to its edges' lengths) is dropped as collinear
COLLINEAR = 1e-9


def _key(p: Any) -> tuple[float, float]:
    return (round(float(p[0]), 9), round(float(p[1]), 9))


def _ccw_ring(coords: Any) -> list[tuple[float, float]]:
    pts = [(float(x), float(y)) for x, y in coords[:-1]]
    area = sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(pts, pts[1:] + pts[:1], strict=True))
    return pts if area > 0 else pts[::-1]


def _convex(pts: list[tuple[float, float]]) -> bool:
    n = len(pts)
    for i in range(n):
        (ax, ay), (bx, by), (cx, cy) = pts[i - 1], pts[i], pts[(i + 1) % n]
        cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
        scale = np.hypot(bx - ax, by - ay) * np.hypot(cx - bx, cy - by)
        if cross < -COLLINEAR * max(scale, 1e-300):
            return False
    return True


def _merge(
    p: list[tuple[float, float]], q: list[tuple[float, float]], a: Any, b: Any
) -> list[tuple[float, float]]:
    """The polygon of ``p`` and ``q`` joined across their shared edge ``a``-``b`` (``a`` to
    ``b`` in ``p``'s order, so ``b`` to ``a`` in ``q``'s)."""
    i = next(k for k in range(len(p)) if _key(p[k]) == a and _key(p[(k + 1) % len(p)]) == b)
    j = next(k for k in range(len(q)) if _key(q[k]) == b and _key(q[(k + 1) % len(q)]) == a)
    # p from b round to a, then q from a round to b, each shared vertex once
    p_run = [p[(i + 1 + k) % len(p)] for k in range(len(p))]  # starts at b, ends at a
    q_run = [q[(j + 1 + k) % len(q)] for k in range(len(q))]  # starts at a, ends at b
    return p_run[:-1] + q_run[:-1]


def _drop_collinear(pts: list[tuple[float, float]]) -> list[tuple[float, float]]:
    out = list(pts)
    changed = True
    while changed and len(out) > 3:
        changed = False
        for i in range(len(out)):
            (ax, ay), (bx, by), (cx, cy) = out[i - 1], out[i], out[(i + 1) % len(out)]
            cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
            scale = np.hypot(bx - ax, by - ay) * np.hypot(cx - bx, cy - by)
            if abs(cross) <= COLLINEAR * max(scale, 1e-300):
                del out[i]
                changed = True
                break
    return out


def convex_parts(polygon: Any) -> list[Array]:
    """Convex parts, counter-clockwise ``(k, 2)`` arrays, whose union is ``polygon`` (a
    shapely Polygon; holes allowed) and whose interiors are disjoint."""
    import shapely

    if polygon.is_empty or polygon.area <= 0:
        return []
    exterior = _ccw_ring(polygon.exterior.coords)
    if not polygon.interiors and _convex(exterior):
        return [np.array(_drop_collinear(exterior))]
    triangles = shapely.constrained_delaunay_triangles(polygon)
    pieces: dict[int, list[tuple[float, float]]] = {}
    for n, tri in enumerate(shapely.get_parts(triangles)):
        if tri.area > 0:
            pieces[n] = _ccw_ring(tri.exterior.coords)
    merged = True
    while merged:
        merged = False
        edges: dict[tuple[Any, Any], int] = {}
        for n, pts in pieces.items():
            for k in range(len(pts)):
                edges[(_key(pts[k]), _key(pts[(k + 1) % len(pts)]))] = n
        # each interior diagonal is seen from both sides; try the longest first, which
        # removes the most reflex-free length and tends to give fewer parts
        shared: dict[int, list[tuple[float, Any, Any, int]]] = defaultdict(list)
        for (a, b), n in edges.items():
            m = edges.get((b, a))
            if m is not None and n < m:
                shared[n].append((-float(np.hypot(a[0] - b[0], a[1] - b[1])), a, b, m))
        for n in sorted(shared):
            for _length, a, b, m in sorted(shared[n]):
                if n not in pieces or m not in pieces:
                    continue
                joined = _merge(pieces[n], pieces[m], a, b)
                if _convex(joined):
                    pieces[n] = joined
                    del pieces[m]
                    merged = True
                    break
            if merged:
                break
    return [np.array(_drop_collinear(p)) for p in pieces.values()]
