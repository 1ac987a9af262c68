"""slide: hill-climb the robot toward a subgoal without moving anything."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..events import SlideProgress
from ..geometry import (
    Array,
)
from ..geometry.sweep import swept_depths
from ..world import World
from .context import Context, as_points

#: hill-climbing headings tried by slide, in radians off the straight line to the subgoal;
#: kept under 90 degrees so every accepted step strictly shortens the distance to the goal
SLIDE_ANGLES = tuple(math.radians(a) for a in (0, 15, -15, 30, -30, 45, -45, 60, -60, 75, -75))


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
    run = ctx.runs.low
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
                if _sweeps_in(world, near, cur, rows[row], d_cur, d_all[row], floor):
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
        run = min(2 * run, ctx.runs.high) if taken == len(starts) else ctx.runs.low
    ctx.sink.emit(SlideProgress(ctx.tick(), as_points(path), len(path) - 1, reached))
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


def _sweeps_in(
    world: World,
    near: NDArray[np.intp],
    cur: Array,
    new: Array,
    d_cur: list[float],
    d_new: list[float],
    floor: list[float],
) -> bool:
    """Whether the straight step from ``cur`` to ``new`` penetrates an object on its way
    deeper than its ends may (``floor``: no deeper than it is, none deeper than the
    tolerance; a step that gets out of a deeper overlap may start there).

    The distances at both ends are exact, and d is 1-Lipschitz: no point of a step of
    length l is deeper than (-d_cur - d_new + l) / 2, so only steps that bound leaves open
    are swept exactly (``geometry.sweep``)."""
    cx, cy = cur.tolist()
    nx, ny = new.tolist()
    length = math.hypot(nx - cx, ny - cy)
    for j, (a, b, f) in enumerate(zip(d_cur, d_new, floor, strict=True)):
        allowed = max(-f, -a)
        if (-a - b + length) / 2 <= allowed:
            continue
        o = int(near[j])
        # on plain floats first (numpy's cost per call would be nearly all of it), in
        # numpy where only the bisection or the union's enumeration can tell
        lists, sx, sy = world.lists(o)
        got = lists.sweep_exceeds((cx, cy), (nx, ny), (sx, sy), world.radius, allowed, False)
        if got is None:
            got = bool(
                swept_depths(cur[None], new[None], world.padded(o), world.radius, allowed)[0][0]
            )
        if got:
            return True
    return False
