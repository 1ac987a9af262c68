"""Reading movplan logs: typed events out of an MCAP file, seekable or not, damage reported.

The reader trusts nothing: it checks the MCAP magic, the header's ``movplan`` profile, every
chunk CRC, the data-section CRC and the summary CRC (so a flipped byte anywhere is found),
that every schema is a ``movplan.<Event>`` it knows on the topic that event uses, and that
every message decodes strictly to its event type. Any failure is a :class:`ReaderError` that
names the byte offset; ``recover=True`` keeps the messages before the damage instead.
"""

from __future__ import annotations

import io
import json
import struct
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import zstandard
from mcap.data_stream import ReadDataStream
from mcap.records import Channel, Chunk, DataEnd, Footer, Header, Message, Schema
from mcap.stream_reader import StreamReader

from movplan.codec import CodecError, decode
from movplan.events import BY_NAME, LOG_FORMAT, Event, RunManifest

from .errors import ReaderError

MAGIC = b"\x89MCAP0\r\n"
KNOWN_FORMATS = (LOG_FORMAT,)
#: no record of ours comes near this; a damaged length field must not ask for gigabytes
RECORD_SIZE_LIMIT = 256 * 2**20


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

    @property
    def events(self) -> list[Event]:
        return [m.event for m in self.messages]

    @property
    def manifest(self) -> RunManifest | None:
        ev = self.messages[0].event if self.messages else None
        return ev if isinstance(ev, RunManifest) else None


def _check_summary_crc(data: bytes, source: str) -> None:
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
        for msg in _iter_messages(data, source, log):
            log.messages.append(msg)
        _check_summary_crc(data, source)
    except ReaderError as exc:
        if not recover or exc.foreign:
            raise
        log.partial = True
        log.damage = str(exc)
    return log


def _iter_messages(data: bytes, source: str, log: Log) -> Iterator[LogMessage]:
    stream = io.BytesIO(data)
    # chunks come to us whole: their records are parsed here with struct, several times
    # faster than record objects, after the chunk's CRC is checked
    reader = StreamReader(
        stream, validate_crcs=True, record_size_limit=RECORD_SIZE_LIMIT, emit_chunks=True
    )
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    seen_header = False
    seen_end = False
    records = reader.records
    while True:
        at = stream.tell()
        try:
            record = next(records)
        except StopIteration:
            break
        except ReaderError:
            raise
        except Exception as exc:  # mcap raises a zoo of types on damage
            raise ReaderError(source, f"damaged MCAP: {_reason(exc)}", at) from None
        if isinstance(record, Header):
            seen_header = True
            if record.profile != "movplan":
                raise ReaderError(
                    source,
                    f"MCAP from another tool (profile {record.profile!r})",
                    at,
                    foreign=True,
                )
            log.library = record.library
        elif not seen_header:
            raise ReaderError(source, "MCAP without a header", at)
        elif isinstance(record, Schema):
            schemas[record.id] = record
            log.schemas[record.name] = record.data
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Chunk):
            yield from _chunk(record, schemas, channels, source, at, log)
        elif isinstance(record, Message):
            yield _message(
                record.channel_id,
                record.sequence,
                record.log_time,
                record.data,
                None,
                schemas,
                channels,
                source,
                at,
            )
        elif isinstance(record, DataEnd):
            seen_end = True
        elif isinstance(record, Footer):
            break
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


def _chunk(
    chunk: Chunk,
    schemas: dict[int, Schema],
    channels: dict[int, Channel],
    source: str,
    at: int,
    log: Log,
) -> Iterator[LogMessage]:
    try:
        if chunk.compression == "zstd":
            data = zstandard.decompress(chunk.data, chunk.uncompressed_size)
        elif chunk.compression == "":
            data = chunk.data
        else:
            raise ReaderError(source, f"chunk compression {chunk.compression!r} unsupported", at)
    except zstandard.ZstdError as exc:
        raise ReaderError(source, f"damaged MCAP: chunk does not decompress ({exc})", at) from None
    if chunk.uncompressed_crc != 0 and zlib.crc32(data) != chunk.uncompressed_crc:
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
    """A chunk's messages, their JSON parsed in one call: small messages are most of a log,
    and the per-call cost of ``json.loads`` outweighs their parsing. Anything unexpected
    falls back to one message at a time, which names the culprit."""
    if not pending:
        return
    objs: list[Any] | None
    try:
        objs = json.loads(b"[" + b",".join(p[3] for p in pending) + b"]")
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
        if opcode == 0x05:
            if length < _MESSAGE.size:
                raise ReaderError(source, "damaged MCAP: short message record", at)
            channel_id, sequence, log_time, _publish = _MESSAGE.unpack_from(data, off)
            if channel_id not in channels:
                raise ReaderError(source, f"message on unknown channel {channel_id}", at)
            pending.append((channel_id, sequence, log_time, data[off + _MESSAGE.size : end]))
        elif opcode in (0x03, 0x04):
            try:
                rs = ReadDataStream(io.BytesIO(data[off:end]))
                rec: Schema | Channel = Schema.read(rs) if opcode == 0x03 else Channel.read(rs)
            except Exception as exc:
                raise ReaderError(source, f"damaged MCAP: {_reason(exc)}", at) from None
            if isinstance(rec, Schema):
                schemas[rec.id] = rec
                log.schemas[rec.name] = rec.data
            else:
                channels[rec.id] = rec
        off = end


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
    if schema is None or not schema.name.startswith("movplan."):
        raise ReaderError(
            source, f"topic {channel.topic!r} has no movplan schema", at, foreign=True
        )
    name = schema.name.removeprefix("movplan.")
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
