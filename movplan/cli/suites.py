"""Commands on many runs: ``suite``, ``diff``, ``compare``, ``bench``."""

from __future__ import annotations

import contextlib
import functools
import io
import json
import math
import os
import signal
import sys
import time
from pathlib import Path
from typing import Annotated, Any

import typer

from ..errors import ParamsError, SceneError
from ..params import parse_param
from ..scene import ORIENTATIONS, iter_scene_files
from .app import fail, read_log_or_fail


def suite_cmd(
    scenes: Annotated[list[Path], typer.Argument(help="Scene files or folders of them.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder for the logs and summary.")],
    seeds: Annotated[str, typer.Option(help="Seeds: N, N..M (inclusive) or N,M,...")] = "0",
    workers: Annotated[int, typer.Option(help="Worker processes on this machine.")] = 1,
    scheduler: Annotated[
        str | None,
        typer.Option(help="Run on a Dask cluster at this address (tcp://HOST:PORT) instead."),
    ] = None,
    force: Annotated[
        bool, typer.Option(help="Run again into a folder that holds a suite.")
    ] = False,
    resume: Annotated[
        bool, typer.Option(help="Finish a suite: keep the logs that exist and validate.")
    ] = False,
    param: Annotated[
        list[str] | None,
        typer.Option(
            "--param",
            "-p",
            help="A planner parameter for every scene as NAME=VALUE (repeatable), e.g. "
            "-p global_planner=voronoi.",
        ),
    ] = None,
    mode: Annotated[
        str | None,
        typer.Option(
            help="Plan every scene in this mode: chen-hwang (the paper's) or executable "
            "(the same as -p mode=...).",
        ),
    ] = None,
    timing_repeats: Annotated[
        int,
        typer.Option(
            help="Plan each run this many times and report the least planning time (the "
            "log records the first): what a time gate between two suites should compare."
        ),
    ] = 1,
    json_out: Annotated[bool, typer.Option("--json", help="Print the rows as JSON.")] = False,
) -> None:
    """Run every scene with every seed: one log per run, summary.csv and summary.json."""
    from recorder.errors import RecorderError
    from recorder.suite import format_suite, parse_seeds, progress_bar, run_suite
    from replay.info import finished_row

    if force and resume:
        fail("choose one of --force and --resume")

    if workers < 1:
        fail(f"--workers must be >= 1, got {workers}")
    if timing_repeats < 1:
        fail(f"--timing-repeats must be >= 1, got {timing_repeats}")

    def on_term(signum: int, frame: object) -> None:
        # what a CI timeout sends: handled as Ctrl-C, so the summary is written
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, on_term)
    try:
        seed_list = parse_seeds(seeds)
        paths = list(iter_scene_files(scenes))
        if not paths:
            fail("no scene files given")
        rows, complete = run_suite(
            paths,
            seed_list,
            out,
            workers=workers,
            force=force,
            resume=finished_row if resume else None,
            progress=progress_bar if sys.stderr.isatty() else None,
            scheduler=scheduler,
            overrides=dict(
                [parse_param(t) for t in param or ()]
                + ([parse_param(f"mode={mode}")] if mode is not None else [])
            ),
            timing_repeats=timing_repeats,
        )
    except SceneError as exc:
        fail(f"{exc.source}: {exc.problems[0]}")
        return
    except ParamsError as exc:
        fail(str(exc))
        return
    except RecorderError as exc:
        fail(str(exc))
        return
    finally:
        signal.signal(signal.SIGTERM, previous)
    typer.echo(json.dumps(rows, indent=2) if json_out else format_suite(rows, complete))
    if not json_out:
        typer.echo(f"report         movplan report {out} -o {out / 'report.html'}")
    raise typer.Exit(0 if complete else 130)


def _percent(text: str, flag: str) -> float:
    """``2%`` or ``0.02``; a bare number above 1 is refused (``5`` is not silently 500 %)."""
    t = text.strip()
    try:
        value = float(t[:-1]) / 100 if t.endswith("%") else float(t)
    except ValueError:
        fail(f"{flag} {text!r}: expected a fraction or a percentage like 2%")
        raise
    if not t.endswith("%") and value > 1:
        fail(f"{flag} {text!r}: a fraction above 1; write {t}% for a percentage")
    if not (value >= 0 and math.isfinite(value)):
        fail(f"{flag} {text!r}: expected a finite fraction >= 0")
    return value


def diff_cmd(
    a: Annotated[Path, typer.Argument(help="A run log, or a suite folder.")],
    b: Annotated[Path, typer.Argument(help="The run log or suite folder to compare with.")],
    rtol: Annotated[float, typer.Option(help="Relative tolerance for numbers.")] = 1e-9,
    atol: Annotated[float, typer.Option(help="Absolute tolerance for numbers.")] = 1e-12,
    ignore: Annotated[
        list[str] | None, typer.Option(help="Field names to ignore (repeatable).")
    ] = None,
    strict: Annotated[
        bool, typer.Option(help="Compare wall clock and environment fields too.")
    ] = False,
    max_cost_regression: Annotated[
        str, typer.Option(help="Suites: largest allowed median cost increase.")
    ] = "2%",
    max_time_regression: Annotated[
        str, typer.Option(help="Suites: largest allowed median time increase.")
    ] = "20%",
    max_success_drop: Annotated[
        str, typer.Option(help="Suites: largest allowed drop of the success rate.")
    ] = "0%",
    json_out: Annotated[bool, typer.Option("--json", help="Print the comparison as JSON.")] = False,
) -> None:
    """Compare two runs (logs) or two suites (folders). Exit 0 when equivalent (no
    regression), 1 when different (a regression), 2 on bad input."""
    from replay.diff import (
        DEFAULT_IGNORE,
        diff_runs,
        diff_suites,
        format_run_diff,
        format_suite_diff,
    )
    from replay.errors import ReplayError

    try:
        if a.is_dir() and b.is_dir():
            sd = diff_suites(
                a,
                b,
                max_cost_regression=_percent(max_cost_regression, "--max-cost-regression"),
                max_time_regression=_percent(max_time_regression, "--max-time-regression"),
                max_success_drop=_percent(max_success_drop, "--max-success-drop"),
            )
            if json_out:
                typer.echo(
                    json.dumps(
                        {"rows": sd.rows, "aggregate": sd.aggregate, "regressions": sd.regressions},
                        indent=2,
                    )
                )
            else:
                typer.echo(format_suite_diff(sd))
            raise typer.Exit(0 if sd.ok else 1)
        if a.is_dir() or b.is_dir():
            fail("compare two log files or two suite folders, not one of each")
        skip = frozenset(ignore or ()) | (frozenset() if strict else DEFAULT_IGNORE)
        rd = diff_runs(read_log_or_fail(a), read_log_or_fail(b), rtol=rtol, atol=atol, ignore=skip)
    except ReplayError as exc:
        fail(str(exc))
        return
    typer.echo(json.dumps(rd.to_json(), indent=2) if json_out else format_run_diff(rd))
    raise typer.Exit(0 if rd.equivalent else 1)


def compare_cmd(
    scenes: Annotated[list[Path], typer.Argument(help="Scene files or folders of them.")],
    seeds: Annotated[str, typer.Option(help="Seeds: N, N..M (inclusive) or N,M,...")] = "0",
    repeats: Annotated[int, typer.Option(help="Timed runs per cell; medians are quoted.")] = 3,
    report: Annotated[
        Path | None, typer.Option(help="Also write the runs as an HTML report (movplan report).")
    ] = None,
) -> None:
    """The grid and Voronoi global planners side by side: a markdown table of status, cost,
    time and calls of L per scene and seed, and their success rates."""
    from recorder.errors import RecorderError
    from recorder.suite import parse_seeds, progress_bar

    from ..bench import compare_global_planners

    try:
        seed_list = parse_seeds(seeds)
        paths = list(iter_scene_files(scenes))
        if repeats < 1:
            fail(f"--repeats must be >= 1, got {repeats}")
        if report is not None and report.exists():
            fail(f"{report}: exists; remove it or choose another name")
        rows: list[dict[str, Any]] = []
        table = compare_global_planners(
            paths, seed_list, repeats, functools.partial(progress_bar, label="compare"), rows
        )
        typer.echo(table)
        if report is not None:
            from replay.report import report_html, rows_suite

            from ..files import write_atomic

            write_atomic(report, report_html([rows_suite(rows, "compare")]))
            typer.echo(f"wrote {report}")
    except SceneError as exc:
        fail(f"{exc.source}: {exc.problems[0]}")
    except RecorderError as exc:
        fail(str(exc))


def bench_cmd(
    repeats: Annotated[int, typer.Option(help="Runs per figure; medians are quoted.")] = 5,
    quick: Annotated[bool, typer.Option(help="Smaller inputs, for a smoke run.")] = False,
    doc: Annotated[
        Path | None,
        typer.Option(
            help="Also write the figures to this markdown file (docs/benchmark-figures.md)."
        ),
    ] = None,
    validation_sweep: Annotated[
        str | None,
        typer.Option(
            help="Instead: plan the bundled scenes with these seeds (N..M) with both global "
            "planners and in the executable mode, validate every log (the executable mode's "
            "with --physical), and count the genuine logs rejected."
        ),
    ] = None,
    scale: Annotated[
        bool,
        typer.Option(
            help="Instead: the scale series (warehouses of growing side at a fixed density, "
            "each in a fresh process: time, peak memory, fitted exponents, the targets) and "
            "the Moghaddam worlds' times."
        ),
    ] = False,
    planner: Annotated[
        str,
        typer.Option(
            help="The global planner for --scale: grid, voronoi, or both (side by side on "
            "each point, with the Voronoi planner's time over the grid's)."
        ),
    ] = "grid",
    modes: Annotated[
        bool,
        typer.Option(
            help="Instead: the paper's mode and the executable mode side by side on #18's "
            "targets (doorways, the paper's figures, the Moghaddam worlds, random "
            "warehouses): status, cost, time, --physical validity, remote pushes."
        ),
    ] = False,
    orientations: Annotated[
        bool,
        typer.Option(
            help="Instead: the executable mode on the Moghaddam worlds in all eight "
            "orientations (as they are, mirrored, transposed, both), seed 0: what it solves "
            "should not hang on which way a world faces."
        ),
    ] = False,
    phases: Annotated[
        bool,
        typer.Option(
            help="Instead: the executable mode on the Moghaddam worlds and Fig. 5 with the "
            "roadmap's lattice at six phases, seed 0: what it solves should not hang on "
            "where the lattice falls."
        ),
    ] = False,
    tasks: Annotated[
        bool,
        typer.Option(
            help="Instead: the executable mode on tasks nobody set, 12 a Moghaddam world "
            "(start and goal that need a push, drawn by movplan.hard_tasks), as drawn and "
            "transposed, seed 0."
        ),
    ] = False,
    reverse: Annotated[
        bool,
        typer.Option(
            "--reversed",
            help="With --orientations: each world's start and goal swapped first, the same "
            "worlds set the tasks their authors did not.",
        ),
    ] = False,
    mirror: Annotated[
        str | None,
        typer.Option(
            help="With --modes: every scene turned first, the same problems facing another "
            "way: mirrored along x (left to right), y (top to bottom) or both (xy), "
            "transposed (t: x and y swapped), or transposed then mirrored (tx, ty, txy)."
        ),
    ] = None,
) -> None:
    """Benchmarks: generalized distance throughput, planning times, Dijkstra repair."""
    from recorder.bench import bench_sinks, bench_suite
    from recorder.suite import parse_seeds, progress_bar
    from replay.bench import bench_replay
    from replay.bench import validation_sweep as sweep

    from ..bench import run_all

    if repeats < 1:
        fail(f"--repeats must be >= 1, got {repeats}")
    if mirror is not None and not modes:
        fail("--mirror goes with --modes")
    if mirror is not None and mirror not in ORIENTATIONS[1:]:
        fail(f"--mirror must be one of {', '.join(ORIENTATIONS[1:])}, got {mirror!r}")
    if reverse and not orientations:
        fail("--reversed goes with --orientations")
    if tasks:
        if phases or orientations or modes or scale or validation_sweep is not None:
            fail("--tasks goes alone")
        from replay.bench import bench_tasks

        bench_tasks(quick, typer.echo)
        raise typer.Exit(0)
    if phases:
        if orientations or modes or scale or validation_sweep is not None:
            fail("--phases goes alone")
        from replay.bench import bench_phases

        bench_phases(quick, typer.echo)
        raise typer.Exit(0)
    if orientations:
        if modes or scale or validation_sweep is not None:
            fail("--orientations goes alone")
        from replay.bench import bench_orientations

        bench_orientations(quick, typer.echo, reverse=reverse)
        raise typer.Exit(0)
    if modes:
        from replay.bench import bench_modes

        bench_modes(repeats, quick, typer.echo, mirror=mirror)
        raise typer.Exit(0)
    if scale:
        from ..scale import PLANNERS, run_scale, run_worlds

        if planner not in PLANNERS:
            fail(f"--planner must be grid, voronoi or both, got {planner!r}")
        run_scale(repeats, quick, planner, echo=typer.echo)
        for one in PLANNERS[planner]:
            run_worlds(range(2 if quick else 5), one, echo=typer.echo)
        raise typer.Exit(0)
    if validation_sweep is not None:
        from ..bundled import scenes_root

        root = scenes_root()
        paths = sorted(
            p for d in ("paper", "examples", "bench") for p in (root / d).rglob("*.json")
        )
        t0 = time.perf_counter()
        runs, rejected = sweep(paths, parse_seeds(validation_sweep), progress=progress_bar)
        for line in rejected:
            typer.echo(f"REJECTED {line}")
        typer.echo(
            f"validation sweep: {runs} runs of {len(paths)} scenes, {len(rejected)} genuine logs "
            f"rejected, {time.perf_counter() - t0:.0f} s"
        )
        raise typer.Exit(1 if rejected else 0)
    captured = io.StringIO()

    class _Tee(io.TextIOBase):
        def write(self, text: str) -> int:
            captured.write(text)
            return sys.__stdout__.write(text) if sys.__stdout__ else len(text)

    with contextlib.redirect_stdout(_Tee()):
        run_all(repeats=repeats, quick=quick)
        bench_sinks(repeats, quick)
        bench_replay(repeats, quick)
        bench_suite(quick)
    if doc is not None:
        import platform
        from datetime import date

        from ..files import write_atomic

        head = (
            "# Benchmark figures\n\n"
            f"Generated by `movplan bench --repeats {repeats}{' --quick' if quick else ''} "
            f"--doc {doc}` on {date.today().isoformat()} ({platform.machine()}, "
            f"{os.cpu_count()} cores, Python {platform.python_version()}). Medians of "
            f"{repeats} runs, variants side by side; the machine is shared, so figures move "
            "by 10-20 % between runs.\n\n```text\n"
        )
        write_atomic(doc, head + captured.getvalue().strip("\n") + "\n```\n", force=True)


def report_cmd(
    suites: Annotated[
        list[Path], typer.Argument(help="A suite folder, or two (A then B) to compare.")
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="The HTML file to write.")],
    render: Annotated[
        bool, typer.Option(help="Render each failure's filmstrip beside the report and link it.")
    ] = True,
    force: Annotated[bool, typer.Option(help="Overwrite an existing report.")] = False,
) -> None:
    """One self-contained HTML page of plots from a suite's folder (or two, side by side):
    success per planner and family, cost over the bound, planning time, calls of L, failures."""
    from movplan.files import write_atomic
    from replay.errors import ReplayError
    from replay.report import load_suite, render_failures, report_html

    if len(suites) not in (1, 2):
        fail(f"give one suite folder or two, got {len(suites)}")
    if out.exists() and not force:
        fail(f"{out}: exists; pass --force to overwrite it")
    try:
        loaded = [
            load_suite(folder, label)
            for folder, label in zip(
                suites, ("A", "B") if len(suites) == 2 else ("suite",), strict=True
            )
        ]
        links = render_failures(loaded, out) if render else {}
        write_atomic(out, report_html(loaded, filmstrips=links), force=force)
    except ReplayError as exc:
        fail(str(exc))
        return
    typer.echo(f"wrote {out} ({sum(len(s.rows) for s in loaded)} runs, {len(links)} filmstrips)")
