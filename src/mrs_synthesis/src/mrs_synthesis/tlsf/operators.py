"""What each TLSF operator computes (SyFCo's ``Writer/Eval.hs``): tables used by `Evaluator`.

Each entry takes the evaluator, the operator's node and the local scope. Binary nodes carry
(op, left, right, op_line, op_col), prefix nodes (op, params, operand, op_line, op_col).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Iterable, Sequence
from typing import TYPE_CHECKING, Any

from ..limits import MAX_NESTING
from ..logic.formula import (
    FALSE,
    TRUE,
    And,
    Finally,
    Formula,
    Globally,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Release,
    Until,
    Var,
    WeakUntil,
    conj,
    disj,
)
from . import values as v
from .syntax import CHAIN_OPS
from .values import BusValue, EnumValue, Problem, SignalValue, order_key

if TYPE_CHECKING:
    from .evaluate import Evaluator, Scope
    from .syntax import Node
    from .values import Value

# What an entry of BINARY_EVAL or PREFIX_EVAL computes: (evaluator, node, scope) -> value.
Operator = Callable[["Evaluator", "Node", "Scope"], Any]


class _At:
    """A position for errors about an operator itself rather than its operands."""

    kind: str           # "op", set by _op_where (evaluate._pos reads a position with a kind)

    def __init__(self, node: Node) -> None:
        _, _, _, self.line, self.col = node.args
        self.end_line, self.end_col = self.line, self.col + len(node.args[0])


def _op_where(node: Node) -> _At:
    at = _At(node)
    at.kind = "op"
    return at


def _unsupported_past(ev: Evaluator, node: Node, scope: Scope) -> Value:
    op = node.args[0].rstrip("[]")
    raise Problem(_op_where(node), f"past-time operator `{op}` is not supported: GR(1) games have no "
                  "past; rewrite it with a monitor output")


def chain_operands(node: Node) -> list[Node]:
    """The operands of the chain of `node`'s operator (in CHAIN_OPS) rooted at `node`, in
    order: ``(a && b) && c`` and ``a && (b && c)`` both give a, b, c. Iterative, so a chain
    of any length costs one level of the evaluator's recursion."""
    op = node.args[0]
    out: list[Node] = []
    stack = [node]
    while stack:
        n = stack.pop()
        if n.kind == "bin" and n.args[0] == op:
            stack += [n.args[2], n.args[1]]
        else:
            out.append(n)
    return out


def _formula_bin(build: Callable[[Formula, Formula], Formula]) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> Formula:
        _, left, right, _, _ = node.args
        if node.args[0] in CHAIN_OPS:
            result: Formula | None = None
            for operand in chain_operands(node):
                f = ev.formula(operand, scope)
                result = f if result is None else build(result, f)
            return result  # type: ignore[return-value]  # a chain has operands
        return build(ev.formula(left, scope), ev.formula(right, scope))
    return apply


def _number_bin(fn: Callable[[int, int], int], op: str) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> int:
        _, left, right, _, _ = node.args
        if op in CHAIN_OPS:
            operands = chain_operands(node)
            result = ev.number(operands[0], scope)
            for operand in operands[1:]:
                result = ev.int_result(fn(result, ev.number(operand, scope)), node)
            return result
        a, b = ev.number(left, scope), ev.number(right, scope)
        if op in "/%" and b == 0:
            raise Problem(right, f"`{op}` by zero")
        return ev.int_result(fn(a, b), node)
    return apply


def _compare(fn: Callable[[int, int], bool]) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> Formula:
        _, left, right, _, _ = node.args
        return TRUE if fn(ev.number(left, scope), ev.number(right, scope)) else FALSE
    return apply


def _set_bin(fn: Callable[[frozenset[Value], frozenset[Value]], frozenset[Value]], op: str) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> frozenset[Value]:
        _, left, right, _, _ = node.args
        operands = chain_operands(node) if op in CHAIN_OPS else [left, right]
        result = ev.set_value(operands[0], scope)
        for operand in operands[1:]:
            result = fn(result, ev.set_value(operand, scope))
            ev.set_size(len(result), node)
        return result
    return apply


def _elem(ev: Evaluator, node: Node, scope: Scope) -> Formula:
    _, left, right, _, _ = node.args
    x = ev.value(left, scope)
    return TRUE if x in ev.set_value(right, scope) else FALSE


def _equal(negate: bool) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> Formula:
        _, left, right, _, _ = node.args
        f = equality(ev.value(left, scope), ev.value(right, scope), node)
        return v.f_not(f) if negate else f
    return apply


def equality(a: Value, b: Value, node: Node) -> Formula:
    """``a == b``: a Boolean for numbers and sets, a formula for buses and enum values."""
    if isinstance(a, EnumValue) and isinstance(b, BusValue) or \
            isinstance(a, SignalValue) and isinstance(b, (BusValue, EnumValue)):
        a, b = b, a
    if isinstance(a, BusValue):
        if isinstance(b, EnumValue):
            _same_size(a.name, a.size, b.name, b.size, node)
            return disj(conj(Var(a.bit(i)) if c == "1" else v.f_not(Var(a.bit(i)))
                             for i, c in enumerate(p) if c != "*") for p in b.patterns)
        if isinstance(b, BusValue):
            _same_size(a.name, a.size, b.name, b.size, node)
            return conj(Iff(Var(a.bit(i)), Var(b.bit(i))) for i in range(a.size))
        if isinstance(b, SignalValue):
            _same_size(a.name, a.size, b.name, 1, node)
            return Iff(Var(a.bit(0)), Var(b.name))
    if isinstance(a, EnumValue) and isinstance(b, SignalValue):
        _same_size(a.name, a.size, b.name, 1, node)
        return disj(TRUE if p == "*" else (Var(b.name) if p == "1" else v.f_not(Var(b.name)))
                    for p in a.patterns)
    if isinstance(a, (SignalValue, Formula)) or isinstance(b, (SignalValue, Formula)):
        raise Problem(_op_where(node), "`==` compares numbers, sets, buses and enum values; "
                      "compare formulas with `<->`")
    if type(a) is not type(b):
        raise Problem(_op_where(node), f"cannot compare {v.describe(a)} with {v.describe(b)}")
    return TRUE if a == b else FALSE


def _same_size(name_a: str, size_a: int, name_b: str, size_b: int, node: Node) -> None:
    if size_a != size_b:
        raise Problem(_op_where(node), f"`{name_a}` has {size_a} bits but `{name_b}` has {size_b}")


def _misplaced(message: str) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> Value:
        raise Problem(_op_where(node), message)
    return apply


BINARY_EVAL = {
    "&&": _formula_bin(v.f_and), "||": _formula_bin(v.f_or), "->": _formula_bin(v.f_implies),
    "<->": _formula_bin(v.f_iff), "U": _formula_bin(v.f_until), "W": _formula_bin(v.f_weak),
    "R": _formula_bin(v.f_release), "S": _unsupported_past, "T": _unsupported_past,
    "IN": _elem, "==": _equal(False), "!=": _equal(True),
    "<": _compare(lambda a, b: a < b), "<=": _compare(lambda a, b: a <= b),
    ">": _compare(lambda a, b: a > b), ">=": _compare(lambda a, b: a >= b),
    "(+)": _set_bin(frozenset.union, "(+)"), "(*)": _set_bin(frozenset.intersection, "(*)"),
    "(-)": _set_bin(frozenset.difference, "(-)"),
    "+": _number_bin(lambda a, b: a + b, "+"), "-": _number_bin(lambda a, b: a - b, "-"),
    "*": _number_bin(lambda a, b: a * b, "*"), "/": _number_bin(lambda a, b: a // b, "/"),
    "%": _number_bin(lambda a, b: a % b, "%"),
    ":": _misplaced("`:` belongs to a definition's case list (`guard : value`) or to G[a:b] / F[a:b]"),
    "~": _misplaced("a pattern match `f ~ pattern` is only allowed as a guard of a case list"),
}


# --- prefix operators ---------------------------------------------------------------------

def _formula_prefix(build: Callable[[Formula], Formula]) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> Formula:
        return build(ev.formula(node.args[2], scope))
    return apply


def _one_param(node: Node) -> Node:
    params = node.args[1]
    if len(params) != 1:
        op = node.args[0][:-2]
        raise Problem(_op_where(node), f"`{op}[...]` takes one argument, got {len(params)}")
    return params[0]


def _next_n(ev: Evaluator, node: Node, scope: Scope) -> Formula:
    n = ev.number(_one_param(node), scope)
    if n < 0:
        raise Problem(_one_param(node), f"X[{n}]: the number of steps is at least 0")
    if n > MAX_NESTING:
        raise Problem(_one_param(node), f"X[{n}]: at most {MAX_NESTING} steps are supported")
    return v.f_next_n(ev.formula(node.args[2], scope), n)


def _bounded(combine: Callable[[Formula, Formula], Formula]) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> Formula:
        rng = _one_param(node)
        if not (rng.kind == "bin" and rng.args[0] == ":"):
            raise Problem(rng, f"`{node.args[0][:-2]}[...]` takes a range `first : last`")
        first, last = ev.number(rng.args[1], scope), ev.number(rng.args[2], scope)
        if first < 0:
            raise Problem(rng, f"the range starts at {first}; steps are at least 0")
        if last > MAX_NESTING:
            raise Problem(rng, f"the range ends at step {last}; at most {MAX_NESTING} steps are "
                          "supported")
        return v.f_bounded(ev.formula(node.args[2], scope), first, last, combine)
    return apply


def _sizeof(ev: Evaluator, node: Node, scope: Scope) -> int:
    return ev.bus(node.args[2], scope).size


def _size(ev: Evaluator, node: Node, scope: Scope) -> int:
    return len(ev.set_value(node.args[2], scope))


def _extreme(fn: Callable[[Iterable[Any]], Any], name: str) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> Value:
        s = ev.set_value(node.args[2], scope)
        if not s:
            raise Problem(node.args[2], f"{name} of an empty set")
        if not all(isinstance(x, int) for x in s):
            raise Problem(node.args[2], f"{name} needs a set of numbers")
        return fn(s)
    return apply


def iterations(ev: Evaluator, params: Sequence[Node], scope: Scope) -> list[Scope]:
    """Every scope of a big operator's bindings ``[i IN S, l <= j < u, ...]``, in order."""
    scopes: list[Scope] = [scope]
    bound: set[str] = set()
    for p in params:
        name, where = _bound_name(p)
        if name in ev.names or name in scope or name in bound:
            raise Problem(where, f"`{name}` is already defined; a big operator's variable needs a "
                          "fresh name")
        bound.add(name)
        extended: list[Scope] = []
        for s in scopes:
            domain = _domain(ev, p, s)
            ev.charge(len(domain), p)
            for x in sorted(domain, key=order_key):
                t = dict(s)
                t[name] = x
                extended.append(t)
        scopes = extended
    return scopes


def _bound_name(p: Node) -> tuple[str, Node]:
    if p.kind == "bin" and p.args[0] == "IN" and p.args[1].kind == "ident":
        return p.args[1].args[0], p.args[1]
    if p.kind == "bin" and p.args[0] in ("<", "<="):
        inner = p.args[1]
        if inner.kind == "bin" and inner.args[0] in ("<", "<=") and inner.args[2].kind == "ident":
            return inner.args[2].args[0], inner.args[2]
    raise Problem(p, "a big operator iterates over `i IN S`, `i <- S` or a range `l <= i < u` "
                  "(with < or <= on either side)")


def _domain(ev: Evaluator, p: Node, scope: Scope) -> Collection[Value]:
    if p.args[0] == "IN":
        return ev.set_value(p.args[2], scope)
    inner = p.args[1]
    low = ev.number(inner.args[1], scope) + (1 if inner.args[0] == "<" else 0)
    high = ev.number(p.args[2], scope) - (1 if p.args[0] == "<" else 0)
    domain = range(low, high + 1)
    ev.set_size(len(domain), p)
    return domain


def _big(combine: Callable[[list[Any]], Any], kind: str) -> Operator:
    def apply(ev: Evaluator, node: Node, scope: Scope) -> Value:
        _, params, body, _, _ = node.args
        results: list[Any] = []
        for s in iterations(ev, params, scope):
            if kind == "formula":
                results.append(ev.formula(body, s))
            elif kind == "number":
                results.append(ev.number(body, s))
            else:
                results.append(ev.set_value(body, s))
        if kind == "set" and not results and combine is _intersection:
            raise Problem(_op_where(node), "intersection over an empty range")
        if kind == "number":
            return _fold_numbers(ev, combine, results, node)
        result = combine(results)
        if kind == "set":
            ev.set_size(len(result), node)
        return result
    return apply


def _fold_numbers(ev: Evaluator, combine: Callable[[list[int]], int], numbers: list[int], node: Node) -> int:
    """sum or product of `numbers`, each partial result within the evaluator's range."""
    result = combine([])
    for x in numbers:
        result = ev.int_result(combine([result, x]), node)
    return result


def _intersection(sets: list[frozenset[Value]]) -> frozenset[Value]:
    return frozenset.intersection(*sets)


def _union(sets: list[frozenset[Value]]) -> frozenset[Value]:
    return frozenset().union(*sets)


PREFIX_EVAL = {
    "!": _formula_prefix(v.f_not), "X": _formula_prefix(v.f_next),
    "G": _formula_prefix(v.f_globally), "F": _formula_prefix(v.f_finally),
    "Y": _unsupported_past, "H": _unsupported_past, "O": _unsupported_past,
    "Y[]": _unsupported_past, "H[]": _unsupported_past, "O[]": _unsupported_past,
    "X[]": _next_n, "G[]": _bounded(v.f_and), "F[]": _bounded(v.f_or),
    "SIZEOF": _sizeof, "SIZE": _size, "MIN": _extreme(min, "MIN"), "MAX": _extreme(max, "MAX"),
    "&&[]": _big(conj, "formula"), "||[]": _big(disj, "formula"),
    "+[]": _big(sum, "number"), "*[]": _big(math.prod, "number"),
    "(+)[]": _big(_union, "set"), "(*)[]": _big(_intersection, "set"),
    "CUP[]": _misplaced("SyFCo reads `CUP[...]` as an intersection; write `(+)[...]` for a union "
                        "or `CAP[...]` for an intersection"),
    "(-)[]": _misplaced("SyFCo reads `(-)[...]` as a union; write `(+)[...]`"),
}

# Pattern nodes and the formula classes they match (``f ~ G (a -> F b) : ...``).
PATTERN_SHAPES = {
    ("prefix", "!"): Not, ("prefix", "X"): Next, ("prefix", "G"): Globally,
    ("prefix", "F"): Finally, ("bin", "&&"): And, ("bin", "||"): Or, ("bin", "->"): Implies,
    ("bin", "<->"): Iff, ("bin", "U"): Until, ("bin", "W"): WeakUntil, ("bin", "R"): Release,
}
