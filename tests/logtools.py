"""Build logs, good and bad, in code."""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

from mcap.writer import CompressionType, Writer

from movplan import load_scene, resolve_params
from movplan.codec import schema_bytes
from movplan.events import BY_NAME
from recorder.record import record_plan

from .conftest import SCENES

Raw = dict[str, Any]  # {"topic", "schema", "sequence", "log_time", "data": dict}


def good_log(tmp: Path, name: str = "fig2") -> Path:
    scene = load_scene(SCENES / "paper" / f"{name}.json")
    out = tmp / f"{name}.mcap"
    record_plan(scene, resolve_params(scene.planner), out)
    return out


def raw_messages(path: Path) -> list[Raw]:
    """The record's messages (Foxglove's view beside it left out: it is no event)."""
    from mcap.reader import make_reader

    from movplan.log_format import VIEW_PREFIX

    out = []
    with open(path, "rb") as f:
        for schema, channel, msg in make_reader(f).iter_messages(log_time_order=False):
            if channel.topic.startswith(VIEW_PREFIX):
                continue
            out.append(
                {
                    "topic": channel.topic,
                    "schema": schema.name,
                    "sequence": msg.sequence,
                    "log_time": msg.log_time,
                    "data": json.loads(msg.data),
                }
            )
    return out


def renumber(msgs: list[Raw]) -> list[Raw]:
    for i, m in enumerate(msgs):
        m["sequence"] = i
    return msgs


def write_raw(
    msgs: list[Raw], path: Path | None = None, profile: str = "movplan", *, crcs: bool = True
) -> bytes:
    buf = io.BytesIO()
    w = Writer(
        buf,
        compression=CompressionType.ZSTD,
        chunk_size=1 << 14,
        enable_crcs=crcs,
        enable_data_crcs=crcs,
    )
    w.start(profile=profile, library="tests")
    channels: dict[str, int] = {}
    for m in msgs:
        if m["schema"] not in channels:
            name = m["schema"].removeprefix("movplan.")
            data = schema_bytes(name) if name in BY_NAME else b"{}"
            sid = w.register_schema(name=m["schema"], encoding="jsonschema", data=data)
            channels[m["schema"]] = w.register_channel(
                topic=m["topic"], message_encoding="json", schema_id=sid
            )
        w.add_message(
            channels[m["schema"]],
            log_time=m["log_time"],
            data=json.dumps(m["data"]).encode(),
            publish_time=m["log_time"],
            sequence=m["sequence"],
        )
    w.finish()
    raw = buf.getvalue()
    if path is not None:
        path.write_bytes(raw)
    return raw
