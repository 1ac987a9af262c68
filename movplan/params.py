"""Planner parameters: defaults, scene overrides, then command-line overrides."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from .errors import ParamsError


@dataclass(frozen=True, slots=True)
class PlanParams:
    """Every knob of the planner. Budgets count iterations, never seconds."""

    #: the global planner: "grid" (Section 3.1) or "voronoi" (Section 3.3)
    global_planner: str = "grid"
    #: side of the square cells of the global planner's grid (and, for voronoi, the
    #: largest gap between the subgoals a path is cut into)
    cell_size: float = 1.0
    #: random positions drawn per cell; the one with the lowest node cost f becomes the subgoal
    samples_per_cell: int = 8
    #: seed of the run's numpy Generator, the only source of randomness
    seed: int = 0
    #: slide's step length for the robot
    step: float = 0.05
    #: shove_aside's step length for objects; at most contact_tolerance so that one step can
    #: never penetrate further than the tolerance allows
    shove_step: float = 0.01
    #: how deep an object may penetrate another (or the robot, or the border) before the
    #: penetrated one must move: the paper's model of contact
    contact_tolerance: float = 0.01
    #: headings shove_aside tries per step: 1 is the paper's pure gradient step; more adds
    #: headings at 30, 60 and 90 degrees off it that still increase d(B, W)
    shove_headings: int = 7
    #: partial clearing: shove again only if slide advanced more than this many steps
    min_advance_steps: int = 2
    #: budget: calls of the local planner L before giving up with budget_exhausted
    max_local_calls: int = 2000
    #: deepest shove_aside recursion
    max_shove_depth: int = 6
    #: voronoi: spacing of the samples along object outlines the diagram is built from
    voronoi_spacing: float = 0.15
    #: voronoi: same-object edges are kept (pockets of concave objects) from this many
    #: robot radii of clearance
    voronoi_pocket: float = 1.0
    #: voronoi: candidate paths (k shortest) tested per diagram
    voronoi_paths: int = 6
    #: voronoi: diagram nodes s and t are joined to
    voronoi_links: int = 3
    #: slide/shove_aside rounds inside one local move
    max_shove_rounds: int = 12
    #: slide steps inside one slide call
    max_slide_steps: int = 2000
    #: steps one object may take in one shove_aside call
    max_shove_steps: int = 2000

    def __post_init__(self) -> None:
        if self.global_planner not in ("grid", "voronoi"):
            raise ParamsError(
                "global_planner", f"must be 'grid' or 'voronoi', got {self.global_planner!r}"
            )
        for name in (
            "cell_size",
            "step",
            "shove_step",
            "contact_tolerance",
            "voronoi_spacing",
            "voronoi_pocket",
        ):
            v = getattr(self, name)
            if not isinstance(v, int | float) or isinstance(v, bool) or not v > 0:
                raise ParamsError(name, f"must be a number > 0, got {v!r}")
        for name in (
            "samples_per_cell",
            "shove_headings",
            "voronoi_paths",
            "voronoi_links",
            "max_local_calls",
            "max_shove_depth",
            "max_shove_rounds",
            "max_slide_steps",
            "max_shove_steps",
        ):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                raise ParamsError(name, f"must be an integer >= 1, got {v!r}")
        for name in ("seed", "min_advance_steps"):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 0:
                raise ParamsError(name, f"must be an integer >= 0, got {v!r}")
        if self.shove_headings > 7:
            raise ParamsError("shove_headings", f"must be at most 7, got {self.shove_headings}")
        if self.shove_step > self.contact_tolerance:
            raise ParamsError(
                "shove_step",
                f"must not exceed contact_tolerance ({self.contact_tolerance}), "
                f"got {self.shove_step}",
            )

    def replace(self, **changes: Any) -> PlanParams:
        """A copy with ``changes`` applied; ``None`` values leave a field as it is."""
        return dataclasses.replace(self, **{k: v for k, v in changes.items() if v is not None})

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def resolve_params(scene_planner: dict[str, Any], **overrides: Any) -> PlanParams:
    """Defaults, then the scene's ``planner`` block, then explicit overrides."""
    base = PlanParams()
    try:
        return base.replace(**scene_planner).replace(**overrides)
    except TypeError as exc:
        raise ParamsError("planner", str(exc)) from None
