"""``movplan report``: a suite (or two) as one self-contained HTML page of plots.

In the spirit of OMPL's Planner Arena, from the suite folders alone (``summary.json`` and
each run's log, for its planner): success rate per planner and scene family, cost over the
lower bound per scene (box plots), planning time per scene on a log scale, calls of the
local planner per scene, and a table of the failures with links to their filmstrips. Given
two folders (A, say main, and B, a branch), every plot shows both side by side, the
regressions are highlighted, and the verdict of ``movplan diff`` heads the page.

The plots are SVG drawn here, inline: the page needs no network and no script to show.
A scene's family is its name up to the first digit or dash (``mog07`` -> ``mog``,
``warehouse-50m-200`` -> ``warehouse``), so a suite of several benchmark sets reads by set.
"""

from __future__ import annotations

import html
import math
import re
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from recorder.errors import RecorderError
from recorder.summary import load_summary

from .errors import ReplayError

COLOURS = ("#1f5fd6", "#ff7f0e")
FAIL = "#d62728"


@dataclass
class Suite:
    label: str
    folder: Path
    rows: list[dict[str, Any]] = field(default_factory=list)


def family(scene: str) -> str:
    m = re.match(r"[A-Za-z_]+", scene)
    return m.group(0).rstrip("_") if m else scene


def _planner(folder: Path, row: dict[str, Any]) -> str:
    """The run's global planner, from its log's manifest (the summary does not say)."""
    from .reader import read_log

    try:
        manifest = read_log(folder / str(row.get("log", ""))).manifest
    except ReplayError:
        return "?"
    return str(manifest.params.get("global_planner", "?")) if manifest else "?"


def rows_suite(rows: list[dict[str, Any]], label: str) -> Suite:
    """A suite from rows in memory (``movplan compare``'s runs, each with its planner)."""
    return Suite(label, Path("movplan compare"), [dict(r, family=family(r["scene"])) for r in rows])


def load_suite(folder: Path, label: str) -> Suite:
    try:
        runs = load_summary(folder)
    except RecorderError as exc:
        raise ReplayError(str(exc)) from None
    suite = Suite(label, folder)
    for (_scene, _seed), row in sorted(runs.items()):
        suite.rows.append(dict(row, planner=_planner(folder, row), family=family(row["scene"])))
    return suite


# ------------------------------------------------------------------------------ drawing


def _svg(width: float, height: float, body: list[str], title: str) -> str:
    return (
        f"<figure><figcaption>{html.escape(title)}</figcaption>"
        f'<svg xmlns="http://www.w3.org/2000/svg" class="plot" width="{width:.0f}" '
        f'height="{height:.0f}" viewBox="0 0 {width:.0f} {height:.0f}" '
        'font-family="Helvetica, Arial, sans-serif" font-size="11">'
        + "".join(body)
        + "</svg></figure>"
    )


def _bars(groups: list[tuple[str, list[tuple[float, str, str]]]], title: str, unit: str) -> str:
    """Horizontal bars: each group a label and its (value in 0..1, colour, tooltip) bars."""
    row_h, label_w, plot_w = 14, 190, 360
    height = 30 + sum(len(b) * row_h + 8 for _, b in groups)
    body, y = [], 20.0
    for label, bars in groups:
        body.append(f'<text x="4" y="{y + 11:.0f}">{html.escape(label)}</text>')
        for value, colour, tip in bars:
            w = max(0.0, min(1.0, value)) * plot_w
            body.append(
                f'<rect class="bar" x="{label_w}" y="{y:.0f}" width="{w:.1f}" height="{row_h - 3}" '
                f'fill="{colour}"><title>{html.escape(tip)}</title></rect>'
                f'<text x="{label_w + w + 4:.1f}" y="{y + 10:.0f}">{value:.0%}</text>'
            )
            y += row_h
        y += 8
    body.append(f'<text x="{label_w}" y="12" fill="#555">{html.escape(unit)}</text>')
    return _svg(label_w + plot_w + 60, height, body, title)


def _scale(lo: float, hi: float, log: bool) -> tuple[float, float, bool]:
    if log:
        lo, hi = math.log10(max(lo, 1e-6)), math.log10(max(hi, 1e-6))
    if hi - lo < 1e-12:
        hi = lo + 1.0
    return lo, hi, log


def _strip(
    scenes: list[str],
    series: list[tuple[str, dict[str, list[float | None]]]],
    title: str,
    unit: str,
    *,
    log: bool = False,
    box: bool = False,
) -> str:
    """Per scene (rows) and suite (colours): each value a dot (a box plot when ``box``),
    the median a tick."""
    values = [v for _, d in series for vs in d.values() for v in vs if v is not None]
    if not values:
        return f"<p>{html.escape(title)}: no values.</p>"
    lo, hi, log = _scale(min(values), max(values), log)
    label_w, plot_w, row_h = 190, 420, 16 * len(series) + 6

    def x(v: float) -> float:
        t = math.log10(max(v, 1e-6)) if log else v
        return label_w + (t - lo) / (hi - lo) * plot_w

    body = []
    for k in range(5):
        t = lo + (hi - lo) * k / 4
        v = 10**t if log else t
        xx = label_w + plot_w * k / 4
        body.append(
            f'<line x1="{xx:.1f}" y1="18" x2="{xx:.1f}" y2="{20 + row_h * len(scenes)}" '
            'stroke="#ddd"/>'
            f'<text x="{xx:.1f}" y="14" text-anchor="middle" fill="#555">{v:.3g}</text>'
        )
    for i, scene in enumerate(scenes):
        y0 = 22 + i * row_h
        body.append(f'<text x="4" y="{y0 + 12}">{html.escape(scene)}</text>')
        for j, (label, data) in enumerate(series):
            vs = [v for v in data.get(scene, []) if v is not None]
            y = y0 + 8 + j * 16
            colour = COLOURS[j % 2]
            if not vs:
                continue
            if box and len(vs) >= 2:
                q = statistics.quantiles(vs, n=4, method="inclusive")
                body.append(
                    f'<line x1="{x(min(vs)):.1f}" y1="{y}" x2="{x(max(vs)):.1f}" y2="{y}" '
                    f'stroke="{colour}"/>'
                    f'<rect class="box" x="{x(q[0]):.1f}" y="{y - 5}" '
                    f'width="{max(1.0, x(q[2]) - x(q[0])):.1f}" height="10" fill="{colour}" '
                    f'fill-opacity="0.3" stroke="{colour}"><title>{html.escape(label)}: '
                    f"quartiles {q[0]:.3g} {q[1]:.3g} {q[2]:.3g}</title></rect>"
                )
            else:
                for v in vs:
                    body.append(
                        f'<circle class="dot" cx="{x(v):.1f}" cy="{y}" r="2.5" fill="{colour}" '
                        f'fill-opacity="0.6"><title>{html.escape(label)}: {v:.4g}</title></circle>'
                    )
            med = statistics.median(vs)
            body.append(
                f'<line x1="{x(med):.1f}" y1="{y - 6}" x2="{x(med):.1f}" y2="{y + 6}" '
                f'stroke="{colour}" stroke-width="2"/>'
            )
    legend = " ".join(
        f'<tspan fill="{COLOURS[j % 2]}">&#9632; {html.escape(label)}</tspan>'
        for j, (label, _) in enumerate(series)
    )
    body.append(
        f'<text x="{label_w}" y="{28 + row_h * len(scenes)}">{legend} '
        f'<tspan fill="#555">({html.escape(unit)}{", log scale" if log else ""})</tspan></text>'
    )
    return _svg(label_w + plot_w + 40, 40 + row_h * len(scenes), body, title)


# ------------------------------------------------------------------------------ the page


def _by_scene(suite: Suite, key: str, planner: str | None = None) -> dict[str, list[float | None]]:
    out: dict[str, list[float | None]] = {}
    for r in suite.rows:
        if planner is not None and r["planner"] != planner:
            continue
        if key == "cost_over_bound":
            v = r.get("cost_over_bound") if r["status"] == "success" else None
        elif key == "local_calls":
            v = r.get("counters", {}).get("local_calls")
        else:
            v = r.get(key)
        out.setdefault(r["scene"], []).append(v)
    return out


def report_html(
    suites: list[Suite], *, filmstrips: dict[tuple[str, str, int], str] | None = None
) -> str:
    """The page for one suite, or two (A then B)."""
    from .diff import diff_suites, format_suite_diff

    films = filmstrips or {}
    parts: list[str] = []
    title = " vs ".join(f"{s.label} ({s.folder})" for s in suites)
    if len(suites) == 2:
        d = diff_suites(suites[0].folder, suites[1].folder)
        verdict = "equivalent or better" if d.ok else "REGRESSED: " + "; ".join(d.regressions)
        parts.append(
            f'<p class="verdict {"ok" if d.ok else "bad"}">movplan diff: {html.escape(verdict)}'
            f"</p><details><summary>diff</summary><pre>{html.escape(format_suite_diff(d))}"
            "</pre></details>"
        )
    # success per planner and family
    groups = []
    for planner in sorted({r["planner"] for s in suites for r in s.rows}):
        for fam in sorted({r["family"] for s in suites for r in s.rows}):
            bars = []
            for j, s in enumerate(suites):
                rs = [r for r in s.rows if r["planner"] == planner and r["family"] == fam]
                if rs:
                    ok = sum(r["status"] == "success" for r in rs)
                    bars.append((ok / len(rs), COLOURS[j], f"{s.label}: {ok}/{len(rs)} runs"))
            if bars:
                groups.append((f"{planner} / {fam}", bars))
    parts.append(_bars(groups, "Success rate per planner and scene family", "runs solved"))
    planners = sorted({r["planner"] for s in suites for r in s.rows})
    for planner in planners:
        scenes = sorted({r["scene"] for s in suites for r in s.rows if r["planner"] == planner})
        series = [(s.label, _by_scene(s, "cost_over_bound", planner)) for s in suites]
        parts.append(
            _strip(scenes, series, f"Cost over the lower bound ({planner})", "ratio", box=True)
        )
        series = [(s.label, _by_scene(s, "time_s", planner)) for s in suites]
        parts.append(_strip(scenes, series, f"Planning time ({planner})", "s", log=True))
        series = [(s.label, _by_scene(s, "local_calls", planner)) for s in suites]
        parts.append(_strip(scenes, series, f"Calls of the local planner ({planner})", "calls"))
    # failures
    rows = []
    for s in suites:
        others = [o for o in suites if o is not s]
        for r in s.rows:
            if r["status"] == "success":
                continue
            was_ok = any(
                o["scene"] == r["scene"] and o["seed"] == r["seed"] and o["status"] == "success"
                for other in others
                for o in other.rows
            )
            link = films.get((s.label, r["scene"], r["seed"]))
            log = html.escape(str(r.get("log", "")))
            cell = f'<a href="{html.escape(link)}">filmstrip</a>' if link else "-"
            cls = ' class="regression"' if was_ok and s is suites[-1] else ""
            rows.append(
                f"<tr{cls}><td>{html.escape(s.label)}</td><td>{html.escape(r['scene'])}</td>"
                f"<td>{r['seed']}</td><td>{html.escape(r['planner'])}</td>"
                f"<td>{html.escape(r['status'])}</td><td>{log}</td><td>{cell}</td></tr>"
            )
    parts.append(
        "<h2>Failures</h2>"
        + (
            "<table><tr><th>suite</th><th>scene</th><th>seed</th><th>planner</th>"
            "<th>status</th><th>log</th><th>render</th></tr>" + "".join(rows) + "</table>"
            if rows
            else "<p>None: every run succeeded.</p>"
        )
    )
    counts = " &middot; ".join(
        f"{html.escape(s.label)}: {len(s.rows)} runs, "
        f"{sum(r['status'] == 'success' for r in s.rows)} solved"
        for s in suites
    )
    return (
        "<!DOCTYPE html><html><head><meta charset='utf-8'>"
        f"<title>movplan report: {html.escape(title)}</title><style>"
        "body{font-family:Helvetica,Arial,sans-serif;margin:24px;color:#222}"
        "figure{margin:18px 0}figcaption{font-weight:bold;margin-bottom:4px}"
        ".verdict{padding:8px;border-radius:4px}.ok{background:#e6f4e6}.bad{background:#fde2e2}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px}"
        "tr.regression td{background:#fde2e2}"
        f"</style></head><body><h1>movplan report</h1><p>{html.escape(title)}</p>"
        f"<p>{counts}</p>" + "".join(parts) + "</body></html>\n"
    )


def render_failures(suites: list[Suite], out: Path) -> dict[tuple[str, str, int], str]:
    """The filmstrip of each failed run, next to the report (``<report>_files/``); the
    links the page gives them."""
    from movplan.files import write_atomic

    from .reader import read_log
    from .render import render_svg

    folder = out.with_name(out.stem + "_files")
    links: dict[tuple[str, str, int], str] = {}
    for s in suites:
        for r in s.rows:
            if r["status"] == "success" or not r.get("log"):
                continue
            try:
                svg = render_svg(read_log(s.folder / r["log"]))
            except ReplayError:
                continue
            folder.mkdir(exist_ok=True)
            name = f"{s.label}-{Path(r['log']).stem}.svg"
            write_atomic(folder / name, svg, force=True)
            links[(s.label, r["scene"], r["seed"])] = f"{folder.name}/{name}"
    return links
