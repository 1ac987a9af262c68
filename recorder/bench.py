"""Benchmark of the recording sinks against planning with no sink."""

from __future__ import annotations

import statistics
import time
from pathlib import Path

from movplan.bench import paper_scenes
from movplan.planner import plan
from movplan.scene import load_scene, parse_scene
from movplan.warehouse import make_warehouse

from .mcap_sink import McapSink
from .rerun_sink import RerunSink


def bench_sinks(repeats: int, quick: bool) -> None:
    """No sink, MCAP sink and rerun file sink, interleaved run by run, medians and ratios."""
    import tempfile

    print("\nsinks: planning time with each sink (median), ratio to no sink")
    scenes = [load_scene(p) for p in paper_scenes()]
    size, movable = (20.0, 30) if quick else (50.0, 200)
    scenes.append(parse_scene(make_warehouse(size, movable, seed=0)))
    with tempfile.TemporaryDirectory() as tmp:
        for sc in scenes:
            times: dict[str, list[float]] = {"none": [], "mcap": [], "rerun": []}
            for k in range(repeats):
                t0 = time.perf_counter()
                plan(sc)
                times["none"].append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                with McapSink(Path(tmp) / f"{sc.name}-{k}.mcap") as mc:
                    plan(sc, sink=mc)
                times["mcap"].append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                rs = RerunSink(("file", str(Path(tmp) / f"{sc.name}-{k}.rrd")))
                plan(sc, sink=rs)
                rs.close()
                times["rerun"].append(time.perf_counter() - t0)
            base = statistics.median(times["none"])
            mc_t = statistics.median(times["mcap"])
            rr_t = statistics.median(times["rerun"])
            print(
                f"  {sc.name:<24} none {base * 1000:7.1f} ms   mcap {mc_t * 1000:7.1f} ms "
                f"({mc_t / base:4.2f}x)   rerun {rr_t * 1000:7.1f} ms ({rr_t / base:4.2f}x)"
            )


def bench_suite(quick: bool) -> None:
    """Throughput of the suite runners on the benchmark warehouses, side by side."""
    import tempfile

    from .suite import run_suite

    root = paper_scenes()[0].parent.parent / "bench"
    scenes = sorted(root.glob("*.json"))[: 2 if quick else None]
    seeds = [0, 1] if quick else [0, 1, 2, 3]
    n = len(scenes) * len(seeds)
    print(f"\nsuite throughput: {len(scenes)} benchmark warehouses x {len(seeds)} seeds = {n} runs")
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for label, kwargs in (
            ("local, 1 process", {"workers": 1}),
            ("local, 2 processes", {"workers": 2}),
        ):
            t0 = time.perf_counter()
            run_suite(scenes, seeds, Path(tmp) / label.replace(" ", "").replace(",", ""), **kwargs)  # type: ignore[arg-type]
            results[label] = time.perf_counter() - t0
        try:
            from distributed import LocalCluster
        except ImportError:
            print("  (Dask not installed: pip install -e '.[cluster]' for the cluster figure)")
        else:
            with LocalCluster(
                n_workers=2,
                threads_per_worker=1,
                host="127.0.0.1",
                dashboard_address=None,
                silence_logs=50,
            ) as cluster:
                t0 = time.perf_counter()
                run_suite(scenes, seeds, Path(tmp) / "cluster", scheduler=cluster.scheduler_address)
                results["LocalCluster, 2 workers"] = time.perf_counter() - t0
    base = results["local, 1 process"]
    for label, t in results.items():
        print(f"  {label:<26} {n / t:6.2f} runs/s   {t:6.2f} s   ({base / t:4.2f}x one process)")
