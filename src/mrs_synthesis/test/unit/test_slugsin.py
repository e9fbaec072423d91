"""The slugsin reader: sections, prefix formulas, memories, primes, comments, errors."""

import pytest
from solver_helpers import DATA, bench_dir

from mrs_synthesis.bdd.encoding import encode
from mrs_synthesis.errors import FileError, SpecErrors
from mrs_synthesis.logic.formula import FALSE, TRUE, And, Next, Not, Or, Var, Xor, evaluate
from mrs_synthesis.slugsin import load_slugsin, parse_slugsin


def test_sections_and_formulas():
    g = parse_slugsin("# comment\n[INPUT]\nx\n\n[OUTPUT]\na # trailing comment\nb\n"
                      "[ENV_INIT]\n! x\n[SYS_TRANS]\n| & a b' ^ x a\n1\n[SYS_LIVENESS]\na'\n",
                      "t.slugsin")
    assert g.name == "t", g.name
    assert (g.inputs, g.outputs) == (["x"], ["a", "b"]), (g.inputs, g.outputs)
    assert [c.formula for c in g.env_init] == [Not(Var("x"))]
    want = Or((And((Var("a"), Next(Var("b")))), Xor(Var("x"), Var("a"))))
    assert [c.formula for c in g.sys_safety] == [want, TRUE], g.sys_safety
    assert [c.formula for c in g.sys_justice] == [Next(Var("a"))]
    assert g.env_justice == [] and g.env_safety == [] and g.sys_init == []
    c = g.sys_safety[0]
    assert (str(c.span), c.text) == ("t.slugsin:11:1", "| & a b' ^ x a"), (str(c.span), c.text)


def test_fast_and_slow_output_sections():
    """slugs' --IROSfastslow format: [OUTPUT_S] outputs are slow, [OUTPUT_F] fast, in file
    order; the slugsin export writes the same sections back, TLSF refuses them."""
    g = parse_slugsin("[INPUT]\nx\n[OUTPUT_F]\nf\n[OUTPUT_S]\ns\nt\n[OUTPUT_F]\ng\n"
                      "[SYS_TRANS]\n| s' f'\n", "fs.slugsin")
    assert (g.outputs, g.slow_outputs) == (["f", "s", "t", "g"], ["s", "t"])
    from mrs_synthesis.errors import MrsError
    from mrs_synthesis.export.slugsin_writer import slugsin_text
    from mrs_synthesis.export.tlsf_writer import tlsf_text
    back = parse_slugsin(slugsin_text(g), "back.slugsin")
    assert (sorted(back.outputs), back.slow_outputs) == (["f", "g", "s", "t"], ["s", "t"])
    with pytest.raises(MrsError, match="slow outputs .* which TLSF cannot express"):
        tlsf_text(g)


def test_memory_cells_are_shared_and_innermost():
    g = load_slugsin(DATA / "memory.slugsin")
    f1, f2 = (c.formula for c in g.sys_safety)
    # $ 3 | x z & ? 0 a' | ? 1 ! ? 0  ==  (x | z) -> a'
    assert f1.args[0].args[0] is f1.args[1].arg, f1          # the cell `? 0` is one node
    for x in (False, True):
        for z in (False, True):
            for a in (False, True):
                now, nxt = {"x": x, "z": z, "a": False}, {"x": False, "z": False, "a": a}
                assert evaluate(f1, now, nxt) == ((not (x or z)) or a)
                assert evaluate(f2, now, nxt) == ((not z) or a)


def test_deep_chains_need_no_recursion():
    n = 5000
    line = "& a " * n + "a"
    g = parse_slugsin(f"[OUTPUT]\na\n[SYS_INIT]\n{line}\n")
    sg = encode(g)                       # the encoder is iterative too
    assert sg.sys_init == sg.bdd.var("a")


@pytest.mark.parametrize("text, fragment, line, col", [
    ("[INPUT]\nx\n[SYS_TRANS]\n& x\n", "needs 1 more operand", 4, 4),
    ("[INPUT]\nx\n[SYS_TRANS]\n& x y\n", "undeclared variable `y`; declared: x", 4, 5),
    ("[INPUT]\nx\n[SYS_TRANS]\nx x\n", "unexpected `x` after a complete formula", 4, 3),
    ("[INPUT]\nx\n[SYS_TRANS]\n? 0\n", "`?` outside a memory", 4, 1),
    ("[INPUT]\nx\n[SYS_TRANS]\n$ 2 x ? 1\n", "`? 1` refers to a memory element not defined yet", 4, 9),
    ("[INPUT]\nx\n[SYS_TRANS]\n$ x\n", "`$` must be followed by a number", 4, 3),
    ("[INPUT]\nx\n[SYS_TRANS]\n$ 2 x\n", "ends inside `$ 2` after 1 of its 2 elements", 4, 6),
    ("[INPUT]\nx\n[SYS_TRANS]\n& x %\n", "unexpected `%`", 4, 5),
    ("[INPUTS]\nx\n", "unknown section `[INPUTS]`", 1, 1),
    ("x\n[INPUT]\ny\n", "a line outside any section", 1, 1),
    ("[INPUT]\nx\nx\n", "variable `x` is declared twice", 3, 1),
    ("[INPUT]\nx: 0...3\n", "belong in .structuredslugs", 2, 1),
    ("[INPUT]\nx\n[OUTPUT]\na\n[ENV_TRANS]\na'\n", "cannot constrain the next value of outputs a", 6, 1),
    ("[INPUT]\nx\n[OUTPUT]\na\n[ENV_INIT]\na\n", "may mention inputs only, not a", 6, 1),
    ("[INPUT]\nx\n[SYS_INIT]\nx'\n", "an initial guarantee cannot use X", 4, 1),
])
def test_error_table(text, fragment, line, col):
    with pytest.raises(SpecErrors) as info:
        parse_slugsin(text, "bad.slugsin")
    err = info.value.errors[0]
    assert fragment in err.message, err.message
    assert (err.span.line, err.span.col) == (line, col), str(err)
    assert str(err).startswith(f"bad.slugsin:{line}:{col}: error: "), str(err)
    assert "^" in str(err).splitlines()[-1], str(err)


def test_every_error_of_a_file_is_reported_in_order():
    with pytest.raises(SpecErrors) as info:
        load_slugsin(DATA / "errors.slugsin")
    got = [(e.span.line, e.span.col) for e in info.value.errors]
    assert got == [(8, 1), (11, 4), (12, 5)], got


def test_missing_file_is_one_line():
    with pytest.raises(FileError) as info:
        load_slugsin("/nonexistent/x.slugsin")
    assert str(info.value) == "/nonexistent/x.slugsin: error: no such file", str(info.value)


def test_constants_and_empty_file():
    g = parse_slugsin("[OUTPUT]\na\n[SYS_INIT]\n0\n1\n")
    assert [c.formula for c in g.sys_init] == [FALSE, TRUE]
    empty = parse_slugsin("")
    assert (empty.inputs, empty.outputs, empty.all_conjuncts()) == ([], [], [])


def _bench_files():
    root = bench_dir()
    return sorted((root / "gr1").rglob("*.slugsin")) if root else []


@pytest.mark.skipif(bench_dir() is None, reason="../shared/bench is not present")
def test_every_benchmark_file_parses():
    files = _bench_files()
    assert len(files) == 88, len(files)
    for path in files:
        g = load_slugsin(path)
        assert g.inputs or g.outputs, path
