"""The filmstrip: well-formed SVG, one frame per shove_aside along the plan plus the first
and the last, built from the log alone."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from movplan.events import RunResult
from replay.reader import read_log
from replay.render import frames_of, render_svg

from .conftest import movplan
from .logtools import good_log

SVG = "{http://www.w3.org/2000/svg}"


@pytest.mark.parametrize("name", ["fig2", "fig3", "fig4", "fig5"])
def test_one_frame_per_shove_plus_first_and_last(name: str, tmp_path: Path) -> None:
    log = read_log(good_log(tmp_path, name))
    root = ET.fromstring(render_svg(log))
    assert root.tag == f"{SVG}svg"
    frames = [g for g in root.iter(f"{SVG}g") if g.get("class") == "frame"]
    result = log.events[-1]
    assert isinstance(result, RunResult)
    # every shove of these runs lies on the executed plan, except where no plan was found
    shoves = result.counters["shove_aside_calls"] if result.status == "success" else 0
    assert len(frames) == shoves + 2
    captions = ["".join(t.itertext()) for g in frames for t in g.iter(f"{SVG}text")]
    first = "the chosen subgoals" if result.status == "success" else "the last candidate sequence"
    assert f"s, t and {first}" in captions[0]
    assert result.status in captions[-1]
    assert all("shove_aside" in c for c in captions[1:-1])


def test_frames_show_objects_before_and_after(tmp_path: Path) -> None:
    scene, frames = frames_of(read_log(good_log(tmp_path, "fig2")))
    shove = frames[1]
    assert shove.before is not None and shove.w is not None
    assert shove.before["triangle"] != shove.offsets["triangle"]
    assert frames[-1].path and frames[-1].path[-1] == tuple(scene["robot"]["goal"])
    assert frames[-1].robot == tuple(scene["robot"]["goal"])


def test_a_failed_run_ends_with_the_robot_where_it_started(tmp_path: Path) -> None:
    scene, frames = frames_of(read_log(good_log(tmp_path, "fig5")))
    assert not frames[-1].path
    assert frames[-1].robot == tuple(scene["robot"]["start"])


def test_cli_render(tmp_path: Path) -> None:
    log = good_log(tmp_path, "fig4")
    out = tmp_path / "fig4.svg"
    r = movplan("render", str(log), "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert "(4 frames)" in r.stdout
    ET.parse(out)
    r = movplan("render", str(log), "-o", str(out))
    assert r.returncode == 2 and "exists" in r.stderr


def test_render_refuses_an_svg_under_a_png_name(tmp_path: Path) -> None:
    """``-o x.png --png`` used to write the SVG as x.png, then fail on the PNG with
    "cannot write: None", leaving an SVG named .png."""
    log = good_log(tmp_path, "fig4")
    out = tmp_path / "fig4.png"
    r = movplan("render", str(log), "-o", str(out), "--png")
    assert r.returncode == 2 and "name the SVG file" in r.stderr
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()


@given(
    st.lists(
        st.tuples(
            st.text(alphabet="abcdefghij-0123456789", min_size=1, max_size=30),
            st.one_of(st.floats(0.1, 100), st.just(math.inf)),
            st.booleans(),
        ),
        min_size=1,
        max_size=400,
    ),
    st.integers(200, 1500),
)
def test_the_legend_stays_on_the_canvas_and_within_its_rows(
    objs: list[tuple[str, float, bool]], room: int
) -> None:
    from replay.render import _ROW_H, LEGEND_ROWS, _entry_width, legend_entries, legend_layout

    objects = [
        {
            "id": f"{name}{i}",
            "weight": w if math.isfinite(w) else 1.0,
            "movable": mov and math.isfinite(w),
        }
        for i, (name, w, mov) in enumerate(objs)
    ]
    entries = legend_entries(objects, room)
    spots = legend_layout(entries, 0.0, room)
    for (x, _y), (label, _w) in zip(spots, entries, strict=True):
        # one entry wider than the whole row is the only one allowed past the edge
        assert x + _entry_width(label) <= room or x == 0.0
    # at most LEGEND_ROWS rows, unless even the four-entry summary needs more (a narrow canvas)
    assert not spots or spots[-1][1] < 30 + LEGEND_ROWS * _ROW_H or len(entries) <= 4
