"""A* search on the 8-connected grid graph (Hart, Nilsson and Raphael, "A Formal Basis for
the Heuristic Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968).

The heuristic is the octile distance, admissible and consistent because every cell weight
is at least 1, so the first time the goal leaves the open list its cost is minimal. Ties
in f are broken towards the larger g (deeper nodes first), which keeps the expansions near
the straight line in open space. Pure Python over flat lists and a binary heap: the
reference search (and the one to read); `dijkstra` finds the same costs in compiled code,
several times faster, and is the planner's default.
"""

from __future__ import annotations

import heapq
import math

from . import NoPathError
from .gridgraph import SQRT2, Cell, GridGraph


def astar(graph: GridGraph, start: Cell, goal: Cell) -> list[Cell]:
    """The cheapest path from cell `start` to cell `goal` (both (row, col)) of `graph`.

    Returns the list of cells from start to goal. Raises `NoPathError` (UNREACHABLE) when
    the goal cannot be reached; both cells must be passable (the planner checks).
    """
    weight = graph.weight.tolist()
    neighbours = list(zip(graph.offsets.tolist(), graph.steps.tolist()))
    stride = graph.stride
    s, g = graph.node(*start), graph.node(*goal)
    g_row, g_col = divmod(g, stride)
    inf = math.inf
    diag = SQRT2 - 2.0
    best: dict[int, float] = {s: 0.0}
    parent: dict[int, int] = {s: -1}
    closed = bytearray(len(weight))
    heap = [(graph.octile(start, goal), 0.0, s)]
    pop, push = heapq.heappop, heapq.heappush
    while heap:
        _, neg_d, u = pop(heap)
        if closed[u]:
            continue
        if u == g:
            return _cells(graph, parent, g)
        closed[u] = 1
        d = -neg_d
        wu = weight[u]
        for off, step in neighbours:
            v = u + off
            wv = weight[v]
            if wv == inf or closed[v]:
                continue
            nd = d + step * (wu + wv) * 0.5
            if nd < best.get(v, inf):
                best[v] = nd
                parent[v] = u
                v_row, v_col = divmod(v, stride)
                dr = abs(v_row - g_row)
                dc = abs(v_col - g_col)
                # octile distance: dr + dc + (sqrt2 - 2) * min(dr, dc)
                h = dr + dc + diag * (dr if dr < dc else dc)
                push(heap, (nd + h, -nd, v))
    raise NoPathError(NoPathError.UNREACHABLE, f"from cell {start} to cell {goal}")


def _cells(graph: GridGraph, parent: dict[int, int], node: int) -> list[Cell]:
    cells: list[Cell] = []
    while node != -1:
        cells.append(graph.cell(node))
        node = parent[node]
    cells.reverse()
    return cells
