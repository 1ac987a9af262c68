"""``movplan render``: a filmstrip of a run in the style of the paper's figures, from its log.

The first frame shows the start, the goal and the subgoal sequence the global planner chose
(the executable mode: its first route); then one frame per shove_aside along the executed
plan (the executable mode: per push), the objects before (dashed outline)
and after (filled) it, with the robot and the rectangle W; the last frame shows the final
state with the robot's whole path. Objects are shaded by weight, darker heavier, immovable
black. Frames run left to right and top to bottom, as in the paper.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any
from xml.sax.saxutils import escape

from movplan.confinement import confined_outlines
from movplan.events import (
    EVENT_TYPES,
    AlwaysCovered,
    CandidateSequence,
    Event,
    LocalMoveAttempt,
    LocalMoveStarted,
    ObjectConfined,
    ObjectMoved,
    PullMade,
    PushMade,
    RobotMoved,
    RunResult,
    SceneLoaded,
    ShoveAsideCall,
    SlideProgress,
    SubgoalSampled,
    TaskRoute,
)
from movplan.run_state import RunState
from recorder.style import COVERED_HEX, weight_hex

from .errors import ReplayError
from .reader import Log

Point = tuple[float, float]


@dataclass
class Frame:
    caption: str
    offsets: dict[str, Point]
    before: dict[str, Point] | None = None
    robot: Point | None = None
    w: tuple[Point, ...] | None = None
    sequence: list[Point] | None = None
    path: list[Point] | None = None
    #: where a confined object can be (``ObjectConfined``), outlined
    confined: list[list[Point]] | None = None
    #: where movables stand wherever they go (``AlwaysCovered``), shaded
    covered: list[list[Point]] | None = None


#: the event types the filmstrip draws from; every other one only feeds the fold (a test holds
#: the two to EVENT_TYPES)
DRAWN: frozenset[type[Event]] = frozenset(
    {
        SceneLoaded,
        SubgoalSampled,
        CandidateSequence,
        LocalMoveStarted,
        SlideProgress,
        ShoveAsideCall,
        LocalMoveAttempt,
        ObjectConfined,
        AlwaysCovered,
        TaskRoute,
        PushMade,
        PullMade,
        ObjectMoved,
        RobotMoved,
        RunResult,
    }
)
FOLDED_ONLY: frozenset[type[Event]] = frozenset(EVENT_TYPES) - DRAWN


def frames_of(log: Log) -> tuple[dict[str, Any], list[Frame]]:
    """The scene document and the filmstrip's frames, rebuilt from the log's events by the
    shared fold (``movplan.run_state``)."""
    events = log.events
    st = RunState()
    chain: list[int] = []
    on_chain: set[tuple[int, int]] = set()
    result = next((e for e in reversed(events) if isinstance(e, RunResult)), None)
    what = "the chosen subgoals"
    if result is not None and result.subgoals:
        chain = list(result.subgoals)
    elif candidates := [e for e in events if isinstance(e, CandidateSequence)]:
        # no plan: the last sequence tried, which after repairs may start past s
        chain = list(candidates[-1].nodes)
        what = "the last candidate sequence"
    on_chain = set(itertools.pairwise(chain))
    first_route: list[Point] = []
    if not chain and (routes := [e for e in events if isinstance(e, TaskRoute)]):
        # the executable mode: its first route, through what it will clear
        first_route = list(routes[0].path)
        what = "the first route"
    push_from: tuple[PushMade | PullMade, dict[str, Point]] | None = None
    shoves: list[Frame] = []
    pending: list[Frame] = []
    state: dict[str, Point] = {}
    mark: dict[str, Point] = {}
    for seq, e in enumerate(events):
        st.apply(seq, e)
        att = st.attempt
        if isinstance(e, SceneLoaded):
            state, mark = dict(st.initial), dict(st.initial)
        elif isinstance(e, LocalMoveStarted) and att is not None:
            mark, pending = dict(att.offsets), []
        elif isinstance(e, SlideProgress) and att is not None:
            mark = dict(att.offsets)
        elif isinstance(e, ShoveAsideCall) and e.depth == 0 and att is not None:
            if att.offsets != mark and att.edge in on_chain:
                moved = sorted(k for k in att.offsets if att.offsets[k] != mark[k])
                pending.append(
                    Frame(
                        f"step {e.step}: shove_aside {', '.join(moved)}",
                        dict(att.offsets),
                        before=dict(mark),
                        robot=st.robot,
                        w=e.w,
                    )
                )
            mark = dict(att.offsets)
        elif isinstance(e, ObjectConfined) and st.document is not None:
            shoves.append(
                Frame(
                    f"step {e.step}: {e.object_id} between s and t wherever it goes",
                    dict(st.offsets),
                    robot=st.robot,
                    confined=[
                        [(float(x), float(y)) for x, y in o]
                        for o in confined_outlines(st.document["objects"], e.object_id, e.hull)
                    ],
                )
            )
        elif isinstance(e, PushMade | PullMade):
            push_from = (e, dict(st.offsets))
        elif push_from is not None and (
            (isinstance(e, RobotMoved) and e.purpose == "push")
            or (isinstance(e, ObjectMoved) and isinstance(push_from[0], PullMade))
        ):
            # a push ends with the robot's motion behind its chain, a pull with the object
            made, before = push_from
            what = (
                f"pull {made.object_id}"
                if isinstance(made, PullMade)
                else f"push {' + '.join(made.chain)}"
            )
            shoves.append(
                Frame(
                    f"step {made.step}: {what} by {math.hypot(*made.shift):.2f}",
                    dict(st.offsets),
                    before=before,
                    robot=st.robot,
                )
            )
            push_from = None
        elif isinstance(e, LocalMoveAttempt):
            if e.outcome == "reached" and att is not None and att.edge in on_chain:
                shoves.extend(pending)
                state = dict(att.offsets)
            pending = []
    scene = st.document
    if scene is None:
        raise ReplayError(f"{log.source}: no /scene message: nothing to draw")
    start = scene["robot"]["start"]
    count = f"{len(chain)}" if chain or not first_route else f"{len(first_route)} points"
    frames = [
        Frame(
            f"step {events[0].step}: s, t and {what} ({count})"
            if chain or first_route or st.confined is None
            else f"step {events[0].step}: s and t",
            dict(st.initial),
            robot=(float(start[0]), float(start[1])),
            sequence=[st.positions[n] for n in chain if n in st.positions] or first_route,
            covered=[list(a) for c in st.covered for a in c.areas] or None,
        ),
        *shoves,
    ]
    path: list[Point] = []
    if result is not None:
        for m in result.plan:
            if m.kind == "robot":
                path.extend(m.path)
        state = {k: (float(v[0]), float(v[1])) for k, v in result.final_offsets.items()}
    status = result.status if result is not None else "unfinished"
    frames.append(
        Frame(
            f"step {events[-1].step}: {status}"
            # a run without a plan has no cost: its zero would read as a free plan
            + (f", cost {result.cost['total']:.2f}" if result and status == "success" else ""),
            state,
            # without a plan the robot never left s
            robot=path[-1] if path else (float(start[0]), float(start[1])),
            path=path,
        )
    )
    return scene, frames


#: legend rows before the legend says less: one entry per weight, then only the range
LEGEND_ROWS = 3
_ROW_H = 18


def _entry_width(label: str) -> float:
    # 11 px Helvetica averages about 6.2 px a character; the swatch and gap take 26
    return 26 + 6.2 * len(label)


def legend_layout(
    entries: list[tuple[str, float]], left: float, right: float
) -> list[tuple[float, int]]:
    """Where each legend entry goes: left to right, wrapping before the right edge."""
    spots: list[tuple[float, int]] = []
    x, y = left, 30
    for label, _w in entries:
        w = _entry_width(label)
        if x > left and x + w > right:
            x, y = left, y + _ROW_H
        spots.append((x, y))
        x += w
    return spots


def legend_entries(objects: list[dict[str, Any]], room: float) -> list[tuple[str, float]]:
    """The legend, heaviest first, as detailed as fits in ``LEGEND_ROWS`` rows of ``room``
    pixels: every object by name; else one entry per weight with its count; else the
    immovable count and the lightest and heaviest weights."""

    def fits(entries: list[tuple[str, float]]) -> bool:
        spots = legend_layout(entries, 0.0, room)
        return not spots or spots[-1][1] < 30 + LEGEND_ROWS * _ROW_H

    def weight(o: dict[str, Any]) -> float:
        return float(o["weight"]) if o.get("movable", True) else math.inf

    ordered = sorted(objects, key=lambda o: -weight(o))
    each = [
        (
            f"{o['id']} ({'immovable' if not math.isfinite(weight(o)) else f'w {weight(o):g}'})",
            weight(o),
        )
        for o in ordered
    ]
    if fits(each):
        return each
    counts: dict[float, int] = {}
    for o in ordered:
        counts[weight(o)] = counts.get(weight(o), 0) + 1
    grouped = [
        (f"{'immovable' if not math.isfinite(w) else f'w {w:g}'} x{n}", w)
        for w, n in counts.items()
    ]
    if fits(grouped):
        return grouped
    finite = [w for w in counts if math.isfinite(w)]
    brief = [(f"immovable x{counts[math.inf]}", math.inf)] if math.inf in counts else []
    if finite:
        n = sum(counts[w] for w in finite)
        brief += [
            (f"heaviest w {max(finite):g}", max(finite)),
            (f"lightest w {min(finite):g}", min(finite)),
        ]
        brief.append((f"({n} movable)", min(finite)))
    return brief


def render_svg(log: Log, *, columns: int = 3, frame_px: int = 300) -> str:
    scene, frames = frames_of(log)
    lo, hi = scene["workspace"]["min"], scene["workspace"]["max"]
    span_x, span_y = hi[0] - lo[0], hi[1] - lo[1]
    scale = frame_px / max(span_x, span_y)
    fw, fh = span_x * scale, span_y * scale
    pad, cap = 14, 34
    cols = max(1, min(columns, len(frames)))
    rows = math.ceil(len(frames) / cols)
    width = cols * (fw + pad) + pad
    entries = legend_entries(scene["objects"], width - 2 * pad)
    spots = legend_layout(entries, pad, width - pad)
    legend_h = (max(y for _, y in spots) if spots else 30) + 14 + 28
    height = legend_h + rows * (fh + cap + pad) + pad
    movable = [o for o in scene["objects"] if o.get("movable", True)]
    w_max = max((o["weight"] for o in movable), default=1.0)
    w_min = min((o["weight"] for o in movable), default=1.0)
    r = float(scene["robot"]["radius"])

    def xy(p: Any, ox: float, oy: float) -> str:
        return f"{ox + (p[0] - lo[0]) * scale:.2f},{oy + (hi[1] - p[1]) * scale:.2f}"

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
        f'viewBox="0 0 {width:.0f} {height:.0f}" '
        'font-family="Helvetica, Arial, DejaVu Sans, sans-serif">',
        f"<title>{escape(scene['name'])}: {len(frames)} frames</title>",
        f'<rect width="{width:.0f}" height="{height:.0f}" fill="#ffffff"/>',
        f'<text x="{pad}" y="20" font-size="15" font-weight="bold">{escape(scene["name"])}</text>',
    ]
    for (lx, ly), (label, w) in zip(spots, entries, strict=True):
        out.append(
            f'<rect x="{lx:.1f}" y="{ly}" width="14" height="14" '
            f'fill="{weight_hex(w, w_min, w_max)}" stroke="#000" stroke-width="0.5"/>'
        )
        out.append(f'<text x="{lx + 18:.1f}" y="{ly + 12}" font-size="11">{escape(label)}</text>')
    executable = any(isinstance(e, TaskRoute | ObjectConfined) for e in log.events)
    key = (
        "dashed: before the push; blue: robot; red dots: the first route"
        if executable
        else "dashed: before shove_aside; orange: W; blue: robot; red dots: chosen subgoals"
    )
    if any(f.covered for f in frames):
        key += "; gold: where an object stands wherever it goes"
    out.append(
        f'<text x="{pad}" y="{legend_h - 12}" font-size="10" fill="#555">darker is heavier; '
        f"{key}</text>"
    )
    for i, f in enumerate(frames):
        ox = pad + (i % cols) * (fw + pad)
        oy = legend_h + (i // cols) * (fh + cap + pad)
        out.append(f'<g class="frame" id="frame-{i}">')
        out.append(
            f'<rect x="{ox:.2f}" y="{oy:.2f}" width="{fw:.2f}" height="{fh:.2f}" '
            'fill="#fafafa" stroke="#000" stroke-width="2"/>'
        )
        for o in scene["objects"]:
            w = o["weight"] if o.get("movable", True) else math.inf
            for part in o["parts"]:
                if f.before is not None and f.before.get(o["id"]) != f.offsets.get(o["id"]):
                    bx, by = f.before[o["id"]]
                    pts = " ".join(xy((p[0] + bx, p[1] + by), ox, oy) for p in part)
                    out.append(
                        f'<polygon points="{pts}" fill="none" stroke="#444" '
                        'stroke-dasharray="4 3" stroke-width="1"/>'
                    )
                dx, dy = f.offsets.get(o["id"], (0.0, 0.0))
                pts = " ".join(xy((p[0] + dx, p[1] + dy), ox, oy) for p in part)
                out.append(
                    f'<polygon points="{pts}" fill="{weight_hex(w, w_min, w_max)}" '
                    'stroke="#000" stroke-width="0.8"/>'
                )
        for area in f.covered or []:
            pts = " ".join(xy(p, ox, oy) for p in area)
            out.append(
                f'<polygon points="{pts}" fill="{COVERED_HEX}" fill-opacity="0.3" '
                f'stroke="{COVERED_HEX}" stroke-width="1"/>'
            )
        for outline in f.confined or []:
            pts = " ".join(xy(p, ox, oy) for p in outline)
            out.append(
                f'<polygon points="{pts}" fill="#dc1e1e" fill-opacity="0.15" stroke="#dc1e1e" '
                'stroke-width="1.5" stroke-dasharray="5 3"/>'
            )
        if f.w:
            pts = " ".join(xy(p, ox, oy) for p in f.w)
            out.append(f'<polygon points="{pts}" fill="none" stroke="#ff7f0e" stroke-width="1.5"/>')
        if f.sequence:
            pts = " ".join(xy(p, ox, oy) for p in f.sequence)
            out.append(
                f'<polyline points="{pts}" fill="none" stroke="#d62728" '
                'stroke-width="1" stroke-dasharray="3 2"/>'
            )
            for p in f.sequence:
                cx, cy = xy(p, ox, oy).split(",")
                out.append(f'<circle cx="{cx}" cy="{cy}" r="2.5" fill="#d62728"/>')
        if f.path:
            pts = " ".join(xy(p, ox, oy) for p in f.path)
            out.append(
                f'<polyline points="{pts}" fill="none" stroke="#1f5fd6" stroke-width="1.6"/>'
            )
        for p, dash in ((scene["robot"]["start"], ""), (scene["robot"]["goal"], "3 2")):
            cx, cy = xy(p, ox, oy).split(",")
            out.append(
                f'<circle cx="{cx}" cy="{cy}" r="{r * scale:.2f}" fill="none" '
                f'stroke="#1f5fd6" stroke-width="1" stroke-dasharray="{dash}"/>'
            )
        if f.robot is not None:
            cx, cy = xy(f.robot, ox, oy).split(",")
            out.append(
                f'<circle cx="{cx}" cy="{cy}" r="{r * scale:.2f}" fill="#1f5fd6" '
                'fill-opacity="0.55" stroke="#1f5fd6" stroke-width="1.2"/>'
            )
        out.append(
            f'<text x="{ox:.2f}" y="{oy + fh + 15:.2f}" font-size="11">'
            f"({i + 1}) {escape(f.caption)}</text>"
        )
        out.append("</g>")
    out.append("</svg>")
    return "\n".join(out) + "\n"


#: the SVG names Helvetica and Arial first; where neither is installed (most Linux machines)
#: the PNG falls back to DejaVu Sans, then to whatever sans-serif the system has
FALLBACK_SANS = "DejaVu Sans"


def rasterise(svg: str) -> bytes:
    """The SVG as PNG bytes, by resvg (through ``resvg-py``): no system tool needed. Text
    needs a font on the system; without one the labels are left out, the drawing is whole."""
    import resvg_py

    try:
        return bytes(
            resvg_py.svg_to_bytes(
                svg_string=svg, background="#ffffff", sans_serif_family=FALLBACK_SANS
            )
        )
    except ValueError as exc:
        raise ReplayError(f"the SVG does not rasterise: {exc}") from None
