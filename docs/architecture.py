"""``docs/architecture.md``: the packages, their layering and every module with the first
paragraph of its docstring (``python -m docs.architecture > docs/architecture.md``; a test
holds the file current)."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = {
    "movplan": "the planner core: numpy and shapely in, a result and typed events out; never "
    "imports rerun, mcap or the packages below (its `cli` subpackage is the shell)",
    "recorder": "the sinks: MCAP files and rerun streams behind the one-method `Sink`, suites",
    "replay": "reading, validating, comparing and rendering logs, from the log alone",
}


def _first_paragraph(path: Path) -> str:
    doc = ast.get_docstring(ast.parse(path.read_text())) or ""
    return " ".join(doc.strip().split("\n\n")[0].split())


def table() -> str:
    lines = [
        "# Architecture",
        "",
        "Generated from the modules' docstrings (`python -m docs.architecture`).",
        "",
        "Imports run one way, held by `tests/test_layers.py` (every import, lazy ones included):",
        "core (`movplan` without `movplan.cli`) <- `recorder` <- `replay` <- the shell",
        "(`movplan.cli`, `movplan.__main__`). The pipeline reads in module names: scene ->",
        "global planner (`global_planner`, `voronoi_planner`, `dijkstra`) -> local planner",
        "(`local_planner/`) -> events -> sinks (`recorder`) -> replay.",
        "",
    ]
    for pkg, what in PACKAGES.items():
        lines += [f"## `{pkg}`: {what}", "", "| module | what it is |", "| --- | --- |"]
        for path in sorted((ROOT / pkg).rglob("*.py")):
            rel = path.relative_to(ROOT).as_posix()
            lines.append(f"| `{rel}` | {_first_paragraph(path) or '-'} |")
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    print(table(), end="")
