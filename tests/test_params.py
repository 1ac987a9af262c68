"""The planner's parameters are listed once (``PlanParams``'s knobs); every other list of
them is derived from it or held equal to it here."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import pytest

from movplan.errors import ParamsError
from movplan.params import (
    KNOBS,
    VORONOI_KNOBS,
    PlanParams,
    from_manifest,
    parse_param,
    planner_schema,
)
from movplan.scene import PLANNER_KEYS
from replay.reader import read_log

from .conftest import ROOT, SCENES


def test_the_scene_schema_planner_block_is_the_knobs() -> None:
    schema = json.loads((ROOT / "movplan" / "schemas" / "scene-1.schema.json").read_text())
    block = schema["properties"]["planner"]
    assert block["properties"] == planner_schema()["properties"]
    assert block["additionalProperties"] is False


def test_the_scene_loader_takes_every_parameter() -> None:
    assert {f.name for f in dataclasses.fields(PlanParams)} == PLANNER_KEYS == set(KNOBS)


def test_every_parameter_is_settable_from_the_command_line(tmp_path: Path) -> None:
    """One run with every parameter set through --param to a value other than its default:
    the log's manifest holds them all."""
    wanted = {
        "global_planner": "grid",
        "mode": "executable",
        "cell_size": 1.5,
        "samples_per_cell": 3,
        "seed": 7,
        "step": 0.06,
        "shove_step": 0.009,
        "contact_tolerance": 0.012,
        "shove_headings": 5,
        "min_advance_steps": 1,
        "max_local_calls": 40,
        "max_shove_depth": 4,
        "voronoi_spacing": 0.2,
        "voronoi_pocket": 1.5,
        "voronoi_paths": 4,
        "voronoi_candidates": "k-shortest",
        "voronoi_links": 2,
        "max_subtasks": 30,
        "manipulation": "push",
        "max_shove_rounds": 6,
        "max_slide_steps": 1500,
        "max_shove_steps": 1500,
    }
    assert set(wanted) == set(KNOBS)
    # the Voronoi planner's later knobs are recorded only in its runs: a second run has them
    voronoi = {"global_planner": "voronoi", "voronoi_candidates": "k-shortest"}
    for i, (run, recorded) in enumerate(
        [
            (wanted, {k: v for k, v in wanted.items() if k not in VORONOI_KNOBS}),
            (voronoi, {**PlanParams().manifest(), **voronoi}),
        ]
    ):
        out = tmp_path / f"run{i}.mcap"
        args = [f"--param={k}={v}" for k, v in run.items()]
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "movplan",
                "plan",
                str(SCENES / "paper" / "fig4.json"),
                *args,
                "--out",
                str(out),
            ],
            capture_output=True,
            text=True,
            check=False,
        )
        assert r.returncode in (0, 1), r.stderr
        manifest = read_log(out).manifest
        assert manifest is not None and manifest.params == recorded


def test_a_paper_mode_manifest_is_the_one_logs_had_before_the_mode(tmp_path: Path) -> None:
    """``mode`` is left out of a paper-mode manifest (the golden logs and every earlier log
    have none), and a manifest without it reads back as the paper's mode."""
    paper = PlanParams()
    assert not {"mode", "max_subtasks"} & set(paper.manifest())
    assert PlanParams(**paper.manifest()) == paper
    executable = paper.replace(mode="executable")
    assert executable.manifest()["mode"] == "executable"
    assert PlanParams(**executable.manifest()) == executable


def test_only_a_voronoi_manifest_records_how_its_candidates_follow() -> None:
    """A grid run's manifest is the one it had before ``voronoi_candidates``; a Voronoi
    run's records it, and a Voronoi manifest written before it (r0-r4) reads back as the
    k shortest paths those runs tested."""
    grid = PlanParams()
    assert "voronoi_candidates" not in grid.manifest()
    voronoi = grid.replace(global_planner="voronoi")
    assert voronoi.manifest()["voronoi_candidates"] == "distinct"
    assert from_manifest(voronoi.manifest()) == voronoi
    old = {k: v for k, v in voronoi.manifest().items() if k != "voronoi_candidates"}
    assert from_manifest(old).voronoi_candidates == "k-shortest"
    assert from_manifest(grid.manifest()) == grid


@pytest.mark.parametrize(
    ("text", "field"),
    [("nope=1", "nope"), ("seed", "seed"), ("seed=x", "seed"), ("cell_size=abc", "cell_size")],
)
def test_a_bad_param_names_its_field(text: str, field: str) -> None:
    with pytest.raises(ParamsError) as err:
        parse_param(text)
    assert err.value.field == field


@pytest.mark.parametrize("name", sorted(KNOBS))
def test_each_knob_refuses_a_value_of_the_wrong_kind(name: str) -> None:
    with pytest.raises(ParamsError, match=name):
        PlanParams(**{name: "not a value" if KNOBS[name].kind is not str else 3})
