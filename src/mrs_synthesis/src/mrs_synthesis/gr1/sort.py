"""Sorting assumptions and guarantees into the six parts of a GR(1) game.

The game is that of Bloem, Jobstmann, Piterman, Pnueli, Sa'ar, "Synthesis of Reactive(1)
designs", JCSS 78(3), 2012, as slugs reads it (`game.py`). A formula is split at its
top-level conjunctions; each conjunct is then

- without temporal operators and X: an initial condition;
- ``G f`` with f propositional and X-depth <= 1: a safety conjunct;
- ``G F f`` with f propositional and X-depth <= 1: a justice condition;
- one of the shapes of `rewrite` (a monitor or delay makes it GR(1));
- anything else: a `SpecError` at the formula, saying why.

Negations are pushed through G and F first (``!G p`` is ``F !p``), ``G G`` and ``F F``
collapse, and ``G(a && b)`` that is not GR(1) as a whole is sorted as ``G a`` and ``G b``.
Independent of the .mrs language: the TLSF front end calls `sort_into_game` too.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..errors import Source, SpecError, SpecErrors
from ..game import Conjunct, Game
from ..logic.formula import (
    TRUE,
    And,
    Finally,
    Formula,
    Globally,
    Implies,
    Next,
    Release,
    Until,
    WeakUntil,
    conj,
    disj,
    is_temporal,
    next_depth,
    to_text,
    variables,
)
from . import ownership, shapes
from .rewrite import Rewriter

if TYPE_CHECKING:
    from ..errors import SourceSpan
    from ..game import IntVar
    from .rewrite import Parts


@dataclass
class Item:
    """A user's assumption or guarantee: its formula, where it is, its source text."""

    formula: Formula
    span: SourceSpan | None = None
    text: str = ""


def sort_into_game(name: str, inputs: Iterable[str], outputs: Iterable[str], assumptions: Iterable[Item],
                   guarantees: Iterable[Item], *, source: Source | str | None,
                   defines: Mapping[str, Formula] | None = None, int_vars: Iterable[IntVar] | None = None,
                   visible_inputs: list[str] | None = None, visible_outputs: list[str] | None = None,
                   check_ownership: bool = True) -> Game:
    """The GR(1) `Game` of robot (or module) `name`.

    `inputs`/`outputs` are the Boolean variables; `assumptions`/`guarantees` lists of
    `Item`. `source` is the `errors.Source` the items come from (then errors quote their
    line and split conjuncts keep their exact text) or its path. `defines` maps derived
    proposition names to formulas over the variables (regions). With `check_ownership`,
    a guarantee that constrains only propositions the system does not control is an error
    (an assumption over next outputs or an initial assumption over outputs always is).
    Fresh variables of rewrites are appended to the outputs and listed in `auxiliary`.
    Raises `SpecErrors` with every problem found.
    """
    src = source if isinstance(source, Source) else None
    path = src.path if src is not None else (str(source) if source is not None else None)
    game = Game(name, inputs=list(inputs), outputs=list(outputs), int_vars=list(int_vars or []),
                defines=dict(defines or {}), visible_inputs=visible_inputs,
                visible_outputs=visible_outputs, source=path)
    sorter = _Sorter(game, src, check_ownership)
    for item in assumptions:
        sorter.add(item, "env")
    for item in guarantees:
        sorter.add(item, "sys")
    return sorter.finish()


class _Sorter:
    """Sorts items into `game`, collecting errors; `finish()` returns the game or raises."""

    def __init__(self, game: Game, source: Source | None, check_ownership: bool) -> None:
        self.game = game
        self.source = source
        self.check_ownership = check_ownership
        self.errors: list[SpecError] = []
        names = set(game.inputs) | set(game.outputs) | set(game.defines)
        self.declared = names
        self.owner = ownership.Owners(game)
        self.rewriter = Rewriter(names)
        self.implications: list[tuple[tuple[list[Formula], Formula], _At]] = []

    def error(self, span: SourceSpan | None, message: str) -> None:
        line = self.source.line(span.line) if (self.source and span is not None) else None
        self.errors.append(SpecError(message, span, line))

    def add(self, item: Item, side: str) -> None:
        undeclared = _names(item.formula) - self.declared
        if undeclared:
            self.error(item.span, "undeclared proposition" + ("s " if len(undeclared) > 1 else " ")
                       + ", ".join(f"`{n}`" for n in sorted(undeclared))
                       + f" in {self.game.name}; declared: "
                       + ", ".join(self.game.inputs + self.game.outputs + list(self.game.defines)))
            return
        for f in shapes.split(item.formula):
            span = f.span if f.span is not None else item.span
            text = self._text(f, item)
            origin = "spec"
            at = _At(side, span, text, origin)
            self._classify(f, at)

    def _text(self, f: Formula, item: Item) -> str:
        if f is item.formula:
            return item.text or to_text(f)
        if self.source is not None and f.span is not None:
            text = self.source.text_at(f.span)
            if text:
                return text
        return to_text(f)

    # --- classification ---
    def _classify(self, f: Formula, at: _At) -> None:
        f = shapes.normalize(f)
        if not is_temporal(f):
            return self._initial(f, at)
        if isinstance(f, Globally):
            return self._globally(f, at)
        if isinstance(f, Finally):
            return self._finally(f, at)
        if isinstance(f, (Until, WeakUntil, Release)):
            return self._until(f, at)
        implication = shapes.gf_implication(f) if at.side == "sys" else None
        if implication is not None:
            self.implications.append((implication, at))
            return None
        self.error(at.span, shapes.reason(f))

    def _initial(self, f: Formula, at: _At) -> None:
        if not self._owned(f, at, "init"):
            return
        depth = next_depth(f)
        if depth == 0:
            self._put(f"{at.side}_init", f, at)
        else:
            self._rewritten(self.rewriter.delayed_initial(f, depth, at.side), at)

    def _globally(self, f: Globally, at: _At) -> None:
        body = f.arg
        if not is_temporal(body):
            return self._safety(body, at)
        if isinstance(body, Finally) and not is_temporal(body.arg):
            if not self._owned(body.arg, at, "justice"):
                return
            depth = next_depth(body.arg)
            if depth <= 1:
                self._put(f"{at.side}_justice", body.arg, at)
            else:
                self._rewritten(self.rewriter.delayed_justice(body.arg, depth, at.side), at)
            return
        if isinstance(body, And):
            for arg in body.args:
                self._classify(Globally(arg, span=f.span), at)
            return
        found = shapes.obligations(body)
        if found is None:
            self.error(at.span, shapes.reason(f))
            return
        trigger, consequences = found
        derived = at.derived()
        for ob in consequences:
            if not isinstance(ob, shapes.Obligation):
                delay, phi = ob
                self._classify(Globally(_implies(trigger, _nexts(phi, delay)), span=f.span),
                               derived)
            elif ob.trigger == TRUE:
                self._always_until(ob, derived)
            elif not (ob.weak and ob.hold == TRUE) and self._owned(
                    conj(ob.trigger, ob.hold, ob.goal), at, "liveness"):  # type: ignore[arg-type]  # obligations() sets the trigger
                self._rewritten(self.rewriter.obligation(ob, at.side), at)

    def _safety(self, body: Formula, at: _At) -> None:
        """``G body``, body propositional; an assumption over current inputs only is
        ``body`` and ``G X body`` (docs/language.md "Rewrites to GR(1)")."""
        rest = shapes.split(body) if at.side == "env" else [body]
        if at.side == "env":
            now = [p for p in rest if not next_depth(p) and _names(p)]
            current = [p for p in now if _names(p) <= self.owner.inputs]
            outputs = sorted(set().union(*(_names(p) for p in now)) & self.owner.outputs)
            if outputs and self.check_ownership:
                self.error(at.span, f"this assumption constrains the current value of "
                           f"{self.owner.describe(outputs[0])}, which {self.game.name} chooses "
                           "after the environment's move, so it could break the assumption "
                           "itself; write G(... -> X ...) for the environment's response, "
                           "or make it a guarantee")
                return
            for p in current:
                self._put("env_init", p, at)
                self._put("env_safety", Next(p), at)
            rest = [p for p in rest if not any(p is c for c in current)]
            if not rest:
                return
        body = conj(rest)
        depth = next_depth(body)
        if not self._owned(body, at, "safety" if depth <= 1 else "delayed"):
            return
        if depth <= 1:
            self._put(f"{at.side}_safety", body, at)
        else:
            self._rewritten(self.rewriter.delayed_safety(body, depth, at.side), at)

    def _always_until(self, ob: shapes.Obligation, at: _At) -> None:
        """``G X^j (q U r)`` is ``G X^j (q || r)`` and ``G F X^j r``; W without the F."""
        if ob.hold != TRUE:
            self._classify(Globally(_nexts(disj(ob.hold, ob.goal), ob.delay), span=at.span), at)
        if not ob.weak:
            self._classify(Globally(Finally(_nexts(ob.goal, ob.delay))), at)

    def _finally(self, f: Finally, at: _At) -> None:
        body = f.arg
        if is_temporal(body):
            self.error(at.span, shapes.reason(f))
        elif next_depth(body) > 1:
            self.error(at.span, "F p is rewritten to GR(1) only when p is at most one X deep")
        elif self._owned(body, at, "liveness"):
            if next_depth(body):
                ob = shapes.Obligation(None, 0, TRUE, body, False)
                self._rewritten(self.rewriter.obligation(ob, at.side), at)
            else:
                self._rewritten(self.rewriter.eventually(body, at.side), at)

    def _until(self, f: Until | WeakUntil | Release, at: _At) -> None:
        p, q = f.left, f.right
        if isinstance(f, Release):          # p R q  ==  q W (p && q)
            p, q = q, conj(p, q)
        if is_temporal(p) or is_temporal(q):
            self.error(at.span, f"{_op(f)} is rewritten to GR(1) only with propositional "
                       "arguments")
        elif max(next_depth(p), next_depth(q)) > 1:
            self.error(at.span, f"{_op(f)} is rewritten to GR(1) only when its arguments "
                       "are at most one X deep")
        elif self._owned(conj(p, q), at, "liveness"):
            weak = not isinstance(f, Until)
            if next_depth(p) or next_depth(q):
                ob = shapes.Obligation(None, 0, p, q, weak)
                self._rewritten(self.rewriter.obligation(ob, at.side), at)
            else:
                self._rewritten(self.rewriter.until(p, q, at.side, weak=weak), at)

    # --- the guarantee (G F a && ..) -> c ---
    def _implications(self) -> None:
        """Sort the guarantees ``(G F a && ..) -> c``: GR(1) when there is one and it is the
        only liveness of the guarantees (its goals a become environment justice)."""
        if not self.implications:
            return
        (goals, consequent), at = self.implications[0]
        for _, other in self.implications[1:]:
            self.error(other.span, "only one guarantee (G F a && ..) -> (..) is GR(1) (its "
                       f"antecedent becomes environment justice); another is at {_where(at)}")
        if self.game.sys_justice:
            first = self.game.sys_justice[0]
            self.error(at.span, "a guarantee (G F a && ..) -> (..) is GR(1) only when it is the "
                       f"only liveness of the guarantees; `{first.text}` at {first.where()} "
                       "is another")
            return
        env = _At("env", at.span, at.text, "rewrite")
        for goal in goals:
            self._classify(Globally(Finally(goal)), env)
        initial: list[Formula] = []
        safety: list[Formula] = []
        sys = _At("sys", at.span, at.text, "rewrite")
        for c in shapes.split(shapes.normalize(consequent)):
            c = shapes.normalize(c)
            if isinstance(c, Globally) and isinstance(c.arg, Finally):
                self._classify(c, sys)
            elif not is_temporal(c) and not next_depth(c):
                initial.append(c)
            elif isinstance(c, Globally) and not is_temporal(c.arg) and next_depth(c.arg) <= 1:
                safety.append(c.arg)
            else:
                self.error(at.span, "in a guarantee (G F a && ..) -> c, c is a conjunction of "
                           f"G F b, G s and propositional s; `{to_text(c)}` is not")
                return
        if initial or safety:
            self._rewritten(self.rewriter.violation(conj(initial), conj(safety), "sys"), sys)

    # --- output ---
    def _owned(self, f: Formula, at: _At, kind: str) -> bool:
        """Check who may mention what in `f`; report and return False on a violation."""
        message = self.owner.problem(f, at.side, kind, self.check_ownership)
        if message:
            self.error(at.span, message)
            return False
        return True

    def _put(self, part: str, formula: Formula, at: _At, origin: str | None = None) -> None:
        getattr(self.game, part).append(Conjunct(formula, at.span, at.text, origin or at.origin))

    def _rewritten(self, parts: Parts, at: _At) -> None:
        origin = at.origin if at.origin != "spec" else at.derived().origin
        for part, formula in parts:
            if part == "env_safety":
                message = self.owner.problem(formula, "env", "safety", False)
                if message:
                    self.error(at.span, message)
                    return
        for part, formula in parts:
            self._put(part, formula, at, origin)

    def finish(self) -> Game:
        self._implications()
        game = self.game
        for name in self.rewriter.ordered_auxiliary():
            game.outputs.append(name)
            game.auxiliary.append(name)
        if self.errors:
            raise SpecErrors(self.errors)
        problems = game.check_scopes()
        if problems:
            c, part, message = problems[0]
            raise AssertionError(f"sorting left {part} conjunct {to_text(c.formula)} "
                                 f"at {c.where()} out of scope: {message}")
        return game


@dataclass
class _At:
    """Where a conjunct came from: the side (env/sys), span, text and origin."""

    side: str
    span: SourceSpan | None
    text: str
    origin: str

    def derived(self) -> _At:
        """The same place, for the parts a rewrite derives from it."""
        return _At(self.side, self.span, self.text,
                   "rewrite" if self.side == "sys" else "rewrite-assumption")


def _names(f: Formula) -> set[str]:
    now, nxt = variables(f)
    return now | nxt


def _implies(p: Formula, q: Formula) -> Formula:
    return q if p == TRUE else Implies(p, q)


def _nexts(f: Formula, k: int) -> Formula:
    for _ in range(k):
        f = Next(f)
    return f


def _where(at: _At) -> str:
    return f"line {at.span.line}" if at.span is not None else f"`{at.text}`"


def _op(f: Until | WeakUntil | Release) -> str:
    return {Until: "p U q", WeakUntil: "p W q", Release: "p R q"}[type(f)]
