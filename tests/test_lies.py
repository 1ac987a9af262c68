"""Consistent lies: logs edited so that every number agrees with every other, caught by
plain ``validate`` (from the log and its scene alone), each naming its event."""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Any

import pytest

from movplan import parse_scene
from replay.reader import read_log
from replay.validate import validate

from .logtools import Raw, good_log, raw_messages, write_raw


@pytest.fixture(scope="module")
def fig2(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return good_log(tmp_path_factory.mktemp("lies"), "fig2")


def _length(path: list[Any]) -> float:
    return math.fsum(math.dist(a, b) for a, b in itertools.pairwise(path))


def _consistent(msgs: list[Raw]) -> list[Raw]:
    """Make every derived number agree with the edited motions: path lengths, each call's
    costs, the plan's copies of the motions, the final offsets and the costs."""
    scene = next(m for m in msgs if m["topic"] == "/scene")["data"]["document"]
    weight = {o["id"]: o.get("weight", math.inf) for o in scene["objects"]}
    robot = work = 0.0
    moves: list[dict[str, Any]] = []
    for m in msgs:
        d = m["data"]
        if m["topic"] == "/local/start":
            robot = work = 0.0
        elif m["topic"] == "/local/slide":
            robot += _length(d["path"]) if len(d["path"]) > 1 else 0.0
        elif m["topic"] == "/local/object_move":
            d["path_length"] = _length(d["path"])
            work += weight[d["object_id"]] * d["path_length"]
            moves.append(d)
        elif m["topic"] == "/local/attempt":
            d["robot_length"], d["work"] = robot, work
        elif m["topic"] == "/result":
            by_start = {(mv["object_id"], tuple(mv["path"][0])): mv["path"] for mv in moves}
            for motion in d["plan"]:
                if motion["kind"] == "object":
                    motion["path"] = by_start.get(
                        (motion["id"], tuple(motion["path"][0])), motion["path"]
                    )
                    d["final_offsets"][motion["id"]] = motion["path"][-1]
            r = math.fsum(_length(x["path"]) for x in d["plan"] if x["kind"] == "robot")
            w = math.fsum(
                weight[x["id"]] * _length(x["path"]) for x in d["plan"] if x["kind"] == "object"
            )
            d["cost"] = {"robot_length": r, "work": w, "total": r + w}
    return msgs


def _violations(msgs: list[Raw], tmp: Path, **kwargs: Any) -> list[str]:
    path = tmp / "lie.mcap"
    write_raw(msgs, path)
    report = validate(read_log(path), **kwargs)
    return [str(v) for v in report.violations]


def _last_move(msgs: list[Raw]) -> dict[str, Any]:
    return next(m for m in reversed(msgs) if m["topic"] == "/local/object_move")["data"]


def test_an_object_that_moves_on_after_the_push(fig2: Path, tmp_path: Path) -> None:
    """The triangle goes on 1 m after it left W, in steps of shove_step: nothing drives it."""
    msgs = raw_messages(fig2)
    move = _last_move(msgs)
    (x0, y0), (x1, y1) = move["path"][-2], move["path"][-1]
    dx, dy = x1 - x0, y1 - y0
    move["path"] += [[x1 + k * dx, y1 + k * dy] for k in range(1, 101)]
    found = _violations(_consistent(msgs), tmp_path)
    assert any("nothing shoves it there" in v for v in found), found


def test_a_final_offset_moved_by_5_cm(fig2: Path, tmp_path: Path) -> None:
    msgs = raw_messages(fig2)
    move = _last_move(msgs)
    x, y = move["path"][-1]
    move["path"][-1] = [x + 0.05, y]
    found = _violations(_consistent(msgs), tmp_path)
    assert any("takes a step of" in v for v in found), found


def _rescene(msgs: list[Raw], change: Any) -> list[Raw]:
    """Edit the logged scene and recompute its digest, as a careful liar would."""
    scene_msg = next(m for m in msgs if m["topic"] == "/scene")
    change(scene_msg["data"]["document"])
    manifest = next(m for m in msgs if m["topic"] == "/run/manifest")
    manifest["data"]["scene_digest"] = parse_scene(scene_msg["data"]["document"]).digest()
    return msgs


def test_a_weight_changed_in_the_scene(fig2: Path, tmp_path: Path) -> None:
    def lighter(doc: dict[str, Any]) -> None:
        next(o for o in doc["objects"] if o["id"] == "triangle")["weight"] = 0.1

    found = _violations(_rescene(raw_messages(fig2), lighter), tmp_path)
    assert any("weight" in v or "node cost" in v for v in found), found


def test_an_immovable_object_made_movable(fig2: Path, tmp_path: Path) -> None:
    """With the wall movable, the cells inside it have admissible samples (re-drawn from the
    logged seed) but the log has no subgoal there."""

    def movable(doc: dict[str, Any]) -> None:
        wall = next(o for o in doc["objects"] if o.get("movable") is False)
        wall.pop("movable")
        wall["weight"] = 1.0

    found = _violations(_rescene(raw_messages(fig2), movable), tmp_path)
    assert any("admissible samples but no subgoal" in v for v in found), found


def test_a_node_cost_changed(fig2: Path, tmp_path: Path) -> None:
    msgs = raw_messages(fig2)
    sub = [m for m in msgs if m["topic"] == "/global/subgoal"][5]
    sub["data"]["node_cost"] += 0.5
    found = _violations(msgs, tmp_path)
    assert any(v.startswith(f"seq {sub['sequence']}:") and "node cost" in v for v in found), found


def test_two_subgoals_swapped(fig2: Path, tmp_path: Path) -> None:
    msgs = raw_messages(fig2)
    subs = [m for m in msgs if m["topic"] == "/global/subgoal"]
    subs[3]["data"], subs[4]["data"] = subs[4]["data"], subs[3]["data"]
    found = _violations(msgs, tmp_path)
    assert any("out of order" in v for v in found), found


def test_a_counter_changed(fig2: Path, tmp_path: Path) -> None:
    msgs = raw_messages(fig2)
    msgs[-1]["data"]["counters"]["edges"] += 1
    found = _violations(msgs, tmp_path)
    assert any("counters.edges" in v for v in found), found


def test_manifest_seed_apart_from_its_params(fig2: Path, tmp_path: Path) -> None:
    msgs = raw_messages(fig2)
    msgs[0]["data"]["seed"] = 7
    found = _violations(msgs, tmp_path)
    assert any("manifest seed 7 differs" in v for v in found), found


def test_a_log_cannot_prove_its_own_tolerance(fig2: Path, tmp_path: Path) -> None:
    """The tolerance raised to 1 in the manifest: plain validate holds the log to it and says
    so; a user's --tolerance holds it to theirs (the genuine contacts of fig2 are up to 0.01
    deep, past a bar of 0.001)."""
    msgs = raw_messages(fig2)
    msgs[0]["data"]["params"]["contact_tolerance"] = 1.0
    path = tmp_path / "lie.mcap"
    write_raw(msgs, path)
    plain = validate(read_log(path))
    assert plain.tolerance == 1.0 and plain.tolerance_source == "the log"
    assert not any("penetrates" in str(v) for v in plain.violations)
    strict = validate(read_log(path), tolerance=0.001)
    assert strict.tolerance == 0.001 and strict.tolerance_source == "--tolerance"
    assert any("penetrates" in str(v) for v in strict.violations)
