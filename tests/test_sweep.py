"""Continuous motion against shapely: a segment's deepest penetration into a convex piece
(exact), and a disk swept into a union (decided against the tolerance, with a proven bound)."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from movplan.geometry import pad, union_point_separations
from movplan.geometry.sweep import segment_signed_distances, swept_union_depth

from .conftest import convex_polygons

points = st.tuples(st.floats(-2.0, 8.0), st.floats(-2.0, 8.0))


def _samples(p: np.ndarray, q: np.ndarray, n: int = 4001) -> np.ndarray:
    return p + np.linspace(0.0, 1.0, n)[:, None] * (q - p)


@settings(max_examples=300, deadline=None)
@given(convex_polygons(), points, points)
def test_segment_distance_to_a_convex_piece(poly: np.ndarray, a: tuple, b: tuple) -> None:
    p, q = np.array(a), np.array(b)
    got = float(segment_signed_distances(p[None], q[None], pad([poly]))[0, 0])
    shape, line = shapely.Polygon(poly), shapely.LineString([a, b]) if a != b else shapely.Point(a)
    if not shape.intersects(line):
        assert abs(got - shape.distance(line)) <= 1e-9
        return
    pts = _samples(p, q)
    depths = np.array([shape.exterior.distance(shapely.Point(x)) for x in pts[::40]])
    inside = np.array([shape.covers(shapely.Point(x)) for x in pts[::40]])
    sampled = float(np.where(inside, depths, 0.0).max())
    spacing = float(np.hypot(*(q - p))) / 100
    assert got <= 1e-9
    # the exact deepest point is at least as deep as any sample, and within half a spacing
    assert sampled - 1e-9 <= -got <= sampled + spacing / 2 + 1e-9


@settings(max_examples=120, deadline=None)
@given(
    st.lists(convex_polygons(center=2.0, size=1.5), min_size=2, max_size=3),
    points,
    points,
    st.sampled_from([0.0, 0.3]),
    st.sampled_from([0.01, 0.2]),
)
def test_swept_union_depth_decides_the_tolerance(
    parts: list, a: tuple, b: tuple, radius: float, tol: float
) -> None:
    """Against the union's exact depth at 4,001 points along the segment: a reported excess
    is reached; a reported pass bounds every sample."""
    p, q = np.array(a), np.array(b)
    pieces = pad(parts)
    depth, _where = swept_union_depth(p, q, pieces, radius, tol)
    pts = _samples(p, q)
    sampled = -union_point_separations(pts, radius, pieces)[0]
    spacing = float(np.hypot(*(q - p))) / 4000
    if depth > tol:
        assert depth <= sampled.max() + spacing / 2 + 1e-7
    else:
        assert sampled.max() <= depth + 1e-9
        assert sampled.max() <= tol + 1e-9


@settings(max_examples=300, deadline=None)
@given(
    st.lists(convex_polygons(), min_size=1, max_size=3),
    st.lists(st.tuples(points, points), min_size=1, max_size=4),
    st.sampled_from([0.0, 0.4]),
    st.floats(-0.2, 0.5),
)
def test_the_penetration_decision_is_the_exact_depth_compared(
    polys: list, segments: list, radius: float, lim: float
) -> None:
    """``segments_penetrate`` (a decision without the depth) against the exact depth of
    ``segment_signed_distances``, away from the bar itself."""
    from movplan.geometry.sweep import segments_penetrate

    p = np.array([a for a, _ in segments])
    q = np.array([b for _, b in segments])
    pieces = pad(polys)
    depth = radius - segment_signed_distances(p, q, pieces)
    hit = segments_penetrate(p, q, pieces, radius, np.full(len(p), lim))
    clear_of_bar = np.abs(depth - lim) > 1e-9
    assert (hit == (depth > lim))[clear_of_bar].all()


@settings(max_examples=100, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.floats(-1.5, 1.5), st.floats(-1.5, 1.5), st.floats(-0.3, 0.3), st.floats(-0.3, 0.3)
        ),
        min_size=2,
        max_size=6,
    ),
    st.floats(0.0, 0.5),
)
def test_a_batch_decides_each_sweep_as_it_would_alone(
    segs: list[tuple[float, float, float, float]], radius: float
) -> None:
    """Held to their starts' depths, sweeps that start inside and move along are decided the
    same in any batch: a start is never judged deeper than itself by rounding."""
    from movplan.geometry import pad
    from movplan.geometry.sweep import swept_depths

    square = pad([np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])])
    p = np.array([[x, y] for x, y, _, _ in segs])
    q = p + np.array([[dx, dy] for _, _, dx, dy in segs])
    floor = np.full(len(p), 0.05)
    both, _ = swept_depths(p, q, square, radius, floor, may_start_deeper=True)
    for i in range(len(p)):
        alone, _ = swept_depths(
            p[i : i + 1], q[i : i + 1], square, radius, floor[i : i + 1], may_start_deeper=True
        )
        assert bool(alone[0]) == bool(both[i])


def test_a_sweep_out_of_its_start_depth_is_the_same_alone_and_in_a_batch() -> None:
    """Found by hypothesis in shove_aside's checks: the robot's contact set with a triangle,
    two steps of a run moving out of an overlap deeper than the tolerance. Alone, the first
    step was judged to exceed its own start's depth; in the batch, not (rounding)."""
    from movplan.geometry import pad
    from movplan.geometry.sweep import swept_depths

    piece = pad([np.array([[0.72593, -0.21304], [0.0, -0.191653], [0.0, -1.191653]])])
    p = np.array([[0.125, -0.2138], [0.2730644455180105, -0.19970957268819997]])
    q = np.array(
        [[0.2730644455180105, -0.19970957268819997], [0.421128891036021, -0.18561914537639995]]
    )
    floor = np.full(2, 0.300000001)
    both, _ = swept_depths(p, q, piece, 0.3, floor, may_start_deeper=True)
    alone = [
        bool(
            swept_depths(p[i : i + 1], q[i : i + 1], piece, 0.3, floor[:1], may_start_deeper=True)[
                0
            ][0]
        )
        for i in range(2)
    ]
    assert alone == both.tolist()
    # both steps leave the overlap: neither goes deeper than where it starts
    assert both.tolist() == [False, False]
