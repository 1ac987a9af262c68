"""Errors of the recorder: one base class; each names the file it concerns."""

from __future__ import annotations

from movplan.errors import MovplanError


class RecorderError(MovplanError):
    """A log or stream could not be written."""


class WriterError(RecorderError, OSError):
    """Writing a log failed, or would overwrite one that exists."""
