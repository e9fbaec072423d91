"""The strategy as a BDD file (``synthesize --symbolic``): ``<robot>.strategy.json``.

For automata too large to list, the strategy is written symbolically: one transition
relation over the current and next copies of the game's variables and of a binary goal
counter (``_goal@0``, ``_goal@1``, ... least significant first; their next copies primed),
the initial states (goal 0) and the winning set. The file is self-contained JSON:

```
{"format": "mrs-symbolic-strategy/1", "robot": ..., "inputs": [...], "outputs": [...],
 "goal_bits": [...], "goals": n, "variables": [names in BDD order, top first],
 "roots": {"transitions": e, "initial": e, "winning": e},
 "nodes": [[variable index, low edge, high edge], ...]}
```

An edge ``e`` is a signed integer: ``abs(e)`` is a node id (1 is the constant TRUE, id
``k + 2`` is ``nodes[k]``), a negative edge is complemented. A node's function is
``if variable then high else low``. `read_bdd_file` rebuilds the roots in a `dd` manager.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

from ..errors import FileError

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd
    from .symbolic import SymbolicStrategy

FORMAT = "mrs-symbolic-strategy/1"


def goal_bits(count: int) -> list[str]:
    """Names of the goal counter's bits for `count` goals (at least one bit)."""
    n = max(1, (max(count, 1) - 1).bit_length())
    return [f"_goal@{i}" for i in range(n)]


def _goal_value(bdd: Any, bits: list[str], value: int, primed: bool) -> Bdd:
    u = bdd.true
    for i, b in enumerate(bits):
        v = bdd.var(b + "'" if primed else b)
        u = u & (v if (value >> i) & 1 else ~v)
    return u


def symbolic_roots(strategy: SymbolicStrategy) -> tuple[list[str], dict[str, Bdd]]:
    """(goal bit names, {"transitions", "initial", "winning"} BDDs) of a `SymbolicStrategy`."""
    sg = strategy.sg
    bdd = sg.bdd
    n = len(strategy.moves)
    bits = goal_bits(n)
    for b in bits:
        if b not in bdd.vars:
            bdd.declare(b, b + "'")
    trans = bdd.false
    for j, parts in enumerate(strategy.advance):
        here = _goal_value(bdd, bits, j, False)
        for m, rel in parts:
            trans = trans | (here & rel & _goal_value(bdd, bits, (j + m) % n, True))
    initial = strategy.initial & _goal_value(bdd, bits, 0, False)
    return bits, {"transitions": trans, "initial": initial, "winning": strategy.solution.winning}


def bdd_file_dict(strategy: SymbolicStrategy) -> dict[str, Any]:
    """The file's dict for a `SymbolicStrategy`."""
    sg = strategy.sg
    bits, roots = symbolic_roots(strategy)
    bdd = sg.bdd
    old = sg.backend.reordering(False)
    try:
        names = sorted(bdd.vars, key=bdd.level_of_var)
        var_index = {v: i for i, v in enumerate(names)}
        nodes: list[list[int]] = []
        ids: dict[int, int] = {}
        edges = {k: _export(u, bdd, var_index, nodes, ids) for k, u in roots.items()}
    finally:
        sg.backend.reordering(old)
    return {"format": FORMAT, "robot": sg.game.name, "inputs": sg.x, "outputs": sg.y,
            "goal_bits": bits, "goals": len(strategy.moves), "variables": names, "roots": edges,
            "nodes": nodes}


def _export(root: Bdd, bdd: Any, var_index: dict[str, int], nodes: list[list[int]],
            ids: dict[int, int]) -> int:
    """The signed edge of `root`, appending the nodes below it (children first)."""
    stack: list[tuple[Bdd, tuple[Bdd, Bdd] | None]] = [(root, None)]
    while stack:
        u, kids = stack.pop()
        if u == bdd.true or u == bdd.false:
            continue
        reg = _regular(u)
        if id_of(reg) in ids:
            continue
        if kids is None:        # first visit: the cofactors, computed once, below the node
            kids = (bdd.let({reg.var: False}, reg), bdd.let({reg.var: True}, reg))
            stack.append((reg, kids))
            stack.extend((c, None) for c in kids)
            continue
        lo, hi = kids
        nodes.append([var_index[reg.var], _signed(lo, bdd, ids), _signed(hi, bdd, ids)])
        ids[id_of(reg)] = len(nodes) + 1
    return _signed(root, bdd, ids)


def id_of(u: Bdd) -> int:
    return int(u)


def _regular(u: Bdd) -> Bdd:
    """`u` or its complement, whichever is the non-complemented node."""
    if getattr(u, "negated", False):
        return ~u
    return u


def _signed(u: Bdd, bdd: Any, ids: dict[int, int]) -> int:
    if u == bdd.true:
        return 1
    if u == bdd.false:
        return -1
    reg = _regular(u)
    k = ids[id_of(reg)]
    return -k if reg != u else k


def write_bdd_file(strategy: SymbolicStrategy, path: str) -> dict[str, Any]:
    """Write the symbolic strategy of `strategy` to `path`."""
    data = bdd_file_dict(strategy)
    try:
        with open(path, "w", encoding="utf-8") as f:
            json.dump(data, f, separators=(",", ":"))
            f.write("\n")
    except OSError as exc:
        raise FileError(path, f"cannot write: {exc.strerror or exc}") from None
    return data


def read_bdd_file(path: str, bdd: Any) -> tuple[dict[str, Bdd], dict[str, Any]]:
    """The roots of a strategy BDD file, rebuilt in the `dd` manager `bdd` (vars declared)."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as exc:
        raise FileError(path, f"cannot read the strategy: {exc}") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise FileError(path, f"not a {FORMAT} file")
    names = data["variables"]
    for v in names:
        if v not in bdd.vars:
            bdd.declare(v)
    made = {1: bdd.true}

    def get(e: int) -> Bdd:
        u = made[abs(e)]
        return ~u if e < 0 else u

    for k, (var, lo, hi) in enumerate(data["nodes"]):
        made[k + 2] = bdd.ite(bdd.var(names[var]), get(hi), get(lo))
    return {name: get(e) for name, e in data["roots"].items()}, data
