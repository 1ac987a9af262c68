"""Benchmark of reading and validating logs against planning them."""

from __future__ import annotations

import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

from movplan.bench import paper_scenes
from movplan.params import resolve_params
from movplan.planner import plan
from movplan.scene import ORIENTATIONS, Scene, load_scene, oriented, parse_scene, reversed_task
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
    planners: tuple[str, ...] = ("grid", "voronoi", "executable"),
    progress: Callable[[int, int], None] | None = None,
) -> tuple[int, list[str]]:
    """Plan every scene with every seed and planner (the paper mode's global planners, and
    the executable mode), record and validate each log (the executable mode's under
    ``--physical`` too): the runs made and the genuine logs the validator rejected (each
    with its first violation). A validator that rejects a genuine log is wrong; this counts
    how often."""
    rejected: list[str] = []
    runs = 0
    total = len(paths) * len(seeds) * len(planners)
    with tempfile.TemporaryDirectory() as tmp:
        for path in paths:
            scene = load_scene(path)
            for planner in planners:
                for seed in seeds:
                    log = Path(tmp) / f"{runs}.mcap"
                    executable = planner == "executable"
                    params = resolve_params(
                        scene.planner,
                        seed=seed,
                        **({"mode": "executable"} if executable else {"global_planner": planner}),
                    )
                    with McapSink(log) as sink:
                        plan(scene, params, sink)
                    report = validate(read_log(log), physical=executable)
                    runs += 1
                    if not report.ok:
                        first = report.violations[0] if report.violations else "partial"
                        rejected.append(f"{path} seed {seed} {planner}: {first}")
                    if progress is not None:
                        progress(runs, total)
    return runs, rejected


class Turned(NamedTuple):
    """One world in one orientation (``bench_orientations``)."""

    world: str
    orientation: str
    status: str
    #: no plan, proved before the search (``ObjectConfined``)
    proved: bool
    subtasks: int
    time_s: float
    #: the log validates with ``--physical`` and has no remote push
    valid: bool


def bench_orientations(
    quick: bool, echo: Callable[[str], None], reverse: bool = False
) -> list[Turned]:
    """The executable mode on the Moghaddam worlds in all eight orientations
    (``movplan.scene.ORIENTATIONS``), seed 0, one run each: what it solves should not hang on
    which way a world faces. ``reverse``: each world's start and goal swapped first
    (``movplan.scene.reversed_task``), the tasks nobody set. A row per world (each
    orientation's outcome and subtasks), the solved count of the runs not proved impossible,
    the logs failing ``--physical``, the median and worst planning time. Returns the runs."""
    from movplan.bundled import scenes_root

    worlds = sorted((scenes_root() / "bench" / "moghaddam-2016").glob("*.json"))
    worlds = worlds[:1] if quick else worlds
    codes = [c or "as is" for c in ORIENTATIONS]
    swapped = ", start and goal swapped" if reverse else ""
    echo(
        f"executable mode, the Moghaddam worlds in eight orientations{swapped} "
        "(seed 0, one run each):"
    )
    echo("  outcome and subtasks: ok = solved, proved = no plan proved, budget = out of budget")
    echo(f"  {'world':<8}" + "".join(f" {c:>12}" for c in codes))
    runs: list[Turned] = []
    short = {"success": "ok", "no_path": "no_path", "budget_exhausted": "budget"}
    with tempfile.TemporaryDirectory() as tmp:
        for path in worlds:
            doc = load_scene(path).document
            doc = reversed_task(doc) if reverse else doc
            cells = []
            for code in ORIENTATIONS:
                scene = parse_scene(oriented(doc, code), f"{path.stem}-{code or 'o'}")
                got = _mode_run(scene, "executable", 0, 1, Path(tmp))
                run = Turned(
                    path.stem,
                    code,
                    got.status,
                    got.proved,
                    got.subtasks,
                    got.time_s,
                    got.valid and not got.remote,
                )
                runs.append(run)
                word = "proved" if run.proved else short.get(run.status, run.status)
                cells.append(f"{word} {run.subtasks}" + ("" if run.valid else " INVALID"))
            echo(f"  {path.stem:<8}" + "".join(f" {c:>12}" for c in cells))
    open_runs = [r for r in runs if not r.proved]
    solved = [r for r in open_runs if r.status == "success"]
    worst = max(runs, key=lambda r: r.time_s)
    echo(
        f"  solved {len(solved)}/{len(open_runs)} of the runs not proved impossible "
        f"({len(runs) - len(open_runs)} proved), "
        f"{sum(not r.valid for r in runs)} invalid under --physical; planning median "
        f"{statistics.median(r.time_s for r in runs) * 1000:.0f} ms, worst "
        f"{worst.time_s * 1000:.0f} ms ({worst.world} {worst.orientation or 'as is'}, "
        f"{worst.status})"
    )
    return runs


#: the seeds of ``bench_tasks``'s draws (``movplan.hard_tasks``), from 1000 as in session 16
TASK_SEEDS = tuple(range(1000, 1012))


def bench_tasks(quick: bool, echo: Callable[[str], None]) -> list[Turned]:
    """The executable mode on tasks nobody set: in each Moghaddam world, 12 start and goal
    pairs that need a push (``movplan.hard_tasks``), as drawn and transposed, seed 0, one
    run each, every log validated with ``--physical``. A row per world (solved of the runs
    not proved impossible, subtasks, worst time), the runs not solved, and the totals.
    Whether each task has a plan is not known: a miss is a number to compare, not a
    failure. Returns the runs (``orientation``: the seed, with "t" when transposed)."""
    from movplan.bundled import scenes_root
    from movplan.hard_tasks import hard_task

    worlds = sorted((scenes_root() / "bench" / "moghaddam-2016").glob("*.json"))
    worlds, seeds = (worlds[:1], TASK_SEEDS[:2]) if quick else (worlds, TASK_SEEDS)
    echo(
        f"executable mode, {len(seeds)} drawn tasks a Moghaddam world, as drawn and "
        "transposed (seed 0, one run each):"
    )
    runs: list[Turned] = []
    with tempfile.TemporaryDirectory() as tmp:
        for path in worlds:
            doc = load_scene(path).document
            mine: list[Turned] = []
            for seed in seeds:
                task = hard_task(doc, seed)
                if task is None:
                    continue
                for code in ("", "t"):
                    scene = parse_scene(oriented(task, code), f"{task['name']}{code}")
                    got = _mode_run(scene, "executable", 0, 1, Path(tmp))
                    mine.append(
                        Turned(
                            path.stem,
                            f"{seed}{code}",
                            got.status,
                            got.proved,
                            got.subtasks,
                            got.time_s,
                            got.valid and not got.remote,
                        )
                    )
            runs += mine
            open_runs = [r for r in mine if not r.proved]
            solved = sum(r.status == "success" for r in open_runs)
            worst = max((r.time_s for r in mine), default=0.0)
            subtasks = sum(r.subtasks for r in mine)
            echo(
                f"  {path.stem:<8} solved {solved:>2}/{len(open_runs):<2} "
                f"({len(mine) - len(open_runs)} proved)  subtasks {subtasks:>5}"
                f"  worst {worst * 1000:>6.0f} ms"
            )
    open_runs = [r for r in runs if not r.proved]
    for r in open_runs:
        if r.status != "success":
            echo(f"  not solved: {r.world} task {r.orientation}: {r.status} after {r.subtasks}")
    if runs:
        echo(
            f"  solved {sum(r.status == 'success' for r in open_runs)}/{len(open_runs)} of the "
            f"runs not proved impossible ({len(runs) - len(open_runs)} proved), subtasks "
            f"{sum(r.subtasks for r in runs)}, {sum(not r.valid for r in runs)} invalid under "
            f"--physical; planning median {statistics.median(r.time_s for r in runs) * 1000:.0f}"
            f" ms, worst {max(r.time_s for r in runs) * 1000:.0f} ms"
        )
    return runs


#: the roadmap lattice's phases ``bench_phases`` plans at (``task_planner.LATTICE_PHASE``)
PHASES: tuple[tuple[float, float], ...] = (
    (0.5, 0.5),
    (0.25, 0.25),
    (0.75, 0.75),
    (0.25, 0.75),
    (0.0, 0.0),
    (0.9, 0.4),
)


def bench_phases(quick: bool, echo: Callable[[str], None]) -> dict[tuple[float, float], list[str]]:
    """The executable mode on the Moghaddam worlds and Fig. 5, seed 0, one run each, with the
    roadmap's lattice at each of ``PHASES`` (where its first column and row stand, in steps
    from the workspace's corner): what the mode solves should not hang on where the lattice
    falls. A row per phase: solved of the runs not proved impossible, subtasks summed, the
    logs failing ``--physical``, what was not solved. Returns each phase's unsolved runs."""
    from movplan import task_planner
    from movplan.bundled import scenes_root

    root = scenes_root()
    paths = sorted((root / "bench" / "moghaddam-2016").glob("*.json")) + [
        root / "paper" / "fig5.json"
    ]
    paths = paths[:1] if quick else paths
    phases = PHASES[:2] if quick else PHASES
    echo("executable mode, the Moghaddam worlds and Fig. 5 at lattice phases (seed 0):")
    out: dict[tuple[float, float], list[str]] = {}
    saved = task_planner.LATTICE_PHASE
    with tempfile.TemporaryDirectory() as tmp:
        try:
            for phase in phases:
                task_planner.LATTICE_PHASE = phase
                runs = [
                    (p.stem, _mode_run(load_scene(p), "executable", 0, 1, Path(tmp))) for p in paths
                ]
                open_runs = [(n, r) for n, r in runs if not r.proved]
                failed = [f"{n} {r.status}" for n, r in open_runs if r.status != "success"]
                out[phase] = failed
                echo(
                    f"  phase {phase[0]:.2f}, {phase[1]:.2f}: solved "
                    f"{len(open_runs) - len(failed)}/{len(open_runs)}, subtasks "
                    f"{sum(r.subtasks for _, r in open_runs)}, "
                    f"{sum(not r.valid for _, r in runs)} invalid under --physical"
                    + (f"; not solved: {', '.join(failed)}" if failed else "")
                )
        finally:
            task_planner.LATTICE_PHASE = saved
    return out


class ModeRun(NamedTuple):
    """One scene in one mode (``_mode_run``)."""

    status: str
    #: None without a plan
    cost: float | None
    #: median planning time of the runs with no sink (the recorded run's includes its log)
    time_s: float
    #: the log validates with ``--physical``'s rules
    valid: bool
    remote: int
    #: the task states expanded (0 in the paper's mode)
    subtasks: int
    #: no plan, proved before the search (``ObjectConfined``)
    proved: bool


def _mode_run(scene: Scene, mode: str, seed: int, repeats: int, tmp: Path) -> ModeRun:
    """One scene in one mode, recorded and validated, then timed ``repeats`` times."""
    from movplan.events import ObjectConfined

    from .validate import remote_pushes

    params = resolve_params(scene.planner, seed=seed, mode=mode)
    path = tmp / f"{scene.name}-{mode}-{seed}.mcap"
    with McapSink(path, force=True, foxglove=False) as sink:
        res = plan(scene, params, sink)
    times = [plan(scene, params).planning_time_s for _ in range(repeats)]
    log = read_log(path)
    remote = remote_pushes(log) or []
    ok = validate(log, physical=True).ok
    cost = res.cost.total if res.status == "success" else None
    subtasks = res.counters.get("clear_tasks", 0) or 0
    proved = any(isinstance(e, ObjectConfined) for e in log.events)
    return ModeRun(res.status, cost, statistics.median(times), ok, len(remote), subtasks, proved)


def bench_modes(
    repeats: int,
    quick: bool,
    echo: Callable[[str], None],
    warehouses: int = 30,
    mirror: str | None = None,
) -> None:
    """#18's targets, both modes side by side: the doorways, the paper's figures, the
    Moghaddam worlds (seed 0), and random warehouses (how many plans push remotely);
    ``mirror`` (one of ``movplan.scene.ORIENTATIONS``: "x", "y", "t", "tx", ...): every
    scene turned so first (``movplan.scene.oriented``)."""
    from movplan.bundled import scenes_root

    root = scenes_root()
    paths = [root / "examples" / "doorway.json", root / "examples" / "filled-doorway.json"]
    paths += paper_scenes()
    worlds = sorted((root / "bench" / "moghaddam-2016").glob("*.json"))
    paths += worlds[:3] if quick else worlds
    modes = ("chen-hwang", "executable")
    rows: dict[str, list[ModeRun]] = {m: [] for m in modes}

    def prepared(scene: Scene) -> Scene:
        return scene if mirror is None else parse_scene(oriented(scene.document, mirror))

    facing = "" if mirror is None else f", every scene turned {mirror!r}"
    echo(f"modes: each scene with seed 0 (planning time: median of {repeats}){facing}")
    echo(f"  {'scene':<16} {'chen-hwang':<38} executable")
    with tempfile.TemporaryDirectory() as tmp:
        for path in paths:
            scene = prepared(load_scene(path))
            cells = []
            for mode in modes:
                row = _mode_run(scene, mode, 0, repeats, Path(tmp))
                rows[mode].append(row)
                shown = f"{row.cost:7.2f}" if row.cost is not None else f"{'-':>7}"
                cells.append(
                    f"{row.status:<16} {shown} {row.time_s * 1000:7.0f} ms"
                    + ("" if row.valid else " INVALID")
                    + (f" remote {row.remote}" if row.remote else "")
                )
            echo(f"  {scene.name:<16} {cells[0]:<38} {cells[1]}")
        for mode in modes:
            got = rows[mode]
            solved = sum(r.status == "success" for r in got)
            ts = sorted(r.time_s for r in got)
            invalid = sum(not r.valid for r in got)
            echo(
                f"  {mode:<12} solved {solved}/{len(got)}, planning median "
                f"{statistics.median(ts) * 1000:.0f} ms, worst {ts[-1] * 1000:.0f} ms, "
                f"{invalid} invalid under --physical"
            )
        n = 4 if quick else warehouses
        echo(f"\nrandom warehouses (20 m, 60 crates, seeds 0..{n - 1}): plans that push remotely")
        for mode in modes:
            remote_plans = solved = 0
            for seed in range(n):
                wh = prepared(parse_scene(make_warehouse(20.0, 60, seed=seed)))
                got_wh = _mode_run(wh, mode, 0, 1, Path(tmp))
                solved += got_wh.status == "success"
                remote_plans += got_wh.remote > 0
            echo(f"  {mode:<12} solved {solved}/{n}, plans with a remote push {remote_plans}")
