"""Environment assumptions of an automaton file, and which of them observed inputs break.

An automaton file carries the environment's initial and safety conjuncts, each with an
evaluable form `expr` (docs/automaton.md, "The automaton file"): a string is a proposition's current
value, JSON `true`/`false` are constants, ``["X", e]`` is e at the next step, and
``["!", e]``, ``["&&", e, ...]``, ``["||", e, ...]``, ``["->", a, b]``, ``["<->", a, b]``,
``["^", a, b]`` are the connectives.

When no successor of the current state has the observed inputs (the paper's 'Invalid
Input', Zhao et al., Algorithm 1), the environment has left its assumptions. To say which
one, each safety conjunct is evaluated over the current state (inputs, outputs, region)
and the observed next inputs. The next outputs and region are not known at that moment
(the system has not answered), so evaluation is three-valued (Kleene): an assumption is
reported broken only when it is false whatever the unknown values are.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Mapping
from dataclasses import dataclass

from mrs_synthesis.errors import MrsError
from mrs_synthesis.files import shown
from mrs_synthesis.limits import MAX_NESTING

UNARY = ("!", "X")
BINARY = ("->", "<->", "^")
NARY = ("&&", "||")
OPERATORS = UNARY + BINARY + NARY
KINDS = ("initial", "safety")

# an `expr`: a proposition, a constant, or [operator, operand, ...]
Expr = bool | str | list["Expr"]
Valuation = Mapping[str, bool | None]    # a name it lacks is unknown


class ExprError(MrsError):
    """A malformed `expr`; the message says where in the expression."""


@dataclass(frozen=True)
class Assumption:
    kind: str          # "initial" or "safety"
    text: str          # as written in the spec
    location: str      # path:line:col, or <origin> for generated conjuncts
    formula: str       # printed in .mrs syntax
    expr: Expr         # the checked JSON form (nested lists, strings, bools)


def check_expr(expr: object, names: Collection[str]) -> int:
    """Validate `expr` against the proposition `names`; return its X depth.

    Raises ExprError naming the first problem (unknown operator, arity, unknown name, a
    nesting deeper than MAX_NESTING). Iterative.
    """
    deepest = 0
    stack: list[tuple[object, int, int]] = [(expr, 0, 1)]   # (expression, X depth, nesting)
    while stack:
        e, depth, nesting = stack.pop()
        if nesting > MAX_NESTING:
            raise ExprError(f"nested more than {MAX_NESTING} levels deep")
        if isinstance(e, bool):
            deepest = max(deepest, depth)
            continue
        if isinstance(e, str):
            if e not in names:
                raise ExprError(f"unknown proposition {_short(e)}")
            deepest = max(deepest, depth)
            continue
        if not isinstance(e, list) or not e or not isinstance(e[0], str):
            raise ExprError(f"{_short(e)} is not a proposition, a constant or [operator, ...]")
        op, args = e[0], e[1:]
        if op not in OPERATORS:
            raise ExprError(f"unknown operator {_short(op)}; valid: {', '.join(OPERATORS)}")
        want = 1 if op in UNARY else 2 if op in BINARY else None
        if want is not None and len(args) != want:
            raise ExprError(f"{op!r} takes {want} operand(s), got {len(args)}")
        if want is None and not args:
            raise ExprError(f"{op!r} takes at least one operand")
        inner = depth + 1 if op == "X" else depth
        stack.extend((a, inner, nesting + 1) for a in reversed(args))
    return deepest


def evaluate(expr: Expr, current: Valuation, nxt: Valuation) -> bool | None:
    """Three-valued value of `expr`: True, False or None (unknown).

    `current` and `nxt` map proposition names to True, False or None; a name they lack is
    unknown. Nested X is evaluated at the next step (the file's depth is at most 1).
    """
    return _eval(expr, current, nxt, False)


def _eval(expr: Expr, cur: Valuation, nxt: Valuation, is_next: bool) -> bool | None:
    if isinstance(expr, bool):
        return expr
    if isinstance(expr, str):
        return (nxt if is_next else cur).get(expr)
    op, args = expr[0], expr[1:]     # check_expr made op a string
    if op == "X":
        return _eval(args[0], cur, nxt, True)
    vals = [_eval(a, cur, nxt, is_next) for a in args]
    if op == "!":
        return None if vals[0] is None else not vals[0]
    if op == "&&":
        if any(v is False for v in vals):
            return False
        return None if any(v is None for v in vals) else True
    if op == "||":
        if any(v is True for v in vals):
            return True
        return None if any(v is None for v in vals) else False
    a, b = vals
    if op == "->":
        if a is False or b is True:
            return True
        return None if a is None or b is None else False
    if a is None or b is None:
        return None
    return (a == b) if op == "<->" else (a != b)


def broken(assumptions: Iterable[Assumption], kind: str, current: Valuation,
           nxt: Valuation) -> list[Assumption]:
    """The assumptions of `kind` that are surely false over (current, nxt), in file order."""
    return [a for a in assumptions if a.kind == kind and evaluate(a.expr, current, nxt) is False]


def _short(value: object) -> str:
    return shown(value, 40)
