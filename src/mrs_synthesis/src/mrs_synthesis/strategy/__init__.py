"""Strategies of realizable games: symbolic (BDDs), explicit (the automaton file), DOT.

    solution = solve(game)
    automaton = explicit_strategy(solution)       # dict in the automaton file format
    write_automaton(automaton, "out/R1.automaton.json")   # mrs_synthesis.automaton

`symbolic.SymbolicStrategy` builds the move relations with the "stay put" preference
(documented there and in the README, "Synthesis"); `explicit` enumerates the reachable
part; `dot` draws small automata.
"""

import time

from .explicit import automaton_dict, explicit_graph
from .symbolic import PREFERENCES, SymbolicStrategy

__all__ = ["PREFERENCES", "SymbolicStrategy", "explicit_graph", "explicit_strategy", "automaton_dict"]


def explicit_strategy(solution, prefer="stay", stats=None):
    """The explicit automaton (a dict in the file format) of a realizable `solution`.

    `prefer`: ``"stay"`` (keep region and outputs, the default) or ``"low"`` (outputs FALSE
    where possible, as slugs); see `symbolic`. `stats`, a dict, receives
    ``strategy_s`` (symbolic construction and enumeration [s]), ``states``, ``transitions``.
    """
    t0 = time.perf_counter()
    strategy = SymbolicStrategy(solution, prefer=prefer)
    graph = explicit_graph(strategy)
    t1 = time.perf_counter()
    automaton = automaton_dict(graph, solution.game)
    if stats is not None:
        stats.update({"strategy_s": t1 - t0, "automaton_s": time.perf_counter() - t1,
                      "states": len(graph), "transitions": graph.transitions()})
    return automaton
