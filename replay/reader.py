"""Reading movplan logs: typed events out of an MCAP file, seekable or not, damage reported.

The reader trusts nothing: it checks the MCAP magic, the header's ``movplan`` profile, every
chunk CRC, the data-section CRC and the summary CRC (so a flipped byte anywhere is found),
that every schema is a ``movplan.<Event>`` it knows on the topic that event uses, and that
every message decodes strictly to its event type. Any failure is a :class:`ReaderError` that
names the byte offset; ``recover=True`` keeps the messages before the damage instead (and
reads past a damaged header or summary section, which carry no data of the run).
"""

from __future__ import annotations

import io
import struct
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import lz4.frame
import orjson
import zstandard
from mcap.data_stream import ReadDataStream
from mcap.records import Channel, Schema

from movplan.codec import CodecError, decode
from movplan.events import BY_NAME, Event, RunManifest
from movplan.log_format import LOG_FORMAT, PROFILE, SCHEMA_PREFIX, VIEW_PREFIX

from .errors import ReaderError

MAGIC = b"\x89MCAP0\r\n"
KNOWN_FORMATS = (LOG_FORMAT,)
#: no record of ours comes near this; a damaged length field must not ask for gigabytes
RECORD_SIZE_LIMIT = 256 * 2**20
#: a movplan log's JSON compresses 5 to 20 times; a chunk that claims more than this ratio
#: (and more than 1 MiB) is a decompression bomb, refused unopened
MAX_RATIO = 200


@dataclass(frozen=True, slots=True)
class LogMessage:
    """One message: its MCAP sequence, log time, topic, schema name, raw JSON and event."""

    sequence: int
    log_time: int
    topic: str
    schema: str
    data: bytes
    event: Event
    offset: int


@dataclass
class Log:
    """A log as read: its messages in file order, and whether damage cut it short."""

    source: str
    messages: list[LogMessage] = field(default_factory=list)
    partial: bool = False
    damage: str | None = None
    library: str = ""
    #: the JSON Schema each schema name carries in the file
    schemas: dict[str, bytes] = field(default_factory=dict)
    #: parts whose CRC field is zero, so MCAP's rule leaves them unchecked
    unchecked: list[str] = field(default_factory=list)

    def note_damage(self, what: str) -> None:
        self.partial = True
        self.damage = what if self.damage is None else f"{self.damage}; {what}"

    @property
    def events(self) -> list[Event]:
        return [m.event for m in self.messages]

    @property
    def manifest(self) -> RunManifest | None:
        ev = self.messages[0].event if self.messages else None
        return ev if isinstance(ev, RunManifest) else None


def _check_summary_crc(data: bytes, source: str, log: Log | None = None) -> None:
    """The footer's CRC covers the summary section; the stream reader does not check it."""
    if len(data) < 8 + 29 + 8:
        raise ReaderError(source, "file too short for an MCAP footer", len(data))
    if not data.endswith(MAGIC):
        raise ReaderError(source, "the closing MCAP magic is damaged", len(data) - 8)
    footer_at = len(data) - 8 - 29
    opcode, length = struct.unpack_from("<BQ", data, footer_at)
    if opcode != 0x02 or length != 20:
        raise ReaderError(source, "no MCAP footer where one must be", footer_at)
    summary_start, _offset_start, crc = struct.unpack_from("<QQI", data, footer_at + 9)
    if crc == 0:
        if log is not None:
            log.unchecked.append("the summary section")
        return
    begin = summary_start if summary_start else footer_at
    if begin > footer_at:
        raise ReaderError(source, "footer points past itself", footer_at)
    actual = zlib.crc32(data[begin : footer_at + 9 + 16])
    if actual != crc:
        raise ReaderError(source, "summary section fails its CRC", begin)


def read_log(src: str | Path | IO[bytes], *, recover: bool = False) -> Log:
    """Read a whole log. Damage raises :class:`ReaderError` unless ``recover``, which keeps the
    messages before it and marks the log partial."""
    if isinstance(src, str | Path):
        source = str(src)
        try:
            data = Path(src).read_bytes()
        except OSError as exc:
            raise ReaderError(source, f"cannot read: {exc.strerror}", None) from None
    else:
        source = getattr(src, "name", "<stream>")
        data = src.read()
    return parse_log(data, source, recover=recover)


def parse_log(data: bytes, source: str = "<bytes>", *, recover: bool = False) -> Log:
    if not data:
        raise ReaderError(source, "empty file", 0)
    if not data.startswith(MAGIC):
        raise ReaderError(source, "not an MCAP file (bad magic)", 0)
    log = Log(source)
    try:
        for msg in _iter_messages(data, source, log, recover):
            log.messages.append(msg)
        _check_summary_crc(data, source, log)
    except ReaderError as exc:
        if not recover or exc.foreign:
            raise
        log.note_damage(str(exc))
    if recover and log.damage and not any(n.startswith(SCHEMA_PREFIX) for n in log.schemas):
        # a damaged header was read past on the promise of movplan schemas that never came
        raise ReaderError(source, f"not a movplan log ({log.damage})", 0, foreign=True)
    return log


def _flipped(profile: str, ours: str) -> bool:
    """Whether ``profile`` reads as ours with one or two bytes damaged (a different tool's
    profile differs in length or in most bytes, and stays foreign)."""
    if len(profile) != len(ours):
        return False
    return sum(a != b for a, b in zip(profile, ours, strict=True)) <= 2


def _read_header_or_resync(data: bytes, source: str, log: Log) -> int | None:
    """In recovery: ``None`` when the first record reads as a header (the loop reads it),
    else the offset of the first record of ours after it, the damage noted."""
    at = len(MAGIC)
    problem = None
    if at + 9 > len(data) or data[at] != OP_HEADER:
        problem = "no header record"
    else:
        (length,) = _U64.unpack_from(data, at + 1)
        end = at + 9 + length
        try:
            if end > len(data) or length > RECORD_SIZE_LIMIT:
                raise ReaderError(source, "implausible header length", at)
            _p, a = _string(data, at + 9, end, source, at)
            _lib, b = _string(data, a, end, source, at)
            if b != end:
                # the header holds two strings and nothing else: a length that disagrees
                # with them was damaged
                raise ReaderError(source, "header length disagrees with its strings", at)
        except ReaderError as exc:
            problem = exc.reason
    if problem is None:
        return None
    resync = _resync_after_header(data, at + 1)
    if resync is None:
        return None
    log.note_damage(f"damaged MCAP header at byte {at}: {problem} (read past it)")
    return resync


def _chunk_fields(
    data: bytes, body: int, end: int, source: str, off: int
) -> tuple[int, int, str, bytes]:
    """A chunk record's declared uncompressed size and CRC, its compression and its
    (compressed) records, each bound checked against the record's end."""
    if body + _CHUNK_HEAD.size > end:
        raise ReaderError(source, "damaged MCAP: short chunk record", off)
    _start, _stop, size, crc = _CHUNK_HEAD.unpack_from(data, body)
    compression, at = _string(data, body + _CHUNK_HEAD.size, end, source, off)
    if at + 8 > end:
        raise ReaderError(source, "damaged MCAP: short chunk record", off)
    (records_len,) = _U64.unpack_from(data, at)
    if at + 8 + records_len > end:
        raise ReaderError(source, "damaged MCAP: chunk records overrun the chunk", off)
    return size, crc, compression, data[at + 8 : at + 8 + records_len]


def _resync_after_header(data: bytes, start: int) -> int | None:
    """The offset of the first record after a damaged header that proves itself ours: a
    schema named ``movplan.*`` or a chunk that decompresses to its declared size and CRC.
    Found by trying each offset; the header is short, so the search is too."""
    for p in range(start, min(len(data) - 9, start + 4096)):
        if data[p] not in (OP_SCHEMA, OP_CHUNK):
            continue
        (length,) = _U64.unpack_from(data, p + 1)
        body, end = p + 9, p + 9 + length
        if length > RECORD_SIZE_LIMIT or end > len(data):
            continue
        try:
            if data[p] == OP_SCHEMA:
                rec = Schema.read(ReadDataStream(io.BytesIO(data[body:end])))
                if rec.name.startswith(SCHEMA_PREFIX):
                    return p
                continue
            size, crc, compression, records = _chunk_fields(data, body, end, "", p)
            raw = decompress_chunk(compression, records, size, "", p)
        except Exception:  # any parse failure means this offset is not a record start
            continue
        if crc != 0 and zlib.crc32(raw) == crc:
            return p
    return None


_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")
_CHUNK_HEAD = struct.Struct("<QQQI")
OP_HEADER, OP_FOOTER, OP_SCHEMA, OP_CHANNEL, OP_MESSAGE, OP_CHUNK, OP_DATA_END = (
    0x01,
    0x02,
    0x03,
    0x04,
    0x05,
    0x06,
    0x0F,
)


def _schema_or_channel(
    opcode: int,
    raw: bytes,
    schemas: dict[int, Schema],
    channels: dict[int, Channel],
    log: Log,
    source: str,
    at: int,
) -> None:
    """A schema or channel record, at the top level or inside a chunk: read and registered."""
    try:
        rs = ReadDataStream(io.BytesIO(raw))
        rec: Schema | Channel = Schema.read(rs) if opcode == OP_SCHEMA else Channel.read(rs)
    except Exception as exc:  # mcap's record readers raise a zoo of types
        raise ReaderError(source, f"damaged MCAP: {_reason(exc)}", at) from None
    if isinstance(rec, Schema):
        schemas[rec.id] = rec
        log.schemas[rec.name] = rec.data
    else:
        channels[rec.id] = rec


def _string(data: bytes, at: int, end: int, source: str, where: int) -> tuple[str, int]:
    if at + 4 > end:
        raise ReaderError(source, "damaged MCAP: truncated (the file ends inside a record)", where)
    (n,) = _U32.unpack_from(data, at)
    if at + 4 + n > end:
        raise ReaderError(source, "damaged MCAP: a string overruns its record", where)
    try:
        return data[at + 4 : at + 4 + n].decode("utf-8"), at + 4 + n
    except UnicodeDecodeError:
        raise ReaderError(source, "damaged MCAP: corrupt text in a record", where) from None


def _iter_messages(
    data: bytes, source: str, log: Log, recover: bool = False
) -> Iterator[LogMessage]:
    """The file's records, parsed here with struct: the ones that matter (header, schemas,
    channels, chunks, the data end with its CRC over everything before it) are read, the
    indexes are stepped over. The summary section is covered by its own CRC, checked later;
    its copies of the schemas and channels are never read over the data section's.

    ``recover`` reads past a damaged header (a flipped profile byte, a broken length) when
    the schemas that follow are ours: the header carries no data of the run."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    seen_header = False
    seen_end = False
    off, n = len(MAGIC), len(data)
    while off < n:
        if recover and not seen_header and off == len(MAGIC):
            resynced = _read_header_or_resync(data, source, log)
            if resynced is not None:
                seen_header, off = True, resynced
                continue
        if off + 9 > n:
            raise ReaderError(
                source, "damaged MCAP: truncated (the file ends inside a record)", off
            )
        opcode, length = _RECORD.unpack_from(data, off)
        body, end = off + 9, off + 9 + length
        if length > RECORD_SIZE_LIMIT:
            raise ReaderError(source, "damaged MCAP: implausible record length", off)
        if end > n:
            raise ReaderError(
                source, "damaged MCAP: truncated (the file ends inside a record)", off
            )
        if opcode == OP_HEADER and not seen_header:
            profile, at = _string(data, body, end, source, off)
            library, _ = _string(data, at, end, source, off)
            seen_header = True
            if profile != PROFILE:
                if not (recover and _flipped(profile, PROFILE)):
                    raise ReaderError(
                        source, f"MCAP from another tool (profile {profile!r})", off, foreign=True
                    )
                log.note_damage(f"header profile {profile!r} is not {PROFILE!r} at byte {off}")
            log.library = library
        elif not seen_header:
            raise ReaderError(source, "MCAP without a header", off)
        elif opcode in (OP_SCHEMA, OP_CHANNEL) and not seen_end:
            _schema_or_channel(opcode, data[body:end], schemas, channels, log, source, off)
        elif opcode == OP_CHUNK and not seen_end:
            size, crc, compression, records = _chunk_fields(data, body, end, source, off)
            if crc == 0:
                log.unchecked.append(f"the chunk at byte {off}")
            yield from _chunk(
                compression,
                records,
                size,
                crc,
                schemas,
                channels,
                source,
                off,
                log,
            )
        elif opcode == OP_MESSAGE and not seen_end:
            if length < _MESSAGE.size:
                raise ReaderError(source, "damaged MCAP: short message record", off)
            channel_id, sequence, log_time, _publish = _MESSAGE.unpack_from(data, body)
            if channel_id not in channels or not _is_view(channels[channel_id]):
                yield _message(
                    channel_id,
                    sequence,
                    log_time,
                    data[body + _MESSAGE.size : end],
                    None,
                    schemas,
                    channels,
                    source,
                    off,
                )
        elif opcode == OP_DATA_END:
            if length < 4:
                raise ReaderError(source, "damaged MCAP: short data-end record", off)
            (crc,) = _U32.unpack_from(data, body)
            if crc == 0:
                log.unchecked.append("the data section")
            if crc != 0 and crc != zlib.crc32(data[:off]):
                raise ReaderError(
                    source, "damaged MCAP: CRC mismatch (the bytes were altered)", off
                )
            seen_end = True
        elif opcode == OP_FOOTER:
            if end + len(MAGIC) != n:
                raise ReaderError(source, "damaged MCAP: bytes after the footer", end)
            break
        off = end
    if not seen_end:
        raise ReaderError(source, "log ends without its data-end record (truncated)", len(data))


def _reason(exc: Exception) -> str:
    name = type(exc).__name__
    if name == "EndOfFile" or isinstance(exc, struct.error | EOFError):
        return "truncated (the file ends inside a record)"
    if name == "CRCValidationError":
        return "CRC mismatch (the bytes were altered)"
    if name == "RecordLengthLimitExceeded":
        return "implausible record length"
    if isinstance(exc, UnicodeDecodeError):
        return "corrupt text in a record"
    text = str(exc).strip()
    return f"{name}: {text}" if text else name


_MESSAGE = struct.Struct("<HIQQ")
_RECORD = struct.Struct("<BQ")


def decompress_chunk(
    compression: str, raw: bytes, uncompressed_size: int, source: str, at: int
) -> bytes:
    """A chunk's records: the one place chunks are decompressed, for every compression mcap
    writes (zstd, lz4, none). The declared size is held to a limit before anything is
    decompressed, and the result to the declared size, so a damaged or hostile chunk cannot
    ask for gigabytes."""
    if uncompressed_size > RECORD_SIZE_LIMIT or (
        compression and uncompressed_size > max(1 << 20, MAX_RATIO * len(raw))
    ):
        # checked before anything is decompressed: a bomb of a few KB cannot ask for GB
        raise ReaderError(
            source,
            f"damaged MCAP: implausible chunk size ({uncompressed_size} bytes declared for "
            f"{len(raw)} compressed)",
            at,
        )
    try:
        if compression == "zstd":
            data = zstandard.decompress(raw, uncompressed_size)
        elif compression == "lz4":
            data = _lz4_frame(raw, uncompressed_size)
        elif compression == "":
            data = raw
        else:
            raise ReaderError(source, f"chunk compression {compression!r} unsupported", at)
    except (zstandard.ZstdError, RuntimeError) as exc:
        raise ReaderError(source, f"damaged MCAP: chunk does not decompress ({exc})", at) from None
    if len(data) != uncompressed_size:
        raise ReaderError(source, "damaged MCAP: chunk is not its declared size", at)
    return data


def _lz4_frame(raw: bytes, size: int) -> bytes:
    """An LZ4 frame, decompressed no further than ``size`` bytes (plus one, to notice more)."""
    d = lz4.frame.LZ4FrameDecompressor()
    out = d.decompress(raw, max_length=size + 1)
    return bytes(out)


def _chunk(
    compression: str,
    raw: bytes,
    uncompressed_size: int,
    uncompressed_crc: int,
    schemas: dict[int, Schema],
    channels: dict[int, Channel],
    source: str,
    at: int,
    log: Log,
) -> Iterator[LogMessage]:
    data = decompress_chunk(compression, raw, uncompressed_size, source, at)
    if uncompressed_crc != 0 and zlib.crc32(data) != uncompressed_crc:
        raise ReaderError(source, "damaged MCAP: CRC mismatch (the bytes were altered)", at)
    pending: list[tuple[int, int, int, bytes]] = []
    try:
        _chunk_records(data, schemas, channels, source, at, log, pending)
    except ReaderError:
        # what came before the damage is kept for recovery, then the damage is reported
        yield from _decode_batch(pending, schemas, channels, source, at)
        raise
    yield from _decode_batch(pending, schemas, channels, source, at)


def _decode_batch(
    pending: list[tuple[int, int, int, bytes]],
    schemas: dict[int, Schema],
    channels: dict[int, Channel],
    source: str,
    at: int,
) -> Iterator[LogMessage]:
    """A chunk's messages, their JSON parsed in one orjson call: small messages are most of a
    log, and per-call costs outweigh their parsing. Anything unexpected falls back to one
    message at a time through the stdlib parser, which names the culprit."""
    if not pending:
        return
    objs: list[Any] | None
    try:
        objs = orjson.loads(b"[" + b",".join(p[3] for p in pending) + b"]")
    except ValueError:
        objs = None
    if objs is None or len(objs) != len(pending) or any(type(o) is not dict for o in objs):
        for channel_id, sequence, log_time, payload in pending:
            yield _message(
                channel_id, sequence, log_time, payload, None, schemas, channels, source, at
            )
        return
    for (channel_id, sequence, log_time, payload), obj in zip(pending, objs, strict=True):
        yield _message(channel_id, sequence, log_time, payload, obj, schemas, channels, source, at)


def _chunk_records(
    data: bytes,
    schemas: dict[int, Schema],
    channels: dict[int, Channel],
    source: str,
    at: int,
    log: Log,
    pending: list[tuple[int, int, int, bytes]],
) -> None:
    off, end_all = 0, len(data)
    while off < end_all:
        if off + 9 > end_all:
            raise ReaderError(source, "damaged MCAP: truncated record inside a chunk", at)
        opcode, length = _RECORD.unpack_from(data, off)
        off += 9
        end = off + length
        if end > end_all:
            raise ReaderError(source, "damaged MCAP: record overruns its chunk", at)
        if opcode == OP_MESSAGE:
            if length < _MESSAGE.size:
                raise ReaderError(source, "damaged MCAP: short message record", at)
            channel_id, sequence, log_time, _publish = _MESSAGE.unpack_from(data, off)
            if channel_id not in channels:
                raise ReaderError(source, f"message on unknown channel {channel_id}", at)
            if not _is_view(channels[channel_id]):
                pending.append((channel_id, sequence, log_time, data[off + _MESSAGE.size : end]))
        elif opcode in (OP_SCHEMA, OP_CHANNEL):
            _schema_or_channel(opcode, data[off:end], schemas, channels, log, source, at)
        off = end


def _is_view(channel: Channel) -> bool:
    """A topic of Foxglove's view beside the record: not the record, skipped by name."""
    return bool(channel.topic.startswith(VIEW_PREFIX))


def _message(
    channel_id: int,
    sequence: int,
    log_time: int,
    payload: bytes,
    obj: dict[str, Any] | None,
    schemas: dict[int, Schema],
    channels: dict[int, Channel],
    source: str,
    at: int,
) -> LogMessage:
    channel = channels.get(channel_id)
    if channel is None:
        raise ReaderError(source, f"message on unknown channel {channel_id}", at)
    schema = schemas.get(channel.schema_id)
    if schema is None or not schema.name.startswith(SCHEMA_PREFIX):
        raise ReaderError(
            source, f"topic {channel.topic!r} has no movplan schema", at, foreign=True
        )
    name = schema.name.removeprefix(SCHEMA_PREFIX)
    cls = BY_NAME.get(name)
    if cls is None:
        raise ReaderError(source, f"unknown event type {schema.name!r} (newer log?)", at)
    if channel.topic != cls.topic or channel.message_encoding != "json":
        raise ReaderError(source, f"{schema.name} on topic {channel.topic!r}", at)
    try:
        event = decode(name, payload if obj is None else obj)
    except CodecError as exc:
        raise ReaderError(source, f"message {sequence}: {exc}", at) from None
    if isinstance(event, RunManifest) and event.log_format not in KNOWN_FORMATS:
        raise ReaderError(
            source,
            f"log format {event.log_format!r} is not one this reader knows "
            f"({', '.join(KNOWN_FORMATS)})",
            at,
            foreign=True,
        )
    return LogMessage(sequence, log_time, channel.topic, schema.name, payload, event, at)
