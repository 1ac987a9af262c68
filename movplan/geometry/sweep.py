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
from numpy.typing import NDArray

from .padded import Padded
from .points import point_signed_distances
from .shapes import Array
from .tolerances import START_SLACK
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


def segments_penetrate(
    p: Array, q: Array, polys: Padded, radius: float, lim: Array
) -> NDArray[np.bool_]:
    """(N, P): whether a disk of ``radius`` moving along segment i penetrates convex polygon
    j deeper than ``lim[i]`` anywhere, i.e. whether the signed distance drops below
    ``c = radius - lim`` on the segment. Decided without the exact depth: the points within
    c of a polygon across every edge line form an interval of the segment's parameter, one
    bound per edge; it is exact where c <= 0 (inside), a superset of the rounded polygon
    where c > 0, whose hits are then settled by the exact distance."""
    p = np.asarray(p, dtype=np.float64).reshape(-1, 2)
    q = np.asarray(q, dtype=np.float64).reshape(-1, 2)
    n = len(p)
    p_count = polys.offset.shape[0]
    if not n or not p_count:
        return np.zeros((n, p_count), dtype=bool)
    c = (radius - np.asarray(lim, dtype=np.float64).reshape(-1))[:, None, None]
    a = np.einsum("nd,pkd->npk", p, polys.normal) - polys.offset[None]
    b = np.einsum("nd,pkd->npk", q - p, polys.normal)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        cut = (c - a) / b
    hi = np.where(b > 0, cut, np.inf).min(axis=2)
    lo = np.where(b < 0, cut, -np.inf).max(axis=2)
    never = ((b == 0) & (a >= c)).any(axis=2)
    hit: NDArray[np.bool_] = ~never & (np.maximum(lo, 0.0) < np.minimum(hi, 1.0))
    rounded = hit & (c[:, :, 0] > 0)
    if rounded.any():
        rows = np.nonzero(rounded.any(axis=1))[0]
        exact = segment_signed_distances(p[rows], q[rows], polys) < c[rows, :, 0]
        hit[rows] = np.where(rounded[rows], exact, hit[rows])
    return hit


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
    proven bound on every point of the segment. Three proofs, cheapest first, on each piece
    of a bisection of the segment between points whose exact depths a and b are known:

    - the 1-Lipschitz bound: no point is deeper than (a + b + l) / 2;
    - the exits: where each end leaves the union (itself, if outside), e_a and e_b; if the
      segment between them stays out of every piece, no point of the piece is deeper than
      max(a, b) (its depth is at most its distance to that outside segment, a convex
      function of the point, largest at an end);
    - the deepest single piece: a depth no point misses (a lower bound on the union's).
    """
    p = np.asarray(p, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    per_piece = -segment_signed_distances(p[None], q[None], pieces)[0] + radius
    best = float(per_piece.max(initial=-np.inf))
    scale = 1.0 + float(np.abs(np.concatenate([p, q])).max())

    def depth(x: Array) -> tuple[float, Array]:
        d, u = union_point_separations(x[None], radius, pieces)
        dd = float(-d[0])
        return dd, (x + dd * u[0] if dd > 0 else x)

    def outside(a: Array, b: Array) -> bool:
        sd = segment_signed_distances(a[None], b[None], pieces)[0] - radius
        return bool((sd >= -1e-12 * scale).all())

    (dp, ep), (dq, eq) = depth(p), depth(q)
    worst = (dp, p) if dp >= dq else (dq, q)
    if worst[0] > tol:
        return worst
    if best > tol:
        # a single piece goes past the tolerance, so the union does at least as deep
        return best, (p + q) / 2
    stack = [(p, q, dp, dq, ep, eq)]
    bound = max(dp, dq)
    while stack:
        a, b, da, db, ea, eb = stack.pop()
        length = float(np.hypot(*(b - a)))
        upper = (da + db + length) / 2
        if upper <= tol:
            bound = max(bound, upper)
            continue
        if outside(ea, eb):
            bound = max(bound, da, db, 0.0)
            continue
        if length <= SWEEP_RESOLUTION:
            return upper, (a + b) / 2
        m = (a + b) / 2
        dm, em = depth(m)
        if dm > tol:
            return dm, m
        stack += [(m, b, dm, db, em, eb), (a, m, da, dm, ea, em)]
    # no point past the tolerance: the proven bound (at most tol)
    return bound, worst[1]


def swept_depths(
    p: Array,
    q: Array,
    pieces: Padded,
    radius: float,
    floor: Array | float,
    *,
    may_start_deeper: bool = False,
) -> tuple[NDArray[np.bool_], Array]:
    """The deepest penetration of a disk of ``radius`` (0: a point) moving along each of
    many segments ``p[i] -> q[i]`` into one union of ``pieces``, each decided against its
    own ``floor[i]``: whether the sweep goes deeper, and a depth it reaches (when it does)
    or a bound it stays within (when not): exact for one piece. With ``may_start_deeper``
    a segment may start deeper than its floor (a step out of an overlap) and is held to
    its start's depth instead. The cheap proofs run on all the segments at once; only the
    segments they leave open are bisected one by one (``swept_union_depth``)."""
    p = np.asarray(p, dtype=np.float64).reshape(-1, 2)
    q = np.asarray(q, dtype=np.float64).reshape(-1, 2)
    n = len(p)
    lim = np.broadcast_to(np.asarray(floor, dtype=np.float64), (n,)).copy()
    if not n:
        return np.zeros(0, dtype=bool), np.zeros(0)
    if len(pieces.count) == 1:
        if may_start_deeper:
            start = radius - point_signed_distances(p, pieces)[:, 0]
            lim = np.maximum(lim, start + START_SLACK * (1.0 + np.abs(start)))
        hits: NDArray[np.bool_] = segments_penetrate(p, q, pieces, radius, lim)[:, 0]
        depth = lim.copy()
        if hits.any():
            rows = np.nonzero(hits)[0]
            depth[rows] = radius - segment_signed_distances(p[rows], q[rows], pieces)[:, 0]
        return hits, depth
    # a union, first where both ends are outside it: there the least distance to a piece is
    # the union's, exact, and the Lipschitz bound settles most such segments at once
    ends = np.vstack([p, q])
    sd = point_signed_distances(ends, pieces).min(axis=1) - radius
    out_a, out_b = sd[:n], sd[n:]
    lengths = np.hypot(*(q - p).T)
    far = (out_a >= 0) & (out_b >= 0) & ((-out_a - out_b + lengths) / 2 <= lim)
    if far.all():
        return np.zeros(n, dtype=bool), np.maximum(-out_a, -out_b)
    if far.any():
        near = np.nonzero(~far)[0]
        hit = np.zeros(n, dtype=bool)
        bound = np.maximum(-out_a, -out_b)
        sub_e, sub_d = swept_depths(
            p[near], q[near], pieces, radius, lim[near], may_start_deeper=may_start_deeper
        )
        hit[near], bound[near] = sub_e, sub_d
        return hit, bound
    # the ends' exact depths; the Lipschitz bound settles most segments
    d, u = union_point_separations(ends, radius, pieces)
    da, db = -d[:n], -d[n:]
    if may_start_deeper:
        lim = np.maximum(lim, da + START_SLACK * (1.0 + np.abs(da)))
    depth = np.maximum(da, db)
    exceeds: NDArray[np.bool_] = depth > lim
    upper = (da + db + lengths) / 2
    idx = np.nonzero(~exceeds & (upper > lim))[0]
    if not len(idx):
        return exceeds, np.where(exceeds, depth, np.maximum(depth, np.minimum(upper, lim)))
    # then the single pieces (the union is at least as deep as each)
    deep = segments_penetrate(p[idx], q[idx], pieces, radius, lim[idx]).any(axis=1)
    if deep.any():
        rows = idx[deep]
        piece_max = (radius - segment_signed_distances(p[rows], q[rows], pieces)).max(axis=1)
        depth[rows] = np.maximum(depth[rows], piece_max)
        exceeds[rows] = True
    idx = idx[~deep]
    if not len(idx):
        return exceeds, depth
    # then the exits: where both ends leave the union, and whether the segment between
    # them stays outside every piece
    ea = np.where((da[idx] > 0)[:, None], p[idx] + da[idx, None] * u[idx], p[idx])
    eb = np.where((db[idx] > 0)[:, None], q[idx] + db[idx, None] * u[n + idx], q[idx])
    scale = 1.0 + np.abs(np.hstack([p[idx], q[idx]])).max(axis=1)
    inside = segments_penetrate(ea, eb, pieces, radius, radius + 1e-12 * scale).any(axis=1)
    for i in idx[inside].tolist():
        got, _ = swept_union_depth(p[i], q[i], pieces, radius, float(lim[i]))
        depth[i] = max(depth[i], got)
        exceeds[i] = got > lim[i]
    return exceeds, depth
