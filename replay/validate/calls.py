"""Rules on each call of L: its motions re-checked geometrically, shove_aside's chain
weights and the push capacity."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from movplan.events import (
    ShoveAsideCall,
)
from movplan.motion_check import MotionChecker
from movplan.params import PlanParams
from movplan.scene import Scene

from .report import Checker, close

REFUSALS = {"immovable", "over_capacity", "too_deep"}


class GeometryCheck:
    """Each motion of a call re-checked by the shared motion checker (``movplan.motion_check``:
    the exact public distance only), its problems reported against the event."""

    def __init__(self, scene: Scene, params: PlanParams, ck: Checker) -> None:
        self.motions = MotionChecker(scene, params)
        self.ids = self.motions.world.ids
        self.ck = ck

    def _offsets(self, offsets: dict[str, Any]) -> np.ndarray:
        return np.array([offsets[i] for i in self.ids], dtype=np.float64).reshape(-1, 2)

    def robot_motion(self, seq: int, offsets: dict[str, Any], path: Sequence[Any]) -> None:
        for problem in self.motions.robot(self._offsets(offsets), path):
            self.ck.add(seq, problem)

    def object_motion(
        self, seq: int, offsets: dict[str, Any], robot: Any, oid: str, path: Sequence[Any]
    ) -> None:
        if oid not in self.ids:
            self.ck.add(seq, f"motion of unknown object {oid!r}")
            return
        k = self.ids.index(oid)
        for problem in self.motions.object(self._offsets(offsets), robot, k, path):
            self.ck.add(seq, problem)


def check_chain(
    ev: ShoveAsideCall,
    seq: int,
    pending: dict[int, list[ShoveAsideCall]],
    weights: dict[str, float],
    capacity: float,
    ck: Checker,
) -> None:
    own = weights.get(ev.object_id, 0.0)
    if not math.isfinite(own):
        own = 0.0
    # inner calls come first: they pushed away from this object, so they carry its weight
    for child in pending.pop(ev.depth + 1, []):
        if child.from_object == ev.object_id and ev.outcome not in REFUSALS:
            expect = ev.chain_weight + (
                weights.get(child.object_id, 0.0)
                if math.isfinite(weights.get(child.object_id, 0.0))
                else 0.0
            )
            if not close(child.chain_weight, expect):
                ck.add(
                    seq,
                    f"chain weight of {child.object_id!r} is {child.chain_weight}, "
                    f"recomputed {expect}",
                )
    if ev.depth == 0 and not close(ev.chain_weight, own):
        ck.add(seq, f"chain weight of {ev.object_id!r} at depth 0 is {ev.chain_weight}, not {own}")
    if ev.outcome not in REFUSALS and ev.chain_weight > capacity + 1e-9:
        ck.add(seq, f"moving {ev.object_id!r} takes {ev.chain_weight}, over capacity {capacity}")
    if ev.depth > 0:
        pending.setdefault(ev.depth, []).append(ev)
