"""``docs/parameters.md``: the planner's parameters, generated from ``PlanParams``'s knobs
(``python -m docs.parameters > docs/parameters.md``; a test holds the file current)."""

from __future__ import annotations

import dataclasses

from movplan.params import KNOBS, PlanParams


def _takes(name: str) -> str:
    k = KNOBS[name]
    if k.choices:
        return " or ".join(f"`{c}`" for c in k.choices)
    what = "integer" if k.kind is int else "number"
    if k.minimum is not None:
        what += f" {'>' if k.exclusive else '>='} {k.minimum:g}"
    if k.maximum is not None:
        what += f", <= {k.maximum:g}"
    return what


def table() -> str:
    defaults = PlanParams()
    lines = [
        "# Planner parameters",
        "",
        "Generated from `movplan.params.PlanParams` (`python -m docs.parameters`). Each is set,",
        "in increasing precedence, by its default, the scene's `planner` block, then the",
        "command line: `movplan plan SCENE --param NAME=VALUE` (repeatable) or the flags",
        "`--seed`, `--cell-size`, `--samples-per-cell`, `--max-local-calls`, `--step`,",
        "`--contact-tolerance`, `--shove-step`, `--shove-headings`, `--global`.",
        "",
        "| name | default | takes | what it is |",
        "| --- | --- | --- | --- |",
    ]
    for f in dataclasses.fields(PlanParams):
        lines.append(
            f"| `{f.name}` | `{getattr(defaults, f.name)}` | {_takes(f.name)} | "
            f"{KNOBS[f.name].help} |"
        )
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(table(), end="")
