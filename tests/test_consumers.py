"""Every event type is handled, or explicitly left to the fold, by every consumer: a new
event cannot be silently dropped by the validator, the renderer, the rerun view or the fold."""

from __future__ import annotations

from typing import Any

from movplan import MemorySink, load_scene, plan, resolve_params
from movplan.events import EVENT_TYPES
from movplan.run_state import HANDLED
from recorder.rerun_drawer import HANDLERS, RerunDrawer
from replay.render import DRAWN, FOLDED_ONLY
from replay.validate.walk import RULES

from .conftest import SCENES

ALL = set(EVENT_TYPES)


def test_the_fold_has_a_rule_for_every_event() -> None:
    assert set(HANDLED) == ALL


def test_the_rerun_drawer_draws_every_event() -> None:
    assert set(HANDLERS) == ALL


def test_the_validator_checks_every_event() -> None:
    assert set(RULES) == ALL


def test_the_renderer_draws_or_folds_every_event() -> None:
    assert DRAWN | FOLDED_ONLY == ALL
    assert not DRAWN & FOLDED_ONLY


class _Recording:
    """What the drawer sends, by entity path (a stand-in for rerun's recording stream)."""

    def __init__(self) -> None:
        self.paths: list[str] = []

    def set_time(self, *args: Any, **kwargs: Any) -> None:
        pass

    def log(self, path: str, *args: Any, **kwargs: Any) -> None:
        self.paths.append(path)

    def send_columns(self, path: str, *args: Any, **kwargs: Any) -> None:
        self.paths.append(path)


def test_a_voronoi_run_shows_its_diagram_in_rerun() -> None:
    scene = load_scene(SCENES / "examples" / "doorway.json")
    sink = MemorySink()
    plan(scene, resolve_params(scene.planner, global_planner="voronoi"), sink)
    rec = _Recording()
    drawer = RerunDrawer(rec, live=False)  # type: ignore[arg-type]
    for ev in sink.events:
        drawer.draw(ev)
    drawer.flush_series()
    assert "/world/voronoi/diagram" in rec.paths
    assert "/world/candidate" in rec.paths
    assert "/world/plan" in rec.paths
