"""Replay and validation from the log alone: good runs pass, faults are caught, damage is
one clear line."""

from __future__ import annotations

import copy
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from movplan import load_scene, plan
from movplan.events import ObjectMoved, RunResult, SlideProgress
from replay.errors import ReaderError
from replay.reader import parse_log, read_log
from replay.state import Replay
from replay.validate import validate

from .conftest import SCENES, movplan
from .logtools import good_log, raw_messages, renumber, write_raw


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    tmp = tmp_path_factory.mktemp("logs")
    return {name: good_log(tmp, name) for name in ("fig2", "fig3", "fig4", "fig5")}


@pytest.mark.parametrize("name", ["fig2", "fig3", "fig4", "fig5"])
def test_good_logs_validate(logs: dict[str, Path], name: str) -> None:
    report = validate(read_log(logs[name]), rerun_planner=True)
    assert report.violations == []
    assert report.ok


def test_reading_from_a_non_seekable_stream(logs: dict[str, Path]) -> None:
    proc = subprocess.Popen(["cat", str(logs["fig4"])], stdout=subprocess.PIPE)
    assert proc.stdout is not None
    log = read_log(proc.stdout)
    proc.wait()
    assert len(log.messages) == len(read_log(logs["fig4"]).messages)


def test_state_at_any_event_rebuilds_the_world(logs: dict[str, Path]) -> None:
    log = read_log(logs["fig2"])
    replay = Replay(log.events)
    first_move = next(i for i, e in enumerate(log.events) if isinstance(e, ObjectMoved))
    before = replay.state_at(first_move - 1)
    after = replay.state_at(first_move)
    assert before.offsets["triangle"] == (0.0, 0.0)
    assert after.offsets["triangle"] != (0.0, 0.0)
    end = replay.state_at(len(log.events) - 1)
    result = log.events[-1]
    assert isinstance(result, RunResult)
    assert end.offsets == {k: tuple(v) for k, v in result.final_offsets.items()}
    assert end.robot == tuple(load_scene(SCENES / "paper" / "fig2.json").robot.goal)
    assert 1 in end.reached
    assert end.distances[1] < float("inf")
    # the tree as it stood: following parents from t reaches s
    node, hops = 1, 0
    while node != 0 and hops < 10_000:
        node, hops = end.parents[node], hops + 1
    assert node == 0
    slide = next(i for i, e in enumerate(log.events) if isinstance(e, SlideProgress))
    assert replay.state_at(slide).robot == log.events[slide].path[-1]  # type: ignore[attr-defined]


def violations_of(msgs: list, tmp: Path, name: str = "bad.mcap") -> list[str]:
    path = tmp / name
    write_raw(msgs, path)
    return [str(v) for v in validate(read_log(path)).violations]


def test_fault_object_moved_into_an_immovable_one(logs: dict[str, Path], tmp_path: Path) -> None:
    msgs = raw_messages(logs["fig2"])
    move = next(m for m in msgs if m["topic"] == "/local/object_move")
    last = move["data"]["path"][-1]
    move["data"]["path"].append([last[0] + 1.5, last[1]])  # into wall-right
    found = violations_of(msgs, tmp_path)
    assert any("'triangle' penetrates 'wall-right'" in v for v in found), found


def test_fault_robot_segment_through_an_object(logs: dict[str, Path], tmp_path: Path) -> None:
    msgs = raw_messages(logs["fig2"])
    slide = next(m for m in msgs if m["topic"] == "/local/slide")
    path = slide["data"]["path"]
    slide["data"]["path"] = [path[0], [3.5, 5.0], path[0], *path[1:]]  # through the rectangle
    found = violations_of(msgs, tmp_path)
    assert any("robot penetrates 'rectangle'" in v for v in found), found


def test_fault_missing_object_move_event(logs: dict[str, Path], tmp_path: Path) -> None:
    msgs = raw_messages(logs["fig2"])
    i = max(k for k, m in enumerate(msgs) if m["topic"] == "/local/object_move")
    del msgs[i]
    found = violations_of(renumber(msgs), tmp_path)
    assert any("plan is not the reached calls' motions" in v for v in found), found
    assert any("object moves replay 'triangle'" in v for v in found), found


def test_fault_tampered_cost(logs: dict[str, Path], tmp_path: Path) -> None:
    msgs = raw_messages(logs["fig4"])
    msgs[-1]["data"]["cost"]["work"] *= 0.5
    found = violations_of(msgs, tmp_path)
    assert any("cost.work" in v for v in found), found


def test_fault_two_messages_swapped(logs: dict[str, Path], tmp_path: Path) -> None:
    msgs = raw_messages(logs["fig4"])
    k = next(i for i, m in enumerate(msgs) if m["topic"] == "/local/start")
    msgs[k], msgs[k + 1] = msgs[k + 1], msgs[k]
    found = violations_of(msgs, tmp_path)
    assert any("sequence broken" in v for v in found), found


def test_fault_dropped_candidate_sequence(logs: dict[str, Path], tmp_path: Path) -> None:
    msgs = raw_messages(logs["fig5"])
    ks = [i for i, m in enumerate(msgs) if m["topic"] == "/global/candidate"]
    del msgs[ks[3]]
    found = violations_of(renumber(msgs), tmp_path)
    assert any("not on the next edge of the candidate" in v for v in found), found


def test_fault_success_without_reaching_the_goal(logs: dict[str, Path], tmp_path: Path) -> None:
    msgs = raw_messages(logs["fig5"])
    msgs[-1]["data"]["status"] = "success"
    found = violations_of(msgs, tmp_path)
    assert any("claims success" in v for v in found), found


def test_rerun_planner_catches_a_changed_parameter(logs: dict[str, Path], tmp_path: Path) -> None:
    msgs = raw_messages(logs["fig4"])
    msgs[0]["data"]["params"]["samples_per_cell"] = 9
    path = tmp_path / "p.mcap"
    write_raw(msgs, path)
    found = [str(v) for v in validate(read_log(path), rerun_planner=True).violations]
    assert any("re-running the planner gives another event stream" in v for v in found), found


# ------------------------------------------------------------------------------- damage


def test_damaged_files_fuzz(logs: dict[str, Path]) -> None:
    data = logs["fig4"].read_bytes()
    rng = np.random.default_rng(7)
    cuts = sorted({int(x) for x in rng.integers(0, len(data) - 1, size=150)} | {0, 1, 8, 9})
    for n in cuts:
        with pytest.raises(ReaderError) as info:
            parse_log(data[:n], "cut")
        assert "\n" not in str(info.value)
        assert info.value.offset is not None
    for _ in range(200):
        flipped = bytearray(data)
        at = int(rng.integers(0, len(data)))
        flipped[at] ^= 1 << int(rng.integers(0, 8))
        with pytest.raises(ReaderError) as info:
            parse_log(bytes(flipped), "flip")
        assert "\n" not in str(info.value)


def test_recover_keeps_the_prefix_and_says_partial(logs: dict[str, Path]) -> None:
    data = logs["fig5"].read_bytes()
    log = parse_log(data[: len(data) // 2], "half", recover=True)
    assert log.partial
    assert 0 < len(log.messages) < len(read_log(logs["fig5"]).messages)
    report = validate(log)
    assert not report.ok
    assert report.violations == []  # the prefix itself is sound


def test_foreign_and_newer_logs(logs: dict[str, Path], tmp_path: Path) -> None:
    msgs = raw_messages(logs["fig4"])
    foreign = write_raw(msgs, profile="ros2")
    with pytest.raises(ReaderError, match="another tool"):
        parse_log(foreign, "x", recover=True)
    newer = copy.deepcopy(msgs)
    newer[0]["data"]["log_format"] = "movplan.log/2"
    with pytest.raises(ReaderError, match="not one this reader knows"):
        parse_log(write_raw(newer), "x")
    with pytest.raises(ReaderError, match="empty file"):
        parse_log(b"", "x")
    with pytest.raises(ReaderError, match="not an MCAP file"):
        parse_log(b"PK\x03\x04 a zip file", "x")


def test_cli_validate_exit_codes(logs: dict[str, Path], tmp_path: Path) -> None:
    ok = movplan("validate", str(logs["fig2"]))
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert ok.stdout.startswith("OK:")
    msgs = raw_messages(logs["fig2"])
    msgs[-1]["data"]["cost"]["total"] += 1.0
    bad = tmp_path / "bad.mcap"
    write_raw(msgs, bad)
    r = movplan("validate", str(bad))
    assert r.returncode == 1
    assert f"seq {len(msgs) - 1}: cost.total" in r.stdout
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(logs["fig5"].read_bytes()[:30000])
    r = movplan("validate", str(cut))
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "at byte" in r.stderr
    r = movplan("validate", str(cut), "--recover")
    assert r.returncode == 1
    assert "PARTIAL" in r.stdout
    for junk in (b"", b"hello world"):
        f = tmp_path / "junk.mcap"
        f.write_bytes(junk)
        r = movplan("validate", str(f))
        assert r.returncode == 2 and "Traceback" not in r.stderr


def test_cli_info_and_replay(logs: dict[str, Path], tmp_path: Path) -> None:
    r = movplan("info", str(logs["fig2"]), "--json")
    assert r.returncode == 0
    import json

    info = json.loads(r.stdout)
    assert info["status"] == "success"
    assert info["topics"]["/run/manifest"] == 1
    rrd = tmp_path / "replay.rrd"
    r = movplan("replay", str(logs["fig2"]), "--rrd", str(rrd), "--until", "50")
    assert r.returncode == 0, r.stderr
    assert "replayed 51 of" in r.stdout
    assert rrd.stat().st_size > 1000


def test_the_view_is_y_up_like_the_paper_in_the_scenes_own_numbers(tmp_path: Path) -> None:
    """Positions are logged as the scene has them (hovering shows the scene's numbers); the
    transform of /world mirrors y, so the 2D view (y down) shows the world y up."""
    import pyarrow as pa
    import rerun.chunk

    from movplan import load_scene, resolve_params
    from recorder.record import record_plan

    scene = load_scene(SCENES / "paper" / "fig2.json")
    rrd = tmp_path / "run.rrd"
    record_plan(scene, resolve_params(scene.planner), None, ("file", str(rrd)))
    found: dict[str, list[object]] = {}
    for chunk in rerun.chunk.RrdReader(str(rrd)).stream():
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if name.endswith((":positions", ":mat3x3", ":centers")):
                col = batch.column(name)
                found.setdefault(f"{chunk.entity_path} {name.split(':')[-1]}", []).extend(
                    pa.array(col).to_pylist()
                )
    (start, goal) = found["/world/start_goal positions"][0]
    assert start == pytest.approx(list(scene.robot.start))
    assert goal == pytest.approx(list(scene.robot.goal))
    (mat,) = found["/world mat3x3"][0]
    assert mat == pytest.approx([1, 0, 0, 0, -1, 0, 0, 0, 1])
    # the robot's disks run from s to t, in the scene's numbers (none mirrored)
    centres = [c for row in found["/world/robot centers"] for c in row]
    assert any(c == pytest.approx(list(scene.robot.goal), abs=1e-6) for c in centres)
    lo, hi = scene.workspace.min, scene.workspace.max
    assert all(lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1] for x, y in centres)


def test_rerun_fills_every_object_where_it_stands(tmp_path: Path) -> None:
    """Each object has a fill (an RGBA image, rerun 0.41 drawing no filled 2D polygon)
    placed at its lower left corner in the scene's numbers, one pixel a FILL_PIXELS-th of
    the workspace, shaded where the object is and clear elsewhere."""
    import numpy as np
    import pyarrow as pa
    import rerun.chunk
    import shapely

    from movplan import load_scene, resolve_params
    from recorder.record import record_plan
    from recorder.rerun_drawer import FILL_PIXELS, fill_image

    scene = load_scene(SCENES / "paper" / "fig2.json")
    rrd = tmp_path / "run.rrd"
    record_plan(scene, resolve_params(scene.planner), None, ("file", str(rrd)))
    origins: dict[str, list[float]] = {}
    images: set[str] = set()
    for chunk in rerun.chunk.RrdReader(str(rrd)).stream():
        path = str(chunk.entity_path)
        if not path.endswith("/fill"):
            continue
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if name.endswith(":translation"):
                origins[path] = pa.array(batch.column(name)).to_pylist()[0][0]
            if name.endswith(":buffer"):
                images.add(path)
    ids = {o.id for o in scene.objects}
    assert {p.split("/")[3] for p in images} == ids == {p.split("/")[3] for p in origins}
    pixel = max(np.subtract(scene.workspace.max, scene.workspace.min)) / FILL_PIXELS
    for o in scene.objects:
        shape = shapely.union_all([shapely.Polygon(p) for p in o.parts])
        x0, y0 = shape.bounds[:2]
        assert origins[f"/world/objects/{o.id}/fill"][:2] == pytest.approx([x0, y0])
        got = fill_image([p.tolist() for p in o.parts], pixel, [10, 20, 30, 255])
        assert got is not None
        image, _ = got
        # the shaded pixels cover the object's area, to a pixel's rim
        area = float((image[..., 3] > 0).sum()) * pixel**2
        assert area == pytest.approx(shape.area, rel=0.1, abs=4 * pixel * shape.length)


def test_replay_draws_the_same_as_the_live_sink(logs: dict[str, Path], tmp_path: Path) -> None:
    from recorder.rerun_sink import RerunDrawer

    calls_live: list[str] = []
    calls_replay: list[str] = []

    class Spy:
        def __init__(self, out: list[str]) -> None:
            self.out = out

        def log(self, path: str, *args: object, static: bool = False) -> None:
            self.out.append(path)

        def set_time(self, *a: object, **k: object) -> None:
            pass

        def send_columns(self, path: str, *a: object, **k: object) -> None:
            self.out.append(f"{path} (columns)")

    from movplan import MemorySink

    sink = MemorySink()
    plan(load_scene(SCENES / "paper" / "fig2.json"), sink=sink)
    live = RerunDrawer(Spy(calls_live))  # type: ignore[arg-type]
    for e in sink.events:
        live.draw(e)
    again = RerunDrawer(Spy(calls_replay))  # type: ignore[arg-type]
    for e in read_log(logs["fig2"]).events:
        again.draw(e)
    assert calls_live == calls_replay
    assert "/world/graph/subgoals" in calls_live


def test_the_stage_log_gives_no_cost_for_a_run_without_a_plan() -> None:
    from movplan import MemorySink
    from recorder.rerun_sink import RerunDrawer

    class Spy:
        def log(self, path: str, *args: object, static: bool = False) -> None:
            pass

        def set_time(self, *a: object, **k: object) -> None:
            pass

        def send_columns(self, path: str, *a: object, **k: object) -> None:
            pass

    texts: list[str] = []
    sink = MemorySink()
    plan(load_scene(SCENES / "paper" / "fig5.json"), sink=sink)  # no_path, as in the paper
    drawer = RerunDrawer(Spy())  # type: ignore[arg-type]
    drawer.text = lambda msg, level="INFO": texts.append(msg)  # type: ignore[method-assign]
    for e in sink.events:
        drawer.draw(e)
    (result,) = [t for t in texts if t.startswith("result:")]
    assert result == "result: no_path"


@pytest.mark.parametrize("bad", [[1.0], [1.0, True], [1.0, "2"], None])
def test_fault_a_point_deep_in_the_result_plan(
    logs: dict[str, Path], tmp_path: Path, bad: object
) -> None:
    """The validator hands jsonschema the plan's paths cut short once the points after the
    first are seen to be points: a bad one anywhere is still reported, by jsonschema."""
    msgs = raw_messages(logs["fig4"])
    plan_ = msgs[-1]["data"]["plan"]
    k = max(range(len(plan_)), key=lambda i: len(plan_[i]["path"]))
    plan_[k]["path"][-2] = bad
    try:
        found = violations_of(msgs, tmp_path)
    except ReaderError as err:  # the strict decoder may refuse it first: also a clear report
        assert "path" in str(err) or "plan" in str(err), err
        return
    assert any("does not match schema movplan.RunResult" in v for v in found), found


def test_the_result_paths_cut_short_are_all_points() -> None:
    """What ``_thin_paths`` relies on: every item after a path's first is the ``point``
    sub-schema, and nothing else in the plan is."""
    import json

    from movplan.codec import schema_bytes

    schema = json.loads(schema_bytes("RunResult"))
    point = {"items": {"type": "number"}, "maxItems": 2, "minItems": 2, "type": "array"}
    motion = schema["properties"]["plan"]["items"]
    for branch in (motion["then"], motion["else"]):
        assert branch["properties"]["path"]["items"] == point


def _corner_check() -> Any:
    """A validator's geometry check on a box beside the inner corner of an L (two parts),
    with the paper's contact tolerance 0.01."""
    from movplan import parse_scene, resolve_params
    from replay.validate import Checker, GeometryCheck

    doc = {
        "format": "movplan.scene/1",
        "name": "corner",
        "workspace": {"min": [-3.0, -3.0], "max": [3.0, 3.0]},
        "robot": {"radius": 0.2, "start": [-2.5, -2.5], "goal": [-2.5, 2.5]},
        "objects": [
            {
                "id": "ell",
                "movable": False,
                "parts": [
                    [[0, 0], [2, 0], [2, 0.3], [0, 0.3]],
                    [[0, 0.3], [0.3, 0.3], [0.3, 2], [0, 2]],
                ],
            },
            # its lower left corner exactly in the L's inner corner: touching both arms
            {
                "id": "box",
                "weight": 1.0,
                "parts": [[[0.3, 0.3], [0.7, 0.3], [0.7, 0.7], [0.3, 0.7]]],
            },
        ],
    }
    scene = parse_scene(doc)
    ck = Checker()
    return GeometryCheck(scene, resolve_params(scene.planner), ck), ck


@pytest.mark.parametrize(("a", "deep"), [(0.008, True), (0.006, False), (0.004, False)])
def test_union_depth_is_checked_where_no_part_is_too_deep(a: float, deep: bool) -> None:
    """The box slides from clear of the L into its inner corner, a into each arm: each part
    is penetrated by a, below the tolerance, the L itself by a*sqrt(2). The exact union
    depth is asked only beyond the tolerance's length of path from where the box was clear;
    a penetration past the tolerance must still be found, and none reported below it."""
    geo, ck = _corner_check()
    start, end = (0.05, 0.05), (-a, -a)
    geo.object_motion(7, {"ell": (0.0, 0.0), "box": start}, (-2.5, -2.5), "box", [start, end])
    found = [v.message for v in ck.violations]
    if deep:
        assert any("'box' penetrates 'ell' by 0.0113" in m for m in found), found
    else:
        assert found == []


def test_genuine_logs_validate_across_scenes_seeds_and_planners() -> None:
    """The sweep of ``movplan bench --validation-sweep`` at a size that fits in CI: every
    bundled paper and example scene and the two smallest warehouses, seeds 0 and 1, both
    global planners and the executable mode (its logs under --physical): no genuine log is
    rejected."""
    from replay.bench import validation_sweep

    paths = [
        *sorted((SCENES / "paper").glob("*.json")),
        *sorted((SCENES / "examples").glob("*.json")),
        SCENES / "bench" / "warehouse-10m-10.json",
        SCENES / "bench" / "warehouse-20m-40.json",
    ]
    runs, rejected = validation_sweep(paths, [0, 1])
    assert runs == len(paths) * 2 * 3
    assert rejected == []
