"""Re-record the golden logs after an intended behaviour change:
``python tests/golden/regenerate.py``. Review the summary diff before committing."""

from __future__ import annotations

import json
from pathlib import Path

from movplan import load_scene, resolve_params
from recorder.record import record_plan
from replay.info import summarize
from replay.reader import read_log

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
GOLDEN = {
    "fig2": "scenes/paper/fig2.json",
    "fig4": "scenes/paper/fig4.json",
    "doorway": "scenes/examples/doorway.json",
}


def expected_summary(log_path: Path) -> dict[str, object]:
    """What a golden log's summary must stay: wall clock and environment left out."""
    info = summarize(read_log(log_path))
    info.pop("source")
    info.pop("library")
    info.pop("planning_time_s", None)
    manifest = info.get("manifest")
    if isinstance(manifest, dict):
        manifest.pop("movplan_version")
        manifest.pop("libraries")
    return info


def main() -> None:
    for name, scene_path in GOLDEN.items():
        scene = load_scene(ROOT / scene_path)
        out = HERE / f"{name}.mcap"
        out.unlink(missing_ok=True)
        record_plan(scene, resolve_params(scene.planner), out)
        (HERE / f"{name}.summary.json").write_text(
            json.dumps(expected_summary(out), indent=2, sort_keys=True) + "\n"
        )
        print(f"recorded {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
