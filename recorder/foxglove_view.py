"""A run as Foxglove draws it: events to ``foxglove.SceneUpdate`` and ``foxglove.Log``.

Foxglove's 3D panel draws its well-known schemas, not ours, so the view is a set of topics
beside the record: ``foxglove.SceneUpdate`` (on ``/foxglove/scene``) and ``foxglove.Log`` (on
``/foxglove/log``), protobuf-encoded with the schemas of ``foxglove-schemas-protobuf``
(Foxglove's own package: protobuf is what Foxglove's SDK writes). Everything is in one frame,
``world``, in the scene's own coordinates (metres, y up), seen from above:

- the border; each object filled and shaded by weight (immovable black), moved by its
  entity's pose as it is pushed; start and goal;
- the subgoals (spheres), the graph's edges (grey) and the deleted ones (red), the current
  candidate sequence (orange), the rectangle W while shove_aside runs (orange outline);
- the robot (a disk) and its trail so far; at the end, the plan (blue);
- a Log message per planner stage event.

The view is written into a run's own log by the MCAP sink (``plan --out``, unless
``--no-foxglove``) and into a file of its own by ``movplan export foxglove`` (from any log);
readers of the record ignore its topics by name (``VIEW_PREFIX``). Its clock is the log's
(``movplan.log_format``: 2000-01-01 plus 10 ms a step).
"""

from __future__ import annotations

import itertools
import math
from typing import Any

from movplan.confinement import confined_outlines
from movplan.events import (
    AlwaysCovered,
    CandidateSequence,
    ClearTask,
    EdgeDeleted,
    EdgesAdded,
    Event,
    LocalMoveAttempt,
    ObjectConfined,
    ObjectMoved,
    PullMade,
    PushMade,
    RobotMoved,
    RunManifest,
    RunResult,
    SceneLoaded,
    ShoveAsideCall,
    SlideProgress,
    SubgoalSampled,
    TaskRoute,
    VoronoiBuilt,
    VoronoiEdgesDeleted,
    VoronoiPath,
)
from movplan.log_format import VIEW_PREFIX, log_time

from .style import COVERED_HEX, cost_colour, weight_hex

FRAME = "world"
SCENE_TOPIC = VIEW_PREFIX + "scene"
LOG_TOPIC = VIEW_PREFIX + "log"


def schema_set(descriptor: Any) -> bytes:
    """The FileDescriptorSet of a message type and everything it imports: what an MCAP
    protobuf schema record holds."""
    from google.protobuf import descriptor_pb2

    out = descriptor_pb2.FileDescriptorSet()
    seen: set[str] = set()

    def add(fd: Any) -> None:
        if fd.name in seen:
            return
        for dep in fd.dependencies:
            add(dep)
        seen.add(fd.name)
        proto = descriptor_pb2.FileDescriptorProto()
        fd.CopyToProto(proto)
        out.file.append(proto)

    add(descriptor.file)
    return bytes(out.SerializeToString())


def _paint(color: Any, hex_colour: str, alpha: float = 1.0) -> None:
    """Set a foxglove.Color message from ``#rrggbb`` and an alpha."""
    h = hex_colour.lstrip("#")
    color.r, color.g, color.b = (int(h[i : i + 2], 16) / 255 for i in (0, 2, 4))
    color.a = alpha


class View:
    """Folds the events into Foxglove messages: each call of ``draw`` returns the
    ``(topic, message)`` pairs that event adds to the view."""

    def __init__(self) -> None:
        from foxglove_schemas_protobuf.Log_pb2 import Log as FoxLog
        from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

        self.SceneUpdate, self.FoxLog = SceneUpdate, FoxLog
        self.scene: dict[str, Any] | None = None
        self.radius = 0.0
        self.positions: dict[int, tuple[float, float]] = {}
        self.node_cost: dict[int, float] = {}
        #: the graph's node positions: the subgoals' (grid), the diagram's nodes (Voronoi)
        self.graph_pos = self.positions
        self.edges: list[tuple[int, int]] = []
        self.deleted: list[tuple[int, int]] = []
        self.trail: list[tuple[float, float]] = []
        self.stamp = 0

    # -- primitives

    def _entity(self, update: Any, eid: str) -> Any:
        ent = update.entities.add()
        ent.frame_id = FRAME
        ent.id = eid
        ent.timestamp.FromNanoseconds(self.stamp)
        return ent

    def _line(self, ent: Any, pts: list[Any], kind: int, colour: str, width: float) -> None:
        line = ent.lines.add()
        line.type = kind  # 0 strip, 1 loop, 2 list
        line.thickness = width
        line.scale_invariant = True
        for x, y in pts:
            p = line.points.add()
            p.x, p.y, p.z = float(x), float(y), 0.01
        _paint(line.color, colour)
        line.pose.orientation.w = 1.0

    def _object(self, update: Any, obj: dict[str, Any], offset: tuple[float, float]) -> None:
        ent = self._entity(update, f"object/{obj['id']}")
        tri = ent.triangles.add()
        tri.pose.position.x, tri.pose.position.y = offset
        tri.pose.orientation.w = 1.0
        movable = obj.get("movable", True)
        w = obj["weight"] if movable else math.inf
        _paint(tri.color, weight_hex(w, self.w_min, self.w_max), 0.9)
        for part in obj["parts"]:
            # a convex part as a fan of triangles
            for a, b in itertools.pairwise(part[1:]):
                for x, y in (part[0], a, b):
                    p = tri.points.add()
                    p.x, p.y, p.z = float(x), float(y), 0.0

    def _log(self, text: str, name: str) -> Any:
        msg = self.FoxLog()
        msg.timestamp.FromNanoseconds(self.stamp)
        msg.level = self.FoxLog.Level.INFO
        msg.message = text
        msg.name = name
        return msg

    # -- the fold

    def draw(self, ev: Event) -> list[tuple[str, Any]]:
        self.stamp = log_time(ev.step)
        out: list[tuple[str, Any]] = []
        update = self.SceneUpdate()
        name = type(ev).__name__
        if isinstance(ev, SceneLoaded):
            self.scene = ev.document
            rb = ev.document["robot"]
            self.radius = float(rb["radius"])
            movable = [o for o in ev.document["objects"] if o.get("movable", True)]
            self.w_min = min((o["weight"] for o in movable), default=1.0)
            self.w_max = max((o["weight"] for o in movable), default=1.0)
            (x0, y0), (x1, y1) = ev.document["workspace"]["min"], ev.document["workspace"]["max"]
            border = self._entity(update, "border")
            self._line(border, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)], 1, "#000000", 2.0)
            for obj in ev.document["objects"]:
                self._object(update, obj, (0.0, 0.0))
            for eid, p, colour in (
                ("start", rb["start"], "#1f5fd6"),
                ("goal", rb["goal"], "#d62728"),
            ):
                ent = self._entity(update, eid)
                sphere = ent.spheres.add()
                sphere.pose.position.x, sphere.pose.position.y = p
                sphere.pose.orientation.w = 1.0
                sphere.size.x = sphere.size.y = 2 * self.radius
                sphere.size.z = 0.02
                _paint(sphere.color, colour, 0.5)
            self._robot(update, tuple(rb["start"]))
            out.append((LOG_TOPIC, self._log(f"scene {ev.document['name']}", name)))
        elif isinstance(ev, RunManifest):
            out.append(
                (LOG_TOPIC, self._log(f"movplan {ev.movplan_version}, seed {ev.seed}", name))
            )
        elif isinstance(ev, SubgoalSampled):
            self.positions[ev.node] = ev.position
            self.node_cost[ev.node] = ev.node_cost
        elif isinstance(ev, EdgesAdded):
            self.edges.extend((a, b) for a, b, *_ in ev.edges)
            self._subgoals(update)
            self._graph(update)
        elif isinstance(ev, EdgeDeleted):
            self.deleted.append(ev.edge)
            self._graph(update)
            out.append((LOG_TOPIC, self._log(f"edge {ev.edge} deleted", name)))
        elif isinstance(ev, VoronoiBuilt):
            self.graph_pos = dict(enumerate(ev.nodes))
            self.edges = [(a, b) for a, b, _g in ev.edges]
            self.deleted = []
            self._graph(update)
            out.append((LOG_TOPIC, self._log(f"Voronoi diagram, level {ev.level}", name)))
        elif isinstance(ev, VoronoiEdgesDeleted):
            self.deleted.extend(ev.edges)
            self._graph(update)
            out.append((LOG_TOPIC, self._log(f"Voronoi edges {list(ev.edges)} deleted", name)))
        elif isinstance(ev, CandidateSequence):
            pts = [self.positions[n] for n in ev.nodes if n in self.positions]
            self._line(self._entity(update, "candidate"), pts, 0, "#ff7f0e", 2.0)
            out.append((LOG_TOPIC, self._log(f"candidate {list(ev.nodes)}", name)))
        elif isinstance(ev, VoronoiPath):
            self._line(self._entity(update, "candidate"), list(ev.points), 0, "#ff7f0e", 2.0)
            out.append((LOG_TOPIC, self._log(f"Voronoi path {ev.rank}: {ev.length:.3f}", name)))
        elif isinstance(ev, SlideProgress | RobotMoved):
            self.trail.extend(ev.path if not self.trail else ev.path[1:])
            self._robot(update, ev.path[-1])
        elif isinstance(ev, ObjectConfined):
            objects = self.scene["objects"] if self.scene is not None else []
            for k, outline in enumerate(confined_outlines(objects, ev.object_id, ev.hull)):
                ent = self._entity(update, f"confined/{ev.object_id}/{k}")
                self._line(ent, [*outline.tolist(), outline[0].tolist()], 0, "#dc1e1e", 3.0)
            text = f"no plan: {ev.object_id} stands between the robot and the goal wherever it goes"
            out.append((LOG_TOPIC, self._log(text, name)))
        elif isinstance(ev, AlwaysCovered):
            for k, area in enumerate(ev.areas):
                ent = self._entity(update, f"always_covered/{ev.object_id}/{k}")
                self._line(ent, [*area, area[0]], 0, COVERED_HEX, 2.0)
            text = f"{ev.object_id} stands in {len(ev.areas)} area(s) wherever it goes: no route"
            out.append((LOG_TOPIC, self._log(text, name)))
        elif isinstance(ev, TaskRoute):
            self._line(self._entity(update, "candidate"), list(ev.path), 0, "#ff7f0e", 2.0)
            crossing = ", ".join(ev.blockers) or "nothing"
            text = f"task state {ev.node}: " + (
                f"route cost {ev.cost:.3f}, crossing {crossing}"
                if ev.cost is not None
                else "no route"
            )
            out.append((LOG_TOPIC, self._log(text, name)))
        elif isinstance(ev, ClearTask):
            out.append(
                (
                    LOG_TOPIC,
                    self._log(f"clear {ev.object_id} (state {ev.node}): {ev.outcome}", name),
                )
            )
        elif isinstance(ev, PushMade):
            text = f"push {' + '.join(ev.chain)} by {math.hypot(*ev.shift):.3f}"
            out.append((LOG_TOPIC, self._log(text, name)))
        elif isinstance(ev, PullMade):
            text = f"pull {ev.object_id} by {math.hypot(*ev.shift):.3f}"
            out.append((LOG_TOPIC, self._log(text, name)))
        elif isinstance(ev, ShoveAsideCall):
            self._line(self._entity(update, "W"), list(ev.w), 1, "#ff7f0e", 1.5)
            out.append(
                (
                    LOG_TOPIC,
                    self._log(f"shove_aside {ev.object_id} (depth {ev.depth}): {ev.outcome}", name),
                )
            )
        elif isinstance(ev, ObjectMoved) and self.scene is not None:
            obj = next(o for o in self.scene["objects"] if o["id"] == ev.object_id)
            self._object(update, obj, ev.path[-1])
        elif isinstance(ev, LocalMoveAttempt):
            out.append((LOG_TOPIC, self._log(f"L on {ev.edge}: {ev.outcome}", name)))
        elif isinstance(ev, RunResult):
            plan = [p for m in ev.plan if m.kind == "robot" for p in m.path]
            if plan:
                self._line(self._entity(update, "plan"), plan, 0, "#1f5fd6", 3.0)
            cost = f", cost {ev.cost['total']:.3f}" if ev.status == "success" else ""
            out.append((LOG_TOPIC, self._log(f"result: {ev.status}{cost}", name)))
        if update.entities:
            out.insert(0, (SCENE_TOPIC, update))
        return out

    def _robot(self, update: Any, at: tuple[float, float]) -> None:
        ent = self._entity(update, "robot")
        cyl = ent.cylinders.add()
        cyl.pose.position.x, cyl.pose.position.y = float(at[0]), float(at[1])
        cyl.pose.orientation.w = 1.0
        cyl.size.x = cyl.size.y = 2 * self.radius
        cyl.size.z = 0.05
        cyl.bottom_scale = cyl.top_scale = 1.0
        _paint(cyl.color, "#1f5fd6", 0.6)
        if len(self.trail) > 1:
            self._line(self._entity(update, "trail"), self.trail, 0, "#1f5fd6", 1.0)

    def _subgoals(self, update: Any) -> None:
        """The subgoals coloured by node cost (green cheap, red dear), as rerun does."""
        ent = self._entity(update, "subgoals")
        f_max = max((f for f in self.node_cost.values() if math.isfinite(f)), default=0.0)
        for n, (x, y) in sorted(self.positions.items()):
            s = ent.spheres.add()
            s.pose.position.x, s.pose.position.y = float(x), float(y)
            s.pose.orientation.w = 1.0
            s.size.x = s.size.y = s.size.z = 0.15 * max(self.radius, 0.1)
            r, g, b, _a = cost_colour(self.node_cost.get(n, 0.0), f_max)
            _paint(s.color, f"#{r:02x}{g:02x}{b:02x}", 0.8)

    def _graph(self, update: Any) -> None:
        live = [e for e in self.edges if e not in self.deleted and e[::-1] not in self.deleted]
        for eid, edges, colour in (
            ("graph", live, "#bbbbbb"),
            ("deleted", self.deleted, "#d62728"),
        ):
            pos = self.graph_pos
            pts = [pos[n] for e in edges if e[0] in pos and e[1] in pos for n in e]
            self._line(self._entity(update, eid), pts, 2, colour, 1.0)


def view_schemas(topics: tuple[str, ...]) -> dict[str, tuple[str, bytes]]:
    """Each view topic's schema: its name and its protobuf file descriptor set."""
    from foxglove_schemas_protobuf.Log_pb2 import Log as FoxLog
    from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

    kinds: dict[str, Any] = {SCENE_TOPIC: SceneUpdate, LOG_TOPIC: FoxLog}
    return {t: (kinds[t].DESCRIPTOR.full_name, schema_set(kinds[t].DESCRIPTOR)) for t in topics}


class ViewWriter:
    """The view drawn event by event into an MCAP writer: its two channels, protobuf, with
    a sequence of their own (the run's log, beside the record; ``export foxglove``)."""

    def __init__(self, writer: Any) -> None:
        self.writer = writer
        self.view = View()
        self.channels = {
            topic: writer.register_channel(
                topic=topic,
                message_encoding="protobuf",
                schema_id=writer.register_schema(name=name, encoding="protobuf", data=data),
            )
            for topic, (name, data) in view_schemas((SCENE_TOPIC, LOG_TOPIC)).items()
        }
        self.sequence = 0

    def emit(self, event: Event, t: int) -> None:
        """Draw ``event`` at log time ``t``."""
        for topic, msg in self.view.draw(event):
            self.writer.add_message(
                self.channels[topic],
                log_time=t,
                publish_time=t,
                data=msg.SerializeToString(),
                sequence=self.sequence,
            )
            self.sequence += 1
