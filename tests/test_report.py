"""The suite report (#20): one self-contained page whose plots are inline SVG, for one suite
or two side by side, with the failures linked to their filmstrips."""

from __future__ import annotations

import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

from .conftest import SCENES, movplan

FIG2 = str(SCENES / "paper" / "fig2.json")
FIG5 = str(SCENES / "paper" / "fig5.json")


class _Tags(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.append((tag, dict(attrs)))

    def handle_data(self, data: str) -> None:
        self.text.append(data)


@pytest.fixture(scope="module")
def suites(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("suites")
    a, b = root / "a", root / "b"
    # fig5 fails in the paper's mode: a failure to list and render
    assert movplan("suite", FIG2, FIG5, "--seeds", "0..1", "--out", str(a)).returncode == 0
    assert (
        movplan(
            "suite", FIG2, FIG5, "--seeds", "0..1", "--out", str(b), "-p", "shove_headings=1"
        ).returncode
        == 0
    )
    return a, b


def _parse(path: Path) -> _Tags:
    p = _Tags()
    p.feed(path.read_text())
    return p


def test_one_suite_gives_a_page_of_inline_plots(suites: tuple[Path, Path], tmp_path: Path) -> None:
    out = tmp_path / "report.html"
    r = movplan("report", str(suites[0]), "-o", str(out))
    assert r.returncode == 0, r.stderr
    page = _parse(out)
    svgs = [t for t, _ in page.tags if t == "svg"]
    assert len(svgs) == 4  # success, cost over bound, time, calls of L
    # nothing fetched at view time
    assert not [a for t, a in page.tags if t in ("script", "link", "img") and a.get("src", "")]
    text = " ".join(page.text)
    assert "Failures" in text and "fig5" in text
    links = [a["href"] for t, a in page.tags if t == "a" and a.get("href")]
    assert links and all((out.parent / str(h)).exists() for h in links)
    dots = [
        a
        for t, a in page.tags
        if t in ("circle", "rect") and a.get("class") in ("dot", "box", "bar")
    ]
    assert dots


def test_two_suites_side_by_side_with_the_diff_verdict(
    suites: tuple[Path, Path], tmp_path: Path
) -> None:
    out = tmp_path / "report.html"
    r = movplan("report", str(suites[0]), str(suites[1]), "-o", str(out), "--no-render")
    assert r.returncode == 0, r.stderr
    page = _parse(out)
    assert any(a.get("class", "").startswith("verdict") for t, a in page.tags if t == "p")
    colours = {a.get("fill") for t, a in page.tags if t == "rect" and a.get("class") == "bar"}
    assert colours == {"#1f5fd6", "#ff7f0e"}  # A and B, side by side


def test_bad_input_is_one_line(tmp_path: Path) -> None:
    r = movplan("report", str(tmp_path), "-o", str(tmp_path / "r.html"))
    assert r.returncode == 2 and "summary.json" in r.stderr and r.stderr.count("\n") == 1
    assert not (tmp_path / "r.html").exists()


@pytest.mark.skipif(
    shutil.which("chromium") is None,
    reason="needs Debian's chromium to open the page in a real browser (make report-check)",
)
def test_a_real_browser_renders_the_plots(suites: tuple[Path, Path], tmp_path: Path) -> None:
    out = tmp_path / "report.html"
    assert movplan("report", str(suites[0]), str(suites[1]), "-o", str(out)).returncode == 0
    r = subprocess.run(
        [
            "chromium",
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--enable-logging=stderr",
            "--dump-dom",
            out.resolve().as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert r.returncode == 0
    # success, then cost over the bound, time and calls of L for the one planner
    assert r.stdout.count("<svg") == 4
    assert r.stdout.count('class="dot"') > 0 and r.stdout.count('class="bar"') == 2
    assert "Uncaught" not in r.stderr and "CONSOLE" not in r.stderr


def test_compare_writes_the_same_report(tmp_path: Path) -> None:
    out = tmp_path / "compare.html"
    r = movplan("compare", FIG2, "--repeats", "1", "--report", str(out))
    assert r.returncode == 0, r.stderr
    page = _parse(out)
    text = " ".join(page.text)
    assert "grid / fig" in text and "voronoi / fig" in text
    # success, then cost over the bound, time and calls per planner: both solve fig2
    assert len([t for t, _ in page.tags if t == "svg"]) == 7
    assert "no values" not in text
    # neither solves fig5: its costs over the bound have no value to plot, and it says so
    out5 = tmp_path / "compare5.html"
    r = movplan("compare", FIG5, "--repeats", "1", "--report", str(out5))
    assert r.returncode == 0, r.stderr
    page = _parse(out5)
    text = " ".join(page.text)
    assert len([t for t, _ in page.tags if t == "svg"]) == 5
    for planner in ("grid", "voronoi"):
        assert f"Cost over the lower bound ({planner}): no values." in text
