"""Benchmark of reading and validating logs against planning them."""

from __future__ import annotations

import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from movplan.bench import paper_scenes
from movplan.params import resolve_params
from movplan.planner import plan
from movplan.scene import Scene, load_scene, parse_scene
from movplan.warehouse import make_warehouse
from recorder.mcap_sink import McapSink

from .reader import read_log
from .validate import validate


def bench_replay(repeats: int, quick: bool) -> None:
    print("\nlogs: reading and validating against planning (medians)")
    scenes: list[Scene] = [load_scene(p) for p in paper_scenes()]
    size, movable = (20.0, 30) if quick else (50.0, 200)
    scenes.append(parse_scene(make_warehouse(size, movable, seed=0)))
    with tempfile.TemporaryDirectory() as tmp:
        for sc in scenes:
            path = Path(tmp) / f"{sc.name}.mcap"
            plan_t = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                plan(sc)
                plan_t.append(time.perf_counter() - t0)
            with McapSink(path) as sink:
                plan(sc, sink=sink)
            read_t, val_t = [], []
            n = 0
            for _ in range(repeats):
                t0 = time.perf_counter()
                log = read_log(path)
                read_t.append(time.perf_counter() - t0)
                n = len(log.messages)
                t0 = time.perf_counter()
                report = validate(log)
                val_t.append(time.perf_counter() - t0)
            p, r, v = (statistics.median(x) for x in (plan_t, read_t, val_t))
            print(
                f"  {sc.name:<24} plan {p * 1000:7.1f} ms   read {r * 1000:6.1f} ms "
                f"({n / r / 1000:5.1f} k events/s)   validate {v * 1000:7.1f} ms "
                f"({v / p:4.2f}x planning) {'ok' if report.ok else 'VIOLATIONS'}"
            )


def validation_sweep(
    paths: list[Path],
    seeds: list[int],
    planners: tuple[str, ...] = ("grid", "voronoi"),
    progress: Callable[[int, int], None] | None = None,
) -> tuple[int, list[str]]:
    """Plan every scene with every seed and global planner, record and validate each log:
    the runs made and the genuine logs the validator rejected (each with its first
    violation). A validator that rejects a genuine log is wrong; this counts how often."""
    rejected: list[str] = []
    runs = 0
    total = len(paths) * len(seeds) * len(planners)
    with tempfile.TemporaryDirectory() as tmp:
        for path in paths:
            scene = load_scene(path)
            for planner in planners:
                for seed in seeds:
                    log = Path(tmp) / f"{runs}.mcap"
                    params = resolve_params(scene.planner, seed=seed, global_planner=planner)
                    with McapSink(log) as sink:
                        plan(scene, params, sink)
                    report = validate(read_log(log))
                    runs += 1
                    if not report.ok:
                        first = report.violations[0] if report.violations else "partial"
                        rejected.append(f"{path} seed {seed} {planner}: {first}")
                    if progress is not None:
                        progress(runs, total)
    return runs, rejected
