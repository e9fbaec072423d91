"""Recovery transitions: strategies that return to the winning region after a sparse
violation of a safety assumption.

A winning strategy answers only the inputs the environment's safety allows; a sensor
glitch or another robot's slip gives an input it does not, and the executor then halts,
waits or searches (its ``resync`` policy). After slugs' ``--simpleRecovery`` and Ehlers and
Topcu, "Resilience to intermittent assumption violations in reactive synthesis", HSCC 2014,
the strategy here also answers such inputs where it can: for a reachable state and a
forbidden next input, the move of the strategy's own rings for that input (reach the
goal, else get closer, else wait while the environment misses a justice assumption:
`strategy.symbolic`, entries of goal j in order), determinized by the same stay-put
preference. Every entry leads into the winning region Z, so after the violation the
robot is in a winning state again, and the ordinary moves win from there as long as the
environment keeps its assumptions for long enough (violations are sparse). States that
only a recovery transition reaches are added, with their ordinary moves. Where no move of
the robot keeps its safety guarantees and lands in Z, there is no recovery transition.

The automaton file lists them in the optional top-level field ``"recovery"`` (README, "The
automaton file"): ``{"state": k, "inputs": {...}, "successor": t}`` for each, the inputs
being those of state t.
"""

import numpy as np

from ..bdd.minterms import keys_to_bits, minterm_keys
from ..strategy import SymbolicStrategy, automaton_dict, explicit_graph


class RecoveringStrategy(SymbolicStrategy):
    """A `SymbolicStrategy` with `recover[j]`, the moves of goal j for the inputs the
    environment's safety forbids, and `recover_advance[j]` (as `advance[j]`); the reachable
    states are explored with both."""

    def __init__(self, solution, prefer="stay"):
        super().__init__(solution, prefer=prefer)
        n = len(self.goals)
        self.recover = [self._goal_moves(j, legal=False) for j in range(n)]
        self.recover_advance = [self._advance(j, self.recover[j]) for j in range(n)]

    def step_relations(self, j):
        return self.advance[j] + self.recover_advance[j]


def recovery_automaton(solution, prefer="stay", stats=None):
    """The automaton dict (file format) of the realizable `solution`'s strategy with its
    recovery transitions in ``"recovery"``; `stats` (a dict) receives ``states``,
    ``transitions`` and ``recovery`` (their number)."""
    strategy = RecoveringStrategy(solution, prefer=prefer)
    strategy.compute_reachable()
    graph = explicit_graph(strategy)
    automaton = automaton_dict(graph, solution.game)
    automaton["recovery"] = recovery_entries(strategy, graph, automaton)
    if stats is not None:
        stats.update({"states": len(graph), "transitions": graph.transitions(),
                      "recovery": len(automaton["recovery"])})
    return automaton


def recovery_entries(strategy, graph, automaton):
    """The ``"recovery"`` list of `automaton`, built from `graph` (its `ExplicitGraph`)."""
    sg = strategy.sg
    cur, nxt = sg.x + sg.y, sg.xp + sg.yp
    n = len(strategy.goals)
    packed = np.packbits(graph.bits, axis=1)
    index = {(int(g), row.tobytes()): k for k, (g, row) in enumerate(zip(graph.goal, packed))}
    edges = set()
    for j in range(n):
        if strategy.reachable[j] == sg.bdd.false:
            continue
        for m, rel in strategy.recover_advance[j]:
            src, dst = minterm_keys(sg.backend, strategy.reachable[j] & rel, [cur, nxt])
            src = np.packbits(keys_to_bits(src, len(cur)), axis=1)
            dst = np.packbits(keys_to_bits(dst, len(nxt)), axis=1)
            t = (j + m) % n
            edges.update((index[(j, a.tobytes())], index[(t, b.tobytes())]) for a, b in zip(src, dst))
    states = automaton["states"]
    return [{"state": s, "inputs": dict(states[t]["inputs"]), "successor": t}
            for s, t in sorted(edges)]
