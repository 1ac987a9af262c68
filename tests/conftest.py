"""Shared strategies and helpers."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from hypothesis import settings
from hypothesis import strategies as st

from movplan.geometry import convex_hull

# CI replays the same examples every run, so a red build is a regression, not a new draw;
# at a desk, hypothesis keeps exploring
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
PAPER = sorted((SCENES / "paper").glob("fig*.json"))


def movplan(
    *args: str, cwd: Path | None = None, env: dict[str, str] | None = None, timeout: float = 600
) -> subprocess.CompletedProcess[str]:
    """The ``movplan`` command line run in a fresh interpreter, as a user runs it: its exit
    code and output."""
    return subprocess.run(
        [sys.executable, "-m", "movplan", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=timeout,
        check=False,
    )


def movplan_process(*args: str) -> subprocess.Popen[str]:
    """The ``movplan`` command line started in a fresh interpreter, for a test that signals
    it while it runs."""
    return subprocess.Popen(
        [sys.executable, "-m", "movplan", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def coord(size: float) -> st.SearchStrategy[float]:
    # coordinates like 1e-124 beside 1.0 break the oracle (GEOS overlay), not the code
    # under test; micrometre resolution keeps the oracle trustworthy
    return st.floats(-size, size, allow_subnormal=False).map(lambda x: round(x, 6))


@st.composite
def convex_polygons(draw: st.DrawFn, center: float = 3.0, size: float = 2.0) -> np.ndarray:
    """A random convex polygon: the hull of random points, with a real area."""
    n = draw(st.integers(3, 8))
    coords = draw(st.lists(st.tuples(coord(size), coord(size)), min_size=n, max_size=n))
    cx = draw(coord(center))
    cy = draw(coord(center))
    shift = np.array([cx, cy])
    hull = convex_hull(np.array(coords) + shift)
    if len(hull) < 3:
        hull = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]) + shift
    x, y = hull[:, 0], hull[:, 1]
    area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))
    if area < 0.05:
        hull = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]) + shift
    return hull
