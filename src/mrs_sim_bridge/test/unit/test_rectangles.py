"""Run merging covers exactly the occupied cells with disjoint rectangles, and few."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from mrs_sim_bridge.rectangles import cover_rectangles, merge_runs, rasterize, row_runs


def test_row_runs():
    got = row_runs([0, 1, 1, 0, 1, 0, 0, 1])
    assert got == [(1, 3), (4, 5), (7, 8)], got
    assert row_runs([0, 0]) == []
    assert row_runs([1, 1]) == [(0, 2)]


def test_border_of_a_room_is_four_rectangles():
    grid = np.zeros((80, 160), dtype=bool)
    grid[:2, :] = grid[-2:, :] = True
    grid[:, :2] = grid[:, -2:] = True
    rects = cover_rectangles(grid)
    assert len(rects) == 4, rects
    assert (rasterize(rects, grid.shape) == grid).all()


def test_the_better_direction_is_kept():
    # a comb: a vertical spine (columns 0-1) with three horizontal teeth
    grid = np.zeros((31, 11), dtype=bool)
    grid[:, 0:2] = True
    grid[[5, 15, 25], :] = True
    assert len(merge_runs(grid)) == 7          # row-wise: 4 spine pieces + 3 teeth
    got = cover_rectangles(grid)
    assert len(got) == 4, got                  # column-wise: the spine + 3 teeth
    assert (rasterize(got, grid.shape) == grid).all()
    assert len(cover_rectangles(grid.T)) == 4  # and the same when the comb lies down


def test_empty_grid():
    assert cover_rectangles(np.zeros((5, 5), dtype=bool)) == []


@settings(max_examples=60, deadline=None)
@given(arrays(np.bool_, st.tuples(st.integers(1, 25), st.integers(1, 25))))
def test_cover_is_an_exact_partition(grid):
    rects = cover_rectangles(grid)
    assert (rasterize(rects, grid.shape) == grid).all()
    assert len(rects) <= grid.sum()
