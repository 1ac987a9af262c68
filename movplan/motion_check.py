"""The one geometric re-check of executed motions, shared by ``check_plan`` and ``validate``.

It asks only the exact public distance (``union_point_separations``: the distance of many
points to a union of rounded convex pieces, the question ``generalized_distance`` answers),
never the planner's shortcut kernels, so a bug in those cannot hide from it.

A motion is checked at samples no farther apart than the planner's step over ``REFINE``;
the robot against every object, the border; an object against the robot where it stands,
every other object and the border; immovable objects never move.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from .geometry import Array, Padded, concat, point_signed_distances, union_point_separations
from .params import PlanParams
from .scene import Scene
from .world import World

#: floating-point slack on top of the contact tolerance (the planner allows 1e-9)
SLACK = 1e-7
#: motions are sampled this many times more finely than the planner stepped
REFINE = 4

Path = Sequence[Sequence[float]]


def path_length(path: Path) -> float:
    return math.fsum(map(math.dist, path[:-1], path[1:]))


def densify(path: Path | Array, step: float) -> Array:
    """The path's points with each segment cut into pieces no longer than ``step``: the
    i-th of a segment's n samples lies i/n of the way along it."""
    pts = [(float(x), float(y)) for x, y in path]
    out = pts[:1]
    for (ax, ay), (bx, by) in itertools.pairwise(pts):
        dx, dy = bx - ax, by - ay
        n = max(1, math.ceil(math.hypot(dx, dy) / step))
        out.extend((ax + dx * (i / n), ay + dy * (i / n)) for i in range(1, n + 1))
    return np.array(out, dtype=np.float64).reshape(-1, 2)


class MotionChecker:
    """Re-checks motions of one scene; every method returns the problems found, as text."""

    def __init__(self, scene: Scene, params: PlanParams, *, reference: bool = False) -> None:
        #: ask union_point_separations of every sample and object (the reference the fast
        #: path is property-tested against); otherwise only where a piece's distance alone
        #: does not settle the answer
        self.reference = reference
        self.world = World(scene)
        self.tolerance = params.contact_tolerance
        self.tol = params.contact_tolerance + SLACK
        self.robot_step = params.step / REFINE
        self.object_step = params.shove_step / REFINE

    def _place(self, offsets: Array) -> None:
        self.world.offsets = np.asarray(offsets, dtype=np.float64).reshape(-1, 2).copy()

    def robot(self, offsets: Array, path: Path) -> list[str]:
        """The robot along ``path`` with the objects at ``offsets`` (scene order)."""
        w = self.world
        self._place(offsets)
        samples = densify(path, self.robot_step)
        problems = []
        if w.robot_border_penetration(samples).max(initial=0.0) > SLACK:
            problems.append("robot leaves the workspace")
        lo, hi = samples.min(axis=0), samples.max(axis=0)
        worst: tuple[int, int, float] | None = None
        near = w.near(lo, hi, w.radius + self.tol).tolist()
        depths = self._depths(
            samples, [w.padded(j) for j in near], [bool(w.multi_part[j]) for j in near], w.radius
        )
        for j, d in zip(near, depths, strict=True):
            i = int(np.argmax(d < -self.tol))
            if d[i] < -self.tol and (worst is None or i < worst[0]):
                worst = (i, j, float(d[i]))
        if worst is not None:
            i, j, d_ij = worst
            x, y = samples[i]
            problems.append(
                f"robot penetrates {w.ids[j]!r} by {-d_ij:.4f} at ({x:.3f}, {y:.3f})"
                f" (tolerance {self.tolerance:g})"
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
        # the samples lie on the path's segments, so its points bound the box swept
        points = np.asarray(path, dtype=np.float64).reshape(-1, 2)
        lo = points.min(axis=0) + w.base_bounds[k, :2]
        hi = points.max(axis=0) + w.base_bounds[k, 2:]
        pen = w.border_penetration(lo, hi)
        if pen > self.tol:
            problems.append(f"{oid!r} penetrates the border by {pen:.4f}")
        r = np.asarray(robot, dtype=np.float64)
        others = [int(o) for o in w.near(lo, hi, 0.0) if o != k]
        robot_near = bool((r - w.radius <= hi).all() and (r + w.radius >= lo).all())
        if not others and not robot_near:
            return problems
        samples = densify(points, self.object_step)
        if robot_near:
            # the robot seen from the object's frame: d(R, B + t) = d(R - t, B)
            d_r = union_point_separations(r[None, :] - samples, w.radius, w.pads[k])[0]
            if d_r.min() < -self.tol:
                problems.append(f"{oid!r} penetrates the robot by {-d_r.min():.4f}")
        sets = [w.contact_set(k, j) for j in others]
        multi = [len(c.count) > 1 for c in sets]
        for j, d in zip(others, self._depths(samples, sets, multi, 0.0), strict=True):
            worst = int(np.argmin(d))
            if d[worst] < -self.tol:
                problems.append(
                    f"{oid!r} penetrates {w.ids[j]!r} by {-d[worst]:.4f} at "
                    f"offset ({samples[worst][0]:.3f}, {samples[worst][1]:.3f})"
                )
                break
        return problems

    def _depths(
        self, points: Array, unions: list[Padded], multi: list[bool], radius: float
    ) -> list[Array]:
        """d(disk of ``radius`` at each point, union) for each union, exact wherever it could
        be below -tol (elsewhere a bound that is not: the verdict is the same).

        Outside every piece, the distance to the union is the least distance to a piece;
        inside a single convex piece, that piece's depth: the per-piece distances settle
        both. Inside a union of several pieces, d is 1-Lipschitz along the path (the points
        are consecutive samples of one): within the tolerance's length of path from a point
        that was clear, d >= -tol, and the deepest piece's depth (a bound below the union's)
        is kept. Only the other points inside a union are asked the exact question.
        """
        if self.reference or not unions:
            return [union_point_separations(points, radius, u)[0] for u in unions]
        sizes = [len(u.count) for u in unions]
        first = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.intp)
        sd = point_signed_distances(points, concat(unions))
        low = np.minimum.reduceat(sd, first, axis=1) - radius
        along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
        out = []
        for col, (u, many) in enumerate(zip(unions, multi, strict=True)):
            d = low[:, col].copy()
            inside = np.zeros(0, dtype=np.intp)
            if many and (d < 0).any():
                clear_at = np.maximum.accumulate(np.where(d >= 0, along, -np.inf))
                inside = np.nonzero((d < 0) & (along - clear_at > self.tol))[0]
            if len(inside):
                d[inside] = union_point_separations(points[inside], radius, u)[0]
            out.append(d)
        return out
