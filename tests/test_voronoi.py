"""The Voronoi global planner (Section 3.3): diagram, k shortest paths, deletion of the
lightest objects, the concave pocket, and the shared events, logs and validator."""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from movplan import MemorySink, load_scene, plan, resolve_params
from movplan.check import check_plan
from movplan.events import (
    LocalMoveAttempt,
    Point,
    VoronoiBuilt,
    VoronoiEdgesDeleted,
    VoronoiObjectsDeleted,
    VoronoiPath,
)
from movplan.params import PlanParams
from movplan.run import PlanResult
from movplan.scene import Scene, parse_scene
from movplan.testing import assert_runs_equal
from movplan.voronoi_planner import _contract, _outline_samples, k_shortest_paths
from movplan.warehouse import make_warehouse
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
    # Yen's candidates find no path on Fig. 2 (every diagram's six fail where the first
    # did), so the search goes through every diagram down to the immovables'
    scene, params, result, sink = run(
        SCENES / "paper" / "fig2.json", voronoi_candidates="k-shortest"
    )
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


def _warehouse(**overrides: object) -> tuple[Scene, PlanParams, PlanResult, MemorySink]:
    """The 25 m generated warehouse (125 crates, seed 0), planned with the Voronoi planner."""
    scene = parse_scene(make_warehouse(25.0, 125, 0))
    params = resolve_params(scene.planner, global_planner="voronoi", **overrides)
    sink = MemorySink()
    return scene, params, plan(scene, params, sink), sink


def _failed_stretches(sink: MemorySink, level: int) -> list[tuple[Point, Point]]:
    """Where L failed on each path of diagram ``level``: the ends of the stretch it was on."""
    out: list[tuple[Point, Point]] = []
    path: VoronoiPath | None = None
    for ev in sink.events:
        if isinstance(ev, VoronoiPath):
            path = ev if ev.level == level else None
        elif isinstance(ev, LocalMoveAttempt) and path is not None and ev.outcome != "reached":
            k = path.nodes.index(ev.edge[1])
            out.append((path.points[k - 1], path.points[k]))
    return out


def test_yens_candidates_are_near_copies_that_fail_in_one_passage() -> None:
    """The behaviour ``distinct`` replaces: on a warehouse, every one of the first diagram's
    k shortest paths fails on the same stretch, and the run spends its budget on copies."""
    _, params, result, sink = _warehouse(voronoi_candidates="k-shortest", max_local_calls=200)
    stretches = _failed_stretches(sink, 0)
    assert len(stretches) == params.voronoi_paths
    assert all(math.dist(s[1], stretches[0][1]) < 0.5 for s in stretches)
    assert result.status == "budget_exhausted"


def test_distinct_candidates_never_fail_twice_on_one_stretch(tmp_path: Path) -> None:
    scene, params, result, sink = _warehouse()
    assert params.voronoi_candidates == "distinct"
    assert result.status == "success"
    assert check_plan(scene, result, params) == []
    failed = _failed_stretches(sink, 0)
    assert len(failed) >= 1
    assert len({(tuple(a), tuple(b)) for a, b in failed}) == len(failed)
    # each path after a deletion avoids every edge deleted before it in its diagram
    deleted: set[tuple[int, int]] = set()
    deletions = 0
    for ev in sink.events:
        if isinstance(ev, VoronoiBuilt):
            deleted = set()
        elif isinstance(ev, VoronoiEdgesDeleted):
            deleted.update(ev.edges)
            deletions += 1
        elif isinstance(ev, VoronoiPath):
            used = {(min(e), max(e)) for e in itertools.pairwise(ev.route)}
            assert not used & deleted
    assert deletions == len(failed)
    log = tmp_path / "w.mcap"
    record_plan(scene, params, log)
    assert validate(read_log(log), rerun_planner=True).violations == []


def _distinct_fig2(tmp_path: Path) -> list[Any]:
    from .logtools import raw_messages

    scene = load_scene(SCENES / "paper" / "fig2.json")
    log = tmp_path / "v.mcap"
    record_plan(scene, resolve_params(scene.planner, global_planner="voronoi"), log)
    return raw_messages(log)


def _violations(msgs: list[Any], tmp_path: Path) -> list[str]:
    from .logtools import renumber, write_raw

    bad = tmp_path / "bad.mcap"
    write_raw(renumber(msgs), bad)
    return [str(v) for v in validate(read_log(bad)).violations]


def test_fig2_is_solved_by_distinct_candidates_with_carried_deletions(tmp_path: Path) -> None:
    msgs = _distinct_fig2(tmp_path)
    dels = [m["data"] for m in msgs if m["topic"] == "/voronoi/edges_deleted"]
    assert any(d["carried"] for d in dels) and any(not d["carried"] for d in dels)
    result = next(m["data"] for m in msgs if m["topic"] == "/result")
    assert result["status"] == "success"
    assert _violations(msgs, tmp_path) == []


def test_validator_catches_a_dropped_edge_deletion(tmp_path: Path) -> None:
    msgs = _distinct_fig2(tmp_path)
    first = next(i for i, m in enumerate(msgs) if m["topic"] == "/voronoi/edges_deleted")
    del msgs[first]
    found = _violations(msgs, tmp_path)
    assert any("is not a shortest one" in v for v in found), found


def test_validator_catches_a_deletion_of_the_wrong_edges(tmp_path: Path) -> None:
    msgs = _distinct_fig2(tmp_path)
    diagram = next(m["data"] for m in msgs if m["topic"] == "/voronoi/diagram")
    d = next(
        m["data"]
        for m in msgs
        if m["topic"] == "/voronoi/edges_deleted" and not m["data"]["carried"]
    )
    other = next([u, v] for u, v, _g in diagram["edges"] if [u, v] not in d["edges"])
    d["edges"] = [other]
    found = _violations(msgs, tmp_path)
    assert any("the path's edges under the stretch are" in v for v in found), found


def test_validator_catches_a_carried_stretch_never_failed_on(tmp_path: Path) -> None:
    msgs = _distinct_fig2(tmp_path)
    d = next(
        m["data"] for m in msgs if m["topic"] == "/voronoi/edges_deleted" and m["data"]["carried"]
    )
    d["stretch"] = [[0.5, 0.5], [0.6, 0.6]]
    found = _violations(msgs, tmp_path)
    assert any("was never named on an earlier level" in v for v in found), found


def test_validator_catches_deletions_in_a_k_shortest_run(tmp_path: Path) -> None:
    msgs = _distinct_fig2(tmp_path)
    manifest = next(m["data"] for m in msgs if m["topic"] == "/run/manifest")
    manifest["params"]["voronoi_candidates"] = "k-shortest"
    found = _violations(msgs, tmp_path)
    assert any("k shortest paths" in v for v in found), found


def _contract_by_walking(vx: np.ndarray, edges: np.ndarray) -> tuple[list, list]:
    """The contraction one chain at a time, as the planner did before it walked them all
    at once: the reference the vectorised one must equal."""
    nbrs: dict[int, set[int]] = {}
    for a, b in edges:
        if a != b:
            nbrs.setdefault(int(a), set()).add(int(b))
            nbrs.setdefault(int(b), set()).add(int(a))
    keep = {v for v, ns in nbrs.items() if len(ns) != 2}
    if not keep and nbrs:
        keep = {next(iter(nbrs))}
    index = {v: k for k, v in enumerate(sorted(keep))}
    adj: list[dict[int, tuple[float, list[tuple[float, float]]]]] = [{} for _ in index]
    seen: set[tuple[int, int]] = set()
    for v in sorted(keep):
        for w in sorted(nbrs[v]):
            if (v, w) in seen:
                continue
            chain, prev, cur = [v, w], v, w
            while cur not in keep:
                prev, cur = cur, next(x for x in nbrs[cur] if x != prev)
                chain.append(cur)
            seen.add((chain[-1], chain[-2]))
            line = [(float(vx[c][0]), float(vx[c][1])) for c in chain]
            length = float(np.hypot(*np.diff(np.array(line), axis=0).T).sum())
            a, b = index[v], index[chain[-1]]
            if a != b and (b not in adj[a] or adj[a][b][0] > length):
                adj[a][b] = (length, line)
                adj[b][a] = (length, line[::-1])
    nodes = [tuple(vx[v].tolist()) for v in sorted(keep)]
    return nodes, [sorted(a.items()) for a in adj]


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 40), st.integers(0, 2**31), st.floats(0.5, 3.0))
def test_contraction_equals_walking_each_chain(n: int, seed: int, density: float) -> None:
    """Random graphs with paths, cycles, loops, repeated edges and parallel chains: the
    contracted diagram (its nodes, each edge's length to the bit and polyline) is the one
    walking chain by chain gives."""
    rng = np.random.default_rng(seed)
    vx = rng.uniform(0, 10, (n, 2))
    m = int(density * n) + 1
    edges = rng.integers(0, n, (m, 2))
    # long runs of degree-2 vertices, as a diagram's chains are
    path = rng.permutation(n)
    edges = np.vstack([edges, np.stack([path[:-1], path[1:]], axis=1)]) if n > 1 else edges
    got = _contract(vx, edges, ())
    nodes, adj = _contract_by_walking(vx, edges)
    assert [tuple(p) for p in got.nodes.tolist()] == nodes
    assert [sorted(a.items()) for a in got.adj] == adj


@settings(max_examples=100, deadline=None)
@given(st.lists(st.integers(3, 7), min_size=1, max_size=6), st.integers(0, 2**31))
def test_outline_samples_are_each_edge_cut_from_its_first_corner(
    sizes: list[int], seed: int
) -> None:
    rng = np.random.default_rng(seed)
    polys = [rng.uniform(-5, 5, (k, 2)) for k in sizes]
    spacing = 0.37
    pts, per_edge = _outline_samples(polys, spacing)
    want = []
    for p in polys:
        for a, b in itertools.pairwise(np.vstack([p, p[:1]])):
            k = max(1, math.ceil(float(np.hypot(*(b - a))) / spacing))
            want.append(a + (b - a) * (np.arange(k)[:, None] / k))
    assert per_edge.tolist() == [len(w) for w in want]
    assert np.array_equal(pts, np.concatenate(want))


def test_contraction_of_a_lone_cycle_and_of_loops_only() -> None:
    vx = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [2.0, 2.0]])
    for edges in (np.array([[1, 2], [2, 0], [0, 1]]), np.array([[3, 3]]), np.zeros((0, 2))):
        got = _contract(vx, edges.astype(np.intp), ())
        nodes, adj = _contract_by_walking(vx, edges.astype(np.intp))
        assert [tuple(p) for p in got.nodes.tolist()] == nodes
        assert [sorted(a.items()) for a in got.adj] == adj


def _boxes(rng: np.random.Generator, k: int) -> list[Any]:
    import shapely

    lo = rng.uniform(0, 9, (k, 2))
    size = rng.uniform(0.2, 2.0, (k, 2))
    return [shapely.box(*a, *(a + s)) for a, s in zip(lo, size, strict=True)]


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 12), st.integers(0, 2**31))
def test_a_line_meets_the_solid_exactly_when_it_meets_the_union(k: int, seed: int) -> None:
    """``Solid`` asks a tree of the (overlapping) parts what the union of them would
    answer: the same answer for every line, touching ones included."""
    import shapely

    from movplan.voronoi_planner import Solid

    rng = np.random.default_rng(seed)
    parts = _boxes(rng, k)
    a = rng.uniform(-1, 11, (200, 2))
    b = a + rng.normal(0, 1.5, a.shape)
    # and lines along the parts' own edges, which touch them
    edge = np.array([shapely.get_coordinates(p)[:2] for p in parts])
    lines = shapely.linestrings(np.concatenate([np.stack([a, b], 1), edge]))
    union = shapely.union_all(parts)
    assert np.array_equal(Solid(parts).meets(lines), shapely.intersects(union, lines))


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 300), st.integers(1, 6), st.integers(0, 2**31))
def test_the_ends_join_the_nearest_nodes_they_see(n: int, links: int, seed: int) -> None:
    """Asked in doubling blocks, the nodes s or t is joined to are the first ``links`` of
    those, nearest first, whose segment meets no object: what asking every node gives,
    and every node in order when none is clear."""
    import shapely

    from movplan.voronoi_planner import Solid, _nearest_clear

    rng = np.random.default_rng(seed)
    parts = _boxes(rng, int(rng.integers(1, 15)))
    nodes = rng.uniform(0, 10, (n, 2))
    p = rng.uniform(0, 10, 2)
    order = np.argsort(np.hypot(*(nodes - p).T), kind="stable")
    segs = shapely.linestrings(np.stack([np.broadcast_to(p, nodes.shape), nodes[order]], 1))
    clear = order[~shapely.intersects(shapely.union_all(parts), segs)]
    expect = clear[:links] if len(clear) else order
    got = _nearest_clear(p, nodes, order, links, Solid(parts))
    assert np.array_equal(got[:links] if len(clear) else got, expect)


def test_part_polygons_are_each_parts_own_polygon() -> None:
    """Made in one call, each object's part polygons are those ``shapely.Polygon`` makes of
    each part, coordinate for coordinate, on every bundled scene and a warehouse."""
    import shapely

    from movplan.voronoi_planner import part_polygons

    scenes = [load_scene(p) for p in sorted(SCENES.rglob("*.json"))]
    scenes.append(parse_scene(make_warehouse(30, 80, 3)))
    for scene in scenes:
        got = part_polygons(scene)
        assert [len(g) for g in got] == [len(o.parts) for o in scene.objects]
        for polys, obj in zip(got, scene.objects, strict=True):
            for poly, part in zip(polys, obj.parts, strict=True):
                assert shapely.equals_exact(poly, shapely.Polygon(part), 0.0)
