"""Minimized explicit strategies: they still win, are no larger, and no two states are equivalent."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from solver_helpers import DATA, check_graph, random_games

from mrs_synthesis.slugsin import load_slugsin
from mrs_synthesis.solver import solve
from mrs_synthesis.strategy import SymbolicStrategy, explicit_graph, minimize
from mrs_synthesis.strategy.explicit import ExplicitGraph
from mrs_synthesis.strategy.minimize import _is_congruence


def classes(graph):
    """The number of equivalence classes of states (same bits, equivalent successors by
    input), by naive refinement with Python tuples: independent of `minimize`."""
    label = {k: tuple(row) for k, row in enumerate(graph.bits.tolist())}
    block = dict(label)
    while True:
        sig = {k: (block[k], frozenset(block[t] for t in graph.successors(k).tolist())) for k in block}
        ids = {}
        new = {k: ids.setdefault(sig[k], len(ids)) for k in block}
        if len(ids) == len(set(block.values())):
            return len(ids)
        block = new


def graph_of(bits, successors, goal=None, initial=(0,)):
    ptr = np.zeros(len(bits) + 1, dtype=np.int64)
    ptr[1:] = np.cumsum([len(s) for s in successors])
    succ = np.array([t for s in successors for t in sorted(s)], dtype=np.int64)
    goal = np.zeros(len(bits), dtype=np.int64) if goal is None else np.array(goal)
    bits = np.array(bits, dtype=bool).reshape(-1, 2)
    return ExplicitGraph(["x", "a"], bits, goal, list(initial), ptr, succ)


def test_states_with_the_same_label_and_future_merge():
    # 1, 3 and 4 look alike (x=1, a=1) and stay among themselves: one state; 0 and 2 differ
    graph = graph_of([[0, 0], [1, 1], [0, 1], [1, 1], [1, 1]], [[1, 2], [3], [4], [3], [4]],
                     goal=[0, 1, 0, 1, 0])
    small = minimize(graph)
    assert len(small) == 3 and small.transitions() == 4, (small.bits, small.succ)
    assert small.bits.tolist() == [[False, False], [True, True], [False, True]], small.bits
    assert [small.successors(k).tolist() for k in range(3)] == [[1, 2], [1], [1]]
    assert small.goal.tolist() == [0, 1, 0] and small.initial == [0], small.goal   # 1's goal is kept


def test_states_with_different_futures_stay_apart():
    # 3 and 4 look alike, but 3 moves to a state with a=0 and 4 to one with a=1
    graph = graph_of([[0, 0], [1, 1], [0, 1], [1, 1], [1, 1], [0, 0], [0, 1]],
                     [[1, 2], [3], [4], [5], [6], [5], [6]])
    assert len(minimize(graph)) == 7


def test_a_too_coarse_partition_is_no_congruence():
    graph = graph_of([[0, 0], [1, 1], [0, 1], [1, 1], [1, 1], [0, 0], [0, 1]],
                     [[1, 2], [3], [4], [5], [6], [5], [6]])
    block = np.array([0, 1, 2, 3, 3, 4, 5])           # merges 3 and 4, whose successors differ
    first = np.array([0, 1, 2, 3, 5, 6])
    rows = np.repeat(np.arange(7), np.diff(graph.succ_ptr))
    sorted_blocks = block[graph.succ][np.lexsort((block[graph.succ], rows))]
    assert not _is_congruence(block, first, graph.succ_ptr, sorted_blocks)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_games(primed_justice=True))
def test_minimized_strategies_win_and_are_minimal(game):
    for init in ("default", "robotics"):
        solution = solve(game, init=init)
        if not solution.realizable:
            continue
        for prefer in ("stay", "low"):
            graph = explicit_graph(SymbolicStrategy(solution, prefer=prefer))
            small = minimize(graph)
            assert check_graph(game, small, init) == [], (init, prefer)
            assert len(small) == classes(graph) == classes(small) <= len(graph), (init, prefer)
            assert len(minimize(small)) == len(small)


def test_slugs_examples_shrink():
    solution = solve(load_slugsin(DATA / "memory.slugsin"))
    graph = explicit_graph(SymbolicStrategy(solution, prefer="low"))
    small = minimize(graph)
    assert (len(graph), len(small)) == (len(graph), classes(graph)), (len(graph), len(small))
