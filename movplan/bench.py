"""``movplan bench``: the performance figures, as medians of repeated runs.

The machine is shared and noisy, so variants are measured side by side in one run and
reported as medians and ratios, never asserted in tests.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .bundled import scenes_root
from .dijkstra import SubgoalGraph
from .geometry import (
    Disk,
    convex_hull,
    convex_pair_distances,
    generalized_distance,
    pad,
    point_signed_distances,
)
from .params import resolve_params
from .planner import plan
from .scene import Scene, load_scene, parse_scene
from .warehouse import make_warehouse


def _median_time(fn: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _random_convex(rng: np.random.Generator, n: int, scale: float = 1.0) -> list[np.ndarray]:
    out: list[np.ndarray] = []
    while len(out) < n:
        pts = rng.normal(size=(int(rng.integers(3, 9)), 2)) * scale
        hull = convex_hull(pts)
        if len(hull) >= 3:
            out.append(hull + rng.uniform(-20, 20, size=2))
    return out


def bench_distance(repeats: int, quick: bool) -> None:
    import shapely

    rng = np.random.default_rng(0)
    polys = _random_convex(rng, 100)
    n_pts = 2_000 if quick else 50_000
    pts = rng.uniform(-22, 22, size=(n_pts, 2))
    padded = pad(polys)
    t = _median_time(lambda: point_signed_distances(pts, padded), repeats)
    pairs = n_pts * len(polys)
    print(
        f"disk-polygon, batched     {pairs / t / 1e6:8.2f} M pairs/s   ({pairs:,} pairs, "
        f"{padded.start.shape[1]}-vertex padding)"
    )
    geoms = np.array([shapely.Polygon(p) for p in polys])
    sp = shapely.points(pts[:2000])
    ts = _median_time(lambda: shapely.distance(sp[:, None], geoms[None, :]), repeats)
    print(
        f"  shapely.distance (point-polygon, not a penetration depth) "
        f"{2000 * len(polys) / ts / 1e6:8.2f} M pairs/s"
    )
    n_single = 200 if quick else 2000
    centers = pts[:n_single]
    single = _median_time(
        lambda: [
            generalized_distance(Disk((c[0], c[1]), 0.5), polys[i % 100])
            for i, c in enumerate(centers)
        ],
        repeats,
    )
    print(f"disk-polygon, single call {single / n_single * 1e6:8.1f} us/call")
    n_pairs = 5_000 if quick else 100_000
    a = _random_convex(rng, n_pairs, 1.0)
    b = [
        p + rng.normal(size=2) * 0.8 - (p.mean(axis=0) - a[i].mean(axis=0))
        for i, p in enumerate(_random_convex(rng, n_pairs, 1.0))
    ]
    tp = _median_time(lambda: convex_pair_distances(a, b), repeats)
    print(
        f"polygon-polygon, batched  {n_pairs / tp / 1e3:8.1f} k pairs/s  ({n_pairs:,} pairs, "
        "about half overlapping)"
    )
    sub = min(n_pairs, 2000)
    tps = _median_time(lambda: [generalized_distance(a[i], b[i]) for i in range(sub)], repeats)
    print(f"polygon-polygon, single   {tps / sub * 1e6:8.1f} us/call")


def paper_scenes() -> list[Path]:
    return sorted((scenes_root() / "paper").glob("fig*.json"))


def bench_planning(repeats: int, quick: bool) -> None:
    print("\nplanning, in-process, no sink (median of", repeats, "runs)")
    for path in paper_scenes():
        scene = load_scene(path)
        res = plan(scene)
        t = _median_time(lambda s=scene: plan(s), repeats)  # type: ignore[misc]
        print(
            f"  {scene.name:<24} {t * 1000:8.1f} ms   {res.status:<16} "
            f"local calls {res.counters['local_calls']}"
        )
    size, movable = (20.0, 30) if quick else (50.0, 200)
    wh = parse_scene(make_warehouse(size, movable, seed=0))
    res = plan(wh)
    t = _median_time(lambda: plan(wh), max(1, repeats // 2) if not quick else 1)
    print(
        f"  {wh.name:<24} {t * 1000:8.1f} ms   {res.status:<16} "
        f"local calls {res.counters['local_calls']}, cells {res.counters['subgoals']}"
    )


def _grid_graph(n: int, rng: np.random.Generator) -> SubgoalGraph:
    g = SubgoalGraph([float(x) for x in rng.uniform(0, 1, n * n)])
    for i in range(n):
        for j in range(n):
            u = i * n + j
            for di, dj in ((0, 1), (1, 0), (1, 1), (1, -1)):
                a, b = i + di, j + dj
                if 0 <= a < n and 0 <= b < n:
                    g.add_edge(u, a * n + b, math.hypot(di, dj) * float(rng.uniform(0.9, 1.1)))
    return g


def bench_repair(repeats: int, quick: bool) -> None:
    n, deletions = (30, 50) if quick else (100, 200)
    print(f"\nDijkstra on a {n} x {n} grid, {deletions} tree-edge deletions")
    rng = np.random.default_rng(0)
    inc_times, full_times = [], []
    for _ in range(max(1, repeats // 2)):
        inc = _grid_graph(n, np.random.default_rng(1))
        ref = _grid_graph(n, np.random.default_rng(1))
        inc.full([0])
        t_inc = t_full = 0.0
        for _ in range(deletions):
            # delete an edge of the current tree on the way to the far corner, as G does
            path = inc.trace(n * n - 1, {0})
            if path is None:
                break
            k = int(rng.integers(0, len(path) - 1))
            u, v = path[k], path[k + 1]
            t0 = time.perf_counter()
            inc.delete_edge(u, v)
            t_inc += time.perf_counter() - t0
            ref.adj[u].pop(v)
            ref.adj[v].pop(u)
            t0 = time.perf_counter()
            ref.full([0])
            t_full += time.perf_counter() - t0
            if inc.dist != ref.dist:
                raise AssertionError("incremental repair disagrees with full recomputation")
        inc_times.append(t_inc)
        full_times.append(t_full)
    ti, tf = statistics.median(inc_times), statistics.median(full_times)
    print(
        f"  incremental repair {ti * 1000:8.1f} ms   full recomputation {tf * 1000:8.1f} ms"
        f"   speed-up {tf / ti:5.1f}x   distances identical"
    )


def bench_scale(repeats: int, quick: bool) -> None:
    print("\nscale series: random warehouses (planning time, median)")
    sizes = (
        [(10.0, 10), (20.0, 40), (30.0, 80)]
        if quick
        else [(10.0, 10), (20.0, 40), (30.0, 80), (40.0, 140), (50.0, 200)]
    )
    xs, ys = [], []
    for size, movable in sizes:
        sc: Scene = parse_scene(make_warehouse(size, movable, seed=1))
        prm = resolve_params(sc.planner)
        res = plan(sc, prm)
        t = _median_time(lambda s=sc, p=prm: plan(s, p), 1 if quick else 3)  # type: ignore[misc]
        cells = res.counters["subgoals"]
        xs.append(math.log(cells))
        ys.append(math.log(t))
        print(
            f"  {size:4.0f} m  {movable:4d} crates  {cells:6d} subgoals  {t * 1000:8.1f} ms  "
            f"{res.status}"
        )
    slope = float(np.polyfit(xs, ys, 1)[0])
    print(f"  fitted growth: time ~ subgoals^{slope:.2f}")


def bench_paper_mode(repeats: int, quick: bool) -> None:
    """The paper's pure-gradient shove (shove_headings=1) against the default heading
    search, on the paper scenes and the benchmark warehouses: outcome, cost and time."""
    print("\npaper mode (shove_headings=1) vs default (7 headings)")
    root = paper_scenes()[0].parent.parent
    paths = paper_scenes() + sorted((root / "bench").glob("*.json"))[: 2 if quick else None]
    for path in paths:
        sc = load_scene(path)
        cells = []
        for headings in (1, 7):
            prm = resolve_params(sc.planner, shove_headings=headings)
            res = plan(sc, prm)
            t = _median_time(lambda s=sc, p=prm: plan(s, p), max(1, repeats // 2))  # type: ignore[misc]
            cost = f"{res.cost.total:7.2f}" if res.status == "success" else f"{'-':>7}"
            cells.append(f"{res.status:<9} cost {cost} {t * 1000:7.1f} ms")
        print(f"  {sc.name:<20} paper: {cells[0]}   default: {cells[1]}")


def bench_runs(repeats: int, quick: bool) -> None:
    """slide and shove_aside checking runs of steps per call against one step per call,
    interleaved run by run: medians, the ratio, and whether the events agree."""
    from .events import MemorySink
    from .local_planner import ONE_STEP_PER_CALL
    from .testing import first_difference

    print("\nstraight runs: steps checked in batches vs one step per call (median)")
    scenes = [load_scene(p) for p in paper_scenes()]
    scenes.append(parse_scene(make_warehouse(*((20.0, 30) if quick else (50.0, 200)), seed=0)))
    for sc in scenes:
        times: dict[str, list[float]] = {"batched": [], "single": []}
        sinks = {"batched": MemorySink(), "single": MemorySink()}
        plan(sc, sink=sinks["batched"])
        plan(sc, sink=sinks["single"], runs=ONE_STEP_PER_CALL)
        for _ in range(repeats):
            t0 = time.perf_counter()
            plan(sc)
            times["batched"].append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            plan(sc, runs=ONE_STEP_PER_CALL)
            times["single"].append(time.perf_counter() - t0)
        same = first_difference(
            sinks["batched"].events, sinks["single"].events, rel_tol=1e-9, abs_tol=1e-12
        )
        a, b = statistics.median(times["batched"]), statistics.median(times["single"])
        print(
            f"  {sc.name:<24} batched {a * 1000:7.1f} ms   single {b * 1000:7.1f} ms   "
            f"({b / a:4.2f}x)   events {'the same' if same is None else 'DIFFER: ' + same}"
        )


def compare_global_planners(
    paths: list[Path],
    seeds: list[int],
    repeats: int,
    progress: Callable[[int, int], None] | None = None,
    rows_out: list[dict[str, Any]] | None = None,
) -> str:
    """A markdown table: the grid and Voronoi global planners on each scene and seed;
    ``progress(done, total)`` is told after each planner's cell. ``rows_out`` receives a
    suite-summary row per run (with its ``planner``), for ``movplan report``."""
    from .bounds import lower_bound_length, over_bound

    total, done = 2 * len(paths) * len(seeds), 0
    rows = [
        "| scene | seed | grid: status | cost | ms | L calls | voronoi: status | cost | ms "
        "| L calls |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    agg: dict[str, list[tuple[str, float, float, int]]] = {"grid": [], "voronoi": []}
    bounds: dict[str, float] = {}
    for path in paths:
        sc = load_scene(path)
        for seed in seeds:
            cells = []
            for which in ("grid", "voronoi"):
                prm = resolve_params(sc.planner, seed=seed, global_planner=which)
                res = plan(sc, prm)
                t = _median_time(lambda s=sc, p=prm: plan(s, p), repeats)  # type: ignore[misc]
                calls = res.counters["local_calls"]
                agg[which].append((res.status, res.cost.total, t, calls))
                cost = f"{res.cost.total:.2f}" if res.status == "success" else "-"
                cells.append(f"{res.status} | {cost} | {t * 1000:.0f} | {calls}")
                if rows_out is not None:
                    if str(path) not in bounds:
                        bounds[str(path)] = lower_bound_length(sc)
                    lb, ratio = over_bound(res.status, res.cost.total, bounds[str(path)])
                    rows_out.append(
                        {
                            "scene": sc.name,
                            "seed": seed,
                            "status": res.status,
                            "cost_total": res.cost.total,
                            "lower_bound": lb,
                            "cost_over_bound": ratio,
                            "time_s": t,
                            "counters": res.counters.to_dict(),
                            "planner": which,
                        }
                    )
                done += 1
                if progress is not None:
                    progress(done, total)
            rows.append(f"| {sc.name} | {seed} | {cells[0]} | {cells[1]} |")
    rows += [
        "",
        "| planner | success rate | median cost (successes) | median time ms | L calls (total) |",
        "|---|---|---|---|---|",
    ]
    for which, runs in agg.items():
        ok = [r for r in runs if r[0] == "success"]
        cost = f"{statistics.median(r[1] for r in ok):.2f}" if ok else "-"
        rows.append(
            f"| {which} | {len(ok)}/{len(runs)} | {cost} | "
            f"{statistics.median(r[2] for r in runs) * 1000:.0f} | {sum(r[3] for r in runs)} |"
        )
    return "\n".join(rows)


def run_all(repeats: int = 5, quick: bool = False) -> None:
    bench_distance(repeats, quick)
    bench_planning(repeats, quick)
    bench_repair(repeats, quick)
    bench_scale(repeats, quick)
    bench_paper_mode(repeats, quick)
    bench_runs(repeats, quick)
