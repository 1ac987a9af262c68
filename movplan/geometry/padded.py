"""Many convex polygons as padded edge arrays (one row a polygon), and their Minkowski pieces."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .shapes import Array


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
    """The same polygons moved by ``offset`` (2,), or each by its own row of it (P, 2):
    only the start points and offsets change."""
    o = np.asarray(offset, dtype=np.float64)
    if o.ndim == 2:
        return Padded(
            pd.start + o[:, None, :],
            pd.unit,
            pd.length,
            pd.normal,
            pd.offset + np.einsum("pkd,pd->pk", pd.normal, o),
            pd.along + np.einsum("pkd,pd->pk", pd.unit, o),
            pd.count,
        )
    return Padded(
        pd.start + o,
        pd.unit,
        pd.length,
        pd.normal,
        pd.offset + pd.normal @ o,
        pd.along + pd.unit @ o,
        pd.count,
    )


def take(pd: Padded, idx: NDArray[np.integer] | NDArray[np.bool_] | slice) -> Padded:
    """The polygons ``idx`` selects (indices, a mask, or a slice, whose rows are views)."""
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
