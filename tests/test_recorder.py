"""The MCAP and rerun sinks: contract topics, determinism, atomic files, Ctrl-C."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader

from movplan import load_scene, plan, resolve_params
from movplan.cli import result_to_json
from movplan.log_format import CLOCK_EPOCH_NS, CLOCK_NS_PER_STEP, VIEW_PREFIX
from recorder.errors import WriterError
from recorder.mcap_sink import McapSink
from recorder.record import record_plan

from .conftest import SCENES, movplan_process

FIG4 = SCENES / "paper" / "fig4.json"


def read(path: Path) -> list[tuple[str, str, int, int, dict]]:
    out = []
    with open(path, "rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            if channel.topic.startswith(VIEW_PREFIX):
                continue  # Foxglove's view beside the record (test_foxglove.py)
            out.append(
                (
                    channel.topic,
                    schema.name,
                    message.sequence,
                    message.log_time,
                    json.loads(message.data),
                )
            )
    return out


def record(tmp_path: Path, name: str = "run.mcap", scene: Path = FIG4) -> tuple[Path, object]:
    sc = load_scene(scene)
    path = tmp_path / name
    result = record_plan(sc, resolve_params(sc.planner), path)
    return path, result


def test_contract_topics_and_order(tmp_path: Path) -> None:
    path, _ = record(tmp_path)
    msgs = read(path)
    assert msgs[0][0] == "/run/manifest"
    assert msgs[1][0] == "/scene"
    assert msgs[-1][0] == "/result"
    assert [m[2] for m in msgs] == list(range(len(msgs)))
    assert all(m[1] == "movplan." + m[1].split(".", 1)[1] for m in msgs)
    steps = [m[4]["step"] for m in msgs]
    assert steps == sorted(steps) and len(set(steps)) == len(steps)
    # the logical step on the log's clock: 2000-01-01 plus 10 ms a step
    assert all(m[3] == CLOCK_EPOCH_NS + m[4]["step"] * CLOCK_NS_PER_STEP for m in msgs)
    manifest = msgs[0][4]
    assert manifest["log_format"] == "movplan.log/1"
    assert manifest["scene_digest"] == load_scene(FIG4).digest()
    assert set(manifest["libraries"]) >= {"numpy", "shapely", "python"}
    assert msgs[1][4]["document"] == json.loads(FIG4.read_text())


def test_recorded_result_equals_the_in_process_result(tmp_path: Path) -> None:
    path, result = record(tmp_path)
    logged = read(path)[-1][4]
    expected = result_to_json(result)  # type: ignore[arg-type]
    for key in ("status", "plan", "final_offsets", "cost", "counters", "subgoals"):
        assert logged[key] == json.loads(json.dumps(expected[key])), key
    assert logged["planning_time_s"] == pytest.approx(result.planning_time_s)  # type: ignore[attr-defined]


def test_identical_runs_give_identical_messages_but_the_wall_clock(tmp_path: Path) -> None:
    a, _ = record(tmp_path, "a.mcap")
    b, _ = record(tmp_path, "b.mcap")
    ma, mb = read(a), read(b)
    assert len(ma) == len(mb)
    for x, y in zip(ma, mb, strict=True):
        x[4].pop("planning_time_s", None)
        y[4].pop("planning_time_s", None)
        assert x == y


def test_never_overwrites_unless_forced(tmp_path: Path) -> None:
    path, _ = record(tmp_path)
    before = path.read_bytes()
    with pytest.raises(WriterError, match="exists; pass --force"):
        McapSink(path)
    assert path.read_bytes() == before
    sink = McapSink(path, force=True)
    sink.close()
    assert path.read_bytes() != before


def test_a_crash_leaves_no_file_that_looks_complete(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"

    class Boom(Exception):
        pass

    class Exploding:
        def __init__(self) -> None:
            self.n = 0

        def emit(self, event: object) -> None:
            self.n += 1
            if self.n == 50:
                raise Boom

    with pytest.raises(Boom), McapSink(path) as sink:
        from recorder.sinks import TeeSink

        plan(load_scene(FIG4), sink=TeeSink([sink, Exploding()]))
    assert not path.exists()
    assert list(tmp_path.iterdir()) == []


def test_interrupted_run_ends_with_a_finished_valid_file(tmp_path: Path) -> None:
    sc = load_scene(SCENES / "paper" / "fig2.json")
    path = tmp_path / "run.mcap"
    calls = iter(range(1000))
    with McapSink(path) as sink:
        result = plan(sc, sink=sink, cancel=lambda: next(calls) >= 3)
    assert result.status == "interrupted"
    msgs = read(path)
    assert msgs[-1][0] == "/result"
    assert msgs[-1][4]["status"] == "interrupted"


def test_ctrl_c_on_the_command_line(tmp_path: Path) -> None:
    from movplan.warehouse import make_warehouse

    doc = make_warehouse(50, 200, 3)
    doc["planner"].update(cell_size=0.5, samples_per_cell=4)
    scene = tmp_path / "big.json"
    scene.write_text(json.dumps(doc))
    out = tmp_path / "run.mcap"
    proc = movplan_process("plan", str(scene), "--out", str(out))
    deadline = time.monotonic() + 60
    while not any(p.name.startswith(".run.mcap.partial") for p in tmp_path.iterdir()):
        assert time.monotonic() < deadline and proc.poll() is None
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 1, stderr
    assert "status     interrupted" in stdout
    assert "Traceback" not in stderr
    msgs = read(out)
    assert msgs[-1][4]["status"] == "interrupted"
    assert {p.name for p in tmp_path.iterdir()} == {"big.json", "run.mcap"}


def test_rerun_file_passes_rrd_verify(tmp_path: Path) -> None:
    from recorder.rerun_sink import RerunSink

    rrd = tmp_path / "run.rrd"
    sink = RerunSink(("file", str(rrd)))
    plan(load_scene(FIG4), sink=sink)
    sink.close()
    assert rrd.stat().st_size > 10_000
    rerun = shutil.which("rerun", path=os.path.dirname(sys.executable))
    assert rerun is not None
    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    r = subprocess.run(
        [rerun, "rrd", "verify", str(rrd)], capture_output=True, text=True, timeout=120, env=env
    )
    assert r.returncode == 0, r.stderr
    assert "verified without error" in r.stdout + r.stderr


def test_rerun_file_refuses_to_overwrite(tmp_path: Path) -> None:
    from recorder.rerun_sink import RerunSink

    rrd = tmp_path / "run.rrd"
    rrd.write_bytes(b"keep")
    with pytest.raises(WriterError):
        RerunSink(("file", str(rrd)))
    assert rrd.read_bytes() == b"keep"


def test_plan_streams_to_a_running_viewer_server(tmp_path: Path) -> None:
    import socket

    import rerun_cli

    # the viewer binary itself: the ``rerun`` script is a wrapper that would outlive a kill
    rerun = Path(rerun_cli.__file__).parent / "rerun"
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    server = subprocess.Popen(
        [str(rerun), "--serve-grpc", "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        env=env,
    )
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.1)
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "movplan",
                "plan",
                str(FIG4),
                "--connect",
                f"rerun+http://127.0.0.1:{port}/proxy",
            ],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert r.returncode == 0, r.stderr
        assert "status     success" in r.stdout
    finally:
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
