"""The rerun sink: a planner run as a rerun recording, on a ``step`` timeline.

What it shows, under ``/world`` (y up as in the paper: the view's y is the world's -y):
the border; objects outlined and shaded by weight (immovable black, darker is heavier) and
moved by transforms as they are shoved; start and goal; the subgoals coloured by node cost f
(green cheap, red dear); the graph's edges, deleted ones in red; the current candidate
sequence; the swept rectangle W while shove_aside runs; the robot disk and its trail. Cost and
counters are time series under ``/stats``; stage events a text log under ``/log``.

The same drawing code serves the live sink and the replay of a log (``replay`` package).
"""

from __future__ import annotations

import uuid
from pathlib import Path
from typing import Any

import rerun as rr

from movplan.events import (
    Event,
    RunManifest,
)
from movplan.files import AtomicFile

from .errors import WriterError, writer_errors
from .rerun_drawer import RerunDrawer, blueprint


def recording_id(digest: str, seed: int) -> str:
    """The same scene and seed give the same recording id, so re-runs line up in the viewer."""
    return str(uuid.uuid5(uuid.NAMESPACE_URL, f"movplan:{digest}:{seed}"))


class RerunSink:
    """A planner sink drawing into rerun. ``target`` is ``("file", path)``,
    ``("spawn", None)``, ``("connect", url)`` or ``("memory", None)`` (for tests)."""

    def __init__(self, target: tuple[str, str | None], *, force: bool = False) -> None:
        self.kind, self.where = target
        self.force = force
        self.rec: rr.RecordingStream | None = None
        self.drawer: RerunDrawer | None = None
        self._out: AtomicFile | None = None
        self._memory: Any = None
        if self.kind == "file":
            with writer_errors():
                self._out = AtomicFile(Path(str(self.where)), force=force)

    def _open(self, rid: str) -> None:
        # a file has no one watching live: let the batcher gather more before it wakes
        batcher = (
            rr.ChunkBatcherConfig(flush_tick=10.0, flush_num_bytes=64 * 2**20)
            if self.kind == "file"
            else None
        )
        rec = rr.RecordingStream(
            "movplan", recording_id=rid, send_properties=False, batcher_config=batcher
        )
        rr.set_log_time_enabled(False, recording=rec)
        bp = blueprint()
        if self.kind == "file":
            assert self._out is not None
            rec.save(self._out.tmp, default_blueprint=bp)
        elif self.kind == "spawn":
            rec.spawn(default_blueprint=bp)
        elif self.kind == "connect":
            rec.connect_grpc(str(self.where), default_blueprint=bp)
        elif self.kind == "memory":
            self._memory = rec.memory_recording()
        else:
            raise WriterError(f"unknown rerun target {self.kind!r}")
        self.rec = rec
        self.drawer = RerunDrawer(rec, live=self.kind in ("spawn", "connect"))

    def emit(self, event: Event) -> None:
        if self.rec is None:
            if isinstance(event, RunManifest):
                self._open(recording_id(event.scene_digest, event.seed))
            else:
                self._open(str(uuid.uuid4()))
        assert self.drawer is not None
        self.drawer.draw(event)

    def close(self) -> None:
        if self.rec is None:
            return
        if self.drawer is not None:
            self.drawer.flush_series()
        # disconnecting flushes and writes the footer
        self.rec.disconnect()
        self.rec = None
        if self._out is not None:
            with writer_errors():
                self._out.commit()

    def abort(self) -> None:
        if self.rec is not None:
            self.rec.disconnect()
            self.rec = None
        if self._out is not None:
            self._out.discard()
