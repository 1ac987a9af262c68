"""The Voronoi diagram of point sites as the dual of their Delaunay triangulation, and the
triangulation after some sites are deleted, rebuilt only where they were.

Why not ``scipy.spatial.Voronoi``: the Voronoi planner builds one diagram per weight level,
each of the objects heavier than those deleted so far, and on a 200 m warehouse (227,000
outline samples) qhull took 3.4-3.9 s for each. Deleting the lightest objects changes
the triangulation only in the triangles that touch their sites (the cavity): every new
triangle has its corners among the live corners of the cavity, so the Delaunay
triangulation of those few points, less the triangles whose circles hold a live site or that
survive already, fills it. The 200 m warehouse's second diagram then costs 0.2 s, not 3.4.

Cocircular sites (evenly spaced samples on parallel edges are full of them) have several
Delaunay triangulations but one Voronoi vertex: triangles sharing an edge whose
circumcentres lie within ``MERGE`` of the sites' extent are one vertex, as qhull merges
them. The diagram is then the one qhull gives up to ridges shorter than that: on the 200 m
warehouse, the 155 of qhull's 653,054 finite ridges that the dual lacks are all shorter
than 2e-7 m."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import Delaunay, QhullError, cKDTree

from .geometry import Array

#: circumcentres of triangles sharing an edge closer than this times the extent are one vertex
MERGE = 1e-9
#: a deletion whose cavity holds more than this share of the triangles triangulates anew
REBUILD_SHARE = 0.3


def circumcentres(points: Array, triangles: NDArray[np.intp]) -> tuple[Array, Array]:
    """Each triangle's circumcentre and circumradius (nan for a triangle of no area)."""
    a = points[triangles[:, 0]]
    bx, by = (points[triangles[:, 1]] - a).T
    cx, cy = (points[triangles[:, 2]] - a).T
    d = 2.0 * (bx * cy - by * cx)
    b2 = bx * bx + by * by
    c2 = cx * cx + cy * cy
    with np.errstate(divide="ignore", invalid="ignore"):
        ux = np.where(d != 0, (cy * b2 - by * c2) / d, np.nan)
        uy = np.where(d != 0, (bx * c2 - cx * b2) / d, np.nan)
    return a + np.stack([ux, uy], axis=1), np.hypot(ux, uy)


class Triangulation:
    """The Delaunay triangles of the live sites among ``points`` (indices into them)."""

    def __init__(self, points: Array) -> None:
        self.points = np.asarray(points, dtype=np.float64)
        self.alive = np.ones(len(self.points), dtype=bool)
        self.extent = float(np.ptp(self.points)) if len(self.points) else 1.0
        self.triangles = self._whole()

    def _whole(self) -> NDArray[np.intp]:
        live = np.flatnonzero(self.alive)
        if len(live) < 3:
            return np.zeros((0, 3), dtype=np.intp)
        try:
            got: NDArray[np.intp] = live[Delaunay(self.points[live]).simplices]
        except QhullError:
            # every live site on one line: no triangle, no vertex
            return np.zeros((0, 3), dtype=np.intp)
        return got

    def delete(self, gone: NDArray[np.bool_]) -> None:
        """Take the sites ``gone`` (a mask over the points) out."""
        gone = gone & self.alive
        if not gone.any():
            return
        # the live sites no triangle has: duplicates of another site (qhull keeps one) or
        # within its rounding of one; one that stood in for a deleted site must come back,
        # so a cavity near any is triangulated anew with the rest
        used = np.zeros(len(self.points), dtype=bool)
        used[self.triangles.ravel()] = True
        self.alive &= ~gone
        hit = gone[self.triangles].any(axis=1)
        cavity = self.triangles[hit]
        orphans = self.points[self.alive & ~used]
        if len(orphans) and len(cavity):
            box = self.points[cavity.ravel()]
            lo, hi = box.min(axis=0), box.max(axis=0)
            if ((orphans >= lo) & (orphans <= hi)).all(axis=1).any():
                self.triangles = self._whole()
                return
        if hit.sum() > REBUILD_SHARE * len(self.triangles):
            self.triangles = self._whole()
            return
        survive = self.triangles[~hit]
        corners = np.unique(cavity[~gone[cavity]])
        if len(corners) < 3:
            self.triangles = survive
            return
        try:
            fill = corners[Delaunay(self.points[corners]).simplices]
        except QhullError:
            self.triangles = self._whole()
            return
        centre, radius = circumcentres(self.points, fill)
        ok = np.isfinite(radius)
        fill, centre, radius = fill[ok], centre[ok], radius[ok]
        # a new triangle's circle holds no live site (those on it are its own or cocircular)
        lo = (centre - radius[:, None]).min(axis=0)
        hi = (centre + radius[:, None]).max(axis=0)
        near = np.flatnonzero(self.alive & ((self.points >= lo) & (self.points <= hi)).all(axis=1))
        nearest, _ = cKDTree(self.points[near]).query(centre, k=1)
        empty = nearest >= radius * (1.0 - MERGE)
        new = empty & ~np.isin(_keys(fill), _keys(survive))
        self.triangles = np.concatenate([survive, fill[new]])

    def dual(self) -> tuple[Array, NDArray[np.intp], NDArray[np.intp]]:
        """The Voronoi diagram: its vertices, and for each finite ridge the two sites it
        parts and its two vertices."""
        tri = self.triangles
        if not len(tri):
            empty = np.zeros((0, 2), dtype=np.intp)
            return np.zeros((0, 2)), empty, empty
        centre, _ = circumcentres(self.points, tri)
        good = np.asarray(np.isfinite(centre).all(axis=1), dtype=bool)
        # every edge of every triangle, by its two sites; triangles sharing an edge pair up
        # in the order they come (more than two share one only among cocircular sites)
        n = len(self.points)
        e = np.concatenate([tri[:, [1, 2]], tri[:, [2, 0]], tri[:, [0, 1]]])
        t = np.tile(np.arange(len(tri)), 3)
        key = np.minimum(e[:, 0], e[:, 1]).astype(np.int64) * n + np.maximum(e[:, 0], e[:, 1])
        order = np.argsort(key, kind="stable")
        key, t = key[order], t[order]
        pair = np.flatnonzero(key[1:] == key[:-1])
        ta, tb, key = t[pair], t[pair + 1], key[pair]
        both = good[ta] & good[tb]
        ta, tb, key = ta[both], tb[both], key[both]
        close = np.hypot(*(centre[ta] - centre[tb]).T) <= MERGE * self.extent
        m = len(tri)
        link = coo_matrix((np.ones(int(close.sum())), (ta[close], tb[close])), shape=(m, m))
        count, vertex = connected_components(link, directed=False)
        # a merged vertex at the mean of its circumcentres (a bad triangle's is left out)
        weight = good.astype(np.float64)
        xs = np.bincount(vertex, np.where(good, centre[:, 0], 0.0), count)
        ys = np.bincount(vertex, np.where(good, centre[:, 1], 0.0), count)
        per = np.bincount(vertex, weight, count)
        with np.errstate(invalid="ignore"):
            vx = np.stack([xs, ys], axis=1) / per[:, None]
        va, vb = vertex[ta], vertex[tb]
        apart = va != vb
        sites = np.stack([key[apart] // n, key[apart] % n], axis=1).astype(np.intp)
        return vx, sites, np.stack([va[apart], vb[apart]], axis=1).astype(np.intp)


def _keys(tri: NDArray[np.intp]) -> NDArray[np.void]:
    """One comparable value per triangle, whatever the order of its corners."""
    s = np.ascontiguousarray(np.sort(tri, axis=1).astype(np.int64))
    out: NDArray[np.void] = s.view(np.dtype((np.void, 24))).ravel()
    return out
