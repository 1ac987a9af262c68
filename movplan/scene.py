"""Scenes in the ``movplan.scene/1`` JSON format: loading with every problem reported.

Format history:
    movplan.scene/1 -- first version."""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ParamsError, SceneError
from .geometry import Array, Disk, generalized_distance
from .params import KNOBS, PARAM_NAMES, resolve_params
from .scene_checks import (
    FORMAT,
    FORMAT_PREFIX,
    MAX_PROBLEMS,
    Checker,
    capped,
    check_polygon,
    check_values,
    parse_json,
)

#: planner keys a scene may carry; their meaning and ranges live in :mod:`movplan.params`
PLANNER_KEYS = PARAM_NAMES


@dataclass(frozen=True, slots=True, eq=False)
class SceneObject:
    """One object: a union of convex ``parts`` (counter-clockwise) with a weight.

    Immovable objects have ``weight == inf``.
    """

    id: str
    movable: bool
    weight: float
    parts: tuple[Array, ...]

    def bounds(self) -> tuple[float, float, float, float]:
        pts = np.concatenate(self.parts)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


@dataclass(frozen=True, slots=True)
class Robot:
    radius: float
    start: tuple[float, float]
    goal: tuple[float, float]
    push_capacity: float  # inf when the scene sets none


@dataclass(frozen=True, slots=True)
class Workspace:
    min: tuple[float, float]
    max: tuple[float, float]


@dataclass(frozen=True, slots=True, eq=False)
class Scene:
    name: str
    description: str
    workspace: Workspace
    robot: Robot
    objects: tuple[SceneObject, ...]
    planner: dict[str, Any] = field(default_factory=dict)
    #: the document as given, which logs store and digest
    document: dict[str, Any] = field(default_factory=dict)

    def object(self, object_id: str) -> SceneObject:
        for obj in self.objects:
            if obj.id == object_id:
                return obj
        raise KeyError(object_id)

    def digest(self) -> str:
        """SHA-256 of the canonical JSON of the document: equal scenes, equal digests."""
        canon = json.dumps(self.document, sort_keys=True, separators=(",", ":"))
        return "sha256:" + hashlib.sha256(canon.encode()).hexdigest()


def _check_object(ck: Checker, v: object, i: int) -> SceneObject | None:
    path = f"objects[{i}]"
    if not isinstance(v, dict):
        ck.add(path, "expected an object")
        return None
    ck.keys(v, {"id", "movable", "weight", "parts", "description"}, path)
    ok = True
    oid = v.get("id")
    if not isinstance(oid, str) or not oid:
        ck.add(f"{path}.id", "missing" if "id" not in v else "expected a non-empty string")
        ok = False
    movable = v.get("movable", True)
    if not isinstance(movable, bool):
        ck.add(f"{path}.movable", "expected true or false")
        ok = False
        movable = True
    weight = math.inf
    if movable:
        w = ck.number(v, "weight", path, positive=True)
        if w is None:
            ok = False
        else:
            weight = w
    elif "weight" in v:
        ck.add(f"{path}.weight", "an immovable object takes no weight")
        ok = False
    parts_raw = v.get("parts")
    parts: list[Array] = []
    if not isinstance(parts_raw, list) or not parts_raw:
        ck.add(f"{path}.parts", "missing" if "parts" not in v else "expected a non-empty list")
        ok = False
    else:
        for j, p in enumerate(parts_raw):
            poly = check_polygon(ck, p, f"{path}.parts[{j}]")
            if poly is None:
                ok = False
            else:
                poly.setflags(write=False)
                parts.append(poly)
    if not ok:
        return None
    assert isinstance(oid, str)
    return SceneObject(oid, movable, weight, tuple(parts))


def parse_scene(data: object, source: str = "<scene>") -> Scene:
    """Check a decoded JSON document and build the scene; raise :class:`SceneError` listing
    every problem with its JSON path."""
    ck = Checker()
    if not isinstance(data, dict):
        raise SceneError(source, ["(root): expected a JSON object"])
    # values a log could not carry back exactly are refused at the door, wherever they are
    # (``x-`` keys too): a scene is written into every log and its digest checked
    check_values(ck, data, "")
    if ck.problems:
        raise SceneError(source, ck.problems[:MAX_PROBLEMS])
    ck.keys(data, {"format", "name", "description", "workspace", "robot", "objects", "planner"}, "")
    fmt = data.get("format")
    if fmt != FORMAT:
        if isinstance(fmt, str) and fmt.startswith(FORMAT_PREFIX):
            ck.add("format", f"unknown format version {fmt!r} (this reader knows {FORMAT!r})")
        elif fmt is None:
            ck.add("format", f"missing (expected {FORMAT!r})")
        else:
            ck.add("format", f"not a movplan scene: {fmt!r} (expected {FORMAT!r})")
        raise SceneError(source, ck.problems)
    name = data.get("name")
    if not isinstance(name, str) or not name:
        ck.add("name", "missing" if "name" not in data else "expected a non-empty string")
    description = data.get("description", "")
    if not isinstance(description, str):
        ck.add("description", "expected a string")

    ws = data.get("workspace")
    wmin = wmax = None
    if not isinstance(ws, dict):
        ck.add("workspace", "missing" if ws is None else "expected an object")
    else:
        ck.keys(ws, {"min", "max"}, "workspace")
        wmin = ck.point(ws.get("min"), "workspace.min")
        wmax = ck.point(ws.get("max"), "workspace.max")
        if wmin and wmax and not (wmax[0] > wmin[0] and wmax[1] > wmin[1]):
            ck.add("workspace.max", "must exceed workspace.min in both coordinates")
            wmax = None

    rb = data.get("robot")
    radius = start = goal = None
    capacity: float | None = math.inf
    if not isinstance(rb, dict):
        ck.add("robot", "missing" if rb is None else "expected an object")
    else:
        ck.keys(rb, {"radius", "start", "goal", "push_capacity"}, "robot")
        radius = ck.number(rb, "radius", "robot", positive=True)
        start = ck.point(rb.get("start"), "robot.start")
        goal = ck.point(rb.get("goal"), "robot.goal")
        if "push_capacity" in rb and rb["push_capacity"] is not None:
            capacity = ck.number(rb, "push_capacity", "robot", non_negative=True)

    objs_raw = data.get("objects")
    objects: list[SceneObject] = []
    if not isinstance(objs_raw, list):
        ck.add("objects", "missing" if objs_raw is None else "expected a list")
    else:
        seen: dict[str, int] = {}
        for i, o in enumerate(objs_raw):
            obj = _check_object(ck, o, i)
            if obj is None:
                continue
            if obj.id in seen:
                ck.add(
                    f"objects[{i}].id",
                    f"duplicate id {obj.id!r} (first at objects[{seen[obj.id]}])",
                )
                continue
            seen[obj.id] = i
            objects.append(obj)

    planner = data.get("planner", {})
    if not isinstance(planner, dict):
        ck.add("planner", "expected an object")
        planner = {}
    else:
        for k, v in planner.items():
            if k not in PLANNER_KEYS:
                ck.add(f"planner.{k}", "unknown parameter")
            elif v is None:
                ck.add(f"planner.{k}", "null is no value (leave the key out for the default)")
            else:
                try:
                    KNOBS[k].check(k, v)
                except ParamsError as exc:
                    ck.add(f"planner.{k}", str(exc).removeprefix(f"{k}: "))
        if not any(p.startswith("planner.") for p in ck.problems):
            try:
                resolve_params(planner)
            except ParamsError as exc:
                ck.add(f"planner.{exc.field}", str(exc).removeprefix(f"{exc.field}: "))

    # first index of each id: duplicates were dropped above, so this names the kept one
    index: dict[str, int] = {}
    for i, o in enumerate(objs_raw if isinstance(objs_raw, list) else []):
        if isinstance(o, dict) and isinstance(o.get("id"), str):
            index.setdefault(o["id"], i)
    if wmin and wmax:
        for obj in objects:
            x0, y0, x1, y1 = obj.bounds()
            if x0 < wmin[0] or y0 < wmin[1] or x1 > wmax[0] or y1 > wmax[1]:
                ck.add(f"objects[{index[obj.id]}].parts", "extends outside the workspace")
    pairs = overlapping_boxes(np.array([o.bounds() for o in objects]).reshape(-1, 4))
    for k, (a_i, b_i) in enumerate(pairs):
        if len(ck.problems) >= MAX_PROBLEMS:
            # enough to fix first; the exact distance of thousands of pairs would take minutes
            ck.add(
                "objects",
                f"{len(pairs) - k} more pairs of objects whose boxes overlap, not checked",
            )
            break
        a, b = objects[int(a_i)], objects[int(b_i)]
        if generalized_distance(list(a.parts), list(b.parts)).distance < -1e-9:
            ck.add(f"objects[{index[b.id]}]", f"overlaps object {a.id!r}")
    if radius is not None:
        for label, pos in (("start", start), ("goal", goal)):
            if pos is None:
                continue
            if (
                wmin
                and wmax
                and not (
                    wmin[0] + radius <= pos[0] <= wmax[0] - radius
                    and wmin[1] + radius <= pos[1] <= wmax[1] - radius
                )
            ):
                ck.add(f"robot.{label}", "robot disk lies outside the workspace")
            disk = Disk(pos, radius)
            for obj in objects:
                x0, y0, x1, y1 = obj.bounds()
                if not (
                    x0 - radius <= pos[0] <= x1 + radius and y0 - radius <= pos[1] <= y1 + radius
                ):
                    continue
                d = generalized_distance(disk, list(obj.parts)).distance
                if not obj.movable and d < 0:
                    ck.add(f"robot.{label}", f"inside immovable object {obj.id!r}")
                elif label == "start" and d < -1e-9:
                    # the robot cannot stand where an object is: the run would begin with a
                    # penetration no motion made, which no executed plan can contain
                    ck.add("robot.start", f"overlaps movable object {obj.id!r}")
    if ck.problems:
        raise SceneError(source, capped(ck.problems))
    assert isinstance(name, str) and wmin and wmax and radius and start and goal
    assert capacity is not None and isinstance(description, str)
    return Scene(
        name=name,
        description=description,
        workspace=Workspace(wmin, wmax),
        robot=Robot(radius, start, goal, capacity),
        objects=tuple(objects),
        planner=dict(planner),
        document=data,
    )


def overlapping_boxes(boxes: Array) -> list[tuple[int, int]]:
    """Pairs ``(i, j)``, ``i < j``, of boxes ``[x0, y0, x1, y1]`` whose interiors overlap, in
    row-major order: through an STR tree, so 10,000 objects cost their near pairs, not the
    10^8 of all pairs."""
    if len(boxes) < 2:
        return []
    import shapely

    geoms = shapely.box(boxes[:, 0], boxes[:, 1], boxes[:, 2], boxes[:, 3])
    left, right = shapely.STRtree(geoms).query(geoms, predicate="intersects")
    keep = left < right
    i, j = left[keep], right[keep]
    # intersects counts boxes that only touch; their interiors do not overlap
    strict = (
        (boxes[i, 0] < boxes[j, 2])
        & (boxes[j, 0] < boxes[i, 2])
        & (boxes[i, 1] < boxes[j, 3])
        & (boxes[j, 1] < boxes[i, 3])
    )
    i, j = i[strict], j[strict]
    order = np.lexsort((j, i))
    return [(int(a), int(b)) for a, b in zip(i[order], j[order], strict=True)]


def import_namosim_scene(
    data: bytes, source: str, options: Any = None
) -> tuple[dict[str, Any], Scene]:
    """A namosim SVG scenario imported (``movplan.namosim.import_svg``, with its
    ``ImportOptions``) and checked as any scene: the document and the scene. Every refusal is
    a :class:`SceneError`; a loader's problem names the import rule behind it."""
    from .namosim import explain, import_svg

    doc = import_svg(data, source, options)
    try:
        return doc, parse_scene(doc, source)
    except SceneError as exc:
        raise SceneError(source, explain(exc.problems, doc)) from None


#: the axes a scene can be mirrored along: left to right, top to bottom
MIRRORS = ("x", "y")


def mirrored(doc: dict[str, Any], axis: str) -> dict[str, Any]:
    """A scene document mirrored across its workspace's middle, left to right (``axis``
    "x") or top to bottom ("y"): the same problem facing the other way, which a planner's
    lattices and headings meet differently (what it solves should not hang on that). Each
    part's points are reversed, to keep their turn; everything else is kept."""
    if axis not in MIRRORS:
        raise ValueError(f"axis must be one of {MIRRORS}, got {axis!r}")
    k = MIRRORS.index(axis)
    lo, hi = doc["workspace"]["min"][k], doc["workspace"]["max"][k]

    def flip(p: list[float]) -> list[float]:
        q = list(p)
        # a point on the border stays on it (lo + hi - hi can round to just below lo)
        q[k] = min(max(lo + hi - q[k], lo), hi)
        return q

    return _moved(doc, flip, workspace=False)


def transposed(doc: dict[str, Any]) -> dict[str, Any]:
    """A scene document with x and y swapped (mirrored across the diagonal through the
    workspace's lower left corner): the same problem turned, which a planner's lattices
    and headings meet differently again. Each part's points are reversed, to keep their
    turn; everything else is kept."""

    def swap(p: list[float]) -> list[float]:
        return [p[1], p[0], *p[2:]]

    return _moved(doc, swap, workspace=True)


def _moved(
    doc: dict[str, Any], f: Callable[[list[float]], list[float]], *, workspace: bool
) -> dict[str, Any]:
    """A copy of ``doc`` with the isometry ``f`` applied to the robot's start and goal and
    to every part's points, reversed (``f`` turns them the other way round), and to the
    workspace's corners if ``workspace``."""
    out: dict[str, Any] = json.loads(json.dumps(doc))
    if workspace:
        out["workspace"]["min"] = f(doc["workspace"]["min"])
        out["workspace"]["max"] = f(doc["workspace"]["max"])
    out["robot"]["start"] = f(doc["robot"]["start"])
    out["robot"]["goal"] = f(doc["robot"]["goal"])
    for obj, was in zip(out["objects"], doc["objects"], strict=True):
        obj["parts"] = [[f(p) for p in reversed(part)] for part in was["parts"]]
    return out


#: the square's eight symmetries as they act on a scene: transposed (``t``) first, then
#: mirrored along x and/or y; "" is the scene as it is
ORIENTATIONS = ("", "x", "y", "xy", "t", "tx", "ty", "txy")


def oriented(doc: dict[str, Any], code: str) -> dict[str, Any]:
    """A scene document turned by one of ``ORIENTATIONS``."""
    if code not in ORIENTATIONS:
        raise ValueError(f"orientation must be one of {ORIENTATIONS}, got {code!r}")
    out = transposed(doc) if "t" in code else doc
    for axis in MIRRORS:
        if axis in code:
            out = mirrored(out, axis)
    return out


def reversed_task(doc: dict[str, Any]) -> dict[str, Any]:
    """A scene document with the robot's start and goal swapped: the same world, the task
    the other way. Unlike a turn it need not keep a plan (pushes do not run backwards),
    but a world's author solved it one way only, so it asks what nobody tuned on."""
    out: dict[str, Any] = json.loads(json.dumps(doc))
    out["robot"]["start"], out["robot"]["goal"] = doc["robot"]["goal"], doc["robot"]["start"]
    return out


def load_scene(path: str | Path) -> Scene:
    """Read and check a scene file; every failure is a :class:`SceneError` naming the file.
    A ``.svg`` file is a namosim scenario, imported with the default rules
    (:mod:`movplan.namosim`)."""
    p = Path(path)
    if p.suffix.lower() == ".svg":
        try:
            data = p.read_bytes()
        except OSError as exc:
            raise SceneError(str(p), [f"(file): cannot read: {exc.strerror}"]) from None
        return import_namosim_scene(data, str(p))[1]
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError(str(p), [f"(file): cannot read: {exc}"]) from None
    return parse_scene(parse_json(text, str(p)), str(p))


def with_planner(scene: Scene, overrides: dict[str, Any]) -> Scene:
    """The scene with planner settings overridden (a suite's ``-p NAME=VALUE``): its document
    says what was run, so a log of it records the settings and digests them."""
    if not overrides:
        return scene
    doc = dict(scene.document)
    doc["planner"] = {**doc.get("planner", {}), **overrides}
    return parse_scene(doc, scene.name)


#: what a folder given as scenes holds: scene files and namosim scenarios
SCENE_SUFFIXES = (".json", ".svg")


def iter_scene_files(paths: list[Path]) -> Iterator[Path]:
    """Files as given, directories expanded to their scene files (``*.json``, ``*.svg``) in
    sorted order."""
    for p in paths:
        if p.is_dir():
            yield from sorted(f for f in p.rglob("*") if f.suffix.lower() in SCENE_SUFFIXES)
        else:
            yield p
