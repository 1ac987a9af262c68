"""The one geometric re-check of executed motions, shared by ``check_plan`` and ``validate``.

Motions are checked as continuous motion, not at samples: each straight piece of a path is
a sweep (a capsule for the robot, a Minkowski sweep for an object), and the deepest
penetration over it is computed exactly against every convex piece
(``geometry.sweep.segment_signed_distances``). Against a union of several pieces the depth
is decided against the tolerance by bisection with the exact union depth at points, where
the 1-Lipschitz bound proves the points between enough (``geometry.sweep.swept_union_depth``).
Only the exact public distance and these sweeps are asked, never the planner's shortcut
kernels. The border is checked at the path's points: a translation's reach past a straight
border is linear along each piece, so its largest value is at a point.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .geometry import Array, Padded, translate, union_point_separations
from .geometry.sweep import swept_depths
from .params import PlanParams
from .scene import Scene
from .world import World

#: floating-point slack on top of the contact tolerance (the planner allows 1e-9)
SLACK = 1e-7

Path = Sequence[Sequence[float]]


def path_length(path: Path) -> float:
    return math.fsum(map(math.dist, path[:-1], path[1:]))


class MotionChecker:
    """Re-checks motions of one scene; every method returns the problems found, as text.

    ``tolerance`` overrides the parameters' contact tolerance (a log cannot prove its own).
    """

    def __init__(self, scene: Scene, params: PlanParams, *, tolerance: float | None = None) -> None:
        self.world = World(scene)
        self.tolerance = params.contact_tolerance if tolerance is None else tolerance
        self.tol = self.tolerance + SLACK

    def _place(self, offsets: Array) -> None:
        self.world.offsets = np.asarray(offsets, dtype=np.float64).reshape(-1, 2).copy()

    def robot(self, offsets: Array, path: Path) -> list[str]:
        """The robot along ``path`` with the objects at ``offsets`` (scene order)."""
        w = self.world
        self._place(offsets)
        points = np.asarray(path, dtype=np.float64).reshape(-1, 2)
        problems = []
        if w.robot_border_penetration(points).max(initial=0.0) > SLACK:
            problems.append("robot leaves the workspace")
        lo, hi = points.min(axis=0), points.max(axis=0)
        worst: tuple[int, int, float] | None = None
        for j in w.near(lo, hi, w.radius + self.tol).tolist():
            hit = self._sweep(points, w.padded(j), w.radius)
            if hit is not None and (worst is None or hit[0] < worst[0]):
                worst = (hit[0], j, hit[1])
        if worst is not None:
            i, j, depth = worst
            (x0, y0), (x1, y1) = points[i], points[min(i + 1, len(points) - 1)]
            problems.append(
                f"robot penetrates {w.ids[j]!r} by {depth:.4f} moving from "
                f"({x0:.3f}, {y0:.3f}) to ({x1:.3f}, {y1:.3f}) (tolerance {self.tolerance:g})"
            )
        return problems

    def object(
        self, offsets: Array, robot: Sequence[float] | Array, k: int, path: Path
    ) -> list[str]:
        """Object ``k`` along ``path`` (offsets), the others at ``offsets``, the robot at
        ``robot``."""
        w = self.world
        oid = w.ids[k]
        problems = []
        if not w.movable[k]:
            problems.append(f"immovable object {oid!r} moved")
        self._place(offsets)
        points = np.asarray(path, dtype=np.float64).reshape(-1, 2)
        lo = points.min(axis=0) + w.base_bounds[k, :2]
        hi = points.max(axis=0) + w.base_bounds[k, 2:]
        pen = w.border_penetration(lo, hi)
        if pen > self.tol:
            problems.append(f"{oid!r} penetrates the border by {pen:.4f}")
        r = np.asarray(robot, dtype=np.float64)
        if (r - w.radius <= hi).all() and (r + w.radius >= lo).all():
            # the offsets at which the object meets the robot where it stands
            hit = self._sweep(points, translate(w.robot_set(k), r), w.radius)
            if hit is not None:
                problems.append(f"{oid!r} penetrates the robot by {hit[1]:.4f}")
        for j in (int(o) for o in w.near(lo, hi, 0.0) if o != k):
            hit = self._sweep(points, w.contact_set(k, j), 0.0)
            if hit is not None:
                x, y = points[hit[0] + 1] if hit[0] + 1 < len(points) else points[hit[0]]
                problems.append(
                    f"{oid!r} penetrates {w.ids[j]!r} by {hit[1]:.4f} moving to "
                    f"offset ({x:.3f}, {y:.3f})"
                )
                break
        return problems

    def _sweep(self, points: Array, pieces: Padded, radius: float) -> tuple[int, float] | None:
        """The first piece of the path (index of its start) whose sweep penetrates the
        union of ``pieces`` past the tolerance, and how deep; None if none does."""
        if len(points) == 1:
            d = -union_point_separations(points, radius, pieces)[0][0]
            return (0, float(d)) if d > self.tol else None
        exceeds, depth = swept_depths(points[:-1], points[1:], pieces, radius, self.tol)
        bad = np.nonzero(exceeds)[0]
        return (int(bad[0]), float(depth[bad[0]])) if len(bad) else None
