"""Cover the occupied cells of a grid with few axis-aligned rectangles.

The simulated world turns each rectangle into one static PyBullet box. One box per cell
would be slow (thousands of bodies in the broadphase) and leaves seams between boxes that a
ray running along a cell edge can slip through; PyBullet compound shapes keep only 16
children, so a single compound body is no option either.

Algorithm (run merging, a form of "greedy meshing"): split each row into maximal runs of
occupied cells, then stack a run onto the rectangle that ends on the row below with exactly
the same column span. The result is a partition of the occupied cells into disjoint
rectangles. It is computed along rows and along columns and the smaller cover is kept: thin
horizontal walls merge well along rows, thin vertical walls along columns. A minimum
partition exists in polynomial time (Ohtsuki 1982, via bipartite matching) but run merging
is within a small factor of it on floor plans and takes time linear in the number of runs.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

Rect = tuple[int, int, int, int]         # (row, col, n_rows, n_cols)


def row_runs(row: npt.ArrayLike) -> list[tuple[int, int]]:
    """[(start, end), ...]: maximal runs of True in a 1-D boolean array (end exclusive)."""
    padded = np.concatenate(([False], np.asarray(row, dtype=bool), [False]))
    edges = np.flatnonzero(padded[1:] != padded[:-1])
    return list(zip(edges[0::2].tolist(), edges[1::2].tolist()))


def merge_runs(grid: npt.ArrayLike) -> list[Rect]:
    """Partition the True cells of `grid` (rows x cols) into rectangles by run merging.

    Returns a list of (row, col, n_rows, n_cols): the lowest row and column of each
    rectangle and its size in cells. Rectangles are disjoint and cover every True cell.
    """
    grid = np.asarray(grid, dtype=bool)
    done: list[Rect] = []
    open_rects: dict[tuple[int, int], list[int]] = {}  # (col0, col1) -> [row0, n_rows] ending on the last row
    for r in range(grid.shape[0]):
        runs = row_runs(grid[r])
        next_open: dict[tuple[int, int], list[int]] = {}
        for span in runs:
            rect = open_rects.pop(span, None)
            if rect is None:
                rect = [r, 0]
            rect[1] += 1
            next_open[span] = rect
        for (c0, c1), (r0, n) in open_rects.items():
            done.append((r0, c0, n, c1 - c0))
        open_rects = next_open
    for (c0, c1), (r0, n) in open_rects.items():
        done.append((r0, c0, n, c1 - c0))
    return sorted(done)


def cover_rectangles(grid: npt.ArrayLike) -> list[Rect]:
    """The smaller of the row-wise and the column-wise run-merging partitions of `grid`,
    as sorted (row, col, n_rows, n_cols) tuples."""
    grid = np.asarray(grid, dtype=bool)
    by_rows = merge_runs(grid)
    by_cols = [(r, c, nr, nc) for (c, r, nc, nr) in merge_runs(grid.T)]
    return by_rows if len(by_rows) <= len(by_cols) else sorted(by_cols)


def rasterize(rects: Sequence[Rect], shape: tuple[int, int]) -> npt.NDArray[np.bool_]:
    """The boolean grid covered by `rects` (for checks); raises if two rectangles overlap."""
    out = np.zeros(shape, dtype=np.int32)
    for r, c, nr, nc in rects:
        out[r:r + nr, c:c + nc] += 1
    if (out > 1).any():
        raise AssertionError("rectangles overlap")
    return out.astype(bool)
