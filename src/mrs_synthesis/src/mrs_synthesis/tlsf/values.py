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

from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeAlias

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

# A value of TLSF's GLOBAL language (bool: a guard's result; None: no case applied).
Value: TypeAlias = "int | Formula | frozenset[Value] | SignalValue | BusValue | EnumValue"


class Problem(Exception):
    """An evaluation error at a node or token (`where`); the evaluator collects them."""

    def __init__(self, where: object, message: str) -> None:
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

    def bit(self, i: int) -> str:
        return f"{self.name}_{i}"


@dataclass(frozen=True)
class EnumValue:
    """A value of an enum: its patterns over ``0 1 *``, character ``k`` being bit ``k``."""

    enum: str
    name: str
    patterns: tuple[str, ...]

    @property
    def size(self) -> int:
        return len(self.patterns[0]) if self.patterns else 0    # none valid: reported already


def describe(value: object) -> str:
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


def order_key(value: object) -> tuple[int, object]:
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

def f_and(a: Formula, b: Formula) -> Formula:
    return conj(a, b)


def f_or(a: Formula, b: Formula) -> Formula:
    return disj(a, b)


def f_not(a: Formula) -> Formula:
    return neg(a)


def f_implies(a: Formula, b: Formula) -> Formula:
    if a == TRUE:
        return b
    if a == FALSE or b == TRUE:
        return TRUE
    if b == FALSE:
        return neg(a)
    return Implies(a, b)


def f_iff(a: Formula, b: Formula) -> Formula:
    if isinstance(a, Const):
        return b if a.value else neg(b)
    if isinstance(b, Const):
        return a if b.value else neg(a)
    return Iff(a, b)


def f_next(a: Formula) -> Formula:
    return a if isinstance(a, Const) else Next(a)


def f_globally(a: Formula) -> Formula:
    return a if isinstance(a, Const) else Globally(a)


def f_finally(a: Formula) -> Formula:
    return a if isinstance(a, Const) else Finally(a)


def f_until(a: Formula, b: Formula) -> Formula:
    if isinstance(b, Const) or a == FALSE:
        return b
    if a == TRUE:
        return f_finally(b)
    return Until(a, b)


def f_weak(a: Formula, b: Formula) -> Formula:
    if b == TRUE or a == TRUE:
        return TRUE
    if a == FALSE:
        return b
    if b == FALSE:
        return f_globally(a)
    return WeakUntil(a, b)


def f_release(a: Formula, b: Formula) -> Formula:
    if isinstance(b, Const) or a == TRUE:
        return b
    if a == FALSE:
        return f_globally(b)
    return Release(a, b)


def f_next_n(a: Formula, n: int) -> Formula:
    for _ in range(n):
        a = f_next(a)
    return a


def f_bounded(a: Formula, first: int, last: int, combine: Callable[[Formula, Formula], Formula]) -> Formula:
    """``G[first:last] a`` (combine = f_and) or ``F[first:last] a`` (f_or), as SyFCo builds it."""
    if first > last:
        return TRUE
    r = a
    for _ in range(last - first):
        r = combine(a, f_next(r))
    return f_next_n(r, first)
