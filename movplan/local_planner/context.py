"""What the calls of one local move share: parameters, sink, clock, the batching of
steps, and the motions made."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ..events import Sink
from ..geometry import (
    Array,
)
from ..params import PlanParams


@dataclass(frozen=True, slots=True)
class Runs:
    """How many steps slide and shove_aside check in one call: ``low`` at first, doubling
    while they all stand, up to ``high``. It only saves numpy calls: the steps taken are the
    ones single steps would take (``ONE_STEP_PER_CALL`` is the reference)."""

    low: int = 4
    high: int = 64


#: each step of slide and shove_aside checked in a call of its own: the plain loop the
#: batched runs are tested against (same events) and measured against (``movplan bench``)
ONE_STEP_PER_CALL = Runs(1, 1)


@dataclass(frozen=True, slots=True)
class Motion:
    """One piece of the executed plan: the robot along ``path`` (positions), or object ``id``
    along ``path`` (offsets from its scene position)."""

    kind: Literal["robot", "object"]
    path: tuple[tuple[float, float], ...]
    id: str | None = None
    weight: float = 0.0

    @property
    def length(self) -> float:
        # most paths are a few points long: plain floats beat building an array
        p = self.path
        return math.fsum(map(math.dist, p[:-1], p[1:]))


@dataclass
class Context:
    """What one local move shares across its calls: parameters, sink, clock and counters."""

    params: PlanParams
    sink: Sink
    capacity: float
    step: int = 0
    shove_calls: int = 0
    max_depth: int = 0
    motions: list[Motion] = field(default_factory=list)
    runs: Runs = Runs()

    def tick(self) -> int:
        self.step += 1
        return self.step


def as_points(points: Array | list[Array]) -> tuple[tuple[float, float], ...]:
    """Positions as the plain tuples events carry."""
    return tuple((x, y) for x, y in np.asarray(points, dtype=np.float64).tolist())


#: floating-point allowance on the contact tolerance (the checkers allow 1e-7)
ROUNDING = 1e-9
