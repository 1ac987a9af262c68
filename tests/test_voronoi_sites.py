"""The Voronoi diagram as the dual of a Delaunay triangulation, and the triangulation after
sites are deleted: what qhull's Voronoi and a fresh triangulation give."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import Voronoi

from movplan.geometry import Array
from movplan.voronoi_sites import MERGE, REBUILD_SHARE, Triangulation


def _points(kind: int, n: int, seed: int) -> Array:
    """Random sites, or the degenerate ones outlines give: a grid, rectangles' outlines
    sampled evenly (cocircular fours everywhere), or those with every site a second time
    (touching objects share samples)."""
    rng = np.random.default_rng(seed)
    if kind == 0:
        return rng.uniform(0, 10, (n + 4, 2))
    if kind == 1:
        k = 2 + n % 9
        step = float(rng.uniform(0.1, 1.0))
        xs, ys = np.meshgrid(np.arange(k) * step, np.arange(2 + n // 9 % 7) * step)
        return np.stack([xs.ravel(), ys.ravel()], axis=1)
    out = []
    for _ in range(1 + n % 6):
        lo = rng.uniform(0, 8, 2)
        w, h = rng.uniform(0.3, 2.0, 2)
        step = 0.25
        for a, b in [((0, 0), (w, 0)), ((w, 0), (w, h)), ((w, h), (0, h)), ((0, h), (0, 0))]:
            m = max(1, int(np.ceil(np.hypot(b[0] - a[0], b[1] - a[1]) / step)))
            t = np.arange(m)[:, None] / m
            out.append(lo + np.array(a) + (np.array(b) - np.array(a)) * t)
    pts = np.unique(np.concatenate(out).round(9), axis=0)
    if kind == 3:
        # each site twice, the copies after (a deletion takes one and leaves its twin)
        pts = np.concatenate([pts, pts[rng.permutation(len(pts))]])
    return pts


def _ridges(
    vx: Array, sites: Array, verts: Array, extent: float, same: Array | None = None
) -> dict[tuple[int, int], Array]:
    """Each ridge longer than the merge tolerance, by its two sites (``same``: each site's
    first twin, where sites repeat: which of two equal sites a triangulation keeps is
    qhull's choice): its two ends."""
    out = {}
    if same is not None and len(sites):
        sites = same[sites]
    for (a, b), (u, v) in zip(sites.tolist(), verts.tolist(), strict=True):
        ends = vx[[u, v]]
        if np.hypot(*(ends[0] - ends[1])) > 10 * MERGE * extent:
            out[(min(a, b), max(a, b))] = ends
    return out


def _same(
    got: dict[tuple[int, int], Array], want: dict[tuple[int, int], Array], tol: float
) -> None:
    assert got.keys() == want.keys()
    for k, ends in got.items():
        # either way round
        off = min(np.abs(ends - want[k]).max(), np.abs(ends[::-1] - want[k]).max())
        assert off <= tol, k


@settings(max_examples=120, deadline=None)
@given(st.integers(0, 2), st.integers(0, 120), st.integers(0, 2**31))
def test_the_dual_is_qhulls_voronoi(kind: int, n: int, seed: int) -> None:
    """Every finite ridge of qhull's Voronoi diagram longer than the merge tolerance is a
    ridge of the dual, between the same two sites and with the same ends (to rounding),
    and the dual has no other."""
    pts = _points(kind, n, seed)
    tri = Triangulation(pts)
    vx, sites, verts = tri.dual()
    # cocircular sites' triangles are one vertex: no ridge of the dual is shorter
    lengths = np.hypot(*(vx[verts[:, 0]] - vx[verts[:, 1]]).T)
    assert (lengths > MERGE * tri.extent).all()
    vor = Voronoi(pts)
    rv = np.array(vor.ridge_vertices)
    finite = (rv >= 0).all(axis=1)
    want = _ridges(vor.vertices, np.array(vor.ridge_points)[finite], rv[finite], tri.extent)
    _same(_ridges(vx, sites, verts, tri.extent), want, 1e-7 * tri.extent)


@settings(max_examples=150, deadline=None)
@given(st.integers(0, 3), st.integers(0, 120), st.integers(0, 2**31), st.floats(0.0, 0.7))
def test_deleting_sites_gives_the_triangulation_of_those_left(
    kind: int, n: int, seed: int, share: float
) -> None:
    """Sites deleted in runs (an object's outline is a run of samples) and then one by one:
    after each deletion the diagram is the one a fresh triangulation of the live sites
    gives, whether the cavity was filled or (beyond ``REBUILD_SHARE``) all rebuilt."""
    pts = _points(kind, n, seed)
    rng = np.random.default_rng(seed)
    tri = Triangulation(pts)
    _, where, back = np.unique(pts, axis=0, return_index=True, return_inverse=True)
    first = where[back.ravel()]
    for _ in range(3):
        gone = np.zeros(len(pts), dtype=bool)
        if rng.random() < 0.5:
            start = int(rng.integers(0, len(pts)))
            gone[start : start + max(1, int(share * len(pts)))] = True
        else:
            gone[rng.random(len(pts)) < share / 3] = True
        tri.delete(gone)
        corners = {tuple(sorted(t)) for t in tri.triangles.tolist()}
        assert len(corners) == len(tri.triangles)
        live = np.flatnonzero(tri.alive)
        fresh = Triangulation(pts[live])
        vx, sites, verts = fresh.dual()
        want = _ridges(vx, live[sites] if len(sites) else sites, verts, tri.extent, first)
        _same(_ridges(*tri.dual(), tri.extent, first), want, 1e-7 * tri.extent)


def test_a_small_deletion_fills_its_cavity_and_a_large_one_rebuilds() -> None:
    """The two ways ``delete`` takes, each seen: a few sites leave every triangle away from
    them as it was; more than ``REBUILD_SHARE`` of the triangles triangulates anew."""
    pts = _points(0, 400, 7)
    tri = Triangulation(pts)
    before = {tuple(sorted(t)) for t in tri.triangles.tolist()}
    gone = np.zeros(len(pts), dtype=bool)
    gone[:3] = True
    tri.delete(gone)
    after = {tuple(sorted(t)) for t in tri.triangles.tolist()}
    untouched = {t for t in before if not set(t) & {0, 1, 2}}
    assert untouched <= after and len(after - untouched) > 0
    gone = np.zeros(len(pts), dtype=bool)
    gone[: int(0.8 * len(pts))] = True
    hit = gone[tri.triangles].any(axis=1).mean()
    assert hit > REBUILD_SHARE
    tri.delete(gone)
    live = np.flatnonzero(tri.alive)
    assert set(np.unique(tri.triangles).tolist()) <= set(live.tolist())


def test_sites_on_one_line_have_no_diagram() -> None:
    pts = np.stack([np.arange(6.0), np.zeros(6)], axis=1)
    vx, sites, verts = Triangulation(pts).dual()
    assert len(vx) == len(sites) == len(verts) == 0
