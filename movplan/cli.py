"""The ``movplan`` command line. Bad input is one clear line on stderr and exit 2."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from .errors import MovplanError, ParamsError, SceneError
from .files import write_atomic
from .params import resolve_params
from .planner import plan
from .run import PlanResult, motion_to_json
from .scene import iter_scene_files, load_scene

app = typer.Typer(
    help="Path planning among movable obstacles (Chen & Hwang 1991).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
scene_app = typer.Typer(help="Work with scene files.", no_args_is_help=True)
app.add_typer(scene_app, name="scene")


def _rerun_targets(
    rrd: Path | None, spawn: bool, connect: str | None
) -> list[tuple[str, str | None]]:
    """The rerun targets asked for, in the form the rerun sink takes."""
    asked: list[tuple[str, str | None] | None] = [
        ("file", str(rrd)) if rrd else None,
        ("spawn", None) if spawn else None,
        ("connect", connect) if connect else None,
    ]
    return [t for t in asked if t is not None]


def _fail(message: str, code: int = 2) -> None:
    typer.echo(f"movplan: {message}", err=True)
    raise typer.Exit(code)


@scene_app.command("check")
def scene_check(
    files: Annotated[list[Path], typer.Argument(help="Scene files or folders of them.")],
) -> None:
    """Check scene files: `OK <name> (<n> objects)` per good file, every problem otherwise.

    Exit 0 when all are good, 2 otherwise.
    """
    bad = 0
    paths = list(iter_scene_files(files))
    if not paths:
        _fail("no scene files given")
    for p in paths:
        try:
            sc = load_scene(p)
        except SceneError as exc:
            bad += 1
            for prob in exc.problems:
                typer.echo(f"{p}: {prob}")
            continue
        typer.echo(f"OK {sc.name} ({len(sc.objects)} objects)")
    raise typer.Exit(2 if bad else 0)


def summary(result: PlanResult, scene_name: str) -> str:
    c = result.counters
    lines = [
        f"scene      {scene_name}",
        f"status     {result.status}",
        f"cost       total {result.cost.total:.3f} = robot path {result.cost.robot_length:.3f}"
        f" + work {result.cost.work:.3f}",
        f"subgoals   {len(result.subgoals)} on the chain: {' '.join(map(str, result.subgoals))}",
        "moved      "
        + (
            ", ".join(
                f"{k} by ({dx:+.2f}, {dy:+.2f})"
                for k, (dx, dy) in result.final_offsets.items()
                if abs(dx) + abs(dy) > 1e-12
            )
            or "nothing"
        ),
        "counters   " + ", ".join(f"{k}={v}" for k, v in c.items()),
        f"time       {result.planning_time_s * 1000:.1f} ms",
    ]
    return "\n".join(lines)


@app.command("plan")
def plan_cmd(
    scene: Annotated[Path, typer.Argument(help="Scene file (movplan.scene/1 JSON).")],
    seed: Annotated[int | None, typer.Option(help="Seed of the run's random generator.")] = None,
    cell_size: Annotated[float | None, typer.Option(help="Side of the grid cells.")] = None,
    samples_per_cell: Annotated[
        int | None, typer.Option(help="Random samples per cell for its subgoal.")
    ] = None,
    max_local_calls: Annotated[
        int | None, typer.Option(help="Budget: calls of the local planner.")
    ] = None,
    step: Annotated[float | None, typer.Option(help="slide's step length.")] = None,
    contact_tolerance: Annotated[
        float | None, typer.Option(help="Largest penetration allowed in contact.")
    ] = None,
    shove_step: Annotated[float | None, typer.Option(help="shove_aside's step length.")] = None,
    shove_headings: Annotated[
        int | None, typer.Option(help="shove_aside headings per step (1: the paper's gradient).")
    ] = None,
    global_planner: Annotated[
        str | None,
        typer.Option("--global", help="Global planner: grid (Section 3.1) or voronoi (3.3)."),
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="Record the run to this MCAP file.")
    ] = None,
    rrd: Annotated[Path | None, typer.Option(help="Record a rerun .rrd file.")] = None,
    spawn: Annotated[bool, typer.Option(help="Stream to a new local rerun viewer.")] = False,
    connect: Annotated[
        str | None, typer.Option(help="Stream to a running rerun viewer at this gRPC URL.")
    ] = None,
    force: Annotated[bool, typer.Option(help="Overwrite existing log files.")] = False,
    json_out: Annotated[bool, typer.Option("--json", help="Print the result as JSON.")] = False,
) -> None:
    """Plan a path and print a summary. Exit 0 on success, 1 when no path was found, the
    budget ran out or the run was interrupted, 2 on bad input."""
    try:
        sc = load_scene(scene)
        params = resolve_params(
            sc.planner,
            seed=seed,
            cell_size=cell_size,
            samples_per_cell=samples_per_cell,
            max_local_calls=max_local_calls,
            step=step,
            contact_tolerance=contact_tolerance,
            shove_step=shove_step,
            shove_headings=shove_headings,
            global_planner=global_planner,
        )
    except SceneError as exc:
        first = exc.problems[0] if exc.problems else ""
        more = f" (and {len(exc.problems) - 1} more; see `movplan scene check`)"
        _fail(f"{exc.source}: {first}" + (more if len(exc.problems) > 1 else ""))
        return
    except ParamsError as exc:
        _fail(f"bad parameter {exc}")
        return
    targets = _rerun_targets(rrd, spawn, connect)
    if len(targets) > 1:
        _fail("choose one rerun target: --rrd, --spawn or --connect")
    if out is None and not targets:
        result = plan(sc, params)
    else:
        from recorder.record import record_plan

        result = record_plan(
            sc,
            params,
            out,
            targets[0] if targets else None,
            force=force,
            progress=sys.stderr.isatty(),
        )
    if json_out:
        typer.echo(json.dumps(result_to_json(result), indent=2))
    else:
        typer.echo(summary(result, sc.name))
    raise typer.Exit(0 if result.status == "success" else 1)


def result_to_json(result: PlanResult) -> dict[str, object]:
    return {
        "status": result.status,
        "plan": [motion_to_json(m) for m in result.motions],
        "final_offsets": {k: list(v) for k, v in result.final_offsets.items()},
        "cost": result.cost.to_dict(),
        "counters": result.counters,
        "subgoals": list(result.subgoals),
        "planning_time_s": result.planning_time_s,
    }


def _read(path: Path, recover: bool = False):  # type: ignore[no-untyped-def]
    from replay.errors import ReaderError
    from replay.reader import read_log

    try:
        return read_log(path, recover=recover)
    except ReaderError as exc:
        _fail(str(exc))


@app.command("validate")
def validate_cmd(
    log: Annotated[Path, typer.Argument(help="A movplan MCAP log.")],
    recover: Annotated[
        bool, typer.Option(help="Salvage and check the messages before any damage.")
    ] = False,
    rerun_planner: Annotated[
        bool, typer.Option(help="Also re-run the planner and require the same event stream.")
    ] = False,
    json_out: Annotated[bool, typer.Option("--json", help="Print the report as JSON.")] = False,
) -> None:
    """Check a recorded run from its log alone. Exit 0 when every check holds, 1 on any
    violation (or a partial log), 2 when the file is damaged or not a movplan log."""
    from replay.validate import validate

    data = _read(log, recover)
    report = validate(data, rerun_planner=rerun_planner)
    if json_out:
        typer.echo(
            json.dumps(
                {
                    "ok": report.ok,
                    "partial": report.partial,
                    "damage": data.damage,
                    "messages": report.messages,
                    "violations": [{"seq": v.seq, "message": v.message} for v in report.violations],
                },
                indent=2,
            )
        )
    else:
        for v in report.violations:
            typer.echo(str(v))
        n = len(report.violations)
        if report.partial:
            typer.echo(
                f"PARTIAL: {log}: {n} violation(s) in the {report.messages} messages "
                f"before the damage ({data.damage})"
            )
        else:
            verdict = "OK" if report.ok else f"{n} violation(s)"
            typer.echo(f"{verdict}: {log} ({report.messages} messages)")
    raise typer.Exit(0 if report.ok else 1)


@app.command("info")
def info_cmd(
    log: Annotated[Path, typer.Argument(help="A movplan MCAP log.")],
    json_out: Annotated[bool, typer.Option("--json", help="Print as JSON.")] = False,
) -> None:
    """Manifest, status, cost, message counts per topic and span of a log."""
    from replay.info import format_summary, summarize

    info = summarize(_read(log))
    typer.echo(json.dumps(info, indent=2) if json_out else format_summary(info))


@app.command("replay")
def replay_cmd(
    log: Annotated[Path, typer.Argument(help="A movplan MCAP log.")],
    rrd: Annotated[Path | None, typer.Option(help="Write a rerun .rrd file.")] = None,
    spawn: Annotated[bool, typer.Option(help="Show it in a new local rerun viewer.")] = False,
    connect: Annotated[
        str | None, typer.Option(help="Send it to a running rerun viewer at this gRPC URL.")
    ] = None,
    until: Annotated[
        int | None, typer.Option(help="Stop after the event with this sequence number.")
    ] = None,
    force: Annotated[bool, typer.Option(help="Overwrite an existing .rrd file.")] = False,
) -> None:
    """The rerun view of a run, rebuilt from its log alone."""
    from recorder.errors import WriterError
    from replay.view import replay_to_rerun

    targets = _rerun_targets(rrd, spawn, connect)
    if len(targets) != 1:
        _fail("choose one target: --rrd FILE, --spawn or --connect URL")
    data = _read(log)
    try:
        n = replay_to_rerun(data, targets[0], until=until, force=force)
    except WriterError as exc:
        _fail(str(exc))
        return
    typer.echo(f"replayed {n} of {len(data.messages)} events")


@app.command("suite")
def suite_cmd(
    scenes: Annotated[list[Path], typer.Argument(help="Scene files or folders of them.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder for the logs and summary.")],
    seeds: Annotated[str, typer.Option(help="Seeds: N, N..M (inclusive) or N,M,...")] = "0",
    workers: Annotated[int, typer.Option(help="Worker processes on this machine.")] = 1,
    scheduler: Annotated[
        str | None,
        typer.Option(help="Run on a Dask cluster at this address (tcp://HOST:PORT) instead."),
    ] = None,
    force: Annotated[bool, typer.Option(help="Overwrite existing logs.")] = False,
    json_out: Annotated[bool, typer.Option("--json", help="Print the rows as JSON.")] = False,
) -> None:
    """Run every scene with every seed: one log per run, summary.csv and summary.json."""
    from recorder.errors import RecorderError
    from recorder.suite import format_suite, parse_seeds, progress_bar, run_suite

    if workers < 1:
        _fail(f"--workers must be >= 1, got {workers}")
    try:
        seed_list = parse_seeds(seeds)
        paths = list(iter_scene_files(scenes))
        if not paths:
            _fail("no scene files given")
        rows, complete = run_suite(
            paths,
            seed_list,
            out,
            workers=workers,
            force=force,
            progress=progress_bar if sys.stderr.isatty() else None,
            scheduler=scheduler,
        )
    except SceneError as exc:
        _fail(f"{exc.source}: {exc.problems[0]}")
        return
    except RecorderError as exc:
        _fail(str(exc))
        return
    typer.echo(json.dumps(rows, indent=2) if json_out else format_suite(rows, complete))
    raise typer.Exit(0 if complete else 130)


def _percent(text: str, flag: str) -> float:
    t = text.strip()
    try:
        return float(t[:-1]) / 100 if t.endswith("%") else float(t)
    except ValueError:
        _fail(f"{flag} {text!r}: expected a fraction or a percentage like 2%")
        raise


@app.command("diff")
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
            _fail("compare two log files or two suite folders, not one of each")
        skip = frozenset(ignore or ()) | (frozenset() if strict else DEFAULT_IGNORE)
        rd = diff_runs(_read(a), _read(b), rtol=rtol, atol=atol, ignore=skip)
    except ReplayError as exc:
        _fail(str(exc))
        return
    typer.echo(json.dumps(rd.to_json(), indent=2) if json_out else format_run_diff(rd))
    raise typer.Exit(0 if rd.equivalent else 1)


@app.command("render")
def render_cmd(
    log: Annotated[Path, typer.Argument(help="A movplan MCAP log.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="The SVG file to write.")],
    png: Annotated[bool, typer.Option(help="Also write a PNG beside it.")] = False,
    columns: Annotated[int, typer.Option(help="Frames per row.")] = 3,
    force: Annotated[bool, typer.Option(help="Overwrite existing files.")] = False,
) -> None:
    """A filmstrip of the run in the style of the paper's figures, from the log alone."""
    from replay.errors import ReplayError
    from replay.render import rasterise, render_svg

    if columns < 1:
        _fail(f"--columns must be >= 1, got {columns}")
    targets = [out] + ([out.with_suffix(".png")] if png else [])
    for t in targets:
        if t.exists() and not force:
            _fail(f"{t}: exists; pass --force to overwrite it")
    data = _read(log)
    try:
        svg = render_svg(data, columns=columns)
        write_atomic(out, svg, force=force)
        if png:
            tool = rasterise(str(out), str(out.with_suffix(".png")))
            typer.echo(f"wrote {out.with_suffix('.png')} ({tool})")
    except ReplayError as exc:
        _fail(str(exc))
    except OSError as exc:
        _fail(f"{out}: cannot write: {exc.strerror}")
    frames = svg.count('class="frame"')
    typer.echo(f"wrote {out} ({frames} frames)")


@app.command("compare")
def compare_cmd(
    scenes: Annotated[list[Path], typer.Argument(help="Scene files or folders of them.")],
    seeds: Annotated[str, typer.Option(help="Seeds: N, N..M (inclusive) or N,M,...")] = "0",
    repeats: Annotated[int, typer.Option(help="Timed runs per cell; medians are quoted.")] = 3,
) -> None:
    """The grid and Voronoi global planners side by side: a markdown table of status, cost,
    time and calls of L per scene and seed, and their success rates."""
    from recorder.errors import RecorderError
    from recorder.suite import parse_seeds

    from .bench import compare_global_planners

    try:
        seed_list = parse_seeds(seeds)
        paths = list(iter_scene_files(scenes))
        typer.echo(compare_global_planners(paths, seed_list, max(1, repeats)))
    except SceneError as exc:
        _fail(f"{exc.source}: {exc.problems[0]}")
    except RecorderError as exc:
        _fail(str(exc))


@app.command("bench")
def bench_cmd(
    repeats: Annotated[int, typer.Option(help="Runs per figure; medians are quoted.")] = 5,
    quick: Annotated[bool, typer.Option(help="Smaller inputs, for a smoke run.")] = False,
) -> None:
    """Benchmarks: generalized distance throughput, planning times, Dijkstra repair."""
    from recorder.bench import bench_sinks, bench_suite
    from replay.bench import bench_replay

    from .bench import run_all

    run_all(repeats=repeats, quick=quick)
    bench_sinks(repeats, quick)
    bench_replay(repeats, quick)
    bench_suite(quick)


def _is_click_error(exc: BaseException) -> bool:
    # typer vendors click, so its exception classes have no stable public import path
    return any(c.__name__ == "ClickException" for c in type(exc).__mro__)


def main() -> None:
    """Entry point: run the app without click's multi-line usage box on bad flags."""
    command = typer.main.get_command(app)
    try:
        rv = command.main(standalone_mode=False)
    except MovplanError as exc:
        typer.echo(f"movplan: {exc}", err=True)
        sys.exit(2)
    except (KeyboardInterrupt, typer.Abort):
        typer.echo("movplan: interrupted", err=True)
        sys.exit(130)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except Exception as exc:
        if not _is_click_error(exc):
            raise
        message = exc.format_message()  # type: ignore[attr-defined]
        if message:
            typer.echo(f"movplan: {message}", err=True)
        sys.exit(int(getattr(exc, "exit_code", 2)))
    sys.exit(rv if isinstance(rv, int) else 0)
