"""Reading an rviz screenshot of a mission back (for the tests): where the regions and
the robots are on the screen.

Each region and robot has its own hue (`colors`); region fills are pale and translucent,
robots saturated and opaque. A pixel belongs to region i when its hue is within
`HUE_TOLERANCE` of region i's and its saturation is that of a pale fill (blending with
the map's greys keeps the hue and lowers the saturation); to robot j when its hue is
robot j's and it is saturated. From the regions' pixels `fit_view` finds the top-down
view (pixels per metre and where the map's origin is: px = u0 + s x, py = v0 - s y), and
`check_screenshot` then asks, for every region, that most of its polygon's pixels show its
colour, and for every robot, that enough pixels of its colour lie around where it is.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from mrs_synthesis.maps.regions import points_in_polygon

from . import colors

Floats = npt.NDArray[np.float64]
Mask = npt.NDArray[np.bool_]
Polygon = Sequence[Sequence[float]]      # [(x, y), ...]

HUE_TOLERANCE = 7.0          # [deg]
REGION_SATURATION = (0.08, 0.75)
ROBOT_SATURATION_MIN = 0.8
VALUE_MIN = 0.12             # darker pixels carry no reliable hue
MIN_REGION_FRACTION = 0.5    # of a region's polygon pixels showing its colour
MIN_ROBOT_FRACTION = 0.3     # of a robot's disc area (in pixels) showing its colour
MAX_RESIDUAL = 1.0           # [m] of a region's centroid from where the fitted view puts it


def hsv(image: npt.ArrayLike) -> tuple[Floats, Floats, Floats]:
    """Hue [deg], saturation and value (each H x W) of an RGB image (H x W x 3, 0..255)."""
    rgb = np.asarray(image, dtype=float)[..., :3] / 255.0
    mx, mn = rgb.max(axis=-1), rgb.min(axis=-1)
    delta = mx - mn
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    safe = np.where(delta > 0, delta, 1.0)
    hue = np.where(mx == r, ((g - b) / safe) % 6,
                   np.where(mx == g, (b - r) / safe + 2, (r - g) / safe + 4)) * 60.0
    hue = np.where(delta > 0, hue, 0.0)
    sat = np.where(mx > 0, delta / np.where(mx > 0, mx, 1.0), 0.0)
    return hue, sat, mx


def hue_mask(h: Floats, s: Floats, v: Floats, hue: float, saturation: tuple[float, float],
             tolerance: float = HUE_TOLERANCE) -> Mask:
    """Pixels of hue `hue` [deg] (within `tolerance`) with saturation in `saturation`
    (lo, hi) and value at least VALUE_MIN."""
    d = np.abs((h - hue + 180.0) % 360.0 - 180.0)
    lo, hi = saturation
    return (d <= tolerance) & (s >= lo) & (s <= hi) & (v >= VALUE_MIN)


def region_mask(h: Floats, s: Floats, v: Floats, index: int) -> Mask:
    return hue_mask(h, s, v, colors.region_hue(index), REGION_SATURATION)


def robot_mask(h: Floats, s: Floats, v: Floats, index: int) -> Mask:
    return hue_mask(h, s, v, colors.robot_hue(index), (ROBOT_SATURATION_MIN, 1.0))


@dataclass(frozen=True)
class View:
    """A top-down view: pixel (u, v) of map point (x, y) is (u0 + scale x, v0 - scale y)."""
    scale: float     # [px/m]
    u0: float        # [px]
    v0: float        # [px]
    residual: float  # [px] the largest distance of a fitted centroid from its region's

    def pixel(self, x: float, y: float) -> tuple[float, float]:
        return self.u0 + self.scale * x, self.v0 - self.scale * y


def polygon_centroid(polygon: Polygon) -> tuple[float, float]:
    pts = np.asarray(polygon, dtype=float)
    x, y = pts[:, 0], pts[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2.0
    return (float(((x + xn) * cross).sum() / (6 * area)),
            float(((y + yn) * cross).sum() / (6 * area)))


def fit_view(world: Sequence[Sequence[float]], pixels: Sequence[Sequence[float]]) -> View:
    """The `View` that maps the points `world` [(x, y)] nearest to `pixels` [(u, v)] in
    the least-squares sense (one scale, y pointing up the screen). ValueError for fewer
    than 2 points."""
    if len(world) < 2 or len(world) != len(pixels):
        raise ValueError(f"need two or more point pairs, got {len(world)} and {len(pixels)}")
    w = np.asarray(world, dtype=float)
    p = np.asarray(pixels, dtype=float)
    # unknowns (s, u0, v0): u = u0 + s x, v = v0 - s y
    rows: list[list[float]] = []
    rhs: list[float] = []
    for (x, y), (u, v) in zip(w, p):
        rows += [[x, 1.0, 0.0], [-y, 0.0, 1.0]]
        rhs += [u, v]
    (s, u0, v0), *_ = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)
    fitted = np.column_stack([u0 + s * w[:, 0], v0 - s * w[:, 1]])
    residual = float(np.max(np.hypot(*(fitted - p).T)))
    return View(float(s), float(u0), float(v0), residual)


@dataclass(frozen=True)
class Finding:
    """What a screenshot shows: per region (name -> fraction of its polygon's pixels in
    its colour), per robot (name -> pixels of its colour near it, and how many were
    asked for), the view, and the problems ([] when it shows everything)."""
    view: View | None
    regions: dict[str, float]
    robots: dict[str, tuple[int, int]]
    problems: list[str]


def polygon_pixels(view: View, polygon: Polygon,
                   shape: tuple[int, ...]) -> tuple[npt.NDArray[np.int_], npt.NDArray[np.int_]]:
    """Pixel coordinates (rows, cols) inside `polygon` [m] under `view`, on the image."""
    uv = [view.pixel(x, y) for x, y in polygon]
    us, vs = [p[0] for p in uv], [p[1] for p in uv]
    u_lo, u_hi = max(0, int(min(us))), min(shape[1] - 1, int(max(us)) + 1)
    v_lo, v_hi = max(0, int(min(vs))), min(shape[0] - 1, int(max(vs)) + 1)
    if u_lo > u_hi or v_lo > v_hi:
        return np.zeros(0, int), np.zeros(0, int)
    vv, uu = np.mgrid[v_lo:v_hi + 1, u_lo:u_hi + 1]
    inside = points_in_polygon(np.column_stack([uu.ravel() + 0.5, vv.ravel() + 0.5]), uv)
    return vv.ravel()[inside], uu.ravel()[inside]


def check_screenshot(image: npt.ArrayLike, regions: Sequence[tuple[str, Polygon]],
                     robots: Sequence[tuple[str, int, float, Sequence[tuple[float, float]]]],
                     min_region_pixels: int = 200) -> Finding:
    """Read `image` (H x W x 3) against `regions` [(name, polygon)] in the regions file's
    order and `robots` [(name, index, radius, path)] where `path` is the robot's positions
    [(x, y)] over the time the screenshot may show (its ground truth before and after)."""
    h, s, v = hsv(image)
    problems: list[str] = []
    world: list[tuple[float, float]] = []
    pixels: list[tuple[float, float]] = []
    seen: list[int] = []
    for i, (name, polygon) in enumerate(regions):
        rows, cols = np.nonzero(region_mask(h, s, v, i))
        if len(rows) < min_region_pixels:
            problems.append(f"region {name}: {len(rows)} pixels of its colour "
                            f"(hue {colors.region_hue(i)}), fewer than {min_region_pixels}")
            continue
        world.append(polygon_centroid(polygon))
        pixels.append((cols.mean() + 0.5, rows.mean() + 0.5))
        seen.append(i)
    if len(seen) < 2:
        return Finding(None, {}, {}, problems + ["fewer than two regions seen: no view"])
    view = fit_view(world, pixels)
    if view.scale <= 0:
        problems.append(f"the regions' centroids fit no top-down view (scale {view.scale:g})")
        return Finding(view, {}, {}, problems)
    if view.residual > MAX_RESIDUAL * view.scale:
        problems.append(f"the regions' centroids fit a top-down view only to "
                        f"{view.residual / view.scale:.2f} m (at most {MAX_RESIDUAL:g} m)")
    region_found: dict[str, float] = {}
    for i, (name, polygon) in enumerate(regions):
        rows, cols = polygon_pixels(view, polygon, h.shape)
        if len(rows) == 0:
            problems.append(f"region {name} is off the screen")
            continue
        frac = float(region_mask(h, s, v, i)[rows, cols].mean())
        region_found[name] = frac
        if frac < MIN_REGION_FRACTION:
            problems.append(f"region {name}: {frac:.0%} of its pixels show its colour, fewer "
                            f"than {MIN_REGION_FRACTION:.0%}")
    robot_found: dict[str, tuple[int, int]] = {}
    for name, index, radius, path in robots:
        reach = (radius + 0.15) * view.scale
        pts = [view.pixel(x, y) for x, y in path]
        # the window around the path, then the pixels within reach of it
        u_lo = max(0, int(min(p[0] for p in pts) - reach))
        u_hi = min(h.shape[1], int(max(p[0] for p in pts) + reach) + 1)
        v_lo = max(0, int(min(p[1] for p in pts) - reach))
        v_hi = min(h.shape[0], int(max(p[1] for p in pts) + reach) + 1)
        count = 0
        if u_lo < u_hi and v_lo < v_hi:
            win = (slice(v_lo, v_hi), slice(u_lo, u_hi))
            mask = robot_mask(h[win], s[win], v[win], index)
            vv, uu = np.mgrid[v_lo:v_hi, u_lo:u_hi]
            near = np.zeros(mask.shape, dtype=bool)
            for (ua, va), (ub, vb) in zip(pts, pts[1:] or pts):
                near |= _segment_distance(uu + 0.5, vv + 0.5, ua, va, ub, vb) <= reach
            count = int((mask & near).sum())
        want = int(MIN_ROBOT_FRACTION * np.pi * (radius * view.scale) ** 2)
        robot_found[name] = (count, want)
        if count < want:
            problems.append(f"robot {name}: {count} pixels of its colour (hue "
                            f"{colors.robot_hue(index)}) near {path[-1]}, fewer than {want}")
    return Finding(view, region_found, robot_found, problems)


def _segment_distance(u: Floats, v: Floats, ua: float, va: float, ub: float,
                      vb: float) -> Floats:
    du, dv = ub - ua, vb - va
    length2 = du * du + dv * dv
    if length2 == 0:
        return np.hypot(u - ua, v - va)
    t = np.clip(((u - ua) * du + (v - va) * dv) / length2, 0.0, 1.0)
    return np.hypot(u - ua - t * du, v - va - t * dv)
