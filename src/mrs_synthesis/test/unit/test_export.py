"""Exports of GR(1) games to TLSF and slugsin: what they say (checked on every assignment),
renaming, the mistakes they report, and reading a TLSF export back."""

import itertools

import pytest
from export_helpers import SLUGS_PARTS, slugs_value, slugsin_sections

from mrs_synthesis.errors import SourceSpan, SpecErrors
from mrs_synthesis.export import export_games, slugsin_text, tlsf_text, write_tlsf
from mrs_synthesis.export.slugsin_writer import prefix
from mrs_synthesis.game import Conjunct, Game, IntVar
from mrs_synthesis.logic.formula import (
    And,
    Globally,
    Iff,
    Implies,
    Next,
    Or,
    Var,
    Xor,
    conj,
    evaluate,
    neg,
    substitute,
)
from mrs_synthesis.tlsf import load_tlsf

mail, waste, pick = Var("R2.Mail"), Var("Waste"), Var("pick")
loc0, loc1 = Var("loc@0"), Var("loc@1")


def robot_game(path="specs/r1.mrs"):
    """A small game with the names a .mrs robot has: another robot's proposition, region bits."""
    region = IntVar("loc", ["loc@0", "loc@1"], ["Yard", "Kitchen", "Hall"], "sys")
    span = SourceSpan(path, 3, 5, 3, 20)
    return Game(
        name="R1", inputs=["R2.Mail", "Waste"], outputs=["pick", "loc@0", "loc@1"],
        env_init=[Conjunct(neg(mail), span, "!R2.Mail")],
        sys_init=[Conjunct(Var("Yard"), span, "Yard"), Conjunct(neg(pick), span, "!pick")],
        env_safety=[Conjunct(Implies(pick, Next(neg(waste))), span, "G(pick -> X !Waste)")],
        sys_safety=[Conjunct(Implies(Next(waste), Next(pick)), span, "G(X Waste -> X pick)"),
                    Conjunct(neg(And([loc0, loc1])), None, "no fourth region", origin="topology"),
                    Conjunct(Iff(Next(mail), Or([Next(Var("Kitchen")), Var("Hall")])), span, "m")],
        env_justice=[Conjunct(neg(waste), span, "GF !Waste")],
        sys_justice=[Conjunct(Var("Kitchen"), span, "GF Kitchen"),
                     Conjunct(And([pick, Next(Var("Hall"))]), span, "GF (pick && X Hall)")],
        int_vars=[region],
        defines={"Yard": region.value_formula(0), "Kitchen": region.value_formula(1),
                 "Hall": region.value_formula(2)},
        source=path,
    )


def assignments(names):
    for bits in itertools.product([False, True], repeat=len(names)):
        yield dict(zip(names, bits))


def same_on_every_step(f, g, names):
    """Whether f and g (X depth <= 1) agree on every (current, next) assignment of `names`."""
    return all(evaluate(f, now, nxt) == evaluate(g, now, nxt)
               for now in assignments(names) for nxt in assignments(names))


# --- slugsin ---------------------------------------------------------------------------------

RENAMED = {"R2.Mail": "R2.Mail", "Waste": "Waste", "pick": "pick", "loc@0": "loc_0", "loc@1": "loc_1"}


def test_slugsin_export_says_what_the_game_says():
    game = robot_game()
    sections = slugsin_sections(slugsin_text(game))
    assert sections["INPUT"] == ["R2.Mail", "Waste"], sections["INPUT"]
    assert sections["OUTPUT"] == ["pick", "loc_0", "loc_1"], sections["OUTPUT"]
    renaming = {old: Var(new) for old, new in RENAMED.items()}
    names = list(RENAMED.values())
    for part, conjuncts in game.parts():
        lines = sections[SLUGS_PARTS[part]]
        assert len(lines) == len(conjuncts), (part, lines)
        for c, line in zip(conjuncts, lines):
            want = substitute(game.expand(c.formula), renaming)
            for now in assignments(names):
                for nxt in assignments(names):
                    assert slugs_value(line, now, nxt) == evaluate(want, now, nxt), (part, line, now, nxt)


def test_slugsin_header_records_the_renaming_and_the_region_encoding():
    text = slugsin_text(robot_game())
    assert "# renamed: loc@0 -> loc_0" in text and "# renamed: loc@1 -> loc_1" in text, text
    assert "# sys variable loc in binary, least significant bit first: loc_0 loc_1; values " \
           "0=Yard, 1=Kitchen, 2=Hall" in text, text
    assert "# specs/r1.mrs:3:5: G(pick -> X !Waste)" in text, text


@pytest.mark.parametrize("formula", [
    Iff(And([Var("a"), Var("b")]), Or([Var("c"), Next(Var("a"))])),
    Xor(Var("a"), Next(Var("b"))),
    Implies(Or([Var("a"), Var("b")]), And([Or([Var("a"), Var("b")]), Next(Or([Var("a"), Var("b")]))])),
])
def test_prefix_form_with_memory_is_equivalent(formula):
    line = prefix(formula)
    shared = Or([Var("a"), Var("b")])
    if formula.children and shared in formula.children:
        assert line.startswith("$ "), line          # the repeated a || b is written once
    for now in assignments("abc"):
        for nxt in assignments("abc"):
            assert slugs_value(line, now, nxt) == evaluate(formula, now, nxt), (line, now, nxt)


def test_prefix_of_a_shared_subformula_is_linear():
    f = Var("x")
    for i in range(30):          # a DAG with 2^30 paths: printed as a tree it would not fit
        f = Iff(f, And([f, Var(f"y{i % 3}")]))
    line = prefix(f)
    assert len(line.split()) < 400, len(line.split())
    for now in assignments(["x", "y0", "y1", "y2"]):
        assert slugs_value(line, now, {}) == evaluate(f, now), now


# --- TLSF ------------------------------------------------------------------------------------

def test_tlsf_export_reads_back_as_the_same_sections(tmp_path):
    game = robot_game()
    path = write_tlsf(game, tmp_path / "R1.tlsf")
    spec = load_tlsf(path)
    assert (spec.semantics, spec.strict) == ("Mealy", True)
    tl = {"R2.Mail": "R2_Mail", "Waste": "Waste", "pick": "pick", "loc@0": "loc@0", "loc@1": "loc@1"}
    assert spec.inputs == ["R2_Mail", "Waste"] and spec.outputs == ["pick", "loc@0", "loc@1"]
    renaming = {old: Var(new) for old, new in tl.items()}
    names = list(tl.values())
    sections = {"env_init": "INITIALLY", "sys_init": "PRESET", "env_safety": "REQUIRE",
                "sys_safety": "ASSERT", "env_justice": "ASSUME", "sys_justice": "GUARANTEE"}
    for part, conjuncts in game.parts():
        want = conj(substitute(game.expand(c.formula), renaming) for c in conjuncts)
        items = [i.formula for i in spec.sections[sections[part]]]
        if part.endswith("justice"):       # written as G F j, one item per condition
            assert all(isinstance(f, Globally) for f in items), items
            assert len(items) == len(conjuncts), items
            got = conj(f.arg.arg for f in items)
        else:
            got = conj(items)
        assert same_on_every_step(got, want, names), (part, str(got), str(want))
    text = path.read_text()
    assert "// renamed: R2.Mail -> R2_Mail" in text, text
    assert "    // specs/r1.mrs:3:5: G(X Waste -> X pick)" in text, text


def test_tlsf_export_renames_keywords_and_clashes():
    game = Game(name="k", inputs=["X", "a.b", "a_b"], outputs=["G", "true"],
                sys_safety=[Conjunct(Implies(Var("X"), And([Var("G"), Var("a.b"), Var("true")])))])
    text = tlsf_text(game)
    for line in ("renamed: X -> X_", "renamed: a.b -> a_b_1", "renamed: G -> G_", "renamed: true -> true_"):
        assert "// " + line in text, text
    assert "    X_ -> G_ && a_b_1 && true_;" in text, text


def test_export_games_writes_one_file_per_game(tmp_path):
    games = [robot_game(), Game(name="R2", inputs=["a"], outputs=["b"],
                                sys_justice=[Conjunct(Var("b"))])]
    paths = export_games(games, tmp_path / "out", "slugsin")
    assert [p.split("/")[-1] for p in paths] == ["R1.slugsin", "R2.slugsin"], paths
    assert slugsin_sections(open(paths[1]).read())["SYS_LIVENESS"] == ["b"]
    paths = export_games(games, tmp_path / "out", "tlsf")
    assert [load_tlsf(p).name for p in paths] == ["R1", "R2"]


# --- mistakes --------------------------------------------------------------------------------

def _bad_game(tmp_path, formula, part="sys_safety"):
    spec = tmp_path / "bad.mrs"
    spec.write_text("main R1 {\n  sys go;\n  gar G (go -> F go);\n}\n")
    c = Conjunct(formula, SourceSpan(str(spec), 3, 7, 3, 21), "G (go -> F go)")
    return Game(name="R1", inputs=["in"], outputs=["go"], **{part: [c]})


@pytest.mark.parametrize("fmt", ["tlsf", "slugsin"])
@pytest.mark.parametrize("formula,part,fragment", [
    (Implies(Var("go"), Globally(Var("go"))), "sys_safety",
     "sys_safety: a G operator cannot be written as {fmt}; a GR(1) part has no temporal operator but X"),
    (Next(Next(Var("go"))), "sys_safety",
     "sys_safety: X is nested 2 times; {fmt} can say only the next step"),
    (Var("go"), "env_init", "env_init: an initial assumption may mention inputs only, not go"),
    (Next(Var("go")), "env_safety",
     "env_safety: an assumption cannot constrain the next value of outputs go"),
    (Var("undeclared"), "sys_init", "sys_init: undeclared variable undeclared"),
])
def test_export_mistakes_are_positioned(tmp_path, fmt, formula, part, fragment):
    game = _bad_game(tmp_path, formula, part)
    with pytest.raises(SpecErrors) as info:
        (tlsf_text if fmt == "tlsf" else slugsin_text)(game)
    err = info.value.errors[0]
    assert fragment.format(fmt=fmt) in err.message, err.message
    assert (err.span.line, err.span.col) == (3, 7), str(err)
    assert "  gar G (go -> F go);" in str(err) and "^" in str(err), str(err)



