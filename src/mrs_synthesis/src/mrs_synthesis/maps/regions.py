"""Regions drawn on a map: the regions file of ../shared/DESIGN.md.

    map: NAME.yaml                 # the map_server file these regions lie on (relative)
    robot_radius: 0.2              # optional [m]: the disc the adjacency lets pass (0.2)
    regions:
      - name: Yard                 # an identifier; becomes a location proposition
        polygon: [[0.0, 0.0], [6.0, 0.0], [6.0, 4.0], [0.0, 4.0]]   # metres, map frame

This module reads and validates the file and answers geometric questions (which region
contains a point). Which regions are adjacent is computed from the polygons and the map's
free space elsewhere (`adjacency`); `world.load_world` fills in `RegionMap.adjacency`.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from ..errors import FileError
from ..files import TextFileError, load_yaml, shown
from ..limits import MAX_COORDINATE, MAX_POLYGON_POINTS, MAX_REGIONS

NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
DEFAULT_ROBOT_RADIUS = 0.2   # [m]
KEYS = ("map", "robot_radius", "regions")


class Region:
    """A named simple polygon (vertices in order, metres, map frame)."""

    def __init__(self, name: str, polygon: Iterable[Sequence[float]]) -> None:
        self.name = name
        self.polygon = [(float(x), float(y)) for x, y in polygon]

    def __repr__(self) -> str:
        return f"Region({self.name!r}, {self.polygon!r})"

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) [m]."""
        xs = [p[0] for p in self.polygon]
        ys = [p[1] for p in self.polygon]
        return min(xs), min(ys), max(xs), max(ys)

    @property
    def area(self) -> float:
        """Area [m^2] by the shoelace formula."""
        return abs(_signed_area(self.polygon))

    def contains(self, x: float, y: float) -> bool:
        """Whether point (x, y) lies inside the polygon (even-odd rule)."""
        return bool(points_in_polygon(np.array([[x, y]], dtype=float), self.polygon)[0])


def _signed_area(poly: list[tuple[float, float]]) -> float:
    s = 0.0
    for (x1, y1), (x2, y2) in zip(poly, poly[1:] + poly[:1]):
        s += x1 * y2 - x2 * y1
    return s / 2.0


def points_in_polygon(points: Any, polygon: Sequence[Sequence[float]]) -> np.ndarray:
    """Boolean array: which of `points` (N x 2, metres) lie inside `polygon` (even-odd)."""
    pts = np.asarray(points, dtype=float)
    x, y = pts[:, 0], pts[:, 1]
    inside = np.zeros(len(pts), dtype=bool)
    n = len(polygon)
    for i in range(n):
        x1, y1 = polygon[i]
        x2, y2 = polygon[(i + 1) % n]
        crosses = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xint = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= crosses & (x < xint)
    return inside


class RegionMap:
    """The regions of one map: `regions` in file order, `map_path` (absolute or relative
    to the current directory), `path` (the regions file), `robot_radius` [m], and
    `adjacency` (name -> set of adjacent names; None until computed from a map)."""

    def __init__(self, regions: Iterable[Region], map_path: str, path: str | None = None,
                 robot_radius: float = DEFAULT_ROBOT_RADIUS,
                 adjacency: dict[str, set[str]] | None = None) -> None:
        self.regions = list(regions)
        self.map_path = map_path
        self.path = path
        self.robot_radius = float(robot_radius)
        self.adjacency: dict[str, set[str]] = adjacency  # type: ignore[assignment]  # None until load_world
        self.by_name = {r.name: r for r in self.regions}

    @property
    def names(self) -> list[str]:
        return [r.name for r in self.regions]

    def region_at(self, x: float, y: float) -> str | None:
        """The name of the first region containing (x, y), or None."""
        for r in self.regions:
            if r.contains(x, y):
                return r.name
        return None

    def regions_at(self, points: Any) -> list[str | None]:
        """`region_at` of each of `points` (N x 2), as a list: one polygon test per region
        for all points at once."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        found = np.full(len(pts), -1, dtype=np.int64)
        for k, r in enumerate(self.regions):
            todo = found < 0
            if not todo.any():
                break
            inside = points_in_polygon(pts[todo], r.polygon)
            idx = np.nonzero(todo)[0][inside]
            found[idx] = k
        names = self.names
        return [names[k] if k >= 0 else None for k in found.tolist()]

    def __getitem__(self, name: str) -> Region:
        return self.by_name[name]

    def __contains__(self, name: object) -> bool:
        return name in self.by_name


def _coordinate(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) \
        and abs(v) <= MAX_COORDINATE


def load_regions(path: str | os.PathLike[str]) -> RegionMap:
    """Read and validate a regions file; problems are a one-line `FileError` naming it."""
    path = str(path)
    try:
        doc, _ = load_yaml(path)
    except TextFileError as exc:
        problem = "no such regions file" if exc.problem == "no such file" else exc.sentence()
        raise FileError(path, problem) from None
    if not isinstance(doc, dict) or "regions" not in doc or "map" not in doc:
        raise FileError(path, "a regions file is a mapping with the keys 'map' and 'regions'")
    unknown = sorted(set(doc) - set(KEYS))
    if unknown:
        raise FileError(path, f"unknown key '{unknown[0]}'; valid keys: {', '.join(KEYS)}")
    radius = doc.get("robot_radius", DEFAULT_ROBOT_RADIUS)
    if isinstance(radius, bool) or not isinstance(radius, (int, float)) or not radius > 0 \
            or not radius <= MAX_COORDINATE:
        raise FileError(path, f"'robot_radius' must be a positive number of metres, got {shown(radius)}")
    map_name = doc["map"]
    if not isinstance(map_name, str) or not map_name:
        raise FileError(path, "'map' must name the map_server YAML file")
    items = doc["regions"]
    if not isinstance(items, list) or not items:
        raise FileError(path, "'regions' must be a non-empty list of {name, polygon}")
    if len(items) > MAX_REGIONS:
        raise FileError(path, f"{len(items)} regions; at most {MAX_REGIONS} are supported")
    regions: list[Region] = []
    seen: set[str] = set()
    for i, item in enumerate(items):
        where = f"region {i + 1}"
        if not isinstance(item, dict) or set(item) != {"name", "polygon"}:
            raise FileError(path, f"{where}: expected exactly the keys name and polygon")
        name = item["name"]
        if not isinstance(name, str) or not NAME_RE.match(name):
            raise FileError(path, f"{where}: name {shown(name)} is not an identifier "
                            "(a letter, then letters, digits or _)")
        if name in seen:
            raise FileError(path, f"region '{name}' is defined twice")
        seen.add(name)
        poly = item["polygon"]
        ok = isinstance(poly, list) and 3 <= len(poly) <= MAX_POLYGON_POINTS and all(
            isinstance(p, list) and len(p) == 2 and all(_coordinate(v) for v in p) for p in poly)
        if not ok:
            raise FileError(path, f"region '{name}': polygon must be a list of at least 3 (and "
                            f"at most {MAX_POLYGON_POINTS}) [x, y] points in metres, each "
                            f"coordinate within +-{MAX_COORDINATE:g}")
        region = Region(name, poly)
        if region.area <= 0:
            raise FileError(path, f"region '{name}': polygon has no area")
        regions.append(region)
    map_path = map_name if os.path.isabs(map_name) else os.path.join(os.path.dirname(path), map_name)
    return RegionMap(regions, map_path, path, robot_radius=radius)
