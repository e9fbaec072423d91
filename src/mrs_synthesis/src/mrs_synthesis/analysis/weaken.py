"""Weakened safety assumptions: a weakest new safety assumption (over the robot's inputs,
printed as .mrs text) that makes an unrealizable robot realizable.

The anchor is slugs' ``--computeWeakenedSafetyAssumptions`` (Ehlers and Raman, "Low-effort
specification debugging and analysis", SYNT 2014), which weakens the safety assumptions
of a realizable specification as far as it stays realizable: it quantifies variables away,
splits the result into a CNF and drops clauses. Here an unrealizable robot first needs a
*stronger* environment, found as counter-strategy guided refinement does (Alur, Moarref,
Topcu, "Counter-strategy guided refinement of GR(1) temporal logic specifications",
FMCAD 2013), and then the same generalization makes that assumption as weak as it can be:

1. *Safety*: from a state with a run that keeps both safeties for ever (`fair_states`
   without goals), forbid the environment's moves to states without one: no strategy
   can keep the guarantees from there unless the environment breaks its assumptions.
2. *Justice*: while the game is lost, forbid the environment's blocking moves, where it
   has another legal move: the moves of its counter-strategy (`counterrun.CounterStrategy`,
   Könighofer, Hofferek, Bloem, FMCAD 2009) after which every robot move stays in its
   region Y of goal j of the first rank (where it keeps the robot from j for ever)
   without meeting j. When only the start is lost, an initial
   assumption (the inputs from which the robot wins) is tried first.
3. *Generalize*, keeping each change only if the game stays realizable *and* the
   environment can still keep every assumption, the new one included, from every
   initial state from which it could before (`separation.forcing_region`), so that the
   robot cannot win by making the environment break the new assumption: first the
   strongest part that reads no output (``forall y``), so that the assumption speaks of
   the robot's inputs only; then quantify variables away (every output at once, where
   the first step failed; then each output, current inputs, next inputs),
   split into prime clauses (whose conjunction is the assumption), drop clauses (longest
   first), and add literals over inputs to clauses.

The result is checked and locally weakest: no variable can be quantified away, no clause
dropped and no literal over an input added without losing realizability or
well-separation (within `MAX_CHECKS` checks and `MAX_SECONDS` of them; a cut search says
so). It need not be the unique weakest: there may be incomparable ones.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..counterrun import CounterStrategy
from ..logic.formula import Globally, Implies, Next, Var, conj, disj, neg, to_text, variables
from ..solver import solve
from .common import fair_states, gr1_initial

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd, SymbolicGame
    from ..game import Conjunct, Game
    from ..logic.formula import Formula
    from ..solver import Solution
    from .common import Encoded

Cube = dict[str, bool]       # a partial valuation of BDD variables

# Each check solves the game and its forcing game once; the search stops after this many
# checks or seconds (then the result says that it was cut).
MAX_CHECKS = 160
MAX_SECONDS = 20.0
# An assumption with more prime clauses than this is not printed (it would not help a user).
MAX_CLAUSES = 24
# Rounds of forbidding the environment's blocking moves.
MAX_ROUNDS = 24


@dataclass
class Weakening:
    """The outcome of `weaken`: `clauses` (falsifying cubes {BDD variable: value} of the
    new safety assumption's clauses), `initial` (the same for a new initial assumption),
    `text` (each clause as a .mrs formula), `reason` (why none was found), `checks`, `cut`."""

    robot: str
    found: bool = False
    text: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    reason: str = ""
    clauses: list[Cube] = field(default_factory=list)
    initial: list[Cube] = field(default_factory=list)
    checks: int = 0
    cut: bool = False
    too_large: bool = False
    stats: dict[str, Any] = field(default_factory=dict)

    def lines(self) -> list[str]:
        if not self.found:
            return [f"weakened safety assumptions: none found: {self.reason}"]
        if self.too_large:
            return [f"weakened safety assumptions: one exists ({self.robot} realizable with it and "
                    f"cannot win by breaking it), but it has more than {MAX_CLAUSES} clauses, so it "
                    "is not printed"]
        if not self.text:
            return [f"weakened safety assumptions: {self.robot} is realizable without a change"]
        weakest = (f"the search for weaker ones was cut after {self.checks} checks" if self.cut
                   else "locally weakest: no clause can be dropped and no literal added")
        lines = [f"weakened safety assumptions: adding these to the asm section makes {self.robot} "
                 f"realizable, and {self.robot} cannot win by making its environment break them "
                 f"({weakest}):"]
        lines += [f"    {t};" for t in self.text]
        lines += [f"  {n}" for n in self.notes]
        return lines


class _Checker:
    """Realizable and well-separated at the start, for a candidate (safety, initial)."""

    def __init__(self, enc: Encoded, init: str) -> None:
        from .separation import forcing_region
        self.enc, self.init = enc, init
        self.keepable = gr1_initial(enc.sg) & ~forcing_region(enc).winning
        self.checks = 0
        self.cut = False
        self.deadline = time.perf_counter() + MAX_SECONDS

    def ok(self, safety: Bdd, initial: Bdd) -> bool:
        if self.checks >= MAX_CHECKS or time.perf_counter() > self.deadline:
            self.cut = True
            return False
        self.checks += 1
        enc, false = self.enc, self.enc.sg.bdd.false
        if gr1_initial(enc.sg) & initial == false:
            return False
        if not solve(enc.variant(env_safety=safety, env_init=initial), init=self.init,
                     early=True).realizable:
            return False
        forcing = enc.variant(env_safety=safety, env_init=initial, sys_justice=[false])
        return self.keepable & initial & solve(forcing, init="default").winning == false


def weakened_assumptions(enc: Encoded, init: str = "default") -> Weakening:
    """The `Weakening` of the unrealizable game encoded in `enc` (a `common.Encoded`)."""
    t0 = time.perf_counter()
    sg = enc.sg
    result = Weakening(enc.game.name)
    checker = _Checker(enc, init)
    base = _base(enc, init, checker)
    if isinstance(base, str):
        result.reason = base if not checker.cut else (
            f"the search was cut after {checker.checks} checks (at most {MAX_CHECKS}, "
            f"{MAX_SECONDS:g} s)")
    else:
        safety, initial = base
        safety = _abstract(enc, checker, safety, initial)
        result.found = True
        cubes = prime_clauses(sg, safety, MAX_CLAUSES)
        start = prime_clauses(sg, initial, MAX_CLAUSES) if initial != sg.bdd.true else []
        if cubes is None or start is None:
            result.too_large = True
        else:
            result.clauses = _generalize(enc, checker, cubes, initial)
            result.initial = start
            result.text, result.notes = clauses_text(enc.game, sg, result.clauses, result.initial)
    result.checks, result.cut = checker.checks, checker.cut
    result.stats["weaken_s"] = time.perf_counter() - t0
    return result


def _base(enc: Encoded, init: str, checker: _Checker) -> tuple[Bdd, Bdd] | str:
    """A sufficient (safety, initial) pair of BDDs, or the reason there is none."""
    sg, ops = enc.sg, enc.sg.backend
    true, false = sg.bdd.true, sg.bdd.false
    joint = sg.env_safety & sg.sys_safety
    keep = fair_states(sg, joint, [])
    if gr1_initial(sg) & keep == false:
        return ("no run from an initial state keeps every safety guarantee, even with the "
                "environment's help")
    safety = ~keep | ops.and_exists(sg.sys_safety, sg.prime(keep), sg.yp)
    for _ in range(MAX_ROUNDS):
        if time.perf_counter() > checker.deadline:
            checker.cut = True
            break
        solution = solve(enc.variant(env_safety=safety), init=init)
        if solution.realizable:
            return _checked(checker, safety, true)
        initial = winning_inputs(solution, init)
        if initial != false and checker.ok(safety, initial):
            return safety, initial
        forbid = _blocking(enc, safety)
        if forbid == false:
            break
        safety = safety & ~forbid
    return ("forbidding the environment's winning moves (where it has others) does not make the "
            "robot win: it loses even against an environment that lets it escape wherever it can")


def _checked(checker: _Checker, safety: Bdd, initial: Bdd) -> tuple[Bdd, Bdd] | str:
    if checker.ok(safety, initial):
        return safety, initial
    return ("the only assumptions found would let the robot win by making the environment break "
            "them (the environment could not keep every assumption from the start)")


def winning_inputs(solution: Solution, init: str) -> Bdd:
    """The initial inputs (a BDD over x) from which the robot wins the solved game."""
    sg, ops = solution.symbolic, solution.symbolic.backend
    z = solution.winning
    if init == "default":
        return ops.exist(sg.y, sg.sys_init & z)
    return ops.forall(sg.y, ~sg.sys_init | z)


def _blocking(enc: Encoded, safety: Bdd) -> Bdd:
    """The environment moves (x, y, x') to forbid: for each goal j, the moves from the
    states where the environment keeps the robot from j for ever (its counter-strategy's
    region Y_j of the first rank, where it needs no other goal's help) after which every
    robot move stays there and misses j, where the environment has another legal move."""
    sg = enc.variant(env_safety=safety)
    ops = sg.backend
    _, per_goal = CounterStrategy(sg).ranks[0]
    not_rho_s = ~sg.sys_safety
    blocking = sg.bdd.false
    for js, (y, _) in zip(sg.sys_justice, per_goal):
        blocking |= y & ops.or_forall(not_rho_s, ~js & sg.prime(y), sg.yp)
    legal = sg.env_safety
    other = ops.exist(sg.xp, legal & ~blocking)
    return blocking & legal & other


def _abstract(enc: Encoded, checker: _Checker, safety: Bdd, initial: Bdd) -> Bdd:
    """`safety` over the robot's inputs where the checks pass (its strongest part that reads
    no output, ``forall y. safety``), then with variables quantified away (weaker) where
    the checks still pass."""
    sg, ops = enc.sg, enc.sg.backend
    over_inputs = ops.forall(sg.y, safety)
    if over_inputs != safety and checker.ok(over_inputs, initial):
        safety = over_inputs
    for group in abstraction_order(enc.game, sg, sg.bdd.support(safety)):
        trial = ops.exist(group, safety)
        if trial != safety and checker.ok(trial, initial):
            safety = trial
    return safety


def abstraction_order(game: Game, sg: SymbolicGame, support: Collection[str]) -> list[list[str]]:
    """Groups of BDD variables to quantify away, in order: every output at once (an
    assumption over the robot's inputs), then the region's bits together, each action,
    each monitor variable, each current input, each next input."""
    region = game.region_var()
    bits = list(region.bits) if region is not None and region.owner == "sys" else []
    aux = [v for v in sg.y if v in game.auxiliary]
    actions = [v for v in sg.y if v not in bits and v not in aux]
    groups = [list(sg.y), bits] + [[v] for v in actions + aux + sg.x + sg.xp]
    groups = [[v for v in g if v in support] for g in groups]
    return [g for g in groups if g]


def prime_clauses(sg: SymbolicGame, u: Bdd, limit: int | None = None) -> list[Cube] | None:
    """A CNF of `u`: a list of falsifying cubes ({variable: value}); clause k is the
    negation of cube k, and the clauses' conjunction is `u`. Each cube is a prime implicant
    of ~u (no literal can be dropped), found by expanding a minterm of what is left. None
    when there would be more than `limit` clauses."""
    bdd = sg.bdd
    care = sorted(bdd.support(u), key=_var_order(sg))
    cubes: list[Cube] = []
    rest = ~u
    while rest != bdd.false:
        if limit is not None and len(cubes) >= limit:
            return None
        cube = bdd.pick(rest, care_vars=care)
        for v in care:
            trial = {k: b for k, b in cube.items() if k != v}
            if bdd.cube(trial) & u == bdd.false:
                cube = trial
        cubes.append(cube)
        rest &= ~bdd.cube(cube)
    return cubes


def _var_order(sg: SymbolicGame) -> Callable[[str], int]:
    order = {v: k for k, v in enumerate(sg.x + sg.y + sg.xp + sg.yp)}
    return lambda v: order.get(v, len(order))


def _cnf(sg: SymbolicGame, cubes: list[Cube]) -> Bdd:
    u = sg.bdd.true
    for cube in cubes:
        u &= ~sg.bdd.cube(cube)
    return u


def _generalize(enc: Encoded, checker: _Checker, cubes: list[Cube], initial: Bdd) -> list[Cube]:
    """Drop clauses (longest first), then add literals to clauses (inputs first), each
    change kept when the checks pass; returns the cubes."""
    sg = enc.sg
    for cube in sorted(cubes, key=len, reverse=True):
        trial = [c for c in cubes if c is not cube]
        if checker.ok(_cnf(sg, trial), initial):
            cubes = trial
    candidates = sg.x + sg.xp      # literals over the robot's inputs only
    for k in range(len(cubes)):
        for v in candidates:
            for value in (True, False):
                if v in cubes[k]:
                    break
                trial = list(cubes)
                trial[k] = {**cubes[k], v: value}
                if checker.ok(_cnf(sg, trial), initial):
                    cubes = trial
    return cubes


# --- .mrs text ---------------------------------------------------------------------------------

def clauses_text(game: Game, sg: SymbolicGame, cubes: list[Cube],
                 initial: list[Cube]) -> tuple[list[str], list[str]]:
    """(the .mrs formulas of the clauses and the initial clauses, notes on the monitor
    variables they mention)."""
    nexts = {p: v for v, p in sg.to_next.items()}
    texts: list[str] = []
    used: set[str] = set()
    for cube in cubes:
        now = {v: b for v, b in cube.items() if v not in nexts}
        later = {nexts[v]: b for v, b in cube.items() if v in nexts}
        before = _literals(game, now)
        if before is None:
            continue            # a region code no state has: the clause always holds
        after = [Next(neg(Var(v)) if b else Var(v)) for v, b in later.items()]
        used |= set(cube)
        if not after:
            texts.append(to_text(Globally(disj([neg(x) for x in before]))))
        elif not before:
            texts.append(to_text(Globally(disj(after))))
        else:
            texts.append(to_text(Globally(Implies(conj(before), disj(after)))))
    for cube in initial:
        lits = _literals(game, cube)
        if lits is not None:
            used |= set(cube)
            texts.append(to_text(disj([neg(x) for x in lits])))
    return texts, _monitor_notes(game, used | {nexts.get(v, v) for v in used})


def _literals(game: Game, values: Mapping[str, bool]) -> list[Formula] | None:
    """The literals of a partial valuation of current variables, the region's bits as the
    regions they allow; None when no region is allowed."""
    region = game.region_var()
    bits = set(region.bits) if region is not None else set()
    lits: list[Formula] = [Var(v) if b else neg(Var(v)) for v, b in values.items() if v not in bits]
    fixed = {v: b for v, b in values.items() if v in bits}
    if fixed:                      # (then the game has a region)
        allowed = [name for code, name in enumerate(region.values)  # type: ignore[union-attr]
                   if all(bool(code >> i & 1) == fixed.get(bit, bool(code >> i & 1))
                          for i, bit in enumerate(region.bits))]  # type: ignore[union-attr]
        if not allowed:
            return None
        if len(allowed) < len(region.values):  # type: ignore[union-attr]
            lits.append(disj([Var(name) for name in allowed]))
    return lits


def _monitor_notes(game: Game, names: Collection[str]) -> list[str]:
    """One note per monitor variable among `names`: the formula it belongs to."""
    notes: list[str] = []
    for aux in [a for a in game.auxiliary if a in names]:
        owner = next((c for c in game.all_conjuncts() if c.span is not None
                      and aux in _names(game, c)), None)
        where = f" of {owner.text} ({owner.where()})" if owner is not None else ""
        notes.append(f"({aux} is a variable of the rewrite to GR(1){where})")
    return notes


def _names(game: Game, conjunct: Conjunct) -> set[str]:
    now, nxt = variables(conjunct.formula)
    return now | nxt
