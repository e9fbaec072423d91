"""Recognising the shapes of formulas the GR(1) sorter handles, and saying why a formula
is not GR(1) when none fits.

Pure functions over the formula AST (`logic.formula`); `sort` decides what to do with a
shape and `rewrite` builds the monitors. The shapes (p, q, r propositional, X allowed):

- `obligations(body)`: the body of a ``G`` as a trigger and its consequences,
  ``p -> X^j phi`` with phi one of ``F r``, ``q U r``, ``q W r``, ``q R r``, ``G q`` or a
  propositional formula; a consequent conjunction is split (``G(p -> a && b)`` is
  ``G(p -> a) && G(p -> b)``), ``X`` distributes over it, and ``!a || phi`` is read as
  ``a -> phi``. ``q R r`` is returned as ``r W (q && r)`` and ``G q`` as ``q W false``.
- `gf_implication(f)`: ``(G F a_1 && ... && G F a_n) -> c`` (also ``!(G F a_1 && ..)``,
  whose consequent is ``false``).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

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
    WeakUntil,
    Xor,
    conj,
    disj,
    is_temporal,
    neg,
    walk,
)


@dataclass
class Obligation:
    """``G(trigger -> X^delay (hold U goal))``, or W when `weak`; all propositional."""

    trigger: Formula | None
    delay: int
    hold: Formula
    goal: Formula
    weak: bool


def split(f: Formula) -> list[Formula]:
    """The top-level conjuncts of `f` (nested conjunctions flattened)."""
    if isinstance(f, And):
        return [c for a in f.args for c in split(a)]
    return [f]


def normalize(f: Formula) -> Formula:
    """Push negations through G/F and collapse G G / F F at the top of `f`."""
    while True:
        if isinstance(f, Not) and isinstance(f.arg, Not):
            f = f.arg.arg
        elif isinstance(f, Not) and isinstance(f.arg, Globally):
            f = Finally(neg(f.arg.arg), span=f.span)
        elif isinstance(f, Not) and isinstance(f.arg, Finally):
            f = Globally(neg(f.arg.arg), span=f.span)
        elif isinstance(f, Globally) and isinstance(f.arg, Globally):
            f = f.arg
        elif isinstance(f, Finally) and isinstance(f.arg, Finally):
            f = f.arg
        elif isinstance(f, Globally) and isinstance(f.arg, Not) and isinstance(
                f.arg.arg, (Globally, Finally)):
            f = Globally(normalize(f.arg), span=f.span)
        else:
            return f


# --- G(p -> X^j phi) ---------------------------------------------------------------------

def obligations(body: Formula) -> tuple[Formula, list[Obligation | tuple[int, Formula]]] | None:
    """``G body`` as (p, consequences): p the trigger (TRUE when there is none) and a list
    of `Obligation` and, for each propositional consequent ``G(p -> X^delay formula)``,
    a (delay, formula) pair; None when `body` has no such shape. `body` is temporal (a
    plain safety body is the sorter's own case)."""
    implication = _trigger(body)
    if implication is None:
        return None
    p, consequent = implication
    out: list[Obligation | tuple[int, Formula]] = []
    for delay, phi in _consequents(consequent, 0):
        if phi is None:
            return None
        out.append(_obligation(p, delay, phi) if is_temporal(phi) else (delay, phi))
    return p, out


def _trigger(body: Formula) -> tuple[Formula, Formula] | None:
    """(p, consequent) of ``p -> consequent`` with propositional p, or None."""
    body = normalize(body)
    if isinstance(body, Implies):
        return (body.left, body.right) if not is_temporal(body.left) else None
    if isinstance(body, Or):
        temporal = [a for a in body.args if is_temporal(a)]
        if len(temporal) != 1:
            return None
        return neg(disj(a for a in body.args if a is not temporal[0])), temporal[0]
    if isinstance(body, (Next, Finally, Until, WeakUntil, Release, Globally)):
        return TRUE, body
    return None


def _consequents(f: Formula, delay: int) -> Iterator[tuple[int, Formula | None]]:
    """(delay, phi) for each conjunct ``X^delay phi`` of `f`; phi None when one is of no
    supported shape."""
    f = normalize(f)
    if isinstance(f, And):
        for arg in f.args:
            yield from _consequents(arg, delay)
    elif isinstance(f, Next):
        yield from _consequents(f.arg, delay + 1)
    elif not is_temporal(f):
        yield delay, f
    elif isinstance(f, (Finally, Globally)) and not is_temporal(f.arg):
        yield delay, f
    elif isinstance(f, (Until, WeakUntil, Release)) and not (
            is_temporal(f.left) or is_temporal(f.right)):
        yield delay, f
    else:
        yield delay, None


def _obligation(p: Formula, delay: int, phi: Formula) -> Obligation:
    if isinstance(phi, Finally):
        return Obligation(p, delay, TRUE, phi.arg, False)
    if isinstance(phi, Globally):
        return Obligation(p, delay, phi.arg, FALSE, True)
    if isinstance(phi, Release):               # q R r  ==  r W (q && r)
        return Obligation(p, delay, phi.right, conj(phi.left, phi.right), True)
    return Obligation(p, delay, phi.left, phi.right, isinstance(phi, WeakUntil))  # type: ignore[attr-defined]  # U or W: _consequents' shapes


# --- (G F a && ..) -> c --------------------------------------------------------------------

def gf_implication(f: Formula) -> tuple[list[Formula], Formula] | None:
    """(antecedents, consequent) when `f` is ``(G F a_1 && .. && G F a_n) -> c`` with each
    a_i propositional (``!(G F a_1 && ..)`` has consequent ``false``), else None."""
    if isinstance(f, Implies):
        left, right = f.left, f.right
    elif isinstance(f, Not):
        left, right = f.arg, FALSE
    else:
        return None
    goals: list[Formula] = []
    for part in split(left):
        part = normalize(part)
        if not (isinstance(part, Globally) and isinstance(part.arg, Finally)):
            return None
        goal = normalize(part.arg).arg  # type: ignore[attr-defined]  # F p stays F p
        if is_temporal(goal):
            return None
        goals.append(goal)
    return goals, right


# --- why not ------------------------------------------------------------------------------

def reason(f: Formula) -> str:
    """Why `f` (already normalised) is not GR(1) and no rewrite applies."""
    if isinstance(f, Globally):
        return _reason_globally(f.arg)
    if isinstance(f, Finally):
        if isinstance(f.arg, Globally):
            return ("F G p (eventually always) is not GR(1): a GR(1) game has only G F "
                    "goals")
        return "F of a temporal formula is not GR(1); only F p with propositional p is"
    if isinstance(f, Or):
        return ("a disjunction of temporal formulas is not GR(1); write each part as "
                "its own G, G F or initial formula")
    if isinstance(f, (Implies, Iff, Xor)):
        return ("an implication or equivalence with temporal operators at the top is not "
                "GR(1); put it under G, e.g. G(a -> X b), or make it (G F a && ..) -> "
                "(G F b && ..)")
    if isinstance(f, Not):
        return "a negated temporal formula other than !G p or !F p is not GR(1)"
    if isinstance(f, Next):
        return "X before a temporal operator is not GR(1); write G, F, U or W outermost"
    return "not a GR(1) formula"


def _reason_globally(body: Formula) -> str:
    if isinstance(body, Finally) and isinstance(normalize(body.arg), Globally):
        return "G F G p is not GR(1): only G F p with propositional p is a goal"
    if isinstance(body, Finally):
        return "G F p is GR(1) only with propositional p; here p has temporal operators"
    if isinstance(body, (Implies, Or)) and _trigger(body) is None:
        return ("G(p -> phi) is GR(1) only with a propositional p; here the left side has "
                "temporal operators")
    if any(isinstance(n, (Until, WeakUntil, Release, Finally)) for n in walk(body)):
        return ("under G, F, U, W and R are GR(1) only as G(p -> X..X phi) with phi one of "
                "F r, q U r, q W r, q R r, G q and p, q, r propositional")
    return "G of a formula with G inside is GR(1) only when it is a conjunction of such"
