"""Errors of the planner core: one base class, each carrying the offending field."""

from __future__ import annotations


class MovplanError(Exception):
    """Base class of every error this package raises on purpose."""


class SceneError(MovplanError, ValueError):
    """A scene file or structure that does not satisfy ``movplan.scene/1``.

    ``problems`` holds every problem found, each prefixed by its JSON path, so a user fixes a
    file in one pass instead of one error at a time.
    """

    def __init__(self, source: str, problems: list[str]) -> None:
        self.source = source
        self.problems = list(problems)
        head = f"{source}: {len(self.problems)} problem(s)"
        super().__init__(head + "".join(f"\n  {p}" for p in self.problems))


class ParamsError(MovplanError, ValueError):
    """A planner parameter out of range; ``field`` names it."""

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        super().__init__(f"{field}: {message}")


class ResourceError(MovplanError, MemoryError):
    """A run that would need more memory than it is allowed; says how much and the limit."""
