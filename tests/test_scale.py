"""The scale bench's arithmetic and its flags (its figures are benchmarks, not tests)."""

from __future__ import annotations

import subprocess
import sys

from hypothesis import given
from hypothesis import strategies as st

from movplan.scale import fit


@given(st.floats(-2.0, 3.0), st.floats(0.1, 100.0))
def test_the_fit_recovers_a_power_law(exponent: float, c: float) -> None:
    xs = [10.0, 100.0, 1000.0, 5000.0]
    assert abs(fit(xs, [c * x**exponent for x in xs]) - exponent) < 1e-9


def test_bench_scale_refuses_an_unknown_planner() -> None:
    r = subprocess.run(
        [sys.executable, "-m", "movplan", "bench", "--scale", "--planner", "astar"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 2 and "--planner" in r.stderr and "Traceback" not in r.stderr
