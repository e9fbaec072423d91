"""Counter-runs: the dual fixpoint is the complement of Z, and every run the diagnosis
prints is a real win of the environment, replayed here with `formula.evaluate`."""

import dataclasses
import itertools
from pathlib import Path

import pytest
from solver_helpers import DATA, bench_dir

from mrs_synthesis.counterrun import CounterStrategy, counter_run
from mrs_synthesis.diagnose import diagnose, guarantee_groups, losing_start, restricted_game
from mrs_synthesis.inputs import load_games
from mrs_synthesis.logic.formula import evaluate
from mrs_synthesis.solver import solve

DIAG = Path(__file__).resolve().parent.parent / "data" / "diagnose"


def games():
    files = sorted(DIAG.glob("*")) + sorted(DATA.glob("*.slugsin"))
    bench = bench_dir()
    if bench is not None:
        files += sorted((bench / "gr1" / "semantics").glob("*.slugsin"))
        files += [bench / "gr1" / "slugs_examples" / n for n in
                  ("baby_network.slugsin", "unrealizable1.slugsin", "optimisticRecoveryTest.slugsin",
                   "example_outermost_fixed_point_unrealizability.slugsin")]
    return [g for f in files if f.name != "errors.slugsin" for g in load_games(f)]


def test_dual_fixpoint_is_the_complement_of_z():
    checked = 0
    for game in games():
        for init in ("default", "robotics"):
            solution = solve(game, init=init)
            assert CounterStrategy(solution.symbolic).winning == ~solution.winning, game.name
            checked += 1
    assert checked >= (30 if bench_dir() is not None else 20), checked


def holds(game, conjuncts, now, nxt):
    return all(evaluate(game.expand(c.formula), now, nxt) for c in conjuncts)


def replay(game, run):
    """Check a CounterRun step by step against the game's conjuncts."""
    steps = run.steps
    last = len(steps) - 1 if run.end == "deadlock" else len(steps)
    for k in range(1, last):
        assert holds(game, game.env_safety, steps[k - 1], steps[k]), k
        assert holds(game, game.sys_safety, steps[k - 1], steps[k]), k
    if run.end == "deadlock":
        prev, inputs = steps[-2], steps[-1]
        assert holds(game, game.env_safety, prev, {**inputs, **{v: False for v in game.outputs}})
        for bits in itertools.product([False, True], repeat=len(game.outputs)):
            assert not holds(game, game.sys_safety, prev, {**inputs, **dict(zip(game.outputs, bits))})
    elif run.end == "loop":
        cycle = steps[run.loop:] + [steps[run.loop]]
        pairs = list(zip(cycle, cycle[1:]))
        assert holds(game, game.env_safety, *pairs[-1]) and holds(game, game.sys_safety, *pairs[-1])
        for c in game.env_justice:
            assert any(evaluate(game.expand(c.formula), a, b) for a, b in pairs), c.text
        goal = game.sys_justice[run.goal]
        assert not any(evaluate(game.expand(goal.formula), a, b) for a, b in pairs), goal.text
    else:
        raise AssertionError(f"run ended by {run.end}")


def test_every_counter_run_is_a_win_of_the_environment():
    replayed = {"loop": 0, "deadlock": 0}
    for game in games():
        for init in ("default", "robotics"):
            d = diagnose(game, init=init)
            if d.realizable or d.kind == "initial":
                continue
            members, kept = guarantee_groups(game)
            core_game = restricted_game(game, d.core, kept)
            if d.kind == "safety":
                core_game = dataclasses.replace(core_game, sys_justice=[])
            solution = solve(core_game, init=init)
            _, start = losing_start(solution, init, d.kind)
            run = counter_run(solution, start)
            replay(core_game, run)
            replayed[run.end] += 1
            assert d.counter_run.splitlines()[-1].startswith(
                "then back to step" if run.end == "loop" else f"{len(run.steps) - 1}: "), d.counter_run
    assert replayed["deadlock"] >= 5 and replayed["loop"] >= 2, replayed


def test_safety_counter_run_text():
    assert diagnose(load_games(DIAG / "safety.mrs")[0]).counter_run.splitlines() == [
        "(a run of the environment's counter-strategy; the robot keeps its safety guarantees and its "
        "outputs where it can; any other answers lose too)",
        "0: Waste=0 | Pick=0, Beep=0",
        "1: Waste=1 | no outputs keep the safety guarantees of the core",
    ]


def test_justice_counter_run_is_a_lasso_naming_the_missed_guarantee():
    d = diagnose(load_games(DIAG / "region.mrs")[0])
    lines = d.counter_run.splitlines()
    assert lines[-1] == (f"then back to step 1, forever: every justice assumption holds on the loop and "
                         f"GF Yard ({DIAG / 'region.mrs'}:8:5) never does"), lines
    assert all("region=Yard" not in line for line in lines[1:]), lines


@pytest.mark.parametrize("init", ["default", "robotics"])
def test_counter_run_appears_in_the_diagnosis_text(init):
    text = str(diagnose(load_games(DIAG / "deadlock.slugsin")[0], init=init))
    assert "\n  How the environment wins:\n    (a run of the environment's counter-strategy" in text, text
    assert text.endswith("\n    1: x=1 | no outputs keep the safety guarantees of the core"), text
