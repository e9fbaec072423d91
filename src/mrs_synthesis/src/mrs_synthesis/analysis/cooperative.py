"""A cooperative strategy: how the robot would play if its environment helped, for
debugging an unrealizable specification.

The cooperative region C is the set of states from which *some* run keeps both safeties
and meets every justice assumption and every goal infinitely often (`common.fair_states`
on the joint moves rho_e & rho_s), the "cooperative" level of Bloem, Ehlers, Könighofer,
"Cooperative reactive synthesis", ATVA 2015 (slugs' ``--cooperativeGR1Strategy`` is a
different thing: a *winning* strategy that also helps the environment). The strategy
cycles through the goals, the robot's goals then the environment's justice assumptions,
each met in turn as a realizable strategy's goal counter does. For goal k its rings are
the joint distances to a move that meets J_k inside C: ``D_0`` empty, ``D_r+1 = D_r |
EX((J_k & C') | D_r')``. In a state and for each next input the environment's safety
allows, the robot's answer is the first that applies:

1. a move that meets goal k and stays in C, else one into the lowest ring D_r (closer to
   the goal, if the environment goes on helping);
2. else a move into C (the environment has left the way to the goal);
3. else a move into the states with a run that keeps both safeties for ever;
4. else any move that keeps the robot's safety guarantees; none: no successor there
   (the environment has won).

Ties are broken by the stay-put preference of `strategy.symbolic`. The result is an
automaton in the file format with ``"cooperative": true`` and goal indices into the robot's
goals followed by the environment's justice assumptions; it is not a winning strategy (a
`verify` check fails where the environment does not cooperate), but `interesting` finds a
run of it on which the environment helps and every goal is met.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..strategy import SymbolicStrategy, automaton_dict, explicit_graph
from ..strategy.symbolic import determinize, resolve_preference
from .common import fair_states, gr1_initial

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd, SymbolicGame
    from ..strategy.explicit import ExplicitGraph


class CooperativeStrategy(SymbolicStrategy):
    """The cooperative strategy of a `SymbolicGame` `sg` under semantics `init`: the
    attributes of `SymbolicStrategy` (`moves`, `advance`, `initial`, `reachable`), goals
    being the system's justice conditions followed by the environment's; `region` is C."""

    def __init__(self, sg: SymbolicGame, init: str = "default", prefer: str | None = "stay") -> None:
        self.solution = None  # type: ignore[assignment]  # no Solution: the moves are built here
        self.sg = sg
        self.prefer = resolve_preference(prefer, sg.game) if prefer else prefer
        self.reachable = None
        bdd = sg.bdd
        goals = [g for g in sg.sys_justice + sg.env_justice if g != bdd.true] or [bdd.true]
        self.goals = goals
        self.joint = sg.env_safety & sg.sys_safety
        self.region = fair_states(sg, self.joint, goals)
        self.safe = fair_states(sg, self.joint, [])
        self.moves = [self._cooperative_moves(goal) for goal in goals]
        self.advance = [self._advance(k) for k in range(len(goals))]
        self.initial = self._cooperative_initial(init)

    def _rings(self, goal: Bdd) -> list[Bdd]:
        """[D_1, D_2, ...]: states within r joint moves of meeting `goal` inside C."""
        sg, ops = self.sg, self.sg.backend
        target = goal & sg.prime(self.region)
        rings: list[Bdd] = []
        d = sg.bdd.false
        while True:
            new = ops.and_exists(self.joint, target | sg.prime(d), sg.xp + sg.yp) & self.region
            if new == d:
                return rings
            rings.append(new)
            d = new

    def _cooperative_moves(self, goal: Bdd) -> Bdd:
        sg, ops = self.sg, self.sg.backend
        rho = sg.sys_safety
        entries = [rho & goal & sg.prime(self.region)]
        entries += [rho & sg.prime(d) for d in self._rings(goal)]
        entries += [rho & sg.prime(self.region), rho & sg.prime(self.safe), rho]
        covered, moves = sg.bdd.false, sg.bdd.false
        for entry in entries:
            cases = ops.exist(sg.yp, entry) & ~covered
            moves |= cases & entry
            covered |= cases
        moves &= sg.env_safety
        return determinize(sg, moves, self._preferences()) if self.prefer else moves

    def _cooperative_initial(self, init: str) -> Bdd:
        """Robotics: every initial state; default: per admissible initial input, outputs in
        C, else in the safe states, else any (then each output false where possible)."""
        sg, ops = self.sg, self.sg.backend
        start = gr1_initial(sg)
        if init == "robotics":
            return start
        chosen, covered = sg.bdd.false, sg.bdd.false
        for prefer in (self.region, self.safe, sg.bdd.true):
            cases = start & prefer & ~covered
            chosen |= cases
            covered |= ops.exist(sg.y, cases)
        for name in sg.y:
            low = chosen & ~sg.bdd.var(name)
            chosen = (chosen & ~ops.exist(sg.y, low)) | low
        return chosen


def cooperative_automaton(sg: SymbolicGame, init: str = "default", prefer: str | None = "stay",
                          stats: dict[str, Any] | None = None) -> tuple[dict[str, Any], ExplicitGraph]:
    """(the cooperative strategy's automaton dict, with ``"cooperative": true``, and its
    `ExplicitGraph`); `stats` (a dict) receives ``states``, ``transitions``,
    ``cooperative_states`` (initial states inside C)."""
    strategy = CooperativeStrategy(sg, init, prefer)
    strategy.compute_reachable()
    graph = explicit_graph(strategy)
    automaton = automaton_dict(graph, sg.game)
    automaton["cooperative"] = True
    if stats is not None:
        stats.update({"states": len(graph), "transitions": graph.transitions(),
                      "helped_start": strategy.initial & strategy.region != sg.bdd.false})
    return automaton, graph
