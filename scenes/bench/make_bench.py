"""Regenerate the benchmark warehouses: ``python scenes/bench/make_bench.py``.

Seeded, so the files it writes are the files checked in; a change to the generator shows up
as a diff of these scenes in review.
"""

from __future__ import annotations

import json
from pathlib import Path

from movplan.warehouse import make_warehouse

#: (side in metres, movable crates, seed)
SIZES = [(10, 10, 0), (20, 40, 1), (30, 80, 2), (40, 140, 3), (50, 200, 4)]


def main() -> None:
    here = Path(__file__).resolve().parent
    for size, movable, seed in SIZES:
        doc = make_warehouse(float(size), movable, seed=seed)
        doc["name"] = f"warehouse-{size}m-{movable}"
        out = here / f"warehouse-{size}m-{movable}.json"
        out.write_text(json.dumps(doc, indent=1) + "\n")
        print(f"wrote {out.name}: {len(doc['objects'])} objects")


if __name__ == "__main__":
    main()
