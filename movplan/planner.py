"""``plan``: the one entry point, dispatching by the global planner's name."""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from .events import NullSink, Sink
from .global_planner import plan_grid
from .local_planner import Runs
from .params import EXECUTABLE_MODE, PlanParams, resolve_params
from .run import PlanResult
from .scene import Scene
from .task_planner import plan_executable
from .voronoi_planner import plan_voronoi


class GlobalPlanner(Protocol):
    def __call__(
        self,
        scene: Scene,
        prm: PlanParams,
        out: Sink,
        *,
        cancel: Callable[[], bool] | None = ...,
        runs: Runs = ...,
        max_memory: int | None = ...,
    ) -> PlanResult: ...


#: every global planner by the name ``PlanParams.global_planner`` takes
GLOBAL_PLANNERS: dict[str, GlobalPlanner] = {"grid": plan_grid, "voronoi": plan_voronoi}


def plan(
    scene: Scene,
    params: PlanParams | None = None,
    sink: Sink | None = None,
    *,
    cancel: object = None,
    runs: Runs = Runs(),
    max_memory: int | None = None,
) -> PlanResult:
    """Plan a path for the robot from start to goal among the scene's movable obstacles.

    ``params`` defaults to the scene's ``planner`` block over the built-in defaults. Events go
    to ``sink``. ``cancel``, if given, is polled (``cancel()``) between local moves: true ends
    the run with status ``interrupted``. ``runs`` sets how many steps slide and shove_aside
    check per call (``local_planner.ONE_STEP_PER_CALL`` is the plain reference loop); it
    never changes the events. ``max_memory`` (bytes) refuses, before allocating, a run
    that would need more (``errors.ResourceError``); default half the machine's memory.
    """
    prm = params if params is not None else resolve_params(scene.planner)
    out: Sink = sink if sink is not None else NullSink()
    stop = cancel if callable(cancel) else None
    run = plan_executable if prm.mode == EXECUTABLE_MODE else GLOBAL_PLANNERS[prm.global_planner]
    return run(scene, prm, out, cancel=stop, runs=runs, max_memory=max_memory)
