"""The shared formula AST: building, printing with TLSF precedence, evaluation."""

import pytest

from mrs_synthesis.logic.formula import (
    FALSE,
    TRUE,
    And,
    Const,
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
    Xor,
    conj,
    disj,
    evaluate,
    is_temporal,
    neg,
    next_depth,
    substitute,
    to_text,
    variables,
)

a, b, c = Var("a"), Var("b"), Var("c")


@pytest.mark.parametrize("formula, text", [
    (Implies(a, Until(b, c)), "a -> (b U c)"),
    (Until(Implies(a, b), c), "a -> b U c"),
    (Until(a, Implies(b, c)), "a U b -> c"),
    (Until(And([a, b]), c), "a && b U c"),
    (And([Globally(a), b]), "G a && b"),
    (Globally(And([a, b])), "G(a && b)"),
    (Release(Release(a, b), c), "a R b R c"),
    (Release(a, Release(b, c)), "a R (b R c)"),
    (Implies(a, Implies(b, c)), "a -> b -> c"),
    (Implies(Implies(a, b), c), "(a -> b) -> c"),
    (Iff(a, Implies(b, c)), "a <-> b -> c"),
    (And([And([a, b]), c]), "(a && b) && c"),
    (And([a, Or([b, c])]), "a && (b || c)"),
    (Or([And([a, b]), c]), "a && b || c"),
    (Not(Next(Var("R2.Mail"))), "!X R2.Mail"),
    (Globally(Finally(a)), "G F a"),
    (WeakUntil(a, Until(b, c)), "a W (b U c)"),
    (Until(a, WeakUntil(b, c)), "a U b W c"),
    (Xor(a, b), "!(a <-> b)"),
    (Const(True), "true"),
])
def test_printing_follows_tlsf_precedence(formula, text):
    assert to_text(formula) == text


def test_equality_ignores_spans_and_hash_is_structural():
    f = Implies(Var("a", span="x"), Next(b))
    g = Implies(a, Next(b))
    assert f == g and hash(f) == hash(g)
    assert f != Implies(a, b)


def test_nodes_are_immutable():
    with pytest.raises(AttributeError):
        a.name = "z"


def test_smart_constructors_flatten_and_simplify():
    assert conj(a, conj(b, c)) == And([a, b, c])
    assert conj(a, TRUE) == a
    assert conj(a, FALSE) == FALSE
    assert conj() == TRUE
    assert disj([a, disj(b, c)]) == Or([a, b, c])
    assert disj(a, TRUE) == TRUE
    assert neg(neg(a)) == a
    assert neg(TRUE) == FALSE


def test_variables_and_next_depth():
    f = Globally(Implies(a, Next(And([b, Next(c)]))))
    assert variables(f) == ({"a"}, {"b", "c"})
    assert next_depth(f) == 2
    assert is_temporal(f)
    assert not is_temporal(Implies(a, Next(b)))


def test_evaluate_now_and_next():
    f = Implies(Var("R2.act2"), Next(Var("act1")))
    assert evaluate(f, {"R2.act2": True, "act1": False}, {"R2.act2": False, "act1": True})
    assert not evaluate(f, {"R2.act2": True, "act1": True}, {"R2.act2": True, "act1": False})
    assert evaluate(Xor(a, b), {"a": True, "b": False})
    with pytest.raises(ValueError):
        evaluate(Globally(a), {"a": True})


def test_substitute_replaces_derived_propositions():
    loc = conj(Var("loc@0"), neg(Var("loc@1")))
    f = Implies(Var("Yard"), Next(Var("Yard")))
    got = substitute(f, {"Yard": loc})
    assert got == Implies(loc, Next(loc))
