"""Rules on the executable mode's events: every object motion is a push the robot drives.

A ``PushMade`` opens a push: the robot stands at its contact point and touches the chain's
first object there, each further member touches one before it (within the tolerance), and
the chain weighs what the event says, within the push capacity. Then exactly the chain's
members move, each once and straight by the push's shift, and the robot's ``push`` motion
goes from the contact point by the same shift.

A ``PullMade`` opens a pull: the robot stands at its contact point touching the one object
it holds (within the tolerance and the capacity); its ``pull`` motion goes from the contact
by the pull's shift, then the object moves, straight, by the same shift.

An object motion outside a push or a pull is nothing the robot did. Each motion's geometry
(sweeps against everything else) is checked by the shared motion checker, as in the paper
mode; the order the members move in (front first) makes each one's sweep a check against
where the others stand, and a pull's robot-first order checks the robot against the object
where it stood and the object against the robot where it went.

An ``ObjectConfined`` ends the run before its search: it comes before any task state, names
a movable whose offsets' hull holds its own place, is the proof ``movplan.confinement``
derives from the scene alone, and no task state follows it.

The ``AlwaysCovered`` events come before any task state too, and, when a log has any, are
exactly the areas ``movplan.confinement.always_covered`` derives from the scene, in its
order, and no route enters them (a log without them is one of an earlier revision, or of a
run that did not keep out of them: ``task_planner.ALWAYS_COVERED``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import shapely

from movplan.confinement import always_covered, confinement
from movplan.events import (
    AlwaysCovered,
    ClearTask,
    ObjectConfined,
    PullMade,
    PushMade,
    RobotMoved,
    TaskRoute,
)
from movplan.geometry import generalized_distance
from movplan.push import Space
from movplan.scene import Scene
from movplan.world import World

from .calls import offsets_array, robot_gap
from .report import Checker, close, same

#: where other chain members are put while one member's motion is checked
FAR = 1e9


def _same_points(a: Sequence[Sequence[float]], b: Sequence[Sequence[float]]) -> bool:
    """Two lists of points, the same point for point (to rounding)."""
    return len(a) == len(b) and all(same(p, q) for p, q in zip(a, b, strict=True))


class PushCheck:
    def __init__(self, world: World, scene: Scene, tol: float, ck: Checker) -> None:
        self.world, self.scene, self.tol, self.ck = world, scene, tol, ck
        self.ids = world.ids
        self.weights = {o.id: o.weight for o in scene.objects}
        self.movable = {o.id: o.movable for o in scene.objects}
        self.push: tuple[int, PushMade] | None = None
        self.to_move: list[str] = []
        #: the pull under way, and whether the robot has made its motion yet
        self.pull: tuple[int, PullMade] | None = None
        self.pulled = False
        #: the search tree: each task state's route, and the children each expansion made
        self.routes: dict[int, TaskRoute] = {}
        self.children: dict[int, int] = {}  # child -> the node whose expansion made it
        self.expanded: set[int] = set()
        #: the proof that ended the run before its search
        self.proof: ObjectConfined | None = None
        #: the always-covered areas of the log, checked against the scene's at the first
        #: task state
        self.covers: list[tuple[int, AlwaysCovered]] = []
        self.covers_checked = False
        self._inside: list[tuple[str, Any]] | None = None
        self.tol_covered = 0.0

    def confined(self, seq: int, ev: ObjectConfined, contact_tolerance: float) -> None:
        """A proof that no plan exists: before any task state, of a movable whose offsets'
        hull holds its own place, and the one the scene itself gives."""
        ck = self.ck
        if self.routes or self.proof is not None:
            ck.add(seq, "a confinement proof after the search began")
        self.proof = ev
        if not self.movable.get(ev.object_id, False):
            ck.add(seq, f"{ev.object_id!r} is confined, but it is not a movable object")
            return
        hull = shapely.MultiPoint(ev.hull).convex_hull if ev.hull else shapely.Point()
        if hull.is_empty or hull.distance(shapely.Point(0.0, 0.0)) > 1e-9:
            ck.add(seq, f"the hull of {ev.object_id!r}'s offsets does not hold its own place")
        sp = Space(self.scene, contact_tolerance)
        start, goal = self.scene.robot.start, self.scene.robot.goal
        got = confinement(sp, (start[0], start[1]), (goal[0], goal[1]))
        same_proof = (
            got is not None
            and sp.ids[got.obj] == ev.object_id
            and got.cells == ev.cells
            and _same_points(got.hull, ev.hull)
        )
        if not same_proof:
            ck.add(seq, f"the scene does not prove {ev.object_id!r} confined as the log says")

    def covered(self, seq: int, ev: AlwaysCovered, contact_tolerance: float) -> None:
        """Where a movable covers the robot's way wherever it goes: before any task state;
        the whole set is compared with the scene's once the search begins."""
        ck = self.ck
        if self.routes or self.proof is not None:
            ck.add(seq, "an always-covered area after the search began")
        if not self.movable.get(ev.object_id, False):
            ck.add(seq, f"{ev.object_id!r} covers areas, but it is not a movable object")
        self.tol_covered = contact_tolerance
        self.covers.append((seq, ev))

    def _check_covers(self) -> None:
        """The log's always-covered areas against the scene's (once: at the first route, or
        at the end of a log without one)."""
        if self.covers_checked or not self.covers:
            return
        self.covers_checked = True
        seq = self.covers[0][0]
        sp = Space(self.scene, self.tol_covered)
        got = always_covered(sp)
        logged = [ev for _, ev in self.covers]

        def matches(a: Any, b: AlwaysCovered) -> bool:
            return (
                sp.ids[a.obj] == b.object_id
                and _same_points(a.hull, b.hull)
                and len(a.areas) == len(b.areas)
                and all(_same_points(x, y) for x, y in zip(a.areas, b.areas, strict=True))
            )

        if len(got) != len(logged) or not all(
            matches(a, b) for a, b in zip(got, logged, strict=True)
        ):
            names = ", ".join(repr(ev.object_id) for ev in logged)
            self.ck.add(seq, f"the scene does not give the always-covered areas of {names}")

    def _keeps_out(self, seq: int, ev: TaskRoute) -> None:
        """A route enters no always-covered area (past a rounding's width of its edge)."""
        if self._inside is None:
            self._inside = []
            for _, c in self.covers:
                inside = shapely.union_all([shapely.Polygon(a) for a in c.areas]).buffer(-1e-7)
                shapely.prepare(inside)
                self._inside.append((c.object_id, inside))
        line = shapely.LineString(ev.path) if len(ev.path) > 1 else shapely.Point(ev.path[0])
        entered = [oid for oid, inside in self._inside if inside.intersects(line)]
        if entered:
            names = ", ".join(repr(o) for o in entered)
            self.ck.add(seq, f"task state {ev.node}'s route enters where {names} always stands")

    def route(self, seq: int, ev: TaskRoute) -> None:
        """A task state's route: a new node, made by its parent's expansion (the root's
        parent is -1), from where the robot stands there to the goal."""
        ck = self.ck
        if self.proof is not None:
            ck.add(seq, "a task state after the run was proved to have no plan")
        if ev.node in self.routes:
            ck.add(seq, f"task state {ev.node} evaluated twice")
        self._check_covers()
        if ev.path and self.covers:
            self._keeps_out(seq, ev)
        if not self.routes:
            if ev.parent != -1:
                ck.add(seq, f"the first task state has parent {ev.parent}, not -1")
            if ev.path and not same(ev.path[0], self.scene.robot.start):
                ck.add(seq, f"the first route starts at {ev.path[0]}, not at the start")
        elif self.children.get(ev.node) != ev.parent:
            ck.add(seq, f"task state {ev.node} was not made by expanding {ev.parent}")
        self.routes[ev.node] = ev
        if ev.path and not same(ev.path[-1], self.scene.robot.goal):
            ck.add(seq, f"route ends at {ev.path[-1]}, not at the goal")
        if bool(ev.path) != (ev.cost is not None):
            ck.add(seq, "a route has a cost exactly when it has a path")
        for b in ev.blockers:
            if not self.movable.get(b, False):
                ck.add(seq, f"route crosses {b!r}, which is not a movable object")

    def clear(self, seq: int, ev: ClearTask) -> None:
        """An expansion: of a task state evaluated and not expanded before, to clear one of
        the objects its route crosses; its children are new states."""
        ck = self.ck
        route = self.routes.get(ev.node)
        if route is None or ev.node in self.expanded:
            ck.add(seq, f"task state {ev.node} expanded without a route, or twice")
        elif ev.object_id not in route.blockers:
            ck.add(
                seq,
                f"subtask clears {ev.object_id!r}, which state {ev.node}'s route does not cross",
            )
        self.expanded.add(ev.node)
        for c in ev.children:
            if c in self.children or c in self.routes:
                ck.add(seq, f"task state {c} made twice")
            self.children[c] = ev.node

    def begin(
        self, seq: int, ev: PushMade, robot: Sequence[float], offsets: dict[str, Any]
    ) -> None:
        self._opens(seq, "push", ev.node, ev.contact, robot)
        ck = self.ck
        unknown = [c for c in ev.chain if c not in self.movable]
        if unknown or not ev.chain or len(set(ev.chain)) != len(ev.chain):
            ck.add(seq, f"push chain {list(ev.chain)} is not distinct known objects")
            return
        fixed = [c for c in ev.chain if not self.movable[c]]
        if fixed:
            ck.add(seq, f"push drives immovable {fixed[0]!r}")
        weight = math.fsum(self.weights[c] for c in ev.chain if self.movable[c])
        self._weighs(seq, "push chain", weight, ev.chain_weight)
        self._touches(seq, "push", ev.chain[0], robot, offsets, "it touches nothing it drives")
        for k, c in enumerate(ev.chain[1:], start=1):
            j = self.ids.index(c)
            near = min(self._gap(j, self.ids.index(p)) for p in ev.chain[:k])
            if near > self.tol:
                ck.add(seq, f"{c!r} is driven from {near:.3f} away from the chain before it")
        self.push = (seq, ev)
        self.to_move = list(ev.chain)

    def begin_pull(
        self, seq: int, ev: PullMade, robot: Sequence[float], offsets: dict[str, Any]
    ) -> None:
        self._opens(seq, "pull", ev.node, ev.contact, robot)
        if not self.movable.get(ev.object_id, False):
            self.ck.add(seq, f"pull of {ev.object_id!r}, which is not a movable object")
            return
        self._weighs(seq, f"pulled {ev.object_id!r}", self.weights[ev.object_id], ev.weight)
        self._touches(seq, "pull", ev.object_id, robot, offsets, "it holds nothing")
        self.pull, self.pulled = (seq, ev), False

    def _opens(
        self, seq: int, kind: str, node: int, contact: Sequence[float], robot: Sequence[float]
    ) -> None:
        """A push or pull begins: the one before is over, an expansion made the state it
        leads to, and it starts where the robot is."""
        self.finish(seq)
        if node not in self.children:
            self.ck.add(seq, f"{kind} leads to task state {node}, which no expansion made")
        if not same(contact, robot):
            self.ck.add(seq, f"{kind} from {contact}, robot is at {tuple(robot)}")

    def _weighs(self, seq: int, what: str, weight: float, said: float) -> None:
        if not close(weight, said):
            self.ck.add(seq, f"{what} weighs {weight}, the event says {said}")
        cap = self.scene.robot.push_capacity
        if weight > cap + 1e-9:
            self.ck.add(seq, f"{what} weighs {weight}, over the push capacity {cap}")

    def _touches(
        self,
        seq: int,
        kind: str,
        oid: str,
        robot: Sequence[float],
        offsets: dict[str, Any],
        otherwise: str,
    ) -> None:
        """The robot touches ``oid`` (within the tolerance) where the push or pull starts."""
        w = self.world
        w.offsets = offsets_array(self.ids, offsets)
        k = self.ids.index(oid)
        gap = robot_gap(w, k, robot, w.offsets[k])
        if gap > self.tol:
            self.ck.add(
                seq,
                f"remote {kind}: the robot is {gap:.3f} from {oid!r} where the {kind} "
                f"starts ({otherwise})",
            )

    def _straight(
        self, seq: int, what: str, path: Sequence[Sequence[float]], kind: str, shift: Any
    ) -> None:
        a, b = path[0], path[-1]
        if len(path) != 2 or not same((b[0] - a[0], b[1] - a[1]), shift):
            self.ck.add(seq, f"{what} does not move straight by the {kind}'s shift {shift}")

    def _lands(self, seq: int, kind: str, ev: PushMade | PullMade) -> None:
        """Where the push or pull leaves the robot is where the state it leads to begins."""
        end = (ev.contact[0] + ev.shift[0], ev.contact[1] + ev.shift[1])
        state = self.routes.get(ev.node)
        if state is not None and state.path and not same(state.path[0], end):
            self.ck.add(seq, f"{kind} ends at {end}, where task state {ev.node} does not begin")

    def apart(self, oid: str, offsets: dict[str, Any]) -> dict[str, Any]:
        """The offsets to check member ``oid``'s motion against: the chain moves as one
        rigid body (every member by the same shift), so members cannot meet each other on
        the way; the others are set far away, and only what is outside the chain is met."""
        if self.push is None or oid not in self.push[1].chain:
            return offsets
        far = (FAR, FAR)
        return {k: far if k in self.push[1].chain and k != oid else v for k, v in offsets.items()}

    def moved(self, seq: int, oid: str, path: Sequence[Sequence[float]]) -> None:
        if self.pull is not None:
            self._pulled(seq, oid, path)
            return
        if self.push is None or oid not in self.to_move:
            self.ck.add(seq, f"{oid!r} moves outside any push the robot makes")
            return
        self.to_move.remove(oid)
        self._straight(seq, repr(oid), path, "push", self.push[1].shift)

    def _pulled(self, seq: int, oid: str, path: Sequence[Sequence[float]]) -> None:
        assert self.pull is not None
        _, ev = self.pull
        ck = self.ck
        if oid != ev.object_id:
            ck.add(seq, f"{oid!r} moves in a pull of {ev.object_id!r}")
        elif not self.pulled:
            ck.add(seq, f"{oid!r} moves before the robot that pulls it")
        self._straight(seq, repr(oid), path, "pull", ev.shift)
        self._lands(seq, "pull", ev)
        self.pull, self.pulled = None, False

    def robot(self, seq: int, ev: RobotMoved) -> None:
        if self.pull is not None:
            if ev.purpose != "pull" or self.pulled:
                self.ck.add(seq, f"robot moves ({ev.purpose}) in the middle of a pull")
                self.pull = None
            else:
                self._from_contact(seq, "pull", ev, self.pull[1])
            self.pulled = True
            return
        if ev.purpose == "pull":
            self.ck.add(seq, "robot's pull motion without a pull")
            return
        if ev.purpose != "push":
            if self.push is not None:
                self.ck.add(seq, f"robot moves ({ev.purpose}) in the middle of a push")
                self.push = None
            return
        if self.push is None:
            self.ck.add(seq, "robot's push motion without a push")
            return
        _, push = self.push
        if self.to_move:
            self.ck.add(seq, f"push ends with {self.to_move} of its chain unmoved")
        self._from_contact(seq, "push", ev, push)
        self._lands(seq, "push", push)
        self.push, self.to_move = None, []

    def _from_contact(self, seq: int, kind: str, ev: RobotMoved, made: PushMade | PullMade) -> None:
        """The robot's own motion in a push or pull: from the contact by the shift."""
        end = (made.contact[0] + made.shift[0], made.contact[1] + made.shift[1])
        if len(ev.path) != 2 or not same(ev.path[0], made.contact) or not same(ev.path[-1], end):
            self.ck.add(seq, f"robot's {kind} motion is not from the contact point by the shift")

    def finish(self, seq: int) -> None:
        self._check_covers()
        if self.pull is not None:
            self.ck.add(self.pull[0], "pull left without the pulled object's motion")
            self.pull, self.pulled = None, False
        if self.push is not None:
            self.ck.add(self.push[0], "push left without the robot's push motion")
            self.push, self.to_move = None, []

    def _gap(self, k: int, j: int) -> float:
        w = self.world
        return generalized_distance(w.parts(k), w.parts(j)).distance
