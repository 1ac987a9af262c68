"""``movplan suite``: every scene times every seed, one log per run, and a summary.

Runs go to worker processes on this machine (``workers``); each writes its own log and
returns its summary row. The summary (``summary.json``, ``summary.csv``) is written whole
and renamed, and marked ``complete: false`` when the suite was interrupted.
"""

from __future__ import annotations

import concurrent.futures as cf
import re
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from movplan.bounds import lower_bound_length, over_bound
from movplan.errors import MovplanError
from movplan.files import remove_stale_partials, write_atomic
from movplan.params import resolve_params
from movplan.run import PlanResult
from movplan.scene import Scene, load_scene, with_planner

from .errors import RecorderError
from .mcap_sink import McapSink
from .summary import write_summary


def parse_seeds(text: str) -> list[int]:
    """``"0..4"`` (inclusive), ``"7"`` or ``"1,3,5"``."""
    m = re.fullmatch(r"\s*(\d+)\s*\.\.\s*(\d+)\s*", text)
    if m:
        lo, hi = int(m.group(1)), int(m.group(2))
        if hi < lo:
            raise RecorderError(f"--seeds {text!r}: the range runs backwards")
        return list(range(lo, hi + 1))
    try:
        seeds = [int(x) for x in text.split(",")]
    except ValueError:
        raise RecorderError(f"--seeds {text!r}: expected N, N..M or N,M,...") from None
    if any(s < 0 for s in seeds):
        raise RecorderError(f"--seeds {text!r}: seeds are >= 0")
    return seeds


def run_remote(
    document: dict[str, Any], seed: int, timing_repeats: int = 1
) -> tuple[dict[str, Any], bytes]:
    """One run for a cluster worker: no shared disk, so the scene comes as its document and
    the finished log goes back as bytes with the row; the client writes both."""
    import tempfile

    from movplan.scene import parse_scene

    scene = parse_scene(document, "<suite>")
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "run.mcap"
        result = _record(scene, seed, log, force=False)
        data = log.read_bytes()
    row = _row(scene.name, seed, result, log_name(scene.name, seed))
    return _retime(row, scene, seed, timing_repeats), data


def run_one(
    scene_path: str,
    seed: int,
    out_dir: str,
    force: bool,
    overrides: dict[str, Any] | None = None,
    timing_repeats: int = 1,
) -> dict[str, Any]:
    """One run, in whichever process: plan with the seed, record the log, return the row."""
    scene = with_planner(load_scene(scene_path), overrides or {})
    log = Path(out_dir) / log_name(scene.name, seed)
    row = _row(scene.name, seed, _record(scene, seed, log, force), log.name)
    return _retime(row, scene, seed, timing_repeats)


def _retime(row: dict[str, Any], scene: Scene, seed: int, repeats: int) -> dict[str, Any]:
    """The row's planning time as the least of ``repeats`` runs (the recorded one and
    ``repeats - 1`` unrecorded ones, which plan the same): on a shared machine the least is
    the run the noise disturbed least, so two suites' times compare."""
    if repeats <= 1:
        return row
    from movplan.planner import plan

    prm = resolve_params(scene.planner, seed=seed)
    times = [row["time_s"]]
    for _ in range(repeats - 1):
        times.append(plan(scene, prm).planning_time_s)
    return dict(row, time_s=min(times), timing=f"min of {repeats}")


def slug(name: str) -> str:
    """A file-name-safe form of a scene name: never a path (``../x`` or ``/abs`` stays in the
    suite's folder), never empty."""
    out = re.sub(r"[^A-Za-z0-9._-]+", "-", name).strip(".-")
    return out[:80] or "scene"


def log_name(scene: str, seed: int) -> str:
    return f"{slug(scene)}-s{seed}.mcap"


def _record(scene: Scene, seed: int, log: Path, force: bool) -> PlanResult:
    """Plan ``scene`` with ``seed`` into the MCAP file ``log``."""
    from movplan.planner import plan

    with McapSink(log, force=force, foxglove=False) as sink:
        return plan(scene, resolve_params(scene.planner, seed=seed), sink)


def _row(scene: str, seed: int, result: PlanResult, log: str) -> dict[str, Any]:
    """A run's line of the suite summary."""
    return {
        "scene": scene,
        "seed": seed,
        "status": result.status,
        "cost_total": result.cost.total,
        "cost_robot_length": result.cost.robot_length,
        "cost_work": result.cost.work,
        "time_s": result.planning_time_s,
        "counters": result.counters.to_dict(),
        "log": log,
    }


def run_suite(
    scenes: Sequence[Path],
    seeds: Sequence[int],
    out_dir: Path,
    *,
    workers: int = 1,
    force: bool = False,
    resume: Callable[[Path, str, int], dict[str, Any] | None] | None = None,
    progress: Callable[[int, int], None] | None = None,
    scheduler: str | None = None,
    retries: int = 2,
    overrides: dict[str, Any] | None = None,
    timing_repeats: int = 1,
) -> tuple[list[dict[str, Any]], bool]:
    """Run the suite; return its rows and whether it completed.

    A folder that already holds a suite is refused unless ``force`` (run everything again,
    replacing the logs) or ``resume`` is given: it returns the row of a run whose log is
    kept (the shell passes one that keeps logs that exist and validate), None to run it
    again. A second suite into the same folder must not overwrite a good summary with
    failures.
    """
    # bad scenes and bad overrides fail here, before any run
    loaded = {str(p): with_planner(load_scene(p), overrides or {}) for p in scenes}
    names = [log_name(s.name, 0) for s in loaded.values()]
    if len(set(names)) != len(names):
        raise RecorderError(
            "two scene files share a scene name (or its file name); logs would collide"
        )
    planned = [(p, seed) for p in loaded for seed in seeds]
    if out_dir.exists() and not force and resume is None:
        taken = [
            n
            for n in (
                "summary.json",
                "summary.csv",
                *(log_name(loaded[p].name, sd) for p, sd in planned),
            )
            if (out_dir / n).exists()
        ]
        if taken:
            raise RecorderError(
                f"{out_dir}: holds a suite already ({taken[0]}"
                f"{f' and {len(taken) - 1} more' if len(taken) > 1 else ''}); pass --force "
                "to run it again or --resume to finish it"
            )
    out_dir.mkdir(parents=True, exist_ok=True)
    remove_stale_partials(out_dir)
    bounds = {p: lower_bound_length(s) for p, s in loaded.items()}
    rows: list[dict[str, Any]] = []
    complete = True
    tasks = planned
    kept: list[tuple[str, dict[str, Any]]] = []
    if resume is not None:
        tasks = []
        for p, seed in planned:
            row = resume(out_dir / log_name(loaded[p].name, seed), loaded[p].name, seed)
            if row is None:
                tasks.append((p, seed))
            else:
                kept.append((p, row))

    def finish(path: str, row: dict[str, Any]) -> None:
        row["lower_bound"], row["cost_over_bound"] = over_bound(
            row["status"], row["cost_total"], bounds[path]
        )
        rows.append(row)
        if progress:
            progress(len(rows), len(planned))

    for path, row in kept:
        finish(path, row)
    # what resume runs again replaces a damaged or invalid log
    force = force or resume is not None
    try:
        if scheduler is not None:
            _run_on_cluster(
                scheduler, loaded, tasks, out_dir, force, retries, finish, timing_repeats
            )
        elif workers <= 1:
            for path, seed in tasks:
                finish(path, run_one(path, seed, str(out_dir), force, overrides, timing_repeats))
        else:
            with cf.ProcessPoolExecutor(max_workers=workers) as pool:
                futures = {
                    pool.submit(run_one, p, s, str(out_dir), force, overrides, timing_repeats): (
                        p,
                        s,
                    )
                    for p, s in tasks
                }
                collected: set[cf.Future[dict[str, Any]]] = set()

                def collect(fut: cf.Future[dict[str, Any]]) -> None:
                    collected.add(fut)
                    path, seed = futures[fut]
                    try:
                        finish(path, fut.result())
                    except Exception as exc:  # a run that failed, or a worker that died
                        reason = str(exc) if isinstance(exc, MovplanError) else repr(exc)
                        finish(path, _failed(loaded[path].name, seed, reason))

                try:
                    for fut in cf.as_completed(futures):
                        collect(fut)
                except KeyboardInterrupt:
                    # the runs not started are dropped; those running finish, and every log
                    # that finished is in the summary
                    for f in futures:
                        f.cancel()
                    cf.wait([f for f in futures if not f.cancelled()])
                    for fut in futures:
                        finished = fut.done() and not fut.cancelled()
                        if fut not in collected and finished and fut.exception() is None:
                            collect(fut)
                    raise
    except KeyboardInterrupt:
        complete = False
    rows.sort(key=lambda r: (r["scene"], r["seed"]))
    write_summary(out_dir, rows, complete)
    return rows, complete


def _run_on_cluster(
    scheduler: str,
    loaded: dict[str, Any],
    tasks: list[tuple[str, int]],
    out_dir: Path,
    force: bool,
    retries: int,
    finish: Callable[[str, dict[str, Any]], None],
    timing_repeats: int = 1,
) -> None:
    """Submit every run to a Dask cluster; write each finished log here, as it arrives."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise RecorderError(
            "--scheduler needs Dask: pip install -e '.[cluster]' (from the movplan checkout)"
        ) from None
    for path, seed in tasks:
        log = out_dir / log_name(loaded[path].name, seed)
        if log.exists() and not force:
            raise RecorderError(f"{log}: exists; pass --force to overwrite it")
    try:
        client = Client(scheduler, timeout="20s")
    except (OSError, TimeoutError) as exc:
        raise RecorderError(f"cannot reach the Dask scheduler {scheduler}: {exc}") from None
    try:
        futures = {}
        for path, seed in tasks:
            fut = client.submit(
                run_remote,
                loaded[path].document,
                seed,
                timing_repeats,
                retries=retries,
                pure=False,
                key=f"movplan-{loaded[path].name}-s{seed}",
            )
            futures[fut.key] = (path, seed, fut)
        try:
            for fut in as_completed([f for _, _, f in futures.values()]):
                path, seed, _ = futures[fut.key]
                try:
                    row, data = fut.result()
                except Exception as exc:  # a task that failed after its retries, or lost
                    finish(path, _failed(loaded[path].name, seed, f"{type(exc).__name__}: {exc}"))
                    continue
                write_atomic(out_dir / row["log"], data, force=force)
                finish(path, row)
        except KeyboardInterrupt:
            client.cancel([f for _, _, f in futures.values()])
            raise
    finally:
        client.close()


def _failed(scene: str, seed: int, reason: str) -> dict[str, Any]:
    return {
        "scene": scene,
        "seed": seed,
        "status": "failed",
        # null, not NaN: summary.json is JSON every reader takes
        "cost_total": None,
        "cost_robot_length": None,
        "cost_work": None,
        "time_s": 0.0,
        "counters": {},
        "log": None,
        "error": reason,
    }


def progress_bar(done: int, total: int, label: str = "suite") -> None:
    width = 30
    filled = int(width * done / max(1, total))
    sys.stderr.write(f"\r{label} [{'#' * filled}{'.' * (width - filled)}] {done}/{total} runs")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def format_suite(rows: list[dict[str, Any]], complete: bool) -> str:
    import statistics

    lines = [
        f"{'scene':<28} {'seed':>4}  {'status':<16} {'cost':>9} {'bound':>8} "
        f"{'cost/bound':>10} {'time ms':>8}"
    ]
    for r in rows:
        lb = r.get("lower_bound")
        cb = r.get("cost_over_bound")
        # a run without a plan has no cost: its zero would read as a free plan
        cost = f"{r['cost_total']:9.3f}" if r["status"] == "success" else f"{'-':>9}"
        lines.append(
            f"{r['scene']:<28} {r['seed']:>4}  {r['status']:<16} {cost} "
            f"{lb if lb is None else round(lb, 3)!s:>8} "
            f"{'-' if cb is None else f'{cb:.3f}':>10} {r['time_s'] * 1000:8.1f}"
        )
    ok = [r for r in rows if r["status"] == "success"]
    ratios = [r["cost_over_bound"] for r in ok if r.get("cost_over_bound")]
    times = [r["time_s"] for r in rows]
    lines += [
        "",
        f"runs           {len(rows)}{'' if complete else '  (INCOMPLETE: interrupted)'}",
        f"success rate   {len(ok) / max(1, len(rows)):.1%}",
        f"cost / bound   median {statistics.median(ratios):.3f}" if ratios else "cost / bound   -",
        f"time           median {statistics.median(times) * 1000:.1f} ms, total {sum(times):.2f} s"
        if times
        else "time           -",
    ]
    return "\n".join(lines)


__all__ = ["parse_seeds", "run_suite", "time"]
