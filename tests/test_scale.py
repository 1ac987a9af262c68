"""The scale bench's arithmetic and its flags (its figures are benchmarks, not tests)."""

from __future__ import annotations

from typing import Any

from hypothesis import given
from hypothesis import strategies as st
from pytest import MonkeyPatch

from movplan.scale import fit

from .conftest import movplan


@given(st.floats(-2.0, 3.0), st.floats(0.1, 100.0))
def test_the_fit_recovers_a_power_law(exponent: float, c: float) -> None:
    xs = [10.0, 100.0, 1000.0, 5000.0]
    assert abs(fit(xs, [c * x**exponent for x in xs]) - exponent) < 1e-9


def test_bench_scale_refuses_an_unknown_planner() -> None:
    r = movplan("bench", "--scale", "--planner", "astar")
    assert r.returncode == 2 and "--planner" in r.stderr and "Traceback" not in r.stderr


def test_both_planners_run_side_by_side_on_each_point(monkeypatch: MonkeyPatch) -> None:
    """``--planner both``: each point planned by the grid and the Voronoi planner in turn,
    the first of the two alternating, one row each with the Voronoi planner's time over the
    grid's, and each planner's own fit and targets (a planner faked by its time: the bench's
    arithmetic and layout, not its figures)."""
    import movplan.scale as scale

    calls: list[str] = []

    def fake(call: str) -> dict[str, Any]:
        calls.append(call)
        if call == "s._baseline()":
            return {"peak_rss": 50 * 2**20}
        size, crates = (float(v) for v in call[len("s.point(") :].split(",")[:2])
        cells = int(size * size)
        voronoi = "'voronoi'" in call
        return {
            "size": size,
            "crates": int(crates),
            "objects": int(crates) + 6,
            "cells": cells,
            "status": "success",
            "load_s": 0.1,
            "time_s": cells / 1000 * (3.0 if voronoi else 1.0),
            "peak_rss": (60 + cells // 100) * 2**20,
        }

    monkeypatch.setattr(scale, "_fresh", fake)
    lines: list[str] = []
    points = scale.run_scale(1, True, "both", echo=lines.append)
    series = scale.QUICK_SERIES
    assert [(p["size"], p["planner"]) for p in points] == [
        (s, pl) for s, _ in series for pl in ("grid", "voronoi")
    ]
    firsts = [c for c in calls[1::2]]
    assert ["'grid'" in c for c in firsts] == [i % 2 == 0 for i in range(len(series))]
    rows = [line for line in lines if line.strip().split()[:1] in ([f"{s:.0f}"] for s, _ in series)]
    assert len(rows) == len(series) and all(r.endswith("3.00") for r in rows)
    for pl in ("grid", "voronoi"):
        fitted = [line for line in lines if line.strip().startswith(f"{pl}: fitted")]
        assert len(fitted) == 1 and "cells^1.00" in fitted[0]
