"""``movplan validate``: check a recorded run from its log alone.

Each violation names the sequence number of the event it concerns. The checks:

- structure: the manifest first, the scene second, the result last; sequence numbers 0, 1, 2,
  ... with no gaps; steps strictly increasing and ``log_time`` equal to the step; every
  message valid against the schema its topic carries, and that schema this reader's;
- the scene parses and its digest is the manifest's; the parameters are valid;
- Dijkstra: rebuilt from the logged subgoals, node costs, edges and deletions with a
  Dijkstra of our own, every candidate sequence ends at t, starts at a reached node, runs
  along live edges through unreached nodes, is a shortest path (every step tight) and has
  the logged cost; every call of L is on the next edge of the current candidate;
- every call of L: its motions are continuous, its costs are their sums, and each motion
  is re-checked geometrically at a finer step than the planner took (no penetration beyond
  the tolerance, nothing through the border, immovable objects never move); shove_aside's
  chain weights are recomputed and never exceed the push capacity;
- the result: its plan is the reached calls' motions along the chain of subgoals, continuous
  from s to t; its final offsets are the replayed ones; its costs are recomputed; its status
  agrees with the events; its counters count the events;
- optionally, the planner is run again from the manifest and the logged scene, and the event
  stream must be identical, wall-clock fields aside.
"""

from __future__ import annotations

import itertools
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import jsonschema
import numpy as np

from movplan.codec import schema_bytes
from movplan.errors import MovplanError
from movplan.events import (
    BY_NAME,
    CandidateSequence,
    DijkstraRun,
    EdgeDeleted,
    Event,
    LocalMoveAttempt,
    LocalMoveStarted,
    ObjectMoved,
    RunManifest,
    RunResult,
    SceneLoaded,
    ShoveAsideCall,
    SlideProgress,
    SubgoalPromoted,
    VoronoiBuilt,
    VoronoiObjectsDeleted,
    VoronoiPath,
)
from movplan.geometry import point_depths, refine_unions, union_point_distances
from movplan.params import PlanParams
from movplan.scene import Scene, parse_scene
from movplan.world import World

from .reader import Log
from .state import GOAL, Reconstruction, shortest_paths

#: floating-point slack on top of the contact tolerance
SLACK = 1e-7
#: the re-check samples motions this many times more finely than the planner stepped
REFINE = 4
NS_PER_STEP = 1_000_000
REFUSALS = {"immovable", "over_capacity", "too_deep"}


@dataclass(frozen=True, slots=True)
class Violation:
    seq: int
    message: str

    def __str__(self) -> str:
        return f"seq {self.seq}: {self.message}"


@dataclass
class Report:
    violations: list[Violation]
    partial: bool
    messages: int

    @property
    def ok(self) -> bool:
        return not self.violations and not self.partial


class _Checker:
    def __init__(self) -> None:
        self.violations: list[Violation] = []
        self.current = 0

    def add(self, seq: int, message: str) -> None:
        self.violations.append(Violation(seq, message))


def _close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)


def _length(path: Sequence[Sequence[float]]) -> float:
    return math.fsum(map(math.dist, path[:-1], path[1:]))


def _densify(path: Sequence[Sequence[float]] | np.ndarray, step: float) -> np.ndarray:
    """The path's points with each segment cut into pieces no longer than ``step``: the
    i-th of a segment's n samples lies i/n of the way along it."""
    pts = [(float(x), float(y)) for x, y in path]
    out = pts[:1]
    for (ax, ay), (bx, by) in itertools.pairwise(pts):
        dx, dy = bx - ax, by - ay
        n = max(1, math.ceil(math.hypot(dx, dy) / step))
        out.extend((ax + dx * (i / n), ay + dy * (i / n)) for i in range(1, n + 1))
    return np.array(out, dtype=np.float64).reshape(-1, 2)


class GeometryCheck:
    """Exact re-check of motions with movplan's generalized distance (itself tested against
    shapely), vectorised over all samples of a motion."""

    def __init__(self, scene: Scene, params: PlanParams, ck: _Checker) -> None:
        self.world = World(scene)
        self.tol = params.contact_tolerance + SLACK
        self.robot_step = params.step / REFINE
        self.object_step = params.shove_step / REFINE
        self.capacity = scene.robot.push_capacity
        self.ck = ck

    def robot_motion(self, seq: int, offsets: dict[str, Any], path: Sequence[Any]) -> None:
        w = self.world
        w.offsets = np.array([offsets[i] for i in w.ids], dtype=np.float64).reshape(-1, 2)
        samples = _densify(path, self.robot_step)
        lo, hi = samples.min(axis=0), samples.max(axis=0)
        near = w.near(lo, hi, w.radius + self.tol)
        if w.robot_border_penetration(samples).max(initial=0.0) > SLACK:
            self.ck.add(seq, "robot leaves the workspace")
        if not len(near):
            return
        d = w.robot_distance_fn(near)(samples, -self.tol)
        bad = np.argwhere(d < -self.tol)
        if len(bad):
            i, j = bad[0]
            x, y = samples[i]
            self.ck.add(
                seq,
                f"robot penetrates {w.ids[near[j]]!r} by {-d[i, j]:.4f} at ({x:.3f}, {y:.3f})"
                f" (tolerance {self.tol - SLACK:g})",
            )

    def object_motion(
        self, seq: int, offsets: dict[str, Any], robot: Any, oid: str, path: Sequence[Any]
    ) -> None:
        w = self.world
        if oid not in w.ids:
            self.ck.add(seq, f"motion of unknown object {oid!r}")
            return
        k = w.ids.index(oid)
        if not w.movable[k]:
            self.ck.add(seq, f"immovable object {oid!r} moved")
        w.offsets = np.array([offsets[i] for i in w.ids], dtype=np.float64).reshape(-1, 2)
        # the box the object sweeps: the samples lie on the path's segments, so its points
        # bound them, and the deepest reach past the border is the box's
        points = np.asarray(path, dtype=np.float64).reshape(-1, 2)
        lo = points.min(axis=0) + w.base_bounds[k, :2]
        hi = points.max(axis=0) + w.base_bounds[k, 2:]
        pen = w.border_penetration(lo, hi)
        if pen > self.tol:
            self.ck.add(seq, f"{oid!r} penetrates the border by {pen:.4f}")
        base = w.pads[k]
        r = np.asarray(robot, dtype=np.float64)
        others = [int(o) for o in w.near(lo, hi, 0.0) if o != k]
        # the robot can only be penetrated where its box meets the one the object swept
        robot_near = bool((r - w.radius <= hi).all() and (r + w.radius >= lo).all())
        if not others and not robot_near:
            return
        samples = _densify(points, self.object_step)
        if robot_near:
            rel = r[None, :] - samples  # the robot seen from the object's frame
            # exact where a union could be deeper than its deepest part
            d_r = union_point_distances(
                rel, w.radius, base, refine_above=-self.tol, decide_at=-self.tol
            )[:, 0]
            if d_r.min() < -self.tol:
                self.ck.add(seq, f"{oid!r} penetrates the robot by {-d_r.min():.4f}")
        if not others:
            return
        # the object's offsets at which it meets each other one, all in one call
        pieces, first = w.contact_sets(k, tuple(others))
        sd = point_depths(samples, pieces)
        d = np.minimum.reduceat(sd, first, axis=1)
        # a union is at least as deep as its deepest piece, so only overlaps shallower than
        # the tolerance need its exact depth; and d(B + t, O) is 1-Lipschitz in t, so not
        # even those within the tolerance's length of path from where the object was clear
        multi = np.diff(np.append(first, len(pieces.count))) > 1
        open_ = (d < 0) & (d > -self.tol) & multi[None, :]
        if open_.any():
            along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(samples, axis=0).T))])
            clear_at = np.maximum.accumulate(np.where(d >= 0, along[:, None], -np.inf), axis=0)
            rows, cols = np.nonzero(open_ & (along[:, None] - clear_at > self.tol))
            if len(rows):
                refine_unions(samples, 0.0, pieces, first, sd, d, rows, cols, -self.tol)
        depth = -d
        deep = np.nonzero((depth > self.tol).any(axis=0))[0]
        if len(deep):
            col = int(deep[0])
            worst = int(np.argmax(depth[:, col]))
            self.ck.add(
                seq,
                f"{oid!r} penetrates {w.ids[others[col]]!r} by {depth[worst, col]:.4f} at "
                f"offset ({samples[worst][0]:.3f}, {samples[worst][1]:.3f})",
            )


def validate(log: Log, *, rerun_planner: bool = False) -> Report:
    ck = _Checker()
    msgs = log.messages
    if not msgs:
        ck.add(0, "log holds no messages")
        return Report(ck.violations, log.partial, 0)
    _structure(log, ck)
    manifest = msgs[0].event if isinstance(msgs[0].event, RunManifest) else None
    scene_ev = next((m for m in msgs if isinstance(m.event, SceneLoaded)), None)
    if manifest is None or scene_ev is None:
        return Report(ck.violations, log.partial, len(msgs))
    assert isinstance(scene_ev.event, SceneLoaded)
    try:
        scene = parse_scene(scene_ev.event.document, "/scene")
    except MovplanError as exc:
        ck.add(scene_ev.sequence, f"scene does not load: {exc}")
        return Report(ck.violations, log.partial, len(msgs))
    if scene.digest() != manifest.scene_digest:
        ck.add(scene_ev.sequence, "scene digest differs from the manifest's")
    try:
        params = PlanParams(**manifest.params)
    except (MovplanError, TypeError) as exc:
        ck.add(0, f"manifest parameters are not valid: {exc}")
        return Report(ck.violations, log.partial, len(msgs))
    try:
        _replay_checks(log, scene, params, ck)
    except (KeyError, IndexError, ValueError, TypeError) as exc:
        # a log inconsistent enough to break the replay itself is a violation, not a crash
        ck.add(ck.current, f"the events cannot be replayed past here ({type(exc).__name__}: {exc})")
    if rerun_planner and not log.partial:
        _rerun(log, scene, params, ck)
    return Report(ck.violations, log.partial, len(msgs))


def _structure(log: Log, ck: _Checker) -> None:
    msgs = log.messages
    if not isinstance(msgs[0].event, RunManifest):
        ck.add(msgs[0].sequence, f"first message is {msgs[0].topic}, not /run/manifest")
    if len(msgs) < 2 or not isinstance(msgs[1].event, SceneLoaded):
        ck.add(msgs[min(1, len(msgs) - 1)].sequence, "second message is not /scene")
    if not log.partial and not isinstance(msgs[-1].event, RunResult):
        ck.add(msgs[-1].sequence, f"last message is {msgs[-1].topic}, not /result")
    for kind in (RunManifest, SceneLoaded, RunResult):
        n = sum(isinstance(m.event, kind) for m in msgs)
        if n > 1:
            ck.add(msgs[-1].sequence, f"{n} messages of {kind.topic}, expected one")
    # every other topic's schema is generated from the same annotations as the strict
    # decoder, which has already held each message to it (the event round-trip test checks
    # that the two agree): once the file's schema is shown to be byte for byte this reader's,
    # jsonschema adds nothing there. The contract topics' schemas say more (the plan's
    # motions, the statuses, the scene), so their messages go through jsonschema as well.
    for name, data in log.schemas.items():
        short = name.removeprefix("movplan.")
        if short in BY_NAME and data != schema_bytes(short):
            ck.add(0, f"the file's schema {name} is not this reader's")
    validators: dict[str, Any] = {}
    prev_step = -1
    for i, m in enumerate(msgs):
        if m.sequence != i:
            ck.add(m.sequence, f"message {i} has sequence {m.sequence}: sequence broken")
        if m.event.step <= prev_step:
            ck.add(m.sequence, f"step {m.event.step} does not follow step {prev_step}")
        prev_step = m.event.step
        if m.log_time != m.event.step * NS_PER_STEP:
            ck.add(m.sequence, "log_time is not the logical step")
        if not isinstance(m.event, RunManifest | SceneLoaded | RunResult):
            continue
        v = validators.get(m.schema)
        if v is None:
            v = jsonschema.Draft202012Validator(json.loads(log.schemas[m.schema]))
            validators[m.schema] = v
        doc = json.loads(m.data)
        if isinstance(m.event, RunResult) and log.schemas[m.schema] == schema_bytes("RunResult"):
            doc = _thin_paths(doc)
        err = next(iter(v.iter_errors(doc)), None)
        if err is not None:
            ck.add(m.sequence, f"does not match schema {m.schema}: {err.message}")


def _is_point(p: Any) -> bool:
    """The RunResult schema's ``point``: an array of two numbers (JSON booleans are not)."""
    return (
        type(p) is list
        and len(p) == 2
        and type(p[0]) in (int, float)
        and type(p[1]) in (int, float)
    )


def _thin_paths(doc: Any) -> Any:
    """The /result document for jsonschema with each motion's path cut to its first point
    once the points after it are seen to be points; as it was where one is not, for
    jsonschema to report. Those points are all one sub-schema (``point``, which a test holds
    this to), and walking them one by one is most of a small log's validation."""
    plan = doc.get("plan") if isinstance(doc, dict) else None
    if not isinstance(plan, list):
        return doc
    thin = []
    for motion in plan:
        path = motion.get("path") if isinstance(motion, dict) else None
        if isinstance(path, list) and len(path) > 1:
            if not all(_is_point(p) for p in path[1:]):
                return doc
            motion = {**motion, "path": path[:1]}
        thin.append(motion)
    return {**doc, "plan": thin}


def _replay_checks(log: Log, scene: Scene, params: PlanParams, ck: _Checker) -> None:
    rec = Reconstruction()
    geo = GeometryCheck(scene, params, ck)
    weights = {o.id: o.weight for o in scene.objects}
    counts = {
        "local_calls": 0,
        "deletions": 0,
        "dijkstra_repairs": 0,
        "shove_aside_calls": 0,
        "candidates": 0,
    }
    candidate: list[int] = []
    cursor = 0  # next edge of the candidate that L must be called on
    pending: dict[int, list[ShoveAsideCall]] = {}
    result: tuple[int, RunResult] | None = None
    robot = tuple(scene.robot.start)
    attempt_offsets: dict[str, Any] = {o.id: (0.0, 0.0) for o in scene.objects}
    diagram: VoronoiBuilt | None = None
    deleted_weights: list[float] = []
    last_length: tuple[int, float] = (-1, 0.0)
    for m in log.messages:
        ev, seq = m.event, m.sequence
        ck.current = seq
        if isinstance(ev, CandidateSequence):
            counts["candidates"] += 1
            _check_candidate(rec, ev, seq, ck)
            candidate, cursor = list(ev.nodes), 0
        elif isinstance(ev, VoronoiBuilt):
            diagram = _check_diagram(ev, seq, scene, deleted_weights, ck)
        elif isinstance(ev, VoronoiObjectsDeleted):
            _check_deleted(ev, seq, scene, deleted_weights, ck)
        elif isinstance(ev, VoronoiPath):
            counts["candidates"] += 1
            _check_voronoi_path(ev, seq, diagram, rec, params, last_length, ck)
            last_length = (ev.level, ev.length)
            candidate, cursor = list(ev.nodes), 0
        elif isinstance(ev, DijkstraRun) and ev.kind == "repair":
            counts["dijkstra_repairs"] += 1
        elif isinstance(ev, EdgeDeleted):
            counts["deletions"] += 1
        elif isinstance(ev, LocalMoveStarted):
            counts["local_calls"] += 1
            u, v = ev.edge
            if cursor + 1 >= len(candidate) or (candidate[cursor], candidate[cursor + 1]) != (u, v):
                ck.add(seq, f"L called on {ev.edge}, not on the next edge of the candidate")
            else:
                cursor += 1
            if u not in rec.reached:
                ck.add(seq, f"L starts from subgoal {u}, which was never reached")
            if v in rec.reached:
                ck.add(seq, f"L enters subgoal {v} again")
            robot = ev.start
            attempt_offsets = dict(rec.states.get(u, rec.initial)) or attempt_offsets
            pending = {}
        elif isinstance(ev, SlideProgress):
            if rec.attempt is not None and not _same(ev.path[0], robot):
                ck.add(seq, f"slide starts at {ev.path[0]}, robot is at {robot}")
            geo.robot_motion(seq, attempt_offsets, ev.path)
            robot = ev.path[-1]
        elif isinstance(ev, ObjectMoved):
            if ev.object_id in attempt_offsets and not _same(
                ev.path[0], attempt_offsets[ev.object_id]
            ):
                ck.add(
                    seq,
                    f"{ev.object_id!r} motion starts at {ev.path[0]}, object is at "
                    f"{attempt_offsets[ev.object_id]}",
                )
            if not _close(ev.path_length, _length(ev.path)):
                ck.add(seq, "object path length differs from its path")
            if ev.object_id in weights and ev.weight != weights[ev.object_id]:
                ck.add(
                    seq, f"{ev.object_id!r} weight {ev.weight}, scene says {weights[ev.object_id]}"
                )
            geo.object_motion(seq, attempt_offsets, robot, ev.object_id, ev.path)
            attempt_offsets[ev.object_id] = ev.path[-1]
        elif isinstance(ev, ShoveAsideCall):
            counts["shove_aside_calls"] += 1
            _check_chain(ev, seq, pending, weights, scene.robot.push_capacity, ck)
        elif isinstance(ev, LocalMoveAttempt):
            att = rec.attempt
            if att is not None:
                robot_len = sum(
                    _length(mm["path"]) for _, mm in att.motions if mm["kind"] == "robot"
                )
                work = sum(
                    weights.get(mm["id"], 0.0) * _length(mm["path"])
                    for _, mm in att.motions
                    if mm["kind"] == "object"
                )
                if not _close(robot_len, ev.robot_length) or not _close(work, ev.work):
                    ck.add(seq, "the call's costs are not the sums of its motions")
                goal = rec.positions.get(ev.edge[1])
                if ev.outcome == "reached" and goal is not None and not _same(robot, goal):
                    ck.add(seq, f"call claims to reach {ev.edge[1]} but ends at {robot}")
        elif isinstance(ev, SubgoalPromoted) and rec.attempt is not None:
            if rec.attempt.edge[1] != ev.node:
                ck.add(seq, f"subgoal {ev.node} promoted without a call reaching it")
        elif isinstance(ev, RunResult):
            result = (seq, ev)
        rec.apply(seq, ev)
    if result is not None:
        _check_result(rec, result[0], result[1], scene, params, counts, geo, ck)


def _same(a: Sequence[float], b: Sequence[float]) -> bool:
    return abs(a[0] - b[0]) <= 1e-9 and abs(a[1] - b[1]) <= 1e-9


def _check_candidate(rec: Reconstruction, ev: CandidateSequence, seq: int, ck: _Checker) -> None:
    nodes = ev.nodes
    if not nodes or nodes[-1] != GOAL:
        ck.add(seq, "candidate does not end at t")
        return
    if nodes[0] not in rec.reached:
        ck.add(seq, f"candidate starts at {nodes[0]}, which is not reached")
    if any(n in rec.reached for n in nodes[1:]):
        ck.add(seq, "candidate runs through a reached subgoal")
    live = rec.live_edges()
    dist = rec.distances()
    if not _close(dist.get(GOAL, math.inf), ev.cost):
        ck.add(
            seq,
            f"candidate cost {ev.cost} is not the shortest distance to t "
            f"{dist.get(GOAL, math.inf)} in the logged graph",
        )
    for a, b in itertools.pairwise(nodes):
        g = live.get((min(a, b), max(a, b)))
        if g is None:
            ck.add(seq, f"candidate uses edge ({a}, {b}), not in the graph")
            return
        if not math.isclose(dist[b], dist[a] + g + rec.node_cost[b], rel_tol=1e-9, abs_tol=1e-9):
            ck.add(seq, f"candidate step ({a}, {b}) is not on a shortest path")
            return


def _check_diagram(
    ev: VoronoiBuilt, seq: int, scene: Scene, deleted: list[float], ck: _Checker
) -> VoronoiBuilt:
    """The diagram is built around the immovable objects and the movable ones heavier than
    every weight deleted so far; its edges' lengths are at least their ends' distance."""
    lightest = max(deleted, default=-math.inf)
    expect = {o.id for o in scene.objects if not o.movable or o.weight > lightest}
    if set(ev.objects) != expect:
        ck.add(
            seq,
            f"diagram {ev.level} is built around {sorted(ev.objects)}, expected {sorted(expect)}",
        )
    for u, v, g in ev.edges:
        if not (0 <= u < len(ev.nodes) and 0 <= v < len(ev.nodes)):
            ck.add(seq, f"diagram edge ({u}, {v}) names a node it does not have")
            break
        if g + 1e-9 < math.dist(ev.nodes[u], ev.nodes[v]):
            ck.add(seq, f"diagram edge ({u}, {v}) is shorter than the distance of its ends")
            break
    return ev


def _check_deleted(
    ev: VoronoiObjectsDeleted, seq: int, scene: Scene, deleted: list[float], ck: _Checker
) -> None:
    left = sorted(
        {
            o.weight
            for o in scene.objects
            if o.movable and o.weight > max(deleted, default=-math.inf)
        }
    )
    if not left or ev.weight != left[0]:
        ck.add(seq, f"deleted weight {ev.weight} is not the lightest left {left[:1]}")
    expect = {o.id for o in scene.objects if o.movable and o.weight == ev.weight}
    if set(ev.objects) != expect:
        ck.add(seq, f"deleted {sorted(ev.objects)}, the lightest set is {sorted(expect)}")
    deleted.append(ev.weight)


def _check_voronoi_path(
    ev: VoronoiPath,
    seq: int,
    diagram: VoronoiBuilt | None,
    rec: Reconstruction,
    params: PlanParams,
    last: tuple[int, float],
    ck: _Checker,
) -> None:
    """A candidate path runs along the diagram's edges from s to t with the logged length;
    rank 0 is a shortest path (our own Dijkstra) and ranks never get shorter; its subgoals
    are the logged ones and no farther apart than a cell."""
    if diagram is None or diagram.level != ev.level:
        ck.add(seq, "path without its diagram")
        return
    edges = {(min(u, v), max(u, v)): g for u, v, g in diagram.edges}
    route = ev.route
    if not route or route[0] != 0 or route[-1] != GOAL:
        ck.add(seq, "path does not run from s to t")
        return
    if len(set(route)) != len(route):
        ck.add(seq, "path is not simple")
    length = 0.0
    for a, b in itertools.pairwise(route):
        g = edges.get((min(a, b), max(a, b)))
        if g is None:
            ck.add(seq, f"path uses ({a}, {b}), not an edge of the diagram")
            return
        length += g
    if not _close(length, ev.length):
        ck.add(seq, f"path length {ev.length} is not the sum of its edges {length}")
    if ev.rank == 0:
        best = shortest_paths(dict.fromkeys(range(len(diagram.nodes)), 0.0), edges, 0)[0]
        if not _close(best.get(GOAL, math.inf), ev.length):
            ck.add(
                seq,
                f"the first path ({ev.length}) is not a shortest one ({best.get(GOAL, math.inf)})",
            )
    elif last[0] == ev.level and ev.length + 1e-9 < last[1]:
        ck.add(seq, f"path of rank {ev.rank} is shorter than the one before it")
    if len(ev.nodes) != len(ev.points) or ev.nodes[0] != 0 or ev.nodes[-1] != GOAL:
        ck.add(seq, "path subgoals do not run from s to t")
        return
    for n, p in zip(ev.nodes, ev.points, strict=True):
        if n in rec.positions and not _same(rec.positions[n], p):
            ck.add(seq, f"subgoal {n} is at {p} on the path, {rec.positions[n]} in the log")
    for p, q in itertools.pairwise(ev.points):
        if math.dist(p, q) > params.cell_size + 1e-9:
            ck.add(seq, "path subgoals farther apart than a cell")
            break


def _check_chain(
    ev: ShoveAsideCall,
    seq: int,
    pending: dict[int, list[ShoveAsideCall]],
    weights: dict[str, float],
    capacity: float,
    ck: _Checker,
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
            if not _close(child.chain_weight, expect):
                ck.add(
                    seq,
                    f"chain weight of {child.object_id!r} is {child.chain_weight}, "
                    f"recomputed {expect}",
                )
    if ev.depth == 0 and not _close(ev.chain_weight, own):
        ck.add(seq, f"chain weight of {ev.object_id!r} at depth 0 is {ev.chain_weight}, not {own}")
    if ev.outcome not in REFUSALS and ev.chain_weight > capacity + 1e-9:
        ck.add(seq, f"moving {ev.object_id!r} takes {ev.chain_weight}, over capacity {capacity}")
    if ev.depth > 0:
        pending.setdefault(ev.depth, []).append(ev)


def _check_result(
    rec: Reconstruction,
    seq: int,
    res: RunResult,
    scene: Scene,
    params: PlanParams,
    counts: dict[str, int],
    geo: GeometryCheck,
    ck: _Checker,
) -> None:
    reached_goal = GOAL in rec.came_from
    if res.status == "success" and not reached_goal:
        ck.add(seq, "result claims success, but no call of L reached t")
    if res.status != "success" and reached_goal:
        ck.add(seq, f"result says {res.status}, but t was reached")
    expected_plan = []
    if reached_goal:
        for node in rec.chain()[1:]:
            expected_plan += [mm for _, mm in rec.came_from[node][1]]
    if res.status == "success" and list(res.plan) != expected_plan:
        ck.add(seq, "the plan is not the reached calls' motions along the chain of subgoals")
    if reached_goal and list(res.subgoals) != rec.chain():
        ck.add(seq, "the result's chain of subgoals is not the one the calls reached")
    # replay the plan itself from the initial state
    offsets: dict[str, Any] = {o.id: (0.0, 0.0) for o in scene.objects}
    robot: Any = scene.robot.start
    robot_len = work = 0.0
    for i, mm in enumerate(res.plan):
        path = mm["path"]
        if mm["kind"] == "robot":
            if not _same(path[0], robot):
                ck.add(seq, f"plan motion {i} starts at {path[0]}, robot is at {tuple(robot)}")
            robot_len += _length(path)
            robot = path[-1]
        else:
            oid = mm["id"]
            if oid not in offsets:
                ck.add(seq, f"plan motion {i} moves unknown object {oid!r}")
                continue
            if not _same(path[0], offsets[oid]):
                ck.add(seq, f"plan motion {i} ({oid}) starts away from where {oid} is")
            work += scene.object(oid).weight * _length(path)
            offsets[oid] = path[-1]
    if res.status == "success" and not _same(robot, scene.robot.goal):
        ck.add(seq, f"plan ends at {tuple(robot)}, not at the goal {scene.robot.goal}")
    for oid, off in res.final_offsets.items():
        if oid not in offsets or not _same(off, offsets[oid]):
            ck.add(seq, f"final offset of {oid!r} {off} is not the replayed {offsets.get(oid)}")
    if reached_goal:
        for oid, off in rec.states[GOAL].items():
            if not _same(off, res.final_offsets.get(oid, (math.nan, math.nan))):
                ck.add(
                    seq,
                    f"object moves replay {oid!r} to {off}, result says "
                    f"{res.final_offsets.get(oid)}",
                )
    cost = res.cost
    if not _close(cost.get("robot_length", math.nan), robot_len):
        ck.add(seq, f"cost.robot_length {cost.get('robot_length')} != recomputed {robot_len}")
    if not _close(cost.get("work", math.nan), work):
        ck.add(seq, f"cost.work {cost.get('work')} != recomputed {work}")
    if not _close(cost.get("total", math.nan), robot_len + work):
        ck.add(seq, f"cost.total {cost.get('total')} != recomputed {robot_len + work}")
    for k, n in counts.items():
        if res.counters.get(k) != n:
            ck.add(seq, f"counters.{k} is {res.counters.get(k)}, the log holds {n}")
    if res.status == "budget_exhausted" and counts["local_calls"] < params.max_local_calls:
        ck.add(seq, "budget_exhausted before max_local_calls calls of L")
    voronoi = params.global_planner == "voronoi"
    if res.status == "no_path" and not voronoi and rec.distances().get(GOAL, math.inf) < math.inf:
        ck.add(seq, "result says no_path, but t is still reachable in the logged graph")


def _rerun(log: Log, scene: Scene, params: PlanParams, ck: _Checker) -> None:
    from movplan.events import MemorySink
    from movplan.planner import plan
    from movplan.testing import first_difference

    sink = MemorySink()
    plan(scene, params, sink)
    logged: list[Event] = log.events
    diff = first_difference(logged, sink.events)
    if diff is not None:
        ck.add(0, f"re-running the planner gives another event stream: {diff}")
