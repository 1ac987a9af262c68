"""``movplan plan``: plan a scene, print or record the run."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Annotated

import typer

from ..errors import ParamsError, SceneError
from ..events import (
    ClearTask,
    Event,
    LocalMoveAttempt,
    LocalMoveStarted,
    ObjectConfined,
    ShoveAsideCall,
)
from ..params import EXECUTABLE_MODE, PlanParams, parse_param, resolve_params
from ..planner import plan
from ..run import PlanResult, motion_to_json
from ..scene import load_scene
from .app import fail, rerun_targets


class WhySink:
    """Keeps what a user needs to know why a run failed: the last calls of L that failed,
    their edges and what blocked their shoves."""

    def __init__(self) -> None:
        self.failed: list[tuple[tuple[int, int], str, list[str]]] = []
        self._blocks: list[str] = []
        self.confined: ObjectConfined | None = None
        #: the executable mode's subtasks: per object cleared, how many, how many in vain
        self.subtasks: dict[str, list[int]] = {}

    def emit(self, event: Event) -> None:
        if isinstance(event, ObjectConfined):
            self.confined = event
        elif isinstance(event, ClearTask):
            got = self.subtasks.setdefault(event.object_id, [0, 0])
            got[0] += 1
            got[1] += event.outcome == "cannot_clear"
        elif isinstance(event, LocalMoveStarted):
            self._blocks = []
        elif isinstance(event, ShoveAsideCall) and event.kind not in ("separated",):
            what = {
                "immovable": f"{event.object_id} is immovable",
                "over_capacity": f"{event.object_id} is over the push capacity",
                "too_deep": f"{event.object_id} is past the deepest recursion",
                "blocked_by_border": f"{event.object_id} meets the border",
                "blocked_by_robot": f"{event.object_id} meets the robot",
                "blocked_by": f"{event.object_id} is blocked by {event.blocked_by}",
                "step_budget": f"{event.object_id} ran out of steps",
                "not_separated": f"{event.object_id} could not leave W",
            }[event.kind]
            if what not in self._blocks:
                self._blocks.append(what)
        elif isinstance(event, LocalMoveAttempt) and event.outcome != "reached":
            self.failed.append((event.edge, event.outcome, self._blocks))

    def reason(self) -> str:
        if self.confined is not None:
            return (
                f"why        {self.confined.object_id} stands between the robot and the goal "
                "wherever it can be pushed (proved before the search)"
            )
        if self.subtasks:
            n = sum(k for k, _ in self.subtasks.values())
            obj, (k, vain) = max(self.subtasks.items(), key=lambda kv: (kv[1][0], kv[0]))
            return (
                f"why        {_count(n, 'subtask', 'subtasks')} found no plan; the routes "
                f"were blocked most by {obj} ({k} subtasks, {vain} with no push that clears "
                "or shortens its stretch)"
            )
        if not self.failed:
            return ""
        edge, outcome, blocks = self.failed[-1]
        why = "; ".join(blocks[:3]) or outcome.replace("_", " ")
        return (
            f"why        {len(self.failed)} calls of L failed; the last, on edge {edge[0]} -> "
            f"{edge[1]}: {outcome.replace('_', ' ')} ({why})"
        )


def _count(n: int, one: str, many: str) -> str:
    return f"{n} {one if n == 1 else many}"


def summary(result: PlanResult, scene_name: str, why: str = "", executable: bool = False) -> str:
    """The run in a few lines; an executable-mode run reports its pushes, not subgoals (it
    has none)."""
    c = result.counters
    cost = (
        f"total {result.cost.total:.3f} = robot path {result.cost.robot_length:.3f}"
        f" + work {result.cost.work:.3f}"
        if result.status == "success"
        else "-"
    )
    lines = [
        f"scene      {scene_name}",
        f"status     {result.status}",
        *([why] if why and result.status != "success" else []),
        f"cost       {cost}",
        (
            f"pushes     {_count(c['pushes'], 'push', 'pushes')}, "
            f"{_count(c['pulls'], 'pull', 'pulls')}, after "
            f"{_count(c['clear_tasks'], 'subtask', 'subtasks')}"
            if executable
            else f"subgoals   {len(result.subgoals)} on the chain: "
            f"{' '.join(map(str, result.subgoals))}"
        ),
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


#: the built-in defaults the help quotes
_D = PlanParams()


def plan_cmd(
    scene: Annotated[
        Path,
        typer.Argument(help="Scene file (movplan.scene/1 JSON, or a namosim .svg scenario)."),
    ],
    seed: Annotated[
        int | None,
        typer.Option(
            help=f"Seed of the run's random generator (default: the scene's, else {_D.seed})."
        ),
    ] = None,
    cell_size: Annotated[
        float | None,
        typer.Option(help=f"Side of the grid cells (default: the scene's, else {_D.cell_size})."),
    ] = None,
    samples_per_cell: Annotated[
        int | None,
        typer.Option(
            help=f"Random samples per cell for its subgoal "
            f"(default: the scene's, else {_D.samples_per_cell})."
        ),
    ] = None,
    max_local_calls: Annotated[
        int | None,
        typer.Option(
            help=f"Budget: calls of the local planner "
            f"(default: the scene's, else {_D.max_local_calls})."
        ),
    ] = None,
    step: Annotated[
        float | None,
        typer.Option(help=f"slide's step length (default: the scene's, else {_D.step})."),
    ] = None,
    contact_tolerance: Annotated[
        float | None,
        typer.Option(
            help=f"Largest penetration allowed in contact "
            f"(default: the scene's, else {_D.contact_tolerance})."
        ),
    ] = None,
    shove_step: Annotated[
        float | None,
        typer.Option(
            help=f"shove_aside's step length (default: the scene's, else {_D.shove_step})."
        ),
    ] = None,
    shove_headings: Annotated[
        int | None,
        typer.Option(
            help=f"shove_aside headings per step (1: the paper's gradient) "
            f"(default: the scene's, else {_D.shove_headings})."
        ),
    ] = None,
    mode: Annotated[
        str | None,
        typer.Option(
            help="chen-hwang: the paper's planner; executable: a task level whose pushes "
            "the robot drives (docs/executable-mode.md). (default: the scene's, else "
            "chen-hwang)",
        ),
    ] = None,
    global_planner: Annotated[
        str | None,
        typer.Option(
            "--global",
            help="Global planner: grid (Section 3.1) or voronoi (3.3). "
            "(default: the scene's, else grid)",
        ),
    ] = None,
    param: Annotated[
        list[str] | None,
        typer.Option(
            "--param",
            "-p",
            help="Any planner parameter as NAME=VALUE (repeatable; see docs/parameters.md). "
            "The flags above win over it.",
        ),
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="Record the run to this MCAP file.")
    ] = None,
    foxglove: Annotated[
        bool,
        typer.Option(
            help="Write Foxglove's view of the run into --out beside the record "
            "(foxglove.SceneUpdate and foxglove.Log topics; docs/foxglove.md)."
        ),
    ] = True,
    rrd: Annotated[Path | None, typer.Option(help="Record a rerun .rrd file.")] = None,
    spawn: Annotated[bool, typer.Option(help="Stream to a new local rerun viewer.")] = False,
    connect: Annotated[
        str | None, typer.Option(help="Stream to a running rerun viewer at this gRPC URL.")
    ] = None,
    force: Annotated[bool, typer.Option(help="Overwrite existing log files.")] = False,
    max_memory: Annotated[
        float | None,
        typer.Option(
            help="Refuse a run needing more memory than this, in GiB (default: half "
            "of this machine's)."
        ),
    ] = None,
    json_out: Annotated[bool, typer.Option("--json", help="Print the result as JSON.")] = False,
) -> None:
    """Plan a path and print a summary. Exit 0 on success, 1 when no path was found, the
    budget ran out or the run was interrupted, 2 on bad input."""
    try:
        sc = load_scene(scene)
        given = dict(parse_param(t) for t in param or ())
        params = resolve_params(
            {**sc.planner, **given},
            seed=seed,
            cell_size=cell_size,
            samples_per_cell=samples_per_cell,
            max_local_calls=max_local_calls,
            step=step,
            contact_tolerance=contact_tolerance,
            shove_step=shove_step,
            shove_headings=shove_headings,
            global_planner=global_planner,
            mode=mode,
        )
    except SceneError as exc:
        first = exc.problems[0] if exc.problems else ""
        more = f" (and {len(exc.problems) - 1} more; see `movplan scene check`)"
        fail(f"{exc.source}: {first}" + (more if len(exc.problems) > 1 else ""))
        return
    except ParamsError as exc:
        fail(f"bad parameter {exc}")
        return
    if global_planner is not None and params.mode == EXECUTABLE_MODE:
        # the executable mode plans with its own task level: the flag would do nothing
        fail("--global chooses the paper mode's global planner; --mode executable has none")
    targets = rerun_targets(rrd, spawn, connect)
    if len(targets) > 1:
        fail("choose one rerun target: --rrd, --spawn or --connect")
    if out is not None and rrd is not None and out.resolve() == rrd.resolve():
        fail(f"--out and --rrd are the same file {out}: give each its own")
    if max_memory is not None and not (max_memory > 0 and math.isfinite(max_memory)):
        fail(f"--max-memory must be a number of GiB > 0, got {max_memory}")
    limit = None if max_memory is None else int(max_memory * 2**30)
    why = WhySink()
    if out is None and not targets:
        result = plan(sc, params, why, max_memory=limit)
    else:
        from recorder.record import record_plan

        result = record_plan(
            sc,
            params,
            out,
            targets[0] if targets else None,
            force=force,
            progress=sys.stderr.isatty(),
            observers=(why,),
            max_memory=limit,
            foxglove=foxglove,
        )
    if json_out:
        typer.echo(json.dumps(result_to_json(result), indent=2))
    else:
        typer.echo(
            summary(result, sc.name, why.reason(), executable=params.mode == EXECUTABLE_MODE)
        )
        wrote = [p for p in (out, rrd) if p is not None]
        if wrote:
            typer.echo("wrote      " + ", ".join(str(p) for p in wrote))
        if out is not None:
            typer.echo(
                f"next       movplan validate {out}; movplan render {out} -o run.svg; "
                f"movplan replay {out} --rrd view.rrd"
            )
    raise typer.Exit(0 if result.status == "success" else 1)


def result_to_json(result: PlanResult) -> dict[str, object]:
    return {
        "status": result.status,
        "plan": [motion_to_json(m) for m in result.motions],
        "final_offsets": {k: list(v) for k, v in result.final_offsets.items()},
        "cost": result.cost.to_dict(),
        "counters": result.counters.to_dict(),
        "subgoals": list(result.subgoals),
        "planning_time_s": result.planning_time_s,
    }
