"""The one comparator: a value equals itself, a change is found with its path, tolerances
hold, and a boolean is never taken for a number."""

from __future__ import annotations

from typing import Any

from hypothesis import given
from hypothesis import strategies as st

from movplan.compare import first_difference
from movplan.events import ObjectMotion, RobotMotion

json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=5),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=3), inner, max_size=4)
    ),
    max_leaves=20,
)


@given(json_values)
def test_a_value_equals_itself(v: Any) -> None:
    assert first_difference(v, v) is None


@given(st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=5), st.data())
def test_a_changed_number_is_found_with_its_path(xs: list[float], data: st.DataObject) -> None:
    i = data.draw(st.integers(0, len(xs) - 1))
    ys = list(xs)
    ys[i] = xs[i] + 1.0
    d = first_difference({"run": xs}, {"run": ys})
    assert d is not None and d.where == f"run[{i}]"
    assert first_difference({"run": xs}, {"run": ys}, atol=1.5) is None


def test_booleans_are_not_numbers_and_ignored_keys_are_skipped() -> None:
    assert first_difference(True, 1) is not None
    assert first_difference({"t": 1.0, "x": 2}, {"t": 9.0, "x": 2}, ignore=frozenset({"t"})) is None


def test_dataclasses_compare_by_field() -> None:
    a = (RobotMotion(((0.0, 0.0), (1.0, 0.0))), ObjectMotion("box", ((0.0, 0.0), (0.5, 0.0))))
    b = (RobotMotion(((0.0, 0.0), (1.0, 0.0))), ObjectMotion("box", ((0.0, 0.0), (0.5, 1e-12))))
    assert first_difference(a, b, atol=1e-9) is None
    d = first_difference(a, b)
    assert d is not None and d.where == "[1].path[1][1]"
    assert first_difference(a[0], a[1]) is not None
