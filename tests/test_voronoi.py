"""The Voronoi global planner (Section 3.3): diagram, k shortest paths, deletion of the
lightest objects, the concave pocket, and the shared events, logs and validator."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from movplan import MemorySink, load_scene, plan, resolve_params
from movplan.check import check_plan
from movplan.events import VoronoiBuilt, VoronoiObjectsDeleted, VoronoiPath
from movplan.testing import assert_runs_equal
from movplan.voronoi_planner import k_shortest_paths
from recorder.record import record_plan
from replay.reader import read_log
from replay.validate import validate

from .conftest import SCENES


def all_simple_paths(adj: list[dict[int, tuple[float, list]]], s: int, t: int) -> list[float]:
    out: list[float] = []

    def walk(x: int, seen: set[int], length: float) -> None:
        if x == t:
            out.append(length)
            return
        for y, (g, _l) in adj[x].items():
            if y not in seen:
                walk(y, seen | {y}, length + g)

    walk(s, {s}, 0.0)
    return sorted(out)


@settings(max_examples=150, deadline=None)
@given(st.integers(3, 7), st.integers(0, 2**31), st.integers(1, 6))
def test_yen_gives_the_k_shortest_simple_paths(n: int, seed: int, k: int) -> None:
    rng = np.random.default_rng(seed)
    adj: list[dict[int, tuple[float, list]]] = [{} for _ in range(n)]
    for a, b in itertools.combinations(range(n), 2):
        if rng.random() < 0.6:
            g = float(rng.integers(1, 20))  # integer lengths: ties are exact
            adj[a][b] = (g, [])
            adj[b][a] = (g, [])
    paths = k_shortest_paths(adj, 0, 1, k)
    expected = all_simple_paths(adj, 0, 1)[:k]
    assert [p[0] for p in paths] == expected
    for length, nodes in paths:
        assert nodes[0] == 0 and nodes[-1] == 1 and len(set(nodes)) == len(nodes)
        assert math.isclose(length, sum(adj[a][b][0] for a, b in itertools.pairwise(nodes)))


@settings(max_examples=150, deadline=None)
@given(st.integers(3, 8), st.integers(0, 2**31), st.integers(1, 6))
def test_yen_with_a_star_towards_t_gives_the_same_lengths(n: int, seed: int, k: int) -> None:
    """Edges at least as long as the straight line between their nodes, as a diagram's are:
    the A* searches find the k shortest paths plain Dijkstra does."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform(0, 10, (n, 2))
    adj: list[dict[int, tuple[float, list]]] = [{} for _ in range(n)]
    for a, b in itertools.combinations(range(n), 2):
        if rng.random() < 0.6:
            g = float(np.hypot(*(pos[a] - pos[b])) * rng.choice([1.0, rng.uniform(1, 2)]))
            adj[a][b] = (g, [])
            adj[b][a] = (g, [])
    with_a_star = k_shortest_paths(adj, 0, 1, k, pos)
    plain = k_shortest_paths(adj, 0, 1, k)
    assert len(with_a_star) == len(plain)
    for (la, _), (lp, _) in zip(with_a_star, plain, strict=True):
        assert math.isclose(la, lp, rel_tol=1e-12)
    expected = all_simple_paths(adj, 0, 1)[:k]
    assert all(
        math.isclose(a, b, rel_tol=1e-12) for (a, _), b in zip(with_a_star, expected, strict=True)
    )


def run(path: Path, **overrides: object):  # type: ignore[no-untyped-def]
    scene = load_scene(path)
    params = resolve_params(scene.planner, global_planner="voronoi", **overrides)
    sink = MemorySink()
    return scene, params, plan(scene, params, sink), sink


def test_voronoi_solves_figs_3_and_4_soundly() -> None:
    for name in ("fig3", "fig4"):
        scene, params, result, sink = run(SCENES / "paper" / f"{name}.json")
        assert result.status == "success", name
        assert check_plan(scene, result, params) == []
        assert sink.of(VoronoiBuilt) and sink.of(VoronoiPath)


def test_lightest_objects_are_deleted_first() -> None:
    scene, params, result, sink = run(SCENES / "paper" / "fig2.json")
    deleted = sink.of(VoronoiObjectsDeleted)
    assert [d.weight for d in deleted] == sorted(d.weight for d in deleted)
    assert deleted and deleted[0].objects == ("triangle",)
    levels = sink.of(VoronoiBuilt)
    assert "triangle" in levels[0].objects and "triangle" not in levels[1].objects
    # the last diagram holds the immovable objects alone
    assert set(levels[-1].objects) == {o.id for o in scene.objects if not o.movable}
    assert result.status in {"success", "no_path"}
    assert check_plan(scene, result, params) == []


def test_the_concave_pocket_is_solved_not_a_dead_end() -> None:
    path = SCENES / "examples" / "u-pocket.json"
    scene, params, result, _ = run(path)
    assert result.status == "success"
    assert check_plan(scene, result, params) == []
    # the paper's object-level diagram alone (no pocket edges) leaves the robot stranded
    _, _, stranded, _ = run(path, voronoi_pocket=1000.0)
    assert stranded.status == "no_path"


def test_voronoi_runs_are_deterministic_and_validate(tmp_path: Path) -> None:
    for name in ("paper/fig4.json", "examples/u-pocket.json", "paper/fig5.json"):
        scene = load_scene(SCENES / name)
        params = resolve_params(scene.planner, global_planner="voronoi")
        a, b = MemorySink(), MemorySink()
        plan(scene, params, a)
        plan(scene, params, b)
        assert_runs_equal(a.events, b.events)
        log = tmp_path / "run.mcap"
        log.unlink(missing_ok=True)
        record_plan(scene, params, log)
        report = validate(read_log(log), rerun_planner=True)
        assert report.violations == [], name


def test_validator_catches_a_wrong_deletion(tmp_path: Path) -> None:
    from .logtools import raw_messages, write_raw

    scene = load_scene(SCENES / "paper" / "fig2.json")
    log = tmp_path / "v.mcap"
    record_plan(scene, resolve_params(scene.planner, global_planner="voronoi"), log)
    msgs = raw_messages(log)
    for m in msgs:
        if m["topic"] == "/voronoi/deleted":
            m["data"]["objects"] = ["rectangle"]
            m["data"]["weight"] = 50.0
            break
    bad = tmp_path / "bad.mcap"
    write_raw(msgs, bad)
    found = [str(v) for v in validate(read_log(bad)).violations]
    assert any("is not the lightest left" in v for v in found), found
