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

from dataclasses import dataclass

from ..errors import Source, SpecError, SpecErrors
from ..game import Conjunct, Game
from ..logic.formula import (
    And,
    Finally,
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
    is_temporal,
    neg,
    next_depth,
    to_text,
    variables,
)
from . import ownership
from .rewrite import Rewriter


@dataclass
class Item:
    """A user's assumption or guarantee: its formula, where it is, its source text."""

    formula: object
    span: object = None
    text: str = ""


def sort_into_game(name, inputs, outputs, assumptions, guarantees, *, source, defines=None,
                   int_vars=None, visible_inputs=None, visible_outputs=None,
                   check_ownership=True):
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

    def __init__(self, game, source, check_ownership):
        self.game = game
        self.source = source
        self.check_ownership = check_ownership
        self.errors = []
        names = set(game.inputs) | set(game.outputs) | set(game.defines)
        self.declared = names
        self.owner = ownership.Owners(game)
        self.rewriter = Rewriter(names)

    def error(self, span, message):
        line = self.source.line(span.line) if (self.source and span is not None) else None
        self.errors.append(SpecError(message, span, line))

    def add(self, item, side):
        undeclared = _names(item.formula) - self.declared
        if undeclared:
            self.error(item.span, "undeclared proposition" + ("s " if len(undeclared) > 1 else " ")
                       + ", ".join(f"`{n}`" for n in sorted(undeclared))
                       + f" in {self.game.name}; declared: "
                       + ", ".join(self.game.inputs + self.game.outputs + list(self.game.defines)))
            return
        for f in _split(item.formula):
            span = f.span if f.span is not None else item.span
            text = self._text(f, item)
            origin = "spec"
            at = _At(side, span, text, origin)
            self._classify(f, at)

    def _text(self, f, item):
        if f is item.formula:
            return item.text or to_text(f)
        if self.source is not None and f.span is not None:
            text = self.source.text_at(f.span)
            if text:
                return text
        return to_text(f)

    # --- classification ---
    def _classify(self, f, at):
        f = _normalize(f)
        if not is_temporal(f):
            return self._initial(f, at)
        if isinstance(f, Globally):
            return self._globally(f, at)
        if isinstance(f, Finally):
            return self._finally(f, at)
        if isinstance(f, (Until, WeakUntil, Release)):
            return self._until(f, at)
        self.error(at.span, _reason(f))

    def _initial(self, f, at):
        if not self._owned(f, at, "init"):
            return
        depth = next_depth(f)
        if depth == 0:
            self._put(f"{at.side}_init", f, at)
        else:
            self._rewritten(self.rewriter.delayed_initial(f, depth, at.side), at)

    def _globally(self, f, at):
        body = f.arg
        if not is_temporal(body):
            depth = next_depth(body)
            if not self._owned(body, at, "safety" if depth <= 1 else "delayed"):
                return
            if depth <= 1:
                self._put(f"{at.side}_safety", body, at)
            else:
                self._rewritten(self.rewriter.delayed_safety(body, depth, at.side), at)
            return
        if isinstance(body, Finally) and not is_temporal(body.arg):
            if not self._owned(body.arg, at, "justice"):
                return
            depth = next_depth(body.arg)
            if depth <= 1:
                self._put(f"{at.side}_justice", body.arg, at)
            else:
                self._rewritten(self.rewriter.delayed_justice(body.arg, depth, at.side), at)
            return
        response = _response(body)
        if response is not None:
            p, q = response
            if next_depth(p) or next_depth(q):
                self.error(at.span, "G(p -> F q) is rewritten to GR(1) only when p and q "
                           "have no X")
            elif self._owned(conj(p, q), at, "liveness"):
                self._rewritten(self.rewriter.response(p, q, at.side), at)
            return
        if isinstance(body, And):
            for arg in body.args:
                self._classify(Globally(arg, span=f.span), at)
            return
        self.error(at.span, _reason(f))

    def _finally(self, f, at):
        body = f.arg
        if is_temporal(body):
            self.error(at.span, _reason(f))
        elif next_depth(body):
            self.error(at.span, "F p is rewritten to GR(1) only when p has no X")
        elif self._owned(body, at, "liveness"):
            self._rewritten(self.rewriter.eventually(body, at.side), at)

    def _until(self, f, at):
        p, q = f.left, f.right
        if isinstance(f, Release):          # p R q  ==  q W (p && q)
            p, q = q, conj(p, q)
        if is_temporal(p) or is_temporal(q):
            self.error(at.span, f"{_op(f)} is rewritten to GR(1) only with propositional "
                       "arguments")
        elif next_depth(p) or next_depth(q):
            self.error(at.span, f"{_op(f)} is rewritten to GR(1) only when its arguments "
                       "have no X")
        elif self._owned(conj(p, q), at, "liveness"):
            weak = not isinstance(f, Until)
            self._rewritten(self.rewriter.until(p, q, at.side, weak=weak), at)

    # --- output ---
    def _owned(self, f, at, kind):
        """Check who may mention what in `f`; report and return False on a violation."""
        message = self.owner.problem(f, at.side, kind, self.check_ownership)
        if message:
            self.error(at.span, message)
            return False
        return True

    def _put(self, part, formula, at, origin=None):
        getattr(self.game, part).append(Conjunct(formula, at.span, at.text, origin or at.origin))

    def _rewritten(self, parts, at):
        origin = "rewrite" if at.side == "sys" else "rewrite-assumption"
        for part, formula in parts:
            if part == "env_safety":
                message = self.owner.problem(formula, "env", "safety", False)
                if message:
                    self.error(at.span, message)
                    return
        for part, formula in parts:
            self._put(part, formula, at, origin)

    def finish(self):
        game = self.game
        for name in self.rewriter.auxiliary:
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
    span: object
    text: str
    origin: str


def _names(f):
    now, nxt = variables(f)
    return now | nxt


def _split(f):
    """The top-level conjuncts of `f` (nested conjunctions flattened)."""
    if isinstance(f, And):
        return [c for a in f.args for c in _split(a)]
    return [f]


def _normalize(f):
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
            f = Globally(_normalize(f.arg), span=f.span)
        else:
            return f


def _response(body):
    """(p, q) when `body` is ``p -> F q`` with propositional p and q, else None."""
    if isinstance(body, Implies) and isinstance(body.right, Finally):
        p, q = body.left, body.right.arg
        if not is_temporal(p) and not is_temporal(q):
            return p, q
    return None


def _op(f):
    return {Until: "p U q", WeakUntil: "p W q", Release: "p R q"}[type(f)]


def _reason(f):
    """Why `f` (already normalised) is not GR(1) and no rewrite applies."""
    if isinstance(f, Globally):
        body = f.arg
        if isinstance(body, Finally) and isinstance(_normalize(body.arg), Globally):
            return "G F G p is not GR(1): only G F p with propositional p is a goal"
        if isinstance(body, Finally):
            return ("G F p is GR(1) only with propositional p; here p has temporal "
                    "operators")
        if any(isinstance(n, (Until, WeakUntil, Release)) for n in _nodes(body)):
            return ("U, W and R under G are not GR(1); only a top-level p U q or p W q "
                    "is rewritten")
        if any(isinstance(n, Finally) for n in _nodes(body)):
            return ("F under G is GR(1) only as G F p or G(p -> F q) with propositional "
                    "p and q")
        return "G of a formula with G inside is GR(1) only when it is a conjunction of such"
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
                "GR(1); put it under G, e.g. G(a -> X b)")
    if isinstance(f, Not):
        return "a negated temporal formula other than !G p or !F p is not GR(1)"
    if isinstance(f, Next):
        return "X before a temporal operator is not GR(1); write G, F, U or W outermost"
    return "not a GR(1) formula"


def _nodes(f):
    stack = [f]
    while stack:
        n = stack.pop()
        yield n
        stack.extend(n.children)


