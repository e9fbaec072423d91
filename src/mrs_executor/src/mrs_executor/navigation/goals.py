"""Where to drive for a region goal: a point the robot can reach, well inside the region
and away from walls.

Every cell centre inside the region's polygon is scored by its depth, the smaller of its
distance to the nearest obstacle and its distance to the polygon's boundary. The cells
deep enough (depth >= `margin`, or the deepest the region offers when it is smaller) and
in the robot's connected piece of free space (8-connected labelling of the passable
cells, so "reachable" is exact) are candidates; the one nearest to the robot wins, so a
robot entering a room stops soon after the door rather than crossing to the far wall.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from mrs_synthesis.maps.regions import points_in_polygon

from . import InvalidGoalError, NoPathError
from .costmap import Bools, Costmap, Floats
from .pose2d import PoseLike

if TYPE_CHECKING:
    from mrs_synthesis.maps.regions import Region, RegionMap

Index = npt.NDArray[np.int64]


def boundary_distance(points: npt.ArrayLike, polygon: list[tuple[float, float]]) -> Floats:
    """Distance [m] from each of `points` (N x 2) to the nearest edge of `polygon`."""
    pts = np.asarray(points, dtype=float)
    best = np.full(len(pts), np.inf)
    for (x1, y1), (x2, y2) in zip(polygon, polygon[1:] + polygon[:1]):
        d = np.array([x2 - x1, y2 - y1])
        length2 = max(float(d @ d), 1e-12)
        t = np.clip(((pts[:, 0] - x1) * d[0] + (pts[:, 1] - y1) * d[1]) / length2, 0.0, 1.0)
        best = np.minimum(best, np.hypot(pts[:, 0] - x1 - t * d[0], pts[:, 1] - y1 - t * d[1]))
    return best


def region_cells(costmap: Costmap, region: Region) -> tuple[Index, Index, Floats]:
    """(rows, cols, centres) of the costmap cells whose centres lie inside `region`."""
    xmin, ymin, xmax, ymax = region.bounds
    corners = np.array([[xmin, ymin], [xmax, ymin], [xmin, ymax], [xmax, ymax]])
    rows, cols = costmap.world_to_cells(corners)
    r0, r1 = max(int(rows.min()), 0), min(int(rows.max()) + 1, costmap.shape[0])
    c0, c1 = max(int(cols.min()), 0), min(int(cols.max()) + 1, costmap.shape[1])
    rr, cc = np.mgrid[r0:r1, c0:c1]
    rr, cc = rr.ravel(), cc.ravel()
    centres = costmap.cells_to_world(rr, cc)
    inside = points_in_polygon(centres, region.polygon) if len(centres) else np.zeros(0, bool)
    return rr[inside], cc[inside], centres[inside]


class RegionCells:
    """`region_cells` of every region of a RegionMap on one costmap, computed once: they
    depend only on the costmap's geometry (shape, resolution, origin), which a Costmap
    keeps. A navigator asks for them at every goal (`corridor`), which on the warehouse
    of ten's 35 regions took 14 ms a costmap."""

    def __init__(self, costmap: Costmap, regions: RegionMap) -> None:
        self.cells = {r.name: region_cells(costmap, r) for r in regions.regions}
        self.anywhere = np.zeros(costmap.shape, dtype=bool)
        for rows, cols, _ in self.cells.values():
            self.anywhere[rows, cols] = True


def corridor(costmap: Costmap, regions: RegionMap, names: Collection[str],
             cells: RegionCells | None = None) -> Bools:
    """Bool grid of the cells whose centres lie in one of the regions `names` of the
    RegionMap `regions`, or in no region at all: where a move between adjacent regions
    may take the robot's centre without entering a third region (the adjacency of
    `mrs_synthesis.maps.adjacency`). `cells`: the regions' cells on this costmap, when
    already known."""
    if cells is None:
        cells = RegionCells(costmap, regions)
    mask = ~cells.anywhere
    for name in names:
        rows, cols, _ = cells.cells[name]
        mask[rows, cols] = True
    return mask


def depth(costmap: Costmap, region: Region, rows: Index, cols: Index, centres: Floats) -> Floats:
    """The depth [m] of region cells: min(clearance from obstacles, boundary distance)."""
    return np.minimum(costmap.distance[rows, cols], boundary_distance(centres, region.polygon))


def region_goal(costmap: Costmap, region: Region, start: PoseLike,
                margin: float = 0.4) -> tuple[float, float]:
    """The point (x, y) to drive to for `region`, from the robot at `start` (x, y).

    Raises `NoPathError`: GOAL_BLOCKED when no cell of the region fits the robot,
    UNREACHABLE when none is connected to the robot's free space, START_BLOCKED or
    OUTSIDE_MAP for the start.
    """
    rows, cols, centres = region_cells(costmap, region)
    passable = costmap.traversable()
    ok = passable[rows, cols]
    if not ok.any():
        raise NoPathError(NoPathError.GOAL_BLOCKED, f"no free cell of region {region.name} "
                          f"fits the robot")
    rows, cols, centres = rows[ok], cols[ok], centres[ok]
    labels, _ = ndimage.label(passable, structure=np.ones((3, 3)))
    here = _start_label(costmap, labels, start)
    reachable = labels[rows, cols] == here
    if not reachable.any():
        raise NoPathError(NoPathError.UNREACHABLE, f"region {region.name} is not connected "
                          f"to the robot's free space")
    rows, cols, centres = rows[reachable], cols[reachable], centres[reachable]
    d = depth(costmap, region, rows, cols, centres)
    deep = d >= min(margin, float(d.max())) - 1e-9
    candidates = centres[deep]
    k = int(np.argmin(np.hypot(candidates[:, 0] - start[0], candidates[:, 1] - start[1])))
    return float(candidates[k, 0]), float(candidates[k, 1])


def pose_goal(costmap: Costmap, regions: RegionMap, name: str, pose: PoseLike,
              margin: float = 0.4, keep_to_regions: bool = True) -> tuple[float, float, float]:
    """The pose goal (x, y, yaw) that stands for region goal `name` of the RegionMap
    `regions`, for a robot at `pose` (x, y, yaw): what a `move_base` server is sent when
    the executor drives through that interface.

    The point is the navigator's for the same region goal: `region_goal` on `costmap`,
    restricted as the navigator restricts a region goal's path with `keep_to_regions`
    (to the robot's region, the goal region and cells of no region, `corridor`), and
    unrestricted when the region cannot be reached that way (the navigator then plans
    across other regions too). The yaw faces from the robot to the point, so that the
    server's final turn is short. `costmap.allowed` is restored before returning (the
    costmap is modified only meanwhile). Raises `NoPathError` as `region_goal` does, and
    `InvalidGoalError` for a name that is no region of `regions`.
    """
    if name not in regions.names:
        raise InvalidGoalError(f"unknown region '{name}'; regions: {', '.join(regions.names)}")
    allowed = None
    if keep_to_regions:
        names = {name}
        here = regions.region_at(pose[0], pose[1])
        if here is not None:
            names.add(here)
        allowed = corridor(costmap, regions, names)
    before = costmap.allowed
    try:
        costmap.restrict(allowed)
        try:
            x, y = region_goal(costmap, regions[name], pose[:2], margin)
        except NoPathError:
            if allowed is None:
                raise
            costmap.restrict(None)
            x, y = region_goal(costmap, regions[name], pose[:2], margin)
    finally:
        costmap.restrict(before)
    dx, dy = x - pose[0], y - pose[1]
    yaw = math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-6 else float(pose[2])
    return x, y, yaw


def _start_label(costmap: Costmap, labels: npt.NDArray[np.integer[Any]],
                 start: PoseLike) -> np.integer[Any]:
    """The component label of the robot's cell, or of the nearest passable cell around
    it when the robot stands in the inflated zone (as the planner escapes)."""
    row, col = costmap.world_to_cell(*start)
    if not costmap.contains(row, col):
        raise NoPathError(NoPathError.OUTSIDE_MAP, f"start ({start[0]:.2f}, {start[1]:.2f})")
    reach = int(np.ceil((costmap.inscribed_radius + 2 * costmap.resolution) / costmap.resolution))
    r0, c0 = max(row - reach, 0), max(col - reach, 0)
    window = labels[r0:row + reach + 1, c0:col + reach + 1]
    rr, cc = np.nonzero(window)
    if len(rr) == 0:
        raise NoPathError(NoPathError.START_BLOCKED, f"at ({start[0]:.2f}, {start[1]:.2f})")
    k = int(np.argmin((rr + r0 - row) ** 2 + (cc + c0 - col) ** 2))
    return window[rr[k], cc[k]]


def arrived(region: Region, xy: PoseLike, margin: float) -> bool:
    """Whether point `xy` lies inside `region` at least `margin` [m] from its boundary."""
    point = np.array([xy], dtype=float)
    if not points_in_polygon(point, region.polygon)[0]:
        return False
    return bool(boundary_distance(point, region.polygon)[0] >= margin)
