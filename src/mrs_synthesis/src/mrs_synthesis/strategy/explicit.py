"""The explicit strategy automaton: reachable (inputs, outputs, goal) states and their moves.

Built from a `SymbolicStrategy` without a Python step per transition: the reachable states
are computed on BDDs, each goal's states are enumerated as packed keys and sorted (a
state's id is its goal's offset plus its rank), the transitions of each (goal, advance)
part are enumerated as (source key, target key) pairs (`bdd.minterms`) and mapped to ids
with `numpy.searchsorted`; then ids are renumbered in breadth-first order from the initial
states (`scipy.sparse.csgraph`), so state 0 is initial and ids grow with the distance from
the start. Python loops run over states only, to build the file's dicts.

The result is a dict in the automaton file format (README, "The automaton file").
"""

import gc
import logging

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order

from ..automaton import FORMAT
from ..bdd.minterms import keys_to_bits, minterm_keys, row_keys
from .props import assumption_entries, location_columns, location_fields, proposition_columns, spec_entry

log = logging.getLogger(__name__)


class ExplicitGraph:
    """The automaton as arrays: `bits` (states x current variables `names`), `goal`,
    `initial` (ids), `succ_ptr`/`succ` (CSR successor lists, each sorted by id)."""

    def __init__(self, names, bits, goal, initial, succ_ptr, succ):
        self.names = names
        self.bits = bits
        self.goal = goal
        self.initial = initial
        self.succ_ptr = succ_ptr
        self.succ = succ

    def __len__(self):
        return len(self.goal)

    def transitions(self):
        return int(self.succ_ptr[-1])

    def successors(self, k):
        return self.succ[self.succ_ptr[k]:self.succ_ptr[k + 1]]


class _StateIndex:
    """The reachable states of each goal, sorted by key: id = goal offset + rank."""

    def __init__(self, strategy, cur):
        backend = strategy.sg.backend
        self.blocks, self.offsets, self.total = [], [], 0
        for reach in strategy.reachable:
            keys = minterm_keys(backend, reach, [cur])[0]
            rk = row_keys(keys)
            order = np.argsort(rk, kind="stable")
            self.blocks.append((keys[order], rk[order]))
            self.offsets.append(self.total)
            self.total += len(keys)

    def ids(self, goal, keys):
        sorted_rk = self.blocks[goal][1]
        rk = row_keys(keys)
        at = np.searchsorted(sorted_rk, rk)
        if len(rk) and (at.max() >= len(sorted_rk) or np.any(sorted_rk[at] != rk)):
            raise AssertionError("explicit_graph: a move leads outside the reachable states")
        return self.offsets[goal] + at

    def keys(self):
        return np.concatenate([b[0] for b in self.blocks], axis=0)

    def goals(self):
        return np.concatenate([np.full(len(b[0]), j, np.int64) for j, b in enumerate(self.blocks)])


def explicit_graph(strategy):
    """The reachable part of `strategy` (a `SymbolicStrategy`) as an `ExplicitGraph`."""
    sg, backend = strategy.sg, strategy.sg.backend
    if strategy.reachable is None:
        strategy.compute_reachable()
    cur, nxt = sg.x + sg.y, sg.xp + sg.yp
    n = len(strategy.moves)
    index = _StateIndex(strategy, cur)
    init_ids = index.ids(0, minterm_keys(backend, strategy.initial, [cur])[0])
    src, dst = [np.zeros(0, np.int64)], [np.zeros(0, np.int64)]
    for j in range(n):
        if strategy.reachable[j] == sg.bdd.false:
            continue
        for m, rel in strategy.advance[j]:
            skeys, dkeys = minterm_keys(backend, strategy.reachable[j] & rel, [cur, nxt])
            src.append(index.ids(j, skeys))
            dst.append(index.ids((j + m) % n, dkeys))
    src, dst = np.concatenate(src), np.concatenate(dst)
    total = index.total
    by_src = np.argsort(src, kind="stable")
    dst = dst[by_src]
    counts = np.bincount(src, minlength=total)
    ptr = np.zeros(total + 1, dtype=np.int64)
    ptr[1:] = np.cumsum(counts)
    order = _bfs_order(total, init_ids, ptr, dst)
    rank = np.empty(total, dtype=np.int64)
    rank[order] = np.arange(total)
    # the same successor lists, rows in the new order, each sorted by target id
    new_counts = counts[order]
    new_ptr = np.zeros(total + 1, dtype=np.int64)
    new_ptr[1:] = np.cumsum(new_counts)
    gather = np.repeat(ptr[order] - new_ptr[:-1], new_counts) + np.arange(len(dst))
    matrix = csr_matrix((np.ones(len(dst), np.int8), rank[dst[gather]], new_ptr), shape=(total, total))
    matrix.sort_indices()
    keys = index.keys()[order]
    state_bits = keys_to_bits(keys, len(cur))
    state_goal = index.goals()[order]
    initial = sorted(set(rank[init_ids].tolist()))
    log.debug("%s: %d states, %d transitions", sg.game.name, total, len(dst))
    return ExplicitGraph(cur, state_bits, state_goal, initial, new_ptr, matrix.indices.astype(np.int64))


def _bfs_order(n, init_ids, ptr, dst):
    """State ids in breadth-first order from the initial states (then any unreached)."""
    indptr = np.r_[ptr, ptr[-1] + len(init_ids)]
    indices = np.r_[dst, init_ids]
    graph = csr_matrix((np.ones(len(indices), dtype=np.int8), indices, indptr), shape=(n + 1, n + 1))
    order = breadth_first_order(graph, n, directed=True, return_predecessors=False)
    order = order[order != n]
    if len(order) < n:
        seen = np.zeros(n, bool)
        seen[order] = True
        order = np.concatenate([order, np.flatnonzero(~seen)])
    return order


def automaton_dict(graph, game):
    """The automaton file's dict (README, "The automaton file") of an `ExplicitGraph`."""
    inputs, in_cols = proposition_columns(game, graph, "inputs")
    outputs, out_cols = proposition_columns(game, graph, "outputs")
    in_tpl, in_of = _templates(inputs, in_cols)
    out_tpl, out_of = _templates(outputs, out_cols)
    fields = location_fields(game)
    regions = list(fields[0][1].values) if fields else []
    location = location_columns(game, graph)
    ptr, succ = graph.succ_ptr.tolist(), graph.succ.tolist()
    goals = graph.goal.tolist()
    states = []
    gc_was = gc.isenabled()
    gc.disable()            # hundreds of thousands of small dicts: no collection while building
    try:
        _fill_states(states, graph, in_tpl, in_of, out_tpl, out_of, location, ptr, succ, goals)
    finally:
        if gc_was:
            gc.enable()
    return {
        "format": FORMAT,
        "robot": game.name,
        "semantics": game.semantics,
        "spec": spec_entry(game),
        "inputs": inputs,
        "outputs": outputs,
        "auxiliary": list(game.auxiliary),
        "regions": list(regions),
        "initial": list(graph.initial),
        "states": states,
        "assumptions": assumption_entries(game),
    }


def _fill_states(states, graph, in_tpl, in_of, out_tpl, out_of, location, ptr, succ, goals):
    regions = location.get("region")
    extra = [(key, col) for key, col in location.items() if key != "region"]
    for k in range(len(graph)):
        state = {"id": k, "inputs": in_tpl[in_of[k]].copy(), "outputs": out_tpl[out_of[k]].copy(),
                 "region": regions[k] if regions is not None else None, "goal": goals[k],
                 "successors": succ[ptr[k]:ptr[k + 1]]}
        for key, col in extra:
            state[key] = col[k]
        states.append(state)


def _templates(names, cols):
    """One {name: value} dict per distinct row of `cols`, and each state's row index."""
    if not names:
        return [{}], [0] * len(cols)
    packed = np.ascontiguousarray(np.packbits(cols, axis=1))
    keys = packed.view(np.dtype((np.void, packed.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    rows = cols[first].tolist()
    return [dict(zip(names, row)) for row in rows], inverse.ravel().tolist()
