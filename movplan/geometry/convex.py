"""Convex polygon helpers: orientation, hull, Minkowski difference."""

from __future__ import annotations

import numpy as np

from .shapes import Array


def ccw(poly: Array) -> Array:
    """The polygon with counter-clockwise vertex order (positive signed area)."""
    x, y = poly[:, 0], poly[:, 1]
    area2 = float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    return poly if area2 >= 0 else poly[::-1].copy()


def convex_hull(points: Array) -> Array:
    """Andrew's monotone chain; counter-clockwise, no collinear vertices."""
    pts = np.unique(np.asarray(points, dtype=np.float64), axis=0)
    if len(pts) < 3:
        return pts

    def cross(o: Array, a: Array, b: Array) -> float:
        return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))

    lower: list[Array] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[Array] = []
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1], dtype=np.float64)


def minkowski_difference(b: Array, a: Array) -> Array:
    """``B (+) -A`` for convex polygons: the translations of A that make it meet B."""
    return convex_hull((b[None, :, :] - a[:, None, :]).reshape(-1, 2))


def unit(v: Array) -> tuple[float, float]:
    n = float(np.hypot(v[0], v[1]))
    if n == 0.0:
        return (1.0, 0.0)
    return (float(v[0] / n), float(v[1] / n))
