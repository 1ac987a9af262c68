"""Continuous motion: the deepest penetration over a straight translation, not at samples.

A disk (or a point) moving along a segment against a convex piece: the signed distance to a
convex set is a convex function, so along the segment it has one minimum, found exactly. If
the segment meets the piece, the minimum is the least over the segment of the largest
distance across an edge (a maximum of linear functions of the segment's parameter: its
minimum lies at an end or where two of them cross); if not, it is the segment's distance to
the piece (a piece vertex to the segment, or a segment end to the piece). A translating
convex part against a convex part is the same question asked of their Minkowski piece; a
disk is the question asked of the piece grown by its radius (subtract it).

For a union of several pieces the depth is no longer convex along the segment. It is
1-Lipschitz, though: between two points at distance l whose depths are a and b, no point is
deeper than (a + b + l) / 2. ``swept_union_depth`` bisects until that bound or a point's
exact depth settles whether the tolerance is exceeded: samples used only where the bound
proves them enough.
"""

from __future__ import annotations

import numpy as np

from .padded import Padded
from .points import point_signed_distances
from .shapes import Array
from .union import union_point_separations

#: the bisection of a union sweep stops at intervals this short (its answer is then exact
#: to half of it)
SWEEP_RESOLUTION = 1e-7


def segment_signed_distances(p: Array, q: Array, polys: Padded) -> Array:
    """For each segment ``p[i] -> q[i]`` (N, 2) and convex polygon j, the least signed
    distance of a point of the segment to polygon j, (N, P): minus the deepest penetration
    when the segment meets it, the segment's distance to it otherwise. Exact."""
    p = np.asarray(p, dtype=np.float64).reshape(-1, 2)
    q = np.asarray(q, dtype=np.float64).reshape(-1, 2)
    n = len(p)
    p_count, k = polys.offset.shape
    if not n or not p_count:
        return np.zeros((n, p_count))
    v = q - p
    # s_e(u) = a + u b for every edge: distance across the edge at p + u v
    a = np.einsum("nd,pkd->npk", p, polys.normal) - polys.offset[None]
    b = np.einsum("nd,pkd->npk", v, polys.normal)
    # candidates u: the ends and every pairwise crossing in (0, 1)
    da = a[..., :, None] - a[..., None, :]
    db = b[..., None, :] - b[..., :, None]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        u = np.where(np.abs(db) > 1e-300, da / db, 0.0)
    u = np.clip(np.nan_to_num(u, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0)
    u = np.concatenate(
        [u.reshape(n, p_count, k * k), np.zeros((n, p_count, 1)), np.ones((n, p_count, 1))], axis=2
    )
    # max over edges at each candidate, then the least over the candidates
    vals = (a[..., None, :] + u[..., :, None] * b[..., None, :]).max(axis=3)
    inside = vals.min(axis=2)
    out: Array = inside.copy()
    clear = inside > 0.0
    if clear.any():
        rows = np.nonzero(clear.any(axis=1))[0]
        out[rows] = np.where(clear[rows], _segment_distances(p[rows], q[rows], polys), inside[rows])
    return out


def _segment_distances(p: Array, q: Array, polys: Padded) -> Array:
    """The distance of each segment to each polygon it does not meet, (N, P): a segment end
    to the polygon, or a polygon vertex to the segment."""
    ends = np.minimum(point_signed_distances(p, polys), point_signed_distances(q, polys))
    v = q - p
    vv = np.einsum("nd,nd->n", v, v)
    # every vertex of every polygon against every segment; padding repeats vertex 0
    w = polys.start[None] - p[:, None, None, :]
    t = np.einsum("npkd,nd->npk", w, v) / np.where(vv > 0, vv, 1.0)[:, None, None]
    t = np.clip(t, 0.0, 1.0)
    gap = w - t[..., None] * v[:, None, None, :]
    verts: Array = np.hypot(gap[..., 0], gap[..., 1]).min(axis=2)
    out: Array = np.minimum(ends, verts)
    return out


def swept_union_depth(
    p: Array, q: Array, pieces: Padded, radius: float, tol: float
) -> tuple[float, Array]:
    """The deepest penetration of a disk of ``radius`` moving from ``p`` to ``q`` into the
    union of ``pieces``, as far as it decides whether it exceeds ``tol``: the depth and where.

    A value above ``tol`` is a depth some point reaches (exact there); one at or below is a
    proven bound on every point of the segment. The deepest single piece gives a depth no
    point misses (a lower bound on the union's), the ends' exact depths and the Lipschitz
    bound the rest.
    """
    p = np.asarray(p, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    per_piece = -segment_signed_distances(p[None], q[None], pieces)[0] + radius
    best = float(per_piece.max(initial=-np.inf))

    def depth(x: Array) -> float:
        return float(-union_point_separations(x[None], radius, pieces)[0][0])

    dp, dq = depth(p), depth(q)
    worst = (dp, p) if dp >= dq else (dq, q)
    if worst[0] > tol:
        return worst
    if best > tol:
        # a single piece goes past the tolerance, so the union does at least as deep
        return best, (p + q) / 2
    stack = [(p, q, dp, dq)]
    bound = max(dp, dq)
    while stack:
        a, b, da, db = stack.pop()
        length = float(np.hypot(*(b - a)))
        upper = (da + db + length) / 2
        if upper <= tol:
            bound = max(bound, upper)
            continue
        if length <= SWEEP_RESOLUTION:
            bound = max(bound, upper)
            if upper > tol:
                m = (a + b) / 2
                return upper, m
            continue
        m = (a + b) / 2
        dm = depth(m)
        if dm > tol:
            return dm, m
        stack += [(m, b, dm, db), (a, m, da, dm)]
    # no point past the tolerance: the proven bound (at most tol)
    return bound, worst[1]


def swept_depth(p: Array, q: Array, pieces: Padded, radius: float, tol: float) -> float:
    """The deepest penetration of a disk of ``radius`` (0: a point) moving from ``p`` to
    ``q`` into the union of ``pieces``: exact for one piece; for several, decided against
    ``tol`` as ``swept_union_depth`` says."""
    if len(pieces.count) == 1:
        seg = segment_signed_distances(
            np.asarray(p, dtype=np.float64)[None], np.asarray(q, dtype=np.float64)[None], pieces
        )
        return float(radius - seg[0, 0])
    return swept_union_depth(p, q, pieces, radius, tol)[0]
