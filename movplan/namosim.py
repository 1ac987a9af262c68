"""namosim's SVG scenarios in and out: ``import_svg`` reads one into a ``movplan.scene/1``
document, ``export_svg`` writes a scene as one namosim can run.

namosim's conventions, as its scenario files and documentation use them: every geometry is
an SVG ``path`` with an ``id``; ``type="wall"`` marks a static obstacle, ``type="movable"`` a
movable one; a ``<namo_config>`` child of the root lists the agents (``<agent agent_id>``)
and their goals (``<goal goal_id>``), each the id of a path giving the robot's outline at its
start and at its goal; user units are centimetres (namosim converts them to metres); y
points down, as in all SVG. The import keeps movplan's y up, so the picture stays upright.

What the import does with them, each rule recorded in the scene's ``description`` and its
``x-namosim-import`` block:

- curves (cubic and quadratic Béziers, elliptical arcs, circles) are flattened into chords no
  farther than ``tolerance`` metres from the curve;
- walls are unioned, one immovable object per connected piece (namosim's walls overlap at
  their corners; movplan's objects may not), and every object is split into convex parts
  (:mod:`movplan.geometry.decompose`);
- the robot is a disk about its outline's centroid, of the circumscribed radius (namosim
  also inflates by it); the goal is the goal outline's centroid;
- weights, which namosim does not have: ``area`` (area in m² times ``density``), ``flat``
  (every movable ``flat_weight``) or ``attr`` (each movable's ``data-weight`` attribute);
- the first agent and its first goal are imported (``robot`` picks another agent); other
  agents and goals are left out and listed;
- the workspace is the drawing's viewBox, widened to hold every shape; ``cell_size`` is the
  robot radius: a passage the robot fits through with a little room then holds whole cells,
  so its subgoal samples are admissible (with cells of the robot's diameter, as the
  Moghaddam conversion chose, a passage barely wider than the robot holds none, and
  ``1_robot_2_goals`` has no path on seeds 0..2; with the radius every corpus scenario is
  solved on seeds 0..2).

``export_svg`` also writes a ``<movplan_scene>`` element (the name, the planner settings and
the push capacity, which namosim has no place for and ignores); the import reads it back, so
``import_svg(export_svg(s))`` is ``s`` up to the flattening tolerance.

Anything else is refused with the element's id: an image, an unknown ``type``, a path that
is neither an obstacle nor a listed robot or goal, an outline that encloses no area.
"""

from __future__ import annotations

import io
import json
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from .errors import SceneError
from .scene_checks import FORMAT
from .version import __version__

#: namosim: "all units in your SVG geometry file [are] in CENTIMETERs"
METRES_PER_UNIT = 0.01
#: how far a flattened curve may stray from the curve, in metres
FLATTEN_TOLERANCE = 0.002
#: the subgoal cell's side, in robot radii (see the module docstring)
CELLS_PER_RADIUS = 1.0
WeightRule = Literal["area", "flat", "attr"]
WEIGHT_RULES: tuple[str, ...] = ("area", "flat", "attr")
#: subdivisions of a curve before flatness is trusted (an S-curve's midpoint can sit on
#: its chord)
_MIN_DEPTH = 2
_MAX_DEPTH = 16


@dataclass(frozen=True, slots=True)
class ImportOptions:
    weight_rule: WeightRule = "area"
    density: float = 1.0
    flat_weight: float = 1.0
    robot: str | None = None
    metres_per_unit: float = METRES_PER_UNIT
    tolerance: float = FLATTEN_TOLERANCE


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


@dataclass(frozen=True, slots=True)
class _Agents:
    order: list[str]
    goals: dict[str, list[str]]
    cell_size_cm: str | None


def _namo_config(root: ET.Element, source: str) -> _Agents:
    configs = [e for e in root if _local(e.tag) == "namo_config"]
    if not configs:
        raise SceneError(
            source,
            [
                "no <namo_config> element: not a namosim SVG scenario (namosim's YAML "
                "scenarios keep their map in a raster image, which this importer does not read)"
            ],
        )
    order: list[str] = []
    goals: dict[str, list[str]] = {}
    for agent in configs[0].iter():
        if _local(agent.tag) != "agent":
            continue
        aid = agent.get("agent_id")
        if not aid:
            raise SceneError(source, ["<namo_config>: an <agent> without agent_id"])
        order.append(aid)
        goals[aid] = [g.get("goal_id", "") for g in agent if _local(g.tag) == "goal"]
    if not order:
        raise SceneError(source, ["<namo_config>: no <agent>, so no robot to plan for"])
    return _Agents(order, goals, configs[0].get("cell_size_cm"))


def _flatten(shape: Any, tol: float) -> list[list[tuple[float, float]]]:
    """The shape's closed rings, curves cut into chords within ``tol`` (in its own units)."""
    from svgelements import Close, Line, Move

    rings: list[list[tuple[float, float]]] = []
    ring: list[tuple[float, float]] = []

    def add(p: Any) -> None:
        q = (float(p[0]), float(p[1]))
        if not ring or q != ring[-1]:
            ring.append(q)

    def curve(seg: Any, t0: float, t1: float, p0: Any, p1: Any, depth: int) -> None:
        tm = (t0 + t1) / 2
        pm = seg.point(tm)
        dx, dy = p1[0] - p0[0], p1[1] - p0[1]
        chord = math.hypot(dx, dy)
        off = (
            abs(dx * (pm[1] - p0[1]) - dy * (pm[0] - p0[0])) / chord
            if chord > 0
            else math.hypot(pm[0] - p0[0], pm[1] - p0[1])
        )
        if depth >= _MAX_DEPTH or (depth >= _MIN_DEPTH and off <= tol):
            add(p1)
            return
        curve(seg, t0, tm, p0, pm, depth + 1)
        curve(seg, tm, t1, pm, p1, depth + 1)

    for seg in shape.segments():
        if isinstance(seg, Move):
            if len(ring) >= 3:
                rings.append(ring)
            ring = []
            add(seg.end)
        elif isinstance(seg, Close):
            if len(ring) >= 3:
                rings.append(ring)
            ring = []
        elif isinstance(seg, Line):
            if not ring:
                add(seg.start)
            add(seg.end)
        else:
            if not ring:
                add(seg.start)
            curve(seg, 0.0, 1.0, seg.start, seg.end, 0)
    if len(ring) >= 3:
        rings.append(ring)
    for r in rings:
        if len(r) > 1 and r[0] == r[-1]:
            r.pop()
    return rings


def _polygon(rings: list[list[tuple[float, float]]]) -> Any:
    """The area the rings enclose under the even-odd rule, made valid."""
    import shapely

    geom = shapely.Polygon()
    for r in rings:
        if len(r) >= 3:
            geom = geom.symmetric_difference(shapely.make_valid(shapely.Polygon(r)))
    return shapely.make_valid(geom)


def _polygons(geom: Any) -> list[Any]:
    import shapely

    return [g for g in shapely.get_parts(geom) if g.geom_type == "Polygon" and g.area > 0]


def import_svg(
    data: bytes, source: str = "<svg>", options: ImportOptions | None = None
) -> dict[str, Any]:
    """A namosim SVG scenario as a ``movplan.scene/1`` document (checked by the caller with
    ``parse_scene``). Raises :class:`SceneError` naming the element it cannot map."""
    import shapely
    from svgelements import SVG, Matrix, Shape, SVGImage, SVGText

    from .geometry.decompose import convex_parts

    opt = options or ImportOptions()
    name = Path(source).stem or "namosim"
    try:
        root = ET.fromstring(data)
    except ET.ParseError as exc:
        raise SceneError(source, [f"not well-formed XML: {exc}"]) from None
    if _local(root.tag) != "svg":
        raise SceneError(source, [f"the root element is <{_local(root.tag)}>, not <svg>"])
    agents = _namo_config(root, source)
    # namosim's attributes by element id, namespace prefixes dropped (one file of theirs
    # writes namo:type="movable" for type="movable")
    attrs: dict[str, dict[str, str]] = {}
    for e in root.iter():
        eid = e.get("id")
        if eid:
            attrs[eid] = {_local(key): value for key, value in e.attrib.items()}
    robot_id = opt.robot or agents.order[0]
    if robot_id not in agents.goals:
        raise SceneError(
            source, [f"--robot {robot_id!r}: not an agent here ({', '.join(agents.order)})"]
        )
    if not agents.goals[robot_id] or not agents.goals[robot_id][0]:
        raise SceneError(source, [f"agent {robot_id!r} has no <goal goal_id> in <namo_config>"])
    goal_id = agents.goals[robot_id][0]
    others = [a for a in agents.order if a != robot_id]
    left_out = others + [g for a in agents.order for g in agents.goals[a] if g != goal_id]

    try:
        svg = SVG.parse(io.BytesIO(data), reify=True)
    except Exception as exc:  # svgelements raises whatever its parsers meet
        raise SceneError(source, [f"not a readable SVG: {exc}"]) from None
    vb = svg.viewbox
    if vb is None or not (vb.width and vb.height) or vb.width <= 0 or vb.height <= 0:
        raise SceneError(source, ["<svg>: no viewBox with a positive size"])
    m = Matrix(svg.viewbox_transform) if svg.viewbox_transform else Matrix()
    sx = math.hypot(m.a, m.b)
    sy = math.hypot(m.c, m.d)
    inv = ~m
    k = opt.metres_per_unit
    # y mirrored about the viewBox's middle, so the viewBox maps onto itself: namosim's
    # [0, W] x [0, H] stays [0, W] x [0, H] metres, and an exported scene comes back where
    # it was
    mirror = 2 * float(vb.y) + float(vb.height)

    def metres(p: tuple[float, float]) -> tuple[float, float]:
        ux = inv.a * p[0] + inv.c * p[1] + inv.e
        uy = inv.b * p[0] + inv.d * p[1] + inv.f
        return (ux * k, (mirror - uy) * k)

    tol_px = opt.tolerance / k * min(sx, sy)
    walls: list[tuple[str, Any]] = []
    movables: list[tuple[str, Any, Any]] = []
    outlines: dict[str, Any] = {}
    ignored_text = 0
    for n, el in enumerate(svg.elements()):
        eid = el.id if getattr(el, "id", None) else f"<{type(el).__name__.lower()} #{n}>"
        if isinstance(el, SVGImage):
            raise SceneError(
                source, [f"element {eid!r}: an image (a raster map) cannot be imported"]
            )
        if isinstance(el, SVGText):
            ignored_text += 1
            continue
        if not isinstance(el, Shape):
            continue
        kind = attrs.get(eid, {}).get("type")
        listed = eid in agents.goals or any(eid in g for g in agents.goals.values())
        if kind not in ("wall", "movable") and not listed:
            raise SceneError(
                source,
                [
                    f'element {eid!r}: neither type="wall" nor type="movable", nor a robot '
                    "or goal of <namo_config>" + (f" (type={kind!r})" if kind else "")
                ],
            )
        rings = [[metres(p) for p in r] for r in _flatten(el, tol_px)]
        geom = _polygon(rings)
        if geom.is_empty or geom.area <= 0:
            raise SceneError(source, [f"element {eid!r}: its outline encloses no area"])
        if listed:
            outlines[eid] = geom
        elif kind == "wall":
            walls.append((eid, geom))
        else:
            movables.append((eid, geom, attrs.get(eid, {}).get("data-weight")))

    for needed, what in ((robot_id, "robot"), (goal_id, "goal")):
        if needed not in outlines:
            raise SceneError(
                source, [f"{what} {needed!r} named in <namo_config> has no element with that id"]
            )
    robot_shape, goal_shape = outlines[robot_id], outlines[goal_id]
    centre = robot_shape.centroid
    ring = np.array(shapely.get_coordinates(robot_shape.exterior))
    radius = float(np.max(np.hypot(ring[:, 0] - centre.x, ring[:, 1] - centre.y)))
    start = (float(centre.x), float(centre.y))
    goal = (float(goal_shape.centroid.x), float(goal_shape.centroid.y))

    objects: list[dict[str, Any]] = []
    merged_walls: dict[str, list[str]] = {}
    if walls:
        union = shapely.unary_union([g for _, g in walls])
        grouped = []
        for piece in _polygons(union):
            members = [n for n, (_, g) in enumerate(walls) if g.intersection(piece).area > 0]
            grouped.append((members, piece))
        # in the order the file draws them, whatever order the union returns
        for members, piece in sorted(grouped, key=lambda mp: mp[0]):
            ids = [walls[n][0] for n in members]
            oid = ids[0] if len(ids) == 1 else f"{ids[0]}+{len(ids) - 1}"
            merged_walls[oid] = ids
            objects.append({"id": oid, "movable": False, "parts": _parts(convex_parts(piece))})
    for mid, geom, attr in movables:
        pieces = _polygons(geom)
        if len(pieces) != 1:
            raise SceneError(
                source, [f"element {mid!r}: a movable obstacle of {len(pieces)} separate pieces"]
            )
        if opt.weight_rule == "area":
            weight = geom.area * opt.density
        elif opt.weight_rule == "flat":
            weight = opt.flat_weight
        else:
            try:
                weight = float(attr) if attr is not None else math.nan
            except ValueError:
                weight = math.nan
            if not (math.isfinite(weight) and weight > 0):
                raise SceneError(
                    source,
                    [
                        f"element {mid!r}: --weight-rule attr needs a positive number in "
                        f"data-weight (got {attr!r})"
                    ],
                )
        objects.append(
            {
                "id": mid,
                "movable": True,
                "weight": weight if opt.weight_rule == "attr" else round(weight, 9),
                "parts": _parts(convex_parts(pieces[0])),
            }
        )

    lo = [float(vb.x) * k, float(vb.y) * k]
    hi = [(float(vb.x) + float(vb.width)) * k, (float(vb.y) + float(vb.height)) * k]
    for o in objects:
        for part in o["parts"]:
            for x, y in part:
                lo = [min(lo[0], x), min(lo[1], y)]
                hi = [max(hi[0], x), max(hi[1], y)]
    for x, y in (start, goal):
        lo = [min(lo[0], x - radius), min(lo[1], y - radius)]
        hi = [max(hi[0], x + radius), max(hi[1], y + radius)]

    notes = []
    if left_out:
        notes.append(f"not imported: {', '.join(left_out)} (movplan plans one robot, one goal)")
    if ignored_text:
        notes.append(f"{ignored_text} text element(s) ignored")
    weight_text = {
        "area": f"area x density {opt.density:g}",
        "flat": f"flat {opt.flat_weight:g}",
        "attr": "data-weight attributes",
    }[opt.weight_rule]
    description = (
        f"Imported from namosim scenario {Path(source).name} by movplan {__version__}: "
        f"{k:g} m per SVG unit, curves flattened within {opt.tolerance:g} m, walls unioned, "
        f"weights {weight_text}; robot {robot_id!r} as a disk of its circumscribed radius, "
        f"goal {goal_id!r}." + "".join(f" {s[0].upper()}{s[1:]}." for s in notes)
    )
    ours = next((e for e in root if _local(e.tag) == "movplan_scene"), None)
    planner: dict[str, Any] = {"cell_size": round(radius * CELLS_PER_RADIUS, 9)}
    capacity = None
    if ours is not None:
        # written by export_svg: what namosim has no place for comes back as it was
        try:
            extra = json.loads(ours.get("scene", "{}"))
        except ValueError:
            raise SceneError(source, ["<movplan_scene>: its scene attribute is not JSON"]) from None
        if not isinstance(extra, dict):
            raise SceneError(source, ["<movplan_scene>: its scene attribute is not an object"])
        name = str(extra.get("name", name))
        planner = extra.get("planner", planner)
        capacity = extra.get("push_capacity")
    return {
        "format": FORMAT,
        "name": name,
        "description": description,
        "workspace": {"min": [round(v, 9) for v in lo], "max": [round(v, 9) for v in hi]},
        "robot": {
            "radius": round(radius, 9),
            "start": [round(v, 9) for v in start],
            "goal": [round(v, 9) for v in goal],
            "push_capacity": capacity,
        },
        "objects": objects,
        "planner": planner,
        "x-namosim-import": {
            "source": Path(source).name,
            "metres_per_unit": k,
            "tolerance_m": opt.tolerance,
            "weight_rule": opt.weight_rule,
            "density": opt.density,
            "robot": robot_id,
            "goal": goal_id,
            "agents": agents.order,
            "walls": merged_walls,
            "movables": [mid for mid, _, _ in movables],
            "not_imported": left_out,
            "namosim_cell_size_cm": agents.cell_size_cm,
        },
    }


def explain(problems: list[str], doc: dict[str, Any]) -> list[str]:
    """The loader's problems with an imported scene, with the import rule behind them where
    one is: a robot disk that meets a wall is often a long robot's circumscribed disk."""
    imp = doc.get("x-namosim-import", {})
    radius = doc.get("robot", {}).get("radius")
    out = []
    for p in problems:
        if p.startswith(("robot.start", "robot.goal")) and radius is not None:
            p += (
                f" (the robot is the disk circumscribing {imp.get('robot')}'s outline, "
                f"radius {radius:.3g} m)"
            )
        out.append(p)
    return out


def _parts(parts: list[Any]) -> list[list[list[float]]]:
    return [[[round(float(x), 9), round(float(y), 9)] for x, y in p] for p in parts]


def export_svg(scene: Any, metres_per_unit: float = METRES_PER_UNIT) -> str:
    """A :class:`~movplan.scene.Scene` as a namosim SVG scenario: walls and movables as
    paths (each object's outline, its weight in ``data-weight``), the robot and its goal as
    circles drawn with two arcs, a ``<namo_config>`` naming them; y flipped back to down."""
    import shapely

    k = metres_per_unit
    (x0, y0), (x1, y1) = scene.workspace.min, scene.workspace.max
    w, h = (x1 - x0) / k, (y1 - y0) / k

    def u(x: float, y: float) -> str:
        # the import's mirror about the viewBox's middle, undone
        return f"{x / k:.9g},{(y0 + y1 - y) / k:.9g}"

    def path_d(geom: Any) -> str:
        out = []
        for poly in shapely.get_parts(geom):
            for ring in [poly.exterior, *poly.interiors]:
                pts = list(ring.coords)[:-1]
                out.append("M " + " L ".join(u(x, y) for x, y in pts) + " Z")
        return " ".join(out)

    def circle_d(c: tuple[float, float], r: float) -> str:
        ru = r / k
        a, b = u(c[0] + r, c[1]), u(c[0] - r, c[1])
        return f"M {a} A {ru:.9g} {ru:.9g} 0 1 0 {b} A {ru:.9g} {ru:.9g} 0 1 0 {a} Z"

    from xml.sax.saxutils import quoteattr

    cell = scene.planner.get("cell_size", 2 * scene.robot.radius)
    capacity = scene.robot.push_capacity
    extra = {
        "name": scene.name,
        "planner": scene.planner,
        "push_capacity": capacity if math.isfinite(capacity) else None,
    }
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" '
        f'viewBox="{x0 / k:.9g} {y0 / k:.9g} {w:.9g} {h:.9g}" '
        f'width="{w:.9g}cm" height="{h:.9g}cm">',
        f"  <title>{_xml(scene.name)} (exported by movplan {__version__})</title>",
        f'  <namo_config cell_size_cm="{cell / k:.6g}">',
        '    <agent agent_id="robot_0">',
        '      <goal goal_id="goal_0"/>',
        '      <behavior type="stilman_2005_behavior"/>',
        "    </agent>",
        "  </namo_config>",
        f"  <movplan_scene scene={quoteattr(json.dumps(extra))}/>",
    ]
    for obj in scene.objects:
        geom = shapely.unary_union([shapely.Polygon(np.asarray(p)) for p in obj.parts])
        if obj.movable:
            attrs = f'type="movable" data-weight="{obj.weight!r}" style="fill:#f1c232"'
        else:
            attrs = 'type="wall" style="fill:#000000"'
        lines.append(f'  <path id="{_xml(obj.id)}" {attrs} d="{path_d(geom)}"/>')
    r = scene.robot.radius
    start, goal = circle_d(scene.robot.start, r), circle_d(scene.robot.goal, r)
    lines.append(f'  <path id="robot_0" type="shape" style="fill:#6d9eeb" d="{start}"/>')
    lines.append(f'  <path id="goal_0" style="fill:none;stroke:#6d9eeb" d="{goal}"/>')
    lines.append("</svg>")
    return "\n".join(lines) + "\n"


def _xml(text: str) -> str:
    from xml.sax.saxutils import quoteattr

    return quoteattr(text)[1:-1]
