"""Dijkstra's search of the 8-connected grid graph in compiled code (Dijkstra, "A note on
two problems in connexion with graphs", Numerische Mathematik 1, 1959), through
`scipy.sparse.csgraph.dijkstra`.

The graph's passable cells become a CSR matrix built with numpy alone (no sorting: the
rows come out grouped because the (node, direction) table is raveled row-major). The
search is bounded: first to a cost of a few times the octile lower bound, then without a
bound only if the goal was not reached, so a short trip on a large map stays cheap. It
returns the same optimal cost as `astar` (ties between equal paths may differ) and is the
planner's default search.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra as csgraph_dijkstra

from . import NoPathError
from .gridgraph import Cell, GridGraph


class CompiledGraph:
    """A `GridGraph`'s passable cells as a CSR matrix (`matrix`), with `ids` (padded node
    -> compressed id, -1 when blocked) and `nodes` (compressed id -> padded node).

    Built from shifted views of the padded weight grid, one neighbour direction at a
    time, so no step gathers from random places of a large array."""

    def __init__(self, graph: GridGraph) -> None:
        rows, cols = graph.shape
        weight = graph.weight.reshape(rows + 2, cols + 2)
        inner = weight[1:-1, 1:-1]
        passable = np.isfinite(inner)
        n = int(passable.sum())
        ids = np.full((rows + 2, cols + 2), -1, dtype=np.int32)
        ids[1:-1, 1:-1][passable] = np.arange(n, dtype=np.int32)
        self.ids = ids.ravel()
        self.nodes = np.flatnonzero(self.ids >= 0)
        stride = graph.stride
        nbr = np.empty((n, 8), dtype=np.int32)
        w = np.empty((n, 8))
        for k, offset in enumerate(graph.offsets):
            dr, dc = _direction(int(offset), stride)
            nbr[:, k] = ids[1 + dr:rows + 1 + dr, 1 + dc:cols + 1 + dc][passable]
            w[:, k] = weight[1 + dr:rows + 1 + dr, 1 + dc:cols + 1 + dc][passable]
        w += inner[passable][:, None]
        w *= 0.5 * graph.steps
        valid = nbr >= 0
        indptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(valid.sum(axis=1), out=indptr[1:])
        self.matrix = csr_matrix((w[valid], nbr[valid], indptr), shape=(n, n))
        self.version = graph.version


def _direction(offset: int, stride: int) -> tuple[int, int]:
    """(drow, dcol) of a neighbour offset on the padded grid."""
    dr = (offset + 1) // stride if offset > 0 else -((-offset + 1) // stride)
    return dr, offset - dr * stride


def dijkstra(graph: GridGraph, start: Cell, goal: Cell, compiled: CompiledGraph | None = None,
             bound_factor: float = 3.0) -> list[Cell]:
    """The cheapest path from cell `start` to cell `goal` (both (row, col), passable).

    `compiled` is a `CompiledGraph` of `graph` to reuse (built when None). Returns the list
    of cells from start to goal; raises `NoPathError` (UNREACHABLE).
    """
    if compiled is None:
        compiled = CompiledGraph(graph)
    s = compiled.ids[graph.node(*start)]
    g = compiled.ids[graph.node(*goal)]
    if s < 0 or g < 0:
        raise AssertionError(f"dijkstra needs passable cells, got {start} and {goal}")
    limit = bound_factor * (graph.octile(start, goal) + 2.0)
    for bound in (limit, np.inf):
        dist, pred = csgraph_dijkstra(compiled.matrix, directed=True, indices=int(s),
                                      return_predecessors=True, limit=bound)
        if np.isfinite(dist[g]):
            return _cells(graph, compiled, pred, int(g))
    raise NoPathError(NoPathError.UNREACHABLE, f"from cell {start} to cell {goal}")


def _cells(graph: GridGraph, compiled: CompiledGraph, pred: npt.NDArray[np.int32],
           g: int) -> list[Cell]:
    ids: list[int] = []
    node = g
    while node >= 0:
        ids.append(node)
        node = pred[node]
    nodes = compiled.nodes[np.array(ids[::-1])]
    stride = graph.stride
    return [(int(n // stride) - 1, int(n % stride) - 1) for n in nodes]
