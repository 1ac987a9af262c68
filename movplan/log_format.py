"""The log format ``movplan.log/1``: its constants and its frozen schemas, in one place.

History (``CHANGELOG.md`` says more):

- ``movplan.log/1`` r0 (0.1.0): the first release.
- ``movplan.log/1`` r1: the schemas of ``DijkstraRun.kind``, ``LocalMoveAttempt.outcome`` and
  ``ShoveAsideCall.outcome`` gain their closed sets (``enum``); the messages are unchanged,
  and r0 logs stay valid (a reader accepts every revision's schemas).
- ``movplan.log/1`` r2: the executable mode's four event types (``TaskRoute``,
  ``ClearTask``, ``PushMade``, ``RobotMoved``, on topics ``/task/*`` and ``/push/*``), and
  the scene's ``planner`` block (inside ``SceneLoaded``'s schema) gains ``mode``. A
  paper-mode run writes the messages r1 wrote (its manifest has no ``mode``); r0 and r1
  logs stay valid.
- ``movplan.log/1`` r3: ``log_time`` is ``CLOCK_EPOCH_NS + step x CLOCK_NS_PER_STEP``
  (2000-01-01 plus 10 ms a step, still the logical step: no wall clock), so that a viewer's
  clock reads sensibly; a log may carry Foxglove's view topics (``/foxglove/...``, protobuf)
  beside the record, which readers of the record skip by name. Earlier logs (``log_time``
  the step in milliseconds since 1970) stay valid: a log's first message says which clock
  it keeps.
- ``movplan.log/1`` r4: the executable mode's pulls: ``PullMade`` (topic ``/push/pull``) and
  the robot's motion ``purpose`` gains ``pull``; the run's counters gain ``pulls`` (absent
  from earlier logs: none made), and its manifest ``manipulation`` (absent from an earlier
  executable-mode manifest: ``push``). Earlier logs stay valid
  (``revisions/RobotMoved.r3.schema.json``).
- ``movplan.log/1`` r5: the Voronoi planner's ``voronoi_candidates`` (default ``distinct``):
  ``VoronoiEdgesDeleted`` (topic ``/voronoi/edges_deleted``), the counter
  ``diagram_edges_deleted``, and the scene's ``planner`` block gains the knob
  (``revisions/SceneLoaded.r4.schema.json``). A Voronoi manifest records the knob; one
  without it (r0-r4) tested Yen's k shortest paths and reads back as ``k-shortest``. Grid and
  executable-mode runs write the messages r4 wrote.
- ``movplan.log/1`` r6: the executable mode's proof, before its search, that one object closes
  the way wherever it can be pushed: ``ObjectConfined`` (topic ``/task/confined``), then the
  ``no_path`` result with no task state. Runs without such a proof write the messages r5
  wrote.
- ``movplan.log/1`` r7: where a movable stands at every offset it can reach, the executable
  mode's routes keep out: ``AlwaysCovered`` (topic ``/task/always_covered``), one per such
  movable, before the first task state. Runs of scenes without such areas write the
  messages r6 wrote; a log without them is valid (an earlier revision's).

The schemas a log carries are generated from the event annotations (``movplan.codec``) and
must equal the files checked in under ``movplan/schemas/log-1/``: a test holds the two equal,
so a change of the events cannot change the format unnoticed. A new revision adds its files
and keeps the old ones under ``revisions/``; a change that makes old logs unreadable is a new
format, ``movplan.log/2``.
"""

from __future__ import annotations

from functools import cache
from importlib import resources

#: version of the event vocabulary and of the log format built on it
LOG_FORMAT = "movplan.log/1"
#: MCAP header profile of every movplan log
PROFILE = "movplan"
#: name of the metadata record that carries ``log_format``
METADATA = "movplan"
#: each topic's schema is named ``movplan.<Event>``
SCHEMA_PREFIX = "movplan."
SCHEMA_ENCODING = "jsonschema"
MESSAGE_ENCODING = "json"
#: ``log_time`` of r0-r2: the event's logical step in milliseconds since 1970
NS_PER_STEP = 1_000_000
#: ``log_time`` from r3: the logical step on a clock from 2000-01-01T00:00:00Z, 10 ms a step
#: (a run of 3,000 steps plays in 30 s at 1x); never the wall clock
CLOCK_EPOCH_NS = 946_684_800 * 10**9
CLOCK_NS_PER_STEP = 10_000_000
#: the topics of Foxglove's view of a run, beside the record, skipped by its readers
VIEW_PREFIX = "/foxglove/"


def log_time(step: int) -> int:
    """The ``log_time`` a log written now gives an event of ``step``."""
    return CLOCK_EPOCH_NS + step * CLOCK_NS_PER_STEP


def clock_of(first_step: int, first_log_time: int) -> tuple[int, int] | None:
    """The clock (epoch, ns a step) a log keeps, read off its first message: r3's, or the
    milliseconds of r0-r2; None if neither."""
    for epoch, per_step in ((CLOCK_EPOCH_NS, CLOCK_NS_PER_STEP), (0, NS_PER_STEP)):
        if first_log_time == epoch + first_step * per_step:
            return epoch, per_step
    return None


def _folder() -> resources.abc.Traversable:
    return resources.files("movplan").joinpath("schemas/log-1")


@cache
def frozen_schema(name: str) -> bytes:
    """The checked-in schema of event type ``name`` (the current revision)."""
    return _folder().joinpath(f"{name}.schema.json").read_bytes()


@cache
def known_schemas(name: str) -> frozenset[bytes]:
    """Every schema of event type ``name`` a ``movplan.log/1`` log may carry: the current
    one and those of earlier revisions."""
    out = {frozen_schema(name)}
    revisions = _folder().joinpath("revisions")
    for entry in revisions.iterdir():
        if entry.name.startswith(f"{name}.r") and entry.name.endswith(".schema.json"):
            out.add(entry.read_bytes())
    return frozenset(out)
