"""Batched point queries against convex pieces: signed distances, depths, ways out."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .padded import Padded
from .shapes import Array
from .tolerances import EPS, HYPOT_BELOW, NUDGE_INSIDE


def point_signed_distances(points: Array, polys: Padded, chunk: int = 1 << 18) -> Array:
    """Signed Euclidean distance of each point to each convex polygon, shape (N, P).

    Negative inside (minus the distance to the boundary), exact everywhere. Each point is
    put in every edge's frame by two small matrix products: ``s`` across the edge (its
    maximum is the inside distance) and ``t`` along it, so the distance to the segment is
    ``hypot(t - clip(t, 0, L), s)``. Small inputs go to ``edge_frames``, which keeps the
    frames for the callers that read the nearest way out off them.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    n = len(pts)
    p_count, k = polys.offset.shape
    if n and p_count and n * p_count * k <= chunk:
        return _point_signed_distances_small(pts, polys)
    out = np.empty((n, p_count))
    if not n or not p_count:
        return out
    # in blocks of rows, to bound memory; in place, since only the distances are kept
    frame_t = polys.unit.reshape(-1, 2).T.copy()
    frame_s = polys.normal.reshape(-1, 2).T.copy()
    bias_t = polys.along.reshape(-1)
    bias_s = polys.offset.reshape(-1)
    length = polys.length.reshape(-1)
    rows = max(1, chunk // max(1, p_count * k))
    for lo in range(0, n, rows):
        block = pts[lo : lo + rows]
        s = block @ frame_s
        s -= bias_s
        t = block @ frame_t
        t -= bias_t
        inside = s.reshape(-1, p_count, k).max(axis=2)
        c = np.clip(t, 0.0, length)
        t -= c
        t *= t
        s *= s
        t += s
        outside = np.sqrt(t.reshape(-1, p_count, k).min(axis=2))
        out[lo : lo + rows] = np.where(inside <= 0.0, inside, outside)
    return out


def point_depths(points: Array, polys: Padded) -> Array:
    """``point_signed_distances`` where a point is inside or on a polygon (<= 0); outside, a
    positive number no larger than the distance: for questions that ask only whether and
    how deep. The largest distance across an edge, and nothing else."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    p_count, k = polys.offset.shape
    s = pts @ polys.normal.reshape(-1, 2).T
    s -= polys.offset.reshape(-1)
    out: Array = np.maximum.reduce(s.reshape(-1, p_count, k), axis=2)
    return out


def _point_signed_distances_small(pts: Array, polys: Padded) -> Array:
    """``point_signed_distances`` in one block, with as few numpy calls as it takes: the
    planner asks about a few points and pieces at a time, where call overhead is the cost."""
    return edge_frames(pts, polys)[2]


def edge_frames(pts: Array, polys: Padded) -> tuple[Array, Array, Array]:
    """Each point in every edge's frame, all in one block: ``s`` (N, P, K) across the edge
    (positive outside), ``e`` (N, P, K) along it past the segment's nearer end (0 beside
    the segment), and the signed distances (N, P) they give. The nearest way out of a
    polygon is read off the same frames (``exits``)."""
    p_count, k = polys.offset.shape
    s = pts @ polys.normal.reshape(-1, 2).T
    s -= polys.offset.reshape(-1)
    e = pts @ polys.unit.reshape(-1, 2).T
    e -= polys.along.reshape(-1)
    c = np.maximum(e, 0.0)
    np.minimum(c, polys.length.reshape(-1), out=c)
    e -= c
    s3 = s.reshape(-1, p_count, k)
    e3 = e.reshape(-1, p_count, k)
    inside: Array = np.maximum.reduce(s3, axis=2)
    outside: Array
    if s.size <= HYPOT_BELOW:
        # one call beats three while calls, not elements, are the cost
        outside = np.minimum.reduce(np.hypot(e3, s3), axis=2)
    else:
        outside = np.sqrt(np.minimum.reduce(e3 * e3 + s3 * s3, axis=2))
    sd: Array = np.where(inside <= 0.0, inside, outside)
    return s3, e3, sd


def exits(pts: Array, normal: Array, unit: Array, s: Array, e: Array) -> tuple[Array, Array]:
    """Per row, the point of convex polygon ``i`` (edge normals and directions (N, K, 2),
    ``edge_frames`` of ``pts[i]`` (N, K)) nearest ``pts[i]`` on its boundary, and the
    outward direction there: the nearest edge's normal when the point is inside or on the
    boundary, else the way from that boundary point toward the point."""
    rows = np.arange(len(pts))
    j_in = np.argmax(s, axis=1)
    s_in = s[rows, j_in]
    u = normal[rows, j_in]
    q = pts - s_in[:, None] * u
    out = np.nonzero(s_in > 0.0)[0]
    if not len(out):
        return q, u
    # outside: the nearest point of the nearest edge, and the way from there to the point
    so, eo = s[out], e[out]
    j_out = np.argmin(eo * eo + so * so, axis=1)
    sub = np.arange(len(out))
    n_out, u_out = normal[out, j_out], unit[out, j_out]
    gap = so[sub, j_out][:, None] * n_out + eo[sub, j_out][:, None] * u_out
    d_out = np.hypot(gap[:, 0], gap[:, 1])
    q[out] = pts[out] - gap
    tiny = 1e-12 * (1.0 + np.abs(pts[out]).max(axis=1))
    safe = np.where(d_out > tiny, d_out, 1.0)[:, None]
    u[out] = np.where((d_out > tiny)[:, None], gap / safe, n_out)
    return q, u


def inside_exits(points: Array, pieces: Padded, idx: NDArray[np.intp]) -> tuple[Array, Array]:
    """Per row, where ``points[i]`` (inside or on convex ``pieces[idx[i]]``) leaves it:
    across its nearest edge, the one it is least deep behind; and that edge's normal."""
    normal = pieces.normal[idx]
    s = np.einsum("mkd,md->mk", normal, points) - pieces.offset[idx]
    rows = np.arange(len(points))
    j = np.argmax(s, axis=1)
    u = normal[rows, j]
    out: Array = points - s[rows, j][:, None] * u
    return out, u


def covered_exits(
    exits: Array, dirs: Array, pieces: Padded, radius: float, scale: Array
) -> NDArray[np.bool_]:
    """(M, P): whether piece j covers exit i, or the outside just past it (a little way on
    along ``dirs[i]``). The second is what finds an exit onto an edge the piece shares with
    the one being left: on its boundary, not in its interior, yet not out of the union."""
    m = len(exits)
    step = (1e-7 * scale)[:, None]
    probe = np.concatenate([exits, exits + step * dirs])
    if radius == 0.0:
        d = point_depths(probe, pieces)  # only whether, and how deep, is asked
    else:
        d = point_signed_distances(probe, pieces) - radius
    out: NDArray[np.bool_] = (d[:m] < -EPS * scale[:, None]) | (d[m:] < -NUDGE_INSIDE * step)
    return out


def nearest_exits(points: Array, polys: Padded) -> tuple[Array, Array]:
    """``exits`` of each point against its own convex polygon, ``polys[i]`` for
    ``points[i]``."""
    s = np.einsum("mkd,md->mk", polys.normal, points) - polys.offset
    e = np.einsum("mkd,md->mk", polys.unit, points) - polys.along
    e -= np.clip(e, 0.0, polys.length)
    return exits(points, polys.normal, polys.unit, s, e)
