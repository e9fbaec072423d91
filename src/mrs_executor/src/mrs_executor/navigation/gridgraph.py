"""The 8-connected grid graph that the planners search, built from a costmap.

A cell the robot's centre may occupy (cost below INSCRIBED) has the traversal weight
`1 + cost_factor * cost / 252` per cell length, so paths keep away from walls where there
is room, as global_planner's `neutral_cost + cost_factor * cost` does (ROS navigation,
global_planner 1.16). The edge between 8-neighbours u and v costs
`step * (w(u) + w(v)) / 2` cells, with step 1 (straight) or sqrt(2) (diagonal); the total
is reported in metres of weighted length. Blocked cells have weight infinity.

Cells are numbered on a grid padded by one blocked cell on every side, so a neighbour
index never leaves the array: cell (row, col) is node `(row + 1) * (cols + 2) + col + 1`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .costmap import INSCRIBED, MAX_NON_OBSTACLE, Costmap

Cell = tuple[int, int]       # (row, col)

SQRT2 = math.sqrt(2.0)


class GridGraph:
    """Weights and neighbourhoods of a costmap's cells.

    Attributes: `shape` (rows, cols) of the costmap, `stride` (cols + 2), `weight`
    (padded flat float array, inf where blocked), `offsets` and `steps` (the eight
    neighbour index offsets and their lengths [cells]), `resolution` [m/cell].
    """

    def __init__(self, costmap: Costmap, cost_factor: float = 3.0) -> None:
        self.shape = costmap.shape
        self.resolution = costmap.resolution
        self.cost_factor = float(cost_factor)
        rows, cols = self.shape
        self.stride = cols + 2
        cost = costmap.cost.astype(float)
        weight = 1.0 + self.cost_factor * cost / MAX_NON_OBSTACLE
        weight[costmap.cost >= INSCRIBED] = np.inf
        padded = np.full((rows + 2, cols + 2), np.inf)
        padded[1:-1, 1:-1] = weight
        self.weight = padded.ravel()
        s = self.stride
        self.offsets = np.array([1, -1, s, -s, s + 1, s - 1, -s + 1, -s - 1], dtype=np.int64)
        self.steps = np.array([1.0] * 4 + [SQRT2] * 4)
        self.version = costmap.version

    @property
    def size(self) -> int:
        """Number of nodes of the padded grid."""
        return len(self.weight)

    def node(self, row: int, col: int) -> int:
        return (row + 1) * self.stride + col + 1

    def cell(self, node: int) -> Cell:
        r, c = divmod(int(node), self.stride)
        return r - 1, c - 1

    def passable(self, row: int, col: int) -> bool:
        return 0 <= row < self.shape[0] and 0 <= col < self.shape[1] and \
            math.isfinite(self.weight[self.node(row, col)])

    def octile(self, a: Cell, b: Cell) -> float:
        """Octile distance [cells] between cells a and b: the unit-weight path length,
        a lower bound on any path's cost since every weight is at least 1."""
        dr, dc = abs(a[0] - b[0]), abs(a[1] - b[1])
        return max(dr, dc) + (SQRT2 - 1.0) * min(dr, dc)

    def path_cost(self, cells: Sequence[Cell]) -> float:
        """The weighted length [m] of a path of 8-adjacent cells (inf if one is blocked or
        two consecutive cells are not neighbours)."""
        total = 0.0
        for (r0, c0), (r1, c1) in zip(cells, cells[1:]):
            dr, dc = abs(r1 - r0), abs(c1 - c0)
            if max(dr, dc) != 1:
                return math.inf
            w0, w1 = self.weight[self.node(r0, c0)], self.weight[self.node(r1, c1)]
            total += (SQRT2 if dr and dc else 1.0) * (w0 + w1) / 2.0
        return total * self.resolution
