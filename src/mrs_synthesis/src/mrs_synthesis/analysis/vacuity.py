"""Vacuity: guarantees that hold whatever the robot does, and goals that no run keeping
the assumptions meets.

A requirement is vacuous when it is satisfied for a trivial reason (Kupferman and Vardi,
"Vacuity detection in temporal model checking", STTT 4(2), 2003; for GR(1) specifications
Maoz and Shalom, "Inherent vacuity for GR(1) specifications", ESEC/FSE 2021). Two kinds
are found here, on the game's BDDs:

- *Guarantees that hold whatever the robot does*: in every run in which the environment
  keeps its assumptions and the robot its other guarantees. An initial guarantee is
  implied by the other initial conditions; a safety guarantee by both safeties without it,
  on every transition from a state reachable without it; a justice guarantee ``GF j``
  holds when no reachable cycle that meets every justice assumption avoids j (the
  generalized Büchi fixpoint `common.fair_states` on the transitions that miss j is empty
  there). The conjuncts that only define a rewrite's monitor variables (``X m <-> ..``)
  are not checked: a guarantee is vacuous when each of its other conjuncts is.
- *Goals the environment can never let the robot reach except by breaking an
  assumption*: a justice guarantee that no run from an initial state meets infinitely
  often while it keeps both safeties and meets every justice assumption, even with the
  environment's help (`fair_states` of the joint moves; Bloem, Ehlers, Könighofer,
  "Cooperative reactive synthesis", ATVA 2015, call this the cooperative level). A robot
  with such a goal is unrealizable, or realizable only by breaking an assumption.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..logic.formula import variables
from .common import fair_states, gr1_initial, reachable

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd
    from ..game import Conjunct, Game
    from .common import Encoded, Member


@dataclass
class Vacuity:
    """The outcome of `vacuity`: `trivial` (guarantee `Member`s that hold whatever the robot
    does), `unreachable` (justice conjuncts no run keeping the assumptions meets),
    `together` (False when each goal can be met but not all in one run), `no_start` (no
    initial state: nothing else is computed)."""

    robot: str
    goals: int = 0
    no_start: bool = False
    trivial: list[Member] = field(default_factory=list)
    unreachable: list[Conjunct] = field(default_factory=list)
    together: bool = True
    stats: dict[str, Any] = field(default_factory=dict)

    def lines(self) -> list[str]:
        if self.no_start:
            return ["vacuity: no state satisfies both initial conditions, so every requirement "
                    "holds vacuously (see the diagnosis)"]
        lines = ["vacuity:"]
        if self.trivial:
            lines.append("  guarantees that hold whatever the robot does (while the environment keeps its "
                         "assumptions and the robot its other guarantees):")
            lines += [f"    {m}" for m in self.trivial]
        else:
            lines.append("  no guarantee holds whatever the robot does")
        if not self.goals:
            lines.append("  there are no goals (justice guarantees)")
        elif self.unreachable:
            lines.append("  goals no run keeping every assumption meets (met only when the environment "
                         "breaks one):")
            lines += [f"    {c.where()}: {c.text}" for c in self.unreachable]
        elif not self.together:
            lines.append("  each goal is met in some run that keeps every assumption, but no such run "
                         "meets them all")
        else:
            lines.append("  every goal is met in some run that keeps every assumption")
        return lines


def vacuous_requirements(enc: Encoded) -> Vacuity:
    """The `Vacuity` of the game encoded in `enc` (a `common.Encoded`)."""
    t0 = time.perf_counter()
    sg = enc.sg
    result = Vacuity(enc.game.name, len(enc.game.sys_justice))
    if gr1_initial(sg) == sg.bdd.false:
        result.no_start = True
        return result
    trans = sg.env_safety & sg.sys_safety
    reach, _ = reachable(sg, gr1_initial(sg), trans)
    for member in enc.guarantees:
        checked = [(p, c) for p, c in member.conjuncts if not defines_monitor(enc.game, p, c)]
        if checked and all(_holds(enc, member, p, c, reach) for p, c in checked):
            result.trivial.append(member)
    start = gr1_initial(sg)
    goals = [(c, enc.bdd(c)) for c in enc.game.sys_justice]
    for c, goal in goals:
        if fair_states(sg, trans, sg.env_justice + [goal]) & start == sg.bdd.false:
            result.unreachable.append(c)
    if goals and not result.unreachable:
        every = sg.env_justice + [g for _, g in goals]
        result.together = fair_states(sg, trans, every) & start != sg.bdd.false
    result.stats["vacuity_s"] = time.perf_counter() - t0
    return result


def defines_monitor(game: Game, part: str, conjunct: Conjunct) -> bool:
    """Whether a conjunct of a rewrite only defines monitor variables: a safety conjunct
    with a monitor variable under X, an initial one over monitor variables only."""
    if conjunct.origin != "rewrite":
        return False
    now, nxt = variables(game.expand(conjunct.formula))
    aux = set(game.auxiliary)
    if part == "sys_safety":
        return bool(nxt & aux)
    return part == "sys_init" and bool(now) and now <= aux


def _holds(enc: Encoded, member: Member, part: str, conjunct: Conjunct, reach: Bdd) -> bool:
    """Whether `conjunct` (of guarantee `member`) holds whatever the robot does."""
    sg, bdd = enc.sg, enc.sg.bdd
    c = enc.bdd(conjunct)
    if part == "sys_init":
        return sg.env_init & _sys_init_without(enc, member) & ~c == bdd.false
    if part == "sys_safety":
        trans = sg.env_safety & enc.sys_safety_without([member])
        if trans & ~c == bdd.false:
            return True
        start = sg.env_init & _sys_init_without(enc, member)
        reach_without, _ = reachable(sg, start, trans)
        return reach_without & trans & ~c == bdd.false
    avoid = sg.env_safety & sg.sys_safety & ~c
    return fair_states(sg, avoid, sg.env_justice) & reach == bdd.false


def _sys_init_without(enc: Encoded, member: Member) -> Bdd:
    own = {id(x) for _, x in member.conjuncts}
    u = enc.sg.bdd.true
    for x in enc.game.sys_init:
        if id(x) not in own:
            u &= enc.bdd(x)
    return u

