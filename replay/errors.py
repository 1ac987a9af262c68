"""Errors of the replay package: one base class; reading errors carry the byte offset."""

from __future__ import annotations

from movplan.errors import MovplanError


class ReplayError(MovplanError):
    """Base class of the replay package's errors."""


class ReaderError(ReplayError, ValueError):
    """A log that cannot be read: damaged, foreign, or of a format this reader does not know.

    ``offset`` is the byte offset of the damage when known; ``foreign`` marks a file that is
    not damaged but not ours (another tool's MCAP, a newer format), which recovery cannot help.
    """

    def __init__(
        self, source: str, reason: str, offset: int | None, *, foreign: bool = False
    ) -> None:
        self.source = source
        self.reason = reason
        self.offset = offset
        self.foreign = foreign
        where = f" at byte {offset}" if offset is not None else ""
        super().__init__(f"{source}: {reason}{where}")
