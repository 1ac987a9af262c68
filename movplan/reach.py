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

import numpy as np
from numpy.typing import NDArray

from .geometry import Array, Padded

#: feasibility slack of a candidate contact, per unit of the coordinates' scale
SLACK = 1e-9

#: the pairs of X_t's constraints, per count of them
_PAIRS: dict[int, tuple[NDArray[np.intp], NDArray[np.intp]]] = {}


def first_contacts(
    part: Padded, k: float, us: Array, most: float, pieces: Padded, skip: NDArray[np.bool_]
) -> Array:
    """For each unit heading ``us[h]`` (H, 2), the least t in (0, ``most``] at which the
    sweep of convex ``part`` (one padded polygon) by t us[h], shrunk by ``k``, meets one of
    the convex ``pieces`` not in ``skip``: (H,), inf where none does that near (padding
    repeats an edge: no constraint or candidate but copies). The shrunk part must meet
    none of them at t = 0 (the caller's question). All headings at once: a push is asked
    about on every heading of a subtask."""
    pts, part_normal, part_offset = part.start[0], part.normal[0], part.offset[0]
    h_count, e_count = len(us), len(part_normal)
    r = e_count + 2
    w = np.stack([-us[:, 1], us[:, 0]], 1)
    normals = np.empty((h_count, r, 2))
    normals[:, :e_count] = part_normal
    normals[:, e_count] = w
    normals[:, e_count + 1] = -w
    speed = np.zeros((h_count, r))
    speed[:, :e_count] = np.maximum(us @ part_normal.T, 0.0)
    across = w @ pts.T
    bound = np.empty((h_count, r))
    bound[:, :e_count] = part_offset
    bound[:, e_count] = across.max(axis=1)
    bound[:, e_count + 1] = -across.min(axis=1)
    bound -= k
    # only the pieces whose box meets the box of the longest sweeps
    lo = pts.min(axis=0) - most - k
    hi = pts.max(axis=0) + most + k
    b_lo, b_hi = pieces.start.min(axis=1), pieces.start.max(axis=1)
    near = np.flatnonzero(((b_lo <= hi) & (b_hi >= lo)).all(axis=1) & ~skip)
    best = np.full(h_count, np.inf)
    if not len(near):
        return best
    m, d = pieces.normal[near], pieces.offset[near]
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
    corner = pieces.start[near].reshape(-1, 2)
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
