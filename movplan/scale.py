"""``movplan bench --scale``: how planning time and memory grow with the world.

Each point of the series runs in a fresh interpreter, so its peak resident memory
(``resource.getrusage``) is its own; the interpreter's own footprint (the modules, no scene)
is measured the same way and subtracted before memory is fitted. A series keeps the crate
density fixed (0.2 crates per square metre, as 2,000 crates in 100 m) and grows the side, so
cells and objects grow together; the fit is a least-squares line in log-log space.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

#: (side in metres, crates): the fixed-density series, then the targets of issue #19
SERIES = [(25.0, 125), (50.0, 500), (71.0, 1000), (100.0, 2000), (141.0, 4000), (200.0, 8000)]
QUICK_SERIES = [(25.0, 125), (50.0, 500), (71.0, 1000)]
TARGETS = [(100.0, 2000, 2.0, 1.0), (200.0, 10000, 10.0, 3.0)]  # side, crates, s, GB


def peak_rss() -> int:
    """This process's peak resident memory in bytes. Linux's ``VmHWM`` first: it belongs to
    the address space, which ``exec`` replaces, while ``ru_maxrss`` carries over the parent's
    peak from the fork (a point run from a 140 MB parent would read at least 140 MB)."""
    import resource

    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss) * 1024


def point(size: float, movable: int, seed: int, repeats: int, planner: str) -> dict[str, Any]:
    """One point, in this process: the warehouse planned ``repeats`` times; the median
    planning time, the cells and objects, the outcome and this process's peak RSS."""
    from .global_planner import grid_memory
    from .params import resolve_params
    from .planner import plan
    from .scene import parse_scene
    from .warehouse import make_warehouse

    t0 = time.perf_counter()
    scene = parse_scene(make_warehouse(size, movable, seed))
    load = time.perf_counter() - t0
    prm = resolve_params(scene.planner, seed=seed, global_planner=planner)
    times, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = plan(scene, prm)
        times.append(time.perf_counter() - t0)
    assert result is not None
    nx, ny, _ = grid_memory(scene, prm)
    return {
        "size": size,
        "crates": movable,
        "objects": len(scene.objects),
        "cells": nx * ny,
        "status": result.status,
        "load_s": load,
        "time_s": statistics.median(times),
        "peak_rss": peak_rss(),
    }


def _baseline() -> dict[str, Any]:
    from . import params, planner, scene, warehouse  # noqa: F401  (what a point imports)

    return {"peak_rss": peak_rss()}


def _fresh(call: str) -> dict[str, Any]:
    out = subprocess.run(
        [sys.executable, "-c", f"import json, movplan.scale as s; print(json.dumps({call}))"],
        capture_output=True,
        text=True,
        check=True,
    )
    result: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def fit(xs: list[float], ys: list[float]) -> float:
    """The exponent b of y ~ x^b, least squares in log-log space."""
    return float(np.polyfit(np.log(xs), np.log(ys), 1)[0])


#: the planners ``--planner`` names: one, or both side by side
PLANNERS = {"grid": ("grid",), "voronoi": ("voronoi",), "both": ("grid", "voronoi")}


def run_scale(
    repeats: int, quick: bool, planner: str = "grid", echo: Callable[[str], None] = print
) -> list[dict[str, Any]]:
    """The series and the targets, each point in a fresh process; prints a table, the
    fitted exponents and each target's verdict, and returns the points (each with its
    ``planner``). ``planner`` ``both``: the grid and the Voronoi planner on each point in
    turn (which goes first alternates, so the machine's drift falls on both alike), with
    the Voronoi planner's time over the grid's."""
    planners = PLANNERS[planner]
    base = _fresh("s._baseline()")["peak_rss"]
    echo(
        f"scale series ({' and '.join(planners)} planner{'s' if len(planners) > 1 else ''}, "
        f"seed 0, median of {repeats}; memory above the interpreter's own "
        f"{base / 2**20:.0f} MB)"
    )
    cols = "".join(f" {pl[:7] + ' s':>9} {'MB':>6}  {'status':<16}" for pl in planners)
    ratio = f" {planners[-1] + '/' + planners[0]:>12}" if len(planners) > 1 else ""
    echo(f"  {'side m':>6} {'crates':>6} {'objects':>7} {'cells':>7} {'load s':>7}{cols}{ratio}")
    points: list[dict[str, Any]] = []
    series = QUICK_SERIES if quick else SERIES
    wanted = series + ([] if quick else [(s, n) for s, n, _, _ in TARGETS if (s, n) not in series])
    for i, (size, crates) in enumerate(wanted):
        got: dict[str, dict[str, Any]] = {}
        for pl in planners if i % 2 == 0 else planners[::-1]:
            got[pl] = {
                **_fresh(f"s.point({size}, {crates}, 0, {repeats}, {pl!r})"),
                "planner": pl,
            }
        row = [got[pl] for pl in planners]
        points.extend(row)
        first = row[0]
        cells = "".join(
            f" {p['time_s']:9.2f} {(p['peak_rss'] - base) / 2**20:6.0f}  {p['status']:<16}"
            for p in row
        )
        times = f" {row[-1]['time_s'] / row[0]['time_s']:12.2f}" if len(row) > 1 else ""
        echo(
            f"  {size:6.0f} {crates:6d} {first['objects']:7d} {first['cells']:7d} "
            f"{first['load_s']:7.2f}{cells}{times}".rstrip()
        )
    for pl in planners:
        mine = [p for p in points if p["planner"] == pl]
        name = f"{pl}: " if len(planners) > 1 else ""
        fixed = [p for p in mine if (p["size"], p["crates"]) in series]
        if len(fixed) >= 3:
            t = fit([p["cells"] for p in fixed], [p["time_s"] for p in fixed])
            m = fit(
                [p["cells"] + p["objects"] for p in fixed],
                [max(p["peak_rss"] - base, 2**20) for p in fixed],
            )
            echo(f"  {name}fitted: time ~ cells^{t:.2f}, memory ~ (cells + objects)^{m:.2f}")
        for size, crates, secs, gb in TARGETS:
            hit = next((p for p in mine if (p["size"], p["crates"]) == (size, crates)), None)
            if hit is None:
                continue
            mem = hit["peak_rss"] / 2**30
            ok = hit["time_s"] <= secs and mem <= gb
            echo(
                f"  {name}target {size:.0f} m / {crates} crates: {hit['time_s']:.2f} s "
                f"(<= {secs:g}), {mem:.2f} GB peak (<= {gb:g}): {'met' if ok else 'NOT met'}"
            )
    return points


def run_worlds(
    seeds: range = range(5), planner: str = "grid", echo: Callable[[str], None] = print
) -> list[tuple[str, float, float]]:
    """The Moghaddam 2016 worlds bundled in ``scenes/bench``: median and worst planning time
    over ``seeds``, against issue #19's 1 s a world."""
    from .bundled import scenes_root
    from .params import resolve_params
    from .planner import plan
    from .scene import load_scene

    paths = sorted((scenes_root() / "bench" / "moghaddam-2016").glob("*.json"))
    echo(f"\nMoghaddam 2016 worlds ({planner} planner, seeds {seeds.start}..{seeds.stop - 1})")
    out = []
    for path in paths:
        scene = load_scene(path)
        times, solved = [], 0
        for seed in seeds:
            prm = resolve_params(scene.planner, seed=seed, global_planner=planner)
            t0 = time.perf_counter()
            res = plan(scene, prm)
            times.append(time.perf_counter() - t0)
            solved += res.status == "success"
        med, worst = statistics.median(times), max(times)
        out.append((scene.name, med, worst))
        flag = "" if worst <= 1.0 else "  over 1 s"
        echo(
            f"  {scene.name:<8} median {med * 1000:7.0f} ms  worst {worst * 1000:7.0f} ms  "
            f"solved {solved}/{len(seeds)}{flag}"
        )
    over = [n for n, _, w in out if w > 1.0]
    echo(f"  {len(out) - len(over)} of {len(out)} worlds within 1 s on every seed")
    return out
