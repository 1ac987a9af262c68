"""Sinks beyond the core's Null and Memory sinks: fan-out to several at once."""

from __future__ import annotations

from collections.abc import Sequence

from movplan.events import Event, Sink


class TeeSink:
    """Sends every event to each of ``sinks`` in turn."""

    def __init__(self, sinks: Sequence[Sink]) -> None:
        self.sinks = list(sinks)

    def emit(self, event: Event) -> None:
        for s in self.sinks:
            s.emit(event)
