"""Every satisfying assignment of a BDD, as packed keys in numpy arrays.

An explicit strategy is the list of the minterms of a few BDDs: millions of transitions
for genbuf_8, from BDDs of a few ten thousand nodes. `dd`'s `pick_iter` builds one Python
dict per minterm, and even expanding all paths level by level in numpy costs (minterms x
levels). Here the work is split where the DAG's sharing pays (meet in the middle):

1. `node_table`: the DAG below the root as arrays (level, children, complement bits of
   CUDD's complemented edges), one Python step per node; then the number of minterms
   below each (node, parity), exactly, bottom-up.
2. Top-down, all partial paths advance together one care variable at a time (numpy): a
   path at a node of that variable splits into its two children, a path at a deeper node
   (a don't care) is duplicated with both values. A path stops as soon as the sub-BDD it
   stands on has at most `threshold` minterms left.
3. Bottom-up, each such small sub-BDD's minterms are materialised once (memoised, so a
   node shared by many paths costs once), and each stopped path is joined with the block
   of its sub-BDD: an outer product of keys.

So the top-down phase touches at most (levels x minterms / threshold) path steps and the
rest is one memoised block per shared node plus the output itself. A minterm's key holds
one bit per care variable, packed into 64-bit words field by field (`fields`), so that a
transition is two small integers (source state, target state), not a row of bools.

In a reduced BDD every non-constant node has both a satisfying and a falsifying
assignment, so only paths that reach the constant with the wrong parity die.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from . import Backend
    from .encoding import Bdd

# (level, low, low_neg, high, high_neg) of `node_table`
NodeTable = tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.bool_], NDArray[np.int64],
                  NDArray[np.bool_]]
Keys = NDArray[np.uint64]     # packed minterm keys: (rows, words)

_BIG = np.iinfo(np.int64).max


def node_table(u: Bdd) -> tuple[NodeTable, tuple[int, bool]]:
    """Arrays (level, low, low_neg, high, high_neg) and (root, root_neg) of the DAG of `u`.

    Node 0 is the constant TRUE (the only constant in CUDD; FALSE is its complement).
    `u` is a `dd.cudd.Function`; dynamic reordering must be off while the table is used.
    """
    index: dict[int, int] = {}
    order: list[tuple[int, int, int]] = []
    stack = [u]
    while stack:
        f = stack.pop()
        key = int(f) & ~1
        if key in index:
            continue
        if f.var is None:
            index[key] = 0
            continue
        index[key] = len(order) + 1
        lo, hi = f.low, f.high
        order.append((f.level, int(lo), int(hi)))
        stack.append(hi)
        stack.append(lo)
    n = len(order) + 1
    level = np.full(n, _BIG, dtype=np.int64)
    low = np.zeros(n, dtype=np.int64)
    high = np.zeros(n, dtype=np.int64)
    low_neg = np.zeros(n, dtype=bool)
    high_neg = np.zeros(n, dtype=bool)
    for k, (lev, a, b) in enumerate(order, start=1):
        level[k] = lev
        low[k] = index[a & ~1]
        low_neg[k] = a & 1
        high[k] = index[b & ~1]
        high_neg[k] = b & 1
    return (level, low, low_neg, high, high_neg), (index[int(u) & ~1], bool(int(u) & 1))


class _Layout:
    """Where each care variable's bit goes: word and mask, fields word-aligned."""

    def __init__(self, fields: Sequence[Sequence[str]]) -> None:
        self.words: list[int] = []
        self.bits: list[np.uint64] = []
        self.field_words: list[tuple[int, int]] = []
        w = 0
        for field in fields:
            start = w
            for i, _ in enumerate(field):
                self.words.append(start + i // 64)
                self.bits.append(np.uint64(1) << np.uint64(i % 64))
            w = start + max(1, (len(field) + 63) // 64)
            self.field_words.append((start, w))
        self.width = w


def minterm_keys(backend: Backend, u: Bdd, fields: Sequence[Sequence[str]],
                 threshold: int = 1024) -> list[Keys]:
    """The minterms of `u` over the variables of `fields` (lists of names), packed.

    Returns one uint64 array (minterms, words) per field: bit i of a field's key (word
    i // 64, bit i % 64) is that minterm's value of the field's i-th variable. The support
    of `u` must lie within the fields' variables.
    """
    care = [v for f in fields for v in f]
    layout = _Layout(fields)
    bdd = backend.bdd
    if u == bdd.false:
        keys = np.zeros((0, layout.width), dtype=np.uint64)
    else:
        missing = set(bdd.support(u)) - set(care)
        if missing:
            raise ValueError(f"minterms: support outside the care variables: {sorted(missing)}")
        if not backend.tagged_dag:
            keys = _keys_by_pick(bdd, u, care, layout)
        else:
            old = backend.reordering(False)
            try:
                keys = _Expansion(bdd, u, care, layout, threshold).run()
            finally:
                backend.reordering(old)
    return [keys[:, a:b] for a, b in layout.field_words]


def keys_to_bits(keys: Keys, n: int) -> NDArray[np.bool_]:
    """The bool array (rows, n) of the first `n` bits of packed `keys` (rows, words)."""
    out = np.zeros((len(keys), n), dtype=bool)
    for i in range(n):
        out[:, i] = (keys[:, i // 64] >> np.uint64(i % 64)) & np.uint64(1)
    return out


def row_keys(keys: Keys) -> NDArray[Any]:
    """One sortable scalar per row of packed `keys` (uint64 when one word, else bytes)."""
    if keys.shape[1] == 1:
        return keys[:, 0].copy()
    rows = np.ascontiguousarray(keys)
    return rows.view(np.dtype((np.void, rows.shape[1] * 8))).ravel()


def _keys_by_pick(bdd: Any, u: Bdd, care: list[str], layout: _Layout) -> Keys:
    rows: list[Keys] = []
    for m in bdd.pick_iter(u, care_vars=set(care)):
        key = np.zeros(layout.width, dtype=np.uint64)
        for k, v in enumerate(care):
            if m[v]:
                key[layout.words[k]] |= layout.bits[k]
        rows.append(key)
    return np.array(rows, dtype=np.uint64).reshape(len(rows), layout.width)


class _Expansion:
    """One run of the meet-in-the-middle enumeration (see the module docstring)."""

    def __init__(self, bdd: Any, u: Bdd, care: list[str], layout: _Layout, threshold: int) -> None:
        (level, self.low, self.low_neg, self.high, self.high_neg), self.root = node_table(u)
        self.layout = layout
        self.threshold = threshold
        self.K = len(care)
        by_level = sorted(range(self.K), key=lambda k: bdd.level_of_var(care[k]))
        self.slot = by_level                  # care index k (in level order) -> field slot
        level_pos = {bdd.level_of_var(care[s]): k for k, s in enumerate(by_level)}
        self.pos = np.array([level_pos.get(int(lv), self.K) for lv in level], dtype=np.int64)
        self.count = self._counts()
        self.blocks: dict[tuple[int, int, int], Keys] = {}

    def _counts(self) -> NDArray[np.float64]:
        """count[n, p]: minterms of (node n, parity p) over the care variables from pos[n].

        Computed level by level from the bottom, all nodes of a level at once.
        """
        n = len(self.pos)
        count = np.zeros((n, 2), dtype=np.float64)
        count[0] = (1.0, 0.0)
        nodes = np.arange(1, n)
        by_pos = nodes[np.argsort(-self.pos[1:], kind="stable")]
        pos_sorted = self.pos[by_pos]
        cuts = np.flatnonzero(np.r_[True, pos_sorted[1:] != pos_sorted[:-1]])
        for a, b in zip(cuts.tolist(), np.r_[cuts[1:], len(by_pos)].tolist()):
            v = by_pos[a:b]
            lo, hi = self.low[v], self.high[v]
            dlo = np.exp2(self.pos[lo] - self.pos[v] - 1)
            dhi = np.exp2(self.pos[hi] - self.pos[v] - 1)
            ln, hn = self.low_neg[v].astype(np.int64), self.high_neg[v].astype(np.int64)
            for p in (0, 1):
                count[v, p] = count[lo, p ^ ln] * dlo + count[hi, p ^ hn] * dhi
        return count

    def _bit(self, k: int) -> tuple[int, np.uint64]:
        s = self.slot[k]
        return self.layout.words[s], self.layout.bits[s]

    def run(self) -> Keys:
        node = np.array([self.root[0]], dtype=np.int64)
        neg = np.array([self.root[1]], dtype=bool)
        keys = np.zeros((1, self.layout.width), dtype=np.uint64)
        out: list[Keys] = []
        for k in range(self.K + 1):
            remaining = self.count[node, neg.astype(np.int64)] * 2.0 ** (self.pos[node] - k)
            stop = remaining <= self.threshold
            if stop.any():
                out.extend(self._join(node[stop], neg[stop], keys[stop], k))
                node, neg, keys = node[~stop], neg[~stop], keys[~stop]
            if k == self.K or len(node) == 0:
                break
            node, neg, keys = self._step(node, neg, keys, k)
        if len(node):
            raise AssertionError("minterms: paths left after the last care variable")
        if not out:
            return np.zeros((0, self.layout.width), dtype=np.uint64)
        return np.concatenate(out, axis=0)

    def _step(self, node: NDArray[np.int64], neg: NDArray[np.bool_], keys: Keys, k: int,
              ) -> tuple[NDArray[np.int64], NDArray[np.bool_], Keys]:
        """Advance every path past care variable k."""
        here = self.pos[node] == k
        n_lo = np.where(here, self.low[node], node)
        g_lo = np.where(here, neg ^ self.low_neg[node], neg)
        n_hi = np.where(here, self.high[node], node)
        g_hi = np.where(here, neg ^ self.high_neg[node], neg)
        alive_lo = (n_lo != 0) | ~g_lo
        alive_hi = (n_hi != 0) | ~g_hi
        word, bit = self._bit(k)
        hi_keys = keys[alive_hi]
        hi_keys[:, word] |= bit
        return (np.concatenate([n_lo[alive_lo], n_hi[alive_hi]]),
                np.concatenate([g_lo[alive_lo], g_hi[alive_hi]]),
                np.concatenate([keys[alive_lo], hi_keys]))

    def _join(self, node: NDArray[np.int64], neg: NDArray[np.bool_], keys: Keys, k: int) -> list[Keys]:
        """Each stopped path's key combined with every minterm of its sub-BDD."""
        group = (node * 2 + neg) * (self.K + 1) + k
        order = np.argsort(group, kind="stable")
        group, node, neg, keys = group[order], node[order], neg[order], keys[order]
        starts = np.flatnonzero(np.r_[True, group[1:] != group[:-1]])
        ends = np.r_[starts[1:], len(group)]
        out: list[Keys] = []
        for a, b in zip(starts.tolist(), ends.tolist()):
            block = self._block(int(node[a]), int(neg[a]), k)
            if len(block) == 0:
                continue
            prefix = keys[a:b]
            out.append(np.repeat(prefix, len(block), axis=0) | np.tile(block, (b - a, 1)))
        return out

    def _block(self, n: int, p: int, k: int) -> Keys:
        """Minterm keys of (node n, parity p) over the care variables from index k."""
        memo = self.blocks
        stack = [(n, p, k)]
        while stack:
            n1, p1, k1 = stack[-1]
            if (n1, p1, k1) in memo:
                stack.pop()
                continue
            pos = int(self.pos[n1])
            if k1 < pos:                          # don't cares from k1 up to the node
                if (n1, p1, k1 + 1) not in memo:
                    stack.append((n1, p1, k1 + 1))
                    continue
                memo[(n1, p1, k1)] = self._both(memo[(n1, p1, k1 + 1)], k1)
            elif n1 == 0:                         # the constant: one empty minterm or none
                memo[(n1, p1, k1)] = np.zeros((1 - p1, self.layout.width), dtype=np.uint64)
            else:
                lo = (int(self.low[n1]), p1 ^ int(self.low_neg[n1]), pos + 1)
                hi = (int(self.high[n1]), p1 ^ int(self.high_neg[n1]), pos + 1)
                todo = [c for c in (lo, hi) if c not in memo]
                if todo:
                    stack.extend(todo)
                    continue
                word, bit = self._bit(pos)
                high = memo[hi].copy()
                high[:, word] |= bit
                memo[(n1, p1, k1)] = np.concatenate([memo[lo], high])
            stack.pop()
        return memo[(n, p, k)]

    def _both(self, block: Keys, k: int) -> Keys:
        word, bit = self._bit(k)
        high = block.copy()
        high[:, word] |= bit
        return np.concatenate([block, high])
