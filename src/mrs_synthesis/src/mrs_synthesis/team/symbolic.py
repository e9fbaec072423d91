"""The team product with BDDs, for a (sub-)team whose explicit product is past the limit.

The same product as `product` (interleaved steps, the same fairness), never enumerated:
a team state is the binary codes of the robots' automaton states, each robot's step a
relation over its own current and next code and the codes of the robots it reads, so the
image of a set of team states is a disjunction over the robots of a relational product
that quantifies one robot's bits (the partitioned transition relation of Burch, Clarke,
Long, "Symbolic model checking with partitioned transition relations", VLSI 1991). On it:
- reachable states, robot by robot: each robot's steps to a fixpoint of their own, on
  the new states only, before the next robot's, until none adds a state (a step
  changes one robot's code, so this takes far fewer and smaller images than breadth
  first, as saturation does for asynchronous systems); breadth-first layers only to
  walk a shortest run back;
- a safety assumption or a deadlock: a reachable state with a bad step;
- a justice assumption J of robot k: the fair states of the product without the steps of
  k on which J holds, by the fixpoint of Kesten, Pnueli, Raviv ("Algorithmic verification
  of linear temporal logic specifications", ICALP 1998, algorithm FEASIBLE), with the
  requirements on steps: every robot steps, each robot's sensor justice holds on one of
  its steps, and for compassion (robot r, input x) a state in which r has x unread lies
  after a step of r from such a state. The set left is non-empty iff a fair cycle exists.
The runs shown are shortest prefixes; a justice violation's loop is found by walking the
fair states greedily through one step meeting each requirement and back.

`check_symbolic(product, wanted)` takes the truncated explicit product (its members,
initial states and the violations already found in its explored part, which are real)
and returns the findings about `wanted` (as `findings.findings_of`).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from ..bdd import Backend
from ..logic.formula import And, Const, Iff, Implies, Next, Not, Or, Var, Xor
from .findings import DEADLOCK, findings_of, team_state
from .report import Finding

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd
    from .findings import Wanted
    from .members import Assumption, Member
    from .product import Product, TeamTuple
    from .report import Lasso

Run = list[tuple["str | None", "TeamTuple"]]     # [(stepper, team tuple)]
Requirement = tuple[int, "Bdd", "Bdd | None"]    # (robot, edge relation, from-set or None)
Goal = tuple[int, "Bdd", "Bdd"]                  # (robot, its step relation, the set it leaves)

log = logging.getLogger(__name__)


class SymbolicTeam:
    """The BDDs of the product of `members` (`Member`s, in product order)."""

    def __init__(self, members: list[Member]) -> None:
        # the solver's CUDD manager (`bdd.CuddBackend`: its memory and cache settings,
        # sifting with max_growth 1.1) and its relational product `and_exists`; each
        # robot's current and next bits declared side by side and kept so (a group)
        # while reordering
        self.backend = Backend("cudd")
        self.bdd = self.backend.bdd
        self.members = members
        self.pos = {m.name: k for k, m in enumerate(members)}
        self.bits: list[list[str]] = []
        self.nbits: list[list[str]] = []
        self.sens: list[list[str]] = []
        for k, m in enumerate(members):
            width = max(1, (len(m.states) - 1).bit_length())
            cur = [f"s{k}_{i}" for i in range(width)]
            nxt = [f"s{k}_{i}'" for i in range(width)]
            for a, b in zip(cur, nxt):
                self.bdd.declare(a, b)
            self.backend.couple(cur)
            self.bits.append(cur)
            self.nbits.append(nxt)
        for k, m in enumerate(members):
            self.sens.append([f"e{k}_{i}" for i in range(len(m.sensors))])
            self.bdd.declare(*self.sens[-1])
        self._codes: dict[tuple[int, int, bool], Bdd] = {}
        self._published: dict[tuple[str, str], Bdd] = {}
        self.values = [self._valuation_bdds(k, False) for k in range(len(members))]
        self.nvalues = [self._valuation_bdds(k, True) for k in range(len(members))]
        self.swap = [dict(zip(self.nbits[k], self.bits[k])) for k in range(len(members))]
        self.unswap = [dict(zip(self.bits[k], self.nbits[k])) for k in range(len(members))]
        self.step: list[Bdd] = []
        self.allowed: list[Bdd] = []
        self.inputs: list[dict[str, Bdd]] = []
        for k in range(len(members)):
            self._robot(k)

    # --- encoding ---------------------------------------------------------------------

    def code(self, k: int, i: int, primed: bool = False) -> Bdd:
        """The BDD of robot k's code being state i."""
        key = (k, i, primed)
        got = self._codes.get(key)
        if got is None:
            names = self.nbits[k] if primed else self.bits[k]
            got = self.bdd.cube({b: bool(i >> j & 1) for j, b in enumerate(names)})
            self._codes[key] = got
        return got

    def states_bdd(self, k: int, indices: Sequence[int], primed: bool = False) -> Bdd:
        u = self.bdd.false
        for i in indices:
            u |= self.code(k, i, primed)
        return u

    def _valuation_bdds(self, k: int, primed: bool) -> dict[str, Bdd]:
        m = self.members[k]
        names = sorted(set().union(*(v.keys() for v in m.values))) if m.values else []
        return {n: self.states_bdd(k, [i for i, v in enumerate(m.values) if v.get(n)], primed)
                for n in names}

    def published(self, robot: str, prop: str) -> Bdd:
        """The BDD of `robot`'s proposition `prop` as others read it (its current code)."""
        got = self._published.get((robot, prop))
        if got is None:
            k = self.pos[robot]
            m = self.members[k]
            got = self.states_bdd(k, [i for i in range(len(m.states)) if m.prop(i, prop)])
            self._published[(robot, prop)] = got
        return got

    def _next_inputs(self, k: int) -> dict[str, Bdd]:
        """name -> BDD of robot k's inputs in its step: sensors, remote values, and a
        fast/slow robot's sensed region props."""
        m = self.members[k]
        env = {n: self.bdd.var(v) for n, v in zip(m.sensors, self.sens[k])}
        for name, (robot, prop) in zip(m.remote_inputs, m.remote):
            env[name] = self.published(robot, prop)
        if m.sensed is not None:
            bits = [env[b] for b in m.sensed.bits]
            for i, r in enumerate(m.sensed.values):
                u = self.bdd.true
                for j, b in enumerate(bits):
                    u &= b if i >> j & 1 else ~b
                env[f"{r}@{m.sensed.name}"] = u
        return env

    def _robot(self, k: int) -> None:
        m = self.members[k]
        bdd = self.bdd
        nxt = self._next_inputs(k)
        self.inputs.append(nxt)
        now = self.values[k]
        allowed = bdd.true
        for a in m.of("safety", False):
            allowed &= self.formula(a.conjunct.formula, now, nxt)
        self.allowed.append(allowed)
        preds: dict[int, list[int]] = {}
        for i, s in enumerate(m.states):
            for t in s["successors"]:
                preds.setdefault(t, []).append(i)
        trans = bdd.false
        for t, pre in preds.items():
            ins = m.state_inputs[t]
            u = self.code(k, t, True) & self.states_bdd(k, pre)
            for n in m.sensors:
                u &= nxt[n] if ins[n] else ~nxt[n]
            for n in m.remote_inputs:
                u &= nxt[n] if ins[n] else ~nxt[n]
            trans |= u
        self.trans = getattr(self, "trans", []) + [trans]
        self.step.append(bdd.exist(self.sens[k], allowed & trans))

    def formula(self, f: Any, now: Mapping[str, Bdd], nxt: Mapping[str, Bdd], step: int = 0) -> Bdd:
        """The BDD of formula `f` with current names from `now`, X names from `nxt`."""
        t = type(f)
        if t is Var:
            env = now if step == 0 else nxt
            if f.name not in env:
                return self.bdd.false        # a value no state has set
            return env[f.name]
        if t is Const:
            return self.bdd.true if f.value else self.bdd.false
        if t is Next:
            return self.formula(f.arg, now, nxt, 1)
        if t is Not:
            return ~self.formula(f.arg, now, nxt, step)
        if t in (And, Or):
            u = self.bdd.true if t is And else self.bdd.false
            for a in f.args:
                v = self.formula(a, now, nxt, step)
                u = u & v if t is And else u | v
            return u
        if t is Implies:
            return ~self.formula(f.left, now, nxt, step) | self.formula(f.right, now, nxt, step)
        left, right = self.formula(f.left, now, nxt, step), self.formula(f.right, now, nxt, step)
        if t is Iff:
            return self.bdd.apply("<=>", left, right)
        if t is Xor:
            return self.bdd.apply("xor", left, right)
        raise TypeError(f"cannot encode {t.__name__} on a step")

    # --- images -------------------------------------------------------------------------

    def post(self, z: Bdd, k: int, rel: Bdd = None) -> Bdd:
        """The team states one step of robot k (by `rel`, default its step) leads to from z."""
        u = self.backend.and_exists(z, self.step[k] if rel is None else rel, self.bits[k])
        return self.bdd.let(self.swap[k], u)

    def pre(self, z: Bdd, k: int, rel: Bdd = None) -> Bdd:
        """The team states from which a step of robot k (by `rel`) leads into z."""
        primed = self.bdd.let(self.unswap[k], z)
        return self.backend.and_exists(primed, self.step[k] if rel is None else rel, self.nbits[k])

    def image(self, z: Bdd, rels: Sequence[Bdd] | None = None) -> Bdd:
        u = self.bdd.false
        for k in range(len(self.members)):
            u |= self.post(z, k, None if rels is None else rels[k])
        return u

    def reachable(self, init: Bdd, within: Bdd = None, rels: Sequence[Bdd] | None = None) -> Bdd:
        """The team states reachable from `init` (inside `within`, by `rels`): robot by
        robot, each robot's steps to a fixpoint of their own (images of the new states
        only) before the next robot's, until no robot adds a state (far fewer images than
        breadth first, or than one image of each robot in turn, in an interleaved
        product; `layers` gives the breadth-first layers for runs)."""
        return self.chained(self.post, init, within, rels)

    def chained(self, step: Callable[[Bdd, int, Bdd], Bdd], start: Bdd, within: Bdd = None,
                rels: Sequence[Bdd] | None = None) -> Bdd:
        """The least fixpoint of `start` under `step(z, k, rel)` (`post` or `pre`) inside
        `within`: robot by robot, each robot's steps to a fixpoint of their own on the new
        states only, until no robot adds a state."""
        got = start if within is None else start & within
        n = len(self.members)
        stable, k = 0, 0        # robots in a row at the fixpoint of their own steps; who steps
        while stable < n:
            rel = None if rels is None else rels[k]
            new, grew = got, False
            while True:
                u = step(new, k, rel) & ~got
                if within is not None:
                    u &= within
                if u == self.bdd.false:
                    break
                got |= u
                new, grew = u, True
            stable = 1 if grew else stable + 1
            k = (k + 1) % n
        return got

    def layers(self, init: Bdd, goal: Bdd) -> list[Bdd]:
        """The breadth-first layers from `init` up to the first that meets `goal`."""
        seen, out, frontier = init, [init], init
        while frontier & goal == self.bdd.false:
            frontier = self.image(frontier) & ~seen
            if frontier == self.bdd.false:
                raise AssertionError("the goal of a run is not reachable")
            seen |= frontier
            out.append(frontier)
        return out

    def tuple_of(self, assignment: Mapping[str, bool]) -> TeamTuple:
        out: list[int] = []
        for k in range(len(self.members)):
            out.append(sum(1 << j for j, b in enumerate(self.bits[k]) if assignment.get(b)))
        return tuple(out)

    def team(self, S: TeamTuple) -> Bdd:
        return self.bdd.cube({b: bool(S[k] >> j & 1) for k in range(len(self.members))
                              for j, b in enumerate(self.bits[k])})

    def count(self, u: Bdd) -> int:
        return int(self.bdd.count(u, nvars=sum(len(b) for b in self.bits)))


def check_symbolic(product: Product, wanted: Wanted) -> tuple[list[Finding], int, int]:
    """(findings about `wanted`, reachable team states, image steps) of the product of
    `product.members` (a truncated explicit product: its initial states, and the
    violations in its explored part, which are real and shortest, are used as they are)."""
    got = findings_of(product, wanted, justice=False)
    done = {(f.robot, f.location, f.text, f.kind) for f in got}
    t0 = time.perf_counter()
    sym = SymbolicTeam(product.members)
    log.info("BDDs of %s built in %.1f s", ", ".join(m.name for m in product.members),
             time.perf_counter() - t0)
    init = sym.bdd.false
    for i, S in enumerate(product.states):
        if product.parent[i] < 0:
            init |= sym.team(S)
    reach = sym.reachable(init)
    log.info("symbolic product of %s: %d team states, %.1f s",
             ", ".join(m.name for m in product.members), sym.count(reach),
             time.perf_counter() - t0)
    layers = _Layers(sym, init)
    steps = 1
    for k, m in enumerate(product.members):
        asked = wanted.get(m.name, set())
        if asked is None:
            asked = set(range(len(m.assumptions))) | {DEADLOCK}
        safe = [a for i, a in enumerate(m.assumptions) if i in asked and a.mixed
                and a.kind == "safety"]
        for a in safe:
            if (m.name, a.location, a.text, "safety") in done:
                continue
            bad = reach & sym.bdd.exist(sym.sens[k], sym.allowed[k] & ~sym.formula(
                a.conjunct.formula, sym.values[k], sym.inputs[k]))
            if bad != sym.bdd.false:
                got.append(_safety(sym, layers, k, a, bad))
        if DEADLOCK in asked and not any(f.robot == m.name and f.kind == "deadlock" for f in got):
            dead = reach & _deadlock(sym, k)
            if dead != sym.bdd.false:
                got.append(_deadlock_finding(sym, layers, k, dead))
        justice = [a for a in m.assumptions if a.kind == "justice"]
        for a in justice:
            if a.mixed and m.assumptions.index(a) in asked:
                f = _justice(sym, reach, layers, k, a)
                log.info("justice %s of %s: %s, %.1f s", a.text, m.name,
                         "violable" if f else "holds", time.perf_counter() - t0)
                steps += 1
                if f is not None:
                    got.append(f)
    return got, sym.count(reach), steps


def _deadlock(sym: SymbolicTeam, k: int) -> Bdd:
    """Team states in which robot k has no successor for some inputs its sensor assumptions
    allow and that break none of its mixed safety assumptions, or has no allowed inputs."""
    m = sym.members[k]
    bdd = sym.bdd
    ok = bdd.true
    for a in m.of("safety", True):
        ok &= sym.formula(a.conjunct.formula, sym.values[k], sym.inputs[k])
    has = bdd.exist(sym.nbits[k], sym.trans[k])
    stuck = bdd.exist(sym.sens[k], sym.allowed[k] & ok & ~has)
    return stuck | ~bdd.exist(sym.sens[k], sym.allowed[k])


class _Layers:
    """The breadth-first layers from the initial team states, computed on first use."""

    def __init__(self, sym: SymbolicTeam, init: Bdd) -> None:
        self.sym, self.init = sym, init
        self.layers: list[Bdd] | None = None

    def to(self, goal: Bdd) -> list[Bdd]:
        if self.layers is None or all(x & goal == self.sym.bdd.false for x in self.layers):
            self.layers = self.sym.layers(self.init, goal)
        return self.layers


def _run_to(sym: SymbolicTeam, layers: _Layers, bad: Bdd) -> Run:
    """A shortest run [(stepper, team tuple)] from an initial team state to one in `bad`."""
    found = layers.to(bad)
    depth = next(i for i, layer in enumerate(found) if layer & bad != sym.bdd.false)
    here = sym.tuple_of(sym.bdd.pick(found[depth] & bad))
    run: Run = [(None, here)]
    for d in range(depth - 1, -1, -1):
        z = sym.team(here)
        for k in range(len(sym.members)):
            back = sym.pre(z, k) & found[d]
            if back != sym.bdd.false:
                here = sym.tuple_of(sym.bdd.pick(back))
                run[0] = (sym.members[k].name, run[0][1])
                run.insert(0, (None, here))
                break
        else:
            raise AssertionError(f"no predecessor of team state {here} in layer {d}")
    return run


def _shown(sym: SymbolicTeam, run: Run) -> Lasso:
    return [(who, team_state(sym.members, S)) for who, S in run]


def _inputs_text(sym: SymbolicTeam, k: int, S: TeamTuple, u: Bdd) -> str:
    """The inputs of robot k's bad step from team state S (one of those in `u`)."""
    m = sym.members[k]
    pick = sym.bdd.pick(u & sym.team(S)) or {}
    out: list[str] = []
    for n, v in zip(m.sensors, sym.sens[k]):
        out.append(f"{n}={int(bool(pick.get(v)))}")
    for n, (robot, prop) in zip(m.remote_inputs, m.remote):
        other = sym.members[sym.pos[robot]]
        out.append(f"{n}={int(bool(other.prop(S[sym.pos[robot]], prop)))}")
    return ", ".join(out)


def _safety(sym: SymbolicTeam, layers: _Layers, k: int, a: Assumption, bad: Bdd) -> Finding:
    m = sym.members[k]
    run = _run_to(sym, layers, bad)
    S = run[-1][1]
    u = sym.allowed[k] & ~sym.formula(a.conjunct.formula, sym.values[k], sym.inputs[k])
    step = f"{m.name} steps from state {S[k]} reading {_inputs_text(sym, k, S, u)}"
    return Finding("safety", m.name, a.location, a.text, _shown(sym, run), step=step)


def _deadlock_finding(sym: SymbolicTeam, layers: _Layers, k: int, dead: Bdd) -> Finding:
    m = sym.members[k]
    run = _run_to(sym, layers, dead)
    S = run[-1][1]
    return Finding("deadlock", m.name, m.name, "", _shown(sym, run),
                   step=f"in state {S[k]} (found with BDDs)")


def _justice(sym: SymbolicTeam, reach: Bdd, layers: _Layers, k: int, a: Assumption) -> Finding | None:
    """The finding of justice assumption `a` of robot k, or None when it holds."""
    bdd = sym.bdd
    m = sym.members[k]
    holds = sym.formula(a.conjunct.formula, sym.values[k], sym.nvalues[k])
    rels = list(sym.step)
    rels[k] = sym.step[k] & ~holds
    reqs: list[Requirement] = []               # (robot, edge relation, from-set or None)
    for r, mm in enumerate(sym.members):
        reqs.append((r, rels[r], None))
        for b in mm.of("justice", False):
            reqs.append((r, rels[r] & sym.formula(b.conjunct.formula, sym.values[r],
                                                  sym.nvalues[r]), None))
    comp: list[tuple[Bdd, int]] = []           # (unread set, robot) per compassion
    for r, mm in enumerate(sym.members):
        for name, (robot, prop) in zip(mm.remote_inputs, mm.remote):
            unread = bdd.apply("xor", sym.values[r][name], sym.published(robot, prop))
            comp.append((unread, r))
    z = _fair(sym, reach, reqs, comp, rels, k)
    if z == bdd.false:
        return None
    run = _run_to(sym, layers, _initial_component(sym, z, rels))
    return Finding("justice", m.name, a.location, a.text, _shown(sym, run),
                   _loop(sym, z, run[-1][1], reqs, comp, rels))


def _fair(sym: SymbolicTeam, reach: Bdd, reqs: list[Requirement],
          comp: list[tuple[Bdd, int]], rels: Sequence[Bdd], first: int) -> Bdd:
    """The fair states inside `reach`: the greatest fixpoint of the requirements `reqs`
    (each state lies after a step meeting it), the compassion requirements `comp` and
    the pruning of states without a predecessor. Each is applied in turn until none
    changes the set; one found stable on the set, unchanged since, is skipped. Robot
    `first`'s requirements go first: its steps are the ones restricted (those on which
    the assumption fails), so they shrink the set most, and the others then work on a
    smaller one. A robot's plain step requirement is left out when it has a sensor
    justice requirement, which implies it. The fixpoint is the same in any order and
    without the implied requirements (`_loop` still takes a step of each)."""
    bdd = sym.bdd

    def after(r: int, rel: Bdd) -> Callable[[Bdd], Bdd]:
        return lambda z: z & _forward(sym, z, sym.post(z, r, rel), rels)

    def read(r: int, unread: Bdd) -> Callable[[Bdd], Bdd]:
        return lambda z: (z & ~unread) | _forward(sym, z, sym.post(z & unread, r, rels[r]) & z, rels)

    keyed: list[tuple[bool, Callable[[Bdd], Bdd]]] = []     # (not robot first's, op)
    for i, (r, rel, _) in enumerate(reqs):
        if rel is rels[r] and any(rr == r and i != j for j, (rr, _, _) in enumerate(reqs)):
            continue
        keyed.append((r != first, after(r, rel)))
    keyed += [(r != first, read(r, unread)) for unread, r in comp]
    ops = [op for _, op in sorted(keyed, key=lambda x: x[0])]

    def prune(z: Bdd) -> Bdd:
        while True:
            pruned = z & sym.image(z, rels)
            if pruned == z:
                return z
            z = pruned

    ops.append(prune)
    z = reach
    stable: list[Bdd | None] = [None] * len(ops)     # the set each op last left unchanged
    i = 0
    while z != bdd.false and any(x is None or x != z for x in stable):
        if stable[i] is None or stable[i] != z:
            got = ops[i](z)
            stable[i] = z if got == z else None
            z = got
        i = (i + 1) % len(ops)
    return z


def _initial_component(sym: SymbolicTeam, z: Bdd, rels: Sequence[Bdd]) -> Bdd:
    """A component of `z` that no other state of `z` leads into. Every state of the
    fixpoint `z` has a predecessor in it, so such a component has a cycle, and it meets
    every requirement (each of its states lies after a step meeting it, taken inside)."""
    v = sym.team(sym.tuple_of(sym.bdd.pick(z)))
    while True:
        ahead, back = _forward(sym, z, v, rels), _backward(sym, z, v, rels)
        earlier = back & ~ahead
        if earlier == sym.bdd.false:
            return ahead & back
        v = sym.team(sym.tuple_of(sym.bdd.pick(earlier)))


def _forward(sym: SymbolicTeam, within: Bdd, start: Bdd, rels: Sequence[Bdd]) -> Bdd:
    """The states of `within` reachable from `start` (inside `within`)."""
    return sym.reachable(start, within, rels)


def _loop(sym: SymbolicTeam, fair: Bdd, entry: TeamTuple, reqs: list[Requirement],
          comp: list[tuple[Bdd, int]], rels: Sequence[Bdd]) -> Lasso:
    """A cycle inside `fair` from `entry` through a step meeting each requirement (and a
    read of each input offered unread on it) and back, as [(stepper, state)]: greedy,
    each piece breadth first, inside the states that `entry` reaches and that reach it
    (its component: fair, since `entry` lies in a fair component of `fair`)."""
    bdd = sym.bdd
    start = sym.team(entry)
    scc = _forward(sym, fair, start, rels) & _backward(sym, fair, start, rels)
    goals: dict[tuple[str, int], Goal] = {("req", i): (r, rel, bdd.true)
                                          for i, (r, rel, _) in enumerate(reqs)}
    goals.update({("read", i): (r, rels[r], unread) for i, (unread, r) in enumerate(comp)
                  if scc & unread != bdd.false})
    cycle: Run = []
    here = entry
    while goals:
        path, key = _walk(sym, scc, here, goals, rels)
        cycle += path
        here = path[-1][1]
        del goals[key]
    if here != entry or not cycle:
        ends = {("back", k): (k, rels[k], bdd.true) for k in range(len(sym.members))}
        path, _ = _walk(sym, scc, here, ends, rels, into=start)
        cycle += path
    return [(who, team_state(sym.members, S)) for who, S in cycle]


def _backward(sym: SymbolicTeam, within: Bdd, start: Bdd, rels: Sequence[Bdd]) -> Bdd:
    """The states of `within` from which `start` is reachable (inside `within`): robot by
    robot to a fixpoint of each, as `SymbolicTeam.reachable`."""
    return sym.chained(sym.pre, start, within, rels)


def _walk(sym: SymbolicTeam, within: Bdd, start: TeamTuple, goals: Mapping[Any, Goal], rels: Sequence[Bdd],
          into: Bdd = None) -> tuple[Run, Any]:
    """A shortest path inside `within` from team state `start` whose last step is one of
    `goals` (key -> (robot r, its step relation, the set the step leaves from)) and ends
    in `into` (default `within`): ([(stepper, state)], the key of the goal met)."""
    bdd = sym.bdd
    into = within if into is None else into
    layers = [sym.team(start)]
    seen = layers[0]
    while True:
        z = layers[-1]
        for key, (r, rel, src) in goals.items():
            from_here = z & src & sym.pre(into, r, rel)
            if from_here == bdd.false:
                continue
            here = sym.tuple_of(bdd.pick(from_here))
            end = sym.tuple_of(bdd.pick(sym.post(sym.team(here), r, rel) & into))
            path: Run = [(sym.members[r].name, end)]
            for d in range(len(layers) - 2, -1, -1):
                for k in range(len(sym.members)):
                    b = sym.pre(sym.team(here), k, rels[k]) & layers[d]
                    if b != bdd.false:
                        path.insert(0, (sym.members[k].name, here))
                        here = sym.tuple_of(bdd.pick(b))
                        break
                else:
                    raise AssertionError(f"no predecessor of team state {here} in layer {d}")
            return path, key
        frontier = sym.image(z, rels) & within & ~seen
        if frontier == bdd.false:
            raise AssertionError(f"no step of {sorted(goals)} reachable from team state {start}")
        seen |= frontier
        layers.append(frontier)
