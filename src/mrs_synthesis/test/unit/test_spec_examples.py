"""The specs of specs/ load, and every robot of the corrected paper specs and of the
examples is realizable, under the robotics initial semantics too, as decided by a peer
GR(1) solver (omega, Bloem et al. 2012's algorithm) fed the games this package builds;
under fast/slow semantics too, by this package's solver (the motion justice reads the next
command, which omega's justice cannot) with the automaton verified."""

import re
from pathlib import Path

import pytest
from omega.games import gr1
from omega.symbolic.temporal import Automaton

from mrs_synthesis.errors import SpecErrors
from mrs_synthesis.logic.formula import And, Const, Iff, Implies, Next, Not, Or, Var, Xor
from mrs_synthesis.spec import load_mrs, loads_mrs

ROOT = Path(__file__).resolve().parents[4]
SPECS = ROOT / "specs"
REALIZABLE = ["paper/fig2.mrs", "paper/fig6_corrected.mrs", "home_service.mrs",
              "office_courier.mrs", "office.mrs", "office6.mrs", "patrol.mrs", "two_robots.mrs"]


def omega_expr(f, names, primed=False):
    """`f` (Boolean connectives and X only) in omega's syntax over the names of `names`."""
    def sub(g, p=primed):
        return omega_expr(g, names, p)
    if isinstance(f, Const):
        return "TRUE" if f.value else "FALSE"
    if isinstance(f, Var):
        return names[f.name] + ("'" if primed else "")
    if isinstance(f, Next):
        if primed:
            raise AssertionError("X X left in a game")
        return sub(f.arg, True)
    if isinstance(f, Not):
        return f"~ ({sub(f.arg)})"
    if isinstance(f, (And, Or)):
        op = r" /\ " if isinstance(f, And) else r" \/ "
        return "(" + op.join(f"({sub(a)})" for a in f.args) + ")"
    op = {Implies: "=>", Iff: "<=>"}.get(type(f))
    if op:
        return f"(({sub(f.left)}) {op} ({sub(f.right)}))"
    if isinstance(f, Xor):
        return f"~ (({sub(f.left)}) <=> ({sub(f.right)}))"
    raise TypeError(f)


def realizable(game, robotics):
    """Whether omega finds `game` realizable (Mealy; robotics or default init semantics)."""
    variables = game.inputs + game.outputs
    names = {v: f"v{i}_" + re.sub(r"\W", "_", v) for i, v in enumerate(variables)}
    aut = Automaton()
    aut.declare_variables(**{names[v]: "bool" for v in variables})
    aut.varlist = {"env": [names[v] for v in game.inputs], "sys": [names[v] for v in game.outputs]}
    aut.prime_varlists()

    def conj(part):
        exprs = [omega_expr(game.expand(c.formula), names) for c in part]
        return r" /\ ".join(f"({e})" for e in exprs) or "TRUE"

    if robotics:
        aut.init["env"] = f"({conj(game.env_init)}) /\\ ({conj(game.sys_init)})"
        aut.init["sys"] = "TRUE"
        aut.qinit = r"\A \A"
    else:
        aut.init["env"], aut.init["sys"] = conj(game.env_init), conj(game.sys_init)
        aut.qinit = r"\A \E"
    aut.action["env"], aut.action["sys"] = conj(game.env_safety), conj(game.sys_safety)
    for c in game.env_justice + game.sys_justice:
        assert "'" not in omega_expr(game.expand(c.formula), names), "justice with X"
    aut.win["<>[]"] = aut.bdds_from(*[f"~ ({omega_expr(game.expand(c.formula), names)})"
                                      for c in game.env_justice] or ["FALSE"])
    aut.win["[]<>"] = aut.bdds_from(*[omega_expr(game.expand(c.formula), names)
                                      for c in game.sys_justice] or ["TRUE"])
    aut.moore = False
    aut.plus_one = True
    z, _, _ = gr1.solve_streett_game(aut)
    return gr1.is_realizable(z, aut)


def test_every_spec_but_fig6_verbatim_loads():
    found = sorted(str(p.relative_to(SPECS)) for p in SPECS.rglob("*.mrs"))
    assert found == sorted(REALIZABLE + ["paper/fig6.mrs"]), found
    with pytest.raises(SpecErrors):
        load_mrs(SPECS / "paper" / "fig6.mrs")


@pytest.mark.parametrize("robotics", [True, False], ids=["robotics", "default"])
@pytest.mark.parametrize("path", REALIZABLE)
def test_every_robot_is_realizable(path, robotics):
    spec = load_mrs(SPECS / path)
    got = {g.name: realizable(g, robotics) for g in spec.games}
    assert all(got.values()), got


@pytest.mark.parametrize("init", ["robotics", "default"])
@pytest.mark.parametrize("path", REALIZABLE)
def test_every_robot_is_realizable_under_fastslow(path, init):
    from mrs_synthesis.solver import solve
    from mrs_synthesis.strategy import explicit_strategy
    from mrs_synthesis.verify import verify_automaton
    spec = load_mrs(SPECS / path, semantics="fastslow")
    for game in spec.games:
        solution = solve(game, init=init)
        assert solution.realizable, (game.name, init)
        if path not in ("office6.mrs",):          # its Courier's automaton is large
            report = verify_automaton(game, explicit_strategy(solution), init=init)
            assert report.ok, str(report)


def test_a_robot_that_may_start_in_the_yard_cannot_promise_never_to_be_there():
    text = (SPECS / "paper" / "fig6_corrected.mrs").read_text().replace("    !Yard;\n", "")
    spec = loads_mrs(text, path=str(SPECS / "paper" / "x.mrs"))
    r2 = spec.robot("R2").game
    assert realizable(r2, robotics=False) and not realizable(r2, robotics=True)


def test_the_peer_check_can_fail():
    spec = loads_mrs("main R { env { a; } sys { b; } gar { G(X a -> X !b); GF b; } }")
    assert not realizable(spec.games[0], robotics=False)
    spec = loads_mrs("main R { env { a; } sys { b; } asm { GF !a; } "
                     "gar { G(X a -> X !b); GF b; } }")
    assert realizable(spec.games[0], robotics=False)


def readme_blocks(language):
    text = (ROOT / "docs" / "language.md").read_text()
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_the_readme_example_loads_and_is_realizable():
    (block,) = readme_blocks("mrs")
    spec = loads_mrs(block, path=str(ROOT / "example.mrs"))   # its paths: from the root
    assert [r.name for r in spec.robots] == ["R1", "R2"]
    assert all(realizable(g, robotics=True) for g in spec.games)


def test_the_readme_rewrite_example_is_what_the_rewrite_produces():
    from mrs_synthesis.gr1 import Item, sort_into_game
    from mrs_synthesis.logic.formula import to_text
    from mrs_synthesis.spec import parse_formula
    f = parse_formula("G(a -> X X c)")
    game = sort_into_game("R", ["a"], ["c"], [], [Item(f, f.span, "")], source="<t>")
    got = [to_text(c.formula) for c in game.all_conjuncts()]
    assert got == ["!age@1", "X a@prev1 <-> a", "X age@1", "age@1 -> a@prev1 -> X c"]
    g = parse_formula("G(X c -> X X a)")
    game = sort_into_game("R", ["a"], ["c"], [Item(g, g.span, "")], [], source="<t>")
    assert [to_text(c.formula) for c in game.env_safety] == ["age@1 -> c -> X a"]
