"""The log format is frozen: the schemas we write are the checked-in ones, and every log of
the conformance corpus (recorded once, never regenerated) still reads and validates."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from movplan.codec import schema_bytes
from movplan.events import BY_NAME, EVENT_TYPES
from movplan.log_format import frozen_schema, known_schemas
from replay.info import summarize
from replay.reader import read_log
from replay.validate import validate

CORPUS = Path(__file__).resolve().parent / "formats" / "log-1"
LOGS = sorted(CORPUS.glob("*.mcap"))


@pytest.mark.parametrize("name", sorted(BY_NAME))
def test_generated_schemas_are_the_frozen_ones(name: str) -> None:
    assert schema_bytes(name) == frozen_schema(name), (
        f"the schema of {name} changed: a format change needs a new revision "
        "(movplan/schemas/log-1, CHANGELOG.md)"
    )


def test_every_event_type_has_a_frozen_schema() -> None:
    files = {
        p.name.removesuffix(".schema.json")
        for p in (Path(__file__).resolve().parent.parent / "movplan" / "schemas" / "log-1").glob(
            "*.schema.json"
        )
    }
    assert files == {t.__name__ for t in EVENT_TYPES}


def test_earlier_revisions_stay_known() -> None:
    revisions = {
        "DijkstraRun": 2,
        "LocalMoveAttempt": 2,
        "ShoveAsideCall": 2,
        "SceneLoaded": 4,
        "RobotMoved": 2,
    }
    for name, n in revisions.items():
        assert len(known_schemas(name)) == n, name


def test_the_corpus_covers_both_revisions_and_every_compression() -> None:
    names = [p.stem for p in LOGS]
    for revision in ("r0-", "r1-", "r2-", "r3-", "r4-", "r5-", "r6-", "r7-"):
        assert any(n.startswith(revision) for n in names), revision
    assert {"lz4", "uncompressed"} <= {part for n in names for part in n.split("-")}


@pytest.mark.parametrize("log_path", LOGS, ids=[p.stem for p in LOGS])
def test_corpus_log_reads_and_validates(log_path: Path) -> None:
    log = read_log(log_path)
    expected = json.loads(log_path.with_suffix(".expected.json").read_text())
    info = summarize(log)
    info.pop("source")
    # what the log said when it was recorded; info may report more since
    assert {k: v for k, v in json.loads(json.dumps(info)).items() if k in expected} == expected
    report = validate(log)
    assert report.ok, [str(v) for v in report.violations]
