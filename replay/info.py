"""``movplan info``: what a log holds, at a glance."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

from movplan.errors import MovplanError
from movplan.events import RunResult

from .reader import Log, read_log
from .validate import remote_pushes, validate


def summarize(log: Log) -> dict[str, Any]:
    manifest = log.manifest
    result = log.messages[-1].event if log.messages else None
    counts = Counter(m.topic for m in log.messages)
    steps = [m.event.step for m in log.messages]
    out: dict[str, Any] = {
        "source": log.source,
        "library": log.library,
        "partial": log.partial,
        "messages": len(log.messages),
        "topics": dict(sorted(counts.items())),
        "span_steps": [min(steps), max(steps)] if steps else None,
    }
    if manifest is not None:
        out["manifest"] = {
            "log_format": manifest.log_format,
            "movplan_version": manifest.movplan_version,
            "scene": manifest.scene_name,
            "scene_digest": manifest.scene_digest,
            "seed": manifest.seed,
            "params": manifest.params,
            "libraries": manifest.libraries,
        }
    if isinstance(result, RunResult):
        out["status"] = result.status
        out["cost"] = result.cost
        out["counters"] = result.counters
        out["planning_time_s"] = result.planning_time_s
    else:
        out["status"] = None
    if log.damage:
        out["damage"] = log.damage
    remote = remote_pushes(log)
    out["remote_pushes"] = None if remote is None else len(remote)
    return out


def format_summary(info: dict[str, Any]) -> str:
    partial = f"  (PARTIAL: {info.get('damage', '')})" if info["partial"] else ""
    lines = [f"log        {info['source']}{partial}"]
    m = info.get("manifest")
    if m:
        lines += [
            f"format     {m['log_format']} written by movplan {m['movplan_version']}",
            f"scene      {m['scene']} ({m['scene_digest'][:23]}...)",
            f"seed       {m['seed']}",
        ]
    if info.get("status"):
        c = info["cost"]
        lines += [
            f"status     {info['status']}",
            f"cost       total {c['total']:.3f} = robot path {c['robot_length']:.3f}"
            f" + work {c['work']:.3f}",
            "counters   " + ", ".join(f"{k}={v}" for k, v in info["counters"].items()),
            f"time       {info['planning_time_s'] * 1000:.1f} ms planning",
        ]
        if info.get("remote_pushes"):
            lines.append(
                f"remote     {info['remote_pushes']} object motion(s) with nothing touching the "
                "object (the paper's W model; `validate` lists them)"
            )
    else:
        lines.append("status     (no result: the run did not finish)")
    span = info["span_steps"]
    lines.append(
        f"messages   {info['messages']} over steps {span[0]}..{span[1]}" if span else "messages   0"
    )
    width = max((len(t) for t in info["topics"]), default=0)
    lines += [f"  {t:<{width}}  {n:6d}" for t, n in info["topics"].items()]
    return "\n".join(lines)


def finished_row(log: Path, scene: str, seed: int) -> dict[str, Any] | None:
    """The suite row of a finished run whose log exists and validates, else None (run it
    again): what ``suite --resume`` keeps."""
    if not log.is_file():
        return None
    try:
        data = read_log(log)
        if not validate(data).ok:
            return None
    except MovplanError:
        return None
    res = data.messages[-1].event
    if not isinstance(res, RunResult):
        return None
    return {
        "scene": scene,
        "seed": seed,
        "status": res.status,
        "cost_total": res.cost["total"],
        "cost_robot_length": res.cost["robot_length"],
        "cost_work": res.cost["work"],
        "time_s": res.planning_time_s,
        "counters": dict(res.counters),
        "log": log.name,
    }
