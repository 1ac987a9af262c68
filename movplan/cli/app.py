"""The typer apps and what every command shares: one-line failures, reading a log."""

from __future__ import annotations

from pathlib import Path

import typer

from ..version import __version__

app = typer.Typer(
    help="Path planning among movable obstacles (Chen & Hwang 1991).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


scene_app = typer.Typer(help="Work with scene files.", no_args_is_help=True)


import_app = typer.Typer(help="Import scenes from other tools' formats.", no_args_is_help=True)
export_app = typer.Typer(help="Export scenes to other tools' formats.", no_args_is_help=True)
scene_app.add_typer(import_app, name="import")
scene_app.add_typer(export_app, name="export")
app.add_typer(scene_app, name="scene")
view_export_app = typer.Typer(
    help="Export a run's log as a view other tools draw.", no_args_is_help=True
)
app.add_typer(view_export_app, name="export")


def _version(value: bool) -> None:
    if value:
        typer.echo(f"movplan {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Path planning among movable obstacles (Chen & Hwang 1991)."""


def rerun_targets(
    rrd: Path | None, spawn: bool, connect: str | None
) -> list[tuple[str, str | None]]:
    """The rerun targets asked for, in the form the rerun sink takes."""
    asked: list[tuple[str, str | None] | None] = [
        ("file", str(rrd)) if rrd else None,
        ("spawn", None) if spawn else None,
        ("connect", connect) if connect else None,
    ]
    return [t for t in asked if t is not None]


def fail(message: str, code: int = 2) -> None:
    typer.echo(f"movplan: {message}", err=True)
    raise typer.Exit(code)


def read_log_or_fail(path: Path, recover: bool = False):  # type: ignore[no-untyped-def]
    from replay.errors import ReaderError
    from replay.reader import read_log

    try:
        return read_log(path, recover=recover)
    except ReaderError as exc:
        fail(str(exc))
