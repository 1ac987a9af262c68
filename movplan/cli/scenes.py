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


def import_namosim(
    files: Annotated[list[Path], typer.Argument(help="namosim SVG scenarios, or folders of them.")],
    out: Annotated[
        Path,
        typer.Option(
            "--out", "-o", help="The scene file to write (a folder when importing several)."
        ),
    ],
    weight_rule: Annotated[
        str,
        typer.Option(
            help="Weights of movables: area (area x --density), flat (--flat-weight each) "
            "or attr (each path's data-weight)."
        ),
    ] = "area",
    density: Annotated[float, typer.Option(help="Weight per square metre (area rule).")] = 1.0,
    flat_weight: Annotated[float, typer.Option(help="Weight of every movable (flat rule).")] = 1.0,
    robot: Annotated[
        str | None, typer.Option(help="The agent to import (default: the first listed).")
    ] = None,
    scale: Annotated[
        float, typer.Option(help="Metres per SVG user unit (namosim draws in centimetres).")
    ] = 0.01,
    tolerance: Annotated[
        float, typer.Option(help="How far a flattened curve may stray from it, in metres.")
    ] = 0.002,
    force: Annotated[bool, typer.Option(help="Overwrite existing scene files.")] = False,
) -> None:
    """Import namosim SVG scenarios as movplan scenes, each checked as `plan` would load it.

    Exit 0 when every file imported, 2 when any was refused (each refusal one line naming the
    file and the SVG element).
    """
    import json

    from ..files import FileError, write_atomic
    from ..namosim import WEIGHT_RULES, ImportOptions
    from ..scene import import_namosim_scene

    if weight_rule not in WEIGHT_RULES:
        fail(f"--weight-rule must be one of {', '.join(WEIGHT_RULES)}, got {weight_rule!r}")
    for name, value in (
        ("--density", density),
        ("--flat-weight", flat_weight),
        ("--scale", scale),
        ("--tolerance", tolerance),
    ):
        if not (value > 0 and value < float("inf")):
            fail(f"{name} must be a positive finite number, got {value}")
    options = ImportOptions(weight_rule, density, flat_weight, robot, scale, tolerance)  # type: ignore[arg-type]
    paths = [q for p in files for q in (sorted(p.rglob("*.svg")) if p.is_dir() else [p])]
    if not paths:
        fail("no SVG files given")
    several = len(paths) > 1 or any(p.is_dir() for p in files)
    if several and not out.is_dir():
        fail(f"--out {out}: importing several files needs an existing folder")
    bad = 0
    for p in paths:
        target = out / f"{p.stem}.json" if several else out
        try:
            doc, scene = import_namosim_scene(p.read_bytes(), str(p), options)
            write_atomic(target, json.dumps(doc, indent=1) + "\n", force=force)
        except SceneError as exc:
            bad += 1
            typer.echo(f"movplan: {p}: {exc.problems[0]}", err=True)
            continue
        except (OSError, FileError) as exc:
            bad += 1
            typer.echo(f"movplan: {exc}", err=True)
            continue
        typer.echo(f"wrote {target} ({scene.name}: {len(scene.objects)} objects)")
        left_out = doc["x-namosim-import"]["not_imported"]
        if left_out:
            typer.echo(f"  note: not imported: {', '.join(left_out)} (one robot, one goal)")
    raise typer.Exit(2 if bad else 0)


def export_namosim(
    scene: Annotated[Path, typer.Argument(help="A movplan scene file.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="The SVG file to write.")],
    scale: Annotated[
        float, typer.Option(help="Metres per SVG user unit (namosim draws in centimetres).")
    ] = 0.01,
    force: Annotated[bool, typer.Option(help="Overwrite an existing file.")] = False,
) -> None:
    """Write a movplan scene as a namosim SVG scenario (weights in data-weight), so the
    same scene can be run in namosim."""
    from ..files import write_atomic
    from ..namosim import export_svg

    if not (scale > 0 and scale < float("inf")):
        fail(f"--scale must be a positive finite number, got {scale}")
    try:
        sc = load_scene(scene)
    except SceneError as exc:
        fail(f"{exc.source}: {exc.problems[0]}")
        return
    write_atomic(out, export_svg(sc, scale), force=force)
    typer.echo(f"wrote {out} ({len(sc.objects)} objects)")
