"""The shapes d(A, B) is asked of, and its answer."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

Array: TypeAlias = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Disk:
    """A disk: the robot, or any circular shape."""

    center: tuple[float, float]
    radius: float


Shape: TypeAlias = "Disk | Array | Sequence[Array]"


@dataclass(frozen=True, slots=True)
class Separation:
    """``distance`` is d(A, B); ``direction`` is the unit translation of A along which d grows
    fastest (the separating direction; for overlapping shapes, the minimum translation's)."""

    distance: float
    direction: tuple[float, float]


def as_parts(shape: Array | Sequence[Array]) -> list[Array]:
    """Normalise a polygon or union of polygons to a list of (k, 2) float arrays."""
    if isinstance(shape, np.ndarray) and shape.ndim == 2:
        return [np.asarray(shape, dtype=np.float64)]
    return [np.asarray(p, dtype=np.float64) for p in shape]
