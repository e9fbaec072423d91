"""The symbolic encoding of a `Game`: its six parts as BDDs over current and next variables.

Variable order: every Boolean variable ``v`` of the game gets two BDD variables, ``v`` (its
current value) and ``v'`` (its next value), declared next to each other and coupled into a
group (`Backend.couple`) so that dynamic reordering moves them together and renaming
between the copies (`Backend.swap`) exchanges neighbouring levels. The game's variables are
declared in the order of their first use (`variable_order`): a depth-first, left-to-right
walk of the safety formulas, then justice, then initial conditions, the way circuit
tools order the inputs of a netlist (Malik, Wang, Brayton, Sangiovanni-Vincentelli,
"Logic verification using binary decision diagrams in a logic synthesis environment",
ICCAD 1988), so that variables one constraint relates are declared near each other;
the bits of each `IntVar` (a robot's region) are declared together. ``order="declared"``
declares them as the game lists them (inputs, then outputs), the order of earlier
versions. Dynamic reordering (group sifting) is on while the formulas are built and
during solving, and the finished parts get one explicit sifting pass (see `encode`).

Justice: an empty list of justice conditions counts as one condition ``TRUE`` (slugs'
convention), so `env_justice` and `sys_justice` are never empty here.
"""

from __future__ import annotations

import operator
import time
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, Any

from ..logic.formula import And, Const, Iff, Implies, Next, Not, Or, Var, Xor
from . import Backend

if TYPE_CHECKING:
    from ..game import Conjunct, Game
    from ..logic.formula import Formula

# A BDD node of a `Backend`'s manager (dd.cudd.Function or dd.autoref.Function): dd has no
# type information, so a node is Any to mypy.
Bdd = Any


class SymbolicGame:
    """The BDDs of a game over one `Backend`.

    `x`/`y` are the current-state BDD variable names of inputs and outputs (the game's
    names), `xp`/`yp` the next-state ones (``v'``); `env_init` and `sys_init` are over the
    current variables; `env_safety` (rho_e) over x, y, x'; `sys_safety` (rho_s) over x, y,
    x', y'; `env_justice`/`sys_justice` lists of BDDs that may use next values.
    """

    def __init__(self, game: Game, backend: Backend) -> None:
        self.game = game
        self.backend = backend
        self.bdd = backend.bdd
        self.x = list(game.inputs)
        self.y = list(game.outputs)
        self.xp = [primed(v) for v in self.x]
        self.yp = [primed(v) for v in self.y]
        self.to_next = dict(zip(self.x + self.y, self.xp + self.yp))
        self.env_init: Bdd = None
        self.sys_init: Bdd = None
        self.env_safety: Bdd = None
        self.sys_safety: Bdd = None
        self.env_justice: list[Bdd] = []
        self.sys_justice: list[Bdd] = []
        self.stats: dict[str, float] = {}

    # --- renaming --------------------------------------------------------------------

    def prime(self, u: Bdd) -> Bdd:
        """`u` over current variables, moved to the next copies."""
        return self.backend.swap(u, self.to_next)

    def unprime(self, u: Bdd) -> Bdd:
        """`u` over next variables, moved to the current copies."""
        return self.backend.swap(u, self.to_next)

    # --- conversion ----------------------------------------------------------------------

    def formula_bdd(self, formula: Formula) -> Bdd:
        """The BDD of a formula over the game's variables (X at most once deep).

        Iterative and memoised on the node, so formula DAGs (slugsin memories) cost their
        size, not their expansion. Derived propositions of `game.defines` are expanded.
        """
        bdd = self.bdd
        memo: dict[tuple[int, bool], Bdd] = {}
        defines = self.game.defines
        stack: list[tuple[Any, bool, bool]] = [(formula, False, False)]   # Any: by type(node)
        while stack:
            node, nxt, ready = stack.pop()
            key = (id(node), nxt)
            if key in memo:
                continue
            t = type(node)
            if t is Const:
                memo[key] = bdd.true if node.value else bdd.false
                continue
            if t is Var:
                if node.name in defines:
                    sub = defines[node.name]
                    if not ready:
                        stack.append((node, nxt, True))
                        stack.append((sub, nxt, False))
                    else:
                        memo[key] = memo[(id(sub), nxt)]
                    continue
                memo[key] = bdd.var(primed(node.name) if nxt else node.name)
                continue
            if t is Next:
                if nxt:
                    raise ValueError(f"X nested twice in {formula}")
                if not ready:
                    stack.append((node, nxt, True))
                    stack.append((node.arg, True, False))
                else:
                    memo[key] = memo[(id(node.arg), True)]
                continue
            kids = node.children
            if not ready:
                stack.append((node, nxt, True))
                stack.extend((c, nxt, False) for c in kids)
                continue
            vals = [memo[(id(c), nxt)] for c in kids]
            memo[key] = _combine(t, vals, bdd)
        return memo[(id(formula), False)]

    def conjunction(self, conjuncts: Iterable[Conjunct]) -> Bdd:
        """The BDD of the conjunction of a list of `Conjunct` (balanced)."""
        return balanced_and([self.formula_bdd(c.formula) for c in conjuncts], self.bdd.true)

    def sizes(self) -> dict[str, int]:
        """Node counts of the parts (for statistics)."""
        count = self.backend.node_count
        return {"env_init": count([self.env_init]), "sys_init": count([self.sys_init]),
                "env_safety": count([self.env_safety]), "sys_safety": count([self.sys_safety]),
                "env_justice": count(self.env_justice), "sys_justice": count(self.sys_justice)}


def primed(name: str) -> str:
    """The BDD name of the next copy of variable `name`."""
    return name + "'"


def _combine(t: type[Formula], vals: list[Bdd], bdd: Any) -> Bdd:
    if t is Not:
        return ~vals[0]
    if t is And:
        return balanced_and(vals, bdd.true)
    if t is Or:
        return balanced_or(vals, bdd.false)
    if t is Implies:
        return ~vals[0] | vals[1]
    if t is Iff:
        return bdd.apply("<=>", vals[0], vals[1])
    if t is Xor:
        return bdd.apply("xor", vals[0], vals[1])
    raise ValueError(f"temporal operator {t.__name__} cannot be encoded as a BDD")


def _balanced(vals: Iterable[Bdd], op: Callable[[Bdd, Bdd], Bdd], unit: Bdd) -> Bdd:
    """`vals` combined pairwise with `op` (smaller intermediates); `unit` when empty."""
    if not vals:
        return unit
    vals = list(vals)
    while len(vals) > 1:
        vals = [op(vals[i], vals[i + 1]) if i + 1 < len(vals) else vals[i] for i in range(0, len(vals), 2)]
    return vals[0]


def balanced_and(vals: Iterable[Bdd], true: Bdd) -> Bdd:
    """The conjunction of the BDDs `vals`, combined pairwise (smaller intermediates)."""
    return _balanced(vals, operator.and_, true)


def balanced_or(vals: Iterable[Bdd], false: Bdd) -> Bdd:
    """The disjunction of the BDDs `vals`, combined pairwise."""
    return _balanced(vals, operator.or_, false)


def fastslow_safety(sg: SymbolicGame, slow: Sequence[str]) -> Bdd:
    """The intermediate-state condition of slugs' ``--IROSfastslow`` (IROS 2012 semantics).

    Fast outputs take their new values at once, slow ones (`slow`, names of outputs) only
    when their motion completes, so between a state and its successor the robot passes
    through the state with the new inputs and fast outputs and the old slow outputs. That
    state must be *safe*: one from which some transition satisfies rho_s, and one that some
    transition satisfying rho_s reaches. Returned over x, y, x', y' (slow outputs read at
    their current value); slugs conjoins it to rho_s (`extensionIROSfastslow.hpp`,
    ``newSafetySys``), and so does `encode`.
    """
    backend = sg.backend
    rho = sg.sys_safety
    has_successor = backend.exist(sg.xp + sg.yp, rho)                       # over x, y
    reached = sg.unprime(backend.exist(sg.x + sg.y, rho))                   # over x, y
    safe_next = sg.prime(has_successor & reached)                           # over x', y'
    return backend.swap(safe_next, {primed(v): v for v in slow})            # slow: y, not y'


ORDERS = ("first_use", "declared")      # the `variable_order` heuristics; the first is the default
_ORDER_PARTS = ("env_safety", "sys_safety", "env_justice", "sys_justice", "env_init", "sys_init")


def variable_order(game: Game, order: str = "first_use") -> list[str]:
    """The game's Boolean variables in the order to declare them, each IntVar's bits together.

    ``"first_use"``: as a depth-first, left-to-right walk of the parts (safety first, then
    justice, then initial conditions; derived propositions expanded where used) meets them,
    then the unused ones in declaration order. ``"declared"``: inputs, then outputs, as the
    game lists them. Measured on the 46 games of ../shared/bench/gr1 that slugs decides in
    over 0.2 s (docs/synthesis.md, "Variable order"), first use takes 0.71 of the declared
    order's time to encode and solve (geometric mean), the factory games 2-4x less, and is
    slower by more than 10 % on 7 games (jcss12_3 2.2x).
    """
    if order not in ORDERS:
        raise ValueError(f"unknown variable order {order!r}; one of {', '.join(ORDERS)}")
    bit_group: dict[str, list[str]] = {}
    for v in game.int_vars:
        for b in v.bits:
            bit_group[b] = v.bits
    result: list[str] = []
    seen: set[str] = set()

    def add(name: str) -> None:
        for b in bit_group.get(name, [name]):
            if b not in seen:
                seen.add(b)
                result.append(b)

    if order == "first_use":
        names = set(game.inputs) | set(game.outputs)
        defines = game.defines
        visited: set[int] = set()
        for part in _ORDER_PARTS:
            for conjunct in getattr(game, part):
                stack: list[Formula] = [conjunct.formula]
                while stack:
                    f = stack.pop()
                    if id(f) in visited:
                        continue
                    visited.add(id(f))
                    if type(f) is Var:
                        if f.name in defines:
                            stack.append(defines[f.name])
                        elif f.name in names:
                            add(f.name)
                        continue
                    stack.extend(reversed(f.children))
    for name in list(game.inputs) + list(game.outputs):
        add(name)
    return result


def encode(game: Game, backend: str | Backend | None = None, reordering: bool = True,
           order: str = "first_use") -> SymbolicGame:
    """The `SymbolicGame` of `game` on a new manager of `backend` (a name or a `Backend`).

    `reordering`: dynamic reordering (CUDD group sifting) while building the BDDs, one
    explicit sifting of the finished parts, and automatic reordering left on for the
    solver. Measured on ../shared/bench/gr1: off, the moving-obstacle, JCSS AMBA and
    Cinderella games run 10x slower; the explicit pass makes the factory games 3-10x faster.
    `order`: the initial variable order, one of `ORDERS` (see `variable_order`).
    """
    t0 = time.perf_counter()
    if not isinstance(backend, Backend):
        backend = Backend(backend, reordering=reordering)
    sg = SymbolicGame(game, backend)
    bdd = backend.bdd
    names = variable_order(game, order)
    for name in names:
        bdd.declare(name, primed(name))
    backend.couple(names)
    sg.env_init = sg.conjunction(game.env_init)
    sg.sys_init = sg.conjunction(game.sys_init)
    sg.env_safety = sg.conjunction(game.env_safety)
    sg.sys_safety = sg.conjunction(game.sys_safety)
    if game.slow_outputs:
        sg.sys_safety &= fastslow_safety(sg, game.slow_outputs)
    sg.env_justice = [sg.formula_bdd(c.formula) for c in game.env_justice] or [bdd.true]
    sg.sys_justice = [sg.formula_bdd(c.formula) for c in game.sys_justice] or [bdd.true]
    if reordering:
        backend.reorder()       # one sifting pass on the finished parts; automatic afterwards
    sg.stats["encode_s"] = time.perf_counter() - t0
    return sg
