"""Dijkstra's search of the 8-connected grid graph in compiled code (Dijkstra, "A note on
two problems in connexion with graphs", Numerische Mathematik 1, 1959), through
`scipy.sparse.csgraph.dijkstra`.

The graph's passable cells become a CSR matrix built with numpy alone (no sorting: the
rows come out grouped because the (node, direction) table is raveled row-major). The
search is bounded: first to a cost of a few times the octile lower bound, then without a
bound only if the goal was not reached, so a short trip on a large map stays cheap. It
returns the same optimal cost as `astar` (ties between equal paths may differ); the
planner uses it for grids too large for pure Python.
"""

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra as csgraph_dijkstra

from . import NoPathError


class CompiledGraph:
    """A `GridGraph`'s passable cells as a CSR matrix (`matrix`), with `ids` (padded node
    -> compressed id, -1 when blocked) and `nodes` (compressed id -> padded node)."""

    def __init__(self, graph):
        weight = graph.weight
        passable = np.isfinite(weight)
        self.nodes = np.flatnonzero(passable)
        self.ids = np.full(len(weight), -1, dtype=np.int64)
        self.ids[self.nodes] = np.arange(len(self.nodes))
        nbr_nodes = self.nodes[:, None] + graph.offsets[None, :]
        nbr_ids = self.ids[nbr_nodes]
        valid = nbr_ids >= 0
        w = graph.steps[None, :] * 0.5 * (weight[self.nodes][:, None] + weight[nbr_nodes])
        indptr = np.concatenate([[0], np.cumsum(valid.sum(axis=1))])
        n = len(self.nodes)
        self.matrix = csr_matrix((w[valid], nbr_ids[valid].astype(np.int32), indptr),
                                 shape=(n, n))
        self.version = graph.version


def dijkstra(graph, start, goal, compiled=None, bound_factor=3.0):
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


def _cells(graph, compiled, pred, g):
    ids = []
    node = g
    while node >= 0:
        ids.append(node)
        node = pred[node]
    nodes = compiled.nodes[np.array(ids[::-1])]
    stride = graph.stride
    return [(int(n // stride) - 1, int(n % stride) - 1) for n in nodes]
