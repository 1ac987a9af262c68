"""The command line: exit codes, one-line errors, never a traceback."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest

from .conftest import SCENES, movplan


def test_scene_check_good_files() -> None:
    r = movplan("scene", "check", str(SCENES / "paper"))
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        "OK fig2 (5 objects)",
        "OK fig3 (6 objects)",
        "OK fig4 (5 objects)",
        "OK fig5 (6 objects)",
    ]


def test_scene_check_reports_each_problem_and_exits_2(tmp_path: Path) -> None:
    doc = json.loads((SCENES / "examples" / "doorway.json").read_text())
    doc["robot"]["radius"] = -1
    doc["objects"][1]["weight"] = 0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    r = movplan("scene", "check", str(SCENES / "paper" / "fig2.json"), str(bad))
    assert r.returncode == 2
    lines = r.stdout.splitlines()
    assert lines[0] == "OK fig2 (5 objects)"
    assert f"{bad}: robot.radius: must be > 0, got -1" in lines
    assert f"{bad}: objects[1].weight: must be > 0, got 0" in lines
    assert "Traceback" not in r.stdout + r.stderr


def test_plan_exit_codes() -> None:
    ok = movplan("plan", str(SCENES / "paper" / "fig2.json"))
    assert ok.returncode == 0, ok.stderr
    assert "status     success" in ok.stdout
    fail = movplan("plan", str(SCENES / "paper" / "fig5.json"))
    assert fail.returncode == 1
    assert "status     no_path" in fail.stdout or "budget_exhausted" in fail.stdout


def test_plan_json_output() -> None:
    r = movplan("plan", str(SCENES / "paper" / "fig4.json"), "--json")
    assert r.returncode == 0
    out = json.loads(r.stdout)
    assert out["status"] == "success"
    assert out["plan"][0]["kind"] == "robot"
    assert set(out["cost"]) == {"robot_length", "work", "total"}


def test_bad_input_is_one_line_and_exit_2(tmp_path: Path) -> None:
    cases = [
        ("plan", str(tmp_path / "missing.json")),
        ("plan", str(SCENES / "paper" / "fig2.json"), "--cell-size", "-1"),
        ("plan", str(SCENES / "paper" / "fig2.json"), "--bogus"),
        ("plan", str(SCENES / "paper" / "fig2.json"), "--seed", "abc"),
        ("plan",),
        ("plan", str(SCENES / "paper" / "fig2.json"), "--rrd", str(tmp_path / "a.rrd"), "--spawn"),
        # an integer a log could not carry back (it would come back a float)
        ("plan", str(SCENES / "paper" / "fig2.json"), "--seed", str(2**64)),
        ("plan", str(SCENES / "paper" / "fig2.json"), "--param", "min_advance_steps=" + "9" * 30),
        ("plan", str(SCENES / "paper" / "fig2.json"), "--param", "nope=1"),
    ]
    for args in cases:
        r = movplan(*args)
        assert r.returncode == 2, (args, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1, (args, r.stderr)
        assert r.stderr.startswith("movplan: ")
        assert "Traceback" not in r.stderr


def test_help_on_every_command() -> None:
    for args in [(), ("plan",), ("scene",), ("scene", "check"), ("bench",)]:
        r = movplan(*args, "--help")
        assert r.returncode == 0, args
        assert "Usage" in r.stdout


def test_no_path_says_why_and_shows_no_cost(tmp_path: Path) -> None:
    """A wall across the workspace: the summary names what blocked the last call of L, the
    cost is '-', and the files written and the next commands are printed."""
    doc = {
        "format": "movplan.scene/1",
        "name": "wall",
        "workspace": {"min": [0, 0], "max": [6, 4]},
        "robot": {"radius": 0.3, "start": [1, 2], "goal": [5, 2]},
        "objects": [
            {"id": "wall", "movable": False, "parts": [[[2.9, 0], [3.1, 0], [3.1, 4], [2.9, 4]]]}
        ],
    }
    scene = tmp_path / "wall.json"
    scene.write_text(json.dumps(doc))
    r = movplan("plan", str(scene), "--out", str(tmp_path / "w.mcap"))
    assert r.returncode == 1
    assert "why " in r.stdout and "wall is immovable" in r.stdout
    assert "cost       -" in r.stdout
    assert f"wrote      {tmp_path / 'w.mcap'}" in r.stdout and "movplan validate" in r.stdout


def test_an_executable_run_reports_its_pushes_not_subgoals() -> None:
    """The executable mode has no subgoals: its summary counts the pushes and pulls the plan
    makes and the subtasks the search took (the dead end: one pull, then pushes)."""
    r = movplan("plan", str(SCENES / "examples/dead-end.json"), "--mode", "executable")
    assert r.returncode == 0, r.stderr
    assert "subgoals" not in r.stdout
    line = next(x for x in r.stdout.splitlines() if x.startswith("pushes "))
    got = re.fullmatch(r"pushes +(\d+) push(es)?, (\d+) pulls?, after (\d+) subtasks?", line)
    assert got is not None, line
    assert int(got.group(3)) >= 1 and int(got.group(4)) >= 1
    r = movplan("plan", str(SCENES / "paper/fig2.json"))
    assert "subgoals   " in r.stdout and "pushes " not in r.stdout


def test_bench_orientations_turns_each_world_eight_ways() -> None:
    """``bench --orientations --quick``: one Moghaddam world in all eight orientations, a
    row of eight outcomes with their subtasks, and a summary that counts the runs it
    returns; every log valid under --physical. With another bench it is refused."""
    from replay.bench import bench_orientations

    lines: list[str] = []
    runs = bench_orientations(True, lines.append)
    assert len(runs) == 8 and len({r.orientation for r in runs}) == 8
    row = next(line for line in lines if line.strip().startswith("mog01"))
    assert len(row.split()) == 1 + 2 * 8
    solved = sum(r.status == "success" for r in runs)
    assert f"solved {solved}/8 " in lines[-1] and "0 invalid" in lines[-1]
    assert all(r.valid for r in runs) and not any(r.proved for r in runs)
    r = movplan("bench", "--orientations", "--modes")
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == ["movplan: --orientations goes alone"]


def _planned_ends(monkeypatch: pytest.MonkeyPatch) -> list[tuple[Any, Any]]:
    """The start and goal of each run the benches of ``replay.bench`` plan, as they plan
    them."""
    import replay.bench as rb

    planned: list[tuple[Any, Any]] = []
    real = rb._mode_run

    def spy(scene: Any, *args: Any) -> Any:
        planned.append((tuple(scene.robot.start), tuple(scene.robot.goal)))
        return real(scene, *args)

    monkeypatch.setattr(rb, "_mode_run", spy)
    return planned


def test_bench_orientations_reversed_swaps_each_worlds_start_and_goal(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """``--reversed``: the same worlds with the robot starting at the goal, in each of the
    eight orientations. Without --orientations it is refused."""
    import replay.bench as rb
    from movplan.scene import ORIENTATIONS, load_scene, oriented

    planned = _planned_ends(monkeypatch)
    lines: list[str] = []
    runs = rb.bench_orientations(True, lines.append, reverse=True)
    assert len(runs) == 8 and "start and goal swapped" in lines[0]
    assert all(r.valid for r in runs)
    doc = load_scene(SCENES / "bench" / "moghaddam-2016" / "mog01.json").document
    turned = [oriented(doc, c)["robot"] for c in ORIENTATIONS]
    assert planned == [(tuple(t["goal"]), tuple(t["start"])) for t in turned]
    r = movplan("bench", "--reversed")
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == ["movplan: --reversed goes with --orientations"]


def test_bench_phases_plans_at_each_lattice_phase_and_puts_the_lattice_back(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """``bench --phases --quick``: one world at the first two lattice phases, each run with
    the lattice there, a line per phase, and the lattice where it was afterwards."""
    import movplan.task_planner as tp
    import replay.bench as rb

    seen: list[tuple[float, float]] = []
    real = rb._mode_run

    def spy(scene: Any, *args: Any) -> Any:
        seen.append(tp.LATTICE_PHASE)
        return real(scene, *args)

    monkeypatch.setattr(rb, "_mode_run", spy)
    before = tp.LATTICE_PHASE
    lines: list[str] = []
    got = rb.bench_phases(True, lines.append)
    assert seen == list(rb.PHASES[:2]) and list(got) == list(rb.PHASES[:2])
    assert before == tp.LATTICE_PHASE
    assert len(lines) == 3 and all("solved 1/1" in x and "0 invalid" in x for x in lines[1:])
    r = movplan("bench", "--phases", "--modes")
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == ["movplan: --phases goes alone"]


def test_bench_tasks_plans_drawn_tasks_as_drawn_and_transposed(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """``bench --tasks --quick``: two drawn tasks of one world, each as drawn and
    transposed, every log validated; the runs planned are those tasks."""
    import replay.bench as rb
    from movplan.hard_tasks import hard_task
    from movplan.scene import load_scene, oriented

    planned = _planned_ends(monkeypatch)
    lines: list[str] = []
    runs = rb.bench_tasks(True, lines.append)
    assert [r.orientation for r in runs] == ["1000", "1000t", "1001", "1001t"]
    assert all(r.valid for r in runs)
    assert "solved 4/4" in lines[-1] and "0 invalid" in lines[-1]
    doc = load_scene(SCENES / "bench" / "moghaddam-2016" / "mog01.json").document
    drawn = [hard_task(doc, s) for s in rb.TASK_SEEDS[:2]]
    want = []
    for d in drawn:
        assert d is not None
        for code in ("", "t"):
            robot = oriented(d, code)["robot"]
            want.append((tuple(robot["start"]), tuple(robot["goal"])))
    assert planned == want
    r = movplan("bench", "--tasks", "--phases")
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == ["movplan: --tasks goes alone"]


def test_bench_mirror_goes_with_modes_and_is_one_of_the_orientations() -> None:
    for args, said in [
        (("bench", "--mirror", "x"), "--mirror goes with --modes"),
        (
            ("bench", "--modes", "--mirror", "z"),
            "--mirror must be one of x, y, xy, t, tx, ty, txy, got 'z'",
        ),
    ]:
        r = movplan(*args)
        assert r.returncode == 2
        assert r.stderr.strip().splitlines() == [f"movplan: {said}"]
