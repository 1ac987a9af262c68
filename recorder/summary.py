"""The suite summary ``movplan.suite/1``: ``summary.json`` (the contract) and ``summary.csv``
(for spreadsheets), written by ``suite`` and read by ``diff``."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

from movplan.files import write_atomic

from .errors import RecorderError

SUITE_FORMAT = "movplan.suite/1"


def load_summary(folder: Path) -> dict[tuple[str, int], dict[str, Any]]:
    path = folder / "summary.json"
    try:
        doc = json.loads(path.read_text())
    except OSError as exc:
        raise RecorderError(f"{path}: cannot read: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise RecorderError(f"{path}: not valid JSON at line {exc.lineno}: {exc.msg}") from None
    if not isinstance(doc, dict) or doc.get("format") != SUITE_FORMAT:
        raise RecorderError(f"{path}: not a movplan suite summary (format movplan.suite/1)")
    try:
        return {(r["scene"], int(r["seed"])): r for r in doc["runs"]}
    except (KeyError, TypeError, ValueError) as exc:
        raise RecorderError(f"{path}: runs[]: missing or bad field {exc}") from None


def write_summary(folder: Path, rows: list[dict[str, Any]], complete: bool) -> None:
    """``summary.json`` and ``summary.csv``, each written whole and then renamed."""
    doc = {"format": SUITE_FORMAT, "complete": complete, "runs": rows}
    write_atomic(folder / "summary.json", json.dumps(doc, indent=2) + "\n", force=True)
    cols = [
        "scene",
        "seed",
        "status",
        "cost_total",
        "cost_robot_length",
        "cost_work",
        "lower_bound",
        "cost_over_bound",
        "time_s",
        "log",
    ]
    counters = sorted({k for r in rows for k in r.get("counters", {})})
    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(cols + counters)
    for r in rows:
        w.writerow(
            [r.get(c, "") for c in cols] + [r.get("counters", {}).get(k, "") for k in counters]
        )
    write_atomic(folder / "summary.csv", buf.getvalue(), force=True)
