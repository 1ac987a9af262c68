"""What validation reports: violations, each naming the sequence number of its event."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field


@dataclass(frozen=True, slots=True)
class Violation:
    seq: int
    message: str

    def __str__(self) -> str:
        return f"seq {self.seq}: {self.message}"


@dataclass
class Report:
    violations: list[Violation]
    partial: bool
    messages: int
    #: what does not make the log invalid but a user should know (remote pushes)
    warnings: list[Violation] = field(default_factory=list)
    #: the contact tolerance the motions were held to, and where it came from
    tolerance: float | None = None
    tolerance_source: str = "the log"

    @property
    def remote_pushes(self) -> list[Violation]:
        return [w for w in self.warnings if w.message.startswith("remote push")]

    @property
    def ok(self) -> bool:
        return not self.violations and not self.partial


class Checker:
    def __init__(self) -> None:
        self.violations: list[Violation] = []
        self.current = 0

    def add(self, seq: int, message: str) -> None:
        self.violations.append(Violation(seq, message))


def close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)


def same(a: Sequence[float], b: Sequence[float]) -> bool:
    return abs(a[0] - b[0]) <= 1e-9 and abs(a[1] - b[1]) <= 1e-9
