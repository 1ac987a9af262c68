"""The generalized distance of Chen & Hwang (after Buckley 1985), exact.

``d(A, B)`` is the separation distance when A and B are disjoint and minus the length of the
shortest translation of A that separates them otherwise. Shapes are a ``Disk`` or a union of
convex polygons (a single ``(k, 2)`` array or a sequence of them), vertices counter-clockwise.

Every case reduces to one question: the set of translations ``t`` for which ``A + t`` collides
with ``B`` is ``C = U_ij (B_j (+) -A_i) (+) D_r`` (a union of convex polygons, rounded by ``r``
when A is a disk of radius r). ``d`` is then the signed distance from the origin to ``C``'s
boundary. For one convex piece that is closed form; for a union we take the deepest piece's
escape point, which is exact whenever it lies outside every other piece, and otherwise
enumerate the union's boundary candidates (edge feet, arc feet and piece-piece intersections),
which is exact in general. The largest pairwise depth alone is only a lower bound.

The package: ``distance`` (the public d(A, B)) first, then one module per concern:
``shapes``, ``convex``, ``padded`` (many polygons as arrays), ``points`` (batched point
queries), ``union`` (exact union depth), ``scalar`` (one-point fast paths on floats), ``pairs``
(polygon-polygon) and ``tolerances``.
"""

from .convex import ccw, convex_hull, minkowski_difference
from .distance import generalized_distance
from .padded import Padded, concat, minkowski_pieces, pad, pad_vertices, take, translate, unpad
from .pairs import (
    convex_pair_distances,
    disk_object_distances,
    padded_pair_distances,
    union_union_distance,
)
from .points import point_depths, point_signed_distances
from .scalar import PieceLists
from .shapes import Array, Disk, Separation, Shape, as_parts
from .tolerances import EPS, HYPOT_BELOW, NUDGE_INSIDE
from .union import (
    disk_union_distance,
    point_union_depths,
    refine_unions,
    union_depth,
    union_point_distances,
    union_point_separations,
)

__all__ = [
    "EPS",
    "HYPOT_BELOW",
    "NUDGE_INSIDE",
    "Array",
    "Disk",
    "Padded",
    "PieceLists",
    "Separation",
    "Shape",
    "as_parts",
    "ccw",
    "concat",
    "convex_hull",
    "convex_pair_distances",
    "disk_object_distances",
    "disk_union_distance",
    "generalized_distance",
    "minkowski_difference",
    "minkowski_pieces",
    "pad",
    "pad_vertices",
    "padded_pair_distances",
    "point_depths",
    "point_signed_distances",
    "point_union_depths",
    "refine_unions",
    "take",
    "translate",
    "union_depth",
    "union_point_distances",
    "union_point_separations",
    "union_union_distance",
    "unpad",
]
