"""Re-import the namosim scenarios: ``python scenes/bench/import_namosim.py``.

Reads ``scenes/sources/namosim/*.svg`` (namosim's own scenario files, MIT, as published) with
the default import rules and writes ``scenes/bench/namosim/<name>.json`` for each one the
importer accepts; the ones it refuses are printed with the reason and written nowhere.
``tests/test_namosim.py`` holds the written files equal to a fresh import.
"""

from __future__ import annotations

import json
from pathlib import Path

from movplan.errors import SceneError
from movplan.scene import import_namosim_scene

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    out = ROOT / "bench" / "namosim"
    out.mkdir(exist_ok=True)
    for old in out.glob("*.json"):
        old.unlink()
    for svg in sorted((ROOT / "sources" / "namosim").glob("*.svg")):
        try:
            doc, _scene = import_namosim_scene(svg.read_bytes(), svg.name)
        except SceneError as exc:
            print(f"refused {svg.name}: {exc.problems[0]}")
            continue
        (out / f"{svg.stem}.json").write_text(json.dumps(doc, indent=1) + "\n")
        print(f"wrote {svg.stem}.json: {len(doc['objects'])} objects")


if __name__ == "__main__":
    main()
