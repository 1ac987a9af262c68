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
from recorder.foxglove_view import EPOCH, LOG_TOPIC, SCENE_TOPIC, STEP_NS, View, view_schemas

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
    n = 0
    try:
        f: IO[bytes] = target.open("wb")
        w = Writer(f, compression=CompressionType.ZSTD)
        w.start(profile=PROFILE, library="movplan export foxglove")
        channels = {
            topic: w.register_channel(
                topic=topic,
                message_encoding="protobuf",
                schema_id=w.register_schema(name=name, encoding="protobuf", data=data),
            )
            for topic, (name, data) in view_schemas((SCENE_TOPIC, LOG_TOPIC)).items()
        }
        view = View()
        for m in log.messages:
            for topic, msg in view.draw(m.event):
                t = EPOCH + m.event.step * STEP_NS
                w.add_message(
                    channels[topic],
                    log_time=t,
                    publish_time=t,
                    data=msg.SerializeToString(),
                    sequence=n,
                )
                n += 1
        w.finish()  # type: ignore[no-untyped-call]
        target.commit()
    except BaseException:
        target.discard()
        raise
    return n
