"""Exact depth of points in a union of (rounded) convex pieces: the union's boundary is
enumerated only where the deepest piece's way out is covered by another piece."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from .padded import Padded, pad, take
from .points import (
    covered_exits,
    edge_frames,
    exits,
    inside_exits,
    nearest_exits,
    point_depths,
    point_signed_distances,
)
from .shapes import Array, Separation
from .tolerances import EPS, NUDGE_INSIDE


def _union_depth_enumerate(pieces: Sequence[Array], r: float) -> tuple[float, Array]:
    """Exact distance from the origin (inside the union) to the union's boundary.

    The nearest boundary point is a foot on an offset edge, a foot on an arc, or a point where
    two pieces' boundaries cross; ``union_depth`` enumerates all three kinds and keeps
    the nearest that is not strictly inside any piece.
    """
    return union_depth(np.zeros(2), pad(list(pieces)), r)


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


def union_depth(point: Array, pieces: Padded, r: float = 0.0) -> tuple[float, Array]:
    """``_union_depth_enumerate`` straight from padded pieces, all candidates at once: minus
    the distance from ``point`` (inside the union of the pieces rounded by ``r``) to the
    union's boundary, and the vector there. The candidates are the feet of the point on
    every offset edge and arc, and the crossings of offset edges and arcs of different
    pieces; the nearest one outside every piece is the answer."""
    if r == 0:
        depth, to = point_union_depths(point[None, :], pieces)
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
    rel = rel[sd.min(axis=1) >= -EPS * scale]
    norms = np.hypot(rel[:, 0], rel[:, 1])
    k = int(np.argmin(norms))
    return -float(norms[k]), rel[k]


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
    tol = EPS * scale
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


def point_union_depths(points: Array, pieces: Padded) -> tuple[Array, Array]:
    """``union_depth`` (radius 0) of many points inside one union at once: minus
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
    foot_ok = (depth[:n_f] >= -EPS * scale) & (depth[n_f:] >= -NUDGE_INSIDE * step)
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
    s, e, sd = edge_frames(pts, pieces)
    rows = np.arange(n)
    k = np.argmin(sd, axis=1)
    # (+ 0.0 turns a -0.0 into 0.0: an exact touch reads the same however it was reached)
    d = sd[rows, k] - radius + 0.0
    # the deepest piece's way out is the union's, with its direction, unless it lands in
    # another piece: only then is the union's boundary enumerated
    q, u = exits(pts, pieces.normal[k], pieces.unit[k], s[rows, k], e[rows, k])
    if len(pieces.count) > 1:
        inside = np.nonzero(d <= 0)[0]
        if len(inside):
            scale = 1.0 + np.abs(pts[inside]).max(axis=1)
            covered = covered_exits(
                q[inside] + radius * u[inside], u[inside], pieces, radius, scale
            )
            covered[np.arange(len(inside)), k[inside]] = False
            for i in inside[covered.any(axis=1)]:
                d[i], t = union_depth(pts[i], pieces, radius)
                norm = float(np.hypot(t[0], t[1]))
                if norm > 0:
                    u[i] = t / norm
                else:
                    d[i] = 0.0
    return d, u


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
        esc, u = inside_exits(pts[rows], pieces, deepest)
    else:
        q, u = nearest_exits(pts[rows], take(pieces, deepest))
        esc = q + radius * u
    scale = 1.0 + np.abs(pts[rows]).max(axis=1)
    covered = covered_exits(esc, u, pieces, radius, scale) & own & (j != deepest[:, None])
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
            out[which, c] = point_union_depths(pts[which], union)[0]
        else:
            for r in which:
                out[r, c] = union_depth(pts[r], union, radius)[0]


def _free_exit(
    point: Array, radius: float, pieces: Padded, own: NDArray[np.intp], sd: Array
) -> float:
    """The shortest way out of one piece that lands outside all the others: an upper bound
    on the point's depth in their union (inf when every piece's way out is covered)."""
    inside = own[sd[own] < 0]
    from_here = np.repeat(point[None, :], len(inside), axis=0)
    if radius == 0.0:
        exits, u = inside_exits(from_here, pieces, inside)
    else:
        q, u = nearest_exits(from_here, take(pieces, inside))
        exits = q + radius * u
    scale = np.full(len(inside), 1.0 + float(np.abs(point).max()))
    covered = covered_exits(exits, u, take(pieces, own), radius, scale)
    covered[np.arange(len(inside)), np.searchsorted(own, inside)] = False
    free = ~covered.any(axis=1)
    return float((-sd[inside])[free].min()) if free.any() else np.inf
