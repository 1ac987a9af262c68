"""Hard tasks drawn in a world: a start and a goal the robot cannot join without pushing.

A benchmark world comes with one task, set by its authors; a planner tuned on it may do
well on that task only. ``hard_task`` draws others in the same world: the start and the
goal in different components of the robot's free space among all the objects (something
must move), but in one component of its free space among the immovables alone (the
immovables do not decide it). Whether a plan exists is not known: an object may be unable
to leave the way. Draws come from a seeded ``numpy.random.Generator``.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import shapely

#: points drawn per task before giving up (a world whose free space is one component)
MAX_DRAWS = 2000
#: quarter-circle segments of the robot disk's buffer
QUAD_SEGS = 16


def hard_task(doc: dict[str, Any], seed: int) -> dict[str, Any] | None:
    """A copy of scene document ``doc`` with a start and goal drawn as the module says, or
    None if ``MAX_DRAWS`` pairs of points give none."""
    rng = np.random.default_rng(seed)
    r = float(doc["robot"]["radius"])
    lo = np.asarray(doc["workspace"]["min"], dtype=np.float64)
    hi = np.asarray(doc["workspace"]["max"], dtype=np.float64)
    room = shapely.box(lo[0] + r, lo[1] + r, hi[0] - r, hi[1] - r)

    def free(objects: list[dict[str, Any]]) -> list[shapely.Geometry]:
        shapes = [shapely.Polygon(p) for o in objects for p in o["parts"]]
        space = room.difference(shapely.union_all(shapes).buffer(r, QUAD_SEGS)) if shapes else room
        return list(shapely.get_parts(space))

    every = free(doc["objects"])
    walls = free([o for o in doc["objects"] if o.get("movable", True) is False])
    anywhere = shapely.union_all(every)

    def parts_of(parts: list[shapely.Geometry], p: shapely.Point) -> list[int]:
        return [k for k, g in enumerate(parts) if g.contains(p)]

    for _ in range(MAX_DRAWS):
        ends: list[shapely.Point] = []
        while len(ends) < 2:
            x, y = rng.uniform(lo, hi)
            p = shapely.Point(x, y)
            if anywhere.contains(p):
                ends.append(p)
        a, b = ends
        if parts_of(every, a) == parts_of(every, b) or parts_of(walls, a) != parts_of(walls, b):
            continue
        out = copy.deepcopy(doc)
        out["robot"]["start"] = [a.x, a.y]
        out["robot"]["goal"] = [b.x, b.y]
        out["name"] = f"{doc['name']}-task{seed}"
        return out
    return None
