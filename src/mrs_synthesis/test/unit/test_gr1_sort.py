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
    f = parse_formula("c && G(a -> F G c)", path="x.tlsf")
    with pytest.raises(SpecErrors) as info:
        sort_into_game("M", ["a"], ["c"], [], [Item(f, f.span, "")], source="x.tlsf")
    (err,) = info.value.errors
    assert str(err).startswith("x.tlsf:1:6: error: under G, F, U, W and R are GR(1) only as "
                               "G(p -> X..X phi)"), str(err)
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
    assert parts(game)["env_safety"] == ["age@1 -> c -> X a"], parts(game)
    g = parse_formula("G(c -> X X X c)", path="t")
    with pytest.raises(SpecErrors) as info:
        sort_into_game("M", ["a"], ["c"], [Item(g, g.span, "")], [], source="t")
    assert "constrains the next value of `c`" in info.value.errors[0].message


# --- environment safety over the current state ---------------------------------------------

def test_an_assumption_over_current_inputs_binds_the_next_move():
    src = Source("G(!a || !b)\nG((a || b) && (c -> X a))\nG(X a -> b)", "s.mrs")
    game = sort_into_game("M", ["a", "b"], ["c"], items(src), [], source=src)
    assert parts(game) == {"env_init": ["!a || !b", "a || b"],
                           "env_safety": ["X(!a || !b)", "X(a || b)", "c -> X a", "X a -> b"]}
    assert [c.span.line for c in game.env_safety] == [1, 2, 2, 3]
    assert [c.text for c in game.env_init] == ["G(!a || !b)", "G((a || b) && (c -> X a))"]


def test_an_assumption_over_current_outputs_is_an_error_with_ownership_checks():
    src = Source("G(c -> a)", "s.mrs")
    with pytest.raises(SpecErrors) as info:
        sort_into_game("M", ["a"], ["c"], items(src), [], source=src)
    assert str(info.value.errors[0]).startswith(
        "s.mrs:1:1: error: this assumption constrains the current value of `c`, an output of M, "
        "which M chooses after the environment's move"), str(info.value)
    # without them (TLSF) it stays as written: the system may break it, as in LTL
    game = sort_into_game("M", ["a"], ["c"], items(src), [], source=src, check_ownership=False)
    assert parts(game) == {"env_safety": ["c -> a"]}, parts(game)


# --- the guarantee (G F a && ..) -> c --------------------------------------------------------

def test_a_gf_implication_gives_environment_justice():
    src = Source("G(c -> X !c)\n(GF a && GF !a) -> (GF c && G(c -> X d) && !d)", "s.tlsf")
    game = sort_into_game("M", ["a"], ["c", "d"], [], items(src), source=src)
    assert parts(game) == {
        "env_justice": ["a", "!a"],
        "sys_init": ["violated@1 <-> d"],
        "sys_safety": ["c -> X !c", "X violated@1 <-> violated@1 || !(c -> X d)"],
        "sys_justice": ["c", "!violated@1"]}, parts(game)
    assert {c.origin for _, cs in game.parts() for c in cs if c.span.line == 2} == {"rewrite"}
    assert game.auxiliary == ["violated@1"]


def test_a_gf_implication_must_be_the_only_liveness_of_the_guarantees():
    src = Source("GF c\n!(GF a && GF !a)\n(GF a) -> GF c", "s.tlsf")
    with pytest.raises(SpecErrors) as info:
        sort_into_game("M", ["a"], ["c"], [], items(src), source=src)
    got = [(e.span.line, e.message[:60]) for e in info.value.errors]
    assert got == [(2, "a guarantee (G F a && ..) -> (..) is GR(1) only when it is t"),
                   (3, "only one guarantee (G F a && ..) -> (..) is GR(1) (its antec")], got
    assert "`GF c` at s.tlsf:1:1 is another" in info.value.errors[0].message
    game = sort_into_game("M", ["a"], ["c"], [], items(src)[1:2], source=src)
    assert parts(game) == {"env_justice": ["a", "!a"], "sys_init": ["violated@1"],
                           "sys_safety": ["X violated@1 <-> violated@1"],
                           "sys_justice": ["!violated@1"]}, parts(game)


def test_a_gf_implication_as_an_assumption_is_not_gr1():
    src = Source("(GF a) -> GF c", "s.tlsf")
    with pytest.raises(SpecErrors) as info:
        sort_into_game("M", ["a"], ["c"], items(src), [], source=src)
    assert "an implication or equivalence with temporal operators at the top is not GR(1)" \
        in info.value.errors[0].message
