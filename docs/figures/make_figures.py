"""Regenerate the README's pictures of the paper scenes: ``make figures``.

Plans each scene of ``scenes/paper``, records the run, and renders the log (the log alone:
the same path any user's run takes) to ``docs/figures/<scene>.svg``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from movplan import load_scene, resolve_params
from recorder.record import record_plan
from replay.reader import read_log
from replay.render import render_svg

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        for path in sorted((ROOT / "scenes" / "paper").glob("fig*.json")):
            scene = load_scene(path)
            log = Path(tmp) / f"{scene.name}.mcap"
            record_plan(scene, resolve_params(scene.planner), log)
            out = HERE / f"{scene.name}.svg"
            out.write_text(render_svg(read_log(log)))
            print(f"wrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
