"""What every run shares, whichever global planner runs it: the result, its costs, the
messages that open and close a run, and one framed call of L."""

from __future__ import annotations

import dataclasses
import platform
import time
from collections.abc import ItemsView
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .events import (
    LOG_FORMAT,
    STATUSES,
    LocalMoveAttempt,
    LocalMoveStarted,
    ObjectMotion,
    PlanMotion,
    Point,
    RobotMotion,
    RunManifest,
    RunResult,
    SceneLoaded,
    Sink,
    Status,
)
from .geometry import Array
from .local_planner import Context, LocalResult, Motion, local_move
from .params import EXECUTABLE_MODE, PlanParams
from .scene import Scene
from .version import __version__
from .world import World

#: node ids of the start s and the goal t in every global planner's graph
START, GOAL = 0, 1


@dataclass(frozen=True, slots=True)
class Counters:
    """What a run counted; each global planner has its own (``GridCounters``,
    ``VoronoiCounters``). Read as a mapping too (``counters["local_calls"]``), in the order
    the log writes them."""

    def to_dict(self) -> dict[str, int]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def __getitem__(self, name: str) -> int:
        if name not in self.to_dict():
            raise KeyError(name)
        return int(getattr(self, name))

    def get(self, name: str, default: int | None = None) -> int | None:
        return self.to_dict().get(name, default)

    def items(self) -> ItemsView[str, int]:
        return self.to_dict().items()


@dataclass(frozen=True, slots=True)
class GridCounters(Counters):
    subgoals: int
    edges: int
    local_calls: int
    deletions: int
    dijkstra_repairs: int
    shove_aside_calls: int
    deepest_recursion: int
    candidates: int


@dataclass(frozen=True, slots=True)
class VoronoiCounters(Counters):
    diagrams: int
    paths: int
    local_calls: int
    deletions: int
    dijkstra_repairs: int
    shove_aside_calls: int
    deepest_recursion: int
    candidates: int
    objects_deleted: int
    subgoals: int
    edges: int
    #: edges of the diagrams deleted where L failed (``voronoi_candidates`` ``distinct``)
    diagram_edges_deleted: int


@dataclass(frozen=True, slots=True)
class ExecutableCounters(Counters):
    """The executable mode's: no call of L, no shove_aside."""

    routes: int
    clear_tasks: int
    cleared: int
    pushes: int
    pulls: int
    push_candidates: int
    longest_chain: int
    cannot_clear: int


#: each planner's counters: the paper mode's by its global planner's name, the executable
#: mode's by the mode's (``counters_key``)
COUNTERS: dict[str, type[Counters]] = {
    "grid": GridCounters,
    "voronoi": VoronoiCounters,
    EXECUTABLE_MODE: ExecutableCounters,
}


def zero_counts(kind: type[Counters]) -> dict[str, int]:
    """A planner's counters, each at zero, by name: what a run and the fold count into."""
    return dict.fromkeys((f.name for f in dataclasses.fields(kind)), 0)


def counters_key(prm: PlanParams) -> str:
    return EXECUTABLE_MODE if prm.mode == EXECUTABLE_MODE else prm.global_planner


@dataclass(frozen=True, slots=True)
class Cost:
    robot_length: float
    work: float

    @property
    def total(self) -> float:
        return self.robot_length + self.work

    def to_dict(self) -> dict[str, float]:
        return {"robot_length": self.robot_length, "work": self.work, "total": self.total}


@dataclass(frozen=True, slots=True)
class PlanResult:
    status: Status
    motions: tuple[Motion, ...]
    final_offsets: dict[str, tuple[float, float]]
    cost: Cost
    counters: Counters
    #: node ids of the chain of subgoals the executed plan follows, s first
    subgoals: tuple[int, ...]
    #: wall-clock time: the one field that is not reproducible
    planning_time_s: float = field(compare=False)


def emit_run_start(out: Sink, ctx: Context, scene: Scene, prm: PlanParams) -> None:
    """The two messages every run opens with, whichever global planner runs it."""
    out.emit(
        RunManifest(
            ctx.tick(),
            LOG_FORMAT,
            __version__,
            scene.name,
            scene.digest(),
            prm.manifest(),
            prm.seed,
            _libraries(),
        )
    )
    out.emit(SceneLoaded(ctx.tick(), scene.document))


def call_local(
    world: World, edge: tuple[int, int], start: Point, goal: Point, ctx: Context
) -> LocalResult:
    """One call of L on ``edge``, framed by its start and attempt events."""
    ctx.sink.emit(LocalMoveStarted(ctx.tick(), edge, start, goal))
    res = local_move(world, np.array(start), np.array(goal), ctx)
    ctx.sink.emit(
        LocalMoveAttempt(
            ctx.tick(),
            edge,
            res.outcome,
            res.slide_steps,
            res.shove_rounds,
            res.robot_length,
            res.work,
        )
    )
    return res


def finish_run(
    out: Sink,
    ctx: Context,
    world0: World,
    status: Status,
    motions: list[Motion],
    final: Array,
    counters: dict[str, int],
    chain: list[int],
    t0: float,
) -> PlanResult:
    """The run's result, its costs recomputed from the motions, and the closing message."""
    kind = COUNTERS[counters_key(ctx.params)]
    names = {f.name for f in dataclasses.fields(kind)}
    local = {"shove_aside_calls": ctx.shove_calls, "deepest_recursion": ctx.max_depth}
    typed = kind(**{**counters, **{k: v for k, v in local.items() if k in names}})
    cost = Cost(
        sum(m.length for m in motions if m.kind == "robot"),
        sum(m.weight * m.length for m in motions if m.kind == "object"),
    )
    offsets = {oid: (float(final[i][0]), float(final[i][1])) for i, oid in enumerate(world0.ids)}
    result = PlanResult(
        status, tuple(motions), offsets, cost, typed, tuple(chain), time.perf_counter() - t0
    )
    out.emit(
        RunResult(
            ctx.tick(),
            result.status,
            tuple(plan_motion(m) for m in result.motions),
            result.final_offsets,
            cost.to_dict(),
            typed.to_dict(),
            result.subgoals,
            result.planning_time_s,
        )
    )
    return result


def plan_motion(m: Motion) -> PlanMotion:
    """A motion as ``/result``'s plan holds it."""
    if m.kind == "robot":
        return RobotMotion(m.path)
    return ObjectMotion(m.id or "", m.path)


def motion_to_json(m: Motion) -> dict[str, Any]:
    """A motion in the log's ``/result`` contract."""
    path = [list(p) for p in m.path]
    if m.kind == "robot":
        return {"kind": "robot", "path": path}
    return {"kind": "object", "id": m.id, "path": path}


def _libraries() -> dict[str, str]:
    import shapely

    return {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "shapely": shapely.__version__,
    }


__all__ = [
    "COUNTERS",
    "GOAL",
    "START",
    "STATUSES",
    "Cost",
    "Counters",
    "ExecutableCounters",
    "GridCounters",
    "PlanResult",
    "Status",
    "VoronoiCounters",
    "call_local",
    "counters_key",
    "emit_run_start",
    "finish_run",
    "motion_to_json",
    "plan_motion",
    "zero_counts",
]
