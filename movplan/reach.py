"""How far a push can go, found at once instead of probed: the first contact of a
translating sweep.

A push of a convex part P along unit ``u`` by t covers the hull of P and P + t u; the
executable mode shrinks that sweep by k before asking what it meets (``push.Space``). The
shrunk sweep is a polygon whose edges are P's edges, each moved out along u by
t max(0, n . u), and two sides parallel to u, all moved in by k:

    X_t = {x : n_e . x <= h_e - k + t max(0, n_e . u) for P's edges, and +-w . x <= h(+-w) - k}

with w perpendicular to u. X_t grows with t, so "the sweep by t meets convex piece O" holds
from one t* on: the least t of the 3-variable linear program {x in X_t, x in O, t >= 0}. Its
minimum lies where three of its constraints meet; with P and O apart at t = 0 (asked
separately), two kinds of meeting are left: a corner of X_t (two of its constraints) on an
edge of O, or a corner of O on a moving edge of X_t. Each gives a t in closed form; the
least one that is feasible (the point in X_t and in O) is t*. Every pair of a part and a
piece is asked at once.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from .geometry import Array

#: feasibility slack of a candidate contact, per unit of the coordinates' scale
SLACK = 1e-9


class Pieces:
    """Convex pieces as half-planes m . x <= d (J pieces, padded to K rows with rows that
    always hold) and their corners (masked where padded). A half-plane alone is a piece
    with one row and no corner."""

    def __init__(self, normals: Array, offsets: Array, corners: Array, real: NDArray[np.bool_]):
        self.normals = normals
        self.offsets = offsets
        self.corners = corners
        self.real = real
        lo = np.where(real[..., None], corners, np.inf).min(axis=1)
        hi = np.where(real[..., None], corners, -np.inf).max(axis=1)
        #: each piece's box (a half-plane's is unbounded): x0, y0, x1, y1
        self.box = np.concatenate([lo, hi], axis=1)

    def __len__(self) -> int:
        return len(self.offsets)

    @staticmethod
    def from_polygons(polys: list[Array], halfplanes: Sequence[tuple[Array, float]] = ()) -> Pieces:
        """Pieces from convex polygons (each an (n, 2) ring, either turn, closed or not) and
        half-planes (m, d)."""
        k_max = max([len(_open(p)) for p in polys] + [1])
        j = len(polys) + len(halfplanes)
        normals = np.zeros((j, k_max, 2))
        offsets = np.ones((j, k_max))
        corners = np.zeros((j, k_max, 2))
        real = np.zeros((j, k_max), dtype=bool)
        for i, p in enumerate(polys):
            pts = _ccw(_open(p))
            n, d = _edges(pts)
            normals[i, : len(pts)] = n
            offsets[i, : len(pts)] = d
            corners[i, : len(pts)] = pts
            real[i, : len(pts)] = True
        for i, (m, off) in enumerate(halfplanes, start=len(polys)):
            normals[i, 0] = m
            offsets[i, 0] = off
        out = Pieces(normals, offsets, corners, real)
        for i, (m, off) in enumerate(halfplanes, start=len(polys)):
            out.box[i] = _halfplane_box(np.asarray(m, dtype=np.float64), float(off))
        return out

    def take(self, idx: NDArray[np.intp], shift: Array | None = None) -> Pieces:
        """Some of the pieces, each translated by ``shift[i]`` (J', 2) when given."""
        normals, offsets, corners = self.normals[idx], self.offsets[idx], self.corners[idx]
        if shift is not None:
            offsets = offsets + np.einsum("jkd,jd->jk", normals, shift)
            corners = corners + shift[:, None, :]
        out = Pieces.__new__(Pieces)
        out.normals, out.offsets, out.corners, out.real = normals, offsets, corners, self.real[idx]
        out.box = self.box[idx] if shift is None else self.box[idx] + np.tile(shift, 2)
        return out

    def join(self, other: Pieces) -> Pieces:
        """These pieces and ``other``'s, padded to the larger row count."""
        k = max(self.offsets.shape[1], other.offsets.shape[1])
        parts = [_padded(p, k) for p in (self, other)]
        out = Pieces.__new__(Pieces)
        out.normals = np.concatenate([p[0] for p in parts])
        out.offsets = np.concatenate([p[1] for p in parts])
        out.corners = np.concatenate([p[2] for p in parts])
        out.real = np.concatenate([p[3] for p in parts])
        out.box = np.concatenate([self.box, other.box])
        return out


def _padded(p: Pieces, k: int) -> tuple[Array, Array, Array, NDArray[np.bool_]]:
    extra = k - p.offsets.shape[1]
    if not extra:
        return p.normals, p.offsets, p.corners, p.real
    j = len(p.offsets)
    return (
        np.concatenate([p.normals, np.zeros((j, extra, 2))], 1),
        np.concatenate([p.offsets, np.ones((j, extra))], 1),
        np.concatenate([p.corners, np.zeros((j, extra, 2))], 1),
        np.concatenate([p.real, np.zeros((j, extra), dtype=bool)], 1),
    )


class Part:
    """A convex part, counter-clockwise, with its edges' outward normals and offsets."""

    __slots__ = ("normals", "offsets", "points")

    def __init__(self, ring: Array) -> None:
        self.points = _ccw(_open(np.asarray(ring, dtype=np.float64)))
        self.normals, self.offsets = _edges(self.points)

    def moved(self, by: Array) -> Part:
        out = Part.__new__(Part)
        out.points = self.points + by
        out.normals = self.normals
        out.offsets = self.offsets + self.normals @ by
        return out


#: the pairs of X_t's constraints, per count of them
_PAIRS: dict[int, tuple[NDArray[np.intp], NDArray[np.intp]]] = {}


def first_contacts(
    part: Part, k: float, us: Array, most: float, pieces: Pieces, skip: NDArray[np.bool_]
) -> Array:
    """For each unit heading ``us[h]`` (H, 2), the least t in (0, ``most``] at which the
    sweep of convex ``part`` by t us[h], shrunk by ``k``, meets one of ``pieces`` not in
    ``skip``: (H,), inf where none does that near. The shrunk part must meet none of them
    at t = 0 (the caller's question). All headings at once: a push is asked about on
    every heading of a subtask."""
    pts = part.points
    h_count, e_count = len(us), len(part.normals)
    r = e_count + 2
    w = np.stack([-us[:, 1], us[:, 0]], 1)
    normals = np.empty((h_count, r, 2))
    normals[:, :e_count] = part.normals
    normals[:, e_count] = w
    normals[:, e_count + 1] = -w
    speed = np.zeros((h_count, r))
    speed[:, :e_count] = np.maximum(us @ part.normals.T, 0.0)
    across = w @ pts.T
    bound = np.empty((h_count, r))
    bound[:, :e_count] = part.offsets
    bound[:, e_count] = across.max(axis=1)
    bound[:, e_count + 1] = -across.min(axis=1)
    bound -= k
    # only the pieces whose box meets the box of the longest sweeps
    lo = pts.min(axis=0) - most - k
    hi = pts.max(axis=0) + most + k
    b = pieces.box
    near = np.flatnonzero(
        (b[:, 0] <= hi[0]) & (b[:, 2] >= lo[0]) & (b[:, 1] <= hi[1]) & (b[:, 3] >= lo[1]) & ~skip
    )
    best = np.full(h_count, np.inf)
    if not len(near):
        return best
    m, d = pieces.normals[near], pieces.offsets[near]
    slack = SLACK * (1.0 + max(abs(lo).max(), abs(hi).max()) + most)
    top = most + slack
    # a corner of X_t (constraints i, j) on an edge of a piece: x(t) = x0 + t x1
    pairs = _PAIRS.get(r)
    if pairs is None:
        pairs = _PAIRS[r] = np.triu_indices(r, 1)
    i, j = pairs
    a, c = normals[:, i], normals[:, j]
    det = a[..., 0] * c[..., 1] - a[..., 1] * c[..., 0]
    ok = np.abs(det) > 1e-12
    safe = np.where(ok, det, 1.0)
    # Cramer's rule for [a; c] x = [p; q], for the bounds and for the speeds
    bi, bj, si, sj = bound[:, i], bound[:, j], speed[:, i], speed[:, j]
    x0 = np.stack([bi * c[..., 1] - bj * a[..., 1], a[..., 0] * bj - c[..., 0] * bi], -1)
    x1 = np.stack([si * c[..., 1] - sj * a[..., 1], a[..., 0] * sj - c[..., 0] * si], -1)
    x0 /= safe[..., None]
    x1 /= safe[..., None]
    flat = m.reshape(-1, 2)
    den = x1 @ flat.T
    num = d.reshape(-1) - x0 @ flat.T
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t = num / den
    cand = ok[..., None] & (np.abs(den) > 1e-15) & (t > 0) & (t <= top)
    if cand.any():
        h_idx, p_idx, f_idx = np.nonzero(cand)
        tt = t[h_idx, p_idx, f_idx]
        x = x0[h_idx, p_idx] + tt[:, None] * x1[h_idx, p_idx]
        in_x = (
            np.einsum("crd,cd->cr", normals[h_idx], x) - tt[:, None] * speed[h_idx]
            <= bound[h_idx] + slack
        ).all(axis=1)
        j_idx = f_idx // m.shape[1]
        in_o = (np.einsum("ckd,cd->ck", m[j_idx], x) <= d[j_idx] + slack).all(axis=1)
        good = in_x & in_o
        np.minimum.at(best, h_idx[good], tt[good])
    # a corner of a piece on a moving edge of X_t
    real = pieces.real[near]
    if real.any():
        corner = pieces.corners[near][real]
        moving = speed > 1e-15
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t = (np.einsum("hrd,qd->hqr", normals, corner) - bound[:, None, :]) / speed[:, None, :]
        cand = moving[:, None, :] & (t > 0) & (t <= np.minimum(top, best)[:, None, None])
        if cand.any():
            h_idx, q_idx, _ = np.nonzero(cand)
            tt = t[cand]
            x = corner[q_idx]
            in_x = (
                np.einsum("crd,cd->cr", normals[h_idx], x) - tt[:, None] * speed[h_idx]
                <= bound[h_idx] + slack
            ).all(axis=1)
            np.minimum.at(best, h_idx[in_x], tt[in_x])
    best[best > top] = np.inf
    return best


def _open(p: Array) -> Array:
    pts = np.asarray(p, dtype=np.float64)
    if len(pts) > 1 and np.array_equal(pts[0], pts[-1]):
        pts = pts[:-1]
    return pts


def _ccw(pts: Array) -> Array:
    x, y = pts[:, 0], pts[:, 1]
    area = float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    return pts if area >= 0 else pts[::-1].copy()


def _edges(pts: Array) -> tuple[Array, Array]:
    """Outward unit normals and offsets (n . x <= h) of a counter-clockwise ring's edges."""
    e = np.roll(pts, -1, axis=0) - pts
    n = np.stack([e[:, 1], -e[:, 0]], axis=1)
    n /= np.maximum(np.hypot(n[:, 0], n[:, 1]), 1e-300)[:, None]
    return n, np.einsum("kd,kd->k", n, pts)


def _halfplane_box(m: Array, d: float) -> Array:
    """The box of the axis half-plane m . x <= d (the workspace's outside, one side)."""
    box = np.array([-np.inf, -np.inf, np.inf, np.inf])
    if abs(m[1]) < 1e-15 and m[0] != 0:
        if m[0] > 0:
            box[2] = d / m[0]
        else:
            box[0] = d / m[0]
    elif abs(m[0]) < 1e-15 and m[1] != 0:
        if m[1] > 0:
            box[3] = d / m[1]
        else:
            box[1] = d / m[1]
    return box
