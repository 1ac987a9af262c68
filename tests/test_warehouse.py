"""The warehouse generator makes only scenes its loader accepts (#19): nothing overlaps, at
every size, density and seed."""

from __future__ import annotations

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from movplan.scene import parse_scene
from movplan.warehouse import make_warehouse


@settings(max_examples=40, deadline=None)
@given(st.integers(8, 60), st.floats(0.02, 0.35), st.integers(0, 10_000))
@example(100, 0.2, 0)  # 100 m, 2,000 crates, seed 0: a crate overlapped crate-384
@example(150, 1500 / 150**2, 2)  # 150 m, 1,500 crates, seed 2: overlapped crate-134
def test_every_generated_warehouse_loads(size: int, density: float, seed: int) -> None:
    movable = max(1, round(density * size * size))
    doc = make_warehouse(float(size), movable, seed)
    scene = parse_scene(doc)
    crates = [o for o in scene.objects if o.movable]
    assert len(crates) <= movable


@pytest.mark.parametrize("seed", [0, 1])
def test_a_seed_gives_the_same_warehouse(seed: int) -> None:
    assert make_warehouse(30.0, 80, seed) == make_warehouse(30.0, 80, seed)
