"""Which regions of a map are adjacent, from the polygons and the map's free space.

Two regions are adjacent when a disc of the robot's radius can pass from one to the other
without entering a third region or an obstacle. On the occupancy grid:

1. configuration space: the free cells whose centre is at least ``robot_radius`` from
   every cell that is not free (occupied, unknown or outside the map), by a Euclidean
   distance transform of the free mask (the classic obstacle growing of Lozano-Perez,
   "Spatial planning: a configuration space approach", IEEE Trans. Computers 32(2), 1983);
   the nearest blocked cell's centre is taken half a cell closer, so the test errs on
   the side of "does not fit";
2. each cell belongs to the first region whose polygon contains its centre, or to none;
3. regions A and B are adjacent when a configuration-space cell of A shares a side with
   one of B, or when both share sides with the same 4-connected component of
   configuration-space cells that belong to no region (the disc's centre then passes
   through unnamed free space, never through a third region).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy import ndimage

from .regions import points_in_polygon

if TYPE_CHECKING:
    from .occupancy import OccupancyMap
    from .regions import Region, RegionMap

NO_REGION = -1
BLOCKED = -2


@dataclass
class Raster:
    """The regions on the grid: `labels[row, col]` is the index of the region containing
    the cell's centre or NO_REGION; `free` and `cspace` are Boolean grids (a free cell, a
    cell where the disc fits)."""

    labels: np.ndarray
    free: np.ndarray
    cspace: np.ndarray
    robot_radius: float


def cell_centres(occupancy: OccupancyMap) -> tuple[np.ndarray, np.ndarray]:
    """Map-frame (x, y) arrays [m] of the centres of all cells, shape (height, width)."""
    rows, cols = np.mgrid[0:occupancy.height, 0:occupancy.width]
    ox, oy, yaw = occupancy.origin
    dx = (cols + 0.5) * occupancy.resolution
    dy = (rows + 0.5) * occupancy.resolution
    if yaw:
        c, s = np.cos(yaw), np.sin(yaw)
        dx, dy = c * dx - s * dy, s * dx + c * dy
    return ox + dx, oy + dy


def region_mask(region: Region, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Boolean grid: which cell centres (`xs`, `ys`) lie inside `region`."""
    xmin, ymin, xmax, ymax = region.bounds
    near = (xs >= xmin) & (xs <= xmax) & (ys >= ymin) & (ys <= ymax)
    mask = np.zeros(xs.shape, dtype=bool)
    if near.any():
        pts = np.stack([xs[near], ys[near]], axis=1)
        mask[near] = points_in_polygon(pts, region.polygon)
    return mask


def configuration_space(occupancy: OccupancyMap, robot_radius: float) -> np.ndarray:
    """Boolean grid: the free cells where a disc of `robot_radius` [m] fits."""
    free = occupancy.free
    padded = np.pad(free, 1, constant_values=False)     # outside the map is blocked
    distance = ndimage.distance_transform_edt(padded)[1:-1, 1:-1] * occupancy.resolution
    return free & (distance - occupancy.resolution / 2 >= robot_radius)


def rasterize(occupancy: OccupancyMap, regions: RegionMap, robot_radius: float | None = None) -> Raster:
    """The `Raster` of `regions` (a RegionMap) on `occupancy`."""
    radius = regions.robot_radius if robot_radius is None else float(robot_radius)
    xs, ys = cell_centres(occupancy)
    labels = np.full(xs.shape, NO_REGION, dtype=np.int32)
    for i, region in enumerate(regions.regions):
        mask = region_mask(region, xs, ys) & (labels == NO_REGION)
        labels[mask] = i
    return Raster(labels, occupancy.free, configuration_space(occupancy, radius), radius)


def _side_pairs(grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (a, b) values of every pair of side-sharing cells of `grid`, both orders."""
    pairs = [(grid[:, :-1], grid[:, 1:]), (grid[:-1, :], grid[1:, :])]
    a = np.concatenate([p[0].ravel() for p in pairs])
    b = np.concatenate([p[1].ravel() for p in pairs])
    return np.concatenate([a, b]), np.concatenate([b, a])


def adjacency_from_raster(raster: Raster, names: Sequence[str]) -> dict[str, set[str]]:
    """name -> set of adjacent names, for the regions `names` (in label order)."""
    lab = np.where(raster.cspace, raster.labels, BLOCKED)
    adjacent: dict[str, set[str]] = {n: set() for n in names}

    def link(i: int, j: int) -> None:
        if i != j:
            adjacent[names[i]].add(names[j])
            adjacent[names[j]].add(names[i])

    a, b = _side_pairs(lab)
    direct = (a >= 0) & (b >= 0) & (a != b)
    for i, j in set(zip(a[direct].tolist(), b[direct].tolist())):
        link(i, j)
    # through unnamed free space: regions touching one component of NO_REGION cells
    components, _ = ndimage.label(lab == NO_REGION)      # 4-connected
    comp_a, _ = _side_pairs(components)
    _, lab_b = _side_pairs(lab)
    touching = (comp_a > 0) & (lab_b >= 0)
    by_component: dict[int, set[int]] = {}
    for comp, region in set(zip(comp_a[touching].tolist(), lab_b[touching].tolist())):
        by_component.setdefault(comp, set()).add(region)
    for component in by_component.values():
        members = sorted(component)
        for k, i in enumerate(members):
            for j in members[k + 1:]:
                link(i, j)
    return adjacent


def compute_adjacency(occupancy: OccupancyMap, regions: RegionMap,
                      robot_radius: float | None = None) -> dict[str, set[str]]:
    """name -> set of adjacent region names for `regions` (a RegionMap) on `occupancy` (an
    OccupancyMap); `robot_radius` [m] defaults to the regions file's (0.2)."""
    raster = rasterize(occupancy, regions, robot_radius)
    return adjacency_from_raster(raster, regions.names)
