"""The local planner L of Section 3.2: ``slide`` and recursive ``shove_aside``.

``slide`` hill-climbs the robot toward a subgoal without moving anything. When it is stuck,
the fictitious rectangle W enclosing the straight sweep from the robot to the subgoal is built
and every object with d(B, W) <= 0 is shoved along the gradient of d(B, W). An object that
runs into another while moving makes the other one move (the recursion, with W replaced by
the pushing object) before it may continue. Contact is modelled the paper's way: an object may
penetrate another by at most ``contact_tolerance`` (one ``shove_step``) before the penetrated
one must move.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import partial

import numpy as np
from numpy.typing import NDArray

from .events import ObjectMoved, ShoveAsideCall, Sink, SlideProgress
from .geometry import (
    Array,
    Padded,
    PieceLists,
    minkowski_pieces,
    pad,
    point_depths,
    point_signed_distances,
    refine_unions,
    translate,
    union_point_distances,
    union_point_separations,
)
from .params import PlanParams
from .world import World

#: hill-climbing headings tried by slide, in radians off the straight line to the subgoal;
#: kept under 90 degrees so every accepted step strictly shortens the distance to the goal
#: shove_aside's headings off the gradient of d(B, W); the first ``shove_headings`` are tried
SHOVE_ANGLES = tuple(math.radians(a) for a in (0, 30, -30, 60, -60, 90, -90))

#: rotations by SHOVE_ANGLES: ``_TURNS @ g`` is every heading off direction g
_TURNS = np.array([[[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]] for a in SHOVE_ANGLES])

SLIDE_ANGLES = tuple(math.radians(a) for a in (0, 15, -15, 30, -30, 45, -45, 60, -60, 75, -75))


@dataclass
class _Runs:
    """How many steps slide and shove_aside check in one call: ``low`` at first, doubling
    while they all stand, up to ``high``. It only saves numpy calls: the steps taken are the
    ones single steps would take (``one_step_per_call`` is the reference)."""

    low: int = 4
    high: int = 64


RUNS = _Runs()


@contextmanager
def one_step_per_call() -> Iterator[None]:
    """Check each step of slide and shove_aside in a call of its own: the plain loop the
    batched runs are tested against (same events) and measured against (``movplan bench``)."""
    saved = (RUNS.low, RUNS.high)
    RUNS.low = RUNS.high = 1
    try:
        yield
    finally:
        RUNS.low, RUNS.high = saved


@dataclass(frozen=True, slots=True)
class Motion:
    """One piece of the executed plan: the robot along ``path`` (positions), or object ``id``
    along ``path`` (offsets from its scene position)."""

    kind: str  # "robot" or "object"
    path: tuple[tuple[float, float], ...]
    id: str | None = None
    weight: float = 0.0

    @property
    def length(self) -> float:
        # most paths are a few points long: plain floats beat building an array
        p = self.path
        return math.fsum(map(math.dist, p[:-1], p[1:]))


@dataclass
class Context:
    """What one local move shares across its calls: parameters, sink, clock and counters."""

    params: PlanParams
    sink: Sink
    capacity: float
    step: int = 0
    shove_calls: int = 0
    max_depth: int = 0
    motions: list[Motion] = field(default_factory=list)

    def tick(self) -> int:
        self.step += 1
        return self.step


def _pts(points: Array | list[Array]) -> tuple[tuple[float, float], ...]:
    """Positions as the plain tuples events carry."""
    return tuple((x, y) for x, y in np.asarray(points, dtype=np.float64).tolist())


def sweep_rectangle(start: Array, goal: Array, radius: float) -> Array:
    """W: the rectangle enclosing the disk swept straight from ``start`` to ``goal``."""
    d = goal - start
    n = float(np.hypot(*d))
    u = d / n if n > 0 else np.array([1.0, 0.0])
    v = np.array([-u[1], u[0]])
    a = start - radius * u
    b = goal + radius * u
    return np.array([a - radius * v, b - radius * v, b + radius * v, a + radius * v])


def slide(world: World, pos: Array, goal: Array, ctx: Context) -> tuple[list[Array], bool]:
    """Hill-climb toward ``goal`` in steps of ``params.step`` without moving any object.

    A step is admissible when it makes no penetration deeper than it is (and none deeper than
    the tolerance), keeps the robot inside the border and brings it closer to the goal. Each
    step goes straight at the goal when it can, else along the first admissible heading of
    ``SLIDE_ANGLES``. Returns the path and whether the goal was reached.
    """
    prm = ctx.params
    path = [pos.copy()]
    cur = pos.copy()
    tol = prm.contact_tolerance
    # every accepted step shortens the distance to the goal, so the robot stays in this disk
    span = float(np.hypot(*(goal - pos)))
    near = world.near(goal - span, goal + span, world.radius + prm.step)
    dist_fn = world.robot_distance_fn(near)
    multi = world.multi_part[near].tolist()
    d_cur: list[float] = dist_fn(cur[None, :], -np.inf)[0].tolist()
    reached = False
    steps = 0
    run = RUNS.low
    choice = 0  # the heading the last step took
    n_first = len(SLIDE_ANGLES)
    while steps < prm.max_slide_steps:
        # guess that the next steps take the same heading as the last, and check them all
        # in one call: at each guessed position the headings before it (which must all
        # fail), it, and at the first position every heading. The steps kept are those
        # single steps take: the guess only decides how many are checked at once.
        rows, starts = _slide_candidates(
            cur, goal, prm.step, choice, min(run, prm.max_slide_steps - steps)
        )
        if not len(starts):
            reached = True
            break
        # the deepest part of each object first: a union's exact depth only where a
        # candidate is otherwise admissible and inside a multi-part object
        d_all = dist_fn(rows, 0.0).tolist()
        ok_rows = (
            (world.robot_border_penetration(rows) <= 1e-12)
            & (
                np.hypot(*(goal - rows).T)
                < np.repeat(starts, [n_first] + [choice + 1] * (len(starts) - 1)) - 1e-12
            )
        ).tolist()
        taken = 0
        blocked = False
        # the decisions themselves on plain floats: a few numbers per candidate
        for i in range(len(starts)):
            floor = [max(min(x, 0.0), -tol) - 1e-12 for x in d_cur]
            lo = 0 if i == 0 else n_first + (i - 1) * (choice + 1)
            hi = n_first if i == 0 else lo + choice + 1
            k = -1
            for row in range(lo, hi):
                if not ok_rows[row] or any(x < f for x, f in zip(d_all[row], floor, strict=True)):
                    continue
                if any(m and x < 0 for m, x in zip(multi, d_all[row], strict=True)):
                    d_all[row] = dist_fn(rows[row][None, :], -np.inf)[0].tolist()
                    if any(x < f for x, f in zip(d_all[row], floor, strict=True)):
                        continue
                k = row - lo
                break
            if k < 0:
                # none of the headings checked here: blocked if they were all of them
                blocked = hi - lo == n_first
                break
            cur, d_cur = rows[lo + k].copy(), d_all[lo + k]
            path.append(cur)
            taken += 1
            if k != choice:
                choice = k
                break
        steps += taken
        if blocked:
            break
        run = min(2 * run, RUNS.high) if taken == len(starts) else RUNS.low
    ctx.sink.emit(SlideProgress(ctx.tick(), _pts(path), len(path) - 1, reached))
    return path, reached


def _slide_candidates(
    cur: Array, goal: Array, step: float, choice: int, count: int
) -> tuple[Array, Array]:
    """slide's candidate steps along a guessed path: from ``cur`` every heading, then from
    each position the guess (heading ``choice`` every time) reaches, headings 0..choice.
    Returns the candidates (every heading of the first position, then ``choice + 1`` per
    position) and each position's distance to the goal; the positions stop at the goal."""
    x, y = float(cur[0]), float(cur[1])
    gx, gy = float(goal[0]), float(goal[1])
    rows: list[tuple[float, float]] = []
    starts: list[float] = []
    for i in range(count):
        dx, dy = gx - x, gy - y
        dist = float(np.hypot(dx, dy))
        if dist <= 1e-9:
            break
        length = min(step, dist)
        heading = math.atan2(dy, dx)
        n = len(SLIDE_ANGLES) if i == 0 else choice + 1
        for a in SLIDE_ANGLES[:n]:
            if a == 0.0 and length == dist:
                rows.append((gx, gy))
            else:
                rows.append(
                    (x + length * math.cos(heading + a), y + length * math.sin(heading + a))
                )
        starts.append(dist)
        x, y = rows[len(rows) - n + choice]
    return (
        np.array(rows, dtype=np.float64).reshape(-1, 2),
        np.array(starts),
    )


@dataclass
class Pusher:
    """W of one shove_aside call: the sweep rectangle (``obj`` None) or the object pushing.

    d(B, W) for a target B is the signed distance of B's offset to the pieces of their
    collision set, which W's standing still during the call lets us build once per target.
    """

    shape: Padded
    obj: int | None = None
    _pieces: dict[int, Padded] = field(default_factory=dict)
    _lists: dict[int, PieceLists] = field(default_factory=dict)

    def pieces(self, world: World, b: int) -> Padded:
        if self.obj is not None:
            return world.contact_set(b, self.obj)
        got = self._pieces.get(b)
        if got is None:
            got = self._pieces[b] = minkowski_pieces(world.pads[b], self.shape)
        return got

    def lists(self, world: World, b: int) -> tuple[PieceLists, float, float]:
        """``pieces`` for one-point questions (``World.contact_lists``)."""
        if self.obj is not None:
            return world.contact_lists(b, self.obj)
        got = self._lists.get(b)
        if got is None:
            got = self._lists[b] = PieceLists.minkowski(world.pads[b], self.shape)
        return got, 0.0, 0.0

    def overlap(self, world: World, b: int) -> float:
        """Where b stands, < 0 iff it meets W's interior, 0 when they touch (as
        ``PieceLists.depth``: only the sign is a distance's)."""
        return _depth(world, b, self.lists(world, b))

    def separation(self, world: World, b: int, at: Array | None = None) -> tuple[float, Array]:
        """d(B, W) with b where it stands (or at offset ``at``), and the direction that
        increases it fastest."""
        lists, sx, sy = self.lists(world, b)
        point = world.offsets[b] if at is None else at
        px, py = point.tolist()
        got = lists.separation(px - sx, py - sy, 1.0 + max(abs(px), abs(py)))
        if got is None:
            d, g = union_point_separations(point[None, :], 0.0, self.pieces(world, b))
            return float(d[0]), g[0]
        return got[0], np.array(got[1:])


def _depth(world: World, b: int, query: tuple[PieceLists, float, float]) -> float:
    """``PieceLists.depth`` of b's offset in a set (pieces, shift)."""
    lists, sx, sy = query
    px, py = world.offsets[b].tolist()
    return lists.depth(px - sx, py - sy)


#: floating-point allowance on the contact tolerance (the checkers allow 1e-7)
_ROUNDING = 1e-9


def shove_aside(
    world: World,
    pusher: Pusher,
    targets: list[int],
    depth: int,
    chain: tuple[int, ...],
    chain_weight: float,
    robot: Array,
    ctx: Context,
) -> bool:
    """Shove each target away from W until d(B, W) > 0; recurse on collisions.

    ``chain`` holds the objects being moved further up the recursion (with their weights in
    ``chain_weight``): they cannot give way, and their weight counts against the robot's push
    capacity. Every target overlaps W (d(B, W) <= 0) when the call starts; one that an
    earlier target's shove moves out of W is skipped. Returns whether every target was
    separated from W.
    """
    prm = ctx.params
    tol = prm.contact_tolerance
    all_clear = True
    from_object = world.ids[chain[-1]] if chain else None
    ctx.max_depth = max(ctx.max_depth, depth)
    w_pts = _pts(pusher.shape.start[0, : pusher.shape.count[0]])
    standing = world.offsets[targets]
    for i, b in enumerate(targets):
        if i and (world.offsets[b] != standing[i]).any() and pusher.overlap(world, b) > 0:
            continue
        ctx.shove_calls += 1
        outcome = "separated"
        if not world.movable[b]:
            outcome = "immovable"
        elif chain_weight + world.weight[b] > ctx.capacity:
            outcome = "over_capacity"
        elif depth >= prm.max_shove_depth:
            outcome = "too_deep"
        if outcome != "separated":
            ctx.sink.emit(
                ShoveAsideCall(
                    ctx.tick(),
                    depth,
                    world.ids[b],
                    from_object,
                    w_pts,
                    outcome,
                    # an immovable object adds no finite weight: it is simply refused
                    chain_weight + (float(world.weight[b]) if world.movable[b] else 0.0),
                )
            )
            all_clear = False
            continue
        piece = [world.offsets[b].copy()]
        weight_here = chain_weight + float(world.weight[b])
        headings = SHOVE_ANGLES[: prm.shove_headings]
        n_head = len(headings)
        steps = 0
        run = RUNS.low
        inside_w = False  # known to be in W's contact set without asking
        # d(B, W) and its gradient where b stands, None when b has moved since
        sep: tuple[float, Array] | None = pusher.separation(world, b)
        while True:
            if steps >= prm.max_shove_steps:
                outcome = "step_budget"
                break
            here = world.offsets[b].copy()
            if sep is None:
                sep = pusher.separation(world, b)
            sep_d, grad = sep
            if sep_d > 0:
                break
            dirs = _TURNS[:n_head] @ grad
            news = here + prm.shove_step * dirs
            # beyond the gradient step, a straight run of further gradient steps is
            # checked in the same call; it only saves calls, the steps are the same
            n_run = min(run, prm.max_shove_steps - steps)
            # summed step by step, as single steps would reach them
            run_pts = np.empty((n_run + 1, 2))
            run_pts[0] = here
            run_pts[1:] = prm.shove_step * dirs[0]
            np.cumsum(run_pts, axis=0, out=run_pts)
            path = run_pts[1:]
            # the gradient step and its run first: the other headings only when it is blocked
            # (each position's distances are computed once: a run's steps share their ends)
            whys, hits = _steps(
                world,
                b,
                run_pts,
                np.arange(n_run),
                np.arange(1, n_run + 1),
                chain,
                robot,
                tol,
            )
            if whys[0] and n_head > 1:
                more = _steps(
                    world,
                    b,
                    np.vstack([here[None, :], news[1:]]),
                    np.zeros(n_head - 1, dtype=np.intp),
                    np.arange(1, n_head),
                    chain,
                    robot,
                    tol,
                )
                whys = [whys[0], *more[0], *whys[1:]]
                hits = [hits[0], *more[1], *hits[1:]]
            else:
                whys = [whys[0], *[""] * (n_head - 1), *whys[1:]]
                hits = [hits[0], *[[]] * (n_head - 1), *hits[1:]]
            chosen = None
            if not whys[0] and not hits[0]:
                taken, sep, contact = _run_length(
                    whys[len(news) :],
                    hits[len(news) :],
                    path,
                    grad,
                    partial(pusher.separation, world, b),
                )
                if not contact:
                    world.offsets[b] = path[taken - 1].copy()
                    piece.extend(p.copy() for p in path[:taken])
                    steps += taken
                    outcome = "separated"
                    run = min(2 * run, RUNS.high) if taken == n_run else RUNS.low
                    continue
                # the run ends in a contact: its last step is handled as a chosen one
                piece.extend(p.copy() for p in path[: taken - 1])
                steps += taken - 1
                run = RUNS.low
                chosen = (path[taken - 1], path[taken - 2], contact)
            steps += 1
            if chosen is None:
                h, why = _first_heading(
                    headings, whys, news, sep_d, partial(pusher.separation, world, b)
                )
                if h < 0:
                    outcome = why or outcome
                    break
                chosen = (news[h], here, hits[h])
                sep = None
            # prev: where b stood before this step, with d(B, W) <= 0 there (else it
            # would not have stepped)
            new, prev, colliders = chosen
            outcome = "separated"
            world.offsets[b] = new
            piece.append(new.copy())
            if colliders:
                # hand the contact on: the penetrated objects must move out of b's way first
                _flush(world, b, piece, ctx)
                piece = [new.copy()]
                before = world.offsets[colliders]
                shove_aside(
                    world,
                    Pusher(world.padded(b), b),
                    colliders,
                    depth + 1,
                    (*chain, b),
                    weight_here,
                    robot,
                    ctx,
                )
                # one that did not move is still penetrated as deep as the step check found
                still = [
                    c
                    for c, was in zip(colliders, before, strict=True)
                    if (world.offsets[c] == was).all()
                    or _depth(world, b, world.contact_lists(b, c)) < 0
                ]
                if still:
                    outcome = f"blocked_by:{world.ids[still[0]]}"
                    # step back out of the contact the others could not clear
                    world.offsets[b] = prev.copy()
                    piece.append(prev.copy())
                    inside_w = True
                    break
        _flush(world, b, piece, ctx)
        if inside_w or (sep[0] if sep is not None else pusher.overlap(world, b)) <= 0:
            all_clear = False
            if outcome == "separated":
                outcome = "not_separated"
        ctx.sink.emit(
            ShoveAsideCall(
                ctx.tick(), depth, world.ids[b], from_object, w_pts, outcome, weight_here
            )
        )
    return all_clear


def _first_heading(
    headings: tuple[float, ...],
    whys: list[str],
    news: Array,
    sep_d: float,
    separation: Callable[[Array], tuple[float, Array]],
) -> tuple[int, str]:
    """The first heading whose step may be taken and, off the gradient, still climbs
    d(B, W) from ``sep_d``: its index (-1 if none) and the last reason a heading was
    blocked ("" if none was). ``separation`` gives d(B, W) at an offset."""
    why = ""
    for h, a in enumerate(headings):
        if whys[h]:
            why = whys[h]
            continue
        if a != 0.0 and separation(news[h])[0] <= sep_d + 1e-12:
            continue
        return h, why
    return -1, why


def _run_length(
    whys: list[str],
    hits: list[list[int]],
    path: Array,
    grad: Array,
    separation: Callable[[Array], tuple[float, Array]],
) -> tuple[int, tuple[float, Array], list[int]]:
    """How many steps of a straight run stand, its first being free: each later one must be
    free of every contact too, and start where d(B, W) <= 0 still has the same gradient
    (to rounding). When the step after them goes into a contact (no block, the same
    gradient), it stands too, as the single step taken next would, and the objects it
    penetrates come back to hand the contact on. Also d(B, W) and its gradient where the
    run ends. ``whys`` and ``hits`` are the checks of the steps after the first, which ends
    at ``path[0]``; ``separation`` gives d(B, W) and its gradient at an offset, asked for
    in order and only as far as the answer needs."""
    n_free = 0
    while n_free < len(whys) and not whys[n_free] and not hits[n_free]:
        n_free += 1
    seps: list[tuple[float, Array]] = []

    def sep(i: int) -> tuple[float, Array]:
        while len(seps) <= i:
            seps.append(separation(path[len(seps)]))
        return seps[i]

    def same(i: int) -> bool:
        d, g = sep(i)
        return d <= 0 and bool(np.abs(g - grad).max() <= 1e-12)

    taken = 1
    while taken <= n_free and same(taken - 1):
        taken += 1
    if taken == n_free + 1 and n_free < len(whys) and not whys[n_free] and same(n_free):
        return taken + 1, sep(taken), hits[n_free]
    return taken, sep(taken - 1), []


def _step_checks(
    world: World,
    b: int,
    heres: Array,
    news: Array,
    chain: tuple[int, ...],
    robot: Array,
    tol: float,
) -> tuple[list[str], list[list[int]]]:
    """For each step of object ``b`` from offset ``heres[i]`` to ``news[i]``: why it may not
    be taken ("" if it may), and the movable objects ``b`` would then penetrate (within the
    tolerance), which must give way. All steps are checked at once, each against the
    objects its box reaches; the other objects stand where they are.

    A step is one ``shove_step`` (at most the tolerance), so from a shape ``b`` is clear of
    or only touching at ``heres[i]`` it gets at most that deep: only contacts ``b`` is
    already inside need the exact depth of a union.
    """
    n = len(news)
    return _steps(
        world, b, np.vstack([heres, news]), np.arange(n), np.arange(n, 2 * n), chain, robot, tol
    )


def _steps(
    world: World,
    b: int,
    pts: Array,
    frm: NDArray[np.intp],
    to: NDArray[np.intp],
    chain: tuple[int, ...],
    robot: Array,
    tol: float,
) -> tuple[list[str], list[list[int]]]:
    """``_step_checks`` of the steps from ``pts[frm[i]]`` to ``pts[to[i]]``: positions that
    several steps share are asked about once."""
    # a step of exactly the tolerance from a touching contact lands at depth tol up to
    # rounding, so the bar gets a rounding allowance
    tol = tol + _ROUNDING
    news = pts[to]
    h_count = len(news)
    whys = [""] * h_count
    hits: list[list[int]] = [[] for _ in range(h_count)]
    # every object the box of all the steps reaches: a penetration (d < 0) needs the boxes
    # to meet, so the distances themselves tell which of them each step reaches
    base = world.base_bounds[b]
    lo = base[:2] + news.min(axis=0)
    hi = base[2:] + news.max(axis=0)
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
    if with_robot:
        sd_r = point_signed_distances(pts, translate(world.robot_set(b), robot)).min(axis=1) - r
        robot_d = sd_r[to]
        was_in = np.nonzero(sd_r[frm] < 0)[0]
        if len(was_in) and world.multi_part[b]:
            robot_d[was_in] = union_point_distances(
                robot - news[was_in], r, world.pads[b], refine_above=-tol, decide_at=-tol
            )[:, 0]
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
    # a contact deeper than tol, or with what cannot give way, blocks the step
    hard = contact & ((d < -tol) | ~gives[None, :])
    blocked_robot = (robot_d < -tol).tolist()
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
    return whys, hits


def _flush(world: World, b: int, piece: list[Array], ctx: Context) -> None:
    if len(piece) < 2:
        return
    m = Motion("object", _pts(piece), world.ids[b], float(world.weight[b]))
    ctx.motions.append(m)
    ctx.sink.emit(ObjectMoved(ctx.tick(), m.id or "", m.path, m.length, m.weight))


@dataclass(frozen=True, slots=True)
class LocalResult:
    reached: bool
    outcome: str
    offsets: Array
    motions: tuple[Motion, ...]
    slide_steps: int
    shove_rounds: int

    @property
    def robot_length(self) -> float:
        return sum(m.length for m in self.motions if m.kind == "robot")

    @property
    def work(self) -> float:
        return sum(m.weight * m.length for m in self.motions if m.kind == "object")


def local_move(world: World, start: Array, goal: Array, ctx: Context) -> LocalResult:
    """L: move the robot from ``start`` to ``goal``, shoving objects aside as needed.

    Works on a copy of ``world``; the state reached is returned, the caller's is untouched.
    """
    prm = ctx.params
    w = world.copy()
    ctx.motions = []
    pos = np.asarray(start, dtype=np.float64)
    goal = np.asarray(goal, dtype=np.float64)
    steps = 0
    rounds = 0

    def run_slide(p: Array) -> tuple[Array, bool, int]:
        path, ok = slide(w, p, goal, ctx)
        if len(path) > 1:
            ctx.motions.append(Motion("robot", _pts(path)))
        return path[-1], ok, len(path) - 1

    pos, reached, n = run_slide(pos)
    steps += n
    outcome = "reached"
    while not reached:
        if rounds >= prm.max_shove_rounds:
            outcome = "shove_rounds_exhausted"
            break
        rounds += 1
        rect = sweep_rectangle(pos, goal, w.radius)
        pusher = Pusher(pad([rect]))
        lo, hi = rect.min(axis=0), rect.max(axis=0)
        targets = [int(i) for i in w.near(lo, hi, 0.0) if pusher.overlap(w, int(i)) <= 0]
        if not targets:
            outcome = "blocked_without_obstacle"
            break
        shove_aside(w, pusher, targets, 0, (), 0.0, pos, ctx)
        pos, reached, n = run_slide(pos)
        steps += n
        if not reached and n <= prm.min_advance_steps:
            outcome = "cannot_clear"
            break
    return LocalResult(
        reached, outcome if not reached else "reached", w.offsets, tuple(ctx.motions), steps, rounds
    )
