"""A 2-D costmap: the static map inflated by the robot's radius, as costmap_2d's inflation
layer does it (ROS navigation, costmap_2d 1.16, `InflationLayer::computeCost`).

Cell costs (uint8, costmap_2d's constants):
- `LETHAL` (254): an obstacle cell (occupied in the map, or marked from the laser);
- `INSCRIBED` (253): the robot's centre here puts its body on an obstacle
  (distance to the nearest obstacle cell centre <= `inscribed_radius`);
- unknown cells of the map are obstacles when `unknown_is_lethal` (the default: this
  workspace's maps enclose their free space), free otherwise (costmap_2d's
  `track_unknown_space: false`);
- otherwise `252 * exp(-cost_scaling_factor * (d - inscribed_radius))` for distances d up
  to `inflation_radius`, and 0 (free) beyond.

Distances come from one Euclidean distance transform of the obstacle cells (scipy), so
inflating a whole map costs one pass. Obstacles marked from the laser (`mark`) are
inflated in a window around them and combined with the static distances by a minimum.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from scipy import ndimage

if TYPE_CHECKING:
    from mrs_synthesis.maps.occupancy import OccupancyMap

Floats = npt.NDArray[np.float64]
Bools = npt.NDArray[np.bool_]
Costs = npt.NDArray[np.uint8]
Cells = tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]    # (rows, cols)

FREE = 0
INSCRIBED = 253
LETHAL = 254
MAX_NON_OBSTACLE = INSCRIBED - 1  # 252


def inflation_cost(distance: npt.ArrayLike, inscribed_radius: float, inflation_radius: float,
                   cost_scaling_factor: float) -> Costs:
    """costmap_2d's cost of a cell at `distance` [m] from the nearest obstacle cell centre
    (array in, uint8 array out)."""
    d = np.asarray(distance, dtype=float)
    decay = MAX_NON_OBSTACLE * np.exp(-cost_scaling_factor * (d - inscribed_radius))
    cost = np.where(d <= inflation_radius, decay, 0.0).astype(np.uint8)
    cost[d <= inscribed_radius] = INSCRIBED
    cost[d <= 0.0] = LETHAL
    return cost


class Costmap:
    """Costs over the cells of an `OccupancyMap` (`cost[row, col]`, row 0 at the bottom).

    Attributes: `resolution` [m], `origin` (x, y, yaw), `shape` (rows, cols), `cost`
    (uint8), `distance` (metres from each cell centre to the nearest obstacle cell centre,
    static and marked obstacles), `static_distance`, `inscribed_radius`,
    `inflation_radius`, `cost_scaling_factor`.
    """

    def __init__(self, grid: OccupancyMap, inscribed_radius: float = 0.105,
                 inflation_radius: float = 0.5, cost_scaling_factor: float = 5.0,
                 unknown_is_lethal: bool = True) -> None:
        if inscribed_radius < 0 or inflation_radius < inscribed_radius:
            raise ValueError(f"need 0 <= inscribed_radius <= inflation_radius, got "
                             f"{inscribed_radius} and {inflation_radius}")
        self.resolution = grid.resolution
        self.origin = grid.origin
        self.inscribed_radius = float(inscribed_radius)
        self.inflation_radius = float(inflation_radius)
        self.cost_scaling_factor = float(cost_scaling_factor)
        data = np.asarray(grid.data)
        self.static_obstacles: Bools = data > 50
        if unknown_is_lethal:
            self.static_obstacles = self.static_obstacles | (data < 0)
        self.shape: tuple[int, int] = (data.shape[0], data.shape[1])
        self.static_distance = self._distance(self.static_obstacles)
        self.marked = np.zeros(self.shape, dtype=bool)
        self.allowed: Bools | None = None   # cells the robot's centre may use (None: all), see `restrict`
        self.distance = self.static_distance
        self.cost = self._costs(self.distance)
        self.version = 0  # bumped whenever the costs change

    def _distance(self, obstacles: Bools) -> Floats:
        if not obstacles.any():
            return np.full(obstacles.shape, np.inf)
        return ndimage.distance_transform_edt(~obstacles, sampling=self.resolution)

    def _costs(self, distance: Floats) -> Costs:
        cost = inflation_cost(distance, self.inscribed_radius, self.inflation_radius,
                              self.cost_scaling_factor)
        if self.allowed is not None:
            cost[~self.allowed] = LETHAL
        return cost

    def restrict(self, allowed: npt.ArrayLike | None) -> None:
        """Keep the robot's centre to the cells of the bool grid `allowed` (None: lift the
        restriction): the others become LETHAL, without inflation (the body may reach
        over the border of the allowed cells, the centre may not). Modifies `allowed`,
        `cost`, `version`."""
        if allowed is None and self.allowed is None:
            return
        self.allowed = None if allowed is None else np.asarray(allowed, dtype=bool)
        self.cost = self._costs(self.distance)
        self.version += 1

    # -- geometry -----------------------------------------------------------------------
    def world_to_cells(self, xy: npt.ArrayLike) -> Cells:
        """(rows, cols) int arrays of the cells containing map-frame points `xy` (N x 2)."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        ox, oy, yaw = self.origin
        dx, dy = xy[:, 0] - ox, xy[:, 1] - oy
        if yaw:
            c, s = math.cos(-yaw), math.sin(-yaw)
            dx, dy = c * dx - s * dy, s * dx + c * dy
        return (np.floor(dy / self.resolution).astype(np.int64),
                np.floor(dx / self.resolution).astype(np.int64))

    def cells_to_world(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> Floats:
        """N x 2 map-frame centres of cells (rows, cols)."""
        ox, oy, yaw = self.origin
        dx = (np.asarray(cols, dtype=float) + 0.5) * self.resolution
        dy = (np.asarray(rows, dtype=float) + 0.5) * self.resolution
        if yaw:
            c, s = math.cos(yaw), math.sin(yaw)
            dx, dy = c * dx - s * dy, s * dx + c * dy
        return np.stack([ox + dx, oy + dy], axis=-1)

    def world_to_cell(self, x: float, y: float) -> tuple[int, int]:
        rows, cols = self.world_to_cells([[x, y]])
        return int(rows[0]), int(cols[0])

    def cell_to_world(self, row: int, col: int) -> tuple[float, float]:
        x, y = self.cells_to_world([row], [col])[0]
        return float(x), float(y)

    def contains(self, row: int, col: int) -> bool:
        return 0 <= row < self.shape[0] and 0 <= col < self.shape[1]

    def traversable(self) -> Bools:
        """Boolean grid: cells the robot's centre may occupy (cost below INSCRIBED)."""
        return self.cost < INSCRIBED

    def cost_at(self, x: float, y: float) -> int:
        """The cost of the cell under map-frame point (x, y); LETHAL outside the map."""
        row, col = self.world_to_cell(x, y)
        return int(self.cost[row, col]) if self.contains(row, col) else LETHAL

    def clearance_at(self, x: float, y: float) -> float:
        """Distance [m] from (x, y)'s cell to the nearest obstacle; 0 outside the map."""
        row, col = self.world_to_cell(x, y)
        return float(self.distance[row, col]) if self.contains(row, col) else 0.0

    # -- obstacles seen by the laser ----------------------------------------------------
    def mark(self, xy: Floats | Sequence[Sequence[float]]) -> bool:
        """Replace the marked obstacles by the cells under points `xy` (N x 2, map frame)
        and re-inflate. Returns whether the costs changed. Modifies `marked`, `distance`,
        `cost`, `version`."""
        marked = np.zeros(self.shape, dtype=bool)
        if len(xy):
            rows, cols = self.world_to_cells(xy)
            inside = (rows >= 0) & (rows < self.shape[0]) & (cols >= 0) & (cols < self.shape[1])
            marked[rows[inside], cols[inside]] = True
        marked &= ~self.static_obstacles
        if np.array_equal(marked, self.marked):
            return False
        self.marked = marked
        self.distance = self.static_distance.copy()
        if marked.any():
            self._inflate_marked(marked)
        self.cost = self._costs(self.distance)
        self.version += 1
        return True

    def _inflate_marked(self, marked: Bools) -> None:
        """Lower `distance` near the marked cells (a window of the inflation radius)."""
        rows, cols = np.nonzero(marked)
        pad = int(math.ceil(self.inflation_radius / self.resolution)) + 1
        r0, r1 = max(rows.min() - pad, 0), min(rows.max() + pad + 1, self.shape[0])
        c0, c1 = max(cols.min() - pad, 0), min(cols.max() + pad + 1, self.shape[1])
        window = marked[r0:r1, c0:c1]
        local = ndimage.distance_transform_edt(~window, sampling=self.resolution)
        np.minimum(self.distance[r0:r1, c0:c1], local, out=self.distance[r0:r1, c0:c1])


def occupancy_values(cost: npt.ArrayLike) -> npt.NDArray[np.int8]:
    """The costs as nav_msgs/OccupancyGrid values, as costmap_2d publishes its costmap
    (`Costmap2DPublisher`'s translation table): FREE -> 0, LETHAL -> 100, INSCRIBED -> 99,
    the costs 1..252 in between -> 1..98, anything above LETHAL (unknown) -> -1.
    Returns an int8 array of the shape of `cost`."""
    c = np.asarray(cost, dtype=np.int64)
    out = (1 + (97 * (c - 1)) // 251).astype(np.int8)
    out[c == FREE] = 0
    out[c == INSCRIBED] = 99
    out[c == LETHAL] = 100
    out[c > LETHAL] = -1
    return out
