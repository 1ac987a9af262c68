"""The Foxglove view (#20): every message decodes with Foxglove's published schemas, the
scene's objects are drawn where the log puts them, and the clock is the documented one."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from foxglove_schemas_protobuf.Log_pb2 import Log as FoxLog
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from google.protobuf import descriptor_pb2
from mcap.reader import make_reader

from movplan.events import ObjectMoved, SceneLoaded
from movplan.log_format import CLOCK_EPOCH_NS as EPOCH
from movplan.log_format import CLOCK_NS_PER_STEP as STEP_NS
from replay.foxglove import export_foxglove
from replay.reader import read_log

from .conftest import ROOT, movplan

CLASSES = {"foxglove.SceneUpdate": SceneUpdate, "foxglove.Log": FoxLog}


def _view(tmp_path: Path, name: str) -> tuple[object, list[tuple[str, int, object]]]:
    log = read_log(ROOT / "tests" / "golden" / f"{name}.mcap")
    out = tmp_path / "view.mcap"
    n = export_foxglove(log, out)
    msgs = []
    with out.open("rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages():
            assert schema is not None and schema.encoding == "protobuf"
            assert channel.message_encoding == "protobuf"
            files = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
            assert any(fd.package == "foxglove" for fd in files.file)
            cls = CLASSES[schema.name]
            decoded = cls.FromString(message.data)
            assert decoded.SerializeToString() == message.data
            msgs.append((channel.topic, message.log_time, decoded))
    assert len(msgs) == n
    return log, msgs


@pytest.mark.parametrize("name", sorted(p.stem for p in (ROOT / "tests" / "golden").glob("*.mcap")))
def test_every_message_decodes_with_foxglove_schemas(tmp_path: Path, name: str) -> None:
    log, msgs = _view(tmp_path, name)
    times = [t for _, t, _ in msgs]
    assert times == sorted(times) and times[0] >= EPOCH
    steps = {m.event.step for m in log.messages}
    assert all((t - EPOCH) % STEP_NS == 0 and (t - EPOCH) // STEP_NS in steps for t in times)
    logs = [m for topic, _, m in msgs if topic == "/foxglove/log"]
    assert logs and logs[-1].message.startswith("result: ")


def test_objects_are_drawn_where_the_log_puts_them(tmp_path: Path) -> None:
    log, msgs = _view(tmp_path, "fig2")
    scene = next(m.event for m in log.messages if isinstance(m.event, SceneLoaded)).document
    first = next(m for topic, _, m in msgs if topic == "/foxglove/scene")
    ents = {e.id: e for e in first.entities}
    assert {"border", "robot", "start", "goal"} <= set(ents)
    for obj in scene["objects"]:
        tri = ents[f"object/{obj['id']}"].triangles[0]
        assert len(tri.points) == 3 * sum(len(p) - 2 for p in obj["parts"])
        xs = sorted({round(p.x, 9) for p in tri.points})
        assert xs[0] == pytest.approx(min(v[0] for part in obj["parts"] for v in part))
    # the last motion of each moved object is its entity's last pose
    last = {}
    for m in log.messages:
        if isinstance(m.event, ObjectMoved):
            last[m.event.object_id] = m.event.path[-1]
    drawn = {}
    for topic, _, m in msgs:
        if topic == "/foxglove/scene":
            for e in m.entities:
                if e.id.startswith("object/") and e.triangles:
                    pose = e.triangles[0].pose.position
                    drawn[e.id[len("object/") :]] = (pose.x, pose.y)
    assert last
    for oid, off in last.items():
        assert drawn[oid] == pytest.approx(off)


def test_the_cli_refuses_in_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n" + b"\x00" * 40)
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "movplan",
            "export",
            "foxglove",
            str(bad),
            "-o",
            str(tmp_path / "v.mcap"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.count("\n") == 1
    assert not (tmp_path / "v.mcap").exists()
    good = ROOT / "tests" / "golden" / "fig2.mcap"
    out = tmp_path / "v.mcap"
    out.write_text("keep")
    r = movplan("export", "foxglove", str(good), "-o", str(out))
    assert r.returncode == 2 and "--force" in r.stderr and out.read_text() == "keep"


def test_a_voronoi_run_draws_its_diagrams_and_paths(tmp_path: Path) -> None:
    from movplan import load_scene, resolve_params
    from recorder.record import record_plan

    from .conftest import SCENES

    scene = load_scene(SCENES / "paper" / "fig3.json")
    log_path = tmp_path / "v.mcap"
    record_plan(scene, resolve_params(scene.planner, global_planner="voronoi"), log_path)
    out = tmp_path / "view.mcap"
    export_foxglove(read_log(log_path), out)
    with out.open("rb") as f:
        ids = {
            e.id
            for schema, _c, message in make_reader(f).iter_messages()
            if schema is not None and schema.name == "foxglove.SceneUpdate"
            for e in SceneUpdate.FromString(message.data).entities
        }
    assert {"graph", "candidate", "plan", "trail"} <= ids


def _plan(tmp_path: Path, name: str, *flags: str, scene: str = "paper/fig4") -> Path:
    out = tmp_path / f"{name}{len(flags)}.mcap"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "movplan",
            "plan",
            str(ROOT / "scenes" / f"{scene}.json"),
            "-o",
            str(out),
            *flags,
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    return out


def test_plan_writes_the_view_beside_the_record_on_the_logs_clock(tmp_path: Path) -> None:
    """``plan --out`` carries Foxglove's view by default: every view message decodes with the
    published schemas and sits on the record's clock (2000-01-01 plus 10 ms a step); the
    reader, validate and diff see only the record; ``--no-foxglove`` leaves the view out."""
    from replay.diff import diff_runs
    from replay.validate import validate

    with_view = _plan(tmp_path, "fig4")
    record_times: dict[int, int] = {}
    view: list[tuple[str, int]] = []
    with with_view.open("rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(log_time_order=False):
            if channel.topic.startswith("/foxglove/"):
                assert channel.message_encoding == "protobuf"
                decoded = CLASSES[schema.name].FromString(message.data)
                assert decoded.SerializeToString() == message.data
                view.append((channel.topic, message.log_time))
            else:
                record_times[message.sequence] = message.log_time
    assert {t for t, _ in view} == {"/foxglove/scene", "/foxglove/log"}
    assert all((t - EPOCH) % STEP_NS == 0 for _, t in view)
    assert min(t for _, t in view) >= min(record_times.values()) >= EPOCH
    log = read_log(with_view)
    assert len(log.messages) == len(record_times)
    assert validate(log).ok
    without = _plan(tmp_path, "fig4", "--no-foxglove")
    with without.open("rb") as f:
        topics = {c.topic for c in make_reader(f).get_summary().channels.values()}
    assert not any(t.startswith("/foxglove/") for t in topics)
    assert diff_runs(log, read_log(without)).equivalent


def test_subgoals_are_coloured_by_node_cost(tmp_path: Path) -> None:
    """Green cheap, red dear, as in rerun: the dearest subgoal is redder than the cheapest."""
    from movplan.events import SubgoalSampled

    log, msgs = _view(tmp_path, "fig4")
    costs = [m.event.node_cost for m in log.messages if isinstance(m.event, SubgoalSampled)]
    spheres = next(
        e.spheres
        for _, _, m in msgs
        if hasattr(m, "entities")
        for e in m.entities
        if e.id == "subgoals"
    )
    assert len(spheres) == len(costs)
    order = sorted(range(len(costs)), key=lambda k: costs[k])
    cheap, dear = spheres[order[0]].color, spheres[order[-1]].color
    assert dear.r > cheap.r and cheap.g > dear.g


def test_the_executable_modes_run_is_drawn(tmp_path: Path) -> None:
    """The robot's motions, routes and pushes of an executable run reach the view."""
    out = _plan(tmp_path, "x", "--mode", "executable", scene="examples/doorway")
    texts, robot = [], 0
    with out.open("rb") as f:
        for _schema, channel, message in make_reader(f).iter_messages(log_time_order=False):
            if channel.topic == "/foxglove/log":
                texts.append(FoxLog.FromString(message.data).message)
            elif channel.topic == "/foxglove/scene":
                update = SceneUpdate.FromString(message.data)
                robot += sum(e.id == "robot" for e in update.entities)
    assert any(t.startswith("push crate") for t in texts)
    assert any(t.startswith("task state 0") for t in texts)
    assert robot >= 3  # approach, push, travel
