"""``movplan replay``: the rerun view of a run, built from its log alone."""

from __future__ import annotations

from recorder.rerun_sink import RerunSink

from .reader import Log


def replay_to_rerun(
    log: Log, target: tuple[str, str | None], *, until: int | None = None, force: bool = False
) -> int:
    """Draw the log's events (up to sequence ``until``) with the live sink's drawing code:
    the same content the live view shows. Returns how many events were drawn."""
    sink = RerunSink(target, force=force)
    n = 0
    try:
        for m in log.messages:
            if until is not None and m.sequence > until:
                break
            sink.emit(m.event)
            n += 1
    except BaseException:
        sink.abort()
        raise
    sink.close()
    return n
