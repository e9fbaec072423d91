"""An interesting run: a short lasso of a strategy on which the environment keeps every
assumption and the robot meets every goal, so that a user sees the strategy do its job.

After slugs' ``--computeInterestingRunOfTheSystem`` (Ehlers and Raman, "Low-effort
specification debugging and analysis", SYNT 2014), which plays the strategy against an
environment that pursues its justice assumptions; here the run is found on the explicit
automaton instead, short rather than random: among the strongly connected components of
the automaton's graph (scipy) whose own transitions meet every justice assumption and
every goal (justice on transitions, as the solver has it), one nearest to an initial
state; then a shortest path to it, and inside it, from its entry state, shortest paths
through a transition meeting each condition in turn and back (breadth-first searches).
Components in which more of the conditions are *achieved* (a transition that misses one
is followed by one that meets it) are preferred, and the cycle shows each achievement, so
the run has the robot answer its requests rather than wait where nothing happens. A
strategy on which no such component exists makes every run break an assumption (or,
for a cooperative strategy, misses a goal), which the run's absence reports.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from ..verify import evaluate_columns
from .common import Run, conjunct_label

if TYPE_CHECKING:
    from ..game import Conjunct, Game
    from ..strategy.explicit import ExplicitGraph

Adjacency = list[list[int]]      # successors of each automaton state


def interesting_run(game: Game, graph: ExplicitGraph) -> Run | None:
    """A `Run` (with automaton state ids) of the `ExplicitGraph` `graph` of a strategy of
    `game` that loops through every justice assumption and goal; None if there is none."""
    n = len(graph)
    ptr, succ = graph.succ_ptr, graph.succ
    src = np.repeat(np.arange(n, dtype=np.int64), np.diff(ptr))
    conditions = list(game.env_justice) + list(game.sys_justice)
    met = _met(game, graph, src, conditions)
    if not len(src):
        return None
    matrix = csr_matrix((np.ones(len(src), np.int8), (src, succ)), shape=(n, n))
    _, comp = connected_components(matrix, directed=True, connection="strong")
    inside = comp[src] == comp[succ]
    good = set(comp[src[inside]].tolist())
    for m in met:
        good &= set(comp[src[inside & m]].tolist())
    if not good:
        return None
    adjacency = [succ[ptr[k]:ptr[k + 1]].tolist() for k in range(n)]
    dist, pred = _bfs(adjacency, list(graph.initial))
    reached = [k for k in range(n) if comp[k] in good and dist[k] >= 0]
    if not reached:
        return None
    achieved = _achieved(comp, src, succ, inside, met)
    entry = min(reached, key=lambda k: (-achieved[comp[k]], dist[k], k))
    prefix = _walk_back(pred, entry)
    cycle = _cycle(adjacency, comp, entry, src, succ, inside, met)
    return _run(game, graph, prefix + cycle[1:-1], len(prefix) - 1, conditions, met, ptr, succ)


def _achieved(comp: np.ndarray, src: np.ndarray, succ: np.ndarray, inside: np.ndarray,
              met: list[np.ndarray]) -> np.ndarray:
    """Per component, the number of conditions achieved inside it: a transition that misses
    the condition into a state with a transition that meets it."""
    counts = np.zeros(int(comp.max()) + 1, np.int64)
    for m in met:
        meets_out = np.zeros(len(comp), bool)
        meets_out[src[inside & m]] = True
        where = np.unique(comp[succ[inside & ~m & meets_out[succ]]])
        counts[where] += 1
    return counts


def _met(game: Game, graph: ExplicitGraph, src: np.ndarray, conditions: list[Conjunct]) -> list[np.ndarray]:
    """Per condition, a bool per transition: whether the transition meets it."""
    column = {name: graph.bits[:, k] for k, name in enumerate(graph.names)}
    dst = graph.succ
    return [evaluate_columns(game.expand(c.formula),
                             lambda v, step: column[v][src if step == 0 else dst], len(src))
            for c in conditions]


def _bfs(adjacency: Adjacency, starts: Sequence[int],
         allowed: np.ndarray | None = None) -> tuple[list[int], list[int]]:
    """(distance per node, -1 unreached; predecessor per node) of a breadth-first search
    from `starts` over `adjacency`, through nodes with ``allowed[k]`` only (if given)."""
    n = len(adjacency)
    dist, pred = [-1] * n, [-1] * n
    queue: deque[int] = deque()
    for s in starts:
        if dist[s] < 0:
            dist[s] = 0
            queue.append(s)
    while queue:
        a = queue.popleft()
        for b in adjacency[a]:
            if dist[b] < 0 and (allowed is None or allowed[b]):
                dist[b] = dist[a] + 1
                pred[b] = a
                queue.append(b)
    return dist, pred


def _walk_back(pred: list[int], node: int) -> list[int]:
    path = [node]
    while pred[path[-1]] >= 0:
        path.append(pred[path[-1]])
    return path[::-1]


def _cycle(adjacency: Adjacency, comp: np.ndarray, entry: int, src: np.ndarray, succ: np.ndarray,
           inside: np.ndarray, met: list[np.ndarray]) -> list[int]:
    """Nodes from `entry` through each condition in turn and back to `entry`, inside the
    entry's component: for each condition, a transition that misses it followed by one that
    meets it (the run shows the condition being achieved), or where there is no such pair
    a transition that meets it (skipped when a transition taken already does)."""
    allowed = comp == comp[entry]
    path = [entry]
    taken = np.zeros(len(src), bool)
    for m in met:
        ok = inside & allowed[src]
        meeting = np.flatnonzero(ok & m)
        exits = np.full(len(adjacency), -1, np.int64)
        exits[src[meeting[::-1]]] = meeting[::-1]          # a meeting transition out of each node
        misses = np.flatnonzero(ok & ~m & (exits[succ] >= 0))
        if not len(misses) and (m & taken).any():
            continue
        dist, pred = _bfs(adjacency, [path[-1]], allowed)
        first = misses if len(misses) else meeting
        e = min(first.tolist(), key=lambda e: (dist[src[e]], e))
        steps = _walk_back(pred, int(src[e])) + [int(succ[e])]
        if len(misses):
            steps.append(int(succ[exits[succ[e]]]))
        for a, b in zip(steps, steps[1:]):
            taken[_edge(adjacency, a, b, src)] = True
        path += steps[1:]
    last = path[-1]
    if last == entry and len(path) > 1:
        return path
    if last == entry:                   # no condition to meet: any cycle through entry
        last = next(b for b in adjacency[entry] if allowed[b])
        path.append(last)
        if last == entry:
            return path
    _, pred = _bfs(adjacency, [last], allowed)
    return path + _walk_back(pred, entry)[1:]


def _edge(adjacency: Adjacency, a: int, b: int, src: np.ndarray) -> int:
    """The index of the transition a -> b (transitions are numbered source by source)."""
    first = int(np.searchsorted(src, a))
    return first + adjacency[a].index(b)


def _run(game: Game, graph: ExplicitGraph, nodes: list[int], loop: int, conditions: list[Conjunct],
         met: list[np.ndarray], ptr: np.ndarray, succ: np.ndarray) -> Run:
    """The `Run` of the node list `nodes` (the last returns to `nodes[loop]`), each step
    noting the conditions its incoming transition meets."""
    names = graph.names
    steps = [dict(zip(names, map(bool, graph.bits[k].tolist()))) for k in nodes]

    def edge(a: int, b: int) -> int:
        return int(ptr[a]) + succ[ptr[a]:ptr[a + 1]].tolist().index(b)

    edges = [edge(a, b) for a, b in zip(nodes, nodes[1:])] + [edge(nodes[-1], nodes[loop])]
    before = [None] + edges[:-1]
    if loop == 0:
        before[0] = edges[-1]           # the loop's first transition follows its last
    notes = [""] + [_achieved_text(conditions, met, b, e) for b, e in zip(before, edges[:-1])]
    always = [conjunct_label(c) for c, m in zip(conditions, met) if all(m[e] for e in edges)]
    return Run(steps, loop, "loop", notes, ids=list(nodes),
               closing=_achieved_text(conditions, met, before[-1], edges[-1]), always=always)


def _achieved_text(conditions: list[Conjunct], met: list[np.ndarray], before: int | None, e: int) -> str:
    """``meets ...`` for the conditions transition `e` meets and transition `before` misses."""
    if before is None:
        return ""
    labels = [conjunct_label(c) for c, m in zip(conditions, met) if m[e] and not m[before]]
    return "meets " + ", ".join(labels) if labels else ""
