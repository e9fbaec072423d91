"""Fair cycles of the team product on which one justice assumption never holds.

Emptiness of a Streett condition by iterated strongly connected components (Emerson and
Lei, "Modalities for model checking: branching time logic strikes back", Sci. Comput.
Program. 8(3), 1987; the justice/compassion form of Kesten, Pnueli, Raviv, "Algorithmic
verification of linear temporal logic specifications", ICALP 1998). The justice
assumption J of robot k is violable iff, after removing the steps of k on which J holds,
a strongly connected component exists with
- justice: a step of every robot (each executor keeps stepping) and, for every robot, a
  step on which each of its sensor justice assumptions holds;
- compassion: for every robot r and each input x of r that another robot publishes, if
  the component has a team state in which x as published differs from the value r last
  read (`Product.stale`), a step of r from such a state (an executor steps on every
  change of its inputs: one offered a change of x infinitely often reads one infinitely
  often, so the scheduler cannot make it read x only at one phase of another's loop).
A component failing justice is dropped; one failing compassion for (r, x) loses its team
states in which x is unread by r, and its rest is decomposed again, until a fair
component is found or nothing is left. A cycle through the required steps is the loop of
the violating run. The components come from scipy's iterative Pearce algorithm
(`scipy.sparse.csgraph.connected_components`), so no Python recursion is involved.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

if TYPE_CHECKING:
    from array import array

    from .product import Product

Requirement = tuple[Any, ...]     # ("step", r), ("justice", r, bit) or ("read", r, x)


class EdgeArrays:
    """The product's steps as numpy arrays, built once for every justice check."""

    def __init__(self, product: Product) -> None:
        self.n = len(product.states)
        self.src = _array(product.src, np.int64)
        self.dst = _array(product.dst, np.int64)
        self.robot = _array(product.robot, np.int8)
        self.mask = _array(product.mask, np.int64)
        self.depth = _array(product.depth, np.int64)
        self.stale = _array(product.stale, np.int64)


def _array(buffer: array[int], dtype: Any) -> np.ndarray:
    """A product's `array.array` as a numpy view (an empty array when it is empty)."""
    return np.frombuffer(buffer, dtype=dtype) if len(buffer) else np.zeros(0, dtype)


def fair_cycle(edges: EdgeArrays, robots: int, robot: int, bit: int, required: Sequence[int],
               reads: Sequence[Sequence[int]]) -> tuple[int, list[int]] | None:
    """A lasso violating justice `bit` of robot index `robot`, or None.

    `robots` is the number of robots; `required[r]` the mask of robot r's sensor justice
    assumptions; `reads[r]` the bits of `Product.stale` that are robot r's inputs.
    Returns ``(entry, cycle)``: the team state where the loop starts and the loop as a
    list of edge indices.
    """
    if edges.n == 0 or len(edges.src) == 0:
        return None
    keep = ~((edges.robot == robot) & (((edges.mask >> bit) & 1) == 1))
    alive = np.ones(edges.n, bool)
    while True:
        use = keep & alive[edges.src] & alive[edges.dst]
        comp, e_in = _components(edges, use)
        fair, buchi, broken, present = _judge(edges, comp, e_in, robots, required, reads)
        fair &= _any(len(fair), comp[alive])
        good = np.nonzero(fair)[0]
        if len(good):
            states = np.nonzero(np.isin(comp, good) & alive)[0]
            entry = int(states[np.argmin(edges.depth[states])])
            c = comp[entry]
            loop = e_in[comp[edges.src[e_in]] == c]
            stale_in = [(r, x) for r in range(robots) for x in reads[r] if present[x][c]]
            return entry, _loop(edges, loop, entry, robots, required, stale_in)
        before = int(alive.sum())
        alive &= buchi[comp]
        for x, bad in broken.items():
            alive &= ~(bad[comp] & (((edges.stale >> x) & 1) == 1))
        if int(alive.sum()) == before:
            return None


def _components(edges: EdgeArrays, use: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(component of every team state, indices of the used edges inside a component)."""
    src, dst = edges.src[use], edges.dst[use]
    graph = csr_matrix((np.ones(len(src), np.int8), (src, dst)), shape=(edges.n, edges.n))
    _, comp = connected_components(graph, directed=True, connection="strong")
    ids = np.nonzero(use)[0]
    return comp, ids[comp[src] == comp[dst]]


def _judge(edges: EdgeArrays, comp: np.ndarray, e_in: np.ndarray, robots: int, required: Sequence[int],
           reads: Sequence[Sequence[int]],
           ) -> tuple[np.ndarray, np.ndarray, dict[int, np.ndarray], dict[int, np.ndarray]]:
    """Per component: fair; justice met; and per stale bit, compassion broken and a state
    with that input unread present."""
    size = int(comp.max()) + 1
    c_in = comp[edges.src[e_in]]
    buchi = _any(size, c_in)
    broken: dict[int, np.ndarray] = {}
    present: dict[int, np.ndarray] = {}
    stale_src = edges.stale[edges.src[e_in]]
    for r in range(robots):
        mine = edges.robot[e_in] == r
        buchi &= _any(size, c_in[mine])
        need, b = int(required[r]), 0
        while need >> b:
            if need >> b & 1:
                buchi &= _any(size, c_in[mine & (((edges.mask[e_in] >> b) & 1) == 1)])
            b += 1
        for x in reads[r]:
            has = _any(size, comp[((edges.stale >> x) & 1) == 1])
            read = _any(size, c_in[mine & (((stale_src >> x) & 1) == 1)])
            broken[x] = has & ~read
            present[x] = has
    fair = buchi.copy()
    for unfair in broken.values():
        fair &= ~unfair
    return fair, buchi, broken, present


def _any(size: int, where: Any) -> np.ndarray:
    out = np.zeros(size, bool)
    out[where] = True
    return out


def _loop(edges: EdgeArrays, loop_edges: np.ndarray, entry: int, robots: int, required: Sequence[int],
          stale_in: list[tuple[int, int]]) -> list[int]:
    """A cycle from `entry` through steps covering every requirement (greedy, breadth
    first to the nearest step meeting one still unmet), back to `entry`."""
    out: dict[int, list[int]] = {}
    for e in loop_edges.tolist():
        out.setdefault(int(edges.src[e]), []).append(e)
    todo: set[Requirement] = {("step", r) for r in range(robots)}
    todo |= {("justice", r, b) for r in range(robots) for b in range(63) if required[r] >> b & 1}
    todo |= {("read", r, x) for r, x in stale_in}

    def meets(e: int) -> set[Requirement]:
        r = int(edges.robot[e])
        got: set[Requirement] = {("step", r)}
        m = int(edges.mask[e])
        got |= {("justice", r, b) for b in range(63) if m >> b & 1}
        st = int(edges.stale[edges.src[e]])
        got |= {("read", r, x) for rr, x in stale_in if rr == r and st >> x & 1}
        return got & todo

    cycle: list[int] = []
    here = entry
    while todo:
        path = _bfs(out, edges, here, lambda e: bool(meets(e)))
        todo -= meets(path[-1])
        cycle += path
        here = int(edges.dst[path[-1]])
    if here != entry or not cycle:
        cycle += _bfs(out, edges, here, lambda e: int(edges.dst[e]) == entry)
    return cycle


def _bfs(out: dict[int, list[int]], edges: EdgeArrays, start: int, goal: Callable[[int], bool]) -> list[int]:
    """The shortest list of edges from `start` whose last edge satisfies `goal`."""
    prev: dict[int, int | None] = {start: None}
    queue = deque([start])
    while queue:
        u = queue.popleft()
        for e in out.get(u, ()):
            if goal(e):
                path = [e]
                while prev[u] is not None:
                    e2 = prev[u]
                    path.append(e2)  # type: ignore[arg-type]  # not None: the loop's test
                    u = int(edges.src[e2])
                return path[::-1]
            v = int(edges.dst[e])
            if v not in prev:
                prev[v] = e
                queue.append(v)
    raise AssertionError(f"no path from team state {start} inside its component")
