"""Well-separation: can the robot force its environment to break an assumption?

After Maoz and Ringert, "On well-separation of GR(1) specifications", ESEC/FSE 2016: a
specification is well-separated when the system cannot force the environment to violate
its assumptions; one that is not can be "realized" by a strategy that makes the
environment (a sensor, another robot) fail and then never does its job. As in their check
for systems that keep the specification's safety, the system here must keep its initial and
safety guarantees; its justice guarantees do not matter.

The states from which the system forces a violation are the winning region of the game
whose only system goal is FALSE (`solver.solve`): with the goal unreachable, the system
wins exactly when the environment has no legal move (it would break a safety assumption)
or misses one of its justice assumptions for ever, which is the environment's
generalized Büchi objective, dualised. Its rings give the forcing strategy (`strategy`,
played from a state), and deletion over the assumptions (as for unrealizable cores in
`diagnose`) gives a minimal set of assumptions the robot can still force to fail from
that state (the paper's non-well-separated core; the criterion is monotone, fewer
assumptions leave the robot fewer ways to force a failure).

Beyond the paper: "realizable only by breaking" solves the game again with the system kept
to the environment's region E (the complement): a move may leave E only when no move
stays in it. A robot realizable but not in that game wins only by breaking an assumption.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..solver import solve
from ..strategy import SymbolicStrategy
from .common import (
    MAX_STEPS,
    Run,
    conjunct_label,
    count,
    gr1_initial,
    let,
    path_to,
    primed_values,
    reachable,
    state_vars,
)

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd, SymbolicGame
    from ..game import Game
    from ..solver import Solution
    from .common import Encoded, Member, State


@dataclass
class Separation:
    """The outcome of `separation`; `lines()` is the text.

    `starts`/`initial` and `forced`/`reachable`: initial and reachable states from which
    the robot can force a violation, of all such states; `core`: the minimal set of
    assumptions (`Member`s) it forces from the witness state; `run`: the `Run` showing how
    (from an initial state, through `prefix` steps, to the witness); `only_by_breaking`:
    True when the robot is realizable but not when kept from breaking (None: not asked);
    `contradiction`: initial assumptions that contradict each other (then nothing else)."""

    robot: str
    well_separated: bool
    starts: int = 0
    initial: int = 0
    forced: int = 0
    reachable: int = 0
    core: list[Member] = field(default_factory=list)
    run: Run = None  # type: ignore[assignment]  # set when not well-separated
    prefix: int = 0
    only_by_breaking: bool | None = None
    contradiction: list[Member] = field(default_factory=list)
    stats: dict[str, Any] = field(default_factory=dict)

    def lines(self, game: Game) -> list[str]:
        r = self.robot
        if self.contradiction:
            return ["well-separation: NOT well-separated: the initial assumptions contradict each "
                    "other, so every run breaks one:"] + [f"  {m}" for m in self.contradiction]
        if self.well_separated:
            return [f"well-separation: well-separated: {r} cannot force its environment to break an "
                    f"assumption from any of its {self.reachable} reachable states"]
        lines = [f"well-separation: NOT well-separated: {r} can force its environment to break an "
                 f"assumption from {self.starts} of {self.initial} initial states and from "
                 f"{self.forced} of {self.reachable} reachable states"]
        if self.only_by_breaking:
            lines.append(f"  {r} is realizable only because it can: kept to states from which its "
                         "environment can keep every assumption, it is unrealizable")
        elif self.only_by_breaking is False:
            lines.append(f"  {r} is realizable without breaking them too (kept to states from which its "
                         "environment can keep every assumption)")
        lines.append("  assumptions involved (a minimal core: without any one of them the robot cannot "
                     "force a violation from the state marked below):")
        lines += [f"    {m}" for m in self.core]
        lines.append("  how (the robot's forcing strategy; the environment keeps its assumptions while "
                     "it can):")
        lines += ["    " + line for line in self.run.lines(game)]
        return lines


def forcing_game(enc: Encoded, members: list[Member] | None = None) -> SymbolicGame:
    """The variant of `enc` whose only goal is FALSE, with the assumptions `members`."""
    return enc.variant(members, sys_justice=[enc.sg.bdd.false])


def forcing_region(enc: Encoded, members: list[Member] | None = None) -> Solution:
    """The solved forcing game: `winning` is the set of states from which the system forces
    the environment to break one of the assumptions `members` (None: all)."""
    return solve(forcing_game(enc, members), init="default")


def well_separation(enc: Encoded, init: str = "default", realizable: bool | None = None) -> Separation:
    """The `Separation` of the game encoded in `enc` (a `common.Encoded`) under `init`.

    `realizable`: the game's verdict, when known; the "only by breaking" check runs for a
    realizable game that is not well-separated."""
    t0 = time.perf_counter()
    sg = enc.sg
    bdd = sg.bdd
    result = Separation(enc.game.name, True)
    if sg.env_init == bdd.false:
        result.well_separated = False
        result.contradiction = _initial_contradiction(enc)
        return result
    forcing = forcing_region(enc)
    z = forcing.winning
    start = gr1_initial(sg)
    reach, layers = reachable(sg, start)
    result.initial, result.starts = count(sg, start), count(sg, start & z)
    result.reachable, result.forced = count(sg, reach), count(sg, reach & z)
    result.well_separated = result.forced == 0
    if not result.well_separated:
        prefix: list[State] = path_to(sg, layers, z)  # type: ignore[assignment]  # z meets `reach`
        witness = prefix[-1]
        result.core = force_core(enc, bdd.cube(witness))
        run = forcing_run(forcing, witness)
        _prepend(run, prefix[:-1], enc.game.name)
        result.run, result.prefix = run, len(prefix) - 1
        if realizable is None:
            realizable = solve(sg, init=init, early=True).realizable
        if realizable:
            result.only_by_breaking = not honest_realizable(enc, z, init)
    result.stats["separation_s"] = time.perf_counter() - t0
    return result


def force_core(enc: Encoded, state: Bdd) -> list[Member]:
    """A minimal list of assumption `Member`s that the robot can still force to fail from
    `state` (a BDD cube), by deletion in source order."""
    core = list(enc.assumptions)
    for member in list(core):
        trial = [m for m in core if m is not member]
        if set(member.parts()) <= {"env_init"}:
            core = trial            # the forcing game has no initial condition: no effect
            continue
        if forcing_region(enc, trial).winning & state != enc.sg.bdd.false:
            core = trial
    return core


def honest_realizable(enc: Encoded, z: Bdd, init: str) -> bool:
    """Whether the game is realizable with the system kept to E = ~z (the states from
    which the environment can keep every assumption): it may leave E, initially or by a
    move, only where no choice stays in E."""
    sg, ops = enc.sg, enc.sg.backend
    e = ~z
    rho = sg.sys_safety
    can_stay = ops.and_exists(rho, sg.prime(e), sg.yp)
    start_in_e = ops.exist(sg.y, sg.sys_init & e)
    honest = enc.variant(sys_init=sg.sys_init & (e | ~start_in_e),
                         sys_safety=rho & (sg.prime(e) | ~can_stay))
    return solve(honest, init=init, early=True).realizable


def forcing_run(forcing: Solution, start: State) -> Run:
    """The `Run` of the forcing strategy of the solved forcing game from `start` (a state
    in its winning region): each step the environment picks an input its safety allows,
    one that meets its next justice assumption when it can, else one that keeps its
    inputs; the run ends where no input is allowed, or loops where a justice assumption
    never holds."""
    sg = forcing.symbolic
    bdd = sg.bdd
    moves = SymbolicStrategy(forcing, partial=True).moves[0]
    justice = sg.env_justice
    values, k = dict(start), 0
    seen: dict[tuple[tuple[bool, ...], int], int] = {}
    steps: list[State] = []
    names = state_vars(sg)
    while len(steps) < MAX_STEPS:
        key = (tuple(values[v] for v in names), k)
        if key in seen:
            return _closed(sg, steps, seen[key])
        seen[key] = len(steps)
        steps.append(values)
        here = let(bdd, values, moves)
        if here == bdd.false:
            return Run(steps, end="deadlock", final=_no_input(forcing.game, sg, values))
        nxt = _env_choice(sg, here, let(bdd, values, justice[k]), values)
        if let(bdd, {**values, **nxt}, justice[k]) == bdd.true:
            k = (k + 1) % len(justice)
        values = {v: nxt[p] for v, p in sg.to_next.items()}
    return Run(steps, end="cut")


def _env_choice(sg: SymbolicGame, here: Bdd, meets: Bdd, values: State) -> State:
    """The next valuation (over x', y') of a step: meeting the justice `meets` if possible,
    then keeping each input as it is if possible."""
    bdd = sg.bdd
    legal = here & meets if here & meets != bdd.false else here
    for v in sg.x:
        p = sg.to_next[v]
        keep = legal & (bdd.var(p) if values[v] else ~bdd.var(p))
        if keep != bdd.false:
            legal = keep
    return bdd.pick(legal, care_vars=sg.xp + sg.yp)


def _closed(sg: SymbolicGame, steps: list[State], loop: int) -> Run:
    """A lasso back to step `loop`, naming the justice assumptions its loop never meets."""
    bdd = sg.bdd
    game = sg.game
    cycle = steps[loop:] + [steps[loop]]
    moves = [{**a, **primed_values(sg, b)} for a, b in zip(cycle, cycle[1:])]
    missed = [c for c, je in zip(game.env_justice, sg.env_justice)
              if not any(let(bdd, m, je) == bdd.true for m in moves)]
    names = ", ".join(conjunct_label(c) for c in missed) or "a justice assumption"
    return Run(steps, loop, "loop", closing=f"the environment never meets {names}")


def _no_input(game: Game, sg: SymbolicGame, values: State) -> str:
    """The text of a step in which no input is allowed: a minimal set of safety
    assumptions that together forbid every input, by deletion."""
    bdd = sg.bdd
    parts = [(c, let(bdd, values, sg.formula_bdd(c.formula))) for c in game.env_safety]
    core = list(parts)
    for item in list(core):
        trial = [p for p in core if p is not item]
        both = bdd.true
        for _, u in trial:
            both &= u
        if both == bdd.false:
            core = trial
    named = ", ".join(conjunct_label(c) for c, _ in core)
    return f"no inputs keep the assumptions {named}"


def _prepend(run: Run, prefix: list[State], robot: str) -> None:
    """Put the path `prefix` (states) in front of `run` and mark where forcing starts."""
    if not prefix:
        run.notes = [f"{robot} forces from here"] + run.notes
        return
    run.steps[:0] = prefix
    if run.loop is not None:
        run.loop += len(prefix)
    run.notes = [""] * len(prefix) + [f"{robot} forces from here"] + run.notes[1:]


def _initial_contradiction(enc: Encoded) -> list[Member]:
    """A minimal list of initial-assumption `Member`s whose conjunction is FALSE."""
    sg = enc.sg
    core = [m for m in enc.assumptions if "env_init" in m.parts()]
    for member in list(core):
        trial = [m for m in core if m is not member]
        u = sg.bdd.true
        for b in enc.env_parts(trial)["env_init"]:
            u &= b
        if u == sg.bdd.false:
            core = trial
    return core
