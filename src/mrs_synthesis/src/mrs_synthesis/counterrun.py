"""A counter-run: one short run of the environment's winning counter-strategy of a lost
GR(1) game, as a lasso of input/output valuations (or a finite run that ends where the
system has no legal move).

The environment's winning region is the complement of Z, the dual of the nested fixpoint
of Bloem, Jobstmann, Piterman, Pnueli, Sa'ar, "Synthesis of Reactive(1) designs", JCSS
78(3), 2012 (Sect. 3); its strategy is the counter-strategy of Könighofer, Hofferek,
Bloem, "Debugging formal specifications using simple counterstrategies", FMCAD 2009:

    W = mu W. \\/_j nu Y. /\\_i mu X. cpre_e( (~J_s^j | W') & Y' & (J_e^i | X') )

with ``cpre_e(T) = exists x'. rho_e & forall y'. (rho_s -> T)``: the environment picks a
legal next input such that every legal answer of the system gives a transition in T.
The iterates give the strategy: a state of outer rank r+1 (in ``W_r+1`` but not ``W_r``)
has a goal j whose Y it stays in; there the environment never lets the system meet
J_s^j (or it drops to rank r), and cycles through its own justice conditions i, for each
descending the X ladder of (r, j, i) until J_e^i is met. The system's answers in the run
stay in the system's safety-winning region when they can and keep each output when they
can ("stay put"): one of the many answers it could give; against every answer the
environment still wins.

The fixpoints use the solver's encoding (`solution.symbolic`); the run is then picked
explicitly one state at a time, so it costs a few BDD operations per step.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .bdd.encoding import Bdd, SymbolicGame
    from .solver import Solution

Memory = tuple[int, int, int]     # (rank r, goal j, assumption i) of the counter-strategy
Values = dict[str, bool]          # a valuation of (some of) the game's variables

# A run is cut after this many steps (a screen).
MAX_STEPS = 24


class CounterStrategy:
    """The dual fixpoint's iterates over the `SymbolicGame` of a solved, lost game.

    `ranks[r]` is ``(W_r, [(Y_j, [ladder_i, ...]) for each goal j])``, where ``ladder_i`` is
    the list of the mu X iterates (``ladder_i[0]`` FALSE) computed against ``W_r`` and the
    final ``Y_j``. `winning` is W, the environment's winning region.
    """

    def __init__(self, sg: SymbolicGame) -> None:
        self.sg = sg
        self.ops = sg.backend
        self.not_rho_s = ~sg.sys_safety
        self.ranks: list[tuple[Bdd, list[tuple[Bdd, list[list[Bdd]]]]]] = []
        self.winning = self._solve()

    def cpre(self, target: Bdd) -> Bdd:
        """States from which the environment forces a transition in `target` (x, y, x', y')."""
        sg = self.sg
        safe = self.ops.or_forall(self.not_rho_s, target, sg.yp)
        return self.ops.and_exists(sg.env_safety, safe, sg.xp)

    def _solve(self) -> Bdd:
        sg, bdd = self.sg, self.sg.bdd
        w = bdd.false
        while True:
            per_goal = [self._goal(js, w) for js in sg.sys_justice]
            self.ranks.append((w, per_goal))
            new = w
            for y, _ in per_goal:
                new = new | y
            if new == w:
                return w
            w = new

    def _goal(self, js: Bdd, w: Bdd) -> tuple[Bdd, list[list[Bdd]]]:
        """nu Y. /\\_i mu X. cpre_e((~js | w') & Y' & (je | X')): the final Y and its ladders."""
        sg, bdd = self.sg, self.sg.bdd
        avoid = ~js | sg.prime(w)
        y = bdd.true
        while True:
            stay = avoid & sg.prime(y)
            ladders: list[list[Bdd]] = []
            new_y = bdd.true
            for je in sg.env_justice:
                ladder = [bdd.false]
                while True:
                    x = self.cpre(stay & (je | sg.prime(ladder[-1])))
                    if x == ladder[-1]:
                        break
                    ladder.append(x)
                ladders.append(ladder)
                new_y = new_y & ladder[-1]
            if new_y == y:
                return y, ladders
            y = new_y

    def target(self, state: Bdd, memory: Memory | None) -> tuple[Bdd, Memory]:
        """The transition target from `state` (a BDD cube) and the new memory (r, j, i),
        given the memory of the previous step (or None)."""
        rank = next(r for r in range(len(self.ranks) - 1) if self._in(state, self.ranks[r + 1][0]))
        w, per_goal = self.ranks[rank]
        if memory and memory[0] == rank:
            _, j, i = memory
        else:
            j = next(j for j, (y, _) in enumerate(per_goal) if self._in(state, y))
            i = 0
        y, ladders = per_goal[j]
        ladder = ladders[i]
        k = next(k for k, x in enumerate(ladder) if self._in(state, x))
        sg = self.sg
        stay = (~sg.sys_justice[j] | sg.prime(w)) & sg.prime(y)
        return stay & (sg.env_justice[i] | sg.prime(ladder[k - 1])), (rank, j, i)

    def _in(self, state: Bdd, u: Bdd) -> bool:
        return (state & u) != self.sg.bdd.false


class CounterRun:
    """`steps`: the valuations (dicts over the game's variables) of the run, in order;
    `loop`: the step the last one returns to (a lasso), or None; `end`: ``"loop"``,
    ``"deadlock"`` (the system has no legal answer to the last inputs: the last step has
    inputs only), ``"no-initial"`` (no initial outputs at all) or ``"cut"``; `goal`: the
    system justice condition the loop never meets (an index), or None."""

    def __init__(self, steps: list[Values], loop: int | None, end: str, goal: int | None = None) -> None:
        self.steps, self.loop, self.end, self.goal = steps, loop, end, goal


def counter_run(solution: Solution, start: Mapping[str, bool]) -> CounterRun:
    """A `CounterRun` of the environment's counter-strategy in the lost `solution` from
    `start` (a dict: the initial inputs, and the outputs unless the system chooses them)."""
    sg = solution.symbolic
    strategy = CounterStrategy(sg)
    bdd = sg.bdd
    safe_states = safety_winning(sg)
    values = dict(start)
    if any(v not in values for v in sg.y):
        given = {v: values[v] for v in sg.x}
        init = _prefer(bdd, _let(bdd, given, sg.sys_init), _let(bdd, given, safe_states))
        outputs = _stay_put(bdd, init, {}, sg.y, sg.y)
        if outputs is None:
            return CounterRun([values], None, "no-initial")
        values.update(outputs)
    steps: list[Values] = []
    seen: dict[tuple[tuple[bool, ...], Memory | None], int] = {}
    memory: Memory | None = None
    while len(steps) < MAX_STEPS:
        key = (tuple(values[v] for v in sg.x + sg.y), memory)
        if key in seen:
            return CounterRun(steps, seen[key], "loop", memory[1])  # type: ignore[index]  # set after step 0
        seen[key] = len(steps)
        steps.append(dict(values))
        target, memory = strategy.target(bdd.cube(values), memory)
        safe = strategy.ops.or_forall(_let(bdd, values, strategy.not_rho_s), _let(bdd, values, target), sg.yp)
        x_next = bdd.pick(_let(bdd, values, sg.env_safety) & safe, care_vars=sg.xp)
        if x_next is None:
            raise AssertionError(f"counter-strategy: no input at step {len(steps) - 1} of a state in W")
        inputs = {v: x_next[p] for v, p in zip(sg.x, sg.xp)}
        legal = _prefer(bdd, _let(bdd, {**values, **x_next}, sg.sys_safety),
                        _let(bdd, x_next, sg.prime(safe_states)))
        y_next = _stay_put(bdd, legal, values, sg.y, sg.yp)
        if y_next is None:
            steps.append(inputs)
            return CounterRun(steps, None, "deadlock")
        moved = {**values, **x_next, **y_next}
        if _let(bdd, moved, sg.env_justice[memory[2]]) == bdd.true:
            memory = (memory[0], memory[1], (memory[2] + 1) % len(sg.env_justice))
        values = {**inputs, **{v: y_next[p] for v, p in zip(sg.y, sg.yp)}}
    return CounterRun(steps, None, "cut")


def safety_winning(sg: SymbolicGame) -> Bdd:
    """nu Z. cox(Z): the states from which the system keeps its safety forever (justice
    ignored); the run's system prefers to stay there, so that it loses for the reason
    the diagnosis names and not by a needless step into a trap."""
    ops, z = sg.backend, sg.bdd.true
    while True:
        new = ops.or_forall(~sg.env_safety, ops.and_exists(sg.sys_safety, sg.prime(z), sg.yp), sg.xp) & z
        if new == z:
            return z
        z = new


def _prefer(bdd: Any, legal: Bdd, preferred: Bdd) -> Bdd:
    """`legal & preferred` if that is not FALSE, else `legal`."""
    both = legal & preferred
    return both if both != bdd.false else legal


def _let(bdd: Any, values: Mapping[str, bool], u: Bdd) -> Bdd:
    """`u` with the variables of `values` fixed (`values` may be empty)."""
    return bdd.let(values, u) if values else u


def _stay_put(bdd: Any, legal: Bdd, values: Mapping[str, bool], names: Sequence[str],
              chosen: Sequence[str]) -> Values | None:
    """An assignment of the variables `chosen` (the copies of `names`) satisfying `legal`,
    keeping each at its value in `values` when it can; None if `legal` is FALSE."""
    if legal == bdd.false:
        return None
    for v, c in zip(names, chosen):
        keep = legal & (bdd.var(c) if values.get(v, False) else ~bdd.var(c))
        if keep != bdd.false:
            legal = keep
    return bdd.pick(legal, care_vars=list(chosen))
