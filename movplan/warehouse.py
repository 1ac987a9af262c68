"""Seeded random warehouses: the benchmark scenes.

Rows of immovable shelves with aisles, and movable crates (boxes and triangles, some L-shaped
pairs of boxes) scattered on a jittered grid of slots so that nothing overlaps.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def _box(cx: float, cy: float, w: float, h: float, angle: float) -> list[list[float]]:
    c, s = math.cos(angle), math.sin(angle)
    pts = [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]
    return [[round(cx + c * x - s * y, 4), round(cy + s * x + c * y, 4)] for x, y in pts]


def _overlaps(
    parts: list[list[list[float]]], slot: tuple[int, int], shapes: dict[tuple[int, int], Any]
) -> bool:
    """Whether the crate ``parts`` overlaps a crate of a slot next to ``slot``; if not, it
    is recorded there."""
    import shapely

    crate = shapely.unary_union([shapely.Polygon(p) for p in parts])
    i, j = slot
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            other = shapes.get((i + di, j + dj))
            if other is not None and crate.intersection(other).area > 1e-12:
                return True
    shapes[slot] = crate
    return False


def make_warehouse(size: float = 50.0, movable: int = 200, seed: int = 0) -> dict[str, Any]:
    """A ``movplan.scene/1`` document: a ``size`` x ``size`` warehouse with ``movable`` crates."""
    rng = np.random.default_rng(seed)
    objects: list[dict[str, Any]] = []
    # shelves: every 10 m a row of immovable shelves, broken by aisles every 8 m
    taken: list[tuple[float, float, float, float]] = []
    y = 8.0
    k = 0
    while y < size - 6:
        x = 3.0
        while x < size - 5:
            length = float(rng.uniform(3.0, 5.0))
            if x + length > size - 3:
                break
            objects.append(
                {
                    "id": f"shelf-{k}",
                    "movable": False,
                    "parts": [[[x, y], [x + length, y], [x + length, y + 1.0], [x, y + 1.0]]],
                }
            )
            taken.append((x - 0.2, y - 0.2, x + length + 0.2, y + 1.2))
            k += 1
            x += length + float(rng.uniform(2.0, 3.0))
        y += 10.0
    slot = size / math.ceil(math.sqrt(movable * 2.2))
    slots = [
        (i * slot + slot / 2, j * slot + slot / 2)
        for i in range(int(size / slot))
        for j in range(int(size / slot))
    ]
    order = rng.permutation(len(slots))
    start, goal = (1.0, 1.0), (size - 1.0, size - 1.0)
    placed = 0
    per_row = int(size / slot)
    # the crates placed so far by slot: the jitter and the rotation can reach a neighbour's
    # slot, so each new crate is checked against the crates of the slots around its own
    shapes: dict[tuple[int, int], Any] = {}
    for idx in order:
        if placed >= movable:
            break
        cx, cy = slots[int(idx)]
        cx += float(rng.uniform(-0.15, 0.15)) * slot
        cy += float(rng.uniform(-0.15, 0.15)) * slot
        half = 0.45 * slot
        if any(
            x0 - half < cx < x1 + half and y0 - half < cy < y1 + half for x0, y0, x1, y1 in taken
        ):
            continue
        if min(math.dist((cx, cy), start), math.dist((cx, cy), goal)) < slot + 1.0:
            continue
        if not (half + 0.1 < cx < size - half - 0.1 and half + 0.1 < cy < size - half - 0.1):
            continue
        kind = rng.random()
        w = float(rng.uniform(0.4, 0.62)) * slot
        h = float(rng.uniform(0.3, 0.62)) * slot
        angle = float(rng.uniform(0, math.pi))
        if kind < 0.6:
            parts = [_box(cx, cy, w, h, angle)]
        elif kind < 0.85:
            r = 0.3 * slot
            a0 = angle
            parts = [
                [
                    [round(cx + r * math.cos(a0 + t), 4), round(cy + r * math.sin(a0 + t), 4)]
                    for t in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)
                ]
            ]
        else:
            # an L: two boxes sharing an edge
            a = 0.55 * slot
            b = 0.22 * slot
            x0, y0 = cx - a / 2, cy - a / 2
            parts = [
                [[x0, y0], [x0 + a, y0], [x0 + a, y0 + b], [x0, y0 + b]],
                [[x0, y0 + b], [x0 + b, y0 + b], [x0 + b, y0 + a], [x0, y0 + a]],
            ]
            parts = [[[round(p, 4) for p in v] for v in part] for part in parts]
        here = divmod(int(idx), per_row)
        if _overlaps(parts, here, shapes):
            # every random draw of this slot is made, so the crates after it do not change
            continue
        objects.append(
            {
                "id": f"crate-{placed}",
                "weight": round(float(rng.uniform(0.5, 6.0)), 2),
                "parts": parts,
            }
        )
        placed += 1
    return {
        "format": "movplan.scene/1",
        "name": f"warehouse-{int(size)}m-{movable}-s{seed}",
        "description": f"Random warehouse ({size} m, {placed} movable crates, seed {seed}), "
        "made by movplan.warehouse.make_warehouse.",
        "workspace": {"min": [0, 0], "max": [size, size]},
        "robot": {"radius": 0.4, "start": list(start), "goal": list(goal), "push_capacity": 12},
        "objects": objects,
        "planner": {"cell_size": 1.0, "samples_per_cell": 8, "seed": seed},
    }
