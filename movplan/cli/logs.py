"""Commands on one log: ``validate``, ``info``, ``replay``, ``render``."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Any

import typer

from ..files import write_atomic
from .app import fail, read_log_or_fail, rerun_targets


def validate_cmd(
    log: Annotated[Path, typer.Argument(help="A movplan MCAP log.")],
    recover: Annotated[
        bool, typer.Option(help="Salvage and check the messages before any damage.")
    ] = False,
    rerun_planner: Annotated[
        bool, typer.Option(help="Also re-run the planner and require the same event stream.")
    ] = False,
    tolerance: Annotated[
        float | None,
        typer.Option(
            help="Hold the motions to this contact tolerance instead of the log's own "
            "(a log cannot prove its own tolerance)."
        ),
    ] = None,
    physical: Annotated[
        bool,
        typer.Option(
            help="Remote pushes (objects moved with nothing touching them) are violations."
        ),
    ] = False,
    json_out: Annotated[bool, typer.Option("--json", help="Print the report as JSON.")] = False,
) -> None:
    """Check a recorded run from its log alone. Exit 0 when every check holds, 1 on any
    violation (or a partial log), 2 when the file is damaged or not a movplan log."""
    from replay.validate import validate

    if tolerance is not None and not (tolerance >= 0 and math.isfinite(tolerance)):
        fail(f"--tolerance must be a finite number >= 0, got {tolerance}")
    data = read_log_or_fail(log, recover)
    report = validate(data, rerun_planner=rerun_planner, tolerance=tolerance, physical=physical)
    if json_out:
        typer.echo(
            json.dumps(
                {
                    "ok": report.ok,
                    "partial": report.partial,
                    "damage": data.damage,
                    "messages": report.messages,
                    "violations": [{"seq": v.seq, "message": v.message} for v in report.violations],
                    "warnings": [{"seq": v.seq, "message": v.message} for v in report.warnings],
                    "remote_pushes": len(report.remote_pushes),
                    "crcs_absent": data.unchecked,
                    "tolerance": report.tolerance,
                    "tolerance_from": report.tolerance_source,
                },
                indent=2,
            )
        )
    else:
        for v in report.violations:
            typer.echo(str(v))
        for v in report.warnings:
            typer.echo(f"warning: {v}")
        if data.unchecked:
            typer.echo(f"note: CRCs absent, so these bytes were not checked: {crcs_absent(data)}")
        n = len(report.violations)
        if report.partial:
            typer.echo(
                f"PARTIAL: {log}: {n} violation(s) in the {report.messages} messages "
                f"salvaged (damage: {data.damage})"
            )
        else:
            verdict = "OK" if report.ok else f"{n} violation(s)"
            remote = len(report.remote_pushes)
            extra = f", {remote} remote push(es) (--physical to reject them)" if remote else ""
            typer.echo(
                f"{verdict}: {log} ({report.messages} messages, contact tolerance "
                f"{report.tolerance:g} from {report.tolerance_source}{extra})"
            )
    raise typer.Exit(0 if report.ok else 1)


def crcs_absent(data: Any) -> str:
    chunks = [u for u in data.unchecked if u.startswith("the chunk")]
    rest = [u for u in data.unchecked if not u.startswith("the chunk")]
    parts = ([f"{len(chunks)} chunk(s)"] if chunks else []) + rest
    return ", ".join(parts)


def info_cmd(
    log: Annotated[Path, typer.Argument(help="A movplan MCAP log.")],
    json_out: Annotated[bool, typer.Option("--json", help="Print as JSON.")] = False,
) -> None:
    """Manifest, status, cost, message counts per topic and span of a log."""
    from replay.info import format_summary, summarize

    info = summarize(read_log_or_fail(log))
    typer.echo(json.dumps(info, indent=2) if json_out else format_summary(info))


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

    if until is not None and until < 0:
        fail(f"--until must be a sequence number >= 0, got {until}")
    targets = rerun_targets(rrd, spawn, connect)
    if len(targets) != 1:
        fail("choose one target: --rrd FILE, --spawn or --connect URL")
    data = read_log_or_fail(log)
    try:
        n = replay_to_rerun(data, targets[0], until=until, force=force)
    except WriterError as exc:
        fail(str(exc))
        return
    typer.echo(f"replayed {n} of {len(data.messages)} events")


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
        fail(f"--columns must be >= 1, got {columns}")
    if out.suffix.lower() != ".svg":
        # an SVG written under another name (x.png) is a file that lies about itself
        fail(f"--out {out}: name the SVG file (.svg); --png writes the PNG beside it")
    targets = [out] + ([out.with_suffix(".png")] if png else [])
    for t in targets:
        if t.exists() and not force:
            fail(f"{t}: exists; pass --force to overwrite it")
    data = read_log_or_fail(log)
    try:
        svg = render_svg(data, columns=columns)
        # rasterised before anything is written: a failure leaves neither file
        picture = rasterise(svg) if png else None
        write_atomic(out, svg, force=force)
        if picture is not None:
            write_atomic(out.with_suffix(".png"), picture, force=force)
            typer.echo(f"wrote {out.with_suffix('.png')}")
    except ReplayError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{exc.filename or out}: cannot write: {exc.strerror or exc}")
    frames = svg.count('class="frame"')
    typer.echo(f"wrote {out} ({frames} frames)")


def export_foxglove_cmd(
    log: Annotated[Path, typer.Argument(help="A movplan MCAP log.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="The Foxglove view (MCAP) to write.")],
    force: Annotated[bool, typer.Option(help="Overwrite an existing file.")] = False,
) -> None:
    """The run as a Foxglove view: foxglove.SceneUpdate and foxglove.Log messages that
    Foxglove's 3D and Log panels draw (docs/foxglove.md), from the log alone."""
    from replay.errors import ReplayError
    from replay.foxglove import export_foxglove

    data = read_log_or_fail(log)
    try:
        n = export_foxglove(data, out, force=force)
    except ReplayError as exc:
        fail(str(exc))
        return
    except OSError as exc:
        fail(str(exc))
        return
    typer.echo(f"wrote {out} ({n} Foxglove messages from {len(data.messages)} events)")
