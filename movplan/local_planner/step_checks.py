"""Step checks: may object b step from one offset to another, and what must give way."""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..geometry import (
    Array,
    Padded,
    PieceLists,
    point_depths,
    point_signed_distances,
    refine_unions,
    translate,
    union_point_distances,
)
from ..geometry.sweep import swept_depths
from ..world import World
from .context import ROUNDING

#: up to this many open steps of one object are swept on plain floats, more in one batch
PLAIN_SWEEPS = 4


class StepChecks(NamedTuple):
    """The answer for each step checked, in order."""

    #: why the step may not be taken: "" when it may, else ``blocked_by_border``,
    #: ``blocked_by_robot`` or ``blocked_by:<id>``
    whys: list[str]
    #: the movable objects the step would penetrate within the tolerance (they must give way)
    hits: list[list[int]]


def step_checks(
    world: World,
    b: int,
    heres: Array,
    news: Array,
    chain: tuple[int, ...],
    robot: Array,
    tol: float,
) -> StepChecks:
    """For each step of object ``b`` from offset ``heres[i]`` to ``news[i]``: why it may not
    be taken ("" if it may), and the movable objects ``b`` would then penetrate (within the
    tolerance), which must give way. All steps are checked at once, each against the
    objects its box reaches; the other objects stand where they are.

    A step is one ``shove_step`` (at most the tolerance), so from a shape ``b`` is clear of
    or only touching at ``heres[i]`` it gets at most that deep: only contacts ``b`` is
    already inside need the exact depth of a union.
    """
    n = len(news)
    return check_steps(
        world, b, np.vstack([heres, news]), np.arange(n), np.arange(n, 2 * n), chain, robot, tol
    )


def check_steps(
    world: World,
    b: int,
    pts: Array,
    frm: NDArray[np.intp],
    to: NDArray[np.intp],
    chain: tuple[int, ...],
    robot: Array,
    tol: float,
) -> StepChecks:
    """``step_checks`` of the steps from ``pts[frm[i]]`` to ``pts[to[i]]``: positions that
    several steps share are asked about once."""
    # a step of exactly the tolerance from a touching contact lands at depth tol up to
    # rounding, so the bar gets a rounding allowance
    tol = tol + ROUNDING
    news = pts[to]
    olds = pts[frm]
    h_count = len(news)
    whys = [""] * h_count
    hits: list[list[int]] = [[] for _ in range(h_count)]
    # every object the box of all the steps' sweeps reaches: a penetration (d < 0) needs
    # the boxes to meet, so the distances themselves tell which of them each step reaches
    base = world.base_bounds[b]
    lo = base[:2] + np.minimum(news.min(axis=0), olds.min(axis=0))
    hi = base[2:] + np.maximum(news.max(axis=0), olds.max(axis=0))
    blocked_border: list[bool] | None = None
    if not (lo >= world.ws_min).all() or not (hi <= world.ws_max).all():
        past = np.maximum(world.ws_min - (base[:2] + news), base[2:] + news - world.ws_max)
        blocked_border = (past.max(axis=1) > tol).tolist()
    bounds = world.bounds()
    reach = (
        (bounds[:, 0] <= hi[0])
        & (bounds[:, 2] >= lo[0])
        & (bounds[:, 1] <= hi[1])
        & (bounds[:, 3] >= lo[1])
    )
    reach[b] = False
    if chain:
        reach[chain[-1]] = False
    near = np.nonzero(reach)[0]
    # the robot (when its box meets theirs) and the objects in reach, at each step's start
    # and end
    rx, ry = robot.tolist()
    r = world.radius
    with_robot = rx - r <= hi[0] and rx + r >= lo[0] and ry - r <= hi[1] and ry + r >= lo[1]
    robot_d = np.full(h_count, np.inf)
    lengths = np.hypot(*(news - olds).T)
    robot_swept = [False] * h_count
    if with_robot:
        robot_set = translate(world.robot_set(b), robot)
        sd_r = point_signed_distances(pts, robot_set).min(axis=1) - r
        robot_d = sd_r[to]
        was_in = np.nonzero(sd_r[frm] < 0)[0]
        if len(was_in) and world.multi_part[b]:
            robot_d[was_in] = union_point_distances(
                robot - news[was_in], r, world.pads[b], refine_above=-tol, decide_at=-tol
            )[:, 0]
        robot_swept = _sweeps_past(
            olds,
            news,
            sd_r[frm],
            robot_d,
            lengths,
            lambda: robot_set,
            r,
            tol,
            bool(world.multi_part[b]),
            lists=lambda: (world.robot_lists(b), float(robot[0]), float(robot[1])),
        )
    if len(near):
        pieces, first = world.contact_sets(b, tuple(near.tolist()))
        # objects are asked only whether and how deep b is inside: the depth kernel
        sd = point_depths(pts, pieces)
        lowest = np.minimum.reduceat(sd, first, axis=1)
        start, d = lowest[frm], lowest[to]
        # a union in an object's column when either has parts
        multi = world.multi_part[b] | world.multi_part[near]
        # the exact depth of a union only where b started inside it and its deepest piece
        # leaves the answer open: from outside, one step cannot go deeper than tol
        rows, cols = np.nonzero((start < 0) & multi[None, :] & (d < 0) & (d > -tol))
        if len(rows):
            refine_unions(news, 0.0, pieces, first, sd[to], d, rows, cols, -tol)
    else:
        d = np.zeros((h_count, 0))
    contact = d < 0
    gives = world.movable[near]
    for c in chain:
        gives = gives & (near != c)
    # a contact deeper than tol, or with what cannot give way, blocks the step; and so does
    # a step that sweeps deeper on its way than the tolerance (or into what cannot give
    # way), whatever its ends
    hard = contact & ((d < -tol) | ~gives[None, :])
    if len(near):
        # which steps each object's bound leaves open, all objects at once; only those
        # objects are swept
        allowed = np.where(gives, tol, ROUNDING)
        open_ = _open(start, d, lengths[:, None], allowed[None, :], multi[None, :], hard)
        for c in np.nonzero(open_.any(axis=0))[0].tolist():
            o = int(near[c])
            idx = np.nonzero(open_[:, c])[0].tolist()
            swept = _sweep_open(
                olds,
                news,
                idx,
                partial(world.contact_set, b, o),
                0.0,
                float(allowed[c]),
                partial(world.contact_lists, b, o),
            )
            hard[idx, c] |= swept
    blocked_robot = [
        bool(x < -tol) or s for x, s in zip(robot_d.tolist(), robot_swept, strict=True)
    ]
    # the decisions on plain values, a few per step
    objs = near.tolist()
    first_hard = [-1] * h_count
    if objs:
        first_hard = np.where(hard.any(axis=1), np.argmax(hard, axis=1), -1).tolist()
    touching = contact.tolist()
    for h in range(h_count):
        if blocked_border is not None and blocked_border[h]:
            whys[h] = "blocked_by_border"
        elif blocked_robot[h]:
            whys[h] = "blocked_by_robot"
        elif first_hard[h] >= 0:
            whys[h] = f"blocked_by:{world.ids[objs[first_hard[h]]]}"
        elif any(touching[h]):
            hits[h] = [o for o, t in zip(objs, touching[h], strict=True) if t]
    return StepChecks(whys, hits)


def _sweeps_past(
    olds: Array,
    news: Array,
    start: Array,
    end: Array,
    lengths: Array,
    pieces: Callable[[], Padded],
    radius: float,
    allowed: float,
    multi: bool,
    lists: Callable[[], tuple[PieceLists, float, float]] | None = None,
) -> list[bool]:
    """For each step, whether its sweep penetrates the union of ``pieces`` deeper than
    ``allowed`` (or than the step's start, if that was deeper: a step may always get out).
    ``start`` and ``end`` are the signed distances at the ends (``_open``)."""
    out = [False] * len(olds)
    idx = np.nonzero(_open(start, end, lengths, allowed, multi))[0].tolist()
    for h, e in zip(idx, _sweep_open(olds, news, idx, pieces, radius, allowed, lists), strict=True):
        out[h] = e
    return out


def _open(
    start: Array,
    end: Array,
    lengths: Array,
    allowed: Array | float,
    multi: NDArray[np.bool_] | bool,
    skip: NDArray[np.bool_] | None = None,
) -> NDArray[np.bool_]:
    """Which steps' sweeps the ends' distances leave open (any shape that broadcasts: the
    steps of one object, or of all of them at once), except those in ``skip``.

    ``start`` and ``end`` are the signed distances at the ends, each no larger than the true
    one except inside a union of several pieces: d is 1-Lipschitz, so no point of a step of
    length l is deeper than (-start - end + l) / 2, and only the steps that bound leaves
    open (or that touch a union) need the sweep."""
    bound = (-start - end + lengths) / 2
    floor = np.maximum(allowed, -start)
    open_: NDArray[np.bool_] = bound > floor
    open_ |= multi & ((start < 0) | (end < 0))
    if skip is not None:
        open_ &= ~skip
    return open_


def _sweep_open(
    olds: Array,
    news: Array,
    idx: list[int],
    pieces: Callable[[], Padded],
    radius: float,
    allowed: float,
    lists: Callable[[], tuple[PieceLists, float, float]] | None,
) -> list[bool]:
    """Whether the sweep of each step ``idx`` goes deeper than ``allowed`` (or its start):
    a few on plain floats (``PieceLists.sweep_exceeds``, from ``lists``: the pieces, and
    where they stand), the rest all at once (``geometry.sweep``). ``pieces`` are asked for
    only when needed."""
    out: dict[int, bool] = {}
    left = idx
    if lists is not None and 0 < len(idx) <= PLAIN_SWEEPS:
        got, sx, sy = lists()
        left = []
        for h in idx:
            e = got.sweep_exceeds(
                tuple(olds[h].tolist()),
                tuple(news[h].tolist()),
                (sx, sy),
                radius,
                allowed,
                may_start_deeper=True,
            )
            if e is None:
                left.append(h)
            else:
                out[h] = e
    if left:
        exceeds, _ = swept_depths(
            olds[left],
            news[left],
            pieces(),
            radius,
            np.full(len(left), allowed),
            may_start_deeper=True,
        )
        for h, e in zip(left, exceeds.tolist(), strict=True):
            out[h] = bool(e)
    return [out[h] for h in idx]
