"""Brute force for the analyses (`mrs_synthesis.analysis`), independent of their BDD code.

Every state and move of a small game is enumerated (`solver_helpers.Explicit`), and each
analysis's question is answered by its definition, explicitly:

- `env_keeps`: the states from which the environment can keep every assumption against
  any system that keeps its safety (generalized Büchi for the environment, the dual of
  the forcing game's fixpoint the analysis solves);
- `fair`: the states with an infinite path of given moves meeting given conditions;
- `reach`: the states reachable from given ones by given moves;
- `bdd_states`: a BDD's states as the same frozen valuations, to compare.
"""

import dataclasses

from solver_helpers import Explicit, brute_force

from mrs_synthesis.game import Conjunct
from mrs_synthesis.logic.formula import FALSE, Next, Not, Or, Var, evaluate


def frozen(ex, s):
    return frozenset(ex.val[s].items())


def as_set(ex, states):
    return {frozen(ex, s) for s in states}


def bdd_states(sg, u):
    """The states (frozen valuations over x and y) of a BDD over the current variables."""
    if u == sg.bdd.false:
        return set()
    return {frozenset(m.items()) for m in sg.bdd.pick_iter(u, care_vars=sg.x + sg.y)}


def joint(ex, s, t):
    """Whether s -> t keeps both safeties."""
    return ex.env_ok[(s, t[0])] and ex.sys_ok[(s, t)]


def start_states(ex):
    g = ex.game
    return [s for s in ex.states if all(evaluate(c.formula, ex.val[s]) for c in g.env_init)
            and all(evaluate(c.formula, ex.val[s]) for c in g.sys_init)]


def reach(ex, start, move=None):
    move = move or (lambda s, t: joint(ex, s, t))
    seen, todo = set(start), list(start)
    while todo:
        s = todo.pop()
        for t in ex.states:
            if t not in seen and move(s, t):
                seen.add(t)
                todo.append(t)
    return seen


def cpre_env(ex, target):
    """States from which the environment has a legal input after which every answer that
    keeps the system's safety gives a move in `target` (a predicate on moves)."""
    out = set()
    for s in ex.states:
        for xi in range(len(ex.xs)):
            if ex.env_ok[(s, xi)] and all(not ex.sys_ok[(s, (xi, yi))] or target(s, (xi, yi))
                                          for yi in range(len(ex.ys))):
                out.add(s)
                break
    return out


def env_keeps(ex):
    """nu Z. /\\_i mu Y. cpre_env((J_e^i & Z') | Y'), explicitly."""
    z = set(ex.states)
    while True:
        new = set(ex.states)
        for je in ex.je:
            y = set()
            while True:
                y_new = cpre_env(ex, lambda s, t, je=je, y=y, z=z: (je[(s, t)] and t in z) or t in y)
                if y_new == y:
                    break
                y = y_new
            new &= y
        if new == z:
            return z
        z = new


def fair(ex, move, conditions):
    """The states with an infinite path of `move`s meeting each condition (a dict over
    moves) infinitely often."""
    conditions = conditions or [{m: True for m in ex.sys_ok}]
    z = set(ex.states)
    while True:
        new = set(ex.states)
        for cond in conditions:
            y = set()
            while True:
                y_new = {s for s in ex.states if any(move(s, t) and ((cond[(s, t)] and t in z) or t in y)
                                                     for t in ex.states)}
                if y_new == y:
                    break
                y = y_new
            new &= y
        if new == z:
            return z
        z = new


def condition(ex, formula):
    return {(s, t): evaluate(formula, ex.val[s], ex.val[t]) for s in ex.states for t in ex.states}


def with_env(game, members, extra_safety=(), extra_init=()):
    """`game` with only the assumption `members` (their conjuncts) and the extra formulas."""
    ids = {id(c) for m in members for _, c in m.conjuncts}
    parts = {p: [c for c in getattr(game, p) if id(c) in ids] for p in ("env_init", "env_safety",
                                                                     "env_justice")}
    parts["env_safety"] += [Conjunct(f, None, str(f), "test") for f in extra_safety]
    parts["env_init"] += [Conjunct(f, None, str(f), "test") for f in extra_init]
    return dataclasses.replace(game, **parts)


def forcing_game(game):
    """`game` with the single goal FALSE."""
    return dataclasses.replace(game, sys_justice=[Conjunct(FALSE, None, "false", "test")])


def separated_at_start(game, keep):
    """Whether the environment can keep every assumption of `game` from each state of
    `keep` (frozen valuations)."""
    ex = Explicit(game)
    return keep <= as_set(ex, env_keeps(ex))


def realizable(game, init):
    return brute_force(game, init)[1]


def clause_formula(sg, cube):
    """The clause (a formula over x, y and X x) whose negation is `cube` ({BDD var: value})."""
    nexts = {p: v for v, p in sg.to_next.items()}
    lits = []
    for v, b in cube.items():
        atom = Next(Var(nexts[v])) if v in nexts else Var(v)
        lits.append(Not(atom) if b else atom)
    return Or(lits) if len(lits) > 1 else lits[0]
