"""The rerun drawing of a run: events to rerun archetypes on a recording stream, for the live
sink and for the replay of a log alike. What it reads of the run comes from the shared fold
(``movplan.run_state``); what it draws is listed in ``HANDLERS``."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from movplan.confinement import confined_outlines
from movplan.events import (
    AlwaysCovered,
    CandidateSequence,
    ClearTask,
    DijkstraRun,
    EdgeDeleted,
    EdgesAdded,
    Event,
    GridBuilt,
    LocalMoveAttempt,
    LocalMoveStarted,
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
    SubgoalPromoted,
    SubgoalSampled,
    TaskRoute,
    VoronoiBuilt,
    VoronoiEdgesDeleted,
    VoronoiObjectsDeleted,
    VoronoiPath,
)
from movplan.run_state import RunState

from . import style
from .style import cost_colour

Point = tuple[float, float]
#: text-log lines and stats rows buffered before they go out as columns; small enough that
#: a live viewer still follows the run
SERIES_BATCH = 32
#: rows buffered for a file, which no one watches until it is complete
FILE_BATCH = 4096


def to_view(p: Point | list[float]) -> list[float]:
    """A point as logged: the scene's own coordinates (y up comes from the view, see
    ``Y_UP``), so hovering shows the scene's numbers."""
    return [float(p[0]), float(p[1])]


#: rerun's 2D views grow y downward; the paper's figures and the scenes y upward. The
#: transform of ``/world`` mirrors y once, in the view, and every entity keeps the scene's
#: coordinates.
Y_UP = rr.Transform3D(mat3x3=[[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]])
#: the robot's trail keeps at most this many points a row (evenly thinned beyond)
TRAIL_POINTS = 2000


def _view(points: Any) -> np.ndarray:
    """``to_view`` for a whole array of points at once (rerun converts arrays far faster than
    nested lists)."""
    out: np.ndarray = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    return out


#: the objects' fills: a raster of this many pixels across the workspace (at most 4 MB of
#: RGBA however many objects), under the outlines
FILL_PIXELS = 1024
FILL_ORDER = -10.0
FILL_ALPHA = 170


def fill_image(
    parts: list[Any], pixel: float, shade: list[int]
) -> tuple[np.ndarray, tuple[float, float]] | None:
    """An object's parts as an RGBA image of ``pixel``-sized squares (its shade where a
    pixel's centre is inside a part, clear elsewhere), row v at y = origin y + v pixels: rerun
    2D views draw no filled polygon (0.41), but draw images."""
    import shapely

    shape = shapely.union_all([shapely.Polygon(p) for p in parts])
    x0, y0, x1, y1 = shape.bounds
    nx = max(1, math.ceil((x1 - x0) / pixel))
    ny = max(1, math.ceil((y1 - y0) / pixel))
    xs = x0 + (np.arange(nx) + 0.5) * pixel
    ys = y0 + (np.arange(ny) + 0.5) * pixel
    xx, yy = np.meshgrid(xs, ys)
    inside = shapely.contains_xy(shape, xx, yy)
    if not inside.any():
        return None
    image = np.zeros((ny, nx, 4), dtype=np.uint8)
    image[inside] = [*shade[:3], FILL_ALPHA]
    return image, (float(x0), float(y0))


def _closed(poly: Any) -> np.ndarray:
    """A polygon as a closed strip in view coordinates."""
    return _view([*poly, poly[0]])


@functools.cache
def blueprint() -> rrb.Blueprint:
    # a white page, as in the paper's figures, so black means immovable
    return rrb.Blueprint(
        rrb.Horizontal(
            # the view's frame is the root, so the transform of /world (Y_UP) applies
            rrb.Spatial2DView(
                origin="/", contents="/world/**", name="workspace", background=[255, 255, 255]
            ),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="/stats/lengths", name="robot path and work"),
                rrb.TimeSeriesView(origin="/stats/counts", name="counters"),
                rrb.TextLogView(origin="/log", name="stages"),
                row_shares=[1, 1, 1],
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline="step", play_state="following"),
        collapse_panels=True,
    )


class RerunDrawer:
    """Turns events into rerun archetypes on a given recording stream."""

    def __init__(self, rec: rr.RecordingStream, live: bool = True) -> None:
        self.rec = rec
        # a live viewer gets the robot at every slide; a file gets everything in few calls
        self._series_batch = SERIES_BATCH if live else FILE_BATCH
        self._robot_batch = 1 if live else FILE_BATCH
        #: the run as its events tell it so far: the one fold every consumer reads
        self.run = RunState()
        self.radius = 0.0
        self._named = False
        self._w_shown = False
        self._step = 0
        self._time_set = -1
        self._texts: list[tuple[int, str, str]] = []
        self._rows: list[tuple[int, list[float]]] = []
        self._where = np.zeros((0, 2))
        self._slides: list[tuple[int, Point, tuple[Point, ...]]] = []
        #: each object's convex parts, from the scene
        self._objects: list[Any] = []
        self._reached: list[tuple[int, list[int]]] = []
        self._moved: set[str] = set()
        self._trail: list[Point] = []

    def log(self, path: str, *args: Any, static: bool = False) -> None:
        # most events draw nothing: move the timeline only for those that do
        if not static and self._time_set != self._step:
            self.rec.set_time("step", sequence=self._step)
            self._time_set = self._step
        self.rec.log(path, args[0], *args[1:], static=static)

    def text(self, msg: str, level: str = "INFO") -> None:
        self._texts.append((self._step, msg, level))
        if len(self._texts) >= self._series_batch:
            self.flush_series()

    def flush_series(self) -> None:
        """Send the buffered text log and time series as columns: one call for many rows
        where one ``log`` a row would cost a call each."""
        if self._texts:
            steps, texts, levels = zip(*self._texts, strict=True)
            self.rec.send_columns(
                "/log",
                indexes=[rr.TimeColumn("step", sequence=list(steps))],
                columns=rr.TextLog.columns(text=list(texts), level=list(levels)),
            )
            self._texts = []
        self.flush_robot()
        if self._rows:
            steps, values = zip(*self._rows, strict=True)
            table = np.array(values)
            # lengths and counts apart: a count of 40 would flatten a length of 3
            for path, cols in (("/stats/lengths", table[:, :2]), ("/stats/counts", table[:, 2:])):
                self.rec.send_columns(
                    path,
                    indexes=[rr.TimeColumn("step", sequence=list(steps))],
                    # each row holds one value per series
                    columns=rr.Scalars.columns(scalars=cols.ravel()).partition(
                        [cols.shape[1]] * len(cols)
                    ),
                )
            self._rows = []

    def flush_robot(self) -> None:
        """Send the buffered slides (the robot's disk and trail) and reached subgoals."""
        if self._slides:
            steps, ends, paths = zip(*self._slides, strict=True)
            trails = []
            for path in paths:
                # the trail so far: every slide's path, joined
                self._trail.extend(path if not self._trail else path[1:])
                pts = _view(self._trail)
                if len(pts) > TRAIL_POINTS:
                    pts = pts[np.linspace(0, len(pts) - 1, TRAIL_POINTS).astype(int)]
                trails.append(pts)
            self.rec.send_columns(
                "/world/robot",
                indexes=[rr.TimeColumn("step", sequence=list(steps))],
                columns=[
                    *rr.Ellipses2D.columns(
                        centers=_view(ends), half_sizes=np.full((len(ends), 2), self.radius)
                    ),
                    *rr.LineStrips2D.columns(strips=trails),
                ],
            )
            self._slides = []
        if self._reached:
            steps, sets = zip(*self._reached, strict=True)
            self.rec.send_columns(
                "/world/graph/reached",
                indexes=[rr.TimeColumn("step", sequence=list(steps))],
                columns=rr.Points2D.columns(
                    positions=_view([self.run.positions[n] for nodes in sets for n in nodes]),
                    radii=np.full(sum(len(nodes) for nodes in sets), 0.09),
                    colors=np.tile(
                        np.array([30, 120, 255, 255], np.uint8), (sum(map(len, sets)), 1)
                    ),
                ).partition([len(nodes) for nodes in sets]),
            )
            self._reached = []

    def draw(self, ev: Event) -> None:
        self._step = ev.step
        self.run.apply(self.run.seq + 1, ev)
        HANDLERS[type(ev)](self, ev)

    def on_RunManifest(self, ev: RunManifest) -> None:
        self.text(
            f"run of {ev.scene_name} ({ev.scene_digest[:19]}), seed {ev.seed}, "
            f"movplan {ev.movplan_version}"
        )

    def on_SceneLoaded(self, ev: SceneLoaded) -> None:
        doc = ev.document
        lo, hi = doc["workspace"]["min"], doc["workspace"]["max"]
        border = [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]
        self.log("/world", Y_UP, static=True)
        self.log(
            "/world/border",
            rr.LineStrips2D([_closed(border)], colors=[[0, 0, 0, 255]], radii=0.06),
            static=True,
        )
        weights = [o["weight"] for o in doc["objects"] if o.get("movable", True)]
        w_min, w_max = min(weights, default=1.0), max(weights, default=1.0)
        pixel = max(hi[0] - lo[0], hi[1] - lo[1]) / FILL_PIXELS
        self._objects = doc["objects"]
        for o in doc["objects"]:
            w = o["weight"] if o.get("movable", True) else math.inf
            shade = style.weight_rgba(w, w_min, w_max)
            filled = fill_image(o["parts"], pixel, shade)
            if filled is not None:
                image, origin = filled
                # a child of the object's entity: its translation moves the fill too
                self.log(
                    f"/world/objects/{o['id']}/fill",
                    rr.Image(image, color_model="RGBA", draw_order=FILL_ORDER),
                    rr.Transform3D(translation=[*origin, 0.0], scale=[pixel, pixel, 1.0]),
                    static=True,
                )
            label = o["id"] if not math.isfinite(w) else f"{o['id']} (w {w:g})"
            self.log(
                f"/world/objects/{o['id']}/shape",
                rr.LineStrips2D(
                    [_closed(p) for p in o["parts"]],
                    colors=[shade],
                    radii=0.07 if not math.isfinite(w) else 0.045,
                    labels=[label] + [""] * (len(o["parts"]) - 1),
                ),
                static=True,
            )
        robot = doc["robot"]
        self.radius = float(robot["radius"])
        self.log(
            "/world/start_goal",
            rr.Points2D(
                [to_view(robot["start"]), to_view(robot["goal"])],
                radii=0.12,
                colors=[[30, 120, 255, 255], [255, 140, 0, 255]],
                labels=["s", "t"],
            ),
            static=True,
        )
        # the robot at s, with the styles its slides (sent as columns, positions only) keep
        self.log(
            "/world/robot",
            self._disk(tuple(robot["start"])),
            rr.LineStrips2D.from_fields(colors=[[30, 120, 255, 200]], radii=0.025),
        )

    def _disk(self, p: Point) -> rr.Ellipses2D:
        return rr.Ellipses2D(
            centers=[to_view(p)],
            half_sizes=[[self.radius, self.radius]],
            colors=[[30, 120, 255, 255]],
            line_radii=0.04,
        )

    def on_GridBuilt(self, ev: GridBuilt) -> None:
        self.text(f"grid {ev.nx} x {ev.ny} cells of {ev.cell_size:g}")

    def on_SubgoalSampled(self, ev: SubgoalSampled) -> None:
        """Kept by the fold; drawn with the graph's edges, all subgoals in one call."""

    def _strips(self, edges: Any) -> np.ndarray:
        """Edges (u, v, ...) as two-point strips in view coordinates."""
        ends = np.array([(e[0], e[1]) for e in edges], dtype=np.intp).reshape(-1, 2)
        out: np.ndarray = self._where[ends]
        return out

    def on_EdgesAdded(self, ev: EdgesAdded) -> None:
        positions, costs = self.run.positions, self.run.node_cost
        nodes = sorted(positions)
        # node positions by id, for drawing edges and paths as arrays
        self._where = np.zeros((max(nodes, default=-1) + 1, 2))
        for n in nodes:
            self._where[n] = positions[n]
        f_max = max(costs.values(), default=0.0)
        self.log(
            "/world/graph/subgoals",
            rr.Points2D(
                self._where[nodes],
                radii=0.06,
                colors=np.array([cost_colour(costs[n], f_max) for n in nodes], np.uint8),
            ),
        )
        self.log(
            "/world/graph/edges",
            rr.LineStrips2D(self._strips(ev.edges), colors=[[150, 150, 150, 90]], radii=0.01),
        )
        self.text(f"subgoal graph: {len(nodes)} nodes, {len(ev.edges)} edges")

    def on_DijkstraRun(self, ev: DijkstraRun) -> None:
        self.text(f"Dijkstra ({ev.kind}): settled {ev.settled}, changed {len(ev.changed)}")

    def on_CandidateSequence(self, ev: CandidateSequence) -> None:
        self.log(
            "/world/candidate",
            rr.LineStrips2D(
                [_view([self.run.positions[n] for n in ev.nodes])],
                colors=[style.CANDIDATE],
                radii=0.05,
            ),
        )
        self.text(f"candidate sequence of {len(ev.nodes)} subgoals, cost {ev.cost:.3f}")

    def on_LocalMoveStarted(self, ev: LocalMoveStarted) -> None:
        """Counted by the fold; the robot is drawn where the slide that follows ends."""

    def on_SlideProgress(self, ev: SlideProgress) -> None:
        # the disk where the slide ends and its trail, sent as columns with the series:
        # rerun's per-call cost is what adds up
        self._slides.append((self._step, ev.path[-1], ev.path))
        if len(self._slides) >= self._robot_batch:
            self.flush_robot()

    def on_ShoveAsideCall(self, ev: ShoveAsideCall) -> None:
        if ev.from_object is None:
            self._w_shown = True
            self.log(
                "/world/W",
                rr.LineStrips2D(
                    [_closed(list(ev.w))], colors=[[255, 120, 0, 255]], radii=0.03, labels=["W"]
                ),
            )
        self.text(
            f"shove_aside depth {ev.depth}: {ev.object_id} away from "
            f"{ev.from_object or 'W'}: {ev.outcome}",
            "DEBUG",
        )

    def on_ObjectMoved(self, ev: ObjectMoved) -> None:
        self._moved.add(ev.object_id)
        dx, dy = ev.path[-1]
        self.log(f"/world/objects/{ev.object_id}", rr.Transform3D(translation=[dx, dy, 0.0]))

    def on_LocalMoveAttempt(self, ev: LocalMoveAttempt) -> None:
        if self._w_shown:
            self.log("/world/W", rr.Clear(recursive=False))
            self._w_shown = False
        self.text(
            f"L {ev.edge[0]} -> {ev.edge[1]}: {ev.outcome} ({ev.slide_steps} slide steps, "
            f"{ev.shove_rounds} shove rounds)",
            "INFO" if ev.outcome == "reached" else "WARN",
        )
        self._stats()

    def on_EdgeDeleted(self, ev: EdgeDeleted) -> None:
        self.log(
            "/world/graph/deleted",
            rr.LineStrips2D(self._strips(self.run.deleted), colors=[style.DELETED], radii=0.03),
        )
        self._stats()

    def on_SubgoalPromoted(self, ev: SubgoalPromoted) -> None:
        # every subgoal reached so far, a row per promotion, sent as columns with the series
        self._reached.append((self._step, list(self.run.reached)))
        if len(self._reached) >= self._robot_batch:
            self.flush_robot()
        self._stats()

    def _stats(self) -> None:
        # one row per series group: rerun's per-call cost, not the data, is what adds up
        counts = self.run.counts
        if not self._named:
            self.log("/stats/lengths", rr.SeriesLines(names=["robot_length", "work"]), static=True)
            self.log("/stats/counts", rr.SeriesLines(names=list(STAT_COUNTS)), static=True)
            self._named = True
        values = [self.run.robot_length, self.run.work, *(float(counts[k]) for k in STAT_COUNTS)]
        self._rows.append((self._step, values))
        if len(self._rows) >= self._series_batch:
            self.flush_series()

    def on_RunResult(self, ev: RunResult) -> None:
        paths = [_view(m.path) for m in ev.plan if m.kind == "robot"]
        if paths:
            self.log("/world/plan", rr.LineStrips2D(paths, colors=[[200, 0, 120, 255]], radii=0.04))
        for oid, (dx, dy) in ev.final_offsets.items():
            # an object never moved is still where the scene put it
            if oid in self._moved or dx or dy:
                self.log(f"/world/objects/{oid}", rr.Transform3D(translation=[dx, dy, 0.0]))
        self._stats()
        # a run without a plan has no cost: its zero would read as a free plan
        cost = (
            f", cost {ev.cost['total']:.3f} (robot {ev.cost['robot_length']:.3f}"
            f" + work {ev.cost['work']:.3f})"
            if ev.status == "success"
            else ""
        )
        self.text(f"result: {ev.status}{cost}", "INFO" if ev.status == "success" else "WARN")
        self.flush_series()

    def on_VoronoiBuilt(self, ev: VoronoiBuilt) -> None:
        nodes = np.asarray(ev.nodes, dtype=np.float64).reshape(-1, 2)
        ends = np.array([(u, v) for u, v, _ in ev.edges], dtype=np.intp).reshape(-1, 2)
        strips: Any = nodes[ends]
        self.log(
            "/world/voronoi/diagram",
            rr.LineStrips2D(strips, colors=[style.VORONOI], radii=0.015),
        )
        self.log("/world/voronoi/deleted", rr.LineStrips2D([]))
        self.text(
            f"Voronoi diagram {ev.level} around {len(ev.objects)} objects: "
            f"{len(ev.nodes)} nodes, {len(ev.edges)} edges"
        )

    def on_VoronoiEdgesDeleted(self, ev: VoronoiEdgesDeleted) -> None:
        d = self.run.diagram
        if d is not None:
            nodes = np.asarray(d.nodes, dtype=np.float64).reshape(-1, 2)
            ends = np.array(self.run.diagram_deleted, dtype=np.intp).reshape(-1, 2)
            strips: Any = nodes[ends]
            self.log(
                "/world/voronoi/deleted",
                rr.LineStrips2D(strips, colors=[style.DELETED], radii=0.03),
            )
        (ax, ay), (bx, by) = ev.stretch
        where = "on an earlier diagram" if ev.carried else "on the last path"
        self.text(
            f"Voronoi: L failed {where} from ({ax:.2f}, {ay:.2f}) to ({bx:.2f}, {by:.2f}); "
            f"{len(ev.edges)} edge(s) of diagram {ev.level} deleted"
        )

    def on_VoronoiPath(self, ev: VoronoiPath) -> None:
        self.log(
            "/world/candidate",
            rr.LineStrips2D([_view(ev.points)], colors=[style.CANDIDATE], radii=0.05),
        )
        self.text(
            f"Voronoi path {ev.rank} of diagram {ev.level}: length {ev.length:.3f}, "
            f"{len(ev.nodes)} subgoals"
        )

    def on_VoronoiObjectsDeleted(self, ev: VoronoiObjectsDeleted) -> None:
        self.text(
            f"Voronoi: the next diagram leaves out {', '.join(ev.objects)} (weight {ev.weight:g})"
        )

    def on_ObjectConfined(self, ev: ObjectConfined) -> None:
        outlines = confined_outlines(self._objects, ev.object_id, ev.hull)
        if outlines:
            self.log(
                "/world/confined",
                rr.LineStrips2D(
                    [_view(o) for o in outlines],
                    colors=[style.DELETED],
                    radii=0.05,
                    labels=[f"{ev.object_id}, wherever it goes"] + [""] * (len(outlines) - 1),
                ),
            )
        self.text(
            f"no plan: {ev.object_id} stands between the robot and the goal wherever it can "
            f"be pushed ({len(ev.hull)}-corner hull of offsets, {ev.cells} cells examined)",
            "WARN",
        )

    def on_AlwaysCovered(self, ev: AlwaysCovered) -> None:
        self.log(
            f"/world/always_covered/{ev.object_id}",
            rr.LineStrips2D(
                [_view([*a, a[0]]) for a in ev.areas],
                colors=[style.COVERED],
                radii=0.03,
                labels=[f"{ev.object_id}, wherever it goes"] + [""] * (len(ev.areas) - 1),
            ),
        )
        self.text(
            f"{ev.object_id} stands in {len(ev.areas)} area(s) wherever it can be pushed: "
            "every route keeps out of them"
        )

    def on_TaskRoute(self, ev: TaskRoute) -> None:
        if ev.path:
            self.log(
                "/world/candidate",
                rr.LineStrips2D([_view(ev.path)], colors=[style.CANDIDATE], radii=0.04),
            )
        crossing = ", ".join(ev.blockers) or "nothing"
        cost = f"cost {ev.cost:.3f}, crossing {crossing}" if ev.cost is not None else "no route"
        self.text(f"task state {ev.node} (from {ev.parent}): {cost}", "DEBUG")

    def on_ClearTask(self, ev: ClearTask) -> None:
        self.text(
            f"clear {ev.object_id} from state {ev.node}: {ev.outcome}, "
            f"{len(ev.children)} states ({ev.candidates} pushes evaluated)",
            "WARN" if ev.outcome == "cannot_clear" else "INFO",
        )
        self._stats()

    def _arrow(self, contact: Point, shift: Point, color: Any, label: str) -> None:
        """A push's or a pull's arrow: from the contact, by the shift."""
        self.log(
            "/world/push",
            rr.Arrows2D(
                origins=[to_view(contact)],
                vectors=[list(shift)],
                colors=[color],
                radii=0.03,
                labels=[label],
            ),
        )

    def on_PushMade(self, ev: PushMade) -> None:
        self._arrow(ev.contact, ev.shift, style.PUSH, " + ".join(ev.chain))
        self.text(
            f"push {' + '.join(ev.chain)} (weight {ev.chain_weight:g}) by "
            f"{math.hypot(*ev.shift):.3f} to state {ev.node}"
        )

    def on_PullMade(self, ev: PullMade) -> None:
        self._arrow(ev.contact, ev.shift, style.PULL, f"pull {ev.object_id}")
        self.text(
            f"pull {ev.object_id} (weight {ev.weight:g}) by "
            f"{math.hypot(*ev.shift):.3f} to state {ev.node}"
        )

    def on_RobotMoved(self, ev: RobotMoved) -> None:
        # drawn as a slide is: the disk where it ends, the trail so far
        self._slides.append((self._step, ev.path[-1], ev.path))
        if len(self._slides) >= self._robot_batch:
            self.flush_robot()


#: the counts of the fold drawn as time series
STAT_COUNTS = ("local_calls", "deletions", "shove_aside_calls")

#: how the drawer draws each event type: every one has an entry (a test holds it to
#: EVENT_TYPES, so a new event cannot be silently left out of the view)
HANDLERS: dict[type[Event], Callable[[RerunDrawer, Any], None]] = {
    RunManifest: RerunDrawer.on_RunManifest,
    SceneLoaded: RerunDrawer.on_SceneLoaded,
    GridBuilt: RerunDrawer.on_GridBuilt,
    SubgoalSampled: RerunDrawer.on_SubgoalSampled,
    EdgesAdded: RerunDrawer.on_EdgesAdded,
    DijkstraRun: RerunDrawer.on_DijkstraRun,
    CandidateSequence: RerunDrawer.on_CandidateSequence,
    LocalMoveStarted: RerunDrawer.on_LocalMoveStarted,
    LocalMoveAttempt: RerunDrawer.on_LocalMoveAttempt,
    SlideProgress: RerunDrawer.on_SlideProgress,
    ShoveAsideCall: RerunDrawer.on_ShoveAsideCall,
    ObjectMoved: RerunDrawer.on_ObjectMoved,
    EdgeDeleted: RerunDrawer.on_EdgeDeleted,
    SubgoalPromoted: RerunDrawer.on_SubgoalPromoted,
    VoronoiBuilt: RerunDrawer.on_VoronoiBuilt,
    VoronoiPath: RerunDrawer.on_VoronoiPath,
    VoronoiEdgesDeleted: RerunDrawer.on_VoronoiEdgesDeleted,
    VoronoiObjectsDeleted: RerunDrawer.on_VoronoiObjectsDeleted,
    ObjectConfined: RerunDrawer.on_ObjectConfined,
    AlwaysCovered: RerunDrawer.on_AlwaysCovered,
    TaskRoute: RerunDrawer.on_TaskRoute,
    ClearTask: RerunDrawer.on_ClearTask,
    PushMade: RerunDrawer.on_PushMade,
    PullMade: RerunDrawer.on_PullMade,
    RobotMoved: RerunDrawer.on_RobotMoved,
    RunResult: RerunDrawer.on_RunResult,
}
