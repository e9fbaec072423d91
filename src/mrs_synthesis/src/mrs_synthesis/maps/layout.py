"""A map drawn as text: a layout file of walls and regions, written out as a map_server map.

A *layout* (`NAME.layout.yaml`) is the quickest way to a new map without an image editor:

    size: [12.0, 6.0]              # [m] width, height; the map's origin is its lower-left corner
    resolution: 0.05               # [m/cell], optional (default 0.05)
    border: true                   # optional (default true): a wall all around
    robot_radius: 0.2              # optional [m]: copied to the regions file (adjacency)
    walls:                         # rectangles [x0, y0, x1, y1] [m], map frame
      - [5.95, 0.0, 6.05, 2.2]
    regions:                       # name: polygon [[x, y], ...] [m], as in a regions file
      Lab: [[0, 0], [6, 0], [6, 6], [0, 6]]

`python -m mrs_synthesis.maps build NAME.layout.yaml` writes `NAME.yaml`, `NAME.pgm` (254
free, 0 wall, the first row the top of the map, as maps/generate.py writes the maps of
maps/) and `NAME.regions.yaml` beside it, then checks them as `maps check` does. A bad
layout is one line naming the file and the problem (`FileError`).
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Callable, Iterable, Sequence
from typing import Any

from ..errors import FileError
from ..files import load_yaml
from ..limits import MAX_MAP_CELLS

Rect = tuple[float, float, float, float]      # (x0, y0, x1, y1) [m]
Polygon = list[tuple[float, ...]]             # [(x, y), ...] [m]

WALL = 0.1                 # thickness of the border wall [m]
DEFAULT_RESOLUTION = 0.05  # [m/cell]
KEYS = ("size", "resolution", "border", "robot_radius", "walls", "regions")


class Layout:
    """A validated layout: `size` (width, height) [m], `resolution` [m/cell], `walls`
    [(x0, y0, x1, y1)], `regions` [(name, polygon)], `robot_radius` (or None)."""

    def __init__(self, size: tuple[float, ...], resolution: float, walls: list[Rect],
                 regions: list[tuple[str, Polygon]], robot_radius: float | None = None) -> None:
        self.size = size
        self.resolution = resolution
        self.walls = walls
        self.regions = regions
        self.robot_radius = robot_radius


def load_layout(path: str) -> Layout:
    """Read and check a layout file; a problem raises `FileError` naming it."""
    data, _ = load_yaml(path)
    if not isinstance(data, dict):
        raise FileError(path, "a layout is a mapping with size, walls and regions")
    unknown = sorted(set(map(str, data)) - set(KEYS))
    if unknown:
        raise FileError(path, f"unknown key `{unknown[0]}`; a layout has {', '.join(KEYS)}")
    size = _numbers(path, "size", data.get("size"), 2)
    if min(size) <= 0:
        raise FileError(path, f"size must be positive, got {list(size)}")
    resolution = _positive(path, "resolution", data.get("resolution", DEFAULT_RESOLUTION))
    if size[0] * size[1] / resolution ** 2 > MAX_MAP_CELLS:
        raise FileError(path, f"{size[0]} x {size[1]} m at {resolution} m/cell is more than "
                              f"{MAX_MAP_CELLS:,} cells")
    border = data.get("border", True)
    if not isinstance(border, bool):
        raise FileError(path, f"border must be true or false, got {border!r}")
    radius = data.get("robot_radius")
    if radius is not None:
        radius = _positive(path, "robot_radius", radius)
    walls = data.get("walls") or []
    if not isinstance(walls, list):
        raise FileError(path, "walls must be a list of rectangles [x0, y0, x1, y1]")
    walls = [_wall(path, i, w) for i, w in enumerate(walls)]
    if border:
        walls = _border(*size) + walls
    regions = data.get("regions")
    if not isinstance(regions, dict) or not regions:
        raise FileError(path, "regions must be a mapping of names to polygons")
    regions = [(_name(path, name), _polygon(path, name, poly)) for name, poly in regions.items()]
    return Layout(size, resolution, walls, regions, radius)


def layout_files(layout: Layout, name: str) -> dict[str, bytes]:
    """{file name: bytes} of the map_server map, image and regions file of `layout`."""
    header = f"# Regions of {name}.yaml, written from {name}.layout.yaml."
    return {f"{name}.pgm": pgm(layout.size, layout.resolution, layout.walls),
            f"{name}.yaml": map_yaml(name, layout.resolution).encode(),
            f"{name}.regions.yaml": regions_yaml(name, header, layout.regions,
                                                 layout.robot_radius).encode()}


def pgm(size: Sequence[float], resolution: float, walls: Iterable[Sequence[float]]) -> bytes:
    """The PGM image (254 free, 0 wall, the first row the top) of a map of `size` (width,
    height) [m] at `resolution` [m/cell] with the rectangles `walls` [(x0, y0, x1, y1)]."""
    import numpy as np
    from PIL import Image
    cols, rows = round(size[0] / resolution), round(size[1] / resolution)
    grid = np.full((rows, cols), 254, dtype=np.uint8)           # row 0 = bottom here
    for x0, y0, x1, y1 in walls:
        c0, c1 = max(0, round(x0 / resolution)), min(cols, round(x1 / resolution))
        r0, r1 = max(0, round(y0 / resolution)), min(rows, round(y1 / resolution))
        grid[r0:r1, c0:c1] = 0
    buf = io.BytesIO()
    Image.fromarray(np.flipud(grid), mode="L").save(buf, format="PPM")
    return buf.getvalue()


def map_yaml(name: str, resolution: float) -> str:
    """The map_server YAML file of the image `NAME.pgm` (origin at its lower-left corner)."""
    return (f"image: {name}.pgm\nresolution: {resolution}\norigin: [0.0, 0.0, 0.0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")


def regions_yaml(name: str, header: str, regions: Iterable[tuple[str, Iterable[Sequence[Any]]]],
                 robot_radius: float | None = None, number: Callable[[Any], str] = str) -> str:
    """The regions file of `NAME.yaml`: the comment line `header`, then [(name, polygon)]
    with each coordinate written by `number`."""
    lines = [header, f"map: {name}.yaml"]
    if robot_radius is not None:
        lines.append(f"robot_radius: {robot_radius}   # [m]")
    lines.append("regions:")
    for region, poly in regions:
        points = ", ".join(f"[{number(x)}, {number(y)}]" for x, y in poly)
        lines += [f"  - name: {region}", f"    polygon: [{points}]"]
    return "\n".join(lines) + "\n"


def build(path: str, out_dir: str | None = None) -> str:
    """Write the map of the layout file `path` into `out_dir` (default: beside it); returns
    the path of the map_server YAML file. Files are written whole or not at all."""
    layout = load_layout(path)
    base = os.path.basename(path)
    name = base[:-len(".layout.yaml")] if base.endswith(".layout.yaml") else os.path.splitext(base)[0]
    out_dir = out_dir or os.path.dirname(os.path.abspath(path))
    os.makedirs(out_dir, exist_ok=True)
    written: list[str] = []
    try:
        for file_name, data in layout_files(layout, name).items():
            target = os.path.join(out_dir, file_name)
            with open(target + ".tmp", "wb") as f:
                f.write(data)
            written.append(target)
        for target in written:
            os.replace(target + ".tmp", target)
    finally:
        for target in written:
            if os.path.exists(target + ".tmp"):
                os.remove(target + ".tmp")
    return os.path.join(out_dir, f"{name}.yaml")


def _border(width: float, height: float) -> list[Rect]:
    t = WALL
    return [(0.0, 0.0, width, t), (0.0, height - t, width, height), (0.0, 0.0, t, height),
            (width - t, 0.0, width, height)]


def _number(path: str, what: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or abs(value) > 1e6:
        raise FileError(path, f"{what} must be a finite number of metres, got {value!r}")
    return float(value)


def _numbers(path: str, what: str, value: object, n: int) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != n:
        raise FileError(path, f"{what} must be a list of {n} numbers, got {value!r}")
    return tuple(_number(path, what, v) for v in value)


def _positive(path: str, what: str, value: object) -> float:
    value = _number(path, what, value)
    if value <= 0:
        raise FileError(path, f"{what} must be positive, got {value}")
    return value


def _wall(path: str, i: int, wall: Any) -> Rect:
    x0, y0, x1, y1 = _numbers(path, f"wall {i + 1}", wall, 4)
    if x1 <= x0 or y1 <= y0:
        raise FileError(path, f"wall {i + 1} {list(wall)} is not [x0, y0, x1, y1] with x0 < x1, y0 < y1")
    return (x0, y0, x1, y1)


def _name(path: str, name: object) -> str:
    if not (isinstance(name, str) and name.isidentifier() and name.isascii()):
        raise FileError(path, f"region name {name!r} is not an identifier")
    return name


def _polygon(path: str, name: str, poly: object) -> Polygon:
    if not isinstance(poly, list) or len(poly) < 3:
        raise FileError(path, f"region {name}: a polygon is a list of at least 3 points [x, y]")
    return [_numbers(path, f"region {name}: a point", p, 2) for p in poly]
