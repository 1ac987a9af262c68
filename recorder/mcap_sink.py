"""The MCAP sink: one topic per event type, JSON messages with a JSON Schema per topic.

The log format (``movplan.log/1``, see :data:`movplan.events.LOG_FORMAT`):

- profile ``movplan``; a metadata record ``movplan`` with ``log_format``;
- one channel per event type, topic ``Event.topic``, message encoding ``json``, schema
  ``movplan.<Event>`` (encoding ``jsonschema``);
- ``sequence`` counts the record's messages from 0 with no gaps; ``log_time`` and
  ``publish_time`` are the event's logical step on the log's clock (2000-01-01 plus 10 ms a
  step, ``movplan.log_format.log_time``), never the wall clock, so identical runs give
  identical files except for the wall-clock fields (``/result`` ``planning_time_s``);
- ``/run/manifest`` is the first message, ``/scene`` the second, ``/result`` the last;
- unless ``foxglove=False``, Foxglove's view of the run (``recorder.foxglove_view``) on
  ``/foxglove/...`` topics beside the record, on the same clock, with its own sequence.

Format history: ``movplan.log_format``.

The file is written under a temporary name beside the target and renamed only by
:meth:`McapSink.close`: a run that dies never leaves a file that looks complete.
"""

from __future__ import annotations

from pathlib import Path
from types import TracebackType

import mcap
from mcap.writer import CompressionType, Writer

from movplan.codec import encode, schema_bytes
from movplan.events import Event
from movplan.files import AtomicFile
from movplan.log_format import (
    LOG_FORMAT,
    MESSAGE_ENCODING,
    METADATA,
    PROFILE,
    SCHEMA_ENCODING,
    SCHEMA_PREFIX,
    log_time,
)
from movplan.version import __version__

from .errors import WriterError, writer_errors
from .foxglove_view import ViewWriter


def _mcap_version() -> str:
    return getattr(mcap, "__version__", "unknown")


class McapSink:
    """Write events to an MCAP file; a context manager that finishes or discards it."""

    def __init__(
        self,
        path: str | Path,
        *,
        force: bool = False,
        compression: str = "zstd",
        chunk_size: int = 1 << 14,
        foxglove: bool = True,
    ) -> None:
        self.path = Path(path)
        with writer_errors():
            self._out = AtomicFile(self.path, force=force)
            self._file = self._out.open("wb")
        kind = {
            "zstd": CompressionType.ZSTD,
            "lz4": CompressionType.LZ4,
            "none": CompressionType.NONE,
        }
        # data-section CRCs too, so that a flipped byte anywhere in the file is detected
        self._writer = Writer(
            self._file,
            compression=kind[compression],
            chunk_size=chunk_size,
            enable_crcs=True,
            enable_data_crcs=True,
        )
        self._writer.start(
            profile=PROFILE, library=f"movplan {__version__}; mcap {_mcap_version()}"
        )
        self._writer.add_metadata(METADATA, {"log_format": LOG_FORMAT})
        self._channels: dict[str, int] = {}
        self.sequence = 0
        self.closed = False
        self._view = ViewWriter(self._writer) if foxglove else None

    def _channel(self, event: Event) -> int:
        name = type(event).__name__
        ch = self._channels.get(name)
        if ch is None:
            sid = self._writer.register_schema(
                name=SCHEMA_PREFIX + name, encoding=SCHEMA_ENCODING, data=schema_bytes(name)
            )
            ch = self._writer.register_channel(
                topic=event.topic, message_encoding=MESSAGE_ENCODING, schema_id=sid
            )
            self._channels[name] = ch
        return ch

    def emit(self, event: Event) -> None:
        t = log_time(event.step)
        try:
            self._writer.add_message(
                self._channel(event),
                log_time=t,
                data=encode(event),
                publish_time=t,
                sequence=self.sequence,
            )
            if self._view is not None:
                self._view.emit(event, t)
        except OSError as exc:
            # a full disk mid-run: the file is dropped, never left looking complete
            self.abort()
            raise WriterError(f"{self.path}: cannot write: {exc.strerror or exc}") from None
        self.sequence += 1

    def close(self) -> Path:
        """Finish the file and move it to its name; return that name."""
        if self.closed:
            return self.path
        self.closed = True
        try:
            self._writer.finish()  # type: ignore[no-untyped-call]
        except OSError as exc:
            self._out.discard()
            raise WriterError(f"{self.path}: cannot write: {exc.strerror or exc}") from None
        with writer_errors():
            return self._out.commit()

    def abort(self) -> None:
        """Discard the unfinished file."""
        if self.closed:
            return
        self.closed = True
        self._out.discard()

    def __enter__(self) -> McapSink:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()
