"""The explicit strategy automaton: reachable (inputs, outputs, goal) states and their moves.

Built from a `SymbolicStrategy` without a Python step per transition: the reachable states
are computed on BDDs, each goal's states are enumerated as packed keys and sorted (a
state's id is its goal's offset plus its rank), the transitions of each (goal, advance)
part are enumerated as (source key, target key) pairs (`bdd.minterms`) and mapped to ids
with `numpy.searchsorted`; then ids are renumbered in breadth-first order from the initial
states (one numpy step per BFS level), so state 0 is initial and ids grow with the distance
from the start. Python loops run over states only, to build the file's dicts.

The result is a dict in the automaton file format (docs/automaton.md, "The automaton file").
"""

from __future__ import annotations

import gc
import logging
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..automaton import FORMAT, KEYS, location_fields
from ..bdd.minterms import keys_to_bits, minterm_keys, row_keys
from ..compact import AutomatonColumns, Column
from .props import assumption_entries, location_columns, proposition_columns, spec_entry

if TYPE_CHECKING:
    from ..game import Game
    from .symbolic import SymbolicStrategy

log = logging.getLogger(__name__)


class ExplicitGraph:
    """The automaton as arrays: `bits` (states x current variables `names`), `goal`,
    `initial` (ids), `succ_ptr`/`succ` (CSR successor lists, each sorted by id)."""

    def __init__(self, names: list[str], bits: np.ndarray, goal: np.ndarray, initial: list[int],
                 succ_ptr: np.ndarray, succ: np.ndarray) -> None:
        self.names = names
        self.bits = bits
        self.goal = goal
        self.initial = initial
        self.succ_ptr = succ_ptr
        self.succ = succ

    def __len__(self) -> int:
        return len(self.goal)

    def transitions(self) -> int:
        return int(self.succ_ptr[-1])

    def successors(self, k: int) -> np.ndarray:
        return self.succ[self.succ_ptr[k]:self.succ_ptr[k + 1]]


class _StateIndex:
    """The reachable states of each goal, sorted by key: id = goal offset + rank."""

    def __init__(self, strategy: SymbolicStrategy, cur: list[str]) -> None:
        backend = strategy.sg.backend
        self.blocks: list[tuple[np.ndarray, np.ndarray]] = []
        self.offsets: list[int] = []
        self.total = 0
        for reach in strategy.reachable:  # type: ignore[union-attr]  # explicit_graph computed it
            keys = minterm_keys(backend, reach, [cur])[0]
            rk = row_keys(keys)
            order = np.argsort(rk, kind="stable")
            self.blocks.append((keys[order], rk[order]))
            self.offsets.append(self.total)
            self.total += len(keys)

    def ids(self, goal: int, keys: np.ndarray) -> np.ndarray:
        sorted_rk = self.blocks[goal][1]
        rk = row_keys(keys)
        at = np.searchsorted(sorted_rk, rk)
        if len(rk) and (at.max() >= len(sorted_rk) or np.any(sorted_rk[at] != rk)):
            raise AssertionError("explicit_graph: a move leads outside the reachable states")
        return self.offsets[goal] + at

    def keys(self) -> np.ndarray:
        return np.concatenate([b[0] for b in self.blocks], axis=0)

    def goals(self) -> np.ndarray:
        return np.concatenate([np.full(len(b[0]), j, np.int64) for j, b in enumerate(self.blocks)])


def explicit_graph(strategy: SymbolicStrategy) -> ExplicitGraph:
    """The reachable part of `strategy` (a `SymbolicStrategy`) as an `ExplicitGraph`."""
    sg, backend = strategy.sg, strategy.sg.backend
    if strategy.reachable is None:
        strategy.compute_reachable()
    cur, nxt = sg.x + sg.y, sg.xp + sg.yp
    n = len(strategy.moves)
    index = _StateIndex(strategy, cur)
    init_ids = index.ids(0, minterm_keys(backend, strategy.initial, [cur])[0])
    src_parts, dst_parts = [np.zeros(0, np.int64)], [np.zeros(0, np.int64)]
    for j in range(n):
        if strategy.reachable[j] == sg.bdd.false:  # type: ignore[index]  # computed above
            continue
        for m, rel in strategy.advance[j]:
            skeys, dkeys = minterm_keys(backend, strategy.reachable[j] & rel, [cur, nxt])  # type: ignore[index]
            src_parts.append(index.ids(j, skeys))
            dst_parts.append(index.ids((j + m) % n, dkeys))
    src, dst = np.concatenate(src_parts), np.concatenate(dst_parts)
    total = index.total
    counts = np.bincount(src, minlength=total)
    ptr = np.zeros(total + 1, dtype=np.int64)
    ptr[1:] = np.cumsum(counts)
    dst = dst[np.argsort(src * max(total, 1) + dst)]           # by source, each row by target
    log.debug("%s: %d states, %d transitions", sg.game.name, total, len(dst))
    return renumbered(cur, keys_to_bits(index.keys(), len(cur)), index.goals(), init_ids, ptr, dst,
                      rows_sorted=True)


def renumbered(names: list[str], bits: np.ndarray, goal: np.ndarray, init_ids: Sequence[int] | np.ndarray,
               ptr: np.ndarray, dst: np.ndarray, rows_sorted: bool = False) -> ExplicitGraph:
    """The `ExplicitGraph` of states `bits`/`goal` with successor lists ``dst[ptr[k]:ptr[k+1]]``
    (`rows_sorted`: already ascending), renumbered breadth-first from the initial states
    `init_ids`, successor lists sorted."""
    total = len(goal)
    if not rows_sorted:
        rows = np.repeat(np.arange(total, dtype=np.int64), np.diff(ptr))
        dst = dst[np.argsort(rows * max(total, 1) + dst)]
    order = _bfs_order(total, init_ids, ptr, dst)
    rank = np.empty(total, dtype=np.int64)
    rank[order] = np.arange(total)
    new_counts = np.diff(ptr)[order]
    new_ptr = np.zeros(total + 1, dtype=np.int64)
    new_ptr[1:] = np.cumsum(new_counts)
    targets = rank[dst[_gather(ptr, order, new_counts)]]
    new_rows = np.repeat(np.arange(total, dtype=np.int64), new_counts)
    targets = targets[np.argsort(new_rows * max(total, 1) + targets)]
    initial = sorted(set(rank[np.asarray(init_ids, dtype=np.int64)].tolist()))
    return ExplicitGraph(names, bits[order], goal[order], initial, new_ptr, targets)


def _gather(ptr: np.ndarray, rows: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Indices into the CSR data of `ptr` of the rows `rows` (with `counts` entries each), in turn."""
    starts = np.zeros(len(rows) + 1, dtype=np.int64)
    np.cumsum(counts, out=starts[1:])
    return np.repeat(ptr[rows] - starts[:-1], counts) + np.arange(starts[-1], dtype=np.int64)


def _bfs_order(n: int, init_ids: Sequence[int] | np.ndarray, ptr: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """State ids in breadth-first order from the initial states (then any unreached).

    Level by level: a level's successors in the order of its states and of their successor
    lists (sorted by id), each kept at its first occurrence, as a queue-based search visits
    them.
    """
    seen = np.zeros(n, bool)
    levels: list[np.ndarray] = []
    frontier = np.sort(np.asarray(init_ids, dtype=np.int64))
    frontier = frontier[np.r_[True, frontier[1:] != frontier[:-1]]] if len(frontier) else frontier
    while len(frontier):
        seen[frontier] = True
        levels.append(frontier)
        nxt = dst[_gather(ptr, frontier, ptr[frontier + 1] - ptr[frontier])]
        frontier = _first_occurrences(nxt[~seen[nxt]])
    levels.append(np.flatnonzero(~seen))
    return np.concatenate(levels)


def _first_occurrences(ids: np.ndarray) -> np.ndarray:
    """`ids` without repetitions, each at its first position."""
    _, first = np.unique(ids, return_index=True)
    return ids[np.sort(first)]


def automaton_columns(graph: ExplicitGraph, game: Game) -> AutomatonColumns:
    """The automaton of an `ExplicitGraph` as columns (`compact.AutomatonColumns`): the file's
    top-level keys and one column per per-state field (docs/automaton.md, "The automaton file")."""
    inputs, in_cols = proposition_columns(game, graph, "inputs")
    outputs, out_cols = proposition_columns(game, graph, "outputs")
    fields = location_fields(game)
    regions = list(fields[0][1].values) if fields else []
    location = location_columns(game, graph)
    header = {
        "format": FORMAT,
        "robot": game.name,
        "semantics": game.semantics,
        "spec": spec_entry(game),
        "inputs": inputs,
        "outputs": outputs,
        "auxiliary": list(game.auxiliary),
        "regions": list(regions),
        "assumptions": assumption_entries(game),
    }
    columns = {"inputs": Column("bits", in_cols, "inputs"), "outputs": Column("bits", out_cols, "outputs")}
    none = ("name", np.full(len(graph), -1, dtype=np.int64))
    columns["region"] = Column("name", location.get("region", none)[1], "regions")
    columns["goal"] = Column("int", graph.goal)
    for key, (encoding, values) in location.items():
        if key != "region":
            columns[key] = Column(encoding, values, "regions" if encoding == "name" else None)
    return AutomatonColumns(header, graph.initial, columns, graph.succ_ptr, graph.succ)


def automaton_dict(graph: ExplicitGraph, game: Game) -> dict[str, Any]:
    """The automaton file's dict (docs/automaton.md, "The automaton file") of an `ExplicitGraph`."""
    return columns_dict(automaton_columns(graph, game))


def columns_dict(columns: AutomatonColumns) -> dict[str, Any]:
    """The automaton dict of an `AutomatonColumns`, top-level keys in the file's order."""
    gc_was = gc.isenabled()
    gc.disable()            # hundreds of thousands of small dicts: no collection while building
    try:
        automaton = columns.to_dict()
    finally:
        if gc_was:
            gc.enable()
    order = [k for k in KEYS if k in automaton] + [k for k in automaton if k not in KEYS]
    return {k: automaton[k] for k in order}
