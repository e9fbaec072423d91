"""Test helpers for the solver and strategies, independent of the BDD code.

- `brute_force`: the GR(1) winning set and verdict by explicit enumeration of all states
  and moves with `formula.evaluate` (the same game, the same nested fixpoints, no BDDs).
- `check_automaton`: an explicit automaton checked against a game with `evaluate`:
  initial states, safety of every transition, every allowed input answered, and no cycle
  that meets every environment justice condition while missing a system one (SCCs).
- `random_games`: a hypothesis strategy of small games.

Only for small games (a few variables): everything is enumerated.
"""

import csv
import itertools
import os
from pathlib import Path

import numpy as np
from hypothesis import strategies as st
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from mrs_synthesis.game import Conjunct, Game
from mrs_synthesis.logic.formula import FALSE, TRUE, And, Iff, Implies, Next, Not, Or, Var, Xor, evaluate


def valuations(names):
    return [dict(zip(names, bits)) for bits in itertools.product([False, True], repeat=len(names))]


def holds(conjuncts, now, nxt=None):
    return all(evaluate(c.formula, now, nxt) for c in conjuncts)


def _justice(conjuncts):
    return [c.formula for c in conjuncts] or [TRUE]


class Explicit:
    """All states of a game and the predicates on them, evaluated once."""

    def __init__(self, game):
        self.game = game
        self.xs = valuations(game.inputs)
        self.ys = valuations(game.outputs)
        self.states = [(i, j) for i in range(len(self.xs)) for j in range(len(self.ys))]
        self.val = {s: {**self.xs[s[0]], **self.ys[s[1]]} for s in self.states}
        # the environment's safety does not read next outputs: any value of them will do
        self.env_ok = {(s, xi): holds(game.env_safety, self.val[s], {**self.xs[xi], **self.ys[0]})
                       for s in self.states for xi in range(len(self.xs))}
        self.sys_ok = {(s, t): holds(game.sys_safety, self.val[s], self.val[t])
                       for s in self.states for t in self.states}
        if game.slow_outputs:
            self._fastslow(game.slow_outputs)
        self.je = [{(s, t): evaluate(f, self.val[s], self.val[t]) for s in self.states for t in self.states}
                   for f in _justice(game.env_justice)]
        self.js = [{(s, t): evaluate(f, self.val[s], self.val[t]) for s in self.states for t in self.states}
                   for f in _justice(game.sys_justice)]

    def _fastslow(self, slow):
        """slugs' --IROSfastslow: a move must pass through a safe intermediate state (the new
        inputs and fast outputs, the old slow outputs): one with a safe successor that some
        safe move reaches."""
        index = {frozenset(self.val[s].items()): s for s in self.states}
        safe = {m for m in self.states
                if any(self.sys_ok[(m, t)] for t in self.states)
                and any(self.sys_ok[(p, m)] for p in self.states)}
        for (s, t), ok in list(self.sys_ok.items()):
            if ok:
                mid = {**self.val[t], **{y: self.val[s][y] for y in slow}}
                self.sys_ok[(s, t)] = index[frozenset(mid.items())] in safe

    def cox(self, target):
        """States from which, for every legal next input, some legal output meets `target`."""
        out = set()
        for s in self.states:
            ok = True
            for xi in range(len(self.xs)):
                if not self.env_ok[(s, xi)]:
                    continue
                if not any(self.sys_ok[(s, (xi, yi))] and target(s, (xi, yi)) for yi in range(len(self.ys))):
                    ok = False
                    break
            if ok:
                out.add(s)
        return out

    def winning(self):
        z = set(self.states)
        while True:
            z_new = set(self.states)
            for js in self.js:
                z_new &= self._attractor(js, z)
            if z_new == z:
                return z
            z = z_new

    def _attractor(self, js, z):
        y = set()
        while True:
            y_new = set(y)
            for je in self.je:
                x = set(self.states)
                while True:
                    def target(s, t, x=x, je=je, y=y):
                        return (js[(s, t)] and t in z) or t in y or (not je[(s, t)] and t in x)
                    x_new = self.cox(target)
                    if x_new == x:
                        break
                    x = x_new
                y_new |= x
            if y_new == y:
                return y
            y = y_new

    def realizable(self, z, init="default"):
        g = self.game
        if init == "default":
            for xi, xv in enumerate(self.xs):
                answers = [holds(g.sys_init, self.val[(xi, yi)]) and (xi, yi) in z
                           for yi in range(len(self.ys))]
                if holds(g.env_init, xv) and not any(answers):
                    return False
            return True
        return all(s in z for s in self.states
                   if holds(g.env_init, self.val[s]) and holds(g.sys_init, self.val[s]))


def brute_force(game, init="default"):
    """(winning set as a set of frozen valuations, realizable) by explicit enumeration."""
    ex = Explicit(game)
    z = ex.winning()
    return {frozenset(ex.val[s].items()) for s in z}, ex.realizable(z, init)


# --- checking an explicit automaton ----------------------------------------------------------

def check_automaton(game, automaton, init="default"):
    """The list of problems of `automaton` (file-format dict) as a strategy for `game`.

    For games whose propositions are their variables (slugsin): values come from the file.
    """
    states = automaton["states"]
    for s in states:
        if set(s["inputs"]) != set(game.inputs) or set(s["outputs"]) != set(game.outputs):
            return [f"state {s['id']}: propositions differ from the game's variables"]
    val = [{**s["inputs"], **s["outputs"]} for s in states]
    return check_moves(game, val, [s["successors"] for s in states], automaton["initial"], init)


def check_graph(game, graph, init="default"):
    """The problems of an `ExplicitGraph` (variable bits) as a strategy for `game`."""
    val = [dict(zip(graph.names, map(bool, row))) for row in graph.bits.tolist()]
    succ = [graph.successors(k).tolist() for k in range(len(graph))]
    return check_moves(game, val, succ, graph.initial, init)


def check_moves(game, val, succ, initial, init="default"):
    """Initial states, safety of each move, every allowed input answered, fairness.

    `val[k]` gives every variable of state k; formulas are expanded (`game.defines`).
    """
    g = _expanded(game)
    problems = _check_initial(g, val, initial, init)
    for k, targets in enumerate(succ):
        seen = set()
        for t in targets:
            key = tuple(val[t][x] for x in g.inputs)
            if key in seen:
                problems.append(f"state {k}: two successors with the same inputs")
            seen.add(key)
            if not holds(g.env_safety, val[k], val[t]):
                problems.append(f"state {k} -> {t}: the environment's safety forbids this input")
            if not holds(g.sys_safety, val[k], val[t]):
                problems.append(f"state {k} -> {t}: violates the system's safety")
        for xv in valuations(g.inputs):
            nxt = {**xv, **{y: False for y in g.outputs}}
            if holds(g.env_safety, val[k], nxt) and tuple(xv[x] for x in g.inputs) not in seen:
                problems.append(f"state {k}: the allowed input {xv} has no successor")
        if len(problems) > 20:
            break
    return problems + _check_fairness(g, succ, val)


def _expanded(game):
    """A copy of `game` whose formulas mention variables only."""
    g = Game(name=game.name, inputs=list(game.inputs), outputs=list(game.outputs))
    for part, conjuncts in game.parts():
        getattr(g, part).extend(Conjunct(game.expand(c.formula), c.span, c.text, c.origin)
                                for c in conjuncts)
    return g


def _check_initial(game, val, initial, init):
    problems = []
    for k in initial:
        if not holds(game.env_init, val[k]) or not holds(game.sys_init, val[k]):
            problems.append(f"initial state {k} violates an initial condition")
    got_inputs = sorted(tuple(val[k][x] for x in game.inputs) for k in initial)
    if init == "default":
        want = sorted(tuple(xv[x] for x in game.inputs)
                      for xv in valuations(game.inputs) if holds(game.env_init, xv))
        if got_inputs != want:
            problems.append(f"initial inputs {got_inputs} differ from the admissible ones {want}")
    else:
        names = game.inputs + game.outputs
        want = sorted(tuple(v[n] for n in names) for v in valuations(names)
                      if holds(game.env_init, v) and holds(game.sys_init, v))
        got = sorted(tuple(val[k][n] for n in names) for k in initial)
        if got != want:
            problems.append("initial states differ from the states satisfying both initial conditions")
    return problems


def _check_fairness(game, succ, val):
    """A cycle meeting every env justice but avoiding sys justice k is a violation."""
    n = len(succ)
    edges = [(a, b) for a, targets in enumerate(succ) for b in targets]
    je = [c.formula for c in game.env_justice] or [TRUE]
    js = [c.formula for c in game.sys_justice] or [TRUE]
    for k, goal in enumerate(js):
        kept = [(a, b) for a, b in edges if not evaluate(goal, val[a], val[b])]
        if not kept:
            continue
        rows, cols = zip(*kept)
        graph = csr_matrix((np.ones(len(kept)), (rows, cols)), shape=(n, n))
        _, comp = connected_components(graph, directed=True, connection="strong")
        for c in set(comp.tolist()):
            inside = [(a, b) for a, b in kept if comp[a] == c and comp[b] == c]
            if inside and all(any(evaluate(f, val[a], val[b]) for a, b in inside) for f in je):
                return [f"a reachable cycle meets every environment justice but misses system justice {k}"]
    return []


# --- random small games ----------------------------------------------------------------------

def _formula(atoms):
    base = st.sampled_from(atoms + [TRUE, FALSE])
    return st.recursive(base, lambda kids: st.one_of(
        kids.map(Not),
        st.tuples(kids, kids).map(lambda p: And(p)),
        st.tuples(kids, kids).map(lambda p: Or(p)),
        st.tuples(kids, kids).map(lambda p: Implies(*p)),
        st.tuples(kids, kids).map(lambda p: Iff(*p)),
        st.tuples(kids, kids).map(lambda p: Xor(*p))), max_leaves=5)


@st.composite
def random_games(draw, primed_justice=False, max_inputs=2, max_outputs=2, slow=False):
    """A small `Game`; justice uses next values only when `primed_justice`; with `slow`,
    some outputs are slow (slugs' --IROSfastslow)."""
    nx = draw(st.integers(1, max_inputs))
    ny = draw(st.integers(1, max_outputs))
    xs = [f"x{i}" for i in range(nx)]
    ys = [f"y{i}" for i in range(ny)]
    now_x = [Var(v) for v in xs]
    now_y = [Var(v) for v in ys]
    nxt_x = [Next(Var(v)) for v in xs]
    nxt_y = [Next(Var(v)) for v in ys]
    parts = {
        "env_init": now_x, "sys_init": now_x + now_y, "env_safety": now_x + now_y + nxt_x,
        "sys_safety": now_x + now_y + nxt_x + nxt_y,
        "env_justice": now_x + now_y + (nxt_x + nxt_y if primed_justice else []),
        "sys_justice": now_x + now_y + (nxt_x + nxt_y if primed_justice else []),
    }
    game = Game(name="random", inputs=xs, outputs=ys)
    for part, atoms in parts.items():
        count = draw(st.integers(0, 2))
        formulas = draw(st.lists(_formula(atoms), min_size=count, max_size=count))
        getattr(game, part).extend(Conjunct(f, None, str(f), "test") for f in formulas)
    if slow:
        game.slow_outputs = draw(st.lists(st.sampled_from(ys), min_size=1, unique=True))
    return game


# --- the shared benchmark corpus ---------------------------------------------------------------

def bench_dir(corpus="gr1"):
    """The benchmark directory holding ``<corpus>/manifest.csv``, or None if absent.

    The first of ``$MRS_BENCH_DIR``, ``shared/bench`` beside the workspace (or any parent
    of this file) and ``/work/shared/bench`` that has it (tlsf_corpus.py looks here too).
    """
    env = os.environ.get("MRS_BENCH_DIR")
    candidates = [Path(env)] if env else []
    candidates += [parent / "shared" / "bench" for parent in Path(__file__).resolve().parents]
    for candidate in candidates + [Path("/work/shared/bench")]:
        if (candidate / corpus / "manifest.csv").is_file():
            return candidate
    return None


def manifest_rows(max_slugs_s=None):
    """Rows of gr1/manifest.csv (dicts), those slugs decided within `max_slugs_s` if given."""
    root = bench_dir()
    if root is None:
        return []
    with open(root / "gr1" / "manifest.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if max_slugs_s is not None:
        rows = [r for r in rows if r["slugs_verdict"] != "TIMEOUT" and float(r["slugs_s"]) < max_slugs_s]
    return rows


DATA = Path(__file__).resolve().parent.parent / "data" / "solver"
