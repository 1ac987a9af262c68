"""Never report success on failure (#16): each case built in code, asserting the exit code,
one line, no traceback, nothing left looking complete and the previous good file intact."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import orjson
import pytest

from movplan import load_scene, resolve_params
from movplan.files import AtomicFile, FileError, remove_stale_partials, write_atomic
from recorder.errors import WriterError
from recorder.record import record_plan
from recorder.suite import _failed, log_name
from recorder.summary import write_summary
from replay.reader import read_log

from .conftest import ROOT, SCENES, movplan, movplan_process

FIG2 = str(SCENES / "paper" / "fig2.json")
FIG5 = str(SCENES / "paper" / "fig5.json")
GOLDEN_FIG2 = ROOT / "tests" / "golden" / "fig2.mcap"


def one_line(r: subprocess.CompletedProcess[str], code: int = 2) -> str:
    assert r.returncode == code, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("movplan: "), r.stderr
    assert "Traceback" not in r.stderr
    return lines[0]


def test_a_suite_into_a_folder_that_holds_one_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "s"
    assert movplan("suite", FIG2, "--seeds", "0..1", "--out", str(out)).returncode == 0
    before = (out / "summary.json").read_bytes()
    line = one_line(movplan("suite", FIG2, "--seeds", "0..1", "--out", str(out)))
    assert "--force" in line and "--resume" in line
    assert (out / "summary.json").read_bytes() == before


def test_resume_keeps_the_valid_logs_and_runs_the_rest(tmp_path: Path) -> None:
    out = tmp_path / "s"
    movplan("suite", FIG2, "--seeds", "0..2", "--out", str(out))
    kept = (out / log_name("fig2", 0)).stat().st_mtime_ns
    (out / log_name("fig2", 1)).unlink()
    (out / log_name("fig2", 2)).write_bytes(b"damaged")
    r = movplan("suite", FIG2, "--seeds", "0..2", "--out", str(out), "--resume", "--json")
    assert r.returncode == 0, r.stderr
    assert [row["seed"] for row in json.loads(r.stdout)] == [0, 1, 2]
    assert (out / log_name("fig2", 0)).stat().st_mtime_ns == kept
    assert read_log(out / log_name("fig2", 2)).messages  # run again, valid


def test_summary_json_is_json_with_failed_rows(tmp_path: Path) -> None:
    write_summary(tmp_path, [_failed("x", 0, "boom")], True)
    doc = orjson.loads((tmp_path / "summary.json").read_bytes())
    assert doc["runs"][0]["cost_total"] is None


def test_log_names_never_leave_the_folder() -> None:
    for name in ("../../escaped", "/etc/passwd", "a/b", "..", ""):
        n = log_name(name, 0)
        assert "/" not in n and not n.startswith(".") and n.endswith("-s0.mcap"), n


def test_a_bare_number_is_not_a_percentage(tmp_path: Path) -> None:
    line = one_line(movplan("diff", str(tmp_path), str(tmp_path), "--max-time-regression", "5"))
    assert "5%" in line


@pytest.mark.parametrize(
    "args",
    [
        ("plan", FIG2, "--out", "{d}/x.mcap", "--rrd", "{d}/x.mcap"),
        (
            "replay",
            str(ROOT / "tests" / "golden" / "fig2.mcap"),
            "--rrd",
            "{d}/r.rrd",
            "--until",
            "-5",
        ),
        ("suite", FIG2, "--out", "{d}/s", "--force", "--resume"),
        ("validate", str(ROOT / "tests" / "golden" / "fig2.mcap"), "--tolerance", "-1"),
    ],
)
def test_bad_flags_are_one_line(tmp_path: Path, args: tuple[str, ...]) -> None:
    one_line(movplan(*(a.format(d=tmp_path) for a in args)))
    assert not list(tmp_path.glob("x.mcap"))


def test_version() -> None:
    r = movplan("--version")
    assert r.returncode == 0 and r.stdout.startswith("movplan ")


class _Full:
    """A file that takes ``room`` bytes, then fails as a full disk does."""

    def __init__(self, real: Any, room: int) -> None:
        self.real, self.room = real, room

    def write(self, data: bytes) -> int:
        if len(data) > self.room:
            raise OSError(errno.ENOSPC, "No space left on device")
        self.room -= len(data)
        return int(self.real.write(data))

    def __getattr__(self, name: str) -> Any:
        return getattr(self.real, name)


def _fill_disk(monkeypatch: pytest.MonkeyPatch, room: int) -> None:
    """Every file the atomic writer opens takes ``room`` bytes, then fails as a full disk."""
    real_open = AtomicFile.open
    monkeypatch.setattr(
        AtomicFile, "open", lambda self, mode="wb": _Full(real_open(self, mode), room)
    )


def test_a_full_disk_while_logging_leaves_nothing_looking_complete(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "run.mcap"
    _fill_disk(monkeypatch, 4096)
    scene = load_scene(FIG2)
    with pytest.raises(WriterError, match=r"(?i)no space left"):
        record_plan(scene, resolve_params(scene.planner), out)
    assert not out.exists()
    assert not list(tmp_path.glob(".*partial*"))


def test_two_writers_racing_for_one_name(tmp_path: Path) -> None:
    target = tmp_path / "x.txt"
    a, b = AtomicFile(target), AtomicFile(target)
    a.write("first")
    b.write("second")
    a.commit()
    with pytest.raises(FileError, match=r"appeared while writing"):
        b.commit()
    assert target.read_text() == "first"
    assert not list(tmp_path.glob(".*partial*"))


def test_force_replaces_only_a_regular_file(tmp_path: Path) -> None:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    link = tmp_path / "link"
    link.symlink_to(tmp_path / "elsewhere")
    for target in (fifo, link):
        with pytest.raises(FileError, match=r"not a regular file"):
            write_atomic(target, "x", force=True)
    regular = tmp_path / "f"
    regular.write_text("old")
    write_atomic(regular, "new", force=True)
    assert regular.read_text() == "new"


def test_stale_partials_of_dead_processes_are_removed(tmp_path: Path) -> None:
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    )
    stale = tmp_path / f".run.mcap.partial-{dead.stdout.strip()}"
    stale.write_bytes(b"x")
    live = tmp_path / f".other.mcap.partial-{os.getpid()}"
    live.write_bytes(b"x")
    assert remove_stale_partials(tmp_path) == [stale]
    assert live.exists() and not stale.exists()


def test_sigterm_finishes_the_run_as_interrupted(tmp_path: Path) -> None:
    """What a CI timeout sends: the run ends after the current local move, with status
    interrupted and a finished, valid log. The signal goes as soon as the log's partial file
    exists (the handler is in by then): a wait after it raced the run on a fast machine,
    where Fig. 5 at this step plans in about 0.35 s."""
    out = tmp_path / "run.mcap"
    proc = movplan_process("plan", FIG5, "--out", str(out), "-p", "step=0.002")
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob(".run.mcap.partial-*")) and time.monotonic() < deadline:
        time.sleep(0.005)
    proc.send_signal(signal.SIGTERM)
    stdout, _ = proc.communicate(timeout=120)
    assert proc.returncode == 1, stdout
    assert "interrupted" in stdout
    log = read_log(out)
    assert log.messages[-1].event.status == "interrupted"  # type: ignore[attr-defined]


def test_a_decompression_bomb_is_refused_unopened(tmp_path: Path) -> None:
    from .logtools import good_log, raw_messages, write_raw

    msgs = raw_messages(good_log(tmp_path))
    msgs[1]["data"]["document"]["x-bomb"] = "0" * (50 * 2**20)
    bomb = tmp_path / "bomb.mcap"
    write_raw(msgs, bomb)
    assert bomb.stat().st_size < 2**20
    t0 = time.monotonic()
    line = one_line(movplan("validate", str(bomb)))
    assert "implausible chunk size" in line and time.monotonic() - t0 < 20


def test_render_png_needs_no_system_tool(tmp_path: Path) -> None:
    env = {**os.environ, "PATH": str(tmp_path)}  # no rsvg-convert, no chromium
    out = tmp_path / "run.svg"
    r = movplan("render", str(GOLDEN_FIG2), "-o", str(out), "--png", env=env)
    assert r.returncode == 0, r.stderr
    png = out.with_suffix(".png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 10_000
    assert not list(tmp_path.glob(".*partial*"))


def test_a_png_that_cannot_be_written_leaves_no_svg_either(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import replay.render

    def broken(svg: str) -> bytes:
        raise replay.render.ReplayError("the SVG does not rasterise: test")

    monkeypatch.setattr(replay.render, "rasterise", broken)
    from typer.testing import CliRunner

    from movplan.cli.main import app

    out = tmp_path / "run.svg"
    r = CliRunner().invoke(app, ["render", str(GOLDEN_FIG2), "-o", str(out), "--png"])
    assert r.exit_code == 2 and "does not rasterise" in r.output
    assert not out.exists() and not list(tmp_path.glob(".*partial*"))


@pytest.mark.parametrize(
    "args",
    [
        (FIG2, "--cell-size", "0.001"),
        (str(SCENES / "bench" / "warehouse-50m-200.json"), "--samples-per-cell", "100000"),
        (FIG2, "--max-memory", "0.00001"),
        (FIG2, "--mode", "executable", "--max-memory", "0.00001"),
    ],
)
def test_a_grid_too_large_is_refused_before_allocating(args: tuple[str, ...]) -> None:
    t0 = time.monotonic()
    line = one_line(movplan("plan", *args))
    assert "needs about" in line and "GiB" in line and "--max-memory" in line
    assert time.monotonic() - t0 < 30


def test_an_executable_roadmap_too_large_is_refused_before_allocating(tmp_path: Path) -> None:
    """A 20 km square workspace: the executable mode's lattice (every half robot radius)
    would be 1.8e10 points; under the default limit (half the machine's memory) the run is
    refused in one line naming the size, and no log is left looking complete."""
    doc = {
        "format": "movplan.scene/1",
        "name": "huge",
        "workspace": {"min": [0, 0], "max": [20000, 20000]},
        "robot": {"radius": 0.3, "start": [1, 1], "goal": [19999, 19999]},
        "objects": [],
    }
    scene = tmp_path / "huge.json"
    scene.write_text(json.dumps(doc))
    out = tmp_path / "run.mcap"
    t0 = time.monotonic()
    line = one_line(movplan("plan", str(scene), "--mode", "executable", "--out", str(out)))
    assert "roadmap" in line and "points" in line and "--max-memory" in line
    assert not out.exists()
    assert time.monotonic() - t0 < 30


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("--cell-size", "1e-300"), "cells across"),
        (("--cell-size", "1e-320"), "cells across"),
        (("--global", "voronoi", "--cell-size", "1e-300"), "subgoals"),
        (("--global", "voronoi", "--cell-size", "1e-6"), "subgoals"),
    ],
)
def test_a_vanishing_cell_size_is_refused(
    tmp_path: Path, args: tuple[str, ...], needle: str
) -> None:
    out = tmp_path / "run.mcap"
    line = one_line(movplan("plan", FIG2, *args, "--out", str(out)))
    assert needle in line and "larger cell_size" in line
    assert not out.exists() and not list(tmp_path.glob(".*partial*"))


def test_a_full_disk_while_rendering_leaves_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """render writes through the atomic writer: a full disk at the write call is one error,
    exit 2, and neither the SVG nor its temporary file is left."""
    from movplan.cli import main

    _fill_disk(monkeypatch, 100)
    out = tmp_path / "run.svg"
    golden = str(ROOT / "tests" / "golden" / "fig2.mcap")
    monkeypatch.setattr(sys, "argv", ["movplan", "render", golden, "-o", str(out)])
    with pytest.raises(SystemExit) as stop:
        main()
    assert stop.value.code == 2
    assert not out.exists() and not list(tmp_path.glob(".*partial*"))


def test_sigterm_to_a_suite_with_workers_keeps_every_finished_log(tmp_path: Path) -> None:
    """What a CI timeout sends, to a suite of two workers: exit 130, a summary marked
    incomplete that holds every log on disk, and no worker left behind."""
    out = tmp_path / "s"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "movplan",
            "suite",
            str(SCENES / "bench"),
            "--seeds",
            "0..40",
            "--workers",
            "2",
            "--out",
            str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while len(list(out.glob("*.mcap"))) < 4 and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    proc.communicate(timeout=120)
    assert proc.returncode == 130
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] is False
    logged = {r["log"] for r in summary["runs"]}
    assert {p.name for p in out.glob("*.mcap")} <= logged
    children = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True)
    assert children.stdout.strip() == ""


def test_a_full_disk_under_an_rrd_is_an_error_not_a_truncated_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from replay.view import replay_to_rerun

    rrd = tmp_path / "run.rrd"
    _fill_disk(monkeypatch, 4096)
    scene = load_scene(FIG2)
    with pytest.raises(WriterError, match=r"(?i)no space left"):
        record_plan(scene, resolve_params(scene.planner), None, ("file", str(rrd)))
    assert not rrd.exists()
    log = read_log(ROOT / "tests" / "golden" / "fig2.mcap")
    with pytest.raises(WriterError, match=r"(?i)no space left"):
        replay_to_rerun(log, ("file", str(rrd)))
    assert not rrd.exists()
    assert not list(tmp_path.glob(".*partial*"))


def test_an_rrd_holds_the_whole_recording(tmp_path: Path) -> None:
    import rerun.chunk

    rrd = tmp_path / "run.rrd"
    scene = load_scene(FIG2)
    record_plan(scene, resolve_params(scene.planner), None, ("file", str(rrd)))
    reader = rerun.chunk.RrdReader(str(rrd))
    entities = {c.entity_path for c in reader.stream()}
    assert {"/world/robot", "/world/plan", "/stats/lengths", "/stats/counts", "/log"} <= entities


@pytest.mark.parametrize(
    ("flag", "needle"),
    [
        (("--connect", "foo"), "not a rerun gRPC URL"),
        (("--connect", "rerun+http://127.0.0.1:70000/proxy"), "port"),
        (("--connect", "rerun+http://127.0.0.1:{port}/proxy"), "no rerun viewer is listening"),
        (("--spawn",), "no display"),
    ],
)
def test_a_stream_nobody_receives_is_refused_before_the_run(
    tmp_path: Path, flag: tuple[str, ...], needle: str
) -> None:
    import socket

    with socket.socket() as s:
        # a port that was free a moment ago: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env_free = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    args = [a.format(port=port) for a in flag]
    r = movplan(
        "plan",
        FIG2,
        "--out",
        str(tmp_path / "x.mcap"),
        *args,
        env=env_free,
    )
    assert needle in one_line(r)
    assert not list(tmp_path.iterdir())


def _summary_span(data: bytes) -> tuple[int, int]:
    import struct

    footer_at = len(data) - 8 - 29
    (summary_start,) = struct.unpack_from("<Q", data, footer_at + 9)
    return summary_start, footer_at


def test_recovery_trusts_the_data_section_over_a_damaged_summary() -> None:
    from replay.reader import parse_log
    from replay.validate import validate

    good = GOLDEN_FIG2.read_bytes()
    whole = parse_log(good)
    begin, end = _summary_span(good)
    # every fourth byte of the summary, each flipped alone: schema and channel copies included
    for pos in range(begin, end, 4):
        bad = bytearray(good)
        bad[pos] ^= 0x10
        log = parse_log(bytes(bad), recover=True)
        assert len(log.messages) == len(whole.messages), pos
        assert log.schemas == whole.schemas, pos
        assert log.partial and log.damage, pos
        validate(log)  # a verdict, never an exception


@pytest.mark.parametrize("pos", [9, 10, 12, 16, 20, 22, 26])
def test_recovery_reads_past_a_damaged_header(tmp_path: Path, pos: int) -> None:
    bad = bytearray(GOLDEN_FIG2.read_bytes())
    bad[pos] ^= 0x04
    path = tmp_path / "bad.mcap"
    path.write_bytes(bytes(bad))
    one_line(movplan("validate", str(path)))
    r = movplan("validate", str(path), "--recover")
    assert r.returncode == 1 and "Traceback" not in r.stderr, r.stderr
    n = len(read_log(GOLDEN_FIG2).messages)
    assert f"PARTIAL: {path}: 0 violation(s) in the {n} messages salvaged" in r.stdout


def test_a_damaged_header_over_another_tools_data_stays_foreign(tmp_path: Path) -> None:
    from .logtools import raw_messages, write_raw

    msgs = raw_messages(GOLDEN_FIG2)
    foreign = [dict(m, schema="ros.Thing") for m in msgs]
    data = write_raw(foreign, profile="movplen")
    path = tmp_path / "foreign.mcap"
    path.write_bytes(data)
    assert "no movplan schema" in one_line(movplan("validate", str(path), "--recover"))


def test_a_log_without_crcs_says_so(tmp_path: Path) -> None:
    from .logtools import raw_messages, write_raw

    path = tmp_path / "nocrc.mcap"
    write_raw(raw_messages(GOLDEN_FIG2), path, crcs=False)
    r = movplan("validate", str(path))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "CRCs absent" in r.stdout and "chunk(s)" in r.stdout
    ok = movplan("validate", str(GOLDEN_FIG2))
    assert ok.returncode == 0 and "CRCs absent" not in ok.stdout
    js = json.loads(movplan("validate", str(path), "--json").stdout)
    assert "the data section" in js["crcs_absent"]


def test_compare_shows_progress_and_refuses_zero_repeats() -> None:
    r = movplan("compare", FIG2, "--repeats", "1")
    assert r.returncode == 0, r.stderr
    assert "compare [" in r.stderr and "2/2 runs" in r.stderr
    assert "| grid |" in r.stdout
    assert "--repeats" in one_line(movplan("compare", FIG2, "--repeats", "0"))


def test_suite_params_apply_to_every_run_and_bad_ones_are_refused(tmp_path: Path) -> None:
    out = tmp_path / "s"
    r = movplan("suite", FIG2, "--seeds", "0..1", "--out", str(out), "-p", "global_planner=voronoi")
    assert r.returncode == 0, r.stderr
    for seed in (0, 1):
        log = read_log(out / f"fig2-s{seed}.mcap")
        assert log.manifest is not None and log.manifest.params["global_planner"] == "voronoi"
        assert log.manifest.seed == seed
    assert "global_planner" in one_line(
        movplan("suite", FIG2, "--out", str(tmp_path / "t"), "-p", "global_planner=astar")
    )
    assert "nosuch" in one_line(
        movplan("suite", FIG2, "--out", str(tmp_path / "u"), "-p", "nosuch=1")
    )
    assert not (tmp_path / "t").exists() and not (tmp_path / "u").exists()


def test_suite_timing_repeats_keep_the_least_time(tmp_path: Path) -> None:
    out = tmp_path / "s"
    r = movplan("suite", FIG2, "--out", str(out), "--timing-repeats", "3", "--json")
    assert r.returncode == 0, r.stderr
    (row,) = json.loads(r.stdout)
    assert row["timing"] == "min of 3"
    recorded = read_log(out / "fig2-s0.mcap").events[-1]
    # the least of three, the recorded run among them
    assert row["time_s"] <= recorded.planning_time_s  # type: ignore[attr-defined]
    assert "--timing-repeats" in one_line(
        movplan("suite", FIG2, "--out", str(tmp_path / "t"), "--timing-repeats", "0")
    )
