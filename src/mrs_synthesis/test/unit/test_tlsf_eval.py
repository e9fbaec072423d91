"""TLSF evaluation: GLOBAL (parameters, definitions, guards, enums, big operators), the
sections of MAIN, semantics (strict, Moore), and the evaluation errors."""

import itertools
from pathlib import Path

import pytest

from mrs_synthesis.errors import Source, SpecErrors
from mrs_synthesis.logic.formula import conj, evaluate, to_text
from mrs_synthesis.tlsf import load_source, load_tlsf, parse_tlsf_formula

DATA = Path(__file__).resolve().parent.parent / "data" / "tlsf"
FEATURES = DATA / "features.tlsf"


def texts(spec, section):
    return [to_text(i.formula) for i in spec.sections[section]]


def spec_of(main, glob="", semantics="Mealy", target="Mealy"):
    text = (f'INFO {{ TITLE: "t" DESCRIPTION: "d" SEMANTICS: {semantics} TARGET: {target} }}\n'
            f"GLOBAL {{ {glob} }}\nMAIN {{\n{main}\n}}\n")
    return load_source(Source(text, "t.tlsf"))


def truth_table(f, names):
    """The assignments (as tuples of bools) of `names` that satisfy `f` (no X in f)."""
    return {bits for bits in itertools.product([False, True], repeat=len(names))
            if evaluate(f, dict(zip(names, bits)))}


# --- the features file ------------------------------------------------------------------

def test_features_info_signals_and_parameters():
    spec = load_tlsf(FEATURES)
    assert (spec.info.title, spec.semantics, spec.strict, spec.info.target) == \
        ("Features", "Mealy", True, "Mealy"), spec.info
    assert spec.info.tags == ["arbiter", "test"], spec.info.tags
    assert spec.inputs == ["r_0", "r_1", "r_2", "mode_0", "mode_1", "flag_0", "go"], spec.inputs
    assert spec.outputs == ["g_0", "g_1", "g_2", "c_0", "c_1", "d_0", "d_1"], spec.outputs
    assert spec.parameters == {"n": 3, "k": 4}, spec.parameters
    assert spec.name == "features", spec.name


def test_features_sections_with_aliases_and_split_conjunctions():
    spec = load_tlsf(FEATURES)
    assert texts(spec, "INITIALLY") == ["!go"]
    assert texts(spec, "PRESET") == ["c_1", "!c_0"]            # value(c, 2), split
    assert texts(spec, "REQUIRE") == ["go -> X !go"]
    assert texts(spec, "ASSUME") == ["G F(!mode_0 && !mode_1)"]
    assert texts(spec, "GUARANTEE") == [
        "G(r_0 -> X(g_0 || X g_0))", "G(r_1 -> X(g_1 || X g_1))", "G(r_2 -> X(g_2 || X g_2))",
        # BUSY has two patterns, 01 and 11 (character k is bit k)
        "G(!(!mode_0 && mode_1 || mode_0 && mode_1) -> !g_2 && X !g_2)"]
    # the last GUARANTEE compared numbers only: it folded to true and is gone
    asserted = spec.sections["ASSERT"]
    assert to_text(asserted[1].formula) == "flag_0 -> X X g_0", to_text(asserted[1].formula)
    # Dir misses 01 and 10: the output d must avoid both (added to ASSERT, as SyFCo does)
    assert asserted[2].origin == "enum", asserted[2]
    assert truth_table(asserted[2].formula, ["d_0", "d_1"]) == {(False, False), (True, True)}


def test_features_item_positions_and_texts():
    spec = load_tlsf(FEATURES)
    g = spec.sections["GUARANTEE"][0]
    assert (g.span.line, g.span.col) == (65, 5), g.span
    assert g.text == "&&[0 <= i < n] G (r[i] -> F[1:2] g[i])", g.text
    assert str(g.span) == f"{FEATURES}:65:5"


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 7])
def test_recursive_mutual_exclusion_means_at_most_one(n):
    spec = load_tlsf(FEATURES, {"n": n})
    names = [f"g_{i}" for i in range(n)]
    found = [i.formula for i in spec.sections["ASSERT"] if i.text == "mutual_exclusion(g)"]
    f = conj(found)             # for n = 1 the item is `true`, and gone
    want = {bits for bits in itertools.product([False, True], repeat=n) if sum(bits) <= 1}
    assert truth_table(f, names) == want


@pytest.mark.parametrize("n", [1, 2, 4])
def test_parameter_override_changes_buses_and_big_operators(n):
    spec = load_tlsf(FEATURES, {"n": n})
    assert spec.inputs[:n] == [f"r_{i}" for i in range(n)], spec.inputs
    assert spec.parameters == {"n": n, "k": n + 1}, spec.parameters
    # the last guarantee compares total = n (n + 1), |evens| = n + 1 = k, MAX evens = 2 n, ...
    got = texts(spec, "GUARANTEE")
    assert len(got) == n + 1 + (n != 3), got
    assert got[-1] == ("false" if n != 3 else f"G(!(!mode_0 && mode_1 || mode_0 && mode_1) -> !g_{n - 1} "
                       f"&& X !g_{n - 1})"), got


def test_unknown_parameter_override_names_the_parameters():
    with pytest.raises(SpecErrors) as info:
        load_tlsf(FEATURES, {"m": 2})
    assert "no parameter `m`" in str(info.value) and "parameters: k, n" in str(info.value), str(info.value)


def test_binary_encoding_with_otherwise_guards():
    glob = ("DEFINITIONS { value(bus,v) = value'(bus,v,0,SIZEOF bus);\n"
            "value'(bus,v,i,j) = i >= j : true  bit(v,i) == 1 : value'(bus,v,i+1,j) && bus[i]\n"
            "  otherwise : value'(bus,v,i+1,j) && !bus[i];\n"
            "bit(v,i) = i <= 0 : v % 2  otherwise : bit(v / 2, i - 1); }")
    for v in range(8):
        spec = spec_of(f"OUTPUTS {{ b[3]; }} GUARANTEE {{ value(b, {v}); }}", glob)
        f = spec.section_formula("GUARANTEE")
        want = {tuple(bool(v >> i & 1) for i in range(3))}
        assert truth_table(f, ["b_0", "b_1", "b_2"]) == want, (v, to_text(f))


@pytest.mark.parametrize("expr,want", [
    ("X[3] a", "X X X a"),
    ("X[0] a", "a"),
    ("G[1:3] a", "X(a && X(a && X a))"),       # SyFCo's unfolding
    ("F[0:2] a", "a || X(a || X a)"),
    ("G[2:1] a", "true"),
    ("!(a <-> b) && true", "!(a <-> b)"),
    ("a -> false", "!a"),
    ("a && (b && c)", "a && b && c"),
])
def test_formula_operators(expr, want):
    got = to_text(parse_tlsf_formula(expr))
    assert got == want, got


@pytest.mark.parametrize("expr,value", [
    ("|{0, 2 .. 8}| == 5", True),          # range with step 2
    ("{5, 3 .. 0} == {5, 3, 1}", True),    # descending
    ("SIZE ({1, 2} (+) {2, 3}) == 3", True),
    ("({1, 2} (*) {2, 3}) == {2}", True),
    ("({1, 2} (-) {2, 3}) == {1}", True),
    ("MIN {4, 2, 9} + MAX {4, 2, 9} == 11", True),
    ("+[i IN {1, 2, 3}] i == 6", True),
    ("*[1 <= i <= 4] i == 24", True),
    ("+[0 < i < 4, i <= j <= 3] 1 == 6", True),    # a later binding uses an earlier one
    ("7 / 2 == 3 && 7 % 2 == 1 && 0 - 7 / 2 == 0 - 3", True),
    ("2 IN {1, 3}", False),
    ("{} == {}", True),
    ("(+)[i IN {1, 2}] {i, i + 10} == {1, 2, 11, 12}", True),
    ("CAP[i IN {1, 2}] {i, 5} == {5}", True),
])
def test_numbers_and_sets(expr, value):
    got = parse_tlsf_formula(expr)
    assert to_text(got) == ("true" if value else "false"), to_text(got)


def test_big_operators_iterate_sets_in_order():
    # SyFCo iterates a set in its sorted order, whatever order it was written in
    got = to_text(parse_tlsf_formula("&&[i IN {3, 1, 2}] X[i] p"))
    assert got == "X p && X X p && X X X p", got


def test_pattern_guard_binds_subformulas():
    glob = ("DEFINITIONS { resp(f) = f ~ G (a -> F b) : G (a -> X b)  otherwise : f; }")
    spec = spec_of("INPUTS { r; } OUTPUTS { g; } GUARANTEE { resp(G (r -> F g)); resp(G F g); }", glob)
    assert texts(spec, "GUARANTEE") == ["G(r -> X g)", "G F g"], texts(spec, "GUARANTEE")


# --- semantics ------------------------------------------------------------------------------

def test_strict_and_non_strict_formulas():
    main = ("INPUTS { r; } OUTPUTS { g; } INITIALLY { !r; } PRESET { !g; } REQUIRE { r -> X !r; }\n"
            "ASSUME { G F r; } ASSERT { r -> g; } GUARANTEE { G F g; }")
    plain = spec_of(main)
    strict = spec_of(main, semantics="Strict,Mealy")
    assert (plain.strict, strict.strict) == (False, True)
    assert to_text(plain.formula()) == "!r -> !g && (G(r -> X !r) && G F r -> G(r -> g) && G F g)"
    assert to_text(strict.formula()) == \
        "!r -> !g && (r -> g W !(r -> X !r)) && (G(r -> X !r) && G F r -> G F g)"


def test_gr1_items_map_sections():
    main = ("INPUTS { r; } OUTPUTS { g; } INITIALLY { !r; } PRESET { !g; } REQUIRE { r -> X !r; }\n"
            "ASSUME { G F r; } ASSERT { r -> g; } GUARANTEE { G F g; }")
    assumptions, guarantees = spec_of(main).gr1_items()
    assert [to_text(i.formula) for i in assumptions] == ["!r", "G(r -> X !r)", "G F r"]
    assert [to_text(i.formula) for i in guarantees] == ["!g", "G(r -> g)", "G F g"]


def test_moore_puts_inputs_under_x():
    spec = spec_of("INPUTS { r; } OUTPUTS { g; } GUARANTEE { G (r -> g); }", semantics="Moore")
    assert texts(spec, "GUARANTEE") == ["G(X r -> g)"], texts(spec, "GUARANTEE")
    assert "every input put under X" in spec.moore_conversion, spec.moore_conversion


def test_moore_removes_x_when_every_output_is_under_one():
    spec = spec_of("INPUTS { r; } OUTPUTS { g; } GUARANTEE { G (r -> X g); }", target="Moore")
    assert texts(spec, "GUARANTEE") == ["G(r -> g)"], texts(spec, "GUARANTEE")
    assert "TARGET Moore" in spec.moore_conversion, spec.moore_conversion


# --- errors -----------------------------------------------------------------------------------

def _main(body, glob=""):
    return (f'INFO {{ TITLE: "t" DESCRIPTION: "d" SEMANTICS: Mealy TARGET: Mealy }}\n'
            f"GLOBAL {{ {glob} }}\nMAIN {{\n{body}\n}}\n")


EVAL_ERRORS = [
    # (text, message fragment, line, col)
    (_main("INPUTS { req; } GUARANTEE { G reg; }"), "unknown identifier `reg`; did you mean `req`?", 4, 31),
    (_main("INPUTS { r[2]; } GUARANTEE { r[2]; }"), "index 2 is out of range for bus `r` of size 2", 4, 32),
    (_main("INPUTS { r[2]; } GUARANTEE { G r; }"), "the bus `r` is not a formula", 4, 32),
    (_main("OUTPUTS { g; } GUARANTEE { f(g); }", "DEFINITIONS { f(x, y) = x; }"),
     "`f` takes 2 arguments, got 1", 4, 28),
    (_main("OUTPUTS { g; } GUARANTEE { a; }", "DEFINITIONS { a = b; b = a; }"),
     "circular definition: a -> b -> a", 2, 24),
    (_main("INPUTS { a; } OUTPUTS { a; }"), "`a` is already defined at 4:10", 4, 25),
    (_main("OUTPUTS { g[2]; } GUARANTEE { &&[0 <= n < 2] g[n]; }", "PARAMETERS { n = 2; }"),
     "`n` is already defined; a big operator's variable needs a fresh name", 4, 39),
    (_main("INPUTS { r; } GUARANTEE { G (Y r); }"), "past-time operator `Y` is not supported", 4, 30),
    (_main("INPUTS { r; } GUARANTEE { r S r; }"), "past-time operator `S` is not supported", 4, 29),
    (_main("OUTPUTS { g; } GUARANTEE { f(0); }", "DEFINITIONS { f(x) = x > 0 : g; }"),
     "no case of `f` applies to x=0", 4, 28),
    (_main("OUTPUTS { g; } GUARANTEE { g && 1 + 1; }"), "expected a formula, found the number 2", 4, 33),
    (_main("OUTPUTS { g; } GUARANTEE { g == g; }"), "`==` compares numbers, sets, buses", 4, 30),
    (_main("OUTPUTS { g[2]; } GUARANTEE { g == {1}; }"), "cannot compare the bus `g` with a set", 4, 33),
    (_main("OUTPUTS { g; } GUARANTEE { CUP[i IN {1}] {i}; }"), "SyFCo reads `CUP[...]` as an intersection",
     4, 28),
    (_main("OUTPUTS { g; } GUARANTEE { g : g; }"), "`:` belongs to a definition's case list", 4, 30),
    (_main("OUTPUTS { g; } GUARANTEE { &&[i > 0] g; }"), "a big operator iterates over", 4, 31),
    (_main("OUTPUTS { g; } GUARANTEE { MIN {} == 0; }"), "MIN of an empty set", 4, 32),
    (_main("OUTPUTS { g; } GUARANTEE { 1 / 0 == 0; }"), "`/` by zero", 4, 32),
    (_main("OUTPUTS { Color c; }", "DEFINITIONS { enum Colour = A: 0 Z: 1; }"),
     "unknown enum `Color`; did you mean `Colour`?", 4, 11),
    (_main("OUTPUTS { g; }", "DEFINITIONS { enum C = A: 01 Z: 1; }"),
     "`1` has 1 bits, but the values", 2, 42),
    (_main("OUTPUTS { g; }", "DEFINITIONS { enum C = A: 0* Z: 01; }"), "`Z` and `A` both match 01", 2, 39),
    (_main("INPUTS { r[2]; r_1; }"), "signal `r_1` clashes", 4, 16),
    (_main("OUTPUTS { g; } GUARANTEE { f; }", "DEFINITIONS { f = 1 2; }"), "has 2 right-hand sides", 2, 30),
    ('INFO { TITLE: "t" DESCRIPTION: "d" SEMANTICS: Mealy,Finite TARGET: Mealy }\nMAIN { }',
     "Finite (LTLf) semantics is not supported", 1, 47),
    ('INFO { TITLE: "t" DESCRIPTION: "d" SEMANTICS: Mealy,Moore TARGET: Mealy }\nMAIN { }',
     "SEMANTICS is Mealy or Moore", 1, 47),
    ('INFO { TITLE: "t" DESCRIPTION: "d" SEMANTICS: Mealy TARGET: Strict }\nMAIN { }',
     "TARGET is Mealy or Moore", 1, 61),
    ('INFO { TITLE: "t" TITLE: "u" DESCRIPTION: "d" SEMANTICS: Mealy TARGET: Mealy }\nMAIN { }',
     "TITLE is given twice", 1, 19),
    ('INFO { TITLE: "t" SEMANTICS: Mealy TARGET: Mealy }\nMAIN { }', "the INFO section has no DESCRIPTION",
     1, 1),
]


@pytest.mark.parametrize("text,fragment,line,col", EVAL_ERRORS)
def test_evaluation_errors_are_positioned(text, fragment, line, col):
    with pytest.raises(SpecErrors) as info:
        load_source(Source(text, "e.tlsf"))
    err = info.value.errors[0]
    assert fragment in err.message, err.message
    assert (err.span.line, err.span.col) == (line, col), str(err)


def test_all_errors_of_a_file_are_reported_together():
    text = _main("INPUTS { r; } GUARANTEE { G q; G p; }")
    with pytest.raises(SpecErrors) as info:
        load_source(Source(text, "e.tlsf"))
    got = [(e.span.col, e.message.split(";")[0]) for e in info.value.errors]
    assert got == [(29, "unknown identifier `q`"), (34, "unknown identifier `p`")], got
