"""Strategies: well-formed automata that win, the stay-put preference, files and drawings."""

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from solver_helpers import DATA, bench_dir, check_automaton, check_graph, random_games

from mrs_synthesis.automaton import automaton_path, read_automaton, write_automaton
from mrs_synthesis.bdd import Backend
from mrs_synthesis.bdd.minterms import keys_to_bits, minterm_keys
from mrs_synthesis.errors import FileError, MrsError
from mrs_synthesis.game import Conjunct, Game, IntVar
from mrs_synthesis.logic.formula import Var, disj
from mrs_synthesis.slugsin import load_slugsin
from mrs_synthesis.solver import solve
from mrs_synthesis.strategy import SymbolicStrategy, automaton_dict, explicit_graph, explicit_strategy
from mrs_synthesis.strategy.bddfile import read_bdd_file, symbolic_roots, write_bdd_file
from mrs_synthesis.strategy.dot import automaton_dot, write_dot

SMALL_BENCH = ["semantics/both_init_false.slugsin", "semantics/env_deadlock.slugsin",
               "semantics/env_liveness_unsat.slugsin", "semantics/mealy.slugsin",
               "semantics/primed_liveness.slugsin", "slugs_examples/firefighting.slugsin",
               "slugs_examples/fastslow_orig.slugsin", "slugs_examples/simple_safety_example.slugsin",
               "slugs_examples/semantics_diference.slugsin"]


@pytest.mark.skipif(bench_dir() is None, reason="../shared/bench is not present")
@pytest.mark.parametrize("name", SMALL_BENCH)
def test_benchmark_strategies_win(name):
    game = load_slugsin(bench_dir() / "gr1" / name)
    for init in ("default", "robotics"):
        solution = solve(game, init=init)
        if not solution.realizable:
            continue
        automaton = explicit_strategy(solution)
        assert check_automaton(game, automaton, init) == [], (name, init)


@pytest.mark.parametrize("name", ["toggle.slugsin", "follow.slugsin", "free_output.slugsin",
                                  "memory.slugsin"])
def test_golden_strategies_win(name):
    game = load_slugsin(DATA / name)
    for prefer in ("stay", "low"):
        automaton = explicit_strategy(solve(game), prefer=prefer)
        assert check_automaton(game, automaton) == [], (name, prefer)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_games(primed_justice=True))
def test_random_strategies_win(game):
    for init in ("default", "robotics"):
        solution = solve(game, init=init)
        if solution.realizable:
            automaton = explicit_strategy(solution)
            assert check_automaton(game, automaton, init) == [], init


def test_env_deadlock_state_has_no_successors():
    # ENV_TRANS `| ! y 0`: once y holds the environment has no move, the state wins and ends.
    game = load_slugsin(bench_dir() / "gr1" / "semantics/env_deadlock.slugsin") if bench_dir() else None
    if game is None:
        pytest.skip("../shared/bench is not present")
    automaton = explicit_strategy(solve(game))
    for s in automaton["states"]:
        assert (s["successors"] == []) == s["outputs"]["y"], s


def test_free_outputs_stay_put():
    """Nothing forces the outputs to change, so no state ever changes them."""
    automaton = explicit_strategy(solve(load_slugsin(DATA / "free_output.slugsin")))
    outs = {tuple(sorted(s["outputs"].items())) for s in automaton["states"]}
    assert outs == {(("a", False), ("b", False))}, outs
    assert len(automaton["states"]) == 2 and len(automaton["initial"]) == 2, automaton["states"]


def test_toggling_when_the_goals_demand_it():
    solution = solve(load_slugsin(DATA / "toggle.slugsin"))
    states = explicit_strategy(solution, prefer="stay")["states"]
    for s in states:
        for t in s["successors"]:
            # goal 0 wants a, goal 1 wants !a: a changes exactly when the pursued goal needs it
            assert states[t]["outputs"]["a"] == (s["goal"] == 0), (s, states[t])
    # rest: a is on only for the step that meets goal 0, so the cycle is off, on, off
    states = explicit_strategy(solution)["states"]
    assert len(states) == 6, states
    for s in states:
        for t in s["successors"]:
            assert states[t]["outputs"]["a"] == (s["goal"] == 0 and not s["outputs"]["a"]), (s, states[t])


def _region_game():
    """A robot over regions r0..r2 (2 bits) that may jump anywhere; goal: be in r2 infinitely."""
    bits = ["loc@0", "loc@1"]
    region = IntVar("loc", bits, ["r0", "r1", "r2"], "sys")
    valid_next = disj(region.value_formula(k, primed=True) for k in range(3))
    game = Game(name="R1", inputs=["x"], outputs=bits + ["act"], int_vars=[region],
                defines={"r0": region.value_formula(0), "r1": region.value_formula(1),
                         "r2": region.value_formula(2)},
                visible_inputs=["x"], visible_outputs=["act"])
    game.sys_init.append(Conjunct(region.value_formula(0), None, "start in r0", "test"))
    game.sys_safety.append(Conjunct(valid_next, None, "valid region", "topology"))
    game.sys_justice.append(Conjunct(Var("r2"), None, "GF r2", "test"))
    game.sys_justice.append(Conjunct(disj(Var("r0"), Var("act")), None, "GF (r0 | act)", "test"))
    return game


def test_regions_are_kept_once_the_goal_allows():
    game = _region_game()
    automaton = explicit_strategy(solve(game))
    assert automaton["regions"] == ["r0", "r1", "r2"] and automaton["outputs"] == ["act"]
    states = automaton["states"]
    assert {states[k]["region"] for k in automaton["initial"]} == {"r0"}
    for s in states:
        targets = {states[t]["region"] for t in s["successors"]}
        assert len(targets) == 1, s          # the input does not make the robot move
        if s["goal"] == 1 and s["region"] == "r2":
            # r2 with act satisfies goal 1 without moving: the robot switches act on and stays
            assert targets == {"r2"}, s
    assert {s["region"] for s in states} == {"r0", "r2"}, "r1 is never visited for no reason"


def test_slugs_preference_reproduces_slugs_state_count():
    if bench_dir() is None:
        pytest.skip("../shared/bench is not present")
    solution = solve(load_slugsin(bench_dir() / "gr1" / "genbuf/genbuf_6.slugsin"))
    stats = {}
    explicit_strategy(solution, prefer="low", stats=stats, minimal=False)
    assert stats["states"] == 18751, stats      # slugs' --explicitStrategy count (SLUGS.md)
    assert SymbolicStrategy(solution, prefer="low").state_count() == 18751
    explicit_strategy(solution, stats=stats)    # the default: rest (here low: no regions), minimized
    assert (stats["reachable_states"], stats["states"]) == (18751, 17661), stats


def test_no_strategy_for_unrealizable_games():
    with pytest.raises(MrsError, match="unrealizable"):
        explicit_strategy(solve(load_slugsin(DATA / "sys_deadlock.slugsin")))
    with pytest.raises(MrsError, match="unknown strategy preference `high`"):
        explicit_strategy(solve(load_slugsin(DATA / "toggle.slugsin")), prefer="high")


# --- files ---------------------------------------------------------------------------------------

def test_automaton_file_round_trip(tmp_path):
    game = load_slugsin(DATA / "follow.slugsin")
    automaton = explicit_strategy(solve(game))
    path = automaton_path(tmp_path, game.name)
    write_automaton(automaton, path)
    assert read_automaton(path) == automaton
    head = automaton
    assert head["format"] == "mrs-automaton/2" and head["robot"] == "follow"
    assert head["semantics"] == "sync"
    assert head["spec"]["path"].endswith("follow.slugsin") and len(head["spec"]["sha256"]) == 64
    assert head["inputs"] == ["x"] and head["outputs"] == ["a"] and head["regions"] == []
    kinds = [(a["kind"], a["expr"]) for a in head["assumptions"]]
    assert kinds == [], kinds                    # follow.slugsin has no env init/safety


def test_assumptions_carry_positions_and_expressions():
    game = load_slugsin(bench_dir() / "gr1" / "slugs_examples/firefighting.slugsin") if bench_dir() else None
    if game is None:
        pytest.skip("../shared/bench is not present")
    automaton = explicit_strategy(solve(game))
    first = automaton["assumptions"][0]
    assert first["kind"] == "initial" and first["expr"] == ["!", "person"], first
    assert first["location"].endswith("firefighting.slugsin:25:1"), first
    safety = [a for a in automaton["assumptions"] if a["kind"] == "safety"]
    assert safety[0]["expr"] == ["||", ["!", ["&&", ["!", "bit0"], ["!", "bit1"], ["!", "bit2"]]],
                                 ["!", ["X", "hazardous_item"]]], safety[0]


@pytest.mark.parametrize("edit, fragment", [
    (lambda a: a.pop("states"), "missing key(s) states"),
    (lambda a: a.__setitem__("format", "x/1"), "format is 'x/1'"),
    (lambda a: a["states"][0]["successors"].append(999), "state 0: successors must be state ids"),
    (lambda a: a["states"][1].__setitem__("id", 7), "state 1: id is 7"),
    (lambda a: a["states"][0]["outputs"].pop("a"), "state 0: `outputs` must give a value"),
    (lambda a: a["initial"].append(-1), "`initial` lists an id that is not a state"),
])
def test_malformed_automaton_files(tmp_path, edit, fragment):
    automaton = explicit_strategy(solve(load_slugsin(DATA / "follow.slugsin")))
    edit(automaton)
    path = tmp_path / "bad.automaton.json"
    path.write_text(json.dumps(automaton))
    with pytest.raises(FileError) as info:
        read_automaton(path)
    assert str(info.value).startswith(f"{path}: error: ") and fragment in str(info.value), str(info.value)


def test_dot_drawing(tmp_path):
    automaton = explicit_strategy(solve(load_slugsin(DATA / "toggle.slugsin")))
    text = automaton_dot(automaton)
    assert text.startswith('digraph "toggle" {') and text.count(" -> ") == sum(
        len(s["successors"]) for s in automaton["states"]), text
    written = write_dot(automaton, str(tmp_path / "t.dot"), str(tmp_path / "t.png"))
    assert (tmp_path / "t.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and len(written) == 2


def test_bdd_file_round_trip(tmp_path):
    solution = solve(load_slugsin(DATA / "toggle.slugsin"))
    strategy = SymbolicStrategy(solution)
    path = tmp_path / "toggle.strategy.json"
    data = write_bdd_file(strategy, path)
    _, roots = symbolic_roots(strategy)
    fresh = Backend("cudd")
    rebuilt, meta = read_bdd_file(path, fresh.bdd)
    assert meta["goals"] == 2 and meta["goal_bits"] == ["_goal@0"], meta
    for name, u in roots.items():
        names = sorted(solution.symbolic.bdd.support(u) | fresh.bdd.support(rebuilt[name]))
        mine = minterm_keys(solution.symbolic.backend, u, [names])[0]
        theirs = minterm_keys(fresh, rebuilt[name], [names])[0]
        assert sorted(map(tuple, mine.tolist())) == sorted(map(tuple, theirs.tolist())), name
    assert data["roots"]["transitions"] != -1


def test_minterm_keys_match_pick_iter():
    backend = Backend("cudd")
    bdd = backend.bdd
    names = [f"v{i}" for i in range(70)]
    bdd.declare(*names)
    rng = np.random.default_rng(3)
    for _ in range(20):
        u = bdd.false
        for _ in range(6):
            picks = rng.choice(70, size=rng.integers(60, 70), replace=False)
            u = u | bdd.cube({names[k]: bool(rng.integers(2)) for k in picks})
        care = list(names)
        got = keys_to_bits(minterm_keys(backend, u, [care], threshold=16)[0], len(care))
        want = [[m[v] for v in care] for m in bdd.pick_iter(u, care_vars=set(care))]
        assert sorted(map(tuple, got.tolist())) == sorted(map(tuple, want))


SPECS = sorted((Path(__file__).resolve().parents[4] / "specs").rglob("*.mrs"))


@pytest.mark.parametrize("path", SPECS, ids=[p.name for p in SPECS])
def test_mrs_robot_strategies_win(path):
    """Every robot of the workspace's .mrs examples that is realizable gets a winning automaton."""
    from mrs_synthesis.errors import SpecErrors
    from mrs_synthesis.inputs import load_games
    try:
        games = load_games(path)
    except SpecErrors:
        pytest.skip(f"{path.name} is an example of mistakes")
    for game in games:
        for init in ("default", "robotics"):
            solution = solve(game, init=init)
            if not solution.realizable:
                continue
            strategy = SymbolicStrategy(solution)
            graph = explicit_graph(strategy)
            assert check_graph(game, graph, init) == [], (path.name, game.name, init)
            assert (strategy.state_count(), strategy.transition_count()) == (len(graph), graph.transitions())
            automaton = automaton_dict(graph, game)
            _check_visible(game, automaton, graph)


def _check_visible(game, automaton, graph):
    """The file's proposition values and regions agree with the states' bits."""
    from mrs_synthesis.logic.formula import evaluate
    region = game.region_var()
    for k, s in enumerate(automaton["states"]):
        bits = dict(zip(graph.names, map(bool, graph.bits[k].tolist())))
        for kind in ("inputs", "outputs"):
            for name, value in s[kind].items():
                assert evaluate(game.expand(Var(name)), bits) == value, (game.name, k, name)
        if region is None:
            assert s["region"] is None
        else:
            code = sum(bits[b] << i for i, b in enumerate(region.bits))
            assert s["region"] == region.values[code], (game.name, k)


@pytest.mark.parametrize("text, states", [("", 1), ("[OUTPUT]\na\n[SYS_LIVENESS]\na\n! a\n", 3),
                                          ("[INPUT]\nx\n[ENV_LIVENESS]\nx\n", 2)])
def test_games_without_inputs_or_outputs(text, states):
    from mrs_synthesis.slugsin import parse_slugsin
    game = parse_slugsin(text, "g.slugsin")
    automaton = explicit_strategy(solve(game))
    assert len(automaton["states"]) == states, automaton["states"]
    assert check_automaton(game, automaton) == []
