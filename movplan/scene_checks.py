"""The checks a scene document goes through: strict JSON, values a log can carry back,
convex polygons; every problem named by its JSON path."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from .errors import SceneError
from .geometry import Array, ccw


def is_number(v: object) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


class Checker:
    def __init__(self) -> None:
        self.problems: list[str] = []

    def add(self, path: str, message: str) -> None:
        self.problems.append(f"{path}: {message}")

    def number(
        self,
        data: dict[str, Any],
        key: str,
        path: str,
        *,
        required: bool = True,
        positive: bool = False,
        non_negative: bool = False,
    ) -> float | None:
        if key not in data:
            if required:
                self.add(f"{path}.{key}", "missing")
            return None
        v = data[key]
        if not is_number(v):
            self.add(f"{path}.{key}", f"expected a number, got {type(v).__name__}")
            return None
        x = float(v)
        if not math.isfinite(x):
            self.add(f"{path}.{key}", "must be finite")
            return None
        if positive and x <= 0:
            self.add(f"{path}.{key}", f"must be > 0, got {v}")
            return None
        if non_negative and x < 0:
            self.add(f"{path}.{key}", f"must be >= 0, got {v}")
            return None
        return x

    def point(self, v: object, path: str) -> tuple[float, float] | None:
        if not isinstance(v, list) or len(v) != 2:
            self.add(path, "expected a point [x, y]")
            return None
        if not all(is_number(c) for c in v):
            self.add(path, "point coordinates must be numbers")
            return None
        x, y = float(v[0]), float(v[1])
        if not (math.isfinite(x) and math.isfinite(y)):
            self.add(path, "point coordinates must be finite")
            return None
        return (x, y)

    def keys(self, data: dict[str, Any], allowed: set[str], path: str) -> None:
        for k in data:
            if k not in allowed and not k.startswith("x-"):
                self.add(f"{path}.{k}" if path else k, "unknown field")


def _turning(poly: Array) -> tuple[Array, float]:
    e = np.roll(poly, -1, axis=0) - poly
    e_next = np.roll(e, -1, axis=0)
    cross = e[:, 0] * e_next[:, 1] - e[:, 1] * e_next[:, 0]
    dot = np.einsum("kd,kd->k", e, e_next)
    return cross, float(np.arctan2(cross, dot).sum())


def check_polygon(ck: Checker, v: object, path: str) -> Array | None:
    if not isinstance(v, list):
        ck.add(path, "expected a list of [x, y] vertices")
        return None
    if len(v) < 3:
        ck.add(path, f"polygon needs at least 3 vertices, got {len(v)}")
        return None
    pts = [ck.point(p, f"{path}[{i}]") for i, p in enumerate(v)]
    if any(p is None for p in pts):
        return None
    poly = np.array(pts, dtype=np.float64)
    if len(np.unique(poly, axis=0)) != len(poly):
        ck.add(path, "polygon repeats a vertex")
        return None
    poly = ccw(poly)
    if len(poly) > MAX_VERTICES:
        ck.add(path, f"{len(poly)} vertices, more than {MAX_VERTICES} (split it into parts)")
        return None
    reach = float(np.abs(poly).max())
    if reach > MAX_COORDINATE:
        ck.add(path, f"coordinates up to {reach:.3g}, beyond {MAX_COORDINATE:g}")
        return None
    x, y = poly[:, 0], poly[:, 1]
    scale = float(np.ptp(poly, axis=0).max())
    if scale < reach * PRECISION:
        ck.add(
            path,
            "coordinates too large for the precision (the polygon's size is below "
            f"{PRECISION:g} of its distance from the origin)",
        )
        return None
    cross, total = _turning(poly)
    tol = 1e-12 * max(scale, 1.0) ** 2
    area = 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    if area <= 1e-12 * max(scale, 1.0) ** 2:
        # no area: all on a line, or halves that cancel (a bow-tie, which turns)
        turns = (np.abs(cross) > tol).any()
        ck.add(path, "polygon is self-intersecting" if turns else "polygon has zero area")
        return None
    if abs(total - 2 * math.pi) > 1e-6:
        ck.add(path, "polygon is self-intersecting")
        return None
    if (cross < -tol).any():
        ck.add(path, "polygon is not convex")
        return None
    # collinear vertices add nothing and would give zero-length normals downstream
    keep = np.abs(np.roll(cross, 1)) > tol
    return poly[keep]


#: integers beyond this magnitude do not survive JSON readers that parse into 64 bits
INT_LIMIT = 2**63 - 1


#: at most this many problems are listed; the count of the rest is given
FORMAT = "movplan.scene/1"
FORMAT_PREFIX = "movplan.scene/"
MAX_PROBLEMS = 50


#: a convex part with more vertices than this is refused (its queries cost per vertex)
MAX_VERTICES = 1000


#: coordinates beyond this are refused: products of them must stay finite
MAX_COORDINATE = 1e12


#: a polygon smaller than this fraction of its distance from the origin has lost its shape
#: to rounding
PRECISION = 1e-8


def check_values(ck: Checker, v: object, path: str, free: bool = False) -> None:
    """Every value of the document: integers within 64 bits, strings that UTF-8 can encode,
    and (under ``x-`` keys, whose values nothing else checks) finite numbers."""
    if isinstance(v, dict):
        for k, x in v.items():
            check_values(ck, k, f"{path}.<key>" if path else "<key>")
            inner = free or (isinstance(k, str) and k.startswith("x-"))
            check_values(ck, x, f"{path}.{k}" if path else str(k), inner)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            check_values(ck, x, f"{path}[{i}]", free)
    elif isinstance(v, bool) or v is None:
        return
    elif isinstance(v, int):
        if abs(v) > INT_LIMIT:
            ck.add(path, "integer too large (beyond 64 bits)")
    elif isinstance(v, float):
        if free and not math.isfinite(v):
            ck.add(path, "must be finite")
    elif isinstance(v, str):
        try:
            v.encode("utf-8")
        except UnicodeEncodeError:
            ck.add(path, "string is not valid Unicode (a lone surrogate)")


def capped(problems: list[str]) -> list[str]:
    if len(problems) <= MAX_PROBLEMS + 1:
        # the cap's own note (pairs not checked) rides along with the problems it follows
        return problems
    return [*problems[:MAX_PROBLEMS], f"(and {len(problems) - MAX_PROBLEMS} more problems)"]


class _Duplicate(ValueError):
    pass


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise _Duplicate(k)
        out[k] = v
    return out


def _no_constant(name: str) -> None:
    raise _Duplicate(f"\0{name}")


def parse_json(text: str, source: str) -> Any:
    """Strict JSON: a key given twice, ``NaN`` or ``Infinity``, or nesting too deep for any
    scene is one problem naming it, never a silent choice or a traceback."""
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise SceneError(
            source, [f"(file): not valid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}"]
        ) from None
    except _Duplicate as exc:
        what = str(exc)
        if what.startswith("\0"):
            raise SceneError(source, [f"(file): {what[1:]} is not a JSON number"]) from None
        raise SceneError(source, [f"(file): key {what!r} appears twice in one object"]) from None
    except RecursionError:
        raise SceneError(source, ["(file): nested too deeply to be a scene"]) from None
