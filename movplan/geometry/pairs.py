"""Polygon-polygon separations (SAT) and the union-union distance."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .padded import Padded, minkowski_pieces, pad, take, translate
from .points import point_signed_distances
from .shapes import Array, Separation
from .tolerances import EPS
from .union import disk_union_distance, union_point_separations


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
    if float(d2.min()) >= -EPS * (1.0 + float(np.abs(t).max())):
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
