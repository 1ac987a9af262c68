"""namosim's SVG scenarios (#17): every scenario file of namosim is imported or refused for a
stated reason, checked, planned and its log validated; bad SVGs are one line naming the
element; export then import gives the scene back up to the flattening tolerance."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from movplan import load_scene, parse_scene, resolve_params
from movplan.errors import SceneError
from movplan.namosim import FLATTEN_TOLERANCE, ImportOptions, export_svg, import_svg
from recorder.record import record_plan
from replay.reader import read_log
from replay.validate import validate

from .conftest import ROOT, movplan

SOURCES = ROOT / "scenes" / "sources" / "namosim"
BUNDLED = ROOT / "scenes" / "bench" / "namosim"

#: the scenario files the importer refuses, and why: each reason is one of the rules
REFUSED = {
    # namosim's YAML scenarios: the SVG holds only overlays, the map is a raster image
    "citi_full_citi_full.svg": "no <namo_config>",
    "citi_ing_citi_ing.svg": "no <namo_config>",
    "citi_ing_push_only_citi_ing.svg": "no <namo_config>",
    # deliberately awkward in namosim too
    "robot_starts_in_collision.svg": "robot.start: inside immovable",
    # an 81 x 22 cm robot: its circumscribed disk does not fit the corridor it starts in
    "rrt.svg": "robot.start: inside immovable",
}


def test_the_corpus_is_bundled_whole() -> None:
    assert len(list(SOURCES.glob("*.svg"))) == 25
    assert (SOURCES / "LICENSE").read_text().startswith("MIT License")
    assert set(REFUSED) <= {p.name for p in SOURCES.glob("*.svg")}


@pytest.mark.parametrize("svg", sorted(SOURCES.glob("*.svg")), ids=lambda p: p.stem)
def test_each_namosim_scenario_imports_plans_and_validates(svg: Path, tmp_path: Path) -> None:
    if svg.name in REFUSED:
        with pytest.raises(SceneError) as exc:
            load_scene(svg)
        assert REFUSED[svg.name] in exc.value.problems[0]
        assert not (BUNDLED / f"{svg.stem}.json").exists()
        return
    scene = load_scene(svg)
    doc = import_svg(svg.read_bytes(), svg.name)
    assert json.loads((BUNDLED / f"{svg.stem}.json").read_text()) == doc, (
        "scenes/bench/namosim is stale: run python scenes/bench/import_namosim.py"
    )
    assert svg.name in scene.description and "m per SVG unit" in scene.description
    log = tmp_path / "run.mcap"
    result = record_plan(scene, resolve_params(scene.planner), log)
    # the bar of #17: every scenario with a single robot solved (several robots: the first)
    assert result.status == "success", result.status
    report = validate(read_log(log))
    assert report.ok, [str(v) for v in report.violations[:3]]


def _svg(body: str, config: str | None = None) -> bytes:
    if config is None:
        config = (
            '<namo_config><agent agent_id="robot_0"><goal goal_id="goal_0"/></agent></namo_config>'
        )
    return (
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 400 300">'
        f"{config}"
        '<path id="robot_0" d="M 40,40 h 30 v 30 h -30 z"/>'
        '<path id="goal_0" d="M 330,230 h 30 v 30 h -30 z"/>'
        f"{body}</svg>"
    ).encode()


BOX = '<path id="crate" type="movable" d="M 150,100 h 50 v 50 h -50 z"/>'


@pytest.mark.parametrize(
    ("data", "options", "needle"),
    [
        (b"<svg><path", ImportOptions(), "not well-formed XML"),
        (b"<html/>", ImportOptions(), "not <svg>"),
        (_svg(BOX, config=""), ImportOptions(), "no <namo_config>"),
        (_svg(BOX, config="<namo_config/>"), ImportOptions(), "no <agent>"),
        (_svg('<path id="lamp" d="M 1,1 h 5 v 5 z"/>'), ImportOptions(), "element 'lamp'"),
        (
            _svg('<path id="desk" type="furniture" d="M 1,1 h 5 v 5 z"/>'),
            ImportOptions(),
            "type='furniture'",
        ),
        (_svg('<image id="map" href="map.png"/>'), ImportOptions(), "element 'map': an image"),
        (_svg('<path id="flat" type="wall" d="M 1,1 h 50"/>'), ImportOptions(), "'flat'"),
        (_svg(BOX), ImportOptions(weight_rule="attr"), "element 'crate': --weight-rule attr"),
        (_svg(BOX), ImportOptions(robot="robot_7"), "--robot 'robot_7'"),
        (
            _svg(BOX).replace(b'<path id="goal_0"', b'<path id="goal_9" type="wall"'),
            ImportOptions(),
            "goal 'goal_0' named in <namo_config> has no element",
        ),
    ],
)
def test_what_cannot_be_mapped_is_refused_naming_it(
    data: bytes, options: ImportOptions, needle: str
) -> None:
    with pytest.raises(SceneError) as exc:
        import_svg(data, "bad.svg", options)
    assert len(exc.value.problems) == 1 and needle in exc.value.problems[0]


def test_the_cli_refuses_in_one_line_and_writes_nothing(tmp_path: Path) -> None:
    bad = tmp_path / "bad.svg"
    bad.write_bytes(_svg('<path id="lamp" d="M 1,1 h 5 v 5 z"/>'))
    out = tmp_path / "out.json"
    r = movplan("scene", "import", "namosim", str(bad), "-o", str(out))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().count("\n") == 0 and "element 'lamp'" in r.stderr
    assert not out.exists() and not list(tmp_path.glob(".*partial*"))
    plan = movplan("plan", str(bad))
    assert plan.returncode == 2 and "element 'lamp'" in plan.stderr


def test_weight_rules_and_the_robot_choice() -> None:
    data = _svg(BOX.replace('type="movable"', 'type="movable" data-weight="7.5"'))
    area = import_svg(data, "x.svg", ImportOptions(density=2.0))
    crate = next(o for o in area["objects"] if o["id"] == "crate")
    assert crate["weight"] == pytest.approx(0.5 * 0.5 * 2.0)
    flat = import_svg(data, "x.svg", ImportOptions(weight_rule="flat", flat_weight=3.0))
    assert next(o for o in flat["objects"] if o["id"] == "crate")["weight"] == 3.0
    attr = import_svg(data, "x.svg", ImportOptions(weight_rule="attr"))
    assert next(o for o in attr["objects"] if o["id"] == "crate")["weight"] == 7.5
    two = (
        '<namo_config><agent agent_id="robot_0"><goal goal_id="goal_0"/></agent>'
        '<agent agent_id="robot_1"><goal goal_id="goal_1"/></agent></namo_config>'
    )
    extra = (
        '<path id="robot_1" d="M 200,200 h 20 v 20 h -20 z"/>'
        '<path id="goal_1" d="M 40,200 h 20 v 20 h -20 z"/>'
    )
    first = import_svg(_svg(extra, two), "two.svg")
    assert first["robot"]["start"] == pytest.approx([0.55, 2.45])
    assert "robot_1, goal_1" in first["description"]
    second = import_svg(_svg(extra, two), "two.svg", ImportOptions(robot="robot_1"))
    assert second["robot"]["start"] == pytest.approx([2.1, 0.9])
    assert second["robot"]["goal"] == pytest.approx([0.5, 0.9])


def test_curves_are_flattened_within_the_tolerance() -> None:
    # a circular wall drawn with two arcs
    circle = (
        '<path id="pillar" type="wall" '
        'd="M 250,150 A 40,40 0 1 0 170,150 A 40,40 0 1 0 250,150 Z"/>'
    )
    doc = import_svg(_svg(circle), "c.svg", ImportOptions(tolerance=0.001))
    pillar = shapely.unary_union(
        [shapely.Polygon(p) for o in doc["objects"] if o["id"] == "pillar" for p in o["parts"]]
    )
    exact = shapely.Point(2.1, 1.5).buffer(0.4, quad_segs=256)
    # every vertex on the circle, every chord within the tolerance of it
    assert shapely.hausdorff_distance(pillar.exterior, exact.exterior) <= 0.001 + 1e-6
    assert pillar.area == pytest.approx(exact.area, rel=0.01)


def test_walls_overlapping_at_corners_become_one_object() -> None:
    walls = (
        '<path id="w1" type="wall" d="M 0,0 h 400 v 10 h -400 z"/>'
        '<path id="w2" type="wall" d="M 0,0 h 10 v 300 h -10 z"/>'
    )
    doc = import_svg(_svg(walls), "w.svg")
    immovable = [o for o in doc["objects"] if not o["movable"]]
    assert [o["id"] for o in immovable] == ["w1+1"]
    assert doc["x-namosim-import"]["walls"] == {"w1+1": ["w1", "w2"]}
    parse_scene(doc)  # the L of two walls is split into convex parts the loader accepts


@st.composite
def scenes(draw: st.DrawFn) -> dict[str, object]:
    """Valid scenes on a 4 x 3 board of slots: objects of one to three convex parts, one per
    slot so none overlap, the robot and its goal in two free slots."""
    lo = [draw(st.integers(-5, 5)) * 0.5, draw(st.integers(-5, 5)) * 0.5]
    slot = 2.0
    slots = draw(st.permutations([(i, j) for i in range(4) for j in range(3)]))
    n = draw(st.integers(0, 6))
    objects = []
    for k, (i, j) in enumerate(slots[:n]):
        x, y = lo[0] + i * slot + 0.3, lo[1] + j * slot + 0.3
        w = draw(st.floats(0.3, 1.4))
        h = draw(st.floats(0.3, 1.4))
        kind = draw(st.sampled_from(["box", "triangle", "ell"]))
        if kind == "box":
            parts = [[[x, y], [x + w, y], [x + w, y + h], [x, y + h]]]
        elif kind == "triangle":
            parts = [[[x, y], [x + w, y], [x + w / 3, y + h]]]
        else:
            parts = [
                [[x, y], [x + w, y], [x + w, y + 0.2], [x, y + 0.2]],
                [[x, y + 0.2], [x + 0.2, y + 0.2], [x + 0.2, y + h], [x, y + h]],
            ]
        movable = draw(st.booleans())
        obj: dict[str, object] = {"id": f"o{k}", "movable": movable, "parts": parts}
        if movable:
            obj["weight"] = draw(st.floats(0.1, 50.0))
        objects.append(obj)
    radius = draw(st.floats(0.1, 0.5))
    (si, sj), (gi, gj) = slots[n], slots[n + 1]
    return {
        "format": "movplan.scene/1",
        "name": "round-trip",
        "workspace": {"min": lo, "max": [lo[0] + 4 * slot, lo[1] + 3 * slot]},
        "robot": {
            "radius": radius,
            "start": [lo[0] + (si + 0.5) * slot, lo[1] + (sj + 0.5) * slot],
            "goal": [lo[0] + (gi + 0.5) * slot, lo[1] + (gj + 0.5) * slot],
            "push_capacity": draw(st.one_of(st.none(), st.floats(1.0, 100.0))),
        },
        "objects": objects,
        "planner": {"cell_size": draw(st.floats(0.2, 1.0)), "seed": 3},
    }


def _outline(parts: list[list[list[float]]] | tuple[np.ndarray, ...]) -> shapely.Geometry:
    return shapely.unary_union([shapely.Polygon(np.asarray(p)) for p in parts])


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_export_then_import_gives_the_scene_back(doc: dict[str, object]) -> None:
    try:
        scene = parse_scene(doc)
    except SceneError:
        assume(False)
        return
    back_doc = import_svg(export_svg(scene).encode(), "rt.svg", ImportOptions(weight_rule="attr"))
    back = parse_scene(back_doc)
    tol = FLATTEN_TOLERANCE
    assert back.name == scene.name and back.planner == scene.planner
    assert back.workspace.min == pytest.approx(scene.workspace.min, abs=1e-6)
    assert back.workspace.max == pytest.approx(scene.workspace.max, abs=1e-6)
    assert back.robot.radius == pytest.approx(scene.robot.radius, abs=tol)
    assert back.robot.start == pytest.approx(scene.robot.start, abs=tol)
    assert back.robot.goal == pytest.approx(scene.robot.goal, abs=tol)
    assert back.robot.push_capacity == scene.robot.push_capacity
    assert [o.id for o in back.objects] == [o.id for o in scene.objects if not o.movable] + [
        o.id for o in scene.objects if o.movable
    ]
    for obj in scene.objects:
        other = back.object(obj.id)
        assert other.movable == obj.movable
        assert other.weight == obj.weight or (math.isinf(obj.weight) and math.isinf(other.weight))
        a, b = _outline(obj.parts), _outline(other.parts)
        assert a.symmetric_difference(b).area <= tol * a.length
