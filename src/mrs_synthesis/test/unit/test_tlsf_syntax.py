"""TLSF syntax: SyFCo's precedence, the context keywords of the lexer, syntax errors."""

import pytest

from mrs_synthesis.errors import Source, SpecErrors
from mrs_synthesis.tlsf import load_source
from mrs_synthesis.tlsf.syntax import parse_expression


def show(node):
    """A node fully parenthesised, to pin down how an expression was grouped."""
    k, a = node.kind, node.args
    if k in ("ident", "num"):
        return str(a[0])
    if k == "const":
        return "true" if a[0] else "false"
    if k == "bin":
        return f"({show(a[1])} {a[0]} {show(a[2])})"
    if k == "prefix":
        op = a[0]
        params = ", ".join(show(p) for p in a[1])
        head = f"{op[:-2]}[{params}]" if op.endswith("[]") else op
        return f"({head} {show(a[2])})"
    if k == "index":
        return f"{a[0]}[{show(a[1])}]"
    if k == "call":
        return f"{a[0]}({', '.join(show(x) for x in a[1])})"
    if k == "set":
        return "{" + ", ".join(show(x) for x in a) + "}"
    if k == "size":
        return f"|{show(a[0])}|"
    return k


PRECEDENCE = [
    # the consequences TLSF.md records as checked against SyFCo
    ("a -> b U c", "((a -> b) U c)"),
    ("a U b -> c", "(a U (b -> c))"),
    ("a && b U c", "((a && b) U c)"),
    ("G a && b", "((G a) && b)"),
    ("a R b R c", "((a R b) R c)"),
    # the rest of the table, loosest first
    ("a U b U c", "(a U (b U c))"),
    ("a W b W c", "(a W (b W c))"),
    ("a W b U c", "((a W b) U c)"),
    ("a U b R c", "((a U b) R c)"),
    ("a R b U c", "(a R (b U c))"),
    ("a S b S c", "(a S (b S c))"),
    ("a T b T c", "((a T b) T c)"),
    ("a S b R c", "(a S (b R c))"),
    ("a -> b -> c", "(a -> (b -> c))"),
    ("a <-> b -> c", "(a <-> (b -> c))"),
    ("a -> b W c", "((a -> b) W c)"),
    ("a || b && c", "(a || (b && c))"),
    ("a && b || c", "((a && b) || c)"),
    ("a || b -> c", "((a || b) -> c)"),
    ("a AND b OR c IMPLIES d", "(((a && b) || c) -> d)"),
    ("! a && b", "((! a) && b)"),
    ("! X G a", "(! (X (G a)))"),
    ("X a U b", "((X a) U b)"),
    ("! i == j", "(! (i == j))"),
    ("X[2] a U b", "((X[2] a) U b)"),
    ("G[1:3] a && b", "((G[(1 : 3)] a) && b)"),
    ("&&[0 <= i < n] a && b", "((&&[((0 <= i) < n)] a) && b)"),
    ("||[i IN A] X a", "(||[(i IN A)] (X a))"),
    ("i IN A (+) B", "(i IN (A (+) B))"),
    ("i <- A (*) B (+) C", "(i IN ((A (*) B) (+) C))"),
    ("A (-) B (-) C", "(A (-) (B (-) C))"),
    ("A (+) B (*) C (-) D", "(A (+) (B (*) (C (-) D)))"),
    ("x < y == z", "((x < y) == z)"),
    ("x + 1 < y", "((x + 1) < y)"),
    ("SIZEOF b - 1", "((SIZEOF b) - 1)"),
    ("a * b / c", "((a * b) / c)"),
    ("a / b * c", "(a / (b * c))"),
    ("a / b / c", "(a / (b / c))"),
    ("a % b / c", "(a % (b / c))"),
    ("a - b - c", "((a - b) - c)"),
    ("a + b * c", "(a + (b * c))"),
    ("+[i IN A] i * 2", "((+[(i IN A)] i) * 2)"),    # a level-1 prefix takes an atom
    ("(+)[i IN A] B (-) C", "(((+)[(i IN A)] B) (-) C)"),
    ("(+)[i IN A] B + 1", "((+)[(i IN A)] (B + 1))"),
    ("c : a U b", "(c : (a U b))"),
    ("f ~ G a : b", "((f ~ (G a)) : b)"),
    ("(a -> b) U c", "((a -> b) U c)"),
    ("a -> (b U c)", "(a -> (b U c))"),
    ("r[i + 1] && f(x, y)", "(r[(i + 1)] && f(x, y))"),
    ("|{1, 2}| > 1", "(|{1, 2}| > 1)"),
]


@pytest.mark.parametrize("text,grouped", PRECEDENCE)
def test_precedence_is_syfcos(text, grouped):
    got = show(parse_expression(text))
    assert got == grouped, got


@pytest.mark.parametrize("text,grouped", [
    ("Xa", "Xa"),                   # X followed by a letter is an identifier
    ("X(a)", "(X a)"),
    ("Fa U Ga", "(Fa U Ga)"),
    ("value'(b)", "value'(b)"),
    ("@x && y@0", "(@x && y@0)"),
    ("X[!] a", "(X a)"),
    ("X[!2] a", "(X[2] a)"),
    ("X[2!] a", "(X[2] a)"),
    ("a /* x /* nested */ y */ && b", "(a && b)"),
    ("a // comment\n && b", "(a && b)"),
])
def test_lexical_forms(text, grouped):
    got = show(parse_expression(text))
    assert got == grouped, got


def spec_text(main, glob=""):
    return ('INFO { TITLE: "t" DESCRIPTION: "d" SEMANTICS: Mealy TARGET: Mealy }\n'
            f"{glob}\nMAIN {{\n{main}\n}}\n")


def test_info_and_section_words_are_identifiers_in_formulas():
    # SyFCo reserves TITLE, Mealy, INPUTS ... only where they are keywords.
    spec = load_source(Source(spec_text(
        "INPUTS { Mealy; TITLE; }\nOUTPUTS { INPUTS; }\nGUARANTEE { G (Mealy && TITLE -> INPUTS); }"),
        "k.tlsf"))
    assert spec.inputs == ["Mealy", "TITLE"], spec.inputs
    assert spec.outputs == ["INPUTS"], spec.outputs
    assert str(spec.sections["GUARANTEE"][0].formula) == "G(Mealy && TITLE -> INPUTS)"


def test_strings_may_hold_comment_markers_and_quotes():
    text = ('INFO { TITLE: "see http://x.org/*y*/" DESCRIPTION: "say \\"hi\\"\nover lines"\n'
            "  SEMANTICS: Mealy TARGET: Mealy TAGS: a, b }\nMAIN { }")
    spec = load_source(Source(text, "s.tlsf"))
    assert spec.info.title == "see http://x.org/*y*/", spec.info.title
    assert spec.info.description == 'say "hi"\nover lines', spec.info.description
    assert spec.info.tags == ["a", "b"], spec.info.tags


def test_sections_repeat_and_items_may_omit_the_last_semicolon():
    spec = load_source(Source(spec_text(
        "INPUTS { r } OUTPUTS { g; ; } GUARANTEES { G F g } GUARANTEE { G (r -> g); ; }"), "r.tlsf"))
    got = [str(i.formula) for i in spec.sections["GUARANTEE"]]
    assert got == ["G F g", "G(r -> g)"], got


SYNTAX_ERRORS = [
    # (text, message fragment, line, col)
    (spec_text("INPUTS { r; }\nGUARANTEE { r && ; }"), "unexpected `;`; expected an expression", 5, 18),
    (spec_text("INPUTS { r; }\nGUARANTEE { r == !r; }"), "`!` binds looser", 5, 18),
    (spec_text("INPUTS { r; }\nGUARANTEE { G r\n  F r; }"), "unexpected `F`; expected one of `;` or",
     6, 3),
    (spec_text("INPUTS { r; }\nGUARANTEE { r # r; }"), "unexpected character `#`", 5, 15),
    (spec_text("INPUTS { r; }\n/* open\nGUARANTEE { r; }"), "unterminated comment", 5, 1),
    (spec_text("INPUTS { X; }"), "unexpected `X`; expected one of `;`, `}` or an identifier", 4, 10),
    (spec_text("INPUTS { r; }\nGUARANTE { r; }"), "unexpected `GUARANTE`", 5, 1),
    (spec_text("OUTPUTS { g; }", "GLOBAL { PARAMETERS { n = ; } }"), "unexpected `;`", 2, 27),
    ('INFO { TITLE: "t" DESCRIPTION: "d" SEMANTICS: Mealy TARGET: Mealy }', "unexpected end of file",
     1, 68),
    ("MAIN { }", "unexpected `MAIN`; expected INFO", 1, 1),
]


@pytest.mark.parametrize("text,fragment,line,col", SYNTAX_ERRORS)
def test_syntax_errors_are_positioned(text, fragment, line, col):
    with pytest.raises(SpecErrors) as info:
        load_source(Source(text, "bad.tlsf"))
    err = info.value.errors[0]
    assert fragment in err.message, err.message
    assert (err.span.line, err.span.col) == (line, col), str(err)
    assert str(err).startswith(f"bad.tlsf:{line}:{col}: error: "), str(err)
    assert "^" in str(err), str(err)
