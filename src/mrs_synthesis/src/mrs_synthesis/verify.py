"""Independent verification of an explicit strategy automaton against its GR(1) game.

    report = verify_automaton(game, automaton, init="default")
    report.ok            # bool
    str(report)          # one line: what was checked, or the first violation in words

`automaton` is the dict of the automaton file (docs/automaton.md, "The automaton file"), as
`automaton.read_automaton` returns it. The check shares no code with the fixpoints
(`solver`) or the strategy extraction (`strategy`): the game's conjuncts are evaluated
explicitly, with numpy over all states or transitions at once, and two counting questions
are answered by BDDs of this module's own (a fresh `dd` manager, its own translation of the
formulas). The game is the one of Bloem, Jobstmann, Piterman, Pnueli, Sa'ar, "Synthesis of
Reactive(1) designs", JCSS 78(3), 2012, as slugs plays it (Mealy; justice on transitions).
The checks, in order; the first that fails is reported, at its lowest state id:

1. the file: structure (`automaton.check_automaton`) and names: every game variable gets
   a value in every state (the region by name, its bits from the game's `IntVar`);
2. initial states satisfy the environment's and the system's initial conditions;
3. they cover the admissible initial inputs: ``default``, exactly one initial state per
   input satisfying the environment's initial condition; ``robotics``, every state
   satisfying both initial conditions is an initial state;
4. every transition respects the environment's safety (its inputs are allowed after the
   source state), successors of a state have pairwise different inputs, and every
   transition satisfies the system's safety;
5. every state answers every input the environment's safety allows: the number of
   allowed next inputs (a BDD model count, one per distinct value of the variables the
   environment's safety reads now) equals the number of successors. Cost: one cofactor
   and count per distinct current valuation plus O(1) per state, so it scales with the
   automaton, not with 2^inputs;
6. recovery transitions (the optional ``recovery`` list, `analysis.recovery`): each has
   inputs that the environment's safety forbids after its state (else an ordinary
   successor answers them), a state has at most one for the same inputs, and each
   satisfies the system's safety; the states they reach count as reachable below, so
   that after a violation the automaton is winning again;
7. no reachable cycle meets every environment justice condition while missing a system
   one: for each system justice condition j, the strongly connected components (scipy's
   `connected_components`, iterative) of the reachable graph without the transitions that meet j; a component
   whose own transitions meet every environment justice condition is a losing cycle.
   Justice conditions are evaluated on transitions (they may use next values), as the
   solver does (recovery transitions are not on cycles a run keeping the assumptions
   takes). Cost: O(transitions) per system justice condition.

The goal index of the states is the strategy's bookkeeping; the check does not trust it.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from .automaton import check_automaton, location_bits, location_fields
from .logic.formula import TRUE, And, Const, Iff, Implies, Next, Not, Or, Var, Xor

if TYPE_CHECKING:
    from .bdd.encoding import Bdd
    from .game import Conjunct, Game
    from .logic.formula import Formula

T = TypeVar("T")

# Listed in a message about a cycle, at most.
MAX_LISTED = 12


@dataclass
class Violation:
    """One violated check: `check` (file, initial, coverage, transition, answers, recovery,
    justice),
    the `message` in words, the state ids concerned."""

    check: str
    message: str
    states: tuple[int, ...] = ()


@dataclass
class VerifyReport:
    """What `verify_automaton` found: `violation` (None when the automaton is correct),
    `stats` (states, reachable, transitions, seconds)."""

    robot: str
    violation: Violation | None = None
    stats: dict[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.violation is None

    def __str__(self) -> str:
        if self.violation is not None:
            return f"{self.robot}: verification failed: {self.violation.message}"
        s = self.stats
        n = s.get("recovery", 0)
        recovery = f", {n} recovery transition{'s' if n != 1 else ''} back to winning states" if n else ""
        return (f"{self.robot}: verified: {s.get('states', 0)} states ({s.get('reachable', 0)} "
                f"reachable), {s.get('transitions', 0)} transitions: initial states, both "
                f"safeties, every allowed input answered{recovery}, justice on every cycle")


class _Failed(Exception):
    def __init__(self, violation: Violation) -> None:
        super().__init__(violation.message)
        self.violation = violation


def verify_automaton(game: Game, automaton: Mapping[str, Any], init: str = "default") -> VerifyReport:
    """Check `automaton` (a dict of the file format) against `game` under semantics `init`
    (``"default"`` or ``"robotics"``); returns a `VerifyReport`."""
    if init not in ("default", "robotics"):
        raise ValueError(f"unknown initial semantics {init!r}; the semantics are default, robotics")
    t0 = time.perf_counter()
    report = VerifyReport(game.name)
    try:
        problem = check_automaton(automaton)
        if problem:
            raise _Failed(Violation("file", f"the automaton file is malformed: {problem}"))
        model = _Model(game, automaton)
        report.stats.update(states=model.n, transitions=len(model.dst))
        _check_initial(model, init)
        _check_transitions(model)
        _check_answers(model)
        reach = _check_recovery(model, automaton.get("recovery") or [], report.stats)
        report.stats["reachable"] = int(reach.sum())
        _check_justice(model, reach)
    except _Failed as failed:
        report.violation = failed.violation
    report.stats["verify_s"] = time.perf_counter() - t0
    return report


# --- the automaton as arrays over the game's variables ---------------------------------------

class _Model:
    """The states of the file as bool columns per game variable; the transitions as arrays
    `src`, `dst` (sorted by source, in the file's successor order)."""

    def __init__(self, game: Game, automaton: Mapping[str, Any]) -> None:
        self.game = game
        self.states: Sequence[dict[str, Any]] = automaton["states"]
        self.n = len(self.states)
        self.initial: list[int] = list(automaton["initial"])
        self.cols: dict[str, np.ndarray] = {}
        self._read_inputs(automaton)
        self._read_outputs(automaton)
        missing = [v for v in game.inputs + game.outputs if v not in self.cols]
        if missing:
            raise _Failed(Violation("file", "the automaton gives no value to the game's variable(s) "
                                    + ", ".join(missing)))
        lens = np.fromiter((len(s["successors"]) for s in self.states), np.int64, self.n)
        self.ptr = np.concatenate([[0], np.cumsum(lens)])
        self.src = np.repeat(np.arange(self.n, dtype=np.int64), lens)
        self.dst = np.fromiter(itertools.chain.from_iterable(s["successors"] for s in self.states),
                               np.int64, int(self.ptr[-1]))
        self.expanded: dict[int, Formula] = {}

    def _read_inputs(self, automaton: Mapping[str, Any]) -> None:
        game = self.game
        for name in automaton["inputs"]:
            if name not in game.inputs:
                raise _Failed(Violation("file", f"the automaton's input `{name}` is not an input of "
                                        f"{game.name}; its inputs are " + ", ".join(game.inputs)))
            self.cols[name] = self._column("inputs", name)

    def _read_outputs(self, automaton: Mapping[str, Any]) -> None:
        game = self.game
        for name in automaton["outputs"]:
            if name not in game.outputs:
                raise _Failed(Violation("file", f"the automaton's output `{name}` is not an output "
                                        f"of {game.name}"))
            self.cols[name] = self._column("outputs", name)
        fields = location_fields(game)
        if not fields:
            return
        regions = list(fields[0][1].values)
        if list(automaton["regions"]) != regions:
            raise _Failed(Violation("file", "the automaton's regions " + ", ".join(automaton["regions"])
                                    + " are not the game's: " + ", ".join(regions)))
        for key, var in fields:
            for k, s in enumerate(self.states):
                value = s.get(key)
                ok = isinstance(value, bool) if isinstance(var, str) else value in regions
                if not ok:
                    raise _Failed(Violation("file", f"state {k} has no {key}", (k,)))
        self.cols.update(location_bits(game, self.states))

    def _column(self, kind: str, name: str) -> np.ndarray:
        return np.fromiter((s[kind][name] for s in self.states), bool, self.n)

    def formula(self, conjunct: Conjunct) -> Formula:
        """The conjunct's formula with the derived propositions expanded (memoised)."""
        key = id(conjunct)
        if key not in self.expanded:
            self.expanded[key] = self.game.expand(conjunct.formula)
        return self.expanded[key]

    def on_states(self, conjunct: Conjunct, rows: np.ndarray) -> np.ndarray:
        """The conjunct's value in each state of `rows` (no next values)."""
        return evaluate_columns(self.formula(conjunct), lambda v, step: self.cols[v][rows], len(rows))

    def on_edges(self, conjunct: Conjunct, edges: np.ndarray | None = None) -> np.ndarray:
        """The conjunct's value on each transition (source now, target next)."""
        src = self.src if edges is None else self.src[edges]
        dst = self.dst if edges is None else self.dst[edges]
        return self.on_pairs(conjunct, src, dst)

    def on_pairs(self, conjunct: Conjunct, src: np.ndarray, dst: np.ndarray) -> np.ndarray:
        """The conjunct's value on each pair (src[k] now, dst[k] next) of state ids."""
        return evaluate_columns(self.formula(conjunct),
                                lambda v, step: self.cols[v][src if step == 0 else dst], len(src))

    def reachable(self, start: Sequence[int] | np.ndarray | None = None,
                  seen: np.ndarray | None = None) -> np.ndarray:
        """Bool per state: reachable from an initial state (or from the ids `start`, adding
        to the bool array `seen`)."""
        seen = np.zeros(self.n, bool) if seen is None else seen
        frontier = np.unique(np.asarray(self.initial if start is None else start, dtype=np.int64))
        seen[frontier] = True
        ptr, dst = self.ptr, self.dst
        while len(frontier):
            starts = ptr[frontier]
            lens = ptr[frontier + 1] - starts
            offsets = np.repeat(starts - (np.cumsum(lens) - lens), lens)
            nxt = np.unique(dst[np.arange(int(lens.sum())) + offsets])
            frontier = nxt[~seen[nxt]]
            seen[frontier] = True
        return seen

    def valuation(self, k: int, names: Sequence[str]) -> str:
        return ", ".join(f"{v}={int(self.cols[v][k])}" for v in names) or "(none)"


def _describe(conjunct: Conjunct, side: str) -> str:
    kind = "assumption" if side == "env" else "guarantee"
    return f"the {kind} {conjunct.where()}: {conjunct.text}"


# --- checks 2 and 3: initial states ---------------------------------------------------------

def _check_initial(model: _Model, init: str) -> None:
    game = model.game
    rows = np.asarray(model.initial, dtype=np.int64)
    for part, side in (("env_init", "env"), ("sys_init", "sys")):
        first = _first_false(model.on_states(c, rows) for c in getattr(game, part))
        if first is not None:
            k, c = first
            state = int(rows[k])
            raise _Failed(Violation("initial", f"initial state {state} violates "
                                    + _describe(getattr(game, part)[c], side), (state,)))
    names = game.inputs if init == "default" else game.inputs + game.outputs
    _check_distinct(model, rows, names, init)
    bdds = _Bdds(game)
    admissible = bdds.conjunction(game.env_init)
    if init == "robotics":
        admissible &= bdds.conjunction(game.sys_init)
    covered = bdds.false
    for k in rows.tolist():
        covered |= bdds.cube({v: bool(model.cols[v][k]) for v in names})
    missing = admissible & ~covered
    if missing != bdds.false:
        values = bdds.pick(missing, names)
        what = "input" if init == "default" else "state"
        shown = ", ".join(f"{v}={int(values[v])}" for v in names) or "(no variables)"
        raise _Failed(Violation("coverage", f"no initial state for the admissible initial {what} "
                                f"{shown} ({init} semantics)"))


def _check_distinct(model: _Model, rows: np.ndarray, names: Sequence[str], init: str) -> None:
    if len(rows) < 2:
        return
    keys = _row_keys(model, names, rows)
    order = np.argsort(keys, kind="stable")
    same = np.flatnonzero(keys[order][1:] == keys[order][:-1])
    if len(same):
        a, b = sorted((int(rows[order[same[0]]]), int(rows[order[same[0] + 1]])))
        what = "inputs" if init == "default" else "inputs and outputs"
        raise _Failed(Violation("coverage", f"initial states {a} and {b} have the same {what} "
                                f"({init} semantics wants one initial state for each)", (a, b)))


def _row_keys(model: _Model, names: Sequence[str], rows: np.ndarray) -> np.ndarray:
    """One integer per row of `rows` naming its valuation of `names` (equal iff equal)."""
    if not names:
        return np.zeros(len(rows), np.int64)
    bits = np.stack([model.cols[v][rows] for v in names], axis=1)
    packed = np.ascontiguousarray(np.packbits(bits, axis=1))
    _, inverse = np.unique(packed.view(np.dtype((np.void, packed.shape[1]))).ravel(),
                           return_inverse=True)
    return inverse.ravel().astype(np.int64)


def _first_false(arrays: Iterable[np.ndarray]) -> tuple[int, int] | None:
    """(row, array index) of the first False over a sequence of bool arrays (lowest row,
    then lowest index), or None."""
    best: tuple[int, int] | None = None
    for c, values in enumerate(arrays):
        bad = np.flatnonzero(~values)
        if len(bad) and (best is None or bad[0] < best[0]):
            best = (int(bad[0]), c)
    return best


# --- check 4: transitions -----------------------------------------------------------------

def _check_transitions(model: _Model) -> None:
    game = model.game
    first = _first_false(model.on_edges(c) for c in game.env_safety)
    if first is not None:
        e, c = first
        s, t = int(model.src[e]), int(model.dst[e])
        raise _Failed(Violation("transition", f"transition {s} -> {t} has inputs that "
                                + _describe(game.env_safety[c], "env")
                                + f" does not allow after state {s} ({model.valuation(t, game.inputs)})",
                                (s, t)))
    keys = model.src * max(1, model.n) + _row_keys(model, game.inputs, model.dst)
    order = np.argsort(keys, kind="stable")
    same = np.flatnonzero(keys[order][1:] == keys[order][:-1])
    if len(same):
        e1, e2 = sorted((int(order[same[0]]), int(order[same[0] + 1])))
        s = int(model.src[e1])
        a, b = int(model.dst[e1]), int(model.dst[e2])
        raise _Failed(Violation("transition", f"state {s} has two successors, {a} and {b}, for the "
                                f"same inputs ({model.valuation(a, game.inputs)})", (s, a, b)))
    first = _first_false(model.on_edges(c) for c in game.sys_safety)
    if first is not None:
        e, c = first
        s, t = int(model.src[e]), int(model.dst[e])
        raise _Failed(Violation("transition", f"transition {s} -> {t} violates "
                                + _describe(game.sys_safety[c], "sys"), (s, t)))


# --- check 5: every allowed input answered ----------------------------------------------------

def _check_answers(model: _Model) -> None:
    game = model.game
    bdds = _Bdds(game)
    rho_e = bdds.conjunction(game.env_safety)
    now = [v for v in game.inputs + game.outputs if bdds.current(v) in bdds.support(rho_e)]
    keys = _row_keys(model, now, np.arange(model.n))
    degree = np.diff(model.ptr)
    allowed_count: dict[int, int] = {}
    first_state: dict[int, int] = {}
    for k, key in enumerate(keys.tolist()):
        first_state.setdefault(key, k)
    for key, k in first_state.items():
        u = bdds.let({bdds.current(v): bool(model.cols[v][k]) for v in now}, rho_e)
        allowed_count[key] = bdds.count(u, len(game.inputs))
    allowed = np.array([allowed_count[key] for key in keys.tolist()], dtype=np.float64)
    short = np.flatnonzero(degree < allowed)
    if not len(short):
        return
    k = int(short[0])
    u = bdds.let({bdds.current(v): bool(model.cols[v][k]) for v in now}, rho_e)
    for t in model.dst[model.ptr[k]:model.ptr[k + 1]].tolist():
        u &= ~bdds.cube({v: bool(model.cols[v][t]) for v in game.inputs}, primed=True)
    values = bdds.pick(u, game.inputs, primed=True)
    shown = ", ".join(f"{v}={int(values[v])}" for v in game.inputs)
    raise _Failed(Violation("answers", f"state {k} has no successor for the inputs {shown}, which "
                            f"the environment's safety allows ({int(degree[k])} of "
                            f"{int(allowed[k])} allowed inputs answered)", (k,)))


# --- check 6: recovery transitions ------------------------------------------------------------

def _check_recovery(model: _Model, entries: Sequence[Mapping[str, Any]], stats: dict[str, Any]) -> np.ndarray:
    """Check the recovery transitions; returns the reachable states (bool per state), those
    they reach included."""
    reach = model.reachable()
    if not entries:
        return reach
    game = model.game
    src = np.fromiter((e["state"] for e in entries), np.int64, len(entries))
    dst = np.fromiter((e["successor"] for e in entries), np.int64, len(entries))
    allowed = np.ones(len(entries), bool)
    for conjunct in game.env_safety:
        allowed &= model.on_pairs(conjunct, src, dst)
    if allowed.any():
        k = int(np.flatnonzero(allowed)[0])
        s, t = int(src[k]), int(dst[k])
        raise _Failed(Violation("recovery", f"recovery transition {s} -> {t} has inputs the "
                                f"environment's safety allows after state {s} "
                                f"({model.valuation(t, game.inputs)}); an ordinary successor "
                                "must answer them", (s, t)))
    keys = src * max(1, model.n) + _row_keys(model, game.inputs, dst)
    order = np.argsort(keys, kind="stable")
    same = np.flatnonzero(keys[order][1:] == keys[order][:-1])
    if len(same):
        s = int(src[order[same[0]]])
        raise _Failed(Violation("recovery", f"state {s} has two recovery transitions for the same "
                                f"inputs ({model.valuation(int(dst[order[same[0]]]), game.inputs)})",
                                (s,)))
    first = _first_false(model.on_pairs(c, src, dst) for c in game.sys_safety)
    if first is not None:
        k, c = first
        s, t = int(src[k]), int(dst[k])
        raise _Failed(Violation("recovery", f"recovery transition {s} -> {t} violates "
                                + _describe(game.sys_safety[c], "sys"), (s, t)))
    stats["recovery"] = len(entries)
    while True:
        new = np.unique(dst[reach[src] & ~reach[dst]])
        if not len(new):
            return reach
        reach = model.reachable(new, reach)


# --- check 7: justice on every reachable cycle ------------------------------------------------

def _check_justice(model: _Model, reach: np.ndarray) -> None:
    game = model.game
    edges = np.flatnonzero(reach[model.src])
    env = [model.on_edges(c, edges) for c in game.env_justice] or [np.ones(len(edges), bool)]
    sys_parts: Sequence[Conjunct | None] = game.sys_justice or [None]
    for goal in sys_parts:
        met = model.on_edges(goal, edges) if goal is not None else np.ones(len(edges), bool)
        keep = edges[~met]
        if not len(keep):
            continue
        comp = strongly_connected(model.n, model.src[keep], model.dst[keep])
        inside = comp[model.src[keep]] == comp[model.dst[keep]]
        fair = set(comp[model.src[keep][inside]].tolist())
        for values in env:
            fair &= set(comp[model.src[keep][inside & values[~met]]].tolist())
        if fair:
            labels, first = np.unique(comp, return_index=True)
            c = min(fair, key=dict(zip(labels.tolist(), first.tolist())).__getitem__)
            states = np.flatnonzero(comp == c).tolist()
            listed = ", ".join(map(str, states[:MAX_LISTED])) + (", ..." if len(states) > MAX_LISTED else "")
            goal_text = _describe(goal, "sys") if goal is not None else "its justice"
            raise _Failed(Violation("justice", f"a reachable cycle through states {listed} meets every "
                                    f"justice assumption but never {goal_text}", tuple(states)))


def strongly_connected(n: int, src: Sequence[int] | np.ndarray,
                       dst: Sequence[int] | np.ndarray) -> np.ndarray:
    """Component label per node (-1 for nodes without edges) of the graph with edges
    ``src[e] -> dst[e]``: scipy's `connected_components` (``connection="strong"``, Pearce's
    iterative algorithm, "A space-efficient algorithm for finding strongly connected
    components", IPL 116(1), 2016). A node with a self-loop is a component whose own
    edges include the loop; a node on no cycle is a component without edges."""
    src = np.asarray(src, dtype=np.int64)
    dst = np.asarray(dst, dtype=np.int64)
    order = np.argsort(src, kind="stable")
    indptr = np.concatenate([[0], np.cumsum(np.bincount(src, minlength=n))])
    # built from (data, indices, indptr): parallel edges stay apart instead of being summed
    graph = csr_matrix((np.ones(len(src), np.int8), dst[order], indptr), shape=(n, n))
    _, comp = connected_components(graph, directed=True, connection="strong")
    comp = comp.astype(np.int64)
    touched = np.zeros(n, bool)
    touched[src] = True
    touched[dst] = True
    comp[~touched] = -1
    return comp


# --- explicit evaluation and this module's own BDDs -----------------------------------------

def _fold(formula: Formula, leaf: Callable[[str, int], T], combine: Callable[[Any, Sequence[T]], T]) -> T:
    """Post-order evaluation of a formula DAG over two steps, without recursion:
    ``leaf(name, step)`` for variables, ``combine(node, values)`` for connectives."""
    memo: dict[tuple[int, int], T] = {}
    stack: list[tuple[Any, int, bool]] = [(formula, 0, False)]   # Any: by type(node)
    while stack:
        node, step, ready = stack.pop()
        key = (id(node), step)
        if key in memo:
            continue
        t = type(node)
        if t is Const:
            memo[key] = combine(node, ())
        elif t is Var:
            memo[key] = leaf(node.name, step)
        elif t is Next:
            if step:
                raise ValueError(f"X nested twice in {formula}")
            if ready:
                memo[key] = memo[(id(node.arg), 1)]
            else:
                stack += [(node, step, True), (node.arg, 1, False)]
        elif t not in _CONNECTIVES:
            raise ValueError(f"cannot evaluate {t.__name__} at one step")
        elif ready:
            memo[key] = combine(node, [memo[(id(c), step)] for c in node.children])
        else:
            stack.append((node, step, True))
            stack.extend((c, step, False) for c in node.children)
    return memo[(id(formula), 0)]


_CONNECTIVES = (Not, And, Or, Implies, Iff, Xor)


def evaluate_columns(formula: Formula, column: Callable[[str, int], np.ndarray], n: int) -> np.ndarray:
    """`formula` on n rows at once: ``column(name, step)`` is a bool array (step 0 now, 1 next)."""
    def combine(node: Any, vals: Sequence[np.ndarray]) -> np.ndarray:    # Any: by type(node)
        t = type(node)
        if t is Const:
            return np.full(n, bool(node.value))
        if t is Not:
            return ~vals[0]
        if t is And:
            return np.logical_and.reduce(vals) if vals else np.ones(n, bool)
        if t is Or:
            return np.logical_or.reduce(vals) if vals else np.zeros(n, bool)
        if t is Implies:
            return ~vals[0] | vals[1]
        if t is Iff:
            return vals[0] == vals[1]
        return vals[0] != vals[1]
    return np.asarray(_fold(formula, column, combine), dtype=bool)


class _Bdds:
    """A fresh `dd` manager (CUDD when present) over the game's variables, current
    (``c<k>``) and next (``n<k>``), with this module's translation of formulas."""

    def __init__(self, game: Game) -> None:
        try:
            from dd import cudd as backend
        except ImportError:
            from dd import autoref as backend
        self.game = game
        self.bdd = backend.BDD()
        names = game.inputs + game.outputs
        self.index = {v: k for k, v in enumerate(names)}
        self.bdd.declare(*itertools.chain.from_iterable((f"c{k}", f"n{k}") for k in range(len(names))))
        self.false: Bdd = self.bdd.false

    def current(self, v: str) -> str:
        return f"c{self.index[v]}"

    def following(self, v: str) -> str:
        return f"n{self.index[v]}"

    def formula(self, f: Formula) -> Bdd:
        bdd = self.bdd

        def combine(node: Any, vals: Sequence[Bdd]) -> Bdd:    # Any: by type(node)
            t = type(node)
            if t is Const:
                return bdd.true if node.value else bdd.false
            if t is Not:
                return ~vals[0]
            if t is And:
                return _reduce(vals, lambda a, b: a & b, bdd.true)
            if t is Or:
                return _reduce(vals, lambda a, b: a | b, bdd.false)
            if t is Implies:
                return ~vals[0] | vals[1]
            if t is Iff:
                return bdd.apply("<=>", vals[0], vals[1])
            return bdd.apply("^", vals[0], vals[1])
        return _fold(self.game.expand(f), lambda v, step: bdd.var(
            self.current(v) if step == 0 else self.following(v)), combine)

    def conjunction(self, conjuncts: Iterable[Conjunct]) -> Bdd:
        return _reduce([self.formula(c.formula) for c in conjuncts] or [self.formula(TRUE)],
                       lambda a, b: a & b, self.bdd.true)

    def cube(self, values: Mapping[str, bool], primed: bool = False) -> Bdd:
        name = self.following if primed else self.current
        return self.bdd.cube({name(v): b for v, b in values.items()})

    def let(self, values: Mapping[str, bool], u: Bdd) -> Bdd:
        return self.bdd.let(values, u) if values else u

    def support(self, u: Bdd) -> set[str]:
        return self.bdd.support(u)

    def count(self, u: Bdd, nvars: int) -> int:
        return 0 if u == self.bdd.false else int(self.bdd.count(u, nvars=nvars)) if nvars else 1

    def pick(self, u: Bdd, names: Sequence[str], primed: bool = False) -> dict[str, bool]:
        name = self.following if primed else self.current
        got = self.bdd.pick(u, care_vars=[name(v) for v in names])
        return {v: bool(got[name(v)]) for v in names}


def _reduce(vals: Iterable[T], op: Callable[[T, T], T], unit: T) -> T:
    """Balanced reduction (keeps intermediate BDDs small)."""
    vals = list(vals)
    if not vals:
        return unit
    while len(vals) > 1:
        vals = [op(vals[i], vals[i + 1]) if i + 1 < len(vals) else vals[i] for i in range(0, len(vals), 2)]
    return vals[0]
