"""Random scenes with thin immovable walls, planned with large steps: the planner never
sweeps through a wall, and what it plans agrees with an independent shapely sweep (each
piece of the robot's path buffered by its radius, against the walls)."""

from __future__ import annotations

from typing import Any

import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from movplan import SceneError, parse_scene, plan, resolve_params
from recorder.mcap_sink import McapSink
from replay.reader import read_log
from replay.validate import validate


@st.composite
def walled_scenes(draw: st.DrawFn) -> dict[str, Any]:
    walls = []
    for i in range(draw(st.integers(1, 3))):
        x = draw(st.floats(2.0, 8.0))
        y0 = draw(st.floats(-1.0, 3.0))
        y1 = draw(st.floats(y0 + 1.0, 7.0))
        t = draw(st.sampled_from([0.02, 0.05, 0.1]))
        walls.append(
            {
                "id": f"wall{i}",
                "movable": False,
                "parts": [[[x, y0], [x + t, y0], [x + t, y1], [x, y1]]],
            }
        )
    return {
        "format": "movplan.scene/1",
        "name": "walls",
        "workspace": {"min": [0.0, 0.0], "max": [10.0, 6.0]},
        "robot": {"radius": 0.3, "start": [0.6, 3.0], "goal": [9.4, 3.0]},
        "objects": walls,
    }


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(doc=walled_scenes(), step=st.sampled_from([0.5, 2.0, 10.0]))
def test_large_steps_never_tunnel(doc: dict[str, Any], step: float, tmp_path_factory: Any) -> None:
    try:
        scene = parse_scene(doc)
    except SceneError:
        assume(False)  # walls drawn overlapping
    params = resolve_params(scene.planner, step=step, max_local_calls=200)
    log = tmp_path_factory.mktemp("t") / "run.mcap"
    with McapSink(log) as sink:
        result = plan(scene, params, sink)
    walls = [shapely.Polygon(o.parts[0]) for o in scene.objects]
    for m in result.motions:
        for a, b in zip(m.path[:-1], m.path[1:], strict=True):
            seg = shapely.LineString([a, b]) if a != b else shapely.Point(a)
            for wall in walls:
                assert not seg.intersects(wall), (a, b)
                assert 0.3 - seg.distance(wall) <= params.contact_tolerance + 1e-7
    report = validate(read_log(log))
    assert report.ok, [str(v) for v in report.violations]
