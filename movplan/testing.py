"""Helpers for users' own tests: compare runs the way movplan's tests do."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from . import compare
from .events import Event


def without_wall_clock(event: Event) -> Event:
    """The event with its wall-clock fields zeroed: what two identical runs share."""
    fields = getattr(type(event), "wall_clock_fields", ())
    if not fields:
        return event
    zeroed: dict[str, Any] = dict.fromkeys(fields, 0.0)
    return dataclasses.replace(event, **zeroed)


def same_values(x: Any, y: Any, rel_tol: float = 0.0, abs_tol: float = 0.0) -> bool:
    """Equal, looking into dataclasses, tuples, lists and dicts, numbers within
    ``rel_tol``/``abs_tol`` (``movplan.compare``)."""
    return compare.first_difference(x, y, rtol=rel_tol, atol=abs_tol) is None


def first_difference(
    a: Sequence[Event], b: Sequence[Event], rel_tol: float = 0.0, abs_tol: float = 0.0
) -> str | None:
    """Where two event streams first differ (wall clock aside), or ``None``; numbers may
    differ within ``rel_tol``/``abs_tol`` (``math.isclose``), exactly by default."""
    for i, (x, y) in enumerate(zip(a, b, strict=False)):
        x, y = without_wall_clock(x), without_wall_clock(y)
        if type(x) is not type(y):
            return f"event {i}: {type(x).__name__} vs {type(y).__name__}"
        if x != y:
            for f in dataclasses.fields(x):
                vx, vy = getattr(x, f.name), getattr(y, f.name)
                if not same_values(vx, vy, rel_tol, abs_tol):
                    return f"event {i} ({type(x).__name__}).{f.name}: {vx!r} vs {vy!r}"
    if len(a) != len(b):
        return f"lengths differ: {len(a)} vs {len(b)} events"
    return None


def assert_runs_equal(
    a: Sequence[Event], b: Sequence[Event], rel_tol: float = 0.0, abs_tol: float = 0.0
) -> None:
    """Fail with the first divergence unless the two event streams are the same run."""
    diff = first_difference(a, b, rel_tol, abs_tol)
    if diff is not None:
        raise AssertionError(diff)
