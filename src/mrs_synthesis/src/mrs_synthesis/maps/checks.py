"""The checks every regions file gets against its map, each problem naming the region.

- two regions overlap: sampled on a grid of half the map's resolution over the
  intersection of their bounding boxes (shared edges are not overlaps);
- a region covers no cell of the map, or none of its cells is free ("all wall");
- no robot can reach a region: a disc of the robot's radius fits nowhere in it, or (with
  more than one region) it is adjacent to no other region.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..limits import MAX_OVERLAP_SAMPLES
from .regions import points_in_polygon

if TYPE_CHECKING:
    from .adjacency import Raster
    from .occupancy import OccupancyMap
    from .regions import Region, RegionMap

Bounds = tuple[float, float, float, float]     # (xmin, ymin, xmax, ymax) [m]


def region_problems(occupancy: OccupancyMap, regions: RegionMap, raster: Raster,
                    adjacency: dict[str, set[str]]) -> list[str]:
    """The problems of `regions` (a RegionMap) on `occupancy`, as sentences."""
    problems = overlaps(regions, occupancy.resolution / 2, map_bounds(occupancy))
    for i, region in enumerate(regions.regions):
        name = region.name
        cells = raster.labels == i
        if not cells.any():
            problems.append(f"region '{name}' covers no cell of the map (it lies outside "
                            "the map or is thinner than a cell)")
        elif not (cells & raster.free).any():
            problems.append(f"region '{name}' is all wall: none of its {int(cells.sum())} "
                            "cells is free")
        elif not (cells & raster.cspace).any():
            problems.append(f"no robot can reach region '{name}': a disc of radius "
                            f"{raster.robot_radius:g} m fits nowhere in it")
        elif len(regions.regions) > 1 and not adjacency[name]:
            problems.append(f"no robot can reach region '{name}': it is adjacent to no other "
                            f"region (robot radius {raster.robot_radius:g} m)")
    return problems


def map_bounds(occupancy: OccupancyMap) -> Bounds:
    """(xmin, ymin, xmax, ymax) [m] of the map's area in the map frame."""
    w, h = occupancy.width * occupancy.resolution, occupancy.height * occupancy.resolution
    ox, oy, yaw = occupancy.origin
    c, s = math.cos(yaw), math.sin(yaw)
    xs = [ox + c * x - s * y for x, y in ((0, 0), (w, 0), (0, h), (w, h))]
    ys = [oy + s * x + c * y for x, y in ((0, 0), (w, 0), (0, h), (w, h))]
    return min(xs), min(ys), max(xs), max(ys)


def overlaps(regions: RegionMap, step: float, bounds: Bounds | None = None) -> list[str]:
    """Sentences for each pair of overlapping regions, sampled every `step` [m] (within
    `bounds`, the map's, when given; coarser where a pair would need more than
    MAX_OVERLAP_SAMPLES samples)."""
    out: list[str] = []
    rs = regions.regions
    for i, a in enumerate(rs):
        for b in rs[i + 1:]:
            found = _overlap(a, b, step, bounds)
            if found is not None:
                area, (x, y) = found
                out.append(f"regions '{a.name}' and '{b.name}' overlap (about {area:.2g} m^2 "
                           f"around ({x:.2f}, {y:.2f}))")
    return out


def _overlap(a: Region, b: Region, step: float, bounds: Bounds | None = None,
             ) -> tuple[float, tuple[float, float]] | None:
    """(area [m^2], a point) of the overlap of regions `a` and `b`, or None."""
    ax0, ay0, ax1, ay1 = a.bounds
    bx0, by0, bx1, by1 = b.bounds
    x0, y0, x1, y1 = max(ax0, bx0), max(ay0, by0), min(ax1, bx1), min(ay1, by1)
    if bounds is not None:
        x0, y0, x1, y1 = max(x0, bounds[0]), max(y0, bounds[1]), min(x1, bounds[2]), min(y1, bounds[3])
    if x1 <= x0 or y1 <= y0:
        return None
    step = max(step, math.sqrt((x1 - x0) * (y1 - y0) / MAX_OVERLAP_SAMPLES))
    # samples at odd multiples of step/2: off the grid lines polygons are usually drawn on
    xs = np.arange(x0 + step / 2, x1, step)
    ys = np.arange(y0 + step / 2, y1, step)
    if not len(xs) or not len(ys):
        return None
    gx, gy = np.meshgrid(xs, ys)
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    both = points_in_polygon(pts, a.polygon) & points_in_polygon(pts, b.polygon)
    if not both.any():
        return None
    inside = pts[both]
    centre = inside.mean(axis=0)
    nearest = inside[np.argmin(((inside - centre) ** 2).sum(axis=1))]
    return float(both.sum()) * step * step, (float(nearest[0]), float(nearest[1]))
