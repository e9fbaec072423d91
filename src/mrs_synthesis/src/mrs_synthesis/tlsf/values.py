"""The values of TLSF's GLOBAL language and the formula builders the evaluator uses.

SyFCo's evaluator (``Writer/Eval.hs``) has numbers, LTL formulas, sets, enum values,
signals and buses. Here a number is an `int`, a formula is a `logic.formula` node, a set is
a `frozenset`, and the others are the frozen dataclasses below, so that every value can be
a set element and a memo key. `order_key` sorts set elements for iteration in SyFCo's
order: numbers ascending before formulas before sets before enum values, signals, buses.

The builders fold constants (``true && a`` is ``a``) so that guards evaluate to a Boolean
and generated conjunctions do not carry ``true`` around; everything else is built as
written.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..logic.formula import (
    FALSE,
    TRUE,
    Const,
    Finally,
    Formula,
    Globally,
    Iff,
    Implies,
    Next,
    Release,
    Until,
    WeakUntil,
    conj,
    disj,
    neg,
    to_text,
)


class Problem(Exception):
    """An evaluation error at a node or token (`where`); the evaluator collects them."""

    def __init__(self, where, message) -> None:
        super().__init__(message)
        self.where = where
        self.message = message


@dataclass(frozen=True)
class SignalValue:
    """A single signal; `io` is ``"input"`` or ``"output"``."""

    name: str
    io: str


@dataclass(frozen=True)
class BusValue:
    """A bus ``r[n]`` (bits ``r_0 .. r_{n-1}``) or an enum-typed signal of `size` bits."""

    name: str
    size: int
    io: str

    def bit(self, i) -> str:
        return f"{self.name}_{i}"


@dataclass(frozen=True)
class EnumValue:
    """A value of an enum: its patterns over ``0 1 *``, character ``k`` being bit ``k``."""

    enum: str
    name: str
    patterns: tuple

    @property
    def size(self):
        return len(self.patterns[0]) if self.patterns else 0    # none valid: reported already


def describe(value):
    """How an error names the kind of `value`."""
    if isinstance(value, bool) or value is None:
        return "nothing (no case applied)"
    if isinstance(value, int):
        return f"the number {value}"
    if isinstance(value, frozenset):
        return "a set"
    if isinstance(value, BusValue):
        return f"the bus `{value.name}`"
    if isinstance(value, SignalValue):
        return f"the signal `{value.name}`"
    if isinstance(value, EnumValue):
        return f"the enum value `{value.name}`"
    if isinstance(value, Formula):
        return "a formula"
    return type(value).__name__


def order_key(value):
    """Sort key of set elements (SyFCo iterates a set in its Ord order)."""
    if isinstance(value, int):
        return (1, value)
    if isinstance(value, Formula):
        return (2, to_text(value))
    if isinstance(value, frozenset):
        return (3, tuple(sorted(order_key(v) for v in value)))
    if isinstance(value, EnumValue):
        return (4, value.name)
    if isinstance(value, SignalValue):
        return (5, value.name)
    return (6, getattr(value, "name", ""))


# --- formula builders -------------------------------------------------------------------

def f_and(a, b):
    return conj(a, b)


def f_or(a, b):
    return disj(a, b)


def f_not(a):
    return neg(a)


def f_implies(a, b):
    if a == TRUE:
        return b
    if a == FALSE or b == TRUE:
        return TRUE
    if b == FALSE:
        return neg(a)
    return Implies(a, b)


def f_iff(a, b):
    if isinstance(a, Const):
        return b if a.value else neg(b)
    if isinstance(b, Const):
        return a if b.value else neg(a)
    return Iff(a, b)


def f_next(a):
    return a if isinstance(a, Const) else Next(a)


def f_globally(a):
    return a if isinstance(a, Const) else Globally(a)


def f_finally(a):
    return a if isinstance(a, Const) else Finally(a)


def f_until(a, b):
    if isinstance(b, Const) or a == FALSE:
        return b
    if a == TRUE:
        return f_finally(b)
    return Until(a, b)


def f_weak(a, b):
    if b == TRUE or a == TRUE:
        return TRUE
    if a == FALSE:
        return b
    if b == FALSE:
        return f_globally(a)
    return WeakUntil(a, b)


def f_release(a, b):
    if isinstance(b, Const) or a == TRUE:
        return b
    if a == FALSE:
        return f_globally(b)
    return Release(a, b)


def f_next_n(a, n):
    for _ in range(n):
        a = f_next(a)
    return a


def f_bounded(a, first, last, combine):
    """``G[first:last] a`` (combine = f_and) or ``F[first:last] a`` (f_or), as SyFCo builds it."""
    if first > last:
        return TRUE
    r = a
    for _ in range(last - first):
        r = combine(a, f_next(r))
    return f_next_n(r, first)
