"""A state of the workspace: every object's translation from its scene position.

Objects only translate (the paper's shove_aside moves them along the gradient of d), so a state
is one (n, 2) array of offsets; geometry is shifted on demand.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .geometry import Array, Disk, Padded, generalized_distance, pad, point_signed_distances
from .scene import Scene


class World:
    def __init__(self, scene: Scene, offsets: Array | None = None) -> None:
        self.scene = scene
        self.n = len(scene.objects)
        self.ids = [o.id for o in scene.objects]
        self.movable = np.array([o.movable for o in scene.objects], dtype=bool)
        self.weight = np.array([o.weight for o in scene.objects], dtype=np.float64)
        self.base_parts = [list(o.parts) for o in scene.objects]
        self.part_owner = np.array(
            [i for i, o in enumerate(scene.objects) for _ in o.parts], dtype=np.int64
        )
        self.base_bounds = np.array([o.bounds() for o in scene.objects]).reshape(-1, 4)
        self._padded = pad([p for o in scene.objects for p in o.parts]) if self.n else None
        self.offsets = np.zeros((self.n, 2)) if offsets is None else np.array(offsets, float)
        self.ws_min = np.array(scene.workspace.min, dtype=np.float64)
        self.ws_max = np.array(scene.workspace.max, dtype=np.float64)
        self.radius = scene.robot.radius

    def copy(self) -> World:
        w = object.__new__(World)
        w.__dict__.update(self.__dict__)
        w.offsets = self.offsets.copy()
        return w

    def parts(self, i: int, offset: Array | None = None) -> list[Array]:
        o = self.offsets[i] if offset is None else offset
        return [p + o for p in self.base_parts[i]]

    def bounds(self) -> Array:
        """(n, 4) bounding boxes at the current offsets."""
        return self.base_bounds + np.hstack([self.offsets, self.offsets])

    def shifted(self) -> Padded:
        """All parts, padded, at the current offsets."""
        assert self._padded is not None
        shift = self.offsets[self.part_owner][:, None, :]
        start = self._padded.start + shift
        offset = np.einsum("pkd,pkd->pk", self._padded.normal, start)
        return dataclasses.replace(self._padded, start=start, offset=offset)

    def near(self, lo: Array, hi: Array, margin: float) -> Array:
        """Indices of objects whose boxes come within ``margin`` of the box [lo, hi]."""
        b = self.bounds()
        hit = (
            (b[:, 0] <= hi[0] + margin)
            & (b[:, 2] >= lo[0] - margin)
            & (b[:, 1] <= hi[1] + margin)
            & (b[:, 3] >= lo[1] - margin)
        )
        return np.nonzero(hit)[0]

    def robot_distances(self, centers: Array) -> Array:
        """d(R at each centre, object i) for all objects, (N, n); per part, then exact for the
        rare overlaps of multi-part objects."""
        pts = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
        if not self.n:
            return np.zeros((len(pts), 0))
        per_part = point_signed_distances(pts, self.shifted()) - self.radius
        first = np.searchsorted(self.part_owner, np.arange(self.n))
        out = np.minimum.reduceat(per_part, first, axis=1)
        for j in range(self.n):
            if len(self.base_parts[j]) > 1:
                for i in np.nonzero(out[:, j] < 0)[0]:
                    disk = Disk((float(pts[i, 0]), float(pts[i, 1])), self.radius)
                    out[i, j] = generalized_distance(disk, self.parts(j)).distance
        return out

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
