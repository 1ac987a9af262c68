"""Draw a Foxglove view's last scene as Foxglove's 3D panel would from above:
``python -m docs.foxglove_preview VIEW.mcap OUT.png``.

No headless Foxglove runs here, so this draws the SceneUpdate primitives themselves (each
entity's last state: triangles filled, lines stroked, spheres and cylinders as disks, every
pose applied), to show what a user should expect to see.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from mcap.reader import make_reader


def _rgba(c: Any) -> str:
    return f"rgba({int(c.r * 255)},{int(c.g * 255)},{int(c.b * 255)},{c.a:.2f})"


def preview_svg(view: Path, px: int = 700) -> str:
    entities: dict[str, Any] = {}
    with view.open("rb") as f:
        for schema, _channel, message in make_reader(f).iter_messages():
            if schema is not None and schema.name == "foxglove.SceneUpdate":
                for e in SceneUpdate.FromString(message.data).entities:
                    entities[e.id] = e
    border = entities["border"].lines[0].points
    xs, ys = [p.x for p in border], [p.y for p in border]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    k = px / max(x1 - x0, y1 - y0)
    w, h = (x1 - x0) * k + 20, (y1 - y0) * k + 20

    def pt(x: float, y: float) -> str:
        return f"{10 + (x - x0) * k:.2f},{10 + (y1 - y) * k:.2f}"

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0f}" height="{h:.0f}">',
        f'<rect width="{w:.0f}" height="{h:.0f}" fill="#f4f4f4"/>',
    ]
    order = sorted(
        entities, key=lambda i: (i != "border", i.startswith(("plan", "trail", "robot")))
    )
    for eid in order:
        e = entities[eid]
        for t in e.triangles:
            dx, dy = t.pose.position.x, t.pose.position.y
            pts = list(t.points)
            fill = _rgba(t.color)
            for i in range(0, len(pts), 3):
                tri = " ".join(pt(p.x + dx, p.y + dy) for p in pts[i : i + 3])
                out.append(f'<polygon points="{tri}" fill="{fill}" stroke="{fill}"/>')
        for line in e.lines:
            pts = [pt(p.x, p.y) for p in line.points]
            stroke = f'fill="none" stroke="{_rgba(line.color)}" stroke-width="{line.thickness:.1f}"'
            if line.type == 2:  # a list of segments
                for a, b in zip(pts[::2], pts[1::2], strict=True):
                    out.append(f'<polyline points="{a} {b}" {stroke}/>')
            else:
                tag = "polygon" if line.type == 1 else "polyline"
                out.append(f'<{tag} points="{" ".join(pts)}" {stroke}/>')
        for s in list(e.spheres) + list(e.cylinders):
            cx, cy = pt(s.pose.position.x, s.pose.position.y).split(",")
            r = s.size.x * k / 2
            out.append(f'<circle cx="{cx}" cy="{cy}" r="{r:.2f}" fill="{_rgba(s.color)}"/>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main() -> None:
    from replay.render import rasterise

    view, png = Path(sys.argv[1]), Path(sys.argv[2])
    png.write_bytes(rasterise(preview_svg(view)))
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
