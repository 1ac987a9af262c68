"""Errors of the recorder: one base class; each names the file it concerns."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from movplan.errors import MovplanError
from movplan.files import FileError


class RecorderError(MovplanError):
    """A log or stream could not be written."""


class WriterError(RecorderError, OSError):
    """Writing a log failed, or would overwrite one that exists."""


@contextmanager
def writer_errors() -> Iterator[None]:
    """The core's ``FileError`` as this package's ``WriterError`` (same one-line message)."""
    try:
        yield
    except FileError as exc:
        raise WriterError(str(exc)) from None
