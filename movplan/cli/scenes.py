"""``movplan scene ...``: work with scene files."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..errors import SceneError
from ..scene import iter_scene_files, load_scene
from .app import fail


def scene_check(
    files: Annotated[list[Path], typer.Argument(help="Scene files or folders of them.")],
) -> None:
    """Check scene files: `OK <name> (<n> objects)` per good file, every problem otherwise.

    Exit 0 when all are good, 2 otherwise.
    """
    bad = 0
    paths = list(iter_scene_files(files))
    if not paths:
        fail("no scene files given")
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
