"""Helpers for users' own tests: compare runs the way movplan's tests do."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from .events import Event


def without_wall_clock(event: Event) -> Event:
    """The event with its wall-clock fields zeroed: what two identical runs share."""
    fields = getattr(type(event), "wall_clock_fields", ())
    if not fields:
        return event
    zeroed: dict[str, Any] = dict.fromkeys(fields, 0.0)
    return dataclasses.replace(event, **zeroed)


def first_difference(a: Sequence[Event], b: Sequence[Event]) -> str | None:
    """Where two event streams first differ (wall clock aside), or ``None``."""
    for i, (x, y) in enumerate(zip(a, b, strict=False)):
        x, y = without_wall_clock(x), without_wall_clock(y)
        if type(x) is not type(y):
            return f"event {i}: {type(x).__name__} vs {type(y).__name__}"
        if x != y:
            for f in dataclasses.fields(x):
                vx, vy = getattr(x, f.name), getattr(y, f.name)
                if vx != vy:
                    return f"event {i} ({type(x).__name__}).{f.name}: {vx!r} vs {vy!r}"
    if len(a) != len(b):
        return f"lengths differ: {len(a)} vs {len(b)} events"
    return None


def assert_runs_equal(a: Sequence[Event], b: Sequence[Event]) -> None:
    """Fail with the first divergence unless the two event streams are the same run."""
    diff = first_difference(a, b)
    if diff is not None:
        raise AssertionError(diff)
