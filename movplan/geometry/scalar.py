"""One-point questions on plain floats: numpy's per-call cost dominates on a few small pieces."""

from __future__ import annotations

import math
from functools import partial
from typing import TypeAlias

from .padded import Padded
from .tolerances import EPS, NUDGE_INSIDE, START_SLACK


def _ring_angles(v: list[tuple[float, float]]) -> tuple[int, list[float]]:
    """``_lowest_first`` of one ring on plain floats."""
    y0 = min(p[1] for p in v)
    first = min((i for i, p in enumerate(v) if p[1] == y0), key=lambda i: v[i][0])
    n = len(v)
    angs = []
    for m in range(n):
        (xa, ya), (xb, yb) = v[(first + m) % n], v[(first + m + 1) % n]
        a = math.atan2(yb - ya, xb - xa) % (2 * math.pi)
        angs.append(0.0 if a >= 2 * math.pi else a)
    return first, angs


def _merge_rings(
    vb: list[tuple[float, float]], va: list[tuple[float, float]]
) -> list[tuple[float, float]]:
    """``minkowski_pieces`` of one pair of rings on plain floats: the same merge by angle
    (B's edges first among equal angles), the same sums of one vertex of each."""
    fb, ang_b = _ring_angles(vb)
    fa, ang_a = _ring_angles(va)
    cb, ca = len(vb), len(va)
    order = sorted(range(cb + ca), key=lambda t: ang_b[t] if t < cb else ang_a[t - cb])
    verts = []
    tb = ta = 0
    for t in order:
        xb, yb = vb[(fb + tb) % cb]
        xa, ya = va[(fa + ta) % ca]
        verts.append((xb + xa, yb + ya))
        if t < cb:
            tb += 1
        else:
            ta += 1
    return verts


#: one edge of a piece on plain floats: normal (x, y), offset, unit (x, y), along, length
_Edge: TypeAlias = tuple[float, float, float, float, float, float, float]


def _ring_edges(v: list[tuple[float, float]]) -> list[_Edge]:
    """A ring's edges as ``PieceLists`` keeps them: normal, offset, unit, along, length."""
    edges = []
    n = len(v)
    for j in range(n):
        (x0, y0), (x1, y1) = v[j], v[(j + 1) % n]
        ex, ey = x1 - x0, y1 - y0
        length = math.hypot(ex, ey)
        ux, uy = (ex / length, ey / length) if length > 0 else (ex, ey)
        nx, ny = uy, -ux
        edges.append((nx, ny, nx * x0 + ny * y0, ux, uy, ux * x0 + uy * y0, length))
    return edges


class PieceLists:
    """A padded set's real edges as plain floats, for one-point and one-segment questions:
    with a few pieces of a few edges, numpy's cost per call would be most of the time. The
    answers are those of ``point_signed_distances``, ``union_point_separations``,
    ``segments_penetrate`` and ``swept_depths``, to rounding; a point queried is taken
    relative to the pieces' frame (minus ``shift``)."""

    __slots__ = ("edges", "verts")
    edges: list[list[_Edge]]
    #: each piece's vertices, counter-clockwise, for the segment questions
    verts: list[list[tuple[float, float]]]

    def __init__(self, pd: Padded) -> None:
        cols = zip(
            pd.normal[..., 0].tolist(),
            pd.normal[..., 1].tolist(),
            pd.offset.tolist(),
            pd.unit[..., 0].tolist(),
            pd.unit[..., 1].tolist(),
            pd.along.tolist(),
            pd.length.tolist(),
            pd.count.tolist(),
            strict=True,
        )
        self.edges = [list(zip(*c[:7], strict=True))[: c[7]] for c in cols]
        self.verts = [
            [(x, y) for x, y in ring[:n]]
            for ring, n in zip(pd.start.tolist(), pd.count.tolist(), strict=True)
        ]

    @classmethod
    def minkowski(cls, pa: Padded, pb: Padded) -> PieceLists:
        """``PieceLists(minkowski_pieces(pa, pb))`` computed on plain floats, for the few
        small pieces one sweep rectangle W makes with one object."""
        out = cls.__new__(cls)
        out.edges, out.verts = [], []
        va_all, vb_all = pa.start.tolist(), pb.start.tolist()
        for ia, ca in enumerate(pa.count.tolist()):
            va = [(-x, -y) for x, y in va_all[ia][:ca]]
            for ib, cb in enumerate(pb.count.tolist()):
                vb = [(x, y) for x, y in vb_all[ib][:cb]]
                ring = _merge_rings(vb, va)
                out.edges.append(_ring_edges(ring))
                out.verts.append(ring)
        return out

    def signed_distances(self, qx: float, qy: float) -> list[float]:
        return [self._piece(edges, qx, qy)[0] for edges in self.edges]

    def depth(self, qx: float, qy: float) -> float:
        """The least piece distance where it is <= 0 (minus the deepest penetration, 0 for
        a touch); a positive number, not a distance, when the point is clear of them all:
        for the questions that only ask for the sign."""
        return min(
            max([nx * qx + ny * qy - off for nx, ny, off, _, _, _, _ in edges])
            for edges in self.edges
        )

    @staticmethod
    def _across(edges: list[_Edge], qx: float, qy: float) -> tuple[float, int]:
        """The largest distance across an edge (the signed distance when <= 0), and which
        (the first such)."""
        vals = [nx * qx + ny * qy - off for nx, ny, off, _, _, _, _ in edges]
        best = max(vals)
        return best, vals.index(best)

    @classmethod
    def _piece(cls, edges: list[_Edge], qx: float, qy: float) -> tuple[float, int, float, float]:
        """Signed distance to one piece, and its nearest edge with the point's frame there
        (across, and along past the segment's end)."""
        best, j_in = cls._across(edges, qx, qy)
        if best <= 0.0:
            return best, j_in, best, 0.0
        return cls._gap(edges, qx, qy)

    @staticmethod
    def _gap(edges: list[_Edge], qx: float, qy: float) -> tuple[float, int, float, float]:
        """``_piece`` of a point outside the piece: its distance to the nearest edge."""
        gap, j_out, s_out, e_out = math.inf, 0, 0.0, 0.0
        for j, (nx, ny, off, ux, uy, al, ln) in enumerate(edges):
            sv = nx * qx + ny * qy - off
            t = ux * qx + uy * qy - al
            ev = t - (0.0 if t < 0.0 else ln if t > ln else t)
            g = math.hypot(ev, sv)
            if g < gap:
                gap, j_out, s_out, e_out = g, j, sv, ev
        return gap, j_out, s_out, e_out

    def segment_within(self, k: int, px: float, py: float, qx: float, qy: float, c: float) -> bool:
        """``segments_penetrate`` of one segment ``p -> q`` and piece ``k`` (with
        ``c = radius - lim``): whether the segment's least signed distance to the piece is
        below ``c``, decided as it decides, to rounding. The edge lines bound the segment's
        parameter first; where ``c > 0`` their hits are settled by the exact distance, zero
        when the segment meets the piece."""
        edges = self.edges[k]
        dx, dy = qx - px, qy - py
        if not _crosses(edges, px, py, dx, dy, c):
            return False
        if c <= 0.0 or _crosses(edges, px, py, dx, dy, 0.0):
            return True
        # clear of the piece: its distance is a segment end's to the piece or a vertex's
        # to the segment
        gap = min(self._piece(edges, px, py)[0], self._piece(edges, qx, qy)[0])
        dd = dx * dx + dy * dy
        inv = 1.0 / dd if dd > 0.0 else 1.0
        for vx, vy in self.verts[k]:
            wx, wy = vx - px, vy - py
            t = (wx * dx + wy * dy) * inv
            t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
            g = math.hypot(wx - t * dx, wy - t * dy)
            if g < gap:
                gap = g
        return gap < c

    def sweep_exceeds(
        self,
        p: tuple[float, float],
        q: tuple[float, float],
        shift: tuple[float, float],
        radius: float,
        lim: float,
        may_start_deeper: bool,
    ) -> bool | None:
        """``swept_depths`` of one segment ``p -> q`` (where the pieces stand shifted by
        ``shift``): whether the sweep goes deeper than ``lim``, by the same proofs on plain
        floats, or None where only the bisection (``swept_union_depth``) or the union's
        enumeration can tell."""
        (px, py), (qx, qy), (sx, sy) = p, q, shift
        ax, ay, bx, by = px - sx, py - sy, qx - sx, qy - sy
        if len(self.edges) == 1:
            if may_start_deeper:
                start = radius - self._piece(self.edges[0], ax, ay)[0]
                lim = max(lim, start + START_SLACK * (1.0 + abs(start)))
            return self.segment_within(0, ax, ay, bx, by, radius - lim)
        # d and its way out at both ends (None: only inside, where the enumeration is
        # needed); outside, d is the least piece distance, and the Lipschitz bound may
        # settle it
        sep = self.separation if radius == 0.0 else partial(self.disk_separation, radius)
        sep_a = sep(ax, ay, 1.0 + max(abs(px), abs(py)))
        sep_b = sep(bx, by, 1.0 + max(abs(qx), abs(qy)))
        length = math.hypot(qx - px, qy - py)
        if sep_a is None or sep_b is None:
            return None
        da, db = -sep_a[0], -sep_b[0]
        if da <= 0 and db <= 0 and (da + db + length) / 2 <= lim:
            return False
        if may_start_deeper:
            lim = max(lim, da + START_SLACK * (1.0 + abs(da)))
        if max(da, db) > lim:
            return True
        if (da + db + length) / 2 <= lim:
            return False
        # a single piece deeper than lim: the union is at least as deep
        n = len(self.edges)
        if any(self.segment_within(k, ax, ay, bx, by, radius - lim) for k in range(n)):
            return True
        # the exits: where each end leaves the union; outside every piece between them,
        # no point is deeper than the ends
        ex, ey = (ax + da * sep_a[1], ay + da * sep_a[2]) if da > 0 else (ax, ay)
        fx, fy = (bx + db * sep_b[1], by + db * sep_b[2]) if db > 0 else (bx, by)
        scale = 1.0 + max(abs(px), abs(py), abs(qx), abs(qy))
        c = radius - (radius + 1e-12 * scale)
        if any(self.segment_within(k, ex, ey, fx, fy, c) for k in range(n)):
            return None
        return False

    def disk_separation(
        self, radius: float, qx: float, qy: float, scale: float
    ) -> tuple[float, float, float] | None:
        """``union_point_separations`` of a disk of ``radius`` centred at the point: d and
        the direction that increases it fastest, or None where only the union's enumeration
        can tell (the disk is in the union and the deepest piece's way out lands in another
        piece). ``scale`` as in ``separation``."""
        found = [self._piece(edges, qx, qy) for edges in self.edges]
        k = min(range(len(found)), key=lambda i: found[i][0])
        sd, j, sv, ev = found[k]
        nx, ny, _, ux, uy, _, _ = self.edges[k][j]
        if sd <= 0.0:
            ex, ey, dx, dy = qx - sd * nx, qy - sd * ny, nx, ny
        else:
            # as ``exits``: from the nearest point of the nearest edge toward the centre
            gx, gy = sv * nx + ev * ux, sv * ny + ev * uy
            gap = math.hypot(gx, gy)
            ex, ey = qx - gx, qy - gy
            dx, dy = (gx / gap, gy / gap) if gap > 1e-12 * scale else (nx, ny)
        d = sd - radius + 0.0
        if d <= 0.0 and len(self.edges) > 1:
            # as ``covered_exits``: the disk just out of piece k, or a little way on, in
            # another piece
            step = 1e-7 * scale
            cx, cy = ex + radius * dx, ey + radius * dy
            fx, fy = cx + step * dx, cy + step * dy
            for i, edges in enumerate(self.edges):
                if i == k:
                    continue
                if (
                    self._piece(edges, cx, cy)[0] - radius < -EPS * scale
                    or self._piece(edges, fx, fy)[0] - radius < -NUDGE_INSIDE * step
                ):
                    return None
        return d, dx, dy

    def separation(self, qx: float, qy: float, scale: float) -> tuple[float, float, float] | None:
        """d of the point to the union and the direction that increases it fastest, or
        None where only the union's enumeration can tell (the deepest piece's way out lands
        inside another piece). ``scale`` is 1 + the largest absolute coordinate of the
        point where it stands, which rounding is measured against."""
        across = [self._across(edges, qx, qy) for edges in self.edges]
        k = min(range(len(across)), key=lambda i: across[i][0])
        d, j = across[k]
        if d <= 0.0:
            # inside: the nearest edge of the deepest piece is the way out
            nx, ny = self.edges[k][j][:2]
            ex, ey = qx - d * nx, qy - d * ny
            # as covered_exits: the exit, or the outside just past it, in another piece;
            # the second asked only where the exit is within the nudge of that piece
            step = 1e-7 * scale
            px, py = ex + step * nx, ey + step * ny
            for i, edges in enumerate(self.edges):
                if i == k:
                    continue
                at = self._across(edges, ex, ey)[0]
                if at < -EPS * scale or (
                    at <= step and self._across(edges, px, py)[0] < -NUDGE_INSIDE * step
                ):
                    return None
            return d + 0.0, nx, ny
        # outside every piece: the nearest piece, the first of equals; a piece whose edge
        # line is already as far as the nearest so far cannot be nearer
        k, (d, j, sv, ev) = 0, (math.inf, 0, 0.0, 0.0)
        for i, edges in enumerate(self.edges):
            if across[i][0] >= d:
                continue
            got = self._gap(edges, qx, qy)
            if got[0] < d:
                k, (d, j, sv, ev) = i, got
        nx, ny, _, ux, uy, _, _ = self.edges[k][j]
        if d <= 1e-12 * scale:
            return d, nx, ny
        return d, (sv * nx + ev * ux) / d, (sv * ny + ev * uy) / d


def _crosses(edges: list[_Edge], px: float, py: float, dx: float, dy: float, c: float) -> bool:
    """Whether some point of the segment ``p + u (dx, dy)``, u in [0, 1], is within ``c``
    across every edge line (the interval ``segments_penetrate`` bounds), strictly inside
    the segment's parameter range."""
    lo, hi = -math.inf, math.inf
    for nx, ny, off, _, _, _, _ in edges:
        a = nx * px + ny * py - off
        b = nx * dx + ny * dy
        if b > 0.0:
            cut = (c - a) / b
            if cut < hi:
                hi = cut
        elif b < 0.0:
            cut = (c - a) / b
            if cut > lo:
                lo = cut
        elif a >= c:
            return False
    return max(lo, 0.0) < min(hi, 1.0)
