"""Rewrites of common non-GR(1) formulas into GR(1) with fresh system variables.

Each rewrite composes the game with a small deterministic monitor of the formula, the
standard way to bring a property that a deterministic Buechi automaton recognises into a
GR(1) game (Bloem, Jobstmann, Piterman, Pnueli, Sa'ar, "Synthesis of Reactive(1) designs",
JCSS 78(3), 2012, Sect. 5): the monitor's state is a fresh Boolean output whose next value
is a function of the current step, so the system cannot choose it, only track it. The
formulas produced (p, q propositional and without X; docs/language.md "Rewrites to GR(1)"):

=====================  =========================================================================
written                produced (m, d, h, a fresh; `S` = the side the formula was written on)
=====================  =========================================================================
``G(p -> F q)``        sys_init ``!m``; sys_safety ``X m <-> (m || p) && !q``; S_justice ``!m``
``F p``                sys_init ``d <-> p``; sys_safety ``X d <-> d || X p``; S_justice ``d``
``p U q``              sys_init ``d <-> q``; sys_safety ``X d <-> d || X q``; S_safety ``d || p``;
                       S_justice ``d``
``p W q``              as ``p U q`` without the justice
``p R q``              as ``q W (p && q)``
``G f``, X-depth k>1   history ``h_v^j`` (v, j steps ago): sys_safety ``X h^1 <-> v``,
                       ``X h^j <-> h^(j-1)``; age bits ``a_i`` (t >= i): sys_init ``!a_i``,
                       sys_safety ``X a_1``, ``X a_i <-> a_(i-1)``; S_safety
                       ``a_(k-1) -> f'`` where f' reads ``X^j v`` as ``h_v^(k-1-j)``
                       (``h^0 = v``) and ``X^k v`` as ``X v``
``G F f``, depth k>1   the histories as above; S_justice ``f'``
``f`` (no G/F), X in   the histories and k age bits; S_safety ``t = k-1 -> f'`` where
it, depth k >= 1       ``t = 0`` is ``!a_1`` and ``t = k-1`` is ``a_(k-1) && !a_k``
=====================  =========================================================================

Monitors of assumptions are system variables too: the system must keep them exact
(their sys parts come from the assumption and are marked so), while the environment's
justice or safety reads them. Every user formula gets its own variables, so dropping one
formula (as a minimal-core search does) leaves the others' monitors intact.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

from ..logic.formula import (
    FALSE,
    TRUE,
    And,
    Formula,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Var,
    conj,
    disj,
    neg,
    next_depth,
)

if TYPE_CHECKING:
    from .shapes import Obligation

Parts = list[tuple[str, Formula]]     # (part of the game, conjunct) of a rewrite
History = Callable[[str, int], Formula]


class Rewriter:
    """Makes fresh variables and the conjuncts of each rewrite.

    `taken` is the set of names already in use. Each method returns a list of
    (part, formula) pairs, where a part is ``"sys_init"`` etc. and side-dependent parts are
    written with the `side` prefix given (``"env"`` or ``"sys"``); the fresh variables are
    appended to `self.auxiliary`.
    """

    def __init__(self, taken: Iterable[str]) -> None:
        self.taken = set(taken)
        self.auxiliary: list[str] = []
        self.count = 0
        # history variables ("p held j steps ago") and age bits ("step i has passed") mean the
        # same in every formula, so one of each serves them all; every formula that reads one
        # still carries its definition, so each rewritten formula stands alone (cores)
        self.histories: dict[tuple[str, int], Var] = {}     # (name, j) -> Var
        self.age_bits: list[Var] = []      # a_1, a_2, ...

    def ordered_auxiliary(self) -> list[str]:
        """The fresh variables in the order the game should list them (the BDD order
        follows it): monitors as made, then the histories and age bits grouped by delay,
        ``v@prev1`` of every v and ``age@1``, then delay 2, ... A trigger ``p && X q``
        read 13 steps late compares histories of the same age; with each variable's chain
        kept together instead, the BDDs of such specifications grow exponentially
        (prioritized_arbiter_unreal1, n=4, u=14: 47 s instead of no verdict in 15 min)."""
        rank = {v.name: (j, 0, i) for i, ((_, j), v) in enumerate(self.histories.items())}
        rank.update({a.name: (i, 1, 0) for i, a in enumerate(self.age_bits, start=1)})
        monitors = [n for n in self.auxiliary if n not in rank]
        return monitors + sorted((n for n in self.auxiliary if n in rank), key=rank.__getitem__)

    # --- fresh names ---
    def _number(self) -> int:
        self.count += 1
        return self.count

    def _fresh(self, name: str) -> Var:
        """A new variable called `name`, or `name_2`, `name_3`... when that is taken."""
        candidate, k = name, 1
        while candidate in self.taken:
            k += 1
            candidate = f"{name}_{k}"
        self.taken.add(candidate)
        self.auxiliary.append(candidate)
        return Var(candidate)

    # --- monitors (p, q without X or temporal operators) ---
    def obligation(self, ob: Obligation, side: str) -> Parts:
        """``G(p -> X^j (q U r))`` (W when `ob.weak`; `ob` a `shapes.Obligation`, or with
        trigger None the single obligation ``q U r`` at step 0), p, q, r propositional.

        With j = 0 and X-depths at most 1, m is "an obligation is pending from an earlier
        step": sys_init ``!m``; sys_safety ``X m <-> (m || p) && !r``; S_safety
        ``m || p -> r || q``; S_justice ``!m``. With j >= 1, o is "an obligation is open
        now" and d_i "p held i steps ago" (sys_init false, ``X d_1 <-> p``,
        ``X d_(i+1) <-> d_i``): sys_init ``!o``; sys_safety ``X o <-> d_(j-1) || o && !r``
        (``d_0 = p``); S_safety ``o -> r || q``; S_justice ``!o || r``. Deeper X in q or r
        shifts q, r and the trigger e steps later (variable histories, as `delayed_safety`);
        a trigger deeper than 1 is shifted likewise and guarded by an age bit. The safety
        is left out when q is true, the justice when weak.
        """
        n = self._number()
        e = max(next_depth(ob.hold), next_depth(ob.goal), 1) - 1
        if ob.trigger is None:
            assert e == 0, "an obligation at step 0 has arguments at most one X deep"
            return self._open_obligation(None, ob.hold, ob.goal, ob.weak, side, n, initial=True)
        trigger, depth = ob.trigger, next_depth(ob.trigger)
        e = max(e, depth - 1 - ob.delay)
        shifts = [(ob.hold, e + 1), (ob.goal, e + 1)] + ([(trigger, depth)] if depth > 1 else [])
        parts, shifted = self._histories_of(shifts)
        hold, goal, delay = shifted[0], shifted[1], ob.delay + e
        if depth > 1:
            ages, age_parts = self._ages(depth - 1)
            parts += age_parts
            trigger, delay = conj(ages[-1], shifted[2]), delay - (depth - 1)
        if delay == 0:
            return parts + self._pending(trigger, hold, goal, ob.weak, side, n)
        for i in range(1, delay):
            d = self._fresh(f"trigger@{n}.prev{i}")
            parts += [("sys_init", neg(d)), ("sys_safety", Iff(Next(d), trigger))]
            trigger = d
        return parts + self._open_obligation(trigger, hold, goal, ob.weak, side, n)

    def _pending(self, p: Formula, q: Formula, r: Formula, weak: bool, side: str, n: int) -> Parts:
        """m: an obligation from an earlier step is pending (see `obligation`)."""
        m = self._fresh(f"pending@{n}")
        parts = [("sys_init", neg(m)), ("sys_safety", Iff(Next(m), conj(disj(m, p), neg(r))))]
        if q != TRUE:
            parts.append((f"{side}_safety", Implies(disj(m, p), disj(r, q))))
        if not weak:
            parts.append((f"{side}_justice", neg(m)))
        return parts

    def _open_obligation(self, before: Formula | None, q: Formula, r: Formula, weak: bool, side: str,
                         n: int, initial: bool = False) -> Parts:
        """o: an obligation is open now; `before` is the trigger one step before a new one
        opens (None: only the obligation open at step 0, when `initial`)."""
        o = self._fresh(f"open@{n}")
        parts = [("sys_init", o if initial else neg(o)),
                 ("sys_safety", Iff(Next(o), disj(before if before is not None else FALSE,
                                                  conj(o, neg(r)))))]
        if q != TRUE:
            parts.append((f"{side}_safety", Implies(o, disj(r, q))))
        if not weak:
            parts.append((f"{side}_justice", disj(neg(o), r)))
        return parts

    def _histories_of(self, shifts: list[tuple[Formula, int]]) -> tuple[Parts, list[Formula]]:
        """Each (formula, depth) of `shifts` shifted `depth - 1` steps later, the history
        variables shared, and their definitions."""
        made: dict[tuple[str, int], Var] = {}

        def hist(name: str, j: int) -> Var:
            if (name, j) not in self.histories:
                self.histories[name, j] = self._fresh(f"{name}@prev{j}")
            made[name, j] = self.histories[name, j]
            return made[name, j]

        shifted = [_shift(f, depth, 0, hist) for f, depth in shifts]
        return self._chains(made, hist), shifted

    def eventually(self, p: Formula, side: str) -> Parts:
        """``F p``: d is "p has held"."""
        d = self._fresh(f"reached@{self._number()}")
        return [("sys_init", Iff(d, p)),
                ("sys_safety", Iff(Next(d), disj(d, _next(p)))),
                (f"{side}_justice", d)]

    def until(self, p: Formula, q: Formula, side: str, weak: bool = False) -> Parts:
        """``p U q`` (or ``p W q`` when `weak`): d is "q has held"; p until then."""
        d = self._fresh(f"reached@{self._number()}")
        parts = [("sys_init", Iff(d, q)),
                 ("sys_safety", Iff(Next(d), disj(d, _next(q)))),
                 (f"{side}_safety", disj(d, p))]
        if not weak:
            parts.append((f"{side}_justice", d))
        return parts

    def violation(self, initial: Formula, safety: Formula, side: str) -> Parts:
        """v: "the initial condition `initial` or the safety `safety` (X-depth <= 1) has
        failed": sys_init ``v <-> !initial``; sys_safety ``X v <-> v || !safety``;
        S_justice ``!v``, which holds infinitely often iff ``initial && G safety`` (also
        for `initial` false: a justice ``false`` would read back from TLSF as ``false``)."""
        v = self._fresh(f"violated@{self._number()}")
        if initial == TRUE:
            start = neg(v)
        elif initial == FALSE:
            start = v
        else:
            start = Iff(v, neg(initial))
        return [("sys_init", start), ("sys_safety", Iff(Next(v), disj(v, neg(safety)))),
                (f"{side}_justice", neg(v))]

    # --- delays (X nested k levels deep) ---
    def delayed_safety(self, body: Formula, depth: int, side: str) -> Parts:
        """``G body`` with X-depth `depth` > 1."""
        self._number()  # every rewritten formula takes a number (later names follow)
        parts, shifted = self._histories(body, depth)
        ages, age_parts = self._ages(depth - 1)
        return parts + age_parts + [(f"{side}_safety", Implies(ages[-1], shifted))]

    def delayed_justice(self, body: Formula, depth: int, side: str) -> Parts:
        """``G F body`` with X-depth `depth` > 1."""
        self._number()  # every rewritten formula takes a number (later names follow)
        parts, shifted = self._histories(body, depth)
        return parts + [(f"{side}_justice", shifted)]

    def delayed_initial(self, formula: Formula, depth: int, side: str) -> Parts:
        """A formula without G/F whose X-depth `depth` >= 1: it holds at step 0."""
        self._number()  # every rewritten formula takes a number (later names follow)
        parts, shifted = self._histories(formula, depth)
        ages, age_parts = self._ages(depth)
        at = neg(ages[0]) if depth == 1 else conj(ages[depth - 2], neg(ages[depth - 1]))
        return parts + age_parts + [(f"{side}_safety", Implies(at, shifted))]

    def _ages(self, count: int) -> tuple[list[Var], Parts]:
        """Age bits a_1..a_count (a_i holds from step i on, shared by every formula) and
        their conjuncts."""
        while len(self.age_bits) < count:
            self.age_bits.append(self._fresh(f"age@{len(self.age_bits) + 1}"))
        ages = self.age_bits[:count]
        parts = [("sys_init", neg(a)) for a in ages]
        parts.append(("sys_safety", Next(ages[0])))
        parts += [("sys_safety", Iff(Next(a), prev)) for prev, a in zip(ages, ages[1:])]
        return ages, parts

    def _histories(self, formula: Formula, depth: int) -> tuple[Parts, Formula]:
        """`formula` shifted `depth - 1` steps later, and the conjuncts of the history
        variables it reads (every step of each chain, so each is defined)."""
        parts, (shifted,) = self._histories_of([(formula, depth)])
        return parts, shifted

    def _chains(self, made: dict[tuple[str, int], Var], hist: History) -> Parts:
        """The definitions of the history variables `made` ({(name, j): var})."""
        parts: Parts = []
        for name in sorted({name for name, _ in made}):
            longest = max(j for v, j in made if v == name)
            chain = [hist(name, j) for j in range(1, longest + 1)]
            for j, h in enumerate(chain):
                parts.append(("sys_safety", Iff(Next(h), Var(name) if j == 0 else chain[j - 1])))
        return parts


def _map_children(f: Formula, fn: Callable[[Formula], Formula]) -> Formula:
    """A node like `f` with `fn` applied to its children (Boolean connectives only)."""
    if isinstance(f, (And, Or)):
        return type(f)([fn(c) for c in f.args])
    if isinstance(f, Not):
        return Not(fn(f.arg))
    return type(f)(fn(f.left), fn(f.right))  # type: ignore[attr-defined]  # a binary connective


def _shift(f: Formula, depth: int, d: int, hist: History) -> Formula:
    """`f` with each variable at X-depth d read `depth - 1` steps later (see module doc)."""
    if isinstance(f, Var):
        j = depth - 1 - d
        if j > 0:
            return hist(f.name, j)
        return f if j == 0 else Next(f)
    if isinstance(f, Next):
        return _shift(f.arg, depth, d + 1, hist)
    if not f.children:
        return f
    return _map_children(f, lambda c: _shift(c, depth, d, hist))


def _next(f: Formula) -> Formula:
    """``X f`` with X pushed onto the variables (f has no X)."""
    if isinstance(f, Var):
        return Next(f)
    if not f.children:
        return f
    return _map_children(f, _next)
