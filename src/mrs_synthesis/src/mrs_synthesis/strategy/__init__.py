"""Strategies of realizable games: symbolic (BDDs), explicit (the automaton file), DOT.

    solution = solve(game)
    automaton = explicit_strategy(solution)       # dict in the automaton file format
    write_automaton(automaton, "out/R1.automaton.json")   # mrs_synthesis.automaton

`symbolic.SymbolicStrategy` builds the move relations with a preference among winning
moves (documented there and in the docs/synthesis.md, "Synthesis"); `explicit` enumerates the
reachable part; `minimize` merges states with the same label and equivalent futures;
`dot` draws small automata.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from .explicit import automaton_columns, automaton_dict, explicit_graph
from .minimize import minimize
from .symbolic import DEFAULT_PREFERENCE, PREFERENCES, SymbolicStrategy, resolve_preference

if TYPE_CHECKING:
    from ..solver import Solution

__all__ = ["DEFAULT_PREFERENCE", "PREFERENCES", "SymbolicStrategy", "automaton_columns", "automaton_dict",
           "explicit_graph", "explicit_strategy", "minimize", "resolve_preference"]


def explicit_strategy(solution: Solution, prefer: str | None = DEFAULT_PREFERENCE,
                      stats: dict[str, Any] | None = None, minimal: bool = True) -> dict[str, Any]:
    """The explicit automaton (a dict in the file format) of a realizable `solution`.

    `prefer`: ``"auto"`` (the default: ``"stay"`` for a robot of a .mrs team, ``"low"``
    otherwise), ``"stay"`` (keep region and outputs), ``"low"`` (outputs FALSE where
    possible, as slugs) or ``"rest"`` (keep the region, outputs FALSE where possible); see
    `symbolic`. `minimal`: merge equivalent states (`minimize`). `stats`, a
    dict, receives ``strategy_s`` (symbolic construction, enumeration and minimization
    [s]), ``states``, ``transitions`` and ``reachable_states`` (before minimization).
    """
    t0 = time.perf_counter()
    strategy = SymbolicStrategy(solution, prefer=prefer)
    graph = explicit_graph(strategy)
    reachable = len(graph)
    if minimal:
        graph = minimize(graph)
    t1 = time.perf_counter()
    automaton = automaton_dict(graph, solution.game)
    if stats is not None:
        stats.update({"strategy_s": t1 - t0, "automaton_s": time.perf_counter() - t1,
                      "states": len(graph), "transitions": graph.transitions(),
                      "reachable_states": reachable})
    return automaton
