"""L: one local move from a subgoal to the next, slide then shove_aside while it advances."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..events import LocalOutcome
from ..geometry import (
    Array,
    pad,
)
from ..world import World
from .context import Context, Motion, as_points
from .shove import Chain, Pusher, shove_aside, sweep_rectangle
from .slide import slide


@dataclass(frozen=True, slots=True)
class LocalResult:
    reached: bool
    outcome: LocalOutcome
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
            ctx.motions.append(Motion("robot", as_points(path)))
        return path[-1], ok, len(path) - 1

    pos, reached, n = run_slide(pos)
    steps += n
    outcome: LocalOutcome = "reached"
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
        shove_aside(w, pusher, targets, Chain(), pos, ctx)
        pos, reached, n = run_slide(pos)
        steps += n
        if not reached and n <= prm.min_advance_steps:
            outcome = "cannot_clear"
            break
    return LocalResult(
        reached, outcome if not reached else "reached", w.offsets, tuple(ctx.motions), steps, rounds
    )
