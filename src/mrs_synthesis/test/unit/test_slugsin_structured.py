"""The structuredslugs compiler: slugs' own compilation of the corpus, arithmetic, errors."""

import pytest
from solver_helpers import bench_dir, manifest_rows

from mrs_synthesis.bdd import Backend
from mrs_synthesis.bdd.encoding import SymbolicGame, primed, variable_order
from mrs_synthesis.errors import SpecErrors
from mrs_synthesis.inputs import load_games
from mrs_synthesis.logic.formula import evaluate
from mrs_synthesis.slugsin import load_slugsin
from mrs_synthesis.solver import solve
from mrs_synthesis.structuredslugs import parse_structuredslugs

# the structured files of every game slugs decides in under 5 s (the others build large BDDs)
PAIRS = [bench_dir() / "gr1" / r["file"].replace(".slugsin", ".structuredslugs") for r in manifest_rows(5.0)]
PAIRS = [p for p in PAIRS if p.exists()]


def _parts(game, sg):
    out = [sg.conjunction(getattr(game, p)) for p in ("env_init", "sys_init", "env_safety", "sys_safety")]
    justice = ("env_justice", "sys_justice")
    return out + [[sg.formula_bdd(c.formula) for c in getattr(game, p)] for p in justice]


@pytest.mark.skipif(not PAIRS, reason="../shared/bench is not present")
def test_corpus_compiles_to_slugs_own_slugsin():
    """Each .structuredslugs of the corpus gives the BDDs of its .slugsin (slugs' compiler)."""
    assert len(PAIRS) == 30, len(PAIRS)
    for path in PAIRS:
        mine = load_games(path)[0]
        theirs = load_slugsin(path.with_suffix(".slugsin"))
        assert (mine.inputs, mine.outputs) == (theirs.inputs, theirs.outputs), path
        backend = Backend("cudd")
        for name in variable_order(theirs):
            backend.bdd.declare(name, primed(name))
        want = _parts(theirs, SymbolicGame(theirs, backend))
        assert _parts(mine, SymbolicGame(mine, backend)) == want, path


def _game(body, decls="[INPUT]\nx: 2...6\ngo\n[OUTPUT]\ny: 0...3\n"):
    return parse_structuredslugs(decls + body, "t.structuredslugs")


def test_integers_are_offset_binary_with_range_constraints():
    g = _game("[SYS_TRANS]\ny' + 2 = x\n")
    assert g.inputs == ["x@0.2.6", "x@1", "x@2", "go"] and g.outputs == ["y@0.0.3", "y@1"], g.inputs
    ranges = [c for c in g.env_init + g.env_safety if c.origin == "range"]
    assert [c.text for c in ranges] == ["range of x: 2<=x<=6", "range of x: 2<=x'<=6"], ranges
    assert [c for c in g.sys_init + g.sys_safety if c.origin == "range"] == []    # 2 bits, 4 values
    f = g.sys_safety[0].formula
    names = ["x@0.2.6", "x@1", "x@2"]
    for code in range(8):
        for ynext in range(4):
            now = dict(zip(names, [bool(code >> i & 1) for i in range(3)]), go=False, **{"y@0.0.3": False,
                                                                                         "y@1": False})
            nxt = dict(now, **{"y@0.0.3": bool(ynext & 1), "y@1": bool(ynext & 2)})
            assert evaluate(f, now, nxt) == (ynext + 2 == code + 2), (code, ynext)


@pytest.mark.parametrize("op, test", [("<", lambda a, b: a < b), ("<=", lambda a, b: a <= b),
                                      (">", lambda a, b: a > b), (">=", lambda a, b: a >= b),
                                      ("=", lambda a, b: a == b), ("!=", lambda a, b: a != b)])
def test_comparisons_with_carries(op, test):
    g = _game(f"[SYS_INIT]\nx + y + 1 {op} 7\n")
    f = g.sys_init[0].formula
    for xc in range(8):
        for yv in range(4):
            now = {"x@0.2.6": bool(xc & 1), "x@1": bool(xc & 2), "x@2": bool(xc & 4), "go": False,
                   "y@0.0.3": bool(yv & 1), "y@1": bool(yv & 2)}
            assert evaluate(f, now) == test(xc + 2 + yv + 1, 7), (op, xc, yv)


def test_boolean_precedence_and_prefix_lines():
    g = _game("[SYS_TRANS]\ngo -> go' <-> X go & !go | TRUE\n| go ! go'\n")
    infix, prefix = (c.formula for c in g.sys_safety)
    for a in (False, True):
        for b in (False, True):
            now, nxt = {"go": a}, {"go": b}
            # ((go -> go') <-> ((X go & !go) | TRUE)): `<->` loosest, `->` next, `&` over `|`
            assert evaluate(infix, now, nxt) == ((not a) or b), (a, b)
            assert evaluate(prefix, now, nxt) == (a or not b)


def test_a_structured_game_solves_like_its_meaning():
    # y must follow x (clamped): realizable; y must exceed x's maximum: unrealizable
    ok = _game("[SYS_TRANS]\n(x' <= 3 -> y' = x') & (x' > 3 -> y' = 3)\n")
    bad = _game("[SYS_INIT]\ny > x\n[ENV_INIT]\nx = 6\n")
    assert (solve(ok).realizable, solve(bad).realizable) == (True, False)


@pytest.mark.parametrize("body, fragment, line, col", [
    ("[SYS_TRANS]\nx - 1 = y\n", "`-` is not supported", 7, 3),
    ("[SYS_TRANS]\nx & go\n", "`&` needs formulas, not numbers", 7, 1),
    ("[SYS_TRANS]\ngo = 3\n", "`=` compares numbers, not formulas", 7, 1),
    ("[SYS_TRANS]\nz = 3\n", "undeclared variable `z`", 7, 1),
    ("[SYS_TRANS]\n(go & go'\n", "expected `)` to close the `(` at column 1", 7, 10),
    ("[SYS_TRANS]\nG go\n", "temporal operator `G` is not allowed", 7, 1),
    ("[SYS_TRANS]\nx\n", "a number is not a formula", 7, 1),
    ("[SYS_TRANS]\nX (go & X go)\n", "X of a formula that already uses next values", 7, 1),
    ("[ENV_TRANS]\ny' = 1\n", "cannot constrain the next value of outputs", 7, 1),
])
def test_error_table(body, fragment, line, col):
    with pytest.raises(SpecErrors) as info:
        _game(body)
    err = info.value.errors[0]
    assert fragment in err.message and (err.span.line, err.span.col) == (line, col), str(err)
    assert str(err).startswith(f"t.structuredslugs:{line}:{col}: error: "), str(err)


def test_declaration_errors():
    with pytest.raises(SpecErrors) as info:
        parse_structuredslugs("[INPUT]\nx: 5...2\nx@1\ny: -1...3\n", "d.structuredslugs")
    got = [(e.span.line, e.message.split(";")[0]) for e in info.value.errors]
    assert got == [(2, "the range 5...2 of `x` is empty"),
                   (3, "`x@1` is not a declaration (`name` or `name: min...max`"),
                   (4, "the range of `y` starts below 0")], got
