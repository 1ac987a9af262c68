"""``movplan export foxglove``: a run's log as a view Foxglove draws, from the log alone.

The view (``recorder.foxglove_view``) in a file of its own: for a log written without it
(``plan --no-foxglove``, a suite's logs, logs of earlier versions). Its clock is the view's
(2000-01-01 plus 10 ms a step) whatever the log's own.
"""

from __future__ import annotations

from pathlib import Path
from typing import IO

from movplan.events import SceneLoaded
from movplan.files import AtomicFile
from movplan.log_format import log_time
from recorder.foxglove_view import ViewWriter

from .errors import ReplayError
from .reader import Log

PROFILE = "movplan-foxglove-view"


def export_foxglove(log: Log, out: Path, *, force: bool = False) -> int:
    """Write the Foxglove view of ``log`` to ``out`` (whole or not at all); returns the
    number of messages written."""
    from mcap.writer import CompressionType, Writer

    if not any(isinstance(m.event, SceneLoaded) for m in log.messages):
        raise ReplayError(f"{log.source}: no /scene message: nothing to draw")
    target = AtomicFile(out, force=force)
    try:
        f: IO[bytes] = target.open("wb")
        w = Writer(f, compression=CompressionType.ZSTD)
        w.start(profile=PROFILE, library="movplan export foxglove")
        view = ViewWriter(w)
        for m in log.messages:
            view.emit(m.event, log_time(m.event.step))
        w.finish()  # type: ignore[no-untyped-call]
        target.commit()
    except BaseException:
        target.discard()
        raise
    return view.sequence
