"""Point-in-region queries fast enough for every tick of the simulation.

`mrs_synthesis.maps.regions` answers them with numpy, which pays off for many points; the
simulator asks about one point at a time, many times a second, so this module keeps each
polygon as plain floats with its bounding box and runs the even-odd crossing test in
Python (the same rule, so both agree on every point).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from mrs_synthesis.maps.regions import RegionMap

Box = tuple[float, float, float, float]      # (x_min, y_min, x_max, y_max)
Polygon = Sequence[tuple[float, float]]


class RegionIndex:
    """Region lookups over a `RegionMap` (or none: every point is in no region)."""

    def __init__(self, region_map: RegionMap | None = None) -> None:
        self.polygons: list[tuple[str, Box, list[tuple[float, float]]]] = []
        if region_map is not None:
            for r in region_map.regions:
                xs = [p[0] for p in r.polygon]
                ys = [p[1] for p in r.polygon]
                self.polygons.append((r.name, (min(xs), min(ys), max(xs), max(ys)),
                                      list(r.polygon)))
        self.by_name = {name: (box, poly) for name, box, poly in self.polygons}

    def region_at(self, x: float, y: float) -> str:
        """The first region (in file order) containing (x, y), or ""."""
        for name, box, poly in self.polygons:
            if box[0] <= x <= box[2] and box[1] <= y <= box[3] and inside(x, y, poly):
                return name
        return ""

    def contains(self, name: str, x: float, y: float) -> bool:
        box, poly = self.by_name[name]
        return box[0] <= x <= box[2] and box[1] <= y <= box[3] and inside(x, y, poly)


def inside(x: float, y: float, poly: Polygon) -> bool:
    """Even-odd rule: whether (x, y) lies inside the polygon (list of (x, y))."""
    result = False
    x1, y1 = poly[-1]
    for x2, y2 in poly:
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            result = not result
        x1, y1 = x2, y2
    return result
