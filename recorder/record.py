"""Run the planner with its recording sinks: files finished or discarded as one, Ctrl-C
ending the run cleanly with status ``interrupted``."""

from __future__ import annotations

import signal
import sys
import threading
from pathlib import Path
from types import FrameType
from typing import Any, Protocol

from movplan.events import Event, LocalMoveStarted, RunResult, Sink
from movplan.files import remove_stale_partials
from movplan.params import PlanParams
from movplan.planner import plan
from movplan.run import PlanResult
from movplan.scene import Scene

from .errors import WriterError
from .sinks import TeeSink


class Closable(Sink, Protocol):
    def close(self) -> Any: ...
    def abort(self) -> None: ...


class Progress:
    """A one-line progress display on stderr, for interactive terminals."""

    def __init__(self) -> None:
        self.calls = 0

    def emit(self, event: Event) -> None:
        if isinstance(event, LocalMoveStarted):
            self.calls += 1
            sys.stderr.write(f"\rplanning: {self.calls} local moves, step {event.step}   ")
            sys.stderr.flush()
        elif isinstance(event, RunResult):
            sys.stderr.write("\r" + " " * 60 + "\r")
            sys.stderr.flush()


def open_sinks(
    out: Path | None,
    rerun_target: tuple[str, str | None] | None,
    *,
    force: bool,
    foxglove: bool = True,
) -> list[Closable]:
    sinks: list[Closable] = []
    try:
        if out is not None:
            from .mcap_sink import McapSink

            sinks.append(McapSink(out, force=force, foxglove=foxglove))
        if rerun_target is not None:
            from .rerun_sink import RerunSink

            sinks.append(RerunSink(rerun_target, force=force))
    except BaseException:
        for s in sinks:
            s.abort()
        raise
    return sinks


def record_plan(
    scene: Scene,
    params: PlanParams,
    out: Path | None = None,
    rerun_target: tuple[str, str | None] | None = None,
    *,
    force: bool = False,
    progress: bool = False,
    observers: tuple[Sink, ...] = (),
    max_memory: int | None = None,
    foxglove: bool = True,
) -> PlanResult:
    """Plan into ``sinks`` (and ``observers``, which see every event but write nothing);
    close them all on any ending, abort them all on a crash.

    The first Ctrl-C (or SIGTERM, what a CI timeout sends) asks the planner to stop after
    the current local move (the logs then end with status ``interrupted`` and are
    finished); a second one aborts at once and discards the unfinished files. Stale
    ``.partial-PID`` files of processes gone from the output's folder are removed first.
    ``foxglove``: the log at ``out`` carries Foxglove's view of the run beside the record.
    """
    stop = threading.Event()

    def on_sigint(signum: int, frame: FrameType | None) -> None:
        if stop.is_set():
            raise KeyboardInterrupt
        stop.set()

    main = threading.current_thread() is threading.main_thread()
    # the handler goes in before any file exists, so no Ctrl-C can strand a partial file
    previous = signal.signal(signal.SIGINT, on_sigint) if main else None
    previous_term = signal.signal(signal.SIGTERM, on_sigint) if main else None
    for target in (
        out,
        Path(rerun_target[1])
        if rerun_target and rerun_target[0] == "file" and rerun_target[1]
        else None,
    ):
        if target is not None:
            remove_stale_partials(target.parent)
    sinks: list[Closable] = []
    try:
        sinks = open_sinks(out, rerun_target, force=force, foxglove=foxglove)
        fan: list[Sink] = [*sinks, *observers]
        if progress:
            fan.append(Progress())
        result = plan(scene, params, TeeSink(fan), cancel=stop.is_set, max_memory=max_memory)
    except BaseException:
        for s in sinks:
            s.abort()
        raise
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
            signal.signal(signal.SIGTERM, previous_term)
    errors = []
    for s in sinks:
        try:
            s.close()
        except WriterError as exc:
            errors.append(exc)
    if errors:
        raise errors[0]
    return result
