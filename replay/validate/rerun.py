"""The planner re-run from the manifest and the logged scene must give the same events."""

from __future__ import annotations

from movplan.events import (
    Event,
)
from movplan.params import PlanParams
from movplan.scene import Scene

from ..reader import Log
from .report import Checker


def check_rerun(log: Log, scene: Scene, params: PlanParams, ck: Checker) -> None:
    from movplan.events import MemorySink
    from movplan.planner import plan
    from movplan.testing import first_difference

    sink = MemorySink()
    plan(scene, params, sink)
    logged: list[Event] = log.events
    diff = first_difference(logged, sink.events)
    if diff is not None:
        ck.add(0, f"re-running the planner gives another event stream: {diff}")
