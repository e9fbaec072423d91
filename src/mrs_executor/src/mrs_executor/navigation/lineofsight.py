"""Path shortening by line of sight ("string pulling", as in the post-smoothing of
Botea, Mueller and Schaeffer, "Near Optimal Hierarchical Path-Finding", J. Game Dev. 1,
2004, with the cost bound below).

From each kept waypoint, the path jumps to the farthest later cell that the straight
segment reaches through cells that are passable and no costlier than the most expensive
cell of the grid path it replaces, so a shortcut never runs closer to a wall than the
planned path already did. The farthest cell is found by galloping (steps 1, 2, 4, ...)
and then bisecting; every accepted segment is checked, so the result is always clear.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .costmap import INSCRIBED, Costs
from .gridgraph import Cell

Index = npt.NDArray[np.int64]


def segment_cells(a: Cell, b: Cell) -> tuple[Index, Index]:
    """(rows, cols) of the cells a straight segment between cell centres a and b crosses,
    sampled at a quarter cell (a superset of the cells the centre line touches)."""
    (r0, c0), (r1, c1) = a, b
    n = int(4 * max(abs(r1 - r0), abs(c1 - c0))) + 1
    t = np.linspace(0.0, 1.0, n + 1)
    rows = np.floor(r0 + 0.5 + t * (r1 - r0)).astype(np.int64)
    cols = np.floor(c0 + 0.5 + t * (c1 - c0)).astype(np.int64)
    return rows, cols


def visible(cost: Costs, a: Cell, b: Cell, bound: int) -> bool:
    """Whether the segment from cell a to cell b crosses only cells with cost <= bound
    (and below INSCRIBED)."""
    rows, cols = segment_cells(a, b)
    c = cost[rows, cols]
    return bool(c.max() <= min(bound, INSCRIBED - 1))


def shorten(cost: Costs, cells: Sequence[Cell]) -> list[Cell]:
    """The waypoints (a sub-list of `cells`, first and last kept) of the shortened path.

    `cost` is the costmap's uint8 grid, `cells` an 8-connected path of (row, col).
    """
    if len(cells) <= 2:
        return list(cells)
    path_cost = cost[tuple(np.array(cells).T)]
    kept = [0]
    i, last = 0, len(cells) - 1
    while i < last:
        j = _farthest(cost, cells, path_cost, i, last)
        kept.append(j)
        i = j
    return [cells[k] for k in kept]


def _farthest(cost: Costs, cells: Sequence[Cell], path_cost: Costs, i: int, last: int) -> int:
    """The largest j in (i, last] found by galloping then bisection with cells[i] ->
    cells[j] visible under the cost bound of path cells i..j."""

    def ok(j: int) -> bool:
        return visible(cost, cells[i], cells[j], int(path_cost[i:j + 1].max()))

    good, step = i + 1, 1
    while good + step <= last and ok(good + step):
        good += step
        step *= 2
    bad = min(good + step, last + 1)
    while bad - good > 1:
        mid = (good + bad) // 2
        if ok(mid):
            good = mid
        else:
            bad = mid
    return good
