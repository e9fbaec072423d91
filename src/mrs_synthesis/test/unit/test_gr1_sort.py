"""`gr1.sort_into_game`, the API every front end calls: parts, spans and texts of split
conjuncts, origins of rewrites, ownership checks, fresh names, errors."""

import pytest

from mrs_synthesis.errors import Source, SpecErrors
from mrs_synthesis.gr1 import Item, sort_into_game
from mrs_synthesis.logic.formula import Var, conj, neg, to_text
from mrs_synthesis.spec import parse_formula


def items(source):
    """One Item per line of `source` (an errors.Source)."""
    out = []
    for n, line in enumerate(source.text.splitlines(), 1):
        f = parse_formula(Source("\n" * (n - 1) + line, source.path))
        out.append(Item(f, f.span, line))
    return out


def parts(game):
    return {p: [to_text(c.formula) for c in cs] for p, cs in game.parts() if cs}


def test_sorting_by_shape_into_the_six_parts():
    src = Source("!a\nG(a -> X !b)\nGF b\nc\nG(a && X b -> X d)\nGF(c || X d)\n", "s.tlsf")
    asm, gar = items(src)[:3], items(src)[3:]
    game = sort_into_game("M", ["a", "b"], ["c", "d"], asm, gar, source=src)
    assert parts(game) == {"env_init": ["!a"], "env_safety": ["a -> X !b"], "env_justice": ["b"],
                           "sys_init": ["c"], "sys_safety": ["a && X b -> X d"],
                           "sys_justice": ["c || X d"]}, parts(game)
    assert game.source == "s.tlsf" and game.auxiliary == [] and game.check_scopes() == []
    assert [c.origin for c in game.all_conjuncts()] == ["spec"] * 6


def test_split_conjuncts_keep_their_own_span_and_text():
    src = Source("c && G(a -> X d)  &&  GF(d)", "s.mrs")
    game = sort_into_game("M", ["a"], ["c", "d"], [], items(src), source=src)
    got = [(c.span.col, c.text) for _, cs in game.parts() for c in cs]
    assert got == [(1, "c"), (6, "G(a -> X d)"), (23, "GF(d)")], got


def test_without_a_source_texts_are_printed_and_errors_name_the_path():
    f = parse_formula("c && G(a -> F X c)", path="x.tlsf")
    with pytest.raises(SpecErrors) as info:
        sort_into_game("M", ["a"], ["c"], [], [Item(f, f.span, "")], source="x.tlsf")
    (err,) = info.value.errors
    assert str(err) == ("x.tlsf:1:6: error: G(p -> F q) is rewritten to GR(1) only when p and "
                        "q have no X"), str(err)
    game = sort_into_game("M", ["a"], ["c"], [], [Item(f.args[0], None, "")], source="x.tlsf")
    assert game.sys_init[0].text == "c"


def test_rewrites_are_marked_and_keep_the_user_formula_position():
    src = Source("F a\nG(a -> F c)", "s.mrs")
    (asm, gar) = items(src)
    game = sort_into_game("M", ["a"], ["c"], [asm], [gar], source=src)
    origins = {(c.origin, c.span.line) for c in game.all_conjuncts()}
    assert origins == {("rewrite-assumption", 1), ("rewrite", 2)}, origins
    assert game.auxiliary == ["reached@1", "pending@2"]
    assert game.outputs == ["c", "reached@1", "pending@2"]
    assert [to_text(c.formula) for c in game.env_justice] == ["reached@1"]
    # the assumption's monitor is kept by the system (a guarantee part), marked as such
    assert [(to_text(c.formula), c.origin) for c in game.sys_init] == [
        ("reached@1 <-> a", "rewrite-assumption"), ("!pending@2", "rewrite")]


def test_fresh_names_avoid_names_in_use():
    f = parse_formula("G(a -> F c)")
    game = sort_into_game("M", ["a", "pending@1"], ["c"], [], [Item(f, f.span, "")],
                          source="<t>")
    assert game.auxiliary == ["pending@1_2"], game.auxiliary


def test_undeclared_names_are_errors_listing_the_declared_ones():
    f = parse_formula("G(a -> X e)", path="t")
    with pytest.raises(SpecErrors) as info:
        sort_into_game("M", ["a"], ["c"], [], [Item(f, f.span, "")], source="t")
    assert info.value.errors[0].message == "undeclared proposition `e` in M; declared: a, c"


def test_ownership_of_guarantees_can_be_left_to_the_caller():
    f = parse_formula("G(a -> X a)", path="t")
    with pytest.raises(SpecErrors) as info:
        sort_into_game("M", ["a"], ["c"], [], [Item(f, f.span, "")], source="t")
    assert "constrains only `a`, an input of M" in info.value.errors[0].message
    game = sort_into_game("M", ["a"], ["c"], [], [Item(f, f.span, "")], source="t",
                          check_ownership=False)
    assert parts(game) == {"sys_safety": ["a -> X a"]}


def test_derived_propositions_count_as_the_variables_they_stand_for():
    yard = conj(Var("loc@0"), neg(Var("loc@1")))
    bad = [parse_formula("!Yard", path="t"), parse_formula("G(w -> X Yard)", path="t")]
    with pytest.raises(SpecErrors) as info:
        sort_into_game("R", ["w"], ["loc@0", "loc@1"], [Item(f, f.span, "") for f in bad], [],
                       source="t", defines={"Yard": yard})
    got = [e.message for e in info.value.errors]
    assert got == ["an initial assumption may mention only inputs; `Yard`, an output of R "
                   "(state it as a guarantee in gar)",
                   "this assumption constrains the next value of `Yard`, an output of R; an "
                   "assumption may constrain only the environment's next move"], got
    ok = parse_formula("G(Yard -> X w)")
    game = sort_into_game("R", ["w"], ["loc@0", "loc@1"], [Item(ok, ok.span, "")], [],
                          source="t", defines={"Yard": yard})
    assert parts(game) == {"env_safety": ["Yard -> X w"]}


def test_an_assumption_may_react_to_an_output_two_steps_back():
    f = parse_formula("G(X c -> X X a)")
    game = sort_into_game("M", ["a"], ["c"], [Item(f, f.span, "")], [], source="t")
    assert parts(game)["env_safety"] == ["age@1.1 -> c -> X a"], parts(game)
    g = parse_formula("G(c -> X X X c)", path="t")
    with pytest.raises(SpecErrors) as info:
        sort_into_game("M", ["a"], ["c"], [Item(g, g.span, "")], [], source="t")
    assert "constrains the next value of `c`" in info.value.errors[0].message
