"""Rules on each call of L: its motions re-checked geometrically, shove_aside's chain
weights and the push capacity."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from movplan.events import SHOVE_REFUSALS, ShoveAsideCall
from movplan.geometry import minkowski_pieces, pad, union_point_separations
from movplan.motion_check import SLACK, MotionChecker
from movplan.params import PlanParams
from movplan.scene import Scene
from movplan.world import World

from .report import Checker, Violation, close

REFUSALS = SHOVE_REFUSALS


def offsets_array(ids: Sequence[str], offsets: dict[str, Any]) -> np.ndarray:
    """A log's offsets by id as the (n, 2) array in scene order the checkers take."""
    return np.array([offsets[i] for i in ids], dtype=np.float64).reshape(-1, 2)


def robot_gap(world: World, k: int, robot: Sequence[float], offset: Sequence[float]) -> float:
    """How far the robot at ``robot`` is from object ``k`` at ``offset`` (negative: how
    deep it is in): whether the robot touches what starts to move there."""
    at = np.asarray(robot, dtype=np.float64) - np.asarray(offset, dtype=np.float64)
    return float(union_point_separations(at[None], world.radius, world.pads[k])[0][0])


class GeometryCheck:
    """Each motion of a call re-checked by the shared motion checker (``movplan.motion_check``:
    the exact public distance only), its problems reported against the event."""

    def __init__(
        self, scene: Scene, params: PlanParams, ck: Checker, tolerance: float | None = None
    ) -> None:
        self.motions = MotionChecker(scene, params, tolerance=tolerance)
        self.ids = self.motions.world.ids
        self.ck = ck

    def _offsets(self, offsets: dict[str, Any]) -> np.ndarray:
        return offsets_array(self.ids, offsets)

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


@dataclass
class PendingMotion:
    """An object motion waiting for the shove_aside call it belongs to (calls are logged
    when they end, after their motions)."""

    seq: int
    path: tuple[tuple[float, float], ...]
    #: every object's offset and the robot where the motion began
    offsets: dict[str, Any]
    robot: tuple[float, float]


class DriverCheck:
    """Every object motion is driven, in the paper's model and in the physical sense.

    The paper's model (violations): a motion belongs to the shove_aside call of its object
    that follows it; each of its points but the last lies in the contact set of what it is
    shoved from (the rectangle W at depth 0, the pushing object where it stood at deeper
    ones): shove_aside steps only while d(B, W) <= 0. The one exception is the step back out
    of a contact the objects ahead could not clear, which returns to the point before. Each
    step is at most ``shove_step`` long, a slide's at most ``step``.

    The physical sense (warnings; violations with ``physical``): at depth 0 nothing but the
    robot can push, so a motion whose object, where it starts, is not in contact with the
    robot (within the tolerance) is a remote push: the rectangle W moved it from afar, which
    the paper's model allows and a real robot cannot do.

    ``world`` is the scene's (shared with the other checkers: each sets the offsets it asks
    about); with ``model_rules`` off only the remote pushes are judged.
    """

    def __init__(
        self,
        world: World,
        params: PlanParams,
        tol: float,
        ck: Checker,
        *,
        physical: bool,
        model_rules: bool = True,
    ) -> None:
        self.world = world
        self.model_rules = model_rules
        self.ids = self.world.ids
        self.params = params
        self.tol = tol
        self.ck = ck
        self.physical = physical
        self.pending: dict[str, list[PendingMotion]] = {}
        self.remote: list[Violation] = []

    def slide(self, seq: int, path: Sequence[Sequence[float]]) -> None:
        self._steps(seq, path, self.params.step, "slide")

    def moved(
        self,
        seq: int,
        oid: str,
        path: tuple[tuple[float, float], ...],
        offsets: dict[str, Any],
        robot: tuple[float, float],
    ) -> None:
        if self.model_rules:
            self._steps(seq, path, self.params.shove_step, f"{oid!r}")
        self.pending.setdefault(oid, []).append(PendingMotion(seq, path, dict(offsets), robot))

    def _steps(self, seq: int, path: Sequence[Sequence[float]], limit: float, what: str) -> None:
        longest = max(map(math.dist, path[:-1], path[1:]), default=0.0)
        if longest > limit * (1 + 1e-9) + SLACK:
            self.ck.add(seq, f"{what} takes a step of {longest:.6g}, longer than {limit:g}")

    def call(self, seq: int, ev: ShoveAsideCall) -> None:
        motions = self.pending.pop(ev.object_id, [])
        if ev.object_id not in self.ids:
            return
        if self.model_rules and ev.outcome in REFUSALS and motions:
            self.ck.add(motions[0].seq, f"{ev.object_id!r} moves in a call that refused it")
        k = self.ids.index(ev.object_id)
        for j, m in enumerate(motions):
            # a step back out of a contact the objects ahead could not clear returns to the
            # point the last step left: it is no push, and starts where the push ended
            back = (
                j > 0
                and len(m.path) == 2
                and len(motions[j - 1].path) >= 2
                and m.path[1] == motions[j - 1].path[-2]
            )
            if not back and self.model_rules:
                self._in_contact_set(k, ev, m)
            if ev.depth == 0 and not back:
                self._pushed_by_robot(k, m)

    def finish(self, seq: int) -> None:
        for oid, motions in self.pending.items():
            for m in motions:
                self.ck.add(m.seq, f"{oid!r} moves outside any call of shove_aside")
        self.pending = {}

    def _offsets(self, offsets: dict[str, Any]) -> np.ndarray:
        return offsets_array(self.ids, offsets)

    def _in_contact_set(self, k: int, ev: ShoveAsideCall, m: PendingMotion) -> None:
        w = self.world
        w.offsets = self._offsets(m.offsets)
        if ev.from_object is None:
            pieces = minkowski_pieces(w.pads[k], pad([np.asarray(ev.w, dtype=np.float64)]))
        elif ev.from_object in self.ids:
            pieces = w.contact_set(k, self.ids.index(ev.from_object))
        else:
            self.ck.add(m.seq, f"{ev.object_id!r} shoved from unknown {ev.from_object!r}")
            return
        points = np.asarray(m.path[:-1], dtype=np.float64).reshape(-1, 2)
        if not len(points):
            return
        d = union_point_separations(points, 0.0, pieces)[0]
        worst = int(np.argmax(d))
        if d[worst] > SLACK:
            source = "W" if ev.from_object is None else repr(ev.from_object)
            self.ck.add(
                m.seq,
                f"{ev.object_id!r} moves on {d[worst]:.4f} clear of {source} (point "
                f"{worst} of its path): nothing shoves it there",
            )

    def _pushed_by_robot(self, k: int, m: PendingMotion) -> None:
        gap = robot_gap(self.world, k, m.robot, m.path[0])
        if gap > self.tol:
            message = (
                f"remote push: {self.ids[k]!r} moves with the robot {gap:.3f} away "
                "(the paper's rectangle W moves it; a robot could not)"
            )
            self.remote.append(Violation(m.seq, message))
            if self.physical:
                self.ck.add(m.seq, message)
