"""Every error of a .mrs file in one run: syntax errors with recovery, then the name,
ownership and GR(1) errors of every robot, sorted by position (exact positions), and the
CLI's count line."""

import subprocess
import sys

import pytest

from mrs_synthesis.errors import Source, SpecErrors
from mrs_synthesis.spec import loads_mrs
from mrs_synthesis.spec.parser import parse_spec
from mrs_synthesis.spec.recovery import MAX_SYNTAX_ERRORS

FOUR_SYNTAX = """\
main R1 {
  env { Waste R2.Mail; }
  sys { Pick; }
  asm { G(Pick => X !Waste); }
  gar {
    !Pick;
    G(X Waste -> X Pick;
    GF Pck;
  }
}

main R2 {
  sys { Mail; }
  gar { !Mail; GF Mail }
}
"""


def errors_of(text, **kw):
    with pytest.raises(SpecErrors) as info:
        loads_mrs(text, path="t.mrs", **kw)
    return [(e.span.line, e.span.col, e.message) for e in info.value.errors]


def test_four_syntax_mistakes_are_four_errors_and_a_name_error_after_them_is_reported():
    got = errors_of(FOUR_SYNTAX)
    assert got == [
        (2, 15, "missing `;` (or an operator) between `Waste` and `R2.Mail`"),
        (4, 16, "unknown operator `=>`; implication is `->`"),
        (7, 24, "missing `)`: the `(` at 7:6 is not closed"),
        (8, 8, "undeclared proposition `Pck` in robot R1 (did you mean `Pick`?); declared: Pick"),
        (14, 23, "missing `;` after `Mail`"),
    ], got


# (spec, [(line, col, message fragment), ...]): the syntax errors recovery reports, and
# nothing that the recovery itself would cause.
SYNTAX_ROWS = [
    ("main R {\n sys { a b; }\n sys { c }\n gar { G(a => c);\n  G(a -> ;\n }\n}",
     [(2, 9, "missing `;` after `a`"), (3, 9, "missing `;` after `c`"),
      (4, 12, "unknown operator `=>`"), (5, 10, "missing a formula after `->`")]),
    ("main R1 { sys { b; } gar { GF b; }\nmain R2 { sys { c; } gar { GF c; } }",
     [(2, 1, "missing `}` before `main`: the `{` at 1:9 is not closed")]),
    ("mian R1 { sys { a; } }\nmain R2 { sys { x; } gar { x y; } }",
     [(1, 1, "found `mian`; did you mean `main`?"), (2, 29, "missing `;` after `x`"),
      (2, 30, "undeclared proposition `y` in robot R2")]),
    ("main R { sys { a; } gar { a; ; a -> ; (a; a); } }",
     [(1, 30, "stray `;`"), (1, 37, "missing a formula after `->`"),
      (1, 41, "missing `)`: the `(` at 1:39 is not closed"), (1, 44, "unbalanced `)`")]),
    ("main R { sys { a; } gar { ~a; a and a; [] a; a' ; } }",
     [(1, 27, "negation is `!`"), (1, 33, "unknown operator `and`"),
      (1, 40, "always is `G`"), (1, 47, "the next value is `X a`")]),
    ("main R { sys { a; } gar { GF a; }", [(1, 34, "missing `}`: the `{` at 1:8 is not closed")]),
    # a skipped block's robot: the uses of its propositions by others are not errors
    ("mian R1 { sys { a; } }\nmain R2 { env { R1.a; } sys { b; } gar { G(R1.a -> X b); } }",
     [(1, 1, "found `mian`; did you mean `main`?")]),
    ("main R { } }\nmain S { sys { b; } gar { GF b; } } }",
     [(1, 12, "unbalanced `}`"), (2, 37, "unbalanced `}`")]),
]


@pytest.mark.parametrize("text, want", SYNTAX_ROWS, ids=[str(i) for i in range(len(SYNTAX_ROWS))])
def test_syntax_errors_are_all_reported_at_their_positions(text, want):
    got = errors_of(text)
    assert [(line, col) for line, col, _ in got] == [(line, col) for line, col, _ in want], got
    for (_, _, message), (_, _, fragment) in zip(got, want):
        assert fragment in message, (message, fragment)


def test_a_syntax_error_in_one_robot_hides_no_name_ownership_or_gr1_error_of_another():
    text = ("main R1 { env { w; } sys { a; } gar { G(a => w); } }\n"
            "main R2 { env { v; } sys { b; } asm { G(v -> X b); } gar { F G b; GF bb; } }\n"
            "main R3 { env { R9.x; } sys { c; } gar { G !R2.v; GF c; } }\n")
    got = errors_of(text)
    assert [(line, col) for line, col, _ in got] == [
        (1, 43), (2, 39), (2, 60), (2, 70), (3, 17), (3, 45)], got
    messages = [m for _, _, m in got]
    assert "unknown operator `=>`" in messages[0]
    assert "constrains the next value of `b`, an output of R2" in messages[1]
    assert "F G p (eventually always) is not GR(1)" in messages[2]
    assert "undeclared proposition `bb` in robot R2 (did you mean `b`?)" in messages[3]
    assert "no robot `R9`" in messages[4]
    assert "`R2.v` is not declared in robot R3's env" in messages[5]


def test_name_errors_do_not_hide_the_robots_ownership_and_gr1_errors():
    """Before, a robot with a name error was not sorted at all."""
    text = ("main R { env { w; } sys { a; } asm { !a; } gar { GF aa; F G a; G(w -> X a); } }\n")
    got = errors_of(text)
    assert [(line, col) for line, col, _ in got] == [(1, 38), (1, 53), (1, 57)], got
    assert "an initial assumption may mention only inputs" in got[0][2]
    assert "undeclared proposition `aa` in robot R (did you mean `a`?)" in got[1][2]
    assert "F G p (eventually always) is not GR(1)" in got[2][2]


def test_a_misspelt_region_gets_did_you_mean(tmp_path):
    from pathlib import Path
    rooms = str(Path(__file__).resolve().parent.parent / "data" / "spec" / "maps" / "rooms.yaml")
    got = errors_of("main R { sys { a; } gar { GF Bb; G(a -> Cc); } }", map_path=rooms)
    assert [(line, col) for line, col, _ in got] == [(1, 30), (1, 41)], got
    assert "(did you mean `B`?)" in got[0][2] and "(did you mean `C`?)" in got[1][2], got


def test_a_skipped_declaration_does_not_make_its_uses_errors():
    """`sys { a b => c; }`: the statement is skipped after its first error; `b` and `c`
    may be what the user meant to declare, so their uses are not reported, but `d` is."""
    got = errors_of("main R { sys { a b => c; } gar { GF b; GF c; GF d; } }")
    assert [(line, col) for line, col, _ in got] == [(1, 17), (1, 49)], got
    assert "undeclared proposition `d`" in got[1][2], got


def test_recovery_stops_after_max_errors():
    text = "main R { sys { a; } gar { " + "a => a; " * (MAX_SYNTAX_ERRORS + 50) + "} }"
    with pytest.raises(SpecErrors) as info:
        parse_spec(Source(text, "t.mrs"), recover=True)
    assert len(info.value.errors) == MAX_SYNTAX_ERRORS


def test_recovery_survives_every_truncation_and_every_deleted_character_of_a_spec():
    """No exception but SpecErrors, whatever prefix or one-character deletion of a real
    spec it reads, and every error points into the text and quotes the line it names."""
    text = FOUR_SYNTAX
    for k in range(len(text)):
        for variant in (text[:k], text[:k] + text[k + 1:]):
            try:
                loads_mrs(variant, path="t.mrs")
            except SpecErrors as exc:
                lines = variant.split("\n")
                assert 1 <= len(exc.errors) <= MAX_SYNTAX_ERRORS + 20, (variant, len(exc.errors))
                for e in exc.errors:
                    line, col = e.span.line, e.span.col
                    assert 1 <= line <= len(lines) and 1 <= col <= len(lines[line - 1]) + 1, (
                        variant, str(e))
                    assert (e.source_line or "") == lines[line - 1], (variant, str(e))


def test_the_cli_prints_every_error_then_a_count_line(tmp_path):
    spec = tmp_path / "four.mrs"
    spec.write_text(FOUR_SYNTAX)
    proc = subprocess.run([sys.executable, "-m", "mrs_synthesis", "synthesize", str(spec)],
                          capture_output=True, text=True, timeout=120)
    assert (proc.returncode, proc.stdout) == (2, ""), proc
    lines = proc.stderr.splitlines()
    heads = [line for line in lines if ": error: " in line]
    assert [h.split(": error: ")[0] for h in heads] == [
        f"{spec}:2:15", f"{spec}:4:16", f"{spec}:7:24", f"{spec}:8:8", f"{spec}:14:23"], lines
    assert lines[-1] == f"{spec}: 5 errors", lines
    assert len(lines) == 5 * 3 + 1 and "Traceback" not in proc.stderr, lines


def test_the_readme_error_example_is_what_synthesize_prints():
    """docs/errors.md "Input limits and errors": its console block, run as written from the root."""
    import re
    import shlex
    from pathlib import Path
    root = Path(__file__).resolve().parents[4]
    section = (root / "docs" / "errors.md").read_text().split("# Input limits and errors\n", 1)[1]
    section = section.split("\n## ", 1)[0]
    (block,) = re.findall(r"```console\n(.*?)```", section, re.S)
    command, *want = block.splitlines()
    argv = shlex.split(command[2:])
    assert argv[:3] == ["python", "-m", "mrs_synthesis"], argv
    proc = subprocess.run([sys.executable] + argv[1:], capture_output=True, text=True,
                          timeout=120, cwd=root)
    assert (proc.returncode, proc.stdout) == (2, ""), proc
    assert proc.stderr.splitlines() == want, proc.stderr
