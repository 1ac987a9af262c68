"""Every numeric tolerance of the geometry kernel, named in one place."""

from __future__ import annotations

EPS = 1e-9


#: point_signed_distances takes hypot (slower per element, fewer calls) below this many
#: point-edge pairs
HYPOT_BELOW = 1024


#: a point nudged a little way (1e-7 of the scale) along an edge's normal is inside a piece
#: when deeper than this fraction of the nudge
NUDGE_INSIDE = 1e-3


#: a sweep held to its start's depth (``swept_depths(may_start_deeper=True)``) may reach that
#: depth again by this much: its deepest point is often the start itself, and whether the
#: start "exceeds" its own depth is then rounding, which differs with the batch's shape
START_SLACK = 1e-12
