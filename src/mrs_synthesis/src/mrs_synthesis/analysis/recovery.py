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

The automaton file lists them in the optional top-level field ``"recovery"`` (docs/automaton.md, "The
automaton file"): ``{"state": k, "inputs": {...}, "successor": t}`` for each, the inputs
being those of state t.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..bdd.minterms import keys_to_bits, minterm_keys
from ..errors import MrsError
from ..strategy import SymbolicStrategy, automaton_dict, explicit_graph
from ..strategy.symbolic import determinize

if TYPE_CHECKING:
    from ..bdd.encoding import Bdd
    from ..solver import Solution
    from ..strategy.explicit import ExplicitGraph

# Recovery transitions beyond this many are refused (a list in the file: some 60 bytes
# each); games with many inputs, most of them forbidden in most states, have millions.
MAX_RECOVERY = 1_000_000


class RecoveringStrategy(SymbolicStrategy):
    """A `SymbolicStrategy` with `recover[j]`, the moves of goal j for the inputs the
    environment's safety forbids, and `recover_advance[j]` (as `advance[j]`), both from
    the reachable states only; the reachable states include those that recovery moves
    reach (and their ordinary successors), found in rounds by `compute_reachable`."""

    def __init__(self, solution: Solution, prefer: str | None = "stay") -> None:
        super().__init__(solution, prefer=prefer)
        n = len(self.goals)
        self.forbidden = [self._goal_moves(j, legal=False, choose=False) for j in range(n)]
        self.recover: list[Bdd] = None  # type: ignore[assignment]  # set by compute_reachable
        self.recover_advance: list[list[tuple[int, Bdd]]] = None  # type: ignore[assignment]  # as recover

    def compute_reachable(self, start: list[Bdd] | None = None) -> list[Bdd]:
        """The reachable states (ordinary and recovery moves from `initial`); each round
        chooses the recovery moves of the states reached so far (determinized only there,
        which is what keeps it cheap) and adds the ordinary closure of their targets."""
        sg, ops = self.sg, self.sg.backend
        n, false = len(self.goals), sg.bdd.false
        reach = super().compute_reachable(start)
        done, self.recover = [false] * n, [false] * n
        while True:
            todo = [reach[j] & ~done[j] for j in range(n)]
            if all(t == false for t in todo):
                break
            start = list(reach)
            for j in range(n):
                if todo[j] == false:
                    continue
                moves = determinize(sg, self.forbidden[j] & todo[j], self._preferences())
                self.recover[j] |= moves
                done[j] |= todo[j]
                check_recovery_count(self)
                for m, rel in self._advance(j, moves):
                    start[(j + m) % n] |= sg.unprime(ops.and_exists(todo[j], rel, sg.x + sg.y))
            reach = super().compute_reachable(start)
        self.recover_advance = [self._advance(j, self.recover[j]) for j in range(n)]
        return reach

    def recovery_count(self) -> int:
        """The number of recovery transitions (reachable state, forbidden input) so far."""
        sg = self.sg
        nvars = 2 * len(sg.x) + len(sg.y)
        return int(sum(sg.bdd.count(sg.backend.exist(sg.yp, r), nvars) for r in self.recover
                       if r != sg.bdd.false))


def recovery_automaton(solution: Solution, prefer: str | None = "stay",
                       stats: dict[str, Any] | None = None) -> dict[str, Any]:
    """The automaton dict (file format) of the realizable `solution`'s strategy with its
    recovery transitions in ``"recovery"``; `stats` (a dict) receives ``states``,
    ``transitions`` and ``recovery`` (their number). More than `MAX_RECOVERY` recovery
    transitions are refused (an `MrsError`)."""
    strategy = RecoveringStrategy(solution, prefer=prefer)
    strategy.compute_reachable()
    graph = explicit_graph(strategy)
    automaton = automaton_dict(graph, solution.game)
    automaton["recovery"] = recovery_entries(strategy, graph, automaton)
    if stats is not None:
        stats.update({"states": len(graph), "transitions": graph.transitions(),
                      "recovery": len(automaton["recovery"])})
    return automaton


def check_recovery_count(strategy: RecoveringStrategy) -> int:
    """Raise an `MrsError` when the strategy has more than `MAX_RECOVERY` recovery moves."""
    count = strategy.recovery_count()
    if count > MAX_RECOVERY:
        raise MrsError(f"{strategy.sg.game.name}: the automaton would have at least {count} "
                       f"recovery transitions (at most {MAX_RECOVERY} are listed): most of its "
                       "inputs break a safety assumption in most states")
    return count


def recovery_entries(strategy: RecoveringStrategy, graph: ExplicitGraph,
                     automaton: dict[str, Any]) -> list[dict[str, Any]]:
    """The ``"recovery"`` list of `automaton`, built from `graph` (its `ExplicitGraph`)."""
    sg = strategy.sg
    cur, nxt = sg.x + sg.y, sg.xp + sg.yp
    n = len(strategy.goals)
    packed = np.packbits(graph.bits, axis=1)
    index = {(int(g), row.tobytes()): k for k, (g, row) in enumerate(zip(graph.goal, packed))}
    edges: set[tuple[int, int]] = set()
    for j in range(n):
        if strategy.reachable[j] == sg.bdd.false:  # type: ignore[index]  # computed
            continue
        for m, rel in strategy.recover_advance[j]:
            src_keys, dst_keys = minterm_keys(sg.backend, strategy.reachable[j] & rel, [cur, nxt])  # type: ignore[index]
            src = np.packbits(keys_to_bits(src_keys, len(cur)), axis=1)
            dst = np.packbits(keys_to_bits(dst_keys, len(nxt)), axis=1)
            t = (j + m) % n
            edges.update((index[(j, a.tobytes())], index[(t, b.tobytes())]) for a, b in zip(src, dst))
    states = automaton["states"]
    return [{"state": s, "inputs": dict(states[t]["inputs"]), "successor": t}
            for s, t in sorted(edges)]
