"""The faceton: an oriented point standing for the infinite plane through it."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Tuple

Vec3 = Tuple[float, float, float]


def _vec3(value, what: str, name: str) -> Vec3:
    try:
        x, y, z = (float(c) for c in value)
    except (TypeError, ValueError):
        raise ValueError(f"faceton {name!r}: {what} must be three numbers, got {value!r}") from None
    if not all(math.isfinite(c) for c in (x, y, z)):
        raise ValueError(f"faceton {name!r}: {what} is not finite: {(x, y, z)!r}")
    return (x, y, z)


@dataclass(frozen=True)
class Faceton:
    """An oriented point: ``point`` in mm, ``normal`` any non-zero vector (kept unit length).

    The plane is ``normal . x = normal . point``. Construction validates and normalises, so a
    bad faceton is reported where it is made, with its name.
    """

    name: str
    point: Vec3
    normal: Vec3

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"faceton name must be a non-empty string, got {self.name!r}")
        p = _vec3(self.point, "point", self.name)
        n = _vec3(self.normal, "normal", self.name)
        big = max(abs(c) for c in n)
        if big == 0.0:
            raise ValueError(f"faceton {self.name!r}: normal is zero: {n!r}")
        n = (n[0] / big, n[1] / big, n[2] / big)  # no overflow for extreme components
        length = math.hypot(*n)
        unit = (n[0] / length, n[1] / length, n[2] / length)
        object.__setattr__(self, "point", p)
        object.__setattr__(self, "normal", unit)

    @property
    def offset(self) -> float:
        """``d`` of the plane equation ``n . x = d``."""
        p, n = self.point, self.normal
        return p[0] * n[0] + p[1] * n[1] + p[2] * n[2]

    def moved(self, point=None, normal=None) -> "Faceton":
        return Faceton(self.name, self.point if point is None else point,
                       self.normal if normal is None else normal)
