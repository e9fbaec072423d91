"""The initial BDD variable order (`bdd.encoding.variable_order`): what each heuristic
declares, and that the order changes sizes and times but never a verdict or a winning set."""

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from solver_helpers import bench_dir, random_games
from test_solver import _states

from mrs_synthesis.bdd.encoding import ORDERS, encode, variable_order
from mrs_synthesis.cli import main
from mrs_synthesis.inputs import load_games
from mrs_synthesis.slugsin import parse_slugsin
from mrs_synthesis.solver import solve

ROOT = Path(__file__).resolve().parents[4]

# Inputs a, b; outputs c, d, e. Safety first uses b, d, then a, c; justice uses e.
TEXT = """[INPUT]
a
b
[OUTPUT]
c
d
e
[ENV_TRANS]
| b' d
[SYS_TRANS]
| ! a' c'
[SYS_LIVENESS]
e
"""


def test_first_use_follows_the_safety_formulas_then_justice():
    game = parse_slugsin(TEXT, "t.slugsin")
    assert variable_order(game, "declared") == ["a", "b", "c", "d", "e"]
    assert variable_order(game) == ["b", "d", "a", "c", "e"]


def test_unused_variables_come_last_in_declaration_order():
    game = parse_slugsin("[INPUT]\nu\na\n[OUTPUT]\nw\nc\n[SYS_TRANS]\n| c a\n", "t.slugsin")
    assert variable_order(game) == ["c", "a", "u", "w"]


def test_a_finite_domain_variable_keeps_its_bits_together():
    """A .mrs robot's region is an IntVar: first use of any bit declares all of them."""
    game = load_games(ROOT / "specs" / "paper" / "fig2.mrs")[0]
    for order in ORDERS:
        names = variable_order(game, order)
        assert sorted(names) == sorted(set(game.inputs) | set(game.outputs)), order
        for var in game.int_vars:
            at = names.index(var.bits[0])
            assert names[at:at + len(var.bits)] == var.bits, (order, var.name)


def test_an_unknown_order_is_refused():
    game = parse_slugsin(TEXT, "t.slugsin")
    with pytest.raises(ValueError, match="unknown variable order 'random'; one of first_use, declared"):
        variable_order(game, "random")


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_games(primed_justice=True, slow=True))
def test_both_orders_give_the_same_winning_set(game):
    solutions = [solve(encode(game, order=order)) for order in ORDERS]
    assert len({s.realizable for s in solutions}) == 1
    first, second = (_states(s.symbolic, s.winning) for s in solutions)
    assert first == second


GAMES = ["factory_assembly_line/factory_assembly_5x3_1_4errors.slugsin",
         "factory_assembly_line/factory_assembly_5x3_1_5errors.slugsin",
         "amba_jcss12/jcss12_2.slugsin", "genbuf/genbuf_5.slugsin",
         "cinderella_stepmother/cinderella_stepmother_n5c2_7_by_4.slugsin"]


@pytest.mark.skipif(bench_dir() is None, reason="../shared/bench is not present")
@pytest.mark.parametrize("name", GAMES)
def test_corpus_winning_sets_do_not_depend_on_the_order(name):
    """The same number of winning states under both orders (and the same verdict)."""
    game = load_games(bench_dir() / "gr1" / name)[0]
    counts = set()
    for order in ORDERS:
        solution = solve(encode(game, order=order))
        sg = solution.symbolic
        counts.add((solution.realizable, sg.bdd.count(solution.winning, nvars=len(sg.x) + len(sg.y))))
    assert len(counts) == 1, counts


def test_the_command_line_takes_the_order(tmp_path, capsys):
    path = tmp_path / "t.slugsin"
    path.write_text(TEXT)
    for order in ORDERS:
        assert main([str(path), "--realizability", "--variable-order", order]) == 0
        assert capsys.readouterr().out.splitlines()[0] == "t: REALIZABLE"
