"""shove_aside: move the objects in W's way out of it, recursively (W becomes the
pushing object)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from ..events import ObjectMoved, ShoveAsideCall, ShoveOutcome, blocked_by
from ..geometry import (
    Array,
    Padded,
    PieceLists,
    minkowski_pieces,
    union_point_separations,
)
from ..world import World
from .context import Context, Motion, as_points
from .step_checks import check_steps

#: shove_aside's headings off the gradient of d(B, W); the first ``shove_headings`` are tried
SHOVE_ANGLES = tuple(math.radians(a) for a in (0, 30, -30, 60, -60, 90, -90))


#: rotations by SHOVE_ANGLES: ``TURNS @ g`` is every heading off direction g
TURNS = np.array([[[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]] for a in SHOVE_ANGLES])


def sweep_rectangle(start: Array, goal: Array, radius: float) -> Array:
    """W: the rectangle enclosing the disk swept straight from ``start`` to ``goal``."""
    d = goal - start
    n = float(np.hypot(*d))
    u = d / n if n > 0 else np.array([1.0, 0.0])
    v = np.array([-u[1], u[0]])
    a = start - radius * u
    b = goal + radius * u
    return np.array([a - radius * v, b - radius * v, b + radius * v, a + radius * v])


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


@dataclass(frozen=True, slots=True)
class Chain:
    """Where in the recursion a shove_aside call is: its ``depth``, the ``objects`` being moved
    further up (they cannot give way) and their accumulated ``weight`` (what the robot's
    push capacity bounds)."""

    depth: int = 0
    objects: tuple[int, ...] = ()
    weight: float = 0.0

    def push(self, b: int, weight: float) -> Chain:
        """The chain one level down, with ``b`` pushing at accumulated ``weight``."""
        return Chain(self.depth + 1, (*self.objects, b), weight)


@dataclass(frozen=True, slots=True)
class Shoved:
    """How shoving one target ended."""

    #: the shove outcome as it travels (``blocked_by:<id>`` for a blocking object)
    outcome: str
    #: b is known to be still in W's contact set (it stepped back out of a contact)
    inside_w: bool
    #: d(B, W) and its gradient where b ended, when known without asking again
    separation: tuple[float, Array] | None


@dataclass(frozen=True, slots=True)
class Step:
    """One step b takes: to ``new`` from ``prev`` (where d(B, W) <= 0 still held), into
    contact with ``colliders``."""

    new: Array
    prev: Array
    colliders: list[int]


def shove_aside(
    world: World, pusher: Pusher, targets: list[int], chain: Chain, robot: Array, ctx: Context
) -> bool:
    """Shove each target away from W until d(B, W) > 0; recurse on collisions.

    Every target overlaps W (d(B, W) <= 0) when the call starts; one that an earlier
    target's shove moves out of W is skipped. Returns whether every target was separated
    from W.
    """
    all_clear = True
    from_object = world.ids[chain.objects[-1]] if chain.objects else None
    ctx.max_depth = max(ctx.max_depth, chain.depth)
    w_pts = as_points(pusher.shape.start[0, : pusher.shape.count[0]])
    standing = world.offsets[targets]
    for i, b in enumerate(targets):
        if i and (world.offsets[b] != standing[i]).any() and pusher.overlap(world, b) > 0:
            continue
        ctx.shove_calls += 1
        refused = _refusal(world, b, chain, ctx)
        if refused is not None:
            # an immovable object adds no finite weight: it is simply refused
            weight = chain.weight + (float(world.weight[b]) if world.movable[b] else 0.0)
            ctx.sink.emit(
                ShoveAsideCall(
                    ctx.tick(), chain.depth, world.ids[b], from_object, w_pts, refused, weight
                )
            )
            all_clear = False
            continue
        weight_here = chain.weight + float(world.weight[b])
        done = _shove_one(world, pusher, b, chain.push(b, weight_here), robot, ctx)
        outcome = done.outcome
        sep = done.separation
        if done.inside_w or (sep[0] if sep is not None else pusher.overlap(world, b)) <= 0:
            all_clear = False
            if outcome == "separated":
                outcome = "not_separated"
        ctx.sink.emit(
            ShoveAsideCall(
                ctx.tick(), chain.depth, world.ids[b], from_object, w_pts, outcome, weight_here
            )
        )
    return all_clear


def _refusal(world: World, b: int, chain: Chain, ctx: Context) -> ShoveOutcome | None:
    """Why b may not be shoved at all, or None."""
    if not world.movable[b]:
        return "immovable"
    if chain.weight + world.weight[b] > ctx.capacity:
        return "over_capacity"
    if chain.depth >= ctx.params.max_shove_depth:
        return "too_deep"
    return None


def _shove_one(
    world: World, pusher: Pusher, b: int, below: Chain, robot: Array, ctx: Context
) -> Shoved:
    """Move b in steps of ``shove_step`` until d(B, W) > 0, handing each contact on to the
    objects it penetrates (``below``: the chain with b in it); its motion goes to the sink."""
    prm = ctx.params
    headings = SHOVE_ANGLES[: prm.shove_headings]
    piece = [world.offsets[b].copy()]
    steps = 0
    run = ctx.runs.low
    outcome = "separated"
    # d(B, W) and its gradient where b stands, None when b has moved since
    sep: tuple[float, Array] | None = pusher.separation(world, b)
    separation = partial(pusher.separation, world, b)
    while True:
        if steps >= prm.max_shove_steps:
            outcome = "step_budget"
            break
        here = world.offsets[b].copy()
        if sep is None:
            sep = separation()
        sep_d, grad = sep
        if sep_d > 0:
            break
        # beyond the gradient step, a straight run of further gradient steps is checked in
        # the same call; it only saves calls, the steps are the same
        n_run = min(run, prm.max_shove_steps - steps)
        news, path, whys, hits = _candidates(world, b, here, grad, n_run, below, robot, ctx)
        step: Step | None = None
        if not whys[0] and not hits[0]:
            taken, sep, contact = _run_length(
                whys[len(news) :], hits[len(news) :], path, grad, separation
            )
            if not contact:
                world.offsets[b] = path[taken - 1].copy()
                piece.extend(p.copy() for p in path[:taken])
                steps += taken
                outcome = "separated"
                run = min(2 * run, ctx.runs.high) if taken == n_run else ctx.runs.low
                continue
            # the run ends in a contact: its last step is handled as a chosen one
            piece.extend(p.copy() for p in path[: taken - 1])
            steps += taken - 1
            run = ctx.runs.low
            step = Step(path[taken - 1], path[taken - 2], contact)
        steps += 1
        if step is None:
            h, why = _first_heading(headings, whys, news, sep_d, separation)
            if h < 0:
                outcome = why or outcome
                break
            step = Step(news[h], here, hits[h])
            sep = None
        outcome = "separated"
        world.offsets[b] = step.new
        piece.append(step.new.copy())
        if step.colliders:
            # hand the contact on: the penetrated objects must move out of b's way first
            _flush(world, b, piece, ctx)
            piece = [step.new.copy()]
            still = _hand_on(world, b, step.colliders, below, robot, ctx)
            if still:
                # step back out of the contact the others could not clear
                world.offsets[b] = step.prev.copy()
                piece.append(step.prev.copy())
                _flush(world, b, piece, ctx)
                return Shoved(blocked_by(world.ids[still[0]]), True, sep)
    _flush(world, b, piece, ctx)
    return Shoved(outcome, False, sep)


def _candidates(
    world: World,
    b: int,
    here: Array,
    grad: Array,
    n_run: int,
    below: Chain,
    robot: Array,
    ctx: Context,
) -> tuple[Array, Array, list[str], list[list[int]]]:
    """The steps b may take from ``here``: every heading's step (``news``, the gradient's
    first) and the gradient's straight run (``path``), with the step checks of all of them
    in the order [gradient, other headings, rest of the run]. The other headings are checked
    only when the gradient step is blocked; a run's steps share their ends, so each position
    is asked about once."""
    prm = ctx.params
    n_head = prm.shove_headings
    tol = prm.contact_tolerance
    chain = below.objects[:-1]
    dirs = TURNS[:n_head] @ grad
    news = here + prm.shove_step * dirs
    # summed step by step, as single steps would reach them
    run_pts = np.empty((n_run + 1, 2))
    run_pts[0] = here
    run_pts[1:] = prm.shove_step * dirs[0]
    np.cumsum(run_pts, axis=0, out=run_pts)
    whys, hits = check_steps(
        world, b, run_pts, np.arange(n_run), np.arange(1, n_run + 1), chain, robot, tol
    )
    if whys[0] and n_head > 1:
        more = check_steps(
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
    return news, run_pts[1:], whys, hits


def _hand_on(
    world: World, b: int, colliders: list[int], below: Chain, robot: Array, ctx: Context
) -> list[int]:
    """shove_aside the objects b penetrates, away from b; those still in its way (one that
    did not move is still penetrated as deep as the step check found)."""
    before = world.offsets[colliders]
    shove_aside(world, Pusher(world.padded(b), b), colliders, below, robot, ctx)
    return [
        c
        for c, was in zip(colliders, before, strict=True)
        if (world.offsets[c] == was).all() or _depth(world, b, world.contact_lists(b, c)) < 0
    ]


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


def _flush(world: World, b: int, piece: list[Array], ctx: Context) -> None:
    if len(piece) < 2:
        return
    m = Motion("object", as_points(piece), world.ids[b], float(world.weight[b]))
    ctx.motions.append(m)
    ctx.sink.emit(ObjectMoved(ctx.tick(), m.id or "", m.path, m.length, m.weight))
