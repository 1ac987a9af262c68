"""The scene loader: bundled scenes load and match the schema; bad scenes, built in code,
give every problem with its JSON path."""

from __future__ import annotations

import copy
import json
import math
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from movplan import SceneError, load_scene, parse_scene

from .conftest import SCENES

BUNDLED = sorted(SCENES.rglob("*.json"))

GOOD: dict[str, Any] = {
    "format": "movplan.scene/1",
    "name": "doorway",
    "workspace": {"min": [0, 0], "max": [10, 8]},
    "robot": {"radius": 0.4, "start": [2, 2], "goal": [8, 6], "push_capacity": 20},
    "objects": [
        {
            "id": "wall",
            "movable": False,
            "parts": [
                [[0, 3.5], [4, 3.5], [4, 4.5], [0, 4.5]],
                [[6, 3.5], [10, 3.5], [10, 4.5], [6, 4.5]],
            ],
        },
        {"id": "crate", "weight": 2.0, "parts": [[[4.2, 3.3], [5.8, 3.3], [5.8, 4.7], [4.2, 4.7]]]},
    ],
    "planner": {"cell_size": 0.8, "samples_per_cell": 8, "seed": 0},
}


def schema() -> dict[str, Any]:
    text = resources.files("movplan").joinpath("schemas/scene-1.schema.json").read_text()
    return json.loads(text)


def problems_of(doc: Any) -> list[str]:
    with pytest.raises(SceneError) as info:
        parse_scene(doc, "test")
    return info.value.problems


def with_change(path: str, value: Any) -> dict[str, Any]:
    doc = copy.deepcopy(GOOD)
    keys = path.replace("]", "").replace("[", ".").split(".")
    node: Any = doc
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    last = keys[-1]
    if value is DELETE:
        del node[last]
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return doc


DELETE = object()


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: str(p.relative_to(SCENES)))
def test_bundled_scenes_load_and_match_the_schema(path: Path) -> None:
    jsonschema.validate(json.loads(path.read_text()), schema())
    scene = load_scene(path)
    assert scene.description
    assert len(scene.objects) == len(json.loads(path.read_text())["objects"])


def test_the_schema_is_itself_valid() -> None:
    jsonschema.Draft202012Validator.check_schema(schema())


def test_good_scene_normalises_winding() -> None:
    doc = with_change("objects[1].parts[0]", [[4.2, 3.3], [4.2, 4.7], [5.8, 4.7], [5.8, 3.3]])
    scene = parse_scene(doc)
    poly = scene.object("crate").parts[0]
    x, y = poly[:, 0], poly[:, 1]
    assert float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)) > 0
    assert scene.object("wall").weight == math.inf
    assert scene.robot.push_capacity == 20


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        ("format", "movplan.scene/9", "format: unknown format version"),
        ("format", "other", "format: not a movplan scene"),
        ("format", DELETE, "format: missing"),
        ("name", 3, "name: expected a non-empty string"),
        ("workspace.max", [-1, 8], "workspace.max: must exceed workspace.min"),
        ("workspace.min", [0, "a"], "workspace.min: point coordinates must be numbers"),
        ("robot.radius", -0.4, "robot.radius: must be > 0"),
        ("robot.radius", True, "robot.radius: expected a number, got bool"),
        ("robot.radius", float("nan"), "robot.radius: must be finite"),
        ("robot.start", [float("inf"), 1], "robot.start: point coordinates must be finite"),
        ("robot.start", [2.0, 4.0], "robot.start: inside immovable object 'wall'"),
        ("robot.goal", [9.9, 6], "robot.goal: robot disk lies outside the workspace"),
        ("robot.push_capacity", -1, "robot.push_capacity: must be >= 0"),
        ("objects[1].weight", 0, "objects[1].weight: must be > 0"),
        ("objects[1].weight", DELETE, "objects[1].weight: missing"),
        ("objects[0].weight", 5, "objects[0].weight: an immovable object takes no weight"),
        ("objects[1].id", "wall", "objects[1].id: duplicate id 'wall'"),
        ("objects[1].parts[0]", [[0, 0], [1, 1]], "objects[1].parts[0]: polygon needs at least 3"),
        (
            "objects[1].parts[0]",
            [[4, 1], [5, 1], [6, 1]],
            "objects[1].parts[0]: polygon has zero area",
        ),
        (
            "objects[1].parts[0]",
            [[4.2, 3.3], [5.8, 3.3], [5.0, 4.0], [5.8, 4.7], [4.2, 4.7]],
            "objects[1].parts[0]: polygon is not convex",
        ),
        (
            "objects[1].parts[0]",
            [[5, 2], [5.6, 3.8], [4.0, 2.7], [6.0, 2.7], [4.4, 3.8]],
            "objects[1].parts[0]: polygon is self-intersecting",
        ),
        ("objects[1].parts[0]", [[4, 1], [5, 1], [4, 1], [5, 2]], "polygon repeats a vertex"),
        ("objects[1].parts", [], "objects[1].parts: expected a non-empty list"),
        ("objects[1].movable", "yes", "objects[1].movable: expected true or false"),
        ("objects[1].colour", "red", "objects[1].colour: unknown field"),
        ("planner.cell_sise", 1, "planner.cell_sise: unknown parameter"),
        (
            "objects[1].parts[0]",
            [[3.0, 3.6], [5.8, 3.6], [5.8, 4.4], [3.0, 4.4]],
            "objects[1]: overlaps object 'wall'",
        ),
        ("objects[1].parts[0]", [[9, 1], [11, 1], [11, 2]], "objects[1].parts: extends outside"),
    ],
)
def test_each_problem_is_named_with_its_path(path: str, value: Any, expected: str) -> None:
    probs = problems_of(with_change(path, value))
    assert any(expected in p for p in probs), probs


def test_every_problem_is_reported_at_once() -> None:
    doc = with_change("robot.radius", -1)
    doc["objects"][1]["weight"] = -2
    doc["objects"][0]["parts"][0] = [[0, 0], [1, 1]]
    probs = problems_of(doc)
    assert len(probs) >= 3
    assert {p.split(":")[0] for p in probs} >= {
        "robot.radius",
        "objects[1].weight",
        "objects[0].parts[0]",
    }


def test_not_an_object_and_not_json(tmp_path: Path) -> None:
    assert problems_of([1, 2]) == ["(root): expected a JSON object"]
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "movplan.scene/1",')
    with pytest.raises(SceneError, match="not valid JSON at line 1"):
        load_scene(bad)
    with pytest.raises(SceneError, match="cannot read"):
        load_scene(tmp_path / "missing.json")


def test_digest_is_stable_and_content_sensitive() -> None:
    a = parse_scene(copy.deepcopy(GOOD))
    b = parse_scene(copy.deepcopy(GOOD))
    c = parse_scene(with_change("objects[1].weight", 3.0))
    assert a.digest() == b.digest() != c.digest()


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        # the robot cannot begin inside an object: refused, not planned and then rejected
        ("robot.start", [4.5, 3.6], "robot.start: overlaps movable object 'crate'"),
        # values a log could not carry back exactly
        ("x-note", 10**40, "x-note: integer too large (beyond 64 bits)"),
        ("x-deep", {"a": [1, float("nan")]}, "x-deep.a[1]: must be finite"),
        ("name", "bad\udcff", "name: string is not valid Unicode"),
        ("planner.min_advance_steps", 10**30, "planner.min_advance_steps: integer too large"),
        ("planner.seed", 2**64, "planner.seed: integer too large"),
        # a null planner value is an error, not a silent default the log then contradicts
        ("planner.shove_step", None, "planner.shove_step: null is no value"),
        # one loader, one verdict: what plan refuses, scene check refuses
        ("planner.samples_per_cell", -1, "planner.samples_per_cell: must be an integer >= 1"),
        ("planner.shove_step", 0.5, "planner.shove_step: must not exceed contact_tolerance"),
        ("planner.global_planner", "astar", "planner.global_planner: must be 'grid' or"),
    ],
)
def test_values_refused_at_the_door(path: str, value: Any, expected: str) -> None:
    found = problems_of(with_change(path, value))
    assert any(p.startswith(expected) for p in found), found


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ('{"format": "movplan.scene/1", "name": "a", "name": "b"}', "key 'name' appears twice"),
        ('{"format": "movplan.scene/1", "x-v": NaN}', "NaN is not a JSON number"),
        ("[" * 5000 + "]" * 5000, "nested too deeply"),
    ],
)
def test_strict_json(tmp_path: Path, text: str, expected: str) -> None:
    f = tmp_path / "s.json"
    f.write_text(text)
    with pytest.raises(SceneError) as info:
        load_scene(f)
    assert expected in info.value.problems[0]


@pytest.mark.parametrize(
    ("part", "expected"),
    [
        ([[0, 0], [1, 1], [1, 0], [0, 1]], "polygon is self-intersecting"),
        (
            [[1e9, 1e9], [1e9 + 1, 1e9], [1e9 + 1, 1e9 + 1], [1e9, 1e9 + 1]],
            "coordinates too large for the precision",
        ),
        ([[0, 0], [1e154, 0], [0, 1e154]], "coordinates up to 1e+154, beyond"),
        (
            [[math.cos(a), math.sin(a)] for a in np.linspace(0, 2 * math.pi, 1500, endpoint=False)],
            "1500 vertices, more than 1000",
        ),
    ],
)
def test_shapes_refused_with_their_reason(part: list[Any], expected: str) -> None:
    found = problems_of(with_change("objects[1].parts", [part]))
    assert any(expected in p for p in found), found


def test_at_most_fifty_problems_are_listed() -> None:
    doc = copy.deepcopy(GOOD)
    doc["objects"] = [
        {"id": f"o{i}", "weight": 1.0, "parts": [[[0, 0], [1, 1], [1, 0], [0, 1]]]}
        for i in range(80)
    ]
    found = problems_of(doc)
    assert len(found) == 51 and found[-1] == "(and 30 more problems)"


def test_thousands_of_overlapping_copies_end_quickly() -> None:
    """2,001 copies of one object: a capped list, in seconds, not 2 million lines."""
    import time

    doc = copy.deepcopy(GOOD)
    doc["objects"] = [
        {"id": f"o{i}", "weight": 1.0, "parts": [[[1, 1], [2, 1], [2, 2], [1, 2]]]}
        for i in range(2001)
    ]
    t0 = time.monotonic()
    found = problems_of(doc)
    assert time.monotonic() - t0 < 30
    assert len(found) <= 52
    assert any("overlaps object" in p for p in found)


@given(
    st.lists(
        st.tuples(st.integers(0, 20), st.integers(0, 20), st.integers(0, 6), st.integers(0, 6)),
        max_size=40,
    )
)
def test_overlapping_boxes_are_the_pairs_whose_interiors_meet(
    raw: list[tuple[int, int, int, int]],
) -> None:
    from movplan.scene import overlapping_boxes

    # integer corners make touching boxes common: they must not count
    boxes = np.array([[x, y, x + w, y + h] for x, y, w, h in raw], dtype=float).reshape(-1, 4)
    want = [
        (i, j)
        for i in range(len(boxes))
        for j in range(i + 1, len(boxes))
        if boxes[i, 0] < boxes[j, 2]
        and boxes[j, 0] < boxes[i, 2]
        and boxes[i, 1] < boxes[j, 3]
        and boxes[j, 1] < boxes[i, 3]
    ]
    assert overlapping_boxes(boxes) == want


def test_thousands_of_overlapping_copies_are_reported_briefly() -> None:
    box = [[4, 4], [6, 4], [6, 6], [4, 6]]
    doc = {
        "format": "movplan.scene/1",
        "name": "copies",
        "workspace": {"min": [0, 0], "max": [10, 10]},
        "robot": {"radius": 0.2, "start": [0.5, 0.5], "goal": [9.5, 9.5]},
        "objects": [{"id": f"o{i}", "weight": 1.0, "parts": [box]} for i in range(2001)],
    }
    with pytest.raises(SceneError) as exc:
        parse_scene(doc)
    problems = exc.value.problems
    assert len(problems) == 51
    assert all("overlaps object" in p for p in problems[:50])
    left = 2001 * 2000 // 2 - 50  # every pair overlaps; 50 of them were checked
    assert problems[-1] == f"objects: {left} more pairs of objects whose boxes overlap, not checked"


@pytest.mark.parametrize("axis", ["x", "y"])
def test_a_scene_mirrored_is_the_same_problem_facing_the_other_way(axis: str) -> None:
    """Every bundled scene mirrored loads (its parts keep their turn), the robot's start and
    goal and every part's points mirrored across the workspace's middle, the areas the same;
    mirrored twice, it is the document it was (to rounding)."""
    from movplan.scene import mirrored

    k = "xy".index(axis)
    for path in BUNDLED:
        doc = json.loads(path.read_text())
        lo, hi = doc["workspace"]["min"][k], doc["workspace"]["max"][k]
        flipped = mirrored(doc, axis)
        scene, mirror = parse_scene(doc), parse_scene(flipped, str(path))
        assert mirror.robot.start[k] == pytest.approx(lo + hi - scene.robot.start[k])
        assert mirror.robot.goal[1 - k] == scene.robot.goal[1 - k]
        for a, b in zip(scene.objects, mirror.objects, strict=True):
            assert a.id == b.id and a.weight == b.weight
            for pa, pb in zip(a.parts, b.parts, strict=True):
                assert sorted((lo + hi - pa[:, k]).round(9)) == sorted(pb[:, k].round(9))
                assert area(pa) == pytest.approx(area(pb))
        assert rounded(mirrored(flipped, axis)) == rounded(doc)  # to rounding


def test_a_scene_transposed_is_the_same_problem_turned() -> None:
    """Every bundled scene transposed loads (its parts keep their turn), every point with
    x and y swapped, the areas the same; transposed twice, it is the document it was. Of
    the eight orientations, each is the scene's points moved by its own symmetry of the
    workspace's box."""
    from movplan.scene import ORIENTATIONS, oriented, transposed

    for path in BUNDLED:
        doc = json.loads(path.read_text())
        turned = transposed(doc)
        scene, turn = parse_scene(doc), parse_scene(turned, str(path))
        assert turn.robot.start == scene.robot.start[::-1]
        assert turn.robot.goal == scene.robot.goal[::-1]
        for a, b in zip(scene.objects, turn.objects, strict=True):
            for pa, pb in zip(a.parts, b.parts, strict=True):
                assert sorted(map(tuple, pa[:, ::-1].tolist())) == sorted(map(tuple, pb.tolist()))
                assert area(pa) == pytest.approx(area(pb))
        assert transposed(turned) == doc
    doc = json.loads((SCENES / "paper" / "fig2.json").read_text())
    (x0, y0), (x1, y1) = doc["workspace"]["min"], doc["workspace"]["max"]
    sx, sy = doc["robot"]["start"]
    starts = set()
    for code in ORIENTATIONS:
        x, y = (sy, sx) if "t" in code else (sx, sy)
        lo, hi = ((y0, x0), (y1, x1)) if "t" in code else ((x0, y0), (x1, y1))
        x = lo[0] + hi[0] - x if "x" in code else x
        y = lo[1] + hi[1] - y if "y" in code else y
        turned_scene = parse_scene(oriented(doc, code))
        assert turned_scene.robot.start == pytest.approx((x, y)), code
        # the start and the first object's first corner: no two orientations alike
        corner = turned_scene.objects[0].parts[0].min(axis=0)
        starts.add((*turned_scene.robot.start, *corner.round(9).tolist()))
    assert len(starts) == 8
    with pytest.raises(ValueError, match="orientation must be one of"):
        oriented(doc, "yx")


def rounded(v: Any) -> Any:
    if isinstance(v, float):
        return round(v, 9)
    if isinstance(v, list):
        return [rounded(x) for x in v]
    if isinstance(v, dict):
        return {k: rounded(x) for k, x in v.items()}
    return v


def area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return float(abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) / 2)


def test_a_scene_mirrors_only_along_x_or_y() -> None:
    from movplan.scene import mirrored

    with pytest.raises(ValueError, match="axis"):
        mirrored(json.loads(BUNDLED[0].read_text()), "z")
