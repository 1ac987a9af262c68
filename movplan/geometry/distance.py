"""The public generalized distance d(A, B) of any two shapes."""

from __future__ import annotations

import numpy as np

from .convex import unit
from .padded import pad
from .pairs import union_union_distance
from .shapes import Disk, Separation, Shape, as_parts
from .union import disk_union_distance


def generalized_distance(a: Shape, b: Shape) -> Separation:
    """The generalized distance d(A, B) and the direction A should move to increase it.

    >>> sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> generalized_distance(Disk((3.0, 0.5), 1.0), sq).distance
    1.0
    >>> round(generalized_distance(Disk((0.9, 0.5), 0.5), sq).distance, 6)
    -0.6
    """
    if isinstance(a, Disk) and isinstance(b, Disk):
        v = np.subtract(a.center, b.center)
        return Separation(float(np.hypot(*v)) - a.radius - b.radius, unit(v))
    if isinstance(b, Disk):
        s = generalized_distance(b, a)
        return Separation(s.distance, (-s.direction[0], -s.direction[1]))
    pb = pad(as_parts(b))
    if isinstance(a, Disk):
        return disk_union_distance(np.asarray(a.center, dtype=np.float64), a.radius, pb)
    return union_union_distance(pad(as_parts(a)), pb)
