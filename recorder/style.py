"""The look every view of a run shares (the rerun view and the SVG filmstrips): colours, the
shading by weight, the colouring by node cost."""

from __future__ import annotations

import math

Rgba = list[int]

#: darker is heavier; immovable objects are black
IMMOVABLE: Rgba = [0, 0, 0, 255]
ROBOT: Rgba = [30, 120, 255, 255]
TRAIL: Rgba = [30, 120, 255, 200]
START: Rgba = [30, 120, 255, 255]
GOAL: Rgba = [255, 140, 0, 255]
REACHED: Rgba = [30, 120, 255, 255]
CANDIDATE: Rgba = [40, 90, 230, 255]
EDGE: Rgba = [150, 150, 150, 90]
DELETED: Rgba = [220, 30, 30, 255]
#: an executed push (the executable mode)
PUSH: Rgba = [255, 120, 0, 255]
#: a pull's arrow: the push's hue turned to violet, so the two read apart
PULL: Rgba = [150, 80, 220, 255]
W_RECT: Rgba = [255, 120, 0, 255]
PLAN: Rgba = [200, 0, 120, 255]
VORONOI: Rgba = [0, 150, 140, 160]
#: where a movable stands wherever it can go (the executable mode's always-covered areas)
COVERED: Rgba = [184, 134, 11, 255]
#: the same, for the views drawn as SVG and Foxglove markers
COVERED_HEX = "#{:02x}{:02x}{:02x}".format(*COVERED[:3])


def weight_level(weight: float, w_min: float, w_max: float) -> int:
    """Grey level 0-255 by weight between the scene's lightest and heaviest movable objects,
    darker heavier; 0 (black) only for immovable ones, so the heaviest movable one stays
    clearly grey."""
    if not math.isfinite(weight):
        return 0
    x = 0.5 if w_max <= w_min else (weight - w_min) / (w_max - w_min)
    return int(205 - 115 * x)


def weight_rgba(weight: float, w_min: float, w_max: float) -> Rgba:
    level = weight_level(weight, w_min, w_max)
    return [level, level, level, 255]


def weight_hex(weight: float, w_min: float, w_max: float) -> str:
    level = weight_level(weight, w_min, w_max)
    return f"#{level:02x}{level:02x}{level:02x}"


def cost_colour(f: float, f_max: float) -> Rgba:
    """Green for cheap subgoals, red for dear ones (node cost f over the largest)."""
    x = 0.0 if f_max <= 0 else min(1.0, f / f_max)
    return [int(40 + 215 * x), int(180 - 150 * x), 60, 255]
