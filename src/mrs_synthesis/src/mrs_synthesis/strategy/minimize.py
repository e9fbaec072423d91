"""Minimizing an explicit strategy: merge states with the same label and equivalent futures.

The automaton is deterministic in the environment's input: a state's successors have
pairwise different inputs, and a state's label is its valuation of every game variable
(inputs, outputs, region bits; the goal index is bookkeeping, not part of the label). Two
states are equivalent when they have the same label and, for every next input, equivalent
successors (or neither has one): then every input sequence produces the same outputs from
either, so the quotient automaton wins exactly where the original does (its runs are the
original's runs, label by label). This is Moore's partition refinement (E. F. Moore,
"Gedanken-experiments on sequential machines", 1956; the coarsest congruence refining
the labels), one numpy pass over the transitions per round:

1. blocks := the distinct labels;
2. repeat: a state's signature is (its block, the set of its successors' blocks), hashed
   as a sum of pseudo-random 64-bit words per block (two independent sums; the words are
   SplitMix64 of the block id and a round number), and states are re-blocked by
   signature; until the number of blocks stops growing;
3. the result is checked exactly (every state has its block representative's successor
   blocks), so a hash collision cannot merge inequivalent states; a failed check starts
   again with other words.

The quotient keeps one representative per block (the lowest id, so the earliest in the
breadth-first numbering), whose goal index it keeps, and is renumbered breadth-first.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .explicit import renumbered

if TYPE_CHECKING:
    from .explicit import ExplicitGraph

_ATTEMPTS = 4


def minimize(graph: ExplicitGraph, seed: int = 0) -> ExplicitGraph:
    """The smallest `ExplicitGraph` equivalent to `graph` (states merged as above)."""
    n = len(graph)
    if n == 0:
        return graph
    src = np.repeat(np.arange(n, dtype=np.int64), np.diff(graph.succ_ptr))
    labels = _label_blocks(graph.bits)
    for attempt in range(_ATTEMPTS):
        block = _refine(labels, src, graph.succ, n, seed + attempt)
        if int(block.max()) + 1 == n:
            return graph
        block, first = _by_first_member(block)
        sorted_blocks = _successor_blocks(block, graph.succ_ptr, graph.succ)
        if _is_congruence(block, first, graph.succ_ptr, sorted_blocks):
            return _quotient(graph, block, first, sorted_blocks)
    raise AssertionError("minimize: no exact partition after repeated hashing")


def _label_blocks(bits: np.ndarray) -> np.ndarray:
    """Block ids (0..k-1) of the distinct rows of the bool matrix `bits`."""
    if bits.shape[1] == 0:
        return np.zeros(len(bits), dtype=np.int64)
    packed = np.ascontiguousarray(np.packbits(bits, axis=1))
    keys = packed.view(np.dtype((np.void, packed.shape[1]))).ravel()
    _, _, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return inverse.ravel().astype(np.int64)


def _refine(block: np.ndarray, src: np.ndarray, dst: np.ndarray, n: int, seed: int) -> np.ndarray:
    """Moore's refinement from `block` until stable (hashed signatures)."""
    count = int(block.max()) + 1
    rounds = 0
    while True:
        ids = np.arange(count, dtype=np.uint64)
        sums = [_row_sums(_splitmix64(ids, (seed * 1_000_003 + rounds) * 2 + h)[block[dst]], src, n)
                for h in (0, 1)]
        new_block, new_count = _group(block, *sums)
        if new_count == count:
            return block
        block, count, rounds = new_block, new_count, rounds + 1


def _splitmix64(x: np.ndarray, stream: int) -> np.ndarray:
    """SplitMix64 (Steele, Lea, Flood 2014) of the uint64 array `x` in stream `stream`."""
    with np.errstate(over="ignore"):
        z = x * np.uint64(0x9E3779B97F4A7C15) + np.uint64(stream) * np.uint64(0xD1B54A32D192ED03)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return z ^ (z >> np.uint64(31))


def _group(*keys: np.ndarray) -> tuple[np.ndarray, int]:
    """Ids 0..k-1 of the distinct rows of the integer columns `keys`, and k."""
    order = np.lexsort(keys[::-1])
    change = np.zeros(len(order), dtype=bool)
    change[0] = True
    for key in keys:
        ordered = key[order]
        change[1:] |= ordered[1:] != ordered[:-1]
    ids = np.empty(len(order), dtype=np.int64)
    ids[order] = np.cumsum(change) - 1
    return ids, int(ids.max()) + 1


def _row_sums(values: np.ndarray, src: np.ndarray, n: int) -> np.ndarray:
    """Per state, the sum (mod 2**64) of `values` over its transitions (`src` sorted)."""
    out = np.zeros(n, dtype=np.uint64)
    if len(values):
        starts = np.flatnonzero(np.r_[True, src[1:] != src[:-1]])
        out[src[starts]] = np.add.reduceat(values, starts)
    return out


def _successor_blocks(block: np.ndarray, ptr: np.ndarray, succ: np.ndarray) -> np.ndarray:
    """Each state's successor blocks, sorted within its row (CSR rows of `ptr`)."""
    rows = np.repeat(np.arange(len(block), dtype=np.int64), np.diff(ptr))
    values = block[succ]
    return values[np.argsort(rows * (int(block.max()) + 1) + values)]


def _is_congruence(block: np.ndarray, first: np.ndarray, ptr: np.ndarray, sorted_blocks: np.ndarray) -> bool:
    """Whether every state has the same successor blocks (`sorted_blocks`) as its block's first state."""
    rep = first[block]
    counts = np.diff(ptr)
    if np.any(counts != counts[rep]):
        return False
    rows = np.repeat(np.arange(len(block), dtype=np.int64), counts)
    offsets = np.arange(len(sorted_blocks), dtype=np.int64) - ptr[rows]
    return bool(np.array_equal(sorted_blocks, sorted_blocks[ptr[rep[rows]] + offsets]))


def _by_first_member(block: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`block` renumbered in the order of each block's lowest state id, and those ids."""
    n = len(block)
    first = np.full(int(block.max()) + 1, n, dtype=np.int64)
    np.minimum.at(first, block, np.arange(n, dtype=np.int64))
    order = np.argsort(first)
    rank = np.empty(len(first), dtype=np.int64)
    rank[order] = np.arange(len(first))
    return rank[block], first[order]


def _quotient(graph: ExplicitGraph, block: np.ndarray, first: np.ndarray,
              sorted_blocks: np.ndarray) -> ExplicitGraph:
    """The automaton of the blocks: each block's first state with its successors' blocks."""
    count = len(first)
    counts = np.diff(graph.succ_ptr)[first]
    ptr = np.zeros(count + 1, dtype=np.int64)
    np.cumsum(counts, out=ptr[1:])
    gather = np.repeat(graph.succ_ptr[first] - ptr[:-1], counts) + np.arange(ptr[-1], dtype=np.int64)
    initial = np.asarray(graph.initial, dtype=np.int64)
    return renumbered(graph.names, graph.bits[first], graph.goal[first], block[initial], ptr,
                      sorted_blocks[gather], rows_sorted=True)
