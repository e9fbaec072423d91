"""What the automaton file says about states and assumptions, from the game's point of view.

States are bit vectors over the game's variables; the file speaks of the propositions a
user wrote: `Game.visible_inputs`/`visible_outputs` (variables or derived propositions of
`Game.defines`, such as another robot's region ``R2.Yard``), the robot's region by name,
and the environment's assumptions with their source positions and an evaluable form
(``expr``). Columns are computed for all states at once with numpy.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from ..automaton import location_fields
from ..errors import MrsError
from ..logic.formula import And, Const, Iff, Implies, Next, Not, Or, Var, Xor, to_text

if TYPE_CHECKING:
    from ..game import Conjunct, Game
    from ..logic.formula import Formula
    from .explicit import ExplicitGraph

T = TypeVar("T")

# Larger expansions of a shared formula DAG (slugsin memories) are refused, not written.
MAX_EXPR_NODES = 200_000


def visible(game: Game, kind: str) -> list[str]:
    """The proposition names of `kind` (``"inputs"``/``"outputs"``) for the file."""
    names = game.visible_inputs if kind == "inputs" else game.visible_outputs
    if names is None:
        names = list(game.inputs if kind == "inputs" else game.outputs)
        if kind == "outputs":
            hidden = {b for _, v in location_fields(game)
                      for b in ([v] if isinstance(v, str) else v.bits)}
            names = [n for n in names if n not in hidden and n not in game.auxiliary]
    names = list(names)
    if kind == "outputs":
        names += [a for a in game.auxiliary if a not in names]
    return names


def proposition_columns(game: Game, graph: ExplicitGraph, kind: str) -> tuple[list[str], np.ndarray]:
    """(names, bool array states x names) of the visible propositions of `kind`."""
    names = visible(game, kind)
    column = {n: graph.bits[:, k] for k, n in enumerate(graph.names)}
    cols = [evaluate_rows(Var(n), column, game.defines) for n in names]
    arr = np.stack(cols, axis=1) if cols else np.zeros((len(graph), 0), bool)
    return names, arr


def location_columns(game: Game, graph: ExplicitGraph) -> dict[str, tuple[str, np.ndarray]]:
    """{key: (encoding, array)} of `automaton.location_fields`, one row per state: a region
    field as ``("name", index into the region names, -1 for a code that names none)``, a
    Boolean one as ``("bool", bools)``. Empty for a robot that does not move."""
    col = {n: k for k, n in enumerate(graph.names)}
    out: dict[str, tuple[str, np.ndarray]] = {}
    for key, var in location_fields(game):
        if isinstance(var, str):
            out[key] = ("bool", graph.bits[:, col[var]].astype(bool))
            continue
        code = np.zeros(len(graph), dtype=np.int64)
        for i, bit in enumerate(var.bits):
            code |= graph.bits[:, col[bit]].astype(np.int64) << i
        code[code >= len(var.values)] = -1
        out[key] = ("name", code)
    return out


def fold(formula: Formula, fn: Callable[[Any, list[T]], T]) -> T:
    """Post-order fold of a formula DAG without recursion: ``fn(node, child values)``.

    Each shared node is visited once; leaves get ``fn(node, [])``.
    """
    memo: dict[int, Any] = {}
    stack = [(formula, False)]
    while stack:
        node, ready = stack.pop()
        key = id(node)
        if key in memo:
            continue
        kids = node.children
        if not ready and kids:
            stack.append((node, True))
            stack.extend((c, False) for c in kids if id(c) not in memo)
            continue
        memo[key] = fn(node, [memo[id(c)] for c in kids])
    return memo[id(formula)]


def evaluate_rows(formula: Formula, column: Mapping[str, np.ndarray],
                  defines: Mapping[str, Formula]) -> np.ndarray:
    """The value of a current-step `formula` on every row (numpy bool vector).

    `column` maps variable names to bool vectors; names of `defines` are expanded.
    """
    n = len(next(iter(column.values()))) if column else 0
    expanded: dict[str, np.ndarray] = {}

    def ev(node: Any, vals: list[np.ndarray]) -> np.ndarray:
        t = type(node)
        if t is Var:
            if node.name in column:
                return column[node.name]
            if node.name in defines:
                if node.name not in expanded:
                    expanded[node.name] = fold(defines[node.name], ev)
                return expanded[node.name]
            raise MrsError(f"proposition `{node.name}` is neither a variable nor defined")
        if t is Const:
            return np.full(n, bool(node.value))
        if t is Not:
            return ~vals[0]
        if t is And:
            return np.logical_and.reduce(vals)
        if t is Or:
            return np.logical_or.reduce(vals)
        if t is Implies:
            return ~vals[0] | vals[1]
        if t is Iff:
            return vals[0] == vals[1]
        if t is Xor:
            return vals[0] != vals[1]
        raise MrsError(f"cannot evaluate {t.__name__} on a state")

    return fold(formula, ev)


def spec_entry(game: Game) -> dict[str, str | None]:
    """``{"path", "sha256"}`` of the game's source file (sha256 None when unreadable)."""
    path = game.source
    digest = None
    if path and os.path.isfile(path):
        h = hashlib.sha256()
        with open(path, "rb") as f:
            h.update(f.read())
        digest = h.hexdigest()
    return {"path": path, "sha256": digest}


def assumption_entries(game: Game) -> list[dict[str, Any]]:
    """The environment's initial and safety conjuncts, as the file lists them."""
    out: list[dict[str, Any]] = []
    for kind, part in (("initial", game.env_init), ("safety", game.env_safety)):
        for c in part:
            _check_size(c)
            f = flatten(c.formula)
            out.append({"kind": kind, "text": c.text, "location": c.where(),
                        "formula": to_text(f), "expr": to_expr(f)})
    return out


def _check_size(conjunct: Conjunct) -> None:
    def size(node: Formula, vals: list[int]) -> int:
        total = 1 + sum(vals)
        if total > MAX_EXPR_NODES:
            raise MrsError(f"{conjunct.where()}: the assumption expands to more than "
                           f"{MAX_EXPR_NODES} nodes; it cannot be written into an automaton file")
        return total

    fold(conjunct.formula, size)


def flatten(formula: Formula) -> Formula:
    """`formula` with nested chains of And (Or) made one n-ary node (shallower trees)."""
    def fn(node: Any, vals: list[Any]) -> Formula:
        t = type(node)
        if t in (And, Or):
            args: list[Formula] = []
            for v in vals:
                args.extend(v.args if type(v) is t else (v,))
            return t(args, span=node.span)
        if not vals:
            return node
        if t in (Not, Next):
            return t(vals[0], span=node.span)
        return t(vals[0], vals[1], span=node.span)

    return fold(formula, fn)


_OPS = {Not: "!", Next: "X", And: "&&", Or: "||", Implies: "->", Iff: "<->", Xor: "^"}


def to_expr(formula: Formula) -> Any:
    """The JSON form of a formula (README: ``["->", a, b]``, ``["X", e]``, names, bools)."""
    def fn(node: Any, vals: list[Any]) -> Any:
        t = type(node)
        if t is Var:
            return node.name
        if t is Const:
            return bool(node.value)
        if t in _OPS:
            return [_OPS[t]] + vals
        raise MrsError(f"{t.__name__} cannot appear in an automaton file's assumption")

    return fold(formula, fn)
