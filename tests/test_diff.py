"""Run and suite comparison, the suite runner, and the golden logs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from movplan import load_scene, resolve_params
from movplan.testing import same_values
from recorder.record import record_plan
from recorder.suite import parse_seeds, run_suite
from replay.diff import diff_runs, diff_suites
from replay.errors import ReplayError
from replay.reader import read_log

from .conftest import ROOT, SCENES, movplan
from .golden.regenerate import GOLDEN, expected_summary


def record(tmp: Path, scene: str, name: str, **overrides: object) -> Path:
    sc = load_scene(SCENES / scene)
    out = tmp / name
    record_plan(sc, resolve_params(sc.planner, **overrides), out)
    return out


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_golden_logs_still_reproduce(name: str, tmp_path: Path) -> None:
    golden = ROOT / "tests" / "golden" / f"{name}.mcap"
    fresh = tmp_path / f"{name}.mcap"
    sc = load_scene(ROOT / GOLDEN[name])
    record_plan(sc, resolve_params(sc.planner), fresh)
    d = diff_runs(read_log(golden), read_log(fresh))
    assert d.equivalent, f"behaviour changed: {d.first}; re-record with tests/golden/regenerate.py"
    expected = json.loads((golden.parent / f"{name}.summary.json").read_text())
    # floats to the diff's own tolerance: summed costs move in the last digit when the
    # arithmetic is reordered
    assert same_values(expected_summary(fresh), expected, rel_tol=1e-9, abs_tol=1e-12)


def test_same_seed_is_equivalent_and_another_seed_differs(tmp_path: Path) -> None:
    a = read_log(record(tmp_path, "paper/fig4.json", "a.mcap"))
    b = read_log(record(tmp_path, "paper/fig4.json", "b.mcap"))
    d = diff_runs(a, b)
    assert d.equivalent and d.same_scene and not d.param_changes
    assert d.summary["planning_time_s"][0] != d.summary["planning_time_s"][1]
    c = read_log(record(tmp_path, "paper/fig4.json", "c.mcap", seed=1))
    d = diff_runs(a, c)
    assert not d.equivalent
    assert d.param_changes == {"seed": (0, 1)}
    assert d.first is not None and d.first.topic == "/run/manifest"
    assert d.first_behaviour is not None and d.first_behaviour.topic == "/global/subgoal"


def test_cell_size_change_shows_at_the_grid(tmp_path: Path) -> None:
    a = read_log(record(tmp_path, "paper/fig4.json", "a.mcap"))
    b = read_log(record(tmp_path, "paper/fig4.json", "b.mcap", cell_size=0.9))
    d = diff_runs(a, b)
    assert d.first_behaviour is not None
    assert (d.first_behaviour.topic, d.first_behaviour.field) == ("/global/grid", "cell_size")


def test_tolerances_and_ignore(tmp_path: Path) -> None:
    from .logtools import raw_messages, write_raw

    path = record(tmp_path, "paper/fig4.json", "a.mcap")
    msgs = raw_messages(path)
    msgs[-1]["data"]["cost"]["work"] *= 1 + 1e-7
    bumped = tmp_path / "b.mcap"
    write_raw(msgs, bumped)
    a, b = read_log(path), read_log(bumped)
    assert not diff_runs(a, b).equivalent
    assert diff_runs(a, b, rtol=1e-6).equivalent
    assert diff_runs(
        a, b, ignore=frozenset({"work", "planning_time_s", "libraries", "movplan_version"})
    ).equivalent


def test_seed_ranges() -> None:
    assert parse_seeds("0..3") == [0, 1, 2, 3]
    assert parse_seeds("5") == [5]
    assert parse_seeds("1,4") == [1, 4]
    from recorder.errors import RecorderError

    for bad in ("3..1", "a", "-1"):
        with pytest.raises(RecorderError):
            parse_seeds(bad)


def test_suite_runs_every_scene_and_seed_and_diffs(tmp_path: Path) -> None:
    scenes = [SCENES / "paper" / "fig2.json", SCENES / "paper" / "fig4.json"]
    rows, complete = run_suite(scenes, [0, 1], tmp_path / "A", workers=2)
    assert complete and len(rows) == 4
    assert {(r["scene"], r["seed"]) for r in rows} == {
        (s, k) for s in ("fig2", "fig4") for k in (0, 1)
    }
    summary = json.loads((tmp_path / "A" / "summary.json").read_text())
    assert summary["complete"] is True
    assert (tmp_path / "A" / "summary.csv").read_text().splitlines()[0].startswith("scene,seed")
    for r in rows:
        assert (tmp_path / "A" / r["log"]).exists()
        assert r["lower_bound"] <= r["cost_total"] + 1e-9
    seq, _ = run_suite(scenes, [0, 1], tmp_path / "B", workers=1)
    # the same runs in one process and in two give the same results
    key = ("scene", "seed", "status", "cost_total", "counters")
    assert [{k: r[k] for k in key} for r in seq] == [{k: r[k] for k in key} for r in rows]
    d = diff_suites(tmp_path / "A", tmp_path / "B", max_time_regression=10.0)
    assert d.ok, d.regressions
    assert d.aggregate["median_cost_ratio"] == 1.0


def test_suite_diff_flags_a_regression(tmp_path: Path) -> None:
    scenes = [SCENES / "paper" / "fig4.json"]
    run_suite(scenes, [0], tmp_path / "A")
    run_suite(scenes, [0], tmp_path / "B")
    doc = json.loads((tmp_path / "B" / "summary.json").read_text())
    doc["runs"][0]["cost_total"] *= 1.05
    (tmp_path / "B" / "summary.json").write_text(json.dumps(doc))
    d = diff_suites(tmp_path / "A", tmp_path / "B", max_time_regression=10.0)
    assert not d.ok
    assert any("median cost ratio" in r for r in d.regressions)
    doc["runs"][0]["status"] = "no_path"
    (tmp_path / "B" / "summary.json").write_text(json.dumps(doc))
    d = diff_suites(tmp_path / "A", tmp_path / "B", max_time_regression=10.0)
    assert any("success rate fell" in r for r in d.regressions)
    (tmp_path / "B" / "summary.json").write_text("{}")
    with pytest.raises(ReplayError, match="not a movplan suite summary"):
        diff_suites(tmp_path / "A", tmp_path / "B")


def test_cli_diff_exit_codes(tmp_path: Path) -> None:
    a = record(tmp_path, "paper/fig4.json", "a.mcap")
    b = record(tmp_path, "paper/fig4.json", "b.mcap")
    c = record(tmp_path, "paper/fig4.json", "c.mcap", seed=2)
    assert movplan("diff", str(a), str(b)).returncode == 0
    r = movplan("diff", str(a), str(c), "--json")
    assert r.returncode == 1
    assert json.loads(r.stdout)["param_changes"] == {"seed": [0, 2]}
    r = movplan("diff", str(a), str(tmp_path / "missing.mcap"))
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    r = movplan("diff", str(a), str(tmp_path))
    assert r.returncode == 2


def test_cli_suite_and_suite_diff(tmp_path: Path) -> None:
    r = movplan(
        "suite",
        str(SCENES / "paper" / "fig4.json"),
        "--seeds",
        "0..1",
        "--out",
        str(tmp_path / "A"),
    )
    assert r.returncode == 0, r.stderr
    assert "success rate   100.0%" in r.stdout
    r = movplan(
        "suite",
        str(SCENES / "paper" / "fig4.json"),
        "--seeds",
        "0..1",
        "--out",
        str(tmp_path / "A"),
    )
    assert r.returncode == 2 and "holds a suite already" in r.stderr  # never without --force
    movplan(
        "suite",
        str(SCENES / "paper" / "fig4.json"),
        "--seeds",
        "0..1",
        "--out",
        str(tmp_path / "B"),
    )
    r = movplan("diff", str(tmp_path / "A"), str(tmp_path / "B"), "--max-time-regression", "1000%")
    assert r.returncode == 0, r.stdout
    assert "no regression" in r.stdout
    r = movplan("diff", str(tmp_path / "A"), str(tmp_path / "B"), "--max-cost-regression", "x")
    assert r.returncode == 2


def _rows(times: list[float]) -> list[dict[str, object]]:
    return [
        {
            "scene": "s",
            "seed": i,
            "status": "success",
            "cost_total": 1.0,
            "cost_robot_length": 1.0,
            "cost_work": 0.0,
            "time_s": t,
            "counters": {},
            "log": f"s-s{i}.mcap",
        }
        for i, t in enumerate(times)
    ]


def test_the_time_gate_does_not_fire_on_noise(tmp_path: Path) -> None:
    """Three times slower, but on two runs of a few milliseconds: not judged, and said so;
    the same ratio on twelve runs of 100 ms is a regression."""
    from recorder.summary import write_summary
    from replay.diff import diff_suites

    for name, times in (
        ("a", [0.004] * 2),
        ("b", [0.012] * 2),
        ("c", [0.1] * 12),
        ("d", [0.3] * 12),
    ):
        (tmp_path / name).mkdir()
        write_summary(tmp_path / name, _rows(times), True)
    few = diff_suites(tmp_path / "a", tmp_path / "b")
    assert few.ok and not few.aggregate["time_judged"]
    many = diff_suites(tmp_path / "c", tmp_path / "d")
    assert not many.ok and many.aggregate["time_judged"]
    assert many.aggregate["thresholds"]["max_time_regression"] == 0.2
