"""A state of the workspace: every object's translation from its scene position.

Objects only translate (the paper's shove_aside moves them along the gradient of d), so a state
is one (n, 2) array of offsets; geometry is shifted on demand.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from .geometry import (
    Array,
    Padded,
    PieceLists,
    concat,
    minkowski_pieces,
    pad,
    pad_vertices,
    take,
    translate,
    union_point_distances,
)
from .scene import Scene


def _buckets(
    lo: Array, hi: Array, origin: Array, block: float, top: NDArray[np.int64]
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """The boxes [lo, hi] (one a row) by the square blocks of side ``block`` from ``origin``
    they reach, blocks 0..``top`` on each axis: block (i, j)'s boxes, ascending, are
    ``members[start[k]:start[k + 1]]`` with k = i * (top[1] + 1) + j. A block's own keys
    are floored the same way, so a box that meets a point of the block is among them."""
    k0 = np.floor((lo - origin) / block).astype(np.int64)
    k1 = np.floor((hi - origin) / block).astype(np.int64)
    k0 = np.maximum(k0, 0)
    k1 = np.minimum(k1, top)
    nx = np.maximum(k1[:, 0] - k0[:, 0] + 1, 0)
    ny = np.maximum(k1[:, 1] - k0[:, 1] + 1, 0)
    per = nx * ny
    box = np.repeat(np.arange(len(lo)), per)
    rank = np.arange(int(per.sum())) - np.repeat(np.cumsum(per) - per, per)
    i = k0[box, 0] + rank // ny[box]
    j = k0[box, 1] + rank % ny[box]
    cell = i * (int(top[1]) + 1) + j
    order = np.argsort(cell, kind="stable")
    cells = (int(top[0]) + 1) * (int(top[1]) + 1)
    start = np.concatenate([[0], np.cumsum(np.bincount(cell, minlength=cells))]).astype(np.intp)
    return start, box[order].astype(np.intp)


class World:
    def __init__(self, scene: Scene, offsets: Array | None = None) -> None:
        self.scene = scene
        self.n = len(scene.objects)
        self.ids = [o.id for o in scene.objects]
        self.movable = np.array([o.movable for o in scene.objects], dtype=bool)
        self.weight = np.array([o.weight for o in scene.objects], dtype=np.float64)
        self.base_parts = [list(o.parts) for o in scene.objects]
        self.multi_part = np.array([len(o.parts) > 1 for o in scene.objects], dtype=bool)
        self.part_owner = np.array(
            [i for i, o in enumerate(scene.objects) for _ in o.parts], dtype=np.int64
        )
        # an object's parts are one run of rows, in order: where each starts, how many
        self._part_first = np.searchsorted(self.part_owner, np.arange(self.n))
        self._part_count = np.bincount(self.part_owner, minlength=self.n)
        self.base_bounds = np.array([o.bounds() for o in scene.objects]).reshape(-1, 4)
        self._padded = pad([p for o in scene.objects for p in o.parts]) if self.n else None
        # each object's parts are its rows of the stack: padded once, not once an object
        self.pads = [] if self._padded is None else _rows(self._padded, self.part_owner, self.n)
        self.offsets = np.zeros((self.n, 2)) if offsets is None else np.array(offsets, float)
        self.ws_min = np.array(scene.workspace.min, dtype=np.float64)
        self.ws_max = np.array(scene.workspace.max, dtype=np.float64)
        self.radius = scene.robot.radius
        # shared by every copy: the shapes never change, only the offsets
        self._pair_pieces: dict[tuple[int, int], Padded] = {}
        self._pair_lists: dict[tuple[int, int], PieceLists] = {}
        self._lists: dict[int, PieceLists] = {}
        self._robot_sets: dict[int, Padded] = {}
        self._robot_lists: dict[int, PieceLists] = {}
        self._groups: dict[
            tuple[int, tuple[int, ...]], tuple[Padded, NDArray[np.intp], NDArray[np.intp]]
        ] = {}

    def copy(self) -> World:
        w = object.__new__(World)
        w.__dict__.update(self.__dict__)
        w.offsets = self.offsets.copy()
        return w

    def parts(self, i: int, offset: Array | None = None) -> list[Array]:
        o = self.offsets[i] if offset is None else offset
        return [p + o for p in self.base_parts[i]]

    def padded(self, i: int, offset: Array | None = None) -> Padded:
        """Object ``i``'s parts, padded for the vectorised distance, at ``offset``."""
        return translate(self.pads[i], self.offsets[i] if offset is None else offset)

    def contact_set(self, b: int, o: int) -> Padded:
        """The offsets at which object ``b`` meets object ``o`` (as ``o`` stands now), as
        convex pieces: d(B at offset t, O) is the signed distance of t to their union."""
        return translate(self._pieces(b, o), self.offsets[o])

    def robot_set(self, b: int) -> Padded:
        """The offsets at which object ``b`` meets a robot centred at the origin (rounded by
        the radius: subtract it): -B, parts turned half a turn (still counter-clockwise)."""
        got = self._robot_sets.get(b)
        if got is None:
            pb = self.pads[b]
            got = self._robot_sets[b] = pad_vertices(-pb.start, pb.count)
        return got

    def robot_lists(self, b: int) -> PieceLists:
        """``robot_set`` for one-segment questions, as plain floats."""
        got = self._robot_lists.get(b)
        if got is None:
            got = self._robot_lists[b] = PieceLists(self.robot_set(b))
        return got

    def contact_lists(self, b: int, o: int) -> tuple[PieceLists, float, float]:
        """``contact_set`` for one-point questions: the pieces as plain floats, in the frame
        where ``o`` stands at its scene position, and ``o``'s offset to subtract."""
        got = self._pair_lists.get((b, o))
        if got is None:
            got = self._pair_lists[(b, o)] = PieceLists(self._pieces(b, o))
        sx, sy = self.offsets[o].tolist()
        return got, sx, sy

    def lists(self, i: int) -> tuple[PieceLists, float, float]:
        """Object ``i``'s parts for one-segment questions: as plain floats at its scene
        position, and its offset to subtract from what is asked."""
        got = self._lists.get(i)
        if got is None:
            got = self._lists[i] = PieceLists(self.pads[i])
        sx, sy = self.offsets[i].tolist()
        return got, sx, sy

    def _pieces(self, b: int, o: int) -> Padded:
        pieces = self._pair_pieces.get((b, o))
        if pieces is None:
            pieces = self._pair_pieces[(b, o)] = minkowski_pieces(self.pads[b], self.pads[o])
        return pieces

    def contact_sets(self, b: int, objs: tuple[int, ...]) -> tuple[Padded, NDArray[np.intp]]:
        """``contact_set`` of each of ``objs``, stacked: union ``u`` is
        ``pieces[first[u]:first[u + 1]]``."""
        key = (b, objs)
        got = self._groups.get(key)
        if got is None:
            sets = [self._pieces(b, o) for o in objs]
            sizes = [len(p.count) for p in sets]
            owner = np.repeat(np.array(objs, dtype=np.intp), sizes)
            first = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.intp)
            got = self._groups[key] = (concat(sets), owner, first)
        base, owner, first = got
        shift = self.offsets[owner]
        pieces = Padded(
            base.start + shift[:, None, :],
            base.unit,
            base.length,
            base.normal,
            base.offset + np.matmul(base.normal, shift[:, :, None])[..., 0],
            base.along + np.matmul(base.unit, shift[:, :, None])[..., 0],
            base.count,
        )
        return pieces, first

    def bounds(self) -> Array:
        """(n, 4) bounding boxes at the current offsets."""
        out: Array = self.base_bounds + np.concatenate((self.offsets, self.offsets), axis=1)
        return out

    def shifted(self, mask: NDArray[np.bool_] | NDArray[np.intp] | None = None) -> Padded:
        """All parts (or those ``mask`` selects: a mask or indices), padded, at the current
        offsets."""
        assert self._padded is not None
        pd = self._padded
        owner = self.part_owner
        if mask is not None:
            pd = take(pd, mask)
            owner = owner[mask]
        shift = self.offsets[owner][:, None, :]
        start = pd.start + shift
        offset = np.einsum("pkd,pkd->pk", pd.normal, start)
        along = np.einsum("pkd,pkd->pk", pd.unit, start)
        return dataclasses.replace(pd, start=start, offset=offset, along=along)

    def near(self, lo: Array, hi: Array, margin: float) -> NDArray[np.intp]:
        """Indices of objects whose boxes come within ``margin`` of the box [lo, hi]."""
        b = self.bounds()
        hit = (
            (b[:, 0] <= hi[0] + margin)
            & (b[:, 2] >= lo[0] - margin)
            & (b[:, 1] <= hi[1] + margin)
            & (b[:, 3] >= lo[1] - margin)
        )
        return np.nonzero(hit)[0]

    def robot_distances(
        self, centers: Array, idx: NDArray[np.integer] | None = None, refine_above: float = -np.inf
    ) -> Array:
        """d(R at each centre, object) for the objects ``idx`` (default all), (N, len(idx)).

        Per part first; a multi-part object's union can be deeper than each part, so entries
        with an overlap above ``refine_above`` are recomputed exactly. Callers that only ask
        "is it below some floor" pass the floor: deeper entries stay deeper than it anyway.
        """
        return self.robot_distance_fn(idx)(centers, refine_above)

    def robot_distance_fn(
        self, idx: NDArray[np.integer] | None = None
    ) -> Callable[[Array, float], Array]:
        """``robot_distances`` with the geometry of objects ``idx`` frozen at the current
        offsets: for callers (slide) that query many positions while nothing moves."""
        objs = np.arange(self.n) if idx is None else np.asarray(idx, dtype=np.int64)
        if not len(objs):

            def nothing(centers: Array, refine_above: float = -np.inf) -> Array:
                return np.zeros((len(np.reshape(centers, (-1, 2))), 0))

            return nothing
        rows, first = self._parts_of(objs)
        shifted = self.shifted(rows)
        radius = self.radius

        def distances(centers: Array, refine_above: float = -np.inf) -> Array:
            return union_point_distances(centers, radius, shifted, first, refine_above)

        return distances

    def _parts_of(self, objs: NDArray[np.integer]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """The rows of the parts of objects ``objs`` (sorted, distinct), in order, and where
        each object's first part is among them: a union per object for
        ``union_point_distances``."""
        counts = self._part_count[objs]
        first = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.intp)
        rows = np.repeat(self._part_first[objs] - first, counts) + np.arange(int(counts.sum()))
        return rows.astype(np.intp), first

    def robot_overlap_entries(
        self, centers: Array, block: float = 4.0, exact: bool = True
    ) -> tuple[NDArray[np.intp], NDArray[np.intp], Array]:
        """The overlaps of the robot at each centre with each object, as ``(rows, cols,
        depths)``: d(R at centre ``rows[k]``, object ``cols[k]``) = ``depths[k]`` < 0, every
        other pair disjoint. Sparse, because a sample overlaps a handful of a large scene's
        thousands of objects: a dense (samples x objects) array was most of a warehouse's
        planning memory and time.

        Robot positions are bucketed into square blocks; each block meets only the parts
        whose boxes reach it, so a large scene costs what its neighbourhoods cost. With
        ``exact`` off, an overlap with a multi-part object is its deepest part's, a bound the
        union's depth can only exceed (the sign is exact either way).
        """
        pts = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
        empty = (np.zeros(0, np.intp), np.zeros(0, np.intp), np.zeros(0))
        if not self.n or not len(pts):
            return empty
        assert self._padded is not None
        r = self.radius
        starts = self._padded.start + self.offsets[self.part_owner][:, None, :]
        part_lo = starts.min(axis=1) - r
        part_hi = starts.max(axis=1) + r
        origin = pts.min(axis=0)
        key = np.floor((pts - origin) / block).astype(np.int64)
        order = np.lexsort((key[:, 1], key[:, 0]))
        keys = key[order]
        cut = np.nonzero(np.any(np.diff(keys, axis=0) != 0, axis=1))[0] + 1
        found_rows, found_cols, found_vals = [], [], []
        # every part where it stands, once: each block takes its objects' rows
        placed = self.shifted()
        refine = -np.inf if exact else 0.0
        top = key.max(axis=0)
        side = int(top[1]) + 1
        start, members = _buckets(part_lo, part_hi, origin, block, top)
        for rows in np.split(order, cut):
            bp = pts[rows]
            at = int(key[rows[0], 0]) * side + int(key[rows[0], 1])
            # the parts whose boxes reach the block's square, then those reaching its points
            cand = members[start[at] : start[at + 1]]
            lo, hi = bp.min(axis=0), bp.max(axis=0)
            cand = cand[
                (part_lo[cand, 0] <= hi[0])
                & (part_hi[cand, 0] >= lo[0])
                & (part_lo[cand, 1] <= hi[1])
                & (part_hi[cand, 1] >= lo[1])
            ]
            if not len(cand):
                continue
            objs = np.unique(self.part_owner[cand])
            parts, first = self._parts_of(objs)
            d = union_point_distances(bp, r, take(placed, parts), first, refine)
            ri, ci = np.nonzero(d < 0.0)
            found_rows.append(rows[ri])
            found_cols.append(objs[ci])
            found_vals.append(d[ri, ci])
        if not found_rows:
            return empty
        return (
            np.concatenate(found_rows).astype(np.intp),
            np.concatenate(found_cols).astype(np.intp),
            np.concatenate(found_vals),
        )

    def border_penetration(self, lo: Array, hi: Array) -> float:
        """How far the box [lo, hi] reaches past the workspace border (0 when inside)."""
        return float(max(0.0, *(self.ws_min - lo), *(hi - self.ws_max)))

    def robot_border_penetration(self, centers: Array) -> Array:
        c = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
        lo = c - self.radius
        hi = c + self.radius
        pen = np.maximum(self.ws_min - lo, hi - self.ws_max)
        out: Array = np.maximum(pen.max(axis=1), 0.0)
        return out


def _rows(pd: Padded, owner: NDArray[np.int64], n: int) -> list[Padded]:
    """The rows of ``pd`` each of ``n`` owners has (``owner`` sorted), as views."""
    ends = np.searchsorted(owner, np.arange(n + 1)).tolist()
    return [take(pd, slice(lo, hi)) for lo, hi in itertools.pairwise(ends)]
