"""Occupancy-grid maps in map_server's format (a YAML file and an image), read exactly as
map_server's `image_loader.cpp` (ROS navigation, map_server 1.16) reads them.

The YAML keys: `image` (relative to the YAML file), `resolution` [m/cell], `origin`
[x, y, yaw] (the pose of cell (0, 0)'s lower-left corner in the map frame), `negate` (0/1),
`occupied_thresh`, `free_thresh`, and `mode` (`trinary`, the default, `scale` or `raw`).

The image's first row is the top of the map, so cell (row 0, col 0) of `OccupancyMap.data`
is the bottom-left pixel, as in nav_msgs/OccupancyGrid (row-major from the origin).
Values: 0 free, 100 occupied, -1 unknown; `scale` mode gives 1..99 between the thresholds;
`raw` gives the pixel value.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from typing import Any

import numpy as np

from ..errors import FileError
from ..files import TextFileError, load_yaml, shown
from ..limits import MAX_COORDINATE, MAX_MAP_CELLS, MAX_RESOLUTION, MIN_RESOLUTION

FREE, OCCUPIED, UNKNOWN = 0, 100, -1
MODES = ("trinary", "scale", "raw")


class OccupancyMap:
    """An occupancy grid: `data[row, col]` (int8), row 0 at the bottom (lowest y).

    Attributes: `resolution` [m/cell], `origin` (x, y, yaw) [m, m, rad], `width` and
    `height` [cells], `path` (the YAML file), `image_path`.
    """

    def __init__(self, data: Any, resolution: float, origin: Iterable[float], path: str | None = None,
                 image_path: str | None = None) -> None:
        self.data = np.asarray(data, dtype=np.int8)
        self.resolution = float(resolution)
        self.origin = tuple(float(v) for v in origin)
        self.path = path
        self.image_path = image_path

    @property
    def height(self) -> int:
        return self.data.shape[0]

    @property
    def width(self) -> int:
        return self.data.shape[1]

    @property
    def occupied(self) -> np.ndarray:
        """Boolean grid: True where a cell is occupied (value above 50, as costmaps read it)."""
        return self.data > 50

    @property
    def free(self) -> np.ndarray:
        """Boolean grid: True where a cell is known free (value 0..50)."""
        return (self.data >= 0) & (self.data <= 50)

    @property
    def size(self) -> tuple[float, float]:
        """(width, height) of the map [m]."""
        return self.width * self.resolution, self.height * self.resolution

    def world_to_cell(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell containing map-frame point (x, y) [m] (may be outside)."""
        ox, oy, yaw = self.origin
        dx, dy = x - ox, y - oy
        if yaw:
            c, s = math.cos(-yaw), math.sin(-yaw)
            dx, dy = c * dx - s * dy, s * dx + c * dy
        return int(math.floor(dy / self.resolution)), int(math.floor(dx / self.resolution))

    def cell_to_world(self, row: float, col: float) -> tuple[float, float]:
        """Map-frame (x, y) [m] of the centre of cell (row, col)."""
        ox, oy, yaw = self.origin
        dx, dy = (col + 0.5) * self.resolution, (row + 0.5) * self.resolution
        if yaw:
            c, s = math.cos(yaw), math.sin(yaw)
            dx, dy = c * dx - s * dy, s * dx + c * dy
        return ox + dx, oy + dy

    def contains(self, row: int, col: int) -> bool:
        return 0 <= row < self.height and 0 <= col < self.width

    def is_free_point(self, x: float, y: float) -> bool:
        """Whether map-frame point (x, y) lies in a known-free cell."""
        row, col = self.world_to_cell(x, y)
        return self.contains(row, col) and bool(self.free[row, col])


def load_map(yaml_path: str | os.PathLike[str]) -> OccupancyMap:
    """Read a map_server map; a missing or malformed file is a `FileError` naming it."""
    yaml_path = str(yaml_path)
    try:
        doc, _ = load_yaml(yaml_path)
    except TextFileError as exc:
        problem = "no such map file" if exc.problem == "no such file" else exc.sentence()
        raise FileError(yaml_path, problem) from None
    if not isinstance(doc, dict):
        raise FileError(yaml_path, "a map file must be a YAML mapping with the keys "
                        "image, resolution, origin, negate, occupied_thresh, free_thresh")

    def need(key: str) -> Any:
        if key not in doc:
            raise FileError(yaml_path, f"missing key '{key}'")
        return doc[key]

    image = need("image")
    if not isinstance(image, str) or not image:
        raise FileError(yaml_path, "'image' must be a file name")
    resolution = _number(yaml_path, "resolution", need("resolution"))
    if resolution <= 0:
        raise FileError(yaml_path, f"'resolution' must be positive, got {resolution}")
    if not MIN_RESOLUTION <= resolution <= MAX_RESOLUTION:
        raise FileError(yaml_path, f"'resolution' must lie between {MIN_RESOLUTION:g} and "
                        f"{MAX_RESOLUTION:g} m per cell, got {resolution:g}")
    origin = need("origin")
    if not (isinstance(origin, list) and len(origin) == 3):
        raise FileError(yaml_path, "'origin' must be a list [x, y, yaw]")
    origin = [_number(yaml_path, "origin", v) for v in origin]
    if any(abs(v) > MAX_COORDINATE for v in origin):
        raise FileError(yaml_path, f"'origin' coordinates must lie within +-{MAX_COORDINATE:g} m, "
                        f"got {shown(origin)}")
    negate = doc.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise FileError(yaml_path, f"'negate' must be 0 or 1, got {shown(negate)}")
    occ_th = _number(yaml_path, "occupied_thresh", need("occupied_thresh"))
    free_th = _number(yaml_path, "free_thresh", need("free_thresh"))
    if not (0 <= free_th <= occ_th <= 1):
        raise FileError(yaml_path, "thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1")
    mode = doc.get("mode", "trinary")
    if mode not in MODES:
        raise FileError(yaml_path, f"unknown mode {shown(mode)}; valid modes: {', '.join(MODES)}")
    image_path = image if os.path.isabs(image) else os.path.join(os.path.dirname(yaml_path), image)
    pixels, has_alpha = _read_image(yaml_path, image_path)
    data = pixels_to_occupancy(pixels, has_alpha, bool(negate), occ_th, free_th, mode)
    return OccupancyMap(data, resolution, origin, path=yaml_path, image_path=image_path)


def _number(path: str, key: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise FileError(path, f"'{key}' must be a finite number, got {shown(value)}")
    return float(value)


def _read_image(yaml_path: str, image_path: str) -> tuple[np.ndarray, bool]:
    """The image as a (rows, cols, channels) uint8 array, top row first, and whether the
    last channel is alpha. At most MAX_MAP_CELLS pixels; whatever PIL refuses (a truncated
    or broken file, a decompression bomb) is a `FileError` naming both files."""
    import warnings

    from PIL import Image
    if os.path.exists(image_path) and not os.path.isfile(image_path):
        raise FileError(yaml_path, f"image '{image_path}' is not a regular file")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)   # checked below
            img: Image.Image = Image.open(image_path)
        with img:
            width, height = img.size
            if width * height > MAX_MAP_CELLS or not width or not height:
                raise FileError(yaml_path, f"image '{image_path}' has {width} x {height} pixels; "
                                f"a map has 1 to {MAX_MAP_CELLS} cells")
            img.load()
            mode = img.mode
            if mode == "P":
                img = img.convert("RGBA" if "transparency" in img.info else "RGB")
            elif mode in ("1", "I;16", "I", "F"):
                img = img.convert("L")
            elif mode not in ("L", "LA", "RGB", "RGBA"):
                img = img.convert("RGB")
            arr = np.asarray(img, dtype=np.uint8)
            mode = img.mode
    except FileNotFoundError:
        raise FileError(yaml_path, f"image file '{image_path}' not found") from None
    except FileError:
        raise
    except Image.DecompressionBombError as exc:
        raise FileError(yaml_path, f"image '{image_path}' is too large ({_one_line(exc)}); a map "
                        f"has 1 to {MAX_MAP_CELLS} cells") from None
    except Exception as exc:        # PIL's plugins raise OSError, ValueError, SyntaxError, ...
        raise FileError(yaml_path, f"cannot read image '{image_path}': {_one_line(exc)}") from None
    if arr.ndim == 2:
        arr = arr[:, :, None]
    return arr, mode in ("LA", "RGBA")


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 160 else text[:157] + "..."


def pixels_to_occupancy(pixels: Any, has_alpha: bool, negate: bool, occ_th: float, free_th: float,
                        mode: str) -> np.ndarray:
    """map_server's conversion of image pixels (top row first) to occupancy values
    (bottom row first). Vectorised, same arithmetic as image_loader.cpp."""
    pixels = np.asarray(pixels, dtype=np.float64)
    n_channels = pixels.shape[2]
    # Trinary mode averages alpha in with the colours (map_server keeps that behaviour).
    avg_channels = n_channels if (mode == "trinary" or not has_alpha) else n_channels - 1
    color_avg = pixels[:, :, :avg_channels].sum(axis=2) / avg_channels
    # map_server takes the last channel as alpha for any multi-channel image (so the blue
    # channel of an RGB image); it matters only in scale mode between the thresholds.
    alpha = np.ones(color_avg.shape) if n_channels == 1 else pixels[:, :, n_channels - 1]
    if negate:
        color_avg = 255.0 - color_avg
    if mode == "raw":
        value = color_avg.astype(np.int64).astype(np.uint8).view(np.int8)
        return np.flipud(value).copy()
    occ = (255.0 - color_avg) / 255.0
    value = np.full(occ.shape, UNKNOWN, dtype=np.int16)
    between = (occ <= occ_th) & (occ >= free_th)
    if mode == "scale":
        ratio = (occ - free_th) / max(occ_th - free_th, 1e-12)
        scaled = (1 + 98 * ratio).astype(np.int16)
        value = np.where(between & (alpha >= 1.0), scaled, value)
    value[occ > occ_th] = OCCUPIED
    value[occ < free_th] = FREE
    return np.flipud(value.astype(np.int8)).copy()
