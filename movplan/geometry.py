"""The generalized distance of Chen & Hwang (after Buckley 1985), exact.

``d(A, B)`` is the separation distance when A and B are disjoint and minus the length of the
shortest translation of A that separates them otherwise. Shapes are a ``Disk`` or a union of
convex polygons (a single ``(k, 2)`` array or a sequence of them), vertices counter-clockwise.

Every case reduces to one question: the set of translations ``t`` for which ``A + t`` collides
with ``B`` is ``C = U_ij (B_j (+) -A_i) (+) D_r`` (a union of convex polygons, rounded by ``r``
when A is a disk of radius r). ``d`` is then the signed distance from the origin to ``C``'s
boundary. For one convex piece that is closed form; for a union we take the deepest piece's
escape point, which is exact whenever it lies outside every other piece, and otherwise
enumerate the union's boundary candidates (edge feet, arc feet and piece-piece intersections),
which is exact in general. The largest pairwise depth alone is only a lower bound.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

Array: TypeAlias = NDArray[np.float64]

_EPS = 1e-9
#: point_signed_distances takes hypot (slower per element, fewer calls) below this many
#: point-edge pairs
_HYPOT_BELOW = 1024


@dataclass(frozen=True, slots=True)
class Disk:
    """A disk: the robot, or any circular shape."""

    center: tuple[float, float]
    radius: float


Shape: TypeAlias = "Disk | Array | Sequence[Array]"


@dataclass(frozen=True, slots=True)
class Separation:
    """``distance`` is d(A, B); ``direction`` is the unit translation of A along which d grows
    fastest (the separating direction; for overlapping shapes, the minimum translation's)."""

    distance: float
    direction: tuple[float, float]


# --------------------------------------------------------------------------- convex helpers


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


@dataclass(frozen=True, slots=True)
class Padded:
    """Convex polygons padded to one edge count for vectorised queries.

    Padding repeats edge 0, which changes no maximum or minimum the queries take.
    """

    start: Array  # (P, K, 2) edge start points (= the vertices)
    unit: Array  # (P, K, 2) unit edge directions
    length: Array  # (P, K)
    normal: Array  # (P, K, 2) outward unit normals
    offset: Array  # (P, K) normal . start
    along: Array  # (P, K) unit . start
    count: NDArray[np.int64]  # (P,) real vertex count


def pad(polys: Sequence[Array], k_max: int | None = None) -> Padded:
    counts = np.fromiter((len(p) for p in polys), dtype=np.int64, count=len(polys))
    k = max(int(counts.max()), k_max or 0)
    flat = np.concatenate([np.asarray(p, dtype=np.float64) for p in polys])
    first = np.concatenate([[0], np.cumsum(counts)[:-1]])
    j = np.arange(k)
    real = j[None, :] < counts[:, None]
    start_i = first[:, None] + np.where(real, j[None, :], 0)
    end_i = first[:, None] + np.where(real, (j[None, :] + 1) % counts[:, None], 1)
    return _from_edges(flat[start_i], flat[end_i], counts)


def pad_vertices(verts: Array, counts: NDArray[np.int64]) -> Padded:
    """``pad`` for polygons already stacked as (P, K, 2) with ``counts`` real vertices each."""
    p_count, k = verts.shape[:2]
    j = np.arange(k)
    real = j[None, :] < counts[:, None]
    rows = np.arange(p_count)[:, None]
    start = verts[rows, np.where(real, j[None, :], 0)]
    end = verts[rows, np.where(real, (j[None, :] + 1) % counts[:, None], 1)]
    return _from_edges(start, end, counts)


def _from_edges(start: Array, end: Array, counts: NDArray[np.int64]) -> Padded:
    """The padded polygons whose edges run from ``start`` to ``end`` (P, K, 2)."""
    edge = end - start
    length = np.hypot(edge[..., 0], edge[..., 1])
    unit = edge / np.where(length > 0, length, 1.0)[..., None]
    normal = np.stack([unit[..., 1], -unit[..., 0]], axis=-1)
    offset = np.einsum("pkd,pkd->pk", normal, start)
    along = np.einsum("pkd,pkd->pk", unit, start)
    return Padded(start, unit, length, normal, offset, along, counts)


def concat(pds: Sequence[Padded]) -> Padded:
    """One padded stack of several (with equal edge counts)."""
    if len(pds) == 1:
        return pds[0]
    return Padded(
        np.concatenate([p.start for p in pds]),
        np.concatenate([p.unit for p in pds]),
        np.concatenate([p.length for p in pds]),
        np.concatenate([p.normal for p in pds]),
        np.concatenate([p.offset for p in pds]),
        np.concatenate([p.along for p in pds]),
        np.concatenate([p.count for p in pds]),
    )


def _lowest_first(verts: Array, counts: NDArray[np.int64]) -> tuple[Array, Array]:
    """Each ring's lowest (then leftmost) vertex index, and its edges' angles in [0, 2 pi)
    taken from there (+inf on padding): the order a Minkowski sum merges them in."""
    k = verts.shape[1]
    j = np.arange(k)
    real = j[None, :] < counts[:, None]
    y = np.where(real, verts[..., 1], np.inf)
    low = y == y.min(axis=1, keepdims=True)
    x = np.where(low, verts[..., 0], np.inf)
    first = np.argmin(x, axis=1)
    rows = np.arange(len(verts))[:, None]
    cur = (first[:, None] + j[None, :]) % counts[:, None]
    nxt = (cur + 1) % counts[:, None]
    edge = verts[rows, nxt] - verts[rows, cur]
    ang = np.mod(np.arctan2(edge[..., 1], edge[..., 0]), 2 * np.pi)
    # an angle that rounds to 2 pi belongs first, like the exact 0 it stands for
    ang = np.where(ang >= 2 * np.pi, 0.0, ang)
    return first, np.where(real, ang, np.inf)


def minkowski_pieces(pa: Padded, pb: Padded) -> Padded:
    """``B_j (+) -A_i`` for every pair of parts (i-major): the translations of A that make
    part A_i meet part B_j, as padded convex polygons with ``Ka + Kb`` edge slots.

    Each is the merge of both rings' edges by angle from their lowest vertices; every vertex
    is one sum of an A vertex and a B vertex, so no rounding accumulates along the ring.
    """
    na, nb = len(pa.count), len(pb.count)
    ia = np.repeat(np.arange(na), nb)
    ib = np.tile(np.arange(nb), na)
    vb, cb = pb.start[ib], pb.count[ib]
    va, ca = -pa.start[ia], pa.count[ia]  # -A is still counter-clockwise
    fb, ang_b = _lowest_first(vb, cb)
    fa, ang_a = _lowest_first(va, ca)
    kb = vb.shape[1]
    order = np.argsort(np.concatenate([ang_b, ang_a], axis=1), axis=1, kind="stable")
    from_b = order < kb
    # vertex m sits after the first m merged edges: so many of B's and the rest of A's
    taken_b = np.cumsum(from_b, axis=1) - from_b
    taken_a = np.arange(order.shape[1])[None, :] - taken_b
    rows = np.arange(len(ia))[:, None]
    verts = (
        vb[rows, (fb[:, None] + taken_b) % cb[:, None]]
        + va[rows, (fa[:, None] + taken_a) % ca[:, None]]
    )
    return pad_vertices(verts, ca + cb)


def translate(pd: Padded, offset: Array) -> Padded:
    """The same polygons moved by ``offset``: only the start points and offsets change."""
    o = np.asarray(offset, dtype=np.float64)
    return Padded(
        pd.start + o,
        pd.unit,
        pd.length,
        pd.normal,
        pd.offset + pd.normal @ o,
        pd.along + pd.unit @ o,
        pd.count,
    )


def take(pd: Padded, idx: NDArray[np.int64]) -> Padded:
    return Padded(
        pd.start[idx],
        pd.unit[idx],
        pd.length[idx],
        pd.normal[idx],
        pd.offset[idx],
        pd.along[idx],
        pd.count[idx],
    )


def unpad(pd: Padded) -> list[Array]:
    return [pd.start[i, : pd.count[i]] for i in range(len(pd.count))]


def point_signed_distances(points: Array, polys: Padded, chunk: int = 1 << 18) -> Array:
    """Signed Euclidean distance of each point to each convex polygon, shape (N, P).

    Negative inside (minus the distance to the boundary), exact everywhere. Each point is
    put in every edge's frame by two small matrix products: ``s`` across the edge (its
    maximum is the inside distance) and ``t`` along it, so the distance to the segment is
    ``hypot(t - clip(t, 0, L), s)``. Small inputs go to ``_edge_frames``, which keeps the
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
    return _edge_frames(pts, polys)[2]


def _edge_frames(pts: Array, polys: Padded) -> tuple[Array, Array, Array]:
    """Each point in every edge's frame, all in one block: ``s`` (N, P, K) across the edge
    (positive outside), ``e`` (N, P, K) along it past the segment's nearer end (0 beside
    the segment), and the signed distances (N, P) they give. The nearest way out of a
    polygon is read off the same frames (``_exits``)."""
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
    if s.size <= _HYPOT_BELOW:
        # one call beats three while calls, not elements, are the cost
        outside = np.minimum.reduce(np.hypot(e3, s3), axis=2)
    else:
        outside = np.sqrt(np.minimum.reduce(e3 * e3 + s3 * s3, axis=2))
    sd: Array = np.where(inside <= 0.0, inside, outside)
    return s3, e3, sd


def _exits(pts: Array, normal: Array, unit: Array, s: Array, e: Array) -> tuple[Array, Array]:
    """Per row, the point of convex polygon ``i`` (edge normals and directions (N, K, 2),
    ``_edge_frames`` of ``pts[i]`` (N, K)) nearest ``pts[i]`` on its boundary, and the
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


# ------------------------------------------------------------ union of rounded convex pieces


def _unit(v: Array) -> tuple[float, float]:
    n = float(np.hypot(v[0], v[1]))
    if n == 0.0:
        return (1.0, 0.0)
    return (float(v[0] / n), float(v[1] / n))


def _union_depth_enumerate(pieces: Sequence[Array], r: float) -> tuple[float, Array]:
    """Exact distance from the origin (inside the union) to the union's boundary.

    The nearest boundary point is a foot on an offset edge, a foot on an arc, or a point where
    two pieces' boundaries cross; ``_union_depth_padded`` enumerates all three kinds and keeps
    the nearest that is not strictly inside any piece.
    """
    return _union_depth_padded(np.zeros(2), pad(list(pieces)), r)


def _edge_crossings(a: Array, e: Array, owner: NDArray[np.intp]) -> Array:
    """Where the edges (from ``a``, along ``e``) of different pieces (``owner``) cross."""
    i, j = np.nonzero(owner[:, None] < owner[None, :])
    if not len(i):
        return np.zeros((0, 2))
    p, d1, q, d2 = a[i], e[i], a[j], e[j]
    den = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    ok = np.abs(den) > 1e-15
    qp = q - p
    safe = np.where(ok, den, 1.0)
    s1 = (qp[:, 0] * d2[:, 1] - qp[:, 1] * d2[:, 0]) / safe
    s2 = (qp[:, 0] * d1[:, 1] - qp[:, 1] * d1[:, 0]) / safe
    ok &= (s1 >= -1e-12) & (s1 <= 1 + 1e-12) & (s2 >= -1e-12) & (s2 <= 1 + 1e-12)
    out: Array = (p + s1[:, None] * d1)[ok]
    return out


def _union_depth_padded(point: Array, pieces: Padded, r: float = 0.0) -> tuple[float, Array]:
    """``_union_depth_enumerate`` straight from padded pieces, all candidates at once: minus
    the distance from ``point`` (inside the union of the pieces rounded by ``r``) to the
    union's boundary, and the vector there. The candidates are the feet of the point on
    every offset edge and arc, and the crossings of offset edges and arcs of different
    pieces; the nearest one outside every piece is the answer."""
    if r == 0:
        depth, to = _point_union_depths(point[None, :], pieces)
        return float(depth[0]), to[0]
    real = np.arange(pieces.start.shape[1])[None, :] < pieces.count[:, None]
    owner = np.nonzero(real)[0]
    v = pieces.start[real] - point  # the vertices: centres of the arcs
    a = v + r * pieces.normal[real]  # the offset edges
    e = (pieces.unit * pieces.length[..., None])[real]
    l2 = np.einsum("kd,kd->k", e, e)
    t = np.clip(np.einsum("kd,kd->k", -a, e) / np.where(l2 > 0, l2, 1.0), 0.0, 1.0)
    cands = [a, a + e, a + t[:, None] * e, _edge_crossings(a, e, owner)]
    if r > 0:
        norm = np.hypot(v[:, 0], v[:, 1])
        radial = v / np.where(norm > 0, norm, 1.0)[:, None]
        cands += [v - r * radial, v + r * radial]
        # offset edges against arcs of other pieces
        i, j = np.nonzero(owner[:, None] != owner[None, :])
        if len(i):
            p, d = a[i], e[i]
            f = p - v[j]
            a2 = np.einsum("kd,kd->k", d, d)
            b2 = 2 * np.einsum("kd,kd->k", f, d)
            c2 = np.einsum("kd,kd->k", f, f) - r * r
            disc = b2 * b2 - 4 * a2 * c2
            ok = (disc >= 0) & (a2 > 0)
            root = np.sqrt(np.where(ok, disc, 0.0))
            for sign in (-1.0, 1.0):
                u = (-b2 + sign * root) / np.where(a2 > 0, 2 * a2, 1.0)
                good = ok & (u >= 0) & (u <= 1)
                cands.append((p + u[:, None] * d)[good])
        # arcs against arcs (equal radii)
        i, j = np.nonzero(owner[:, None] < owner[None, :])
        if len(i):
            c1, dv = v[i], v[j] - v[i]
            dist = np.hypot(dv[:, 0], dv[:, 1])
            ok = (dist > 0) & (dist <= 2 * r)
            half = np.where(ok, dist / 2, 0.0)
            h = np.sqrt(np.maximum(r * r - half * half, 0.0))
            mid = c1 + dv / 2
            perp = np.stack([-dv[:, 1], dv[:, 0]], axis=1) / np.where(ok, dist, 1.0)[:, None]
            cands += [(mid + h[:, None] * perp)[ok], (mid - h[:, None] * perp)[ok]]
    rel = np.concatenate(cands)
    sd = point_signed_distances(rel + point, pieces) - r
    scale = 1.0 + float(np.abs(rel + point).max())
    rel = rel[sd.min(axis=1) >= -_EPS * scale]
    norms = np.hypot(rel[:, 0], rel[:, 1])
    k = int(np.argmin(norms))
    return -float(norms[k]), rel[k]


#: a point nudged a little way (1e-7 of the scale) along an edge's normal is inside a piece
#: when deeper than this fraction of the nudge
_NUDGE_INSIDE = 1e-3


def _corners_on_boundary(corners: Array, pieces: Padded, scale: float) -> NDArray[np.bool_]:
    """Whether each corner (a vertex, or a crossing of two edges) is on the boundary of the
    union: in no piece's interior, and some direction from it leaves every piece it is on.

    Each piece a corner is on allows the directions of a half-plane (on an edge) or of a
    wedge (at a vertex); the corner is on the boundary unless those cover every direction.
    A corner on one piece only, or where two edges that do not face each other cross, is;
    for the rest (a vertex on another piece's edge, three pieces meeting) the directions
    just off each edge it is on are tried: a gap between the cones opens beside one of them.
    """
    k_max = pieces.start.shape[1]
    real = np.arange(k_max)[None, :] < pieces.count[:, None]
    across = np.einsum("pkd,cd->cpk", pieces.normal, corners) - pieces.offset[None, :, :]
    across = np.where(real[None, :, :], across, -np.inf)
    tol = _EPS * scale
    deepest = across.max(axis=2)
    on = np.abs(deepest) <= tol  # (C, P): on that piece's boundary
    active = (on[..., None] & (across >= -tol)).reshape(len(corners), -1)  # the edges it is on
    n_on = on.sum(axis=1)
    clear = ~(deepest < -tol).any(axis=1)
    out: NDArray[np.bool_] = clear & (n_on <= 1)
    normal = pieces.normal.reshape(-1, 2)
    unit = pieces.unit.reshape(-1, 2)
    two = clear & (n_on == 2) & (active.sum(axis=1) == 2)
    if two.any():
        pair = np.argsort(~active[two], axis=1, kind="stable")[:, :2]
        facing = np.einsum("cd,cd->c", normal[pair[:, 0]], normal[pair[:, 1]]) <= -1 + 1e-12
        out[np.nonzero(two)[0]] = ~facing
    rest = np.nonzero(clear & ~out & ~two)[0]
    if len(rest):
        out[rest] = _cones_leave_a_gap(active[rest], on[rest], normal, unit, k_max)
    return out


def _cones_leave_a_gap(
    active: NDArray[np.bool_],
    on: NDArray[np.bool_],
    normal: Array,
    unit: Array,
    k_max: int,
) -> NDArray[np.bool_]:
    """For corners (rows) on several pieces: whether some direction leaves every piece the
    corner is on. ``active`` (M, P*K) are the edges each corner is on, ``on`` (M, P) the
    pieces. The directions tried are each active edge's, both ways, turned 1e-6 rad either
    way: where the pieces' cones leave a gap, it opens beside one of those rays."""
    m = len(active)
    n_active = active.sum(axis=1)
    width = int(n_active.max())
    # each corner's active edges, padded with its first (which changes no answer)
    order = np.argsort(~active, axis=1, kind="stable")[:, :width]
    edges = np.where(np.arange(width)[None, :] < n_active[:, None], order, order[:, :1])
    rays = np.concatenate([unit[edges], -unit[edges]], axis=1)  # (M, 2A, 2)
    dirs = np.concatenate(
        [
            np.stack([rays[..., 0] - si * rays[..., 1], si * rays[..., 0] + rays[..., 1]], -1)
            for si in (1e-6, -1e-6)
        ],
        axis=1,
    )  # (M, 4A, 2)
    leaves = np.einsum("mdx,max->mda", dirs, normal[edges]) > 1e-12  # across edge a
    owner = np.zeros((m, width, on.shape[1]))
    owner[np.arange(m)[:, None], np.arange(width)[None, :], edges // k_max] = 1.0
    # a direction leaves a piece when it leaves across one of that piece's active edges
    leaves_piece = np.einsum("mda,map->mdp", leaves.astype(np.float64), owner) > 0
    outside = (leaves_piece | ~on[:, None, :]).all(axis=2)
    out: NDArray[np.bool_] = outside.any(axis=1)
    return out


def _point_union_depths(points: Array, pieces: Padded) -> tuple[Array, Array]:
    """``_union_depth_padded`` (radius 0) of many points inside one union at once: minus
    each point's distance to the union's boundary, and the vector to the nearest point of
    it. The candidates are the feet of each point on every edge, the vertices, and the
    crossings of edges of different pieces; the crossings and vertices do not depend on the
    point, so they are found, and judged, once.

    A candidate is on the boundary when it is in no piece's interior and the outside is next
    to it: a foot a little way out along its edge's normal lies in no piece, and some
    direction from a corner leaves every piece it is on (``_corners_on_boundary``). The
    second test is what tells an edge two pieces share (inside the union, yet in neither
    interior) from the union's own boundary.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    real = np.arange(pieces.start.shape[1])[None, :] < pieces.count[:, None]
    owner = np.nonzero(real)[0]
    a = pieces.start[real]
    e = (pieces.unit * pieces.length[..., None])[real]
    corners = np.concatenate([a, _edge_crossings(a, e, owner)])
    l2 = np.einsum("kd,kd->k", e, e)
    t = np.einsum("nkd,kd->nk", pts[:, None, :] - a[None, :, :], e) / np.where(l2 > 0, l2, 1.0)
    feet = a[None, :, :] + np.clip(t, 0.0, 1.0)[..., None] * e[None, :, :]  # (N, E, 2)
    flat = feet.reshape(-1, 2)
    scale = 1.0 + max(float(np.abs(corners).max()), float(np.abs(flat).max()))
    step = 1e-7 * scale
    # only whether a point is inside some piece, and how deep, is asked
    n_f = len(flat)
    nudged_feet = (feet + step * pieces.normal[real][None, :, :]).reshape(-1, 2)
    depth = point_depths(np.concatenate([flat, nudged_feet]), pieces).min(axis=1)
    foot_ok = (depth[:n_f] >= -_EPS * scale) & (depth[n_f:] >= -_NUDGE_INSIDE * step)
    # a foot at an end of its edge is a vertex: judged with the corners, not by the normal
    foot_ok = foot_ok.reshape(len(pts), -1) & (t > 0.0) & (t < 1.0)
    foot_to = feet - pts[:, None, :]
    foot_gap = np.where(foot_ok, np.hypot(foot_to[..., 0], foot_to[..., 1]), np.inf)
    best = np.argmin(foot_gap, axis=1)
    rows = np.arange(len(pts))
    out: Array = -foot_gap[rows, best]
    to = foot_to[rows, best]
    # only corners nearer some point than its nearest foot can be its answer: only they
    # are judged
    corner_to = corners[None, :, :] - pts[:, None, :]
    corner_gap = np.hypot(corner_to[..., 0], corner_to[..., 1])
    nearer = corner_gap < -out[:, None]
    maybe = np.nonzero(nearer.any(axis=0))[0]
    if len(maybe):
        judged = np.zeros(len(corners), dtype=bool)
        judged[maybe] = _corners_on_boundary(corners[maybe], pieces, scale)
        corner_gap = np.where(judged[None, :], corner_gap, np.inf)
        c = np.argmin(corner_gap, axis=1)
        closer = corner_gap[rows, c] < -out
        out[closer] = -corner_gap[rows, c][closer]
        to[closer] = corner_to[rows, c][closer]
    return out, to


# ------------------------------------------------------------------------ public interface


def as_parts(shape: Array | Sequence[Array]) -> list[Array]:
    """Normalise a polygon or union of polygons to a list of (k, 2) float arrays."""
    if isinstance(shape, np.ndarray) and shape.ndim == 2:
        return [np.asarray(shape, dtype=np.float64)]
    return [np.asarray(p, dtype=np.float64) for p in shape]


def generalized_distance(a: Shape, b: Shape) -> Separation:
    """The generalized distance d(A, B) and the direction A should move to increase it.

    >>> sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> generalized_distance(Disk((3.0, 0.5), 1.0), sq).distance
    1.0
    >>> round(generalized_distance(Disk((0.9, 0.5), 0.5), sq).distance, 6)
    -0.6
    """
    if isinstance(a, Disk) and isinstance(b, Disk):
        v = np.subtract(a.center, b.center)
        return Separation(float(np.hypot(*v)) - a.radius - b.radius, _unit(v))
    if isinstance(b, Disk):
        s = generalized_distance(b, a)
        return Separation(s.distance, (-s.direction[0], -s.direction[1]))
    pb = pad(as_parts(b))
    if isinstance(a, Disk):
        return disk_union_distance(np.asarray(a.center, dtype=np.float64), a.radius, pb)
    return union_union_distance(pad(as_parts(a)), pb)


def disk_union_distance(center: Array, radius: float, pb: Padded) -> Separation:
    """d(disk, union of the padded convex parts), exact."""
    d, u = union_point_separations(center[None, :], radius, pb)
    return Separation(float(d[0]), (float(u[0, 0]), float(u[0, 1])))


def union_point_separations(
    points: Array, radius: float, pieces: Padded, chunk: int = 1 << 16
) -> tuple[Array, Array]:
    """``disk_union_distance`` for many disk centres against one union, exact: the
    distances (N,) and the directions (N, 2) the disk should move to increase them."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    n = len(pts)
    rows_per = max(1, chunk // max(1, pieces.offset.size))
    if n > rows_per:
        parts = [
            union_point_separations(pts[lo : lo + rows_per], radius, pieces, chunk)
            for lo in range(0, n, rows_per)
        ]
        return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])
    s, e, sd = _edge_frames(pts, pieces)
    rows = np.arange(n)
    k = np.argmin(sd, axis=1)
    # (+ 0.0 turns a -0.0 into 0.0: an exact touch reads the same however it was reached)
    d = sd[rows, k] - radius + 0.0
    # the deepest piece's way out is the union's, with its direction, unless it lands in
    # another piece: only then is the union's boundary enumerated
    q, u = _exits(pts, pieces.normal[k], pieces.unit[k], s[rows, k], e[rows, k])
    if len(pieces.count) > 1:
        inside = np.nonzero(d <= 0)[0]
        if len(inside):
            scale = 1.0 + np.abs(pts[inside]).max(axis=1)
            covered = _covered_exits(
                q[inside] + radius * u[inside], u[inside], pieces, radius, scale
            )
            covered[np.arange(len(inside)), k[inside]] = False
            for i in inside[covered.any(axis=1)]:
                d[i], t = _union_depth_padded(pts[i], pieces, radius)
                norm = float(np.hypot(t[0], t[1]))
                if norm > 0:
                    u[i] = t / norm
                else:
                    d[i] = 0.0
    return d, u


def _ring_angles(v: list[tuple[float, float]]) -> tuple[int, list[float]]:
    """``_lowest_first`` of one ring on plain floats."""
    y0 = min(p[1] for p in v)
    first = min((i for i, p in enumerate(v) if p[1] == y0), key=lambda i: v[i][0])
    n = len(v)
    angs = []
    for m in range(n):
        (xa, ya), (xb, yb) = v[(first + m) % n], v[(first + m + 1) % n]
        a = math.atan2(yb - ya, xb - xa) % (2 * math.pi)
        angs.append(0.0 if a >= 2 * math.pi else a)
    return first, angs


def _merge_rings(
    vb: list[tuple[float, float]], va: list[tuple[float, float]]
) -> list[tuple[float, float]]:
    """``minkowski_pieces`` of one pair of rings on plain floats: the same merge by angle
    (B's edges first among equal angles), the same sums of one vertex of each."""
    fb, ang_b = _ring_angles(vb)
    fa, ang_a = _ring_angles(va)
    cb, ca = len(vb), len(va)
    order = sorted(range(cb + ca), key=lambda t: ang_b[t] if t < cb else ang_a[t - cb])
    verts = []
    tb = ta = 0
    for t in order:
        xb, yb = vb[(fb + tb) % cb]
        xa, ya = va[(fa + ta) % ca]
        verts.append((xb + xa, yb + ya))
        if t < cb:
            tb += 1
        else:
            ta += 1
    return verts


#: one edge of a piece on plain floats: normal (x, y), offset, unit (x, y), along, length
_Edge: TypeAlias = tuple[float, float, float, float, float, float, float]


def _ring_edges(v: list[tuple[float, float]]) -> list[_Edge]:
    """A ring's edges as ``PieceLists`` keeps them: normal, offset, unit, along, length."""
    edges = []
    n = len(v)
    for j in range(n):
        (x0, y0), (x1, y1) = v[j], v[(j + 1) % n]
        ex, ey = x1 - x0, y1 - y0
        length = math.hypot(ex, ey)
        ux, uy = (ex / length, ey / length) if length > 0 else (ex, ey)
        nx, ny = uy, -ux
        edges.append((nx, ny, nx * x0 + ny * y0, ux, uy, ux * x0 + uy * y0, length))
    return edges


class PieceLists:
    """A padded set's real edges as plain floats, for one-point questions: with a few
    pieces of a few edges, numpy's cost per call would be most of the time. The answers are
    those of ``point_signed_distances`` and ``union_point_separations`` (radius 0), to
    rounding; a point queried is taken relative to the pieces' frame (minus ``shift``)."""

    __slots__ = ("edges",)
    edges: list[list[_Edge]]

    def __init__(self, pd: Padded) -> None:
        cols = zip(
            pd.normal[..., 0].tolist(),
            pd.normal[..., 1].tolist(),
            pd.offset.tolist(),
            pd.unit[..., 0].tolist(),
            pd.unit[..., 1].tolist(),
            pd.along.tolist(),
            pd.length.tolist(),
            pd.count.tolist(),
            strict=True,
        )
        self.edges = [list(zip(*c[:7], strict=True))[: c[7]] for c in cols]

    @classmethod
    def minkowski(cls, pa: Padded, pb: Padded) -> PieceLists:
        """``PieceLists(minkowski_pieces(pa, pb))`` computed on plain floats, for the few
        small pieces one sweep rectangle W makes with one object."""
        out = cls.__new__(cls)
        out.edges = []
        va_all, vb_all = pa.start.tolist(), pb.start.tolist()
        for ia, ca in enumerate(pa.count.tolist()):
            va = [(-x, -y) for x, y in va_all[ia][:ca]]
            for ib, cb in enumerate(pb.count.tolist()):
                vb = [(x, y) for x, y in vb_all[ib][:cb]]
                out.edges.append(_ring_edges(_merge_rings(vb, va)))
        return out

    def signed_distances(self, qx: float, qy: float) -> list[float]:
        return [self._piece(edges, qx, qy)[0] for edges in self.edges]

    def depth(self, qx: float, qy: float) -> float:
        """The least piece distance where it is <= 0 (minus the deepest penetration, 0 for
        a touch); a positive number, not a distance, when the point is clear of them all:
        for the questions that only ask for the sign."""
        return min(
            max([nx * qx + ny * qy - off for nx, ny, off, _, _, _, _ in edges])
            for edges in self.edges
        )

    @staticmethod
    def _across(edges: list[_Edge], qx: float, qy: float) -> tuple[float, int]:
        """The largest distance across an edge (the signed distance when <= 0), and which
        (the first such)."""
        vals = [nx * qx + ny * qy - off for nx, ny, off, _, _, _, _ in edges]
        best = max(vals)
        return best, vals.index(best)

    @classmethod
    def _piece(cls, edges: list[_Edge], qx: float, qy: float) -> tuple[float, int, float, float]:
        """Signed distance to one piece, and its nearest edge with the point's frame there
        (across, and along past the segment's end)."""
        best, j_in = cls._across(edges, qx, qy)
        if best <= 0.0:
            return best, j_in, best, 0.0
        gap, j_out, s_out, e_out = math.inf, 0, 0.0, 0.0
        for j, (nx, ny, off, ux, uy, al, ln) in enumerate(edges):
            sv = nx * qx + ny * qy - off
            t = ux * qx + uy * qy - al
            ev = t - (0.0 if t < 0.0 else ln if t > ln else t)
            g = math.hypot(ev, sv)
            if g < gap:
                gap, j_out, s_out, e_out = g, j, sv, ev
        return gap, j_out, s_out, e_out

    def separation(self, qx: float, qy: float, scale: float) -> tuple[float, float, float] | None:
        """d of the point to the union and the direction that increases it fastest, or
        None where only the union's enumeration can tell (the deepest piece's way out lands
        inside another piece). ``scale`` is 1 + the largest absolute coordinate of the
        point where it stands, which rounding is measured against."""
        across = [self._across(edges, qx, qy) for edges in self.edges]
        k = min(range(len(across)), key=lambda i: across[i][0])
        d, j = across[k]
        if d <= 0.0:
            # inside: the nearest edge of the deepest piece is the way out
            nx, ny = self.edges[k][j][:2]
            ex, ey = qx - d * nx, qy - d * ny
            # as _covered_exits: the exit, or the outside just past it, in another piece;
            # the second asked only where the exit is within the nudge of that piece
            step = 1e-7 * scale
            px, py = ex + step * nx, ey + step * ny
            for i, edges in enumerate(self.edges):
                if i == k:
                    continue
                at = self._across(edges, ex, ey)[0]
                if at < -_EPS * scale or (
                    at <= step and self._across(edges, px, py)[0] < -_NUDGE_INSIDE * step
                ):
                    return None
            return d + 0.0, nx, ny
        found = [self._piece(edges, qx, qy) for edges in self.edges]
        k = min(range(len(found)), key=lambda i: found[i][0])
        d, j, sv, ev = found[k]
        nx, ny, _, ux, uy, _, _ = self.edges[k][j]
        if d <= 1e-12 * scale:
            return d, nx, ny
        return d, (sv * nx + ev * ux) / d, (sv * ny + ev * uy) / d


def _inside_exits(points: Array, pieces: Padded, idx: NDArray[np.intp]) -> tuple[Array, Array]:
    """Per row, where ``points[i]`` (inside or on convex ``pieces[idx[i]]``) leaves it:
    across its nearest edge, the one it is least deep behind; and that edge's normal."""
    normal = pieces.normal[idx]
    s = np.einsum("mkd,md->mk", normal, points) - pieces.offset[idx]
    rows = np.arange(len(points))
    j = np.argmax(s, axis=1)
    u = normal[rows, j]
    out: Array = points - s[rows, j][:, None] * u
    return out, u


def _covered_exits(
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
    out: NDArray[np.bool_] = (d[:m] < -_EPS * scale[:, None]) | (d[m:] < -_NUDGE_INSIDE * step)
    return out


def _nearest_exits(points: Array, polys: Padded) -> tuple[Array, Array]:
    """``_exits`` of each point against its own convex polygon, ``polys[i]`` for
    ``points[i]``."""
    s = np.einsum("mkd,md->mk", polys.normal, points) - polys.offset
    e = np.einsum("mkd,md->mk", polys.unit, points) - polys.along
    e -= np.clip(e, 0.0, polys.length)
    return _exits(points, polys.normal, polys.unit, s, e)


def union_point_distances(
    points: Array,
    radius: float,
    pieces: Padded,
    first: NDArray[np.intp] | None = None,
    refine_above: float = -np.inf,
    decide_at: float | None = None,
    overlaps_only: bool = False,
) -> Array:
    """Exact d(disk of ``radius`` at each point, each union), (N, U).

    Union ``u`` is ``pieces[first[u]:first[u + 1]]``, all pieces one union when ``first`` is
    None (with ``radius`` 0 and Minkowski pieces,
    the generalized distance of a translated union). The deepest piece bounds an overlap
    from below; it is the exact depth unless its way out lands inside another piece of the
    same union, which only overlaps above ``refine_above`` are checked for, all at once.

    Callers that only ask whether d < ``decide_at`` pass it: an overlap that some piece's
    free way out proves no deeper than ``-decide_at`` then keeps the deepest piece's value,
    which answers that question as the exact one would, without the exact enumeration.

    With ``overlaps_only`` (points, radius 0) a positive entry is only a positive number, not
    the distance: for callers that ask about overlaps alone (``point_depths``).
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if overlaps_only:
        if radius != 0.0:
            raise ValueError("overlaps_only is for points (radius 0)")
        sd = point_depths(pts, pieces)
    else:
        sd = point_signed_distances(pts, pieces) - radius
    n_pieces = len(pieces.count)
    if first is None:
        first = np.zeros(1, dtype=np.intp)
    if len(first) == 1:  # one union, the usual question
        out: Array = sd.min(axis=1, keepdims=True)
        if n_pieces == 1 or refine_above >= 0:
            return out
        sizes = np.array([n_pieces])
    else:
        out = np.minimum.reduceat(sd, first, axis=1)
        if refine_above >= 0:
            return out
        sizes = np.diff(np.append(first, n_pieces))
    rows, cols = np.nonzero((out < 0) & (out > refine_above) & (sizes > 1)[None, :])
    if len(rows):
        refine_unions(pts, radius, pieces, first, sd, out, rows, cols, decide_at)
    return out


def refine_unions(
    pts: Array,
    radius: float,
    pieces: Padded,
    first: NDArray[np.intp],
    sd: Array,
    out: Array,
    rows: NDArray[np.intp],
    cols: NDArray[np.intp],
    decide_at: float | None = None,
) -> None:
    """The exact step of ``union_point_distances`` for callers that have the per-piece
    distances ``sd`` (N, P, radius subtracted) already: entries ``out[rows[i], cols[i]]``
    (overlaps, each union of more than one piece) become the union's exact d, in place."""
    sizes = np.diff(np.append(first, len(pieces.count)))
    lo, hi = first[cols], first[cols] + sizes[cols]
    j = np.arange(sd.shape[1])[None, :]
    own = (j >= lo[:, None]) & (j < hi[:, None])
    deepest = np.argmin(np.where(own, sd[rows], np.inf), axis=1)
    if radius == 0.0:
        # a point inside: its way out is across the deepest piece's nearest edge
        esc, u = _inside_exits(pts[rows], pieces, deepest)
    else:
        q, u = _nearest_exits(pts[rows], take(pieces, deepest))
        esc = q + radius * u
    scale = 1.0 + np.abs(pts[rows]).max(axis=1)
    covered = _covered_exits(esc, u, pieces, radius, scale) & own & (j != deepest[:, None])
    # the entries left to enumerate, by union: a union's crossings serve all its points
    todo: dict[int, list[int]] = {}
    for i in np.nonzero(covered.any(axis=1))[0].tolist():
        r, c = int(rows[i]), int(cols[i])
        own_idx = np.arange(lo[i], hi[i])
        if decide_at is not None and _free_exit(pts[r], radius, pieces, own_idx, sd[r]) <= (
            -decide_at
        ):
            continue
        todo.setdefault(c, []).append(r)
    for c, which in todo.items():
        union = take(pieces, np.arange(first[c], first[c] + sizes[c]))
        if radius == 0.0:
            out[which, c] = _point_union_depths(pts[which], union)[0]
        else:
            for r in which:
                out[r, c] = _union_depth_padded(pts[r], union, radius)[0]


def _free_exit(
    point: Array, radius: float, pieces: Padded, own: NDArray[np.intp], sd: Array
) -> float:
    """The shortest way out of one piece that lands outside all the others: an upper bound
    on the point's depth in their union (inf when every piece's way out is covered)."""
    inside = own[sd[own] < 0]
    from_here = np.repeat(point[None, :], len(inside), axis=0)
    if radius == 0.0:
        exits, u = _inside_exits(from_here, pieces, inside)
    else:
        q, u = _nearest_exits(from_here, take(pieces, inside))
        exits = q + radius * u
    scale = np.full(len(inside), 1.0 + float(np.abs(point).max()))
    covered = _covered_exits(exits, u, take(pieces, own), radius, scale)
    covered[np.arange(len(inside)), np.searchsorted(own, inside)] = False
    free = ~covered.any(axis=1)
    return float((-sd[inside])[free].min()) if free.any() else np.inf


def union_union_distance(pa: Padded, pb: Padded) -> Separation:
    """d(A, B) for unions of convex parts, exact; the direction is A's."""
    na, nb = len(pa.count), len(pb.count)
    if na == 1 and nb == 1:
        d, u = padded_pair_distances(pa, pb)
        return Separation(float(d[0]), (float(u[0, 0]), float(u[0, 1])))
    ia = np.repeat(np.arange(na), nb)
    ib = np.tile(np.arange(nb), na)
    qa, qb = take(pa, ia), take(pb, ib)
    d, u = padded_pair_distances(qa, qb)
    k = int(np.argmin(d))
    if float(d[k]) > 0:
        return Separation(float(d[k]), (float(u[k, 0]), float(u[k, 1])))
    t = -d[k] * u[k]
    # the deepest pair's escape is exact unless it lands A in another pair
    d2, _ = padded_pair_distances(translate(qa, t), qb)
    if float(d2.min()) >= -_EPS * (1.0 + float(np.abs(t).max())):
        return Separation(float(d[k]), (float(u[k, 0]), float(u[k, 1])))
    # otherwise the origin's exact distance in the union of the collision sets
    d_all, u_all = union_point_separations(np.zeros((1, 2)), 0.0, minkowski_pieces(pa, pb))
    return Separation(float(d_all[0]), (float(u_all[0, 0]), float(u_all[0, 1])))


def convex_pair_distances(
    polys_a: Sequence[Array], polys_b: Sequence[Array]
) -> tuple[Array, Array]:
    """Exact d(A_i, B_i) for many pairs of convex polygons at once, with A's directions."""
    return padded_pair_distances(pad(polys_a), pad(polys_b))


def _sat(pa: Padded, pb: Padded) -> tuple[Array, Array, Array, Array]:
    """Separating-axis overlaps of padded pairs: per pair the smallest overlap over all
    edge normals (> 0 iff the interiors meet, and then the exact penetration depth), the
    axis index, and the overlaps for moving A along +n and -n."""
    axes = np.concatenate([pa.normal, pb.normal], axis=1)  # (P, 2K, 2)
    ax, ay = axes[..., 0], axes[..., 1]

    def extent(start: Array) -> tuple[Array, Array]:
        # vertex by vertex, a running min and max over whole (P, 2K) slabs: reducing a
        # (P, 2K, K) block along its short last axis is several times slower
        lo = hi = ax * start[:, 0, 0][:, None] + ay * start[:, 0, 1][:, None]
        for k in range(1, start.shape[1]):
            pk = ax * start[:, k, 0][:, None] + ay * start[:, k, 1][:, None]
            lo = np.minimum(lo, pk)
            hi = np.maximum(hi, pk)
        return lo, hi

    if len(axes) > 256:
        min_a, max_a = extent(pa.start)
        min_b, max_b = extent(pb.start)
    else:  # a few pairs, as the planner asks: fewer, larger numpy calls win
        proj_a = np.einsum("pad,pkd->pak", axes, pa.start)
        proj_b = np.einsum("pad,pkd->pak", axes, pb.start)
        min_a, max_a = proj_a.min(axis=2), proj_a.max(axis=2)
        min_b, max_b = proj_b.min(axis=2), proj_b.max(axis=2)
    plus = max_b - min_a  # move A along +n by this much
    minus = max_a - min_b  # or along -n by this much
    overlap = np.minimum(plus, minus)
    best_axis = np.argmin(overlap, axis=1)
    rows = np.arange(len(best_axis))
    return (
        overlap[rows, best_axis],
        axes[rows, best_axis],
        plus[rows, best_axis],
        minus[rows, best_axis],
    )


def padded_pair_distances(pa: Padded, pb: Padded) -> tuple[Array, Array]:
    """Exact d(A_i, B_i) for padded pairs of convex polygons, with A's directions.

    Overlapping pairs use the separating axis theorem (exact for convex polygons: the edge
    normals of A and B are those of the Minkowski difference); disjoint pairs the nearest
    vertex-edge feature pair.
    """
    depth, n_best, plus, minus = _sat(pa, pb)
    sign = np.where(plus <= minus, 1.0, -1.0)
    sat_dir = n_best * sign[:, None]
    overlapping = depth > 0
    d = -depth
    u = sat_dir.copy()
    apart = np.nonzero(~overlapping)[0]
    if not len(apart):
        return d, u
    # disjoint pairs: the nearest vertex-edge feature pair gives distance and direction
    qa, qb = take(pa, apart), take(pb, apart)
    rows = np.arange(len(apart))
    va, vb = qa.start, qb.start

    def vertex_edge(v: Array, poly: Padded) -> tuple[Array, Array]:
        rel = v[:, :, None, :] - poly.start[:, None, :, :]  # (P, Kv, Ke, 2)
        t = np.einsum("pvkd,pkd->pvk", rel, poly.unit)
        np.clip(t, 0.0, poly.length[:, None, :], out=t)
        rel -= t[..., None] * poly.unit[:, None, :, :]  # from the foot to the vertex
        d2 = np.einsum("pvkd,pvkd->pvk", rel, rel).reshape(len(v), -1)
        k = np.argmin(d2, axis=1)
        return np.sqrt(d2[rows, k]), rel.reshape(len(v), -1, 2)[rows, k]

    da, diff_a = vertex_edge(va, qb)  # A's vertices to B's edges: A moves along +diff
    db, diff_b = vertex_edge(vb, qa)  # B's vertices to A's edges: A moves along -diff
    use_a = da <= db
    dist = np.where(use_a, da, db)
    vec = np.where(use_a[:, None], diff_a, -diff_b)
    norm = np.hypot(vec[:, 0], vec[:, 1])
    d[apart] = dist
    u[apart] = np.where(
        (norm > 0)[:, None], vec / np.where(norm > 0, norm, 1.0)[:, None], sat_dir[apart]
    )
    return d, u


def disk_object_distances(
    centers: Array, radius: float, objects: Sequence[Sequence[Array]]
) -> Array:
    """d(R at each center, object) for many robot positions and all objects, shape (N, M).

    Vectorised over parts; the rare overlaps with multi-part objects, where the union's depth
    can exceed every part's, are finished by the exact scalar routine.
    """
    parts = [p for obj in objects for p in obj]
    owner = np.array([i for i, obj in enumerate(objects) for _ in obj])
    centers = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
    per_part = point_signed_distances(centers, pad(parts)) - radius
    n_obj = len(objects)
    # parts are stored object by object, so each object's parts are one contiguous run
    first = np.searchsorted(owner, np.arange(n_obj))
    out = np.minimum.reduceat(per_part, first, axis=1)
    multi = [j for j, obj in enumerate(objects) if len(obj) > 1]
    for j in multi:
        for i in np.nonzero(out[:, j] < 0)[0]:
            out[i, j] = disk_union_distance(centers[i], radius, pad(objects[j])).distance
    return out
