"""The rerun sink: a planner run as a rerun recording, on a ``step`` timeline.

What it shows, under ``/world``, in the scene's own coordinates (hovering shows the scene's
numbers; the one transform of ``/world`` mirrors y so the view is y up, as in the paper):
the border; objects outlined and shaded by weight (immovable black, darker is heavier) and
moved by transforms as they are shoved; start and goal; the subgoals coloured by node cost f
(green cheap, red dear); the graph's edges, deleted ones in red; the current candidate
sequence; the swept rectangle W while shove_aside runs; the robot disk and its whole trail so
far. Lengths (robot path, work) and counters are two time series, ``/stats/lengths`` and
``/stats/counts``; stage events a text log under ``/log``.

The same drawing code serves the live sink and the replay of a log (``replay`` package).
"""

from __future__ import annotations

import os
import socket
import sys
import time
import uuid
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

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


DEFAULT_PORT = 9876
# how long a spawned viewer may take to listen before the run is refused
SPAWN_WAIT_S = 20.0


def viewer_address(url: str) -> tuple[str, int]:
    """Host and port of a rerun gRPC URL (``rerun+http://127.0.0.1:9876/proxy``), or a
    ``WriterError`` saying what is wrong with it."""
    parts = urlsplit(url)
    if parts.scheme not in ("rerun", "rerun+http", "rerun+https", "http", "https"):
        raise WriterError(
            f"--connect {url!r}: not a rerun gRPC URL "
            "(expected e.g. rerun+http://127.0.0.1:9876/proxy)"
        )
    try:
        port = parts.port or DEFAULT_PORT
    except ValueError:
        raise WriterError(f"--connect {url!r}: the port is not a number in 0..65535") from None
    if not parts.hostname:
        raise WriterError(f"--connect {url!r}: no host")
    return parts.hostname, port


def listening(host: str, port: int, timeout: float = 2.0) -> bool:
    """Whether something accepts TCP connections at ``host:port``."""
    try:
        with socket.create_connection((host, port), timeout=timeout):
            return True
    except OSError:
        return False


def has_display() -> bool:
    """Whether a local viewer window could open (always on macOS and Windows)."""
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class RerunSink:
    """A planner sink drawing into rerun. ``target`` is ``("file", path)``,
    ``("spawn", None)``, ``("connect", url)`` or ``("memory", None)`` (for tests).

    Where the data could not arrive the sink refuses before the run, not after: a viewer that
    is not listening, a malformed URL, ``spawn`` without a display. A file is written by this
    process from rerun's in-memory stream (not by rerun's own file sink, which reports a full
    disk only in its log and leaves a truncated file), so a write error is a ``WriterError``
    and nothing is put at the name.
    """

    def __init__(self, target: tuple[str, str | None], *, force: bool = False) -> None:
        self.kind, self.where = target
        self.force = force
        self.rec: rr.RecordingStream | None = None
        self.drawer: RerunDrawer | None = None
        self._out: AtomicFile | None = None
        self._memory: Any = None
        self._stream: Any = None
        if self.kind == "file":
            with writer_errors():
                self._out = AtomicFile(Path(str(self.where)), force=force)
        elif self.kind == "connect":
            host, port = viewer_address(str(self.where))
            if not listening(host, port):
                raise WriterError(
                    f"--connect {self.where}: no rerun viewer is listening at {host}:{port} "
                    "(start one with `rerun`, or write a file with --rrd)"
                )
        elif self.kind == "spawn" and not has_display():
            raise WriterError(
                "--spawn: no display (DISPLAY and WAYLAND_DISPLAY are unset), so no viewer "
                "could show the run; write a file with --rrd FILE instead"
            )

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
            self._stream = rr.binary_stream(recording=rec)
            rec.send_blueprint(bp)
        elif self.kind == "spawn":
            rec.spawn(default_blueprint=bp)
            deadline = time.monotonic() + SPAWN_WAIT_S
            while not listening("127.0.0.1", DEFAULT_PORT, timeout=0.5):
                if time.monotonic() > deadline:
                    rec.disconnect()
                    raise WriterError(
                        f"--spawn: the rerun viewer did not start within {SPAWN_WAIT_S:.0f} s; "
                        "write a file with --rrd FILE instead"
                    )
                time.sleep(0.2)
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
        data = None
        if self._stream is not None:
            # one read holds the whole recording with its footer; reads taken part way are
            # separate recordings that concatenated do not verify
            data = self._stream.read(flush=True) or b""
        self.rec.disconnect()
        self.rec = None
        if self._out is not None:
            with writer_errors():
                self._out.write(data or b"")
                self._out.commit()

    def abort(self) -> None:
        if self.rec is not None:
            self.rec.disconnect()
            self.rec = None
        if self._out is not None:
            self._out.discard()
