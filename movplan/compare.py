"""The one tolerant comparison of run data: events, their JSON, summaries.

``first_difference`` walks two values (dataclasses by field, mappings by key, sequences by
index) and returns where they first differ. Numbers compare within ``rtol``/``atol``
(``math.isclose``); a boolean is never a number; everything else compares equal or not.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True, slots=True)
class Difference:
    #: the path to the first differing value (``plan[3].path.length``), "" at the top
    where: str
    a: Any
    b: Any


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def first_difference(
    a: Any,
    b: Any,
    *,
    rtol: float = 0.0,
    atol: float = 0.0,
    ignore: frozenset[str] = frozenset(),
    where: str = "",
) -> Difference | None:
    """Where ``a`` and ``b`` first differ, or ``None``; keys and field names in ``ignore`` are
    skipped at every depth."""
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        if type(a) is not type(b):
            return Difference(where, type(a).__name__, type(b).__name__)
        a = {f.name: getattr(a, f.name) for f in dataclasses.fields(a)}
        b = {f.name: getattr(b, f.name) for f in dataclasses.fields(b)}
    if isinstance(a, dict) and isinstance(b, dict):
        for k in list(a) + [k for k in b if k not in a]:
            if k in ignore:
                continue
            path = f"{where}.{k}" if where else str(k)
            if k not in a or k not in b:
                return Difference(path, a.get(k, "<absent>"), b.get(k, "<absent>"))
            d = first_difference(a[k], b[k], rtol=rtol, atol=atol, ignore=ignore, where=path)
            if d is not None:
                return d
        return None
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            d = first_difference(x, y, rtol=rtol, atol=atol, ignore=ignore, where=f"{where}[{i}]")
            if d is not None:
                return d
        if len(a) != len(b):
            return Difference(f"{where}.length", len(a), len(b))
        return None
    if _is_number(a) and _is_number(b):
        if a == b or math.isclose(a, b, rel_tol=rtol, abs_tol=atol):
            return None
        return Difference(where, a, b)
    return None if type(a) is type(b) and a == b else Difference(where, a, b)
