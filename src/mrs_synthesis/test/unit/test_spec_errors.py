"""Every check of a .mrs file: (bad spec, message fragment, line, column) rows, Fig. 6's
three mistakes with their exact messages, and files that are missing or malformed."""

from pathlib import Path

import pytest

from mrs_synthesis.errors import FileError, MrsError, SpecErrors
from mrs_synthesis.spec import load_mrs, loads_mrs

ROOT = Path(__file__).resolve().parents[4]
DATA = Path(__file__).resolve().parent.parent / "data" / "spec"
ROOMS = str(DATA / "maps" / "rooms.yaml")
S = "\nmain S { sys { b; } }"   # a second robot S with an action b

# (spec, message fragment, line, column[, map]): one error each.
BAD_SPECS = [
    # syntax, with the friendly messages of the example table
    ("main R { env { a } }", "missing `;` after `a`", 1, 17),
    ("main R {\n  sys { a; }\n  gar { G(a -> X a) }\n}", "missing `;` after `)`", 3, 20),
    ("main R { sys { a; } gar { G(a -> X a; } }", "missing `)`: the `(` at 1:28 is not closed",
     1, 37),
    ("main R { gar { a); } }", "unbalanced `)`", 1, 17),
    ("main R { sys { a; } gar { a; }", "missing `}`: the `{` at 1:8 is not closed", 1, 31),
    ("main R { } }", "unbalanced `}`", 1, 12),
    ("main R { gar { a => b; } }", "unknown operator `=>`; implication is `->`", 1, 18),
    ("main R { gar { a and b; } }", "unknown operator `and`; write `&&`", 1, 18),
    ("main R { gar { ~a; } }", "unknown operator `~`; negation is `!`", 1, 16),
    ("main R { gar { a <=> b; } }", "unknown operator `<=>`; equivalence is `<->`", 1, 18),
    ("main R { gar { a' ; } }", "the next value is `X a`", 1, 17),
    ("main R { gar { [](a); } }", "unknown operator `[]`; always is `G`", 1, 16),
    ("main R { gar { a $ b; } }", "unexpected character `$`", 1, 18),
    ("mian R { }", "found `mian`; did you mean `main`?", 1, 1),
    ("main R { gaur { a; } }", "unknown section `gaur`; did you mean `gar`?", 1, 10),
    ("main R { guarantees { a; } }", "unknown section `guarantees`; did you mean `gar`?", 1, 10),
    ("main R { env a; }", "missing `{` after `env`", 1, 14),
    ("main R { sys { a; } gar { a -> ; } }", "missing a formula after `->`", 1, 32),
    ("main R { gar { FG a; } }", "`FG` is read as a name; write the operators apart", 1, 16),
    ("main R { env { a;; } }", "stray `;`", 1, 18),
    ("main { }", "`main` needs the robot's name", 1, 6),
    ('main R { map "x.yaml"; }', "`map` goes at the top level", 1, 14),
    # blocks, declarations, names
    ("", "no robot", 1, 1),
    ("main R { env { a; } }\nmain R { env { b; } }", "robot `R` is declared twice (first at 1:6)",
     2, 6),
    ("main R { env { a; a; } }", "`a` is declared twice in robot R (first at 1:16)", 1, 19),
    ("main R { env { a; } sys { a; } }", "`a` is declared twice in robot R", 1, 27),
    ("main R { env { a && b; } }", "a declaration in `env` is a proposition name", 1, 16),
    ("main R { sys { S.b; } }" + S, "`S.b` belongs to robot S: declare it in env", 1, 16),
    ("main R { env { R.a; } }", "robot R names itself through `R.a`; write `a`", 1, 16),
    ("main R { env { Q.a; } }" + S, "no robot `Q` (in `Q.a`); robots: R, S", 1, 16),
    ("main R { env { S.x; } }\nmain S { sys { xx; } }",
     "`S.x` names no proposition of S (did you mean `S.xx`?); S declares: xx", 1, 16),
    ("main R { sys { go; } gar { G(go -> X goo); } }",
     "undeclared proposition `goo` in robot R (did you mean `go`?); declared: go", 1, 38),
    ("main R { sys { go; } gar { Xgo; } }", "`Xgo` is read as a name; did you mean `X go`?",
     1, 28),
    ("main R { sys { go; } gar { TRUE; } }", "did you mean `true`?", 1, 28),
    ("main R { sys { a; } gar { G(a -> S.b); } }" + S,
     "`S.b` is not declared in robot R's env; add `S.b;`", 1, 34),
    ("main R { sys { go; } gar { b; } }" + S,
     "`b` is a proposition of robot S: write `S.b` and declare it in env", 1, 28),
    ("main R { sys { a; b; } gar { a, b; } }", "separate formulas with `;`, not `,`", 1, 33),
    # ownership
    ("main R { env { w; } sys { a; } asm { !a; } }",
     "an initial assumption may mention only inputs; `a`, an output of R", 1, 38),
    ("main R { env { w; } sys { a; } asm { G(w -> X a); } }",
     "this assumption constrains the next value of `a`, an output of R", 1, 38),
    ("main R { env { S.b; } sys { a; } gar { G(a -> X S.b); } }" + S,
     "constrains the next value of `S.b`, a proposition of robot S, but no next output of R",
     1, 40),
    ("main R { env { S.b; } sys { a; } gar { G !S.b; } }" + S,
     "this guarantee constrains only `S.b`, a proposition of robot S, which R cannot control",
     1, 40),
    # outside GR(1)
    ("main R { env { w; } sys { a; } gar { F G a; } }", "F G p (eventually always) is not GR(1)",
     1, 38),
    ("main R { env { w; } sys { a; } gar { G(w -> F G a); } }",
     "under G, F, U, W and R are GR(1) only as G(p -> X..X phi)", 1, 38),
    ("main R { env { w; } sys { a; } gar { G(F a -> w); } }",
     "G(p -> phi) is GR(1) only with a propositional p", 1, 38),
    ("main R { env { w; } sys { a; } gar { G a || F a; } }",
     "a disjunction of temporal formulas is not GR(1)", 1, 38),
    ("main R { env { w; } sys { a; } asm { G(a -> w); } }",
     "this assumption constrains the current value of `a`, an output of R", 1, 38),
    ("main R { env { w; } sys { a; } gar { a U G w; } }",
     "p U q is rewritten to GR(1) only with propositional arguments", 1, 38),
    # regions
    ("main R { sys { A; } gar { GF B; } }", "`A` is a region of the map", 1, 16, ROOMS),
    ("main R { sys { a; } gar { GF D; } }",
     "undeclared proposition `D` in robot R; declared: a; regions: A, B, C", 1, 30, ROOMS),
    ("main R { sys { a; } gar { G(S.A -> a); } }" + S,
     "robot S mentions no region, so it does not move: `S.A` cannot be its location", 1, 29,
     ROOMS),
    ("main R { sys { a; } gar { GF Bb; } }", "`Bb` in robot R (did you mean `B`?)", 1, 30, ROOMS),
    ("main R { sys { a; } gar { G(X a) && GF true; } }\nmain S { sys { a; } asm { a; } }",
     "`a`, an output of S", 2, 27),
]


def _case_id(row):
    return row[1][:40]


def test_the_table_is_large_enough():
    assert len(BAD_SPECS) >= 30, len(BAD_SPECS)


@pytest.mark.parametrize("row", BAD_SPECS, ids=_case_id)
def test_bad_spec_reports_message_at_line_and_column(row):
    text, fragment, line, col = row[:4]
    map_path = row[4] if len(row) > 4 else None
    with pytest.raises(SpecErrors) as info:
        loads_mrs(text, path="t.mrs", map_path=map_path)
    errors = info.value.errors
    assert len(errors) == 1, [str(e) for e in errors]
    err = errors[0]
    assert fragment in err.message, err.message
    assert (err.span.line, err.span.col) == (line, col), str(err)
    assert str(err).startswith(f"t.mrs:{line}:{col}: error: "), str(err)


def test_errors_print_the_line_and_a_caret():
    with pytest.raises(SpecErrors) as info:
        loads_mrs("main R { sys { a; }\n  gar { G(a -> X a) }\n}", path="t.mrs")
    assert str(info.value).splitlines() == [
        "t.mrs:2:20: error: missing `;` after `)`",
        "      gar { G(a -> X a) }",
        "                       ^"]


def test_every_semantic_error_is_collected_in_source_order():
    text = ("main R { env { a; a; } sys { b; } gar { G(b -> X c); gar2; } }\n"
            "main T { gaur { x; } }\n")
    with pytest.raises(SpecErrors) as info:
        loads_mrs(text, path="t.mrs")
    got = [(e.span.line, e.span.col, e.message.split(";")[0]) for e in info.value.errors]
    assert got == [(1, 19, "`a` is declared twice in robot R (first at 1:16)"),
                   (1, 50, "undeclared proposition `c` in robot R, and no map is named, "
                    "so it is no region either"),
                   (1, 54, "undeclared proposition `gar2` in robot R, and no map is named, "
                    "so it is no region either"),
                   (2, 10, "unknown section `gaur`")], got


FIG6 = ROOT / "specs" / "paper" / "fig6.mrs"


def test_fig6_verbatim_gives_exactly_its_three_mistakes():
    with pytest.raises(SpecErrors) as info:
        load_mrs(FIG6)
    got = [(e.span.line, e.span.col, e.message) for e in info.value.errors]
    assert got == [
        (4, 5, "`R2.Mail` names no proposition of R2 (did you mean `R2.Mailbox`?); "
               "R2 declares: Mailbox, Deliver, InformR1_mail"),
        (17, 6, "undeclared proposition `CatchThief` in robot R1 (did you mean `Catch`?); "
                "declared: Waste, R2.Mail, R3.Thief, Pick, Catch, Patrol, Fetch"),
        (38, 8, "undeclared proposition `Region1` in robot R2, and no map is named, so it is "
                "no region either; declared: Mailbox, Deliver, InformR1_mail"),
    ], got
    assert str(info.value).splitlines()[0] == (
        f"{FIG6}:4:5: error: `R2.Mail` names no proposition of R2 (did you mean "
        "`R2.Mailbox`?); R2 declares: Mailbox, Deliver, InformR1_mail")


def test_a_missing_spec_file_is_one_line_naming_it(tmp_path):
    with pytest.raises(FileError) as info:
        load_mrs(tmp_path / "nope.mrs")
    assert str(info.value) == f"{tmp_path / 'nope.mrs'}: error: no such file"


def test_a_map_the_spec_names_that_is_not_there_is_an_error_at_the_map_statement(tmp_path):
    spec = tmp_path / "s.mrs"
    spec.write_text('// a robot\nmap "nothere.yaml";\nmain R { sys { a; } gar { GF a; } }\n')
    with pytest.raises(SpecErrors) as info:
        load_mrs(spec)
    assert str(info.value).splitlines() == [
        f"{spec}:2:1: error: no such map file {tmp_path / 'nothere.yaml'} (a relative path is "
        "relative to the spec's folder)",
        '    map "nothere.yaml";',
        "    ^~~~~~~~~~~~~~~~~~~"]


def test_a_quoted_line_is_the_line_named_whatever_control_characters_it_holds(tmp_path):
    """str.splitlines ends lines at \\x0b or \\x1c too; the parser does not."""
    spec = tmp_path / "s.mrs"
    spec.write_text('main R {\x0b sys { a; }\n  gar { GF b; } }\n')
    with pytest.raises(SpecErrors) as info:
        load_mrs(spec)
    lines = str(info.value).splitlines()
    assert lines[0].startswith(f"{spec}:1:9: error: unexpected character '\\x0b'"), lines
    assert lines[1:3] == ["    main R {? sys { a; }", "            ^"], lines


@pytest.mark.parametrize("files, fragment", [
    ({"nothere.yaml": "image: x.pgm\n"}, "nothere.yaml: error: the map has no regions file"),
    ({"nothere.yaml": "image: x.pgm\n", "nothere.regions.yaml": "map: [\n"},
     "nothere.regions.yaml: error: not valid YAML at line 2"),
    ({"nothere.yaml": "image: x.pgm\n",
      "nothere.regions.yaml": "map: nothere.yaml\nregions: []\n"},
     "nothere.regions.yaml: error: 'regions' must be a non-empty list"),
    ({"nothere.yaml": "image: x.pgm\n",
      "nothere.regions.yaml": "map: other.yaml\nregions: [{name: A, polygon: [[0,0],[1,0],[1,1]]}]\n"},
     "nothere.regions.yaml: error: its map is"),
    ({"nothere.yaml": "image: x.pgm\n",
      "nothere.regions.yaml": "map: nothere.yaml\nregions: [{name: A, polygon: [[0,0],[1,0],[1,1]]}]\n"},
     "nothere.yaml: error: missing key 'resolution'"),
])
def test_a_missing_or_malformed_map_is_one_line_naming_the_file(tmp_path, files, fragment):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    spec = tmp_path / "s.mrs"
    spec.write_text('map "nothere.yaml";\nmain R { sys { a; } gar { GF a; } }\n')
    with pytest.raises(FileError) as info:
        load_mrs(spec)
    message = str(info.value)
    assert fragment in message and "\n" not in message, message


def test_errors_are_the_documented_types():
    assert issubclass(SpecErrors, MrsError) and issubclass(FileError, MrsError)
