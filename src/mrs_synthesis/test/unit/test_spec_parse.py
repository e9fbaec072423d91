"""The .mrs syntax: Fig. 2 verbatim, TLSF's precedence, the print/parse round trip, and
random text raising nothing but the documented errors."""

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mrs_synthesis.errors import MrsError, SpecErrors
from mrs_synthesis.logic.formula import (
    FALSE,
    TRUE,
    And,
    Finally,
    Globally,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Release,
    Until,
    Var,
    WeakUntil,
    to_text,
)
from mrs_synthesis.spec import load_mrs, loads_mrs, parse_formula

ROOT = Path(__file__).resolve().parents[4]
a, b, c = Var("a"), Var("b"), Var("c")


def test_fig2_verbatim_parses_into_two_robots():
    spec = load_mrs(ROOT / "specs" / "paper" / "fig2.mrs")
    got = [(r.name, r.sensors, r.remote_inputs, r.actions, r.mobile) for r in spec.robots]
    assert got == [("R1", [], ["R2.act2"], ["act1"], False),
                   ("R2", [], ["R1.act1"], ["act2", "act3"], False)], got
    r1 = spec.robots[0].game
    assert [to_text(c.formula) for c in r1.sys_safety] == ["R2.act2 -> X act1"]
    assert [to_text(c.formula) for c in r1.env_justice] == ["R2.act2"]
    assert (r1.sys_safety[0].span.line, r1.sys_safety[0].span.col) == (5, 9)
    assert r1.sys_safety[0].text == "G(R2.act2->X(act1))"


@pytest.mark.parametrize("text, want", [
    ("a -> b U c", Until(Implies(a, b), c)),
    ("a U b -> c", Until(a, Implies(b, c))),
    ("a && b U c", Until(And([a, b]), c)),
    ("G a && b", And([Globally(a), b])),
    ("a R b R c", Release(Release(a, b), c)),
    ("a U b U c", Until(a, Until(b, c))),
    ("a W b U c", Until(WeakUntil(a, b), c)),
    ("a U b W c", Until(a, WeakUntil(b, c))),
    ("a -> b -> c", Implies(a, Implies(b, c))),
    ("a <-> b -> c", Iff(a, Implies(b, c))),
    ("a || b && c", Or([a, And([b, c])])),
    ("a & b | c", Or([And([a, b]), c])),
    ("a && b && c", And([a, b, c])),
    ("(a && b) && c", And([And([a, b]), c])),
    ("!a && b", And([Not(a), b])),
    ("X a U b", Until(Next(a), b)),
    ("GF a", Globally(Finally(a))),
    ("GF(a)", Globally(Finally(a))),
    ("G F a", Globally(Finally(a))),
    ("X(a) -> X X b", Implies(Next(a), Next(Next(b)))),
    ("Xa || GFb", Or([Var("Xa"), Var("GFb")])),
    ("R2.Mail -> R3.Thief", Implies(Var("R2.Mail"), Var("R3.Thief"))),
    ("true -> !false", Implies(TRUE, Not(FALSE))),
    ("a // comment\n && /* block\n comment */ b", And([a, b])),
])
def test_operators_have_tlsf_precedence(text, want):
    got = parse_formula(text)
    assert got == want, repr(got)


def test_formula_nodes_carry_their_spans():
    f = parse_formula("G(a ->\n  X b)", path="f.mrs")
    assert (f.span.path, f.span.line, f.span.col, f.span.end_line, f.span.end_col) == (
        "f.mrs", 1, 1, 2, 7)
    nxt = f.arg.right
    assert (nxt.span.line, nxt.span.col) == (2, 3), nxt.span


NAMES = ["a", "b", "Xa", "GFb", "R2.Mail", "loc_1", "Rx", "Ux"]

leaves = st.one_of(st.sampled_from([Var(n) for n in NAMES]), st.sampled_from([TRUE, FALSE]))


def _extend(children):
    unary = st.sampled_from([Not, Next, Globally, Finally])
    binary = st.sampled_from([Implies, Iff, Until, WeakUntil, Release])
    nary = st.sampled_from([And, Or])
    return st.one_of(
        st.builds(lambda op, x: op(x), unary, children),
        st.builds(lambda op, x, y: op(x, y), binary, children, children),
        st.builds(lambda op, xs: op(xs), nary, st.lists(children, min_size=2, max_size=4)))


formulas = st.recursive(leaves, _extend, max_leaves=25)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formulas)
def test_printing_then_parsing_gives_the_same_ast(f):
    text = to_text(f)
    got = parse_formula(text)
    assert got == f, (text, repr(got), repr(f))


TOKENS = ["main", "R1", "R2", "{", "}", ";", ",", "env", "sys", "asm", "gar", "map", '"m.yaml"',
          "a", "R2.a", "R1.b", "b", "!", "&&", "||", "->", "<->", "X", "G", "F", "GF", "U", "W",
          "R", "(", ")", "true", "false", "=>", "~", "//", "\n", " ", "/*", "*/", "@", "Yard"]


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(st.text(max_size=60),
                 st.lists(st.sampled_from(TOKENS), max_size=40).map(" ".join)))
def test_random_text_raises_only_the_documented_errors(text):
    try:
        loads_mrs(text, path="r.mrs")
    except MrsError:
        pass


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(TOKENS[14:]), max_size=30).map(" ".join))
def test_random_formula_text_raises_only_spec_errors(text):
    try:
        parse_formula(text)
    except SpecErrors:
        pass


def test_deep_nesting_is_an_error_not_a_crash():
    with pytest.raises(SpecErrors) as info:
        parse_formula("!" * 500 + "a")
    assert "nested too deeply" in str(info.value), str(info.value)
    assert parse_formula("(" * 500 + "a" + ")" * 500) == a
