"""Planner parameters: defaults, scene overrides, then command-line overrides."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from .errors import ParamsError


@dataclass(frozen=True, slots=True)
class Knob:
    """What a parameter takes: its type and bounds (and, for text, its choices). Every list
    of the parameters (the scene schema's planner block, the CLI's ``--param``, the docs'
    table) is derived from these."""

    kind: type
    help: str
    minimum: float | None = None
    #: the minimum itself is excluded (``> minimum``, not ``>=``)
    exclusive: bool = False
    maximum: float | None = None
    choices: tuple[str, ...] = ()

    def check(self, name: str, v: Any) -> None:
        if self.kind is str:
            if v not in self.choices:
                options = " or ".join(repr(c) for c in self.choices)
                raise ParamsError(name, f"must be {options}, got {v!r}")
            return
        if self.kind is int:
            # within 64 bits: what every JSON reader of a log gives back as an integer
            ok = isinstance(v, int) and not isinstance(v, bool)
            what = "an integer"
            if ok and abs(v) > 2**63 - 1:
                raise ParamsError(name, "integer too large (beyond 64 bits)")
        else:
            ok = isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
            what = "a number"
        lo, hi = self.minimum, self.maximum
        if ok and lo is not None:
            ok = v > lo if self.exclusive else v >= lo
        if not ok:
            bound = "" if lo is None else f" {'>' if self.exclusive else '>='} {lo:g}"
            raise ParamsError(name, f"must be {what}{bound}, got {v!r}")
        if hi is not None and v > hi:
            raise ParamsError(name, f"must be at most {hi:g}, got {v!r}")

    def json_schema(self) -> dict[str, Any]:
        if self.kind is str:
            return {"enum": list(self.choices)}
        out: dict[str, Any] = {"type": "integer" if self.kind is int else "number"}
        if self.minimum is not None:
            key = "exclusiveMinimum" if self.exclusive else "minimum"
            out[key] = int(self.minimum) if self.kind is int else self.minimum
        if self.maximum is not None:
            out["maximum"] = int(self.maximum) if self.kind is int else self.maximum
        return out


def _knob(default: Any, kind: type, help: str, **bounds: Any) -> Any:
    return field(default=default, metadata={"knob": Knob(kind, help, **bounds)})


POSITIVE = {"minimum": 0, "exclusive": True}
#: the paper's planner, and the mode beyond it
PAPER_MODE, EXECUTABLE_MODE = "chen-hwang", "executable"
#: the knobs only the executable mode reads (and only its manifests record)
EXECUTABLE_KNOBS = ("mode", "max_subtasks", "manipulation")
#: what the executable mode's robot may do to an object: push it, or push and pull it (the
#: Moghaddam & Masehian benchmark's assumption: "objects can be pulled or pushed, but not
#: rotated")
MANIPULATIONS = ("push-pull", "push")
AT_LEAST_ONE = {"minimum": 1}
#: how the Voronoi planner picks a diagram's next candidate path after one fails
VORONOI_CANDIDATES = ("distinct", "k-shortest")
#: the knobs only the Voronoi planner reads (and only its manifests record)
VORONOI_KNOBS = ("voronoi_candidates",)


@dataclass(frozen=True, slots=True)
class PlanParams:
    """Every knob of the planner. Budgets count iterations, never seconds."""

    global_planner: str = _knob(
        "grid",
        str,
        "the global planner: grid (Section 3.1) or voronoi (Section 3.3)",
        choices=("grid", "voronoi"),
    )
    mode: str = _knob(
        PAPER_MODE,
        str,
        "chen-hwang: the paper's planner, objects moved by the rectangle W (Section 3); "
        "executable: a task level that clears the route's blockers with pushes the robot "
        "drives (docs/executable-mode.md); global_planner is the paper mode's",
        choices=(PAPER_MODE, EXECUTABLE_MODE),
    )
    cell_size: float = _knob(
        1.0,
        float,
        "side of the square cells of the grid (voronoi: the largest gap between "
        "the subgoals a path is cut into)",
        **POSITIVE,
    )
    samples_per_cell: int = _knob(
        8,
        int,
        "random positions drawn per cell; the one of least node cost f is its subgoal",
        **AT_LEAST_ONE,
    )
    seed: int = _knob(0, int, "seed of the run's numpy Generator, its only randomness", minimum=0)
    step: float = _knob(0.05, float, "slide's step length for the robot", **POSITIVE)
    shove_step: float = _knob(
        0.01,
        float,
        "shove_aside's step length for objects; at most contact_tolerance",
        **POSITIVE,
    )
    contact_tolerance: float = _knob(
        0.01,
        float,
        "how deep an object may penetrate another (or the robot, or the border) "
        "before the penetrated one must move: the paper's contact model",
        **POSITIVE,
    )
    shove_headings: int = _knob(
        7,
        int,
        "headings shove_aside tries per step: 1 is the paper's pure gradient; more "
        "adds 30, 60 and 90 degrees off it",
        minimum=1,
        maximum=7,
    )
    min_advance_steps: int = _knob(
        2,
        int,
        "partial clearing: shove again only if slide advanced more steps than this",
        minimum=0,
    )
    max_local_calls: int = _knob(
        2000, int, "budget: calls of L before budget_exhausted", **AT_LEAST_ONE
    )
    max_shove_depth: int = _knob(6, int, "deepest shove_aside recursion", **AT_LEAST_ONE)
    voronoi_spacing: float = _knob(
        0.15, float, "voronoi: spacing of the samples along object outlines", **POSITIVE
    )
    voronoi_pocket: float = _knob(
        1.0,
        float,
        "voronoi: pockets of concave objects are kept from this many robot radii of clearance",
        **POSITIVE,
    )
    voronoi_paths: int = _knob(
        6, int, "voronoi: candidate paths tested per diagram", **AT_LEAST_ONE
    )
    voronoi_candidates: str = _knob(
        "distinct",
        str,
        "voronoi: how a diagram's candidate paths follow each other: distinct (each the "
        "shortest path avoiding the diagram edges where L failed before, on this diagram or an "
        "earlier one) or k-shortest (Yen's k shortest simple paths, in order of length)",
        choices=VORONOI_CANDIDATES,
    )
    voronoi_links: int = _knob(
        3, int, "voronoi: diagram nodes s and t are joined to", **AT_LEAST_ONE
    )
    max_subtasks: int = _knob(
        150,
        int,
        "executable mode: budget of subtasks (task states expanded) before budget_exhausted",
        **AT_LEAST_ONE,
    )
    manipulation: str = _knob(
        "push-pull",
        str,
        "executable mode: 'push-pull' (the robot holds an object and drags it too) or 'push'",
        choices=MANIPULATIONS,
    )
    max_shove_rounds: int = _knob(
        12, int, "slide/shove_aside rounds inside one local move", **AT_LEAST_ONE
    )
    max_slide_steps: int = _knob(2000, int, "slide steps inside one slide call", **AT_LEAST_ONE)
    max_shove_steps: int = _knob(
        2000, int, "steps one object may take in one shove_aside call", **AT_LEAST_ONE
    )

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            f.metadata["knob"].check(f.name, getattr(self, f.name))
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

    def manifest(self) -> dict[str, Any]:
        """The parameters as a run's manifest records them: the executable mode's knobs
        (``EXECUTABLE_KNOBS``) only in its runs, so a paper-mode manifest is the one every
        log before the mode had (a manifest without ``mode`` reads back as the paper's); the
        Voronoi planner's later knobs (``VORONOI_KNOBS``) only in its runs, so a grid run's
        manifest is unchanged."""
        out = self.to_dict()
        if out["mode"] == PAPER_MODE:
            for k in EXECUTABLE_KNOBS:
                del out[k]
        if self.mode != PAPER_MODE or self.global_planner != "voronoi":
            for k in VORONOI_KNOBS:
                del out[k]
        return out


def from_manifest(recorded: dict[str, Any]) -> PlanParams:
    """The parameters a run's manifest records. An executable-mode manifest written before
    ``manipulation`` (log format r2, r3) is of a robot that only pushed; a Voronoi run's
    written before ``voronoi_candidates`` (r0-r4) tested Yen's k shortest paths."""
    values = dict(recorded)
    if values.get("mode") == EXECUTABLE_MODE:
        values.setdefault("manipulation", "push")
    elif values.get("global_planner") == "voronoi":
        values.setdefault("voronoi_candidates", "k-shortest")
    return PlanParams(**values)


def resolve_params(scene_planner: dict[str, Any], **overrides: Any) -> PlanParams:
    """Defaults, then the scene's ``planner`` block, then explicit overrides."""
    base = PlanParams()
    try:
        return base.replace(**scene_planner).replace(**overrides)
    except TypeError as exc:
        raise ParamsError("planner", str(exc)) from None


#: every parameter, with what it takes, in declaration order
KNOBS: dict[str, Knob] = {f.name: f.metadata["knob"] for f in dataclasses.fields(PlanParams)}
PARAM_NAMES: frozenset[str] = frozenset(KNOBS)


def planner_schema() -> dict[str, Any]:
    """The scene schema's ``planner`` block, derived from the knobs."""
    return {
        "type": "object",
        "additionalProperties": False,
        "properties": {name: k.json_schema() for name, k in KNOBS.items()},
    }


def parse_param(text: str) -> tuple[str, Any]:
    """``name=value`` from the command line, the value read as the parameter's type."""
    name, sep, raw = text.partition("=")
    name = name.strip().replace("-", "_")
    if not sep or name not in KNOBS:
        known = ", ".join(KNOBS)
        raise ParamsError(name or text, f"expected NAME=VALUE with NAME one of {known}")
    kind = KNOBS[name].kind
    try:
        value: Any = kind(raw.strip()) if kind is not float else float(raw.strip())
    except ValueError:
        raise ParamsError(name, f"expected {kind.__name__}, got {raw!r}") from None
    return name, value
