"""The team check by sub-teams and with BDDs (docs/team.md "Team checks", "Sub-teams" and "Past
the limit") against the explicit product of the whole team, on random three-robot teams
in a ring (A reads B, B reads C, C reads A) under both semantics: the same findings,
every one certain, and with BDDs (every product past a limit of 0) the same reachable
team states and runs as long. The whole-team product is itself checked against a brute
force in test_team_random.py."""

import os
import random

import pytest

from mrs_synthesis.solver import solve
from mrs_synthesis.spec import loads_mrs
from mrs_synthesis.strategy import explicit_strategy
from mrs_synthesis.team import check_team, subteam
from mrs_synthesis.team.symbolic import SymbolicTeam

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))

SPECS = 12                  # per semantics
RING = {"A": "B", "B": "C", "C": "A"}
ASM = ["!s", "!{o}.{y}", "GF !s", "GF {o}.{y}", "GF(!{o}.{y} || {x})", "G({o}.{y} -> X {o}.{y})",
       "G({x} -> X !{o}.{y})", "G(s -> X !s)", "GF !{o}.{y}", "G({o}.{y} && !{x} -> X {o}.{y})"]
GAR = ["!{x}", "G(X s -> X {x})", "GF {x}", "GF !{x}", "G({o}.{y} -> X !{x})", "G({x} -> X !{x})",
       "G({x} && !{o}.{y} -> X {x})", "G(X {o}.{y} -> X {x})", "{x}"]
# fast/slow: A moves between the yard and the gate, C reads where A is
MOVES = {"A": ["GF Yard", "GF Gate", "G(X B.b -> X Yard)"],
         "C": ["GF !A.Gate", "GF A.Yard", "G(A.Yard && !c -> X A.Yard)"]}
HOME = f'map "{ROOT}/maps/home.yaml";\n'


def random_team(rng, semantics):
    out = HOME if semantics == "fastslow" else ""
    for r, o in RING.items():
        x, y = r.lower(), o.lower()
        asm = [a.format(o=o, x=x, y=y) for a in rng.sample(ASM, rng.randint(1, 3))]
        gar = [g.format(o=o, x=x, y=y) for g in rng.sample(GAR, rng.randint(1, 3))]
        if semantics == "fastslow" and r in MOVES:
            (gar if r == "A" else asm).append(rng.choice(MOVES[r]))
        out += (f"main {r} {{ env {{ s; {o}.{y}; }} sys {{ {x}; }} asm {{ {'; '.join(asm)}; }} "
                f"gar {{ {'; '.join(gar)}; }} }}\n")
    return out


def teams(semantics):
    rng = random.Random(20261217)
    found = []
    while len(found) < SPECS:
        text = random_team(rng, semantics)
        spec = loads_mrs(text, f"{ROOT}/specs/ring.mrs", semantics=semantics)
        solutions = [solve(r.game, init="robotics") for r in spec.robots]
        if all(s.realizable for s in solutions):
            found.append((text, spec, {s.game.name: explicit_strategy(s) for s in solutions}))
    return found


CASES = [(sem, *case) for sem in ("sync", "fastslow") for case in teams(sem)]


def found(report):
    return {(f.kind, f.robot, f.location) for f in report.findings}


@pytest.mark.parametrize("case", range(len(CASES)), ids=lambda i: f"{CASES[i][0]}-{i}")
def test_subteams_and_bdds_agree_with_the_whole_teams_product(case, monkeypatch):
    semantics, text, spec, automata = CASES[case]
    whole = check_team(spec, automata, cones=False)
    assert not whole.products[0].truncated
    subteams = check_team(spec, automata)
    assert found(subteams) == found(whole), (text, str(subteams), str(whole))
    assert all(f.certain and not f.free for f in subteams.findings), str(subteams)
    monkeypatch.setattr(subteam, "SWITCH", 0)
    bdds = check_team(spec, automata)
    assert found(bdds) == found(whole), (text, str(bdds), str(whole))
    explicit = {tuple(p.robots): p.states for p in subteams.products}
    for p in bdds.products:
        assert p.states == explicit[tuple(p.robots)], (text, p)
    runs = {(f.kind, f.robot, f.location): f for f in subteams.findings}
    for f in bdds.findings:
        want = runs[(f.kind, f.robot, f.location)]
        if f.kind in ("safety", "deadlock"):
            assert len(f.prefix) == len(want.prefix), (text, str(f), str(want))
        if f.kind == "justice":
            assert f.cycle and f.cycle[-1][1] == f.prefix[-1][1], (text, str(f))
            assert {who for who, _ in f.cycle} == set(f.robots), (text, str(f))


def test_the_random_teams_cover_every_kind_of_verdict():
    for semantics in ("sync", "fastslow"):
        kinds = set()
        for sem, _, spec, automata in CASES:
            if sem == semantics:
                kinds |= {f.kind for f in check_team(spec, automata).findings} or {"ok"}
        assert kinds >= {"ok", "justice", "safety"}, (semantics, kinds)


@pytest.mark.parametrize("case", range(len(CASES)), ids=lambda i: f"{CASES[i][0]}-{i}")
def test_the_bdd_product_has_the_explicit_products_team_states(case):
    """Reachable states (robot by robot, each to a fixpoint of its own steps) and the
    states that lead back to a state (`_backward`, likewise) as the explicit product's."""
    from mrs_synthesis.team.product import explore
    from mrs_synthesis.team.symbolic import _backward
    _, text, spec, automata = CASES[case]
    report = check_team(spec, automata, cones=False)
    members = [m for m in _members(spec, automata)]
    sym = SymbolicTeam(members)
    product = explore(members)
    init = sym.bdd.false
    for i, S in enumerate(product.states):
        if product.parent[i] < 0:
            init |= sym.team(S)
    reach = sym.reachable(init)
    assert sym.count(reach) == len(product.states) == report.products[0].states
    care = sum(sym.bits, [])
    got = {sym.tuple_of(a) for a in sym.bdd.pick_iter(reach, care_vars=care)}
    assert got == set(product.states)
    if not product.states:
        return                                        # no consistent initial states
    target = len(product.states) - 1                  # the last state found
    into = {target}
    while True:
        more = {product.src[e] for e in range(len(product.src)) if product.dst[e] in into} - into
        if not more:
            break
        into |= more
    back = _backward(sym, reach, sym.team(product.states[target]), sym.step)
    assert {sym.tuple_of(a) for a in sym.bdd.pick_iter(back, care_vars=care)} == \
        {product.states[i] for i in into}, text


def _members(spec, automata):
    from mrs_synthesis.team.members import Member
    names = [r.name for r in spec.robots]
    return [Member(r.game, automata[r.name], names) for r in spec.robots]


CHAIN = """
main A { env { B.b; } sys { a; } asm { GF B.b; } gar { GF a; } }
main B { env { C.c; } sys { b; } asm { GF C.c; } gar { G(X C.c <-> X b); } }
main C { sys { c; } gar { GF c; } }
"""


def test_a_violation_seen_on_a_sub_team_only_grows_it_and_goes_away():
    """A's `GF B.b` fails on A and B with C's outputs free (C might never set c), and holds
    with C: the check grows the sub-team and reports nothing."""
    spec = loads_mrs(CHAIN, "chain.mrs")
    report = check_team(spec)
    assert report.ok and report.findings == [], str(report)
    got = [(p.robots, p.free) for p in report.products]
    assert (["A", "B"], ["C"]) in got and got[-1] == (["A", "B", "C"], []), got
    assert found(check_team(spec, cones=False)) == set()


def test_a_violation_whose_larger_products_are_cut_is_possible():
    spec = loads_mrs(CHAIN, "chain.mrs")
    sizes = {tuple(p.robots): p.states for p in check_team(spec).products}
    limit = sizes[("A", "B")] + 1
    report = check_team(spec, limit=limit, symbolic=False)
    assert not report.ok
    (f,) = report.findings
    assert (f.kind, f.robot, f.certain, f.robots, f.free) == \
        ("justice", "A", False, ["A", "B"], ["C"]), str(report)
    text = str(report).splitlines()
    assert "chain.mrs:2:40: A's assumption GF B.b can possibly be violated for ever (on a fair " \
        "cycle)" in text, text
    assert "  robots: A, B (with C unconstrained: possibly spurious, the larger products were " \
        "cut)" in text, text
    assert text[-1] == "team check: INCOMPLETE (1 possible violation(s), seen only on sub-teams " \
        "whose larger products were cut)", text
