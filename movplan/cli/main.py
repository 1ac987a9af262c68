"""The entry point: every command registered, bad input one line and exit 2."""

from __future__ import annotations

import sys
import warnings

import typer

from ..errors import MovplanError
from . import logs, planning, scenes, suites
from .app import app, export_app, import_app, scene_app, view_export_app

# registered here, in the order --help lists them
scene_app.command("check")(scenes.scene_check)
import_app.command("namosim")(scenes.import_namosim)
export_app.command("namosim")(scenes.export_namosim)
app.command("plan")(planning.plan_cmd)
app.command("validate")(logs.validate_cmd)
app.command("info")(logs.info_cmd)
app.command("replay")(logs.replay_cmd)
app.command("suite")(suites.suite_cmd)
app.command("diff")(suites.diff_cmd)
app.command("render")(logs.render_cmd)
app.command("compare")(suites.compare_cmd)
app.command("report")(suites.report_cmd)
app.command("bench")(suites.bench_cmd)
view_export_app.command("foxglove")(logs.export_foxglove_cmd)


def _is_click_error(exc: BaseException) -> bool:
    # typer vendors click, so its exception classes have no stable public import path
    return any(c.__name__ == "ClickException" for c in type(exc).__mro__)


def main() -> None:
    """Entry point: run the app without click's multi-line usage box on bad flags."""
    # numpy's floating-point warnings are for developers; a user gets the one-line error
    warnings.simplefilter("ignore", RuntimeWarning)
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
