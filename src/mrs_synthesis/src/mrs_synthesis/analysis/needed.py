"""Which assumptions a realizable robot needs, and which only make its strategy faster.

After slugs' ``--analyzeAssumptions`` (Ehlers and Raman, "Low-effort specification
debugging and analysis", SYNT 2014): each assumption (one user formula, all its GR(1)
conjuncts together) is dropped in turn and the game solved again (`solver.solve`).

- *needed*: without it the robot is unrealizable;
- *helps*: not needed, but without it the strategy is slower: from some state the robot
  can reach while it wins (by moves that keep both safeties and stay in the winning region
  Z: the states of slugs' "most general" winning strategy, whatever choices a strategy
  makes) the reactive distance to a goal grows, or the state is no longer winning. The
  reactive distance of a state to goal j is its ring in the least fixpoint Y of the GR(1)
  fixpoint (Bloem, Jobstmann, Piterman, Pnueli, Sa'ar, JCSS 2012, Sect. 5): the number of
  moves that bring the robot closer to the goal, each of which may wait while the
  environment misses one of its justice assumptions.
  Dropping an assumption only strengthens the environment, so rings only shrink and
  distances only grow;
- *widens*: neither, but more states are winning with it (none of those reachable states);
- *not needed*: the same winning states and distances without it.

A solve stops as soon as the verdict is lost (`solver.solve(early=True)`); an initial
assumption needs no solve at all (the fixpoints do not read it: only the initial condition
is checked again on the same winning states).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..solver import initial_condition_holds, solve
from .common import conjunct_label, count, reachable

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd
    from ..game import Game
    from ..solver import Solution
    from ..solver.gr1 import Ring
    from .common import Encoded, Member

# (goal index, distance with, distance without (None: some state loses), states farther)
Slower = tuple[int, "int | None", "int | None", int]

SAME = "the same winning states and distances without it"


@dataclass
class Use:
    """What one assumption (`member`) is for: `kind` one of ``needed``, ``helps``,
    ``widens``, ``not needed``; `detail` in words; `slower` [(goal index, distance with,
    distance without (None: some state loses), states farther)]."""

    member: Member
    kind: str
    detail: str
    slower: list[Slower] = field(default_factory=list)


@dataclass
class Needed:
    """The outcome of `needed_assumptions`; `lines()` is the text."""

    robot: str
    realizable: bool
    uses: list[Use] = field(default_factory=list)
    stats: dict[str, Any] = field(default_factory=dict)

    def lines(self) -> list[str]:
        if not self.realizable:
            return [f"assumptions needed: {self.robot} is unrealizable, so every assumption can be "
                    "dropped with the verdict unchanged (see the weakened assumptions)"]
        if not self.uses:
            return ["assumptions needed: there are no assumptions"]
        needed = sum(u.kind == "needed" for u in self.uses)
        lines = [f"assumptions needed: {needed} of {len(self.uses)} (the others can be dropped with "
                 "the verdict unchanged):"]
        lines += [f"  {u.member}: {u.kind}: {u.detail}" for u in self.uses]
        return lines


def needed_assumptions(enc: Encoded, init: str = "default", solution: Solution | None = None) -> Needed:
    """The `Needed` of the game encoded in `enc` (a `common.Encoded`) under `init`;
    `solution`: its solution, when already solved (on `enc.sg`)."""
    t0 = time.perf_counter()
    sg = enc.sg
    ref = solution if solution is not None else solve(sg, init=init)
    result = Needed(enc.game.name, ref.realizable)
    if not ref.realizable:
        return result
    reach, _ = reachable(sg, ref.initial, sg.env_safety & sg.sys_safety & sg.prime(ref.winning))
    for member in enc.assumptions:
        rest = [m for m in enc.assumptions if m is not member]
        variant = enc.variant(rest)
        if set(member.parts()) <= {"env_init"}:
            # the fixpoints do not read the initial condition: same winning states, same rings
            needed = not initial_condition_holds(variant, ref.winning, init)
            result.uses.append(Use(member, "needed", f"without it {enc.game.name} is unrealizable")
                               if needed else Use(member, "not needed", SAME))
            continue
        without = solve(variant, init=init, early=True)   # complete when realizable
        result.uses.append(_use(enc, member, ref, without, reach))
    result.stats["needed_s"] = time.perf_counter() - t0
    return result


def _use(enc: Encoded, member: Member, ref: Solution, without: Solution, reach: Bdd) -> Use:
    sg, game = enc.sg, enc.game
    if not without.realizable:
        return Use(member, "needed", f"without it {game.name} is unrealizable")
    slower: list[Slower] = []
    states = reach
    # (1) both solutions are realizable, so complete: their goals are set
    for j in range(len(game.sys_justice)):
        before = worst_distance(ref.goals[j].rings, states)  # type: ignore[index]  # (1)
        after = worst_distance(without.goals[j].rings, states)  # type: ignore[index]  # (1)
        farther = count(sg, states & farther_states(ref.goals[j].rings, without.goals[j].rings))  # type: ignore[index]
        if farther:
            slower.append((j, before, after, farther))
    if slower:
        return Use(member, "helps", "without it " + "; ".join(
            _slower_text(game, j, before, after, farther, count(sg, reach))
            for j, before, after, farther in slower), slower)
    lost = count(sg, ref.winning & ~without.winning)
    if lost:
        return Use(member, "widens", f"without it {lost} winning states lose, none of them reachable "
                   "while the robot wins")
    return Use(member, "not needed", SAME)


def _slower_text(game: Game, j: int, before: int | None, after: int | None, farther: int, total: int) -> str:
    goal = conjunct_label(game.sys_justice[j])
    if after is None:
        return f"{farther} of the {total} reachable winning states lose or are farther from {goal}"
    if after == before:
        return (f"{farther} of {total} reachable winning states are farther from {goal} "
                f"(the farthest still at most {before} steps)")
    return (f"the reactive distance to {goal} grows from at most {before} to at most {after} "
            f"({farther} of {total} reachable winning states farther)")


def worst_distance(rings: list[Ring], states: Bdd) -> int | None:
    """The largest reactive distance of `states` to the goal of `rings` (the
    `GoalIterates.rings` of a solution): the least r with `states` inside Y_r; None when
    some state is not in the last Y (it does not win)."""
    for r, (y, _) in enumerate(rings):
        if r and states & ~y == states.bdd.false:
            return r
    return None


def farther_states(rings: list[Ring], other: list[Ring]) -> Bdd:
    """The states whose reactive distance in `other` rings is larger than in `rings`
    (or that win in `rings` only): the union over r of Y_r minus Y'_r."""
    far = rings[0][0].bdd.false
    for r, (y, _) in enumerate(rings):
        y_other = other[min(r, len(other) - 1)][0]
        far = far | (y & ~y_other)
    return far
