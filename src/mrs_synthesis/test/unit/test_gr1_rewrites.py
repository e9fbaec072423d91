"""The rewrites to GR(1) are equivalences: on every lasso-shaped trace, a formula holds iff
the GR(1) conjuncts it was rewritten into hold, with the fresh variables following their
(deterministic) definitions. Checked on random traces for every rewrite shape, written
as a guarantee and as an assumption."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mrs_synthesis.gr1 import Item, sort_into_game
from mrs_synthesis.logic.formula import (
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
    to_text,
    variables,
)
from mrs_synthesis.spec import parse_formula

INPUTS, OUTPUTS = ["a", "b"], ["c", "d"]


def evaluate_on_lasso(f, trace, loop):
    """Truth values of LTL formula `f` at each position of the lasso `trace` (a list of
    {name: bool}) whose last position is followed by position `loop`."""
    n = len(trace)
    succ = list(range(1, n)) + [loop]

    def fix(step, start):
        val = [start] * n
        while True:
            new = [step(i, val) for i in range(n)]
            if new == val:
                return val
            val = new

    def ev(g):
        if isinstance(g, Const):
            return [g.value] * n
        if isinstance(g, Var):
            return [bool(s[g.name]) for s in trace]
        if isinstance(g, Not):
            return [not v for v in ev(g.arg)]
        if isinstance(g, (And, Or)):
            cols = [ev(x) for x in g.args]
            op = all if isinstance(g, And) else any
            return [op(col[i] for col in cols) for i in range(n)]
        if isinstance(g, Next):
            v = ev(g.arg)
            return [v[succ[i]] for i in range(n)]
        if isinstance(g, Globally):
            p = ev(g.arg)
            return fix(lambda i, v: p[i] and v[succ[i]], True)
        if isinstance(g, Finally):
            p = ev(g.arg)
            return fix(lambda i, v: p[i] or v[succ[i]], False)
        p, q = ev(g.left), ev(g.right)
        if isinstance(g, Implies):
            return [(not x) or y for x, y in zip(p, q)]
        if isinstance(g, Iff):
            return [x == y for x, y in zip(p, q)]
        if isinstance(g, Xor):
            return [x != y for x, y in zip(p, q)]
        if isinstance(g, Until):
            return fix(lambda i, v: q[i] or (p[i] and v[succ[i]]), False)
        if isinstance(g, WeakUntil):
            return fix(lambda i, v: q[i] or (p[i] and v[succ[i]]), True)
        if isinstance(g, Release):
            return fix(lambda i, v: q[i] and (p[i] or v[succ[i]]), True)
        raise TypeError(g)

    return ev(f)


def with_auxiliary(game, trace, loop):
    """The lasso of `trace` extended by the game's fresh variables, each following its
    definition ``X v <-> e`` (or ``X v``) from its initial value (sys_init, else false)."""
    defs = {}
    for c in game.sys_safety:
        f = c.formula
        if isinstance(f, Next) and isinstance(f.arg, Var) and f.arg.name in game.auxiliary:
            defs[f.arg.name] = Const(True)
        elif (isinstance(f, Iff) and isinstance(f.left, Next) and isinstance(f.left.arg, Var)
              and f.left.arg.name in game.auxiliary):
            defs[f.left.arg.name] = f.right
    assert set(defs) == set(game.auxiliary), (defs, game.auxiliary)
    aux = {}
    for v in game.auxiliary:
        inits = [c.formula for c in game.sys_init if v in variables(c.formula)[0]]
        ok = [val for val in (False, True)
              if all(evaluate_on_lasso(f, [{**trace[0], **aux, v: val}], 0)[0] for f in inits
                     if variables(f)[0] <= set(trace[0]) | set(aux) | {v})]
        aux[v] = ok[0] if ok else False
    n = len(trace)
    states, seen, pos = [], {}, 0
    while True:
        key = (pos, tuple(sorted(aux.items())))
        if pos >= loop and key in seen:
            return states, seen[key]
        if pos >= loop:
            seen[key] = len(states)
        states.append({**trace[pos], **aux})
        nxt = pos + 1 if pos + 1 < n else loop
        two = [{**trace[pos], **aux}, {**trace[nxt], **{k: False for k in aux}}]
        aux = {v: evaluate_on_lasso(e, two, 1)[0] for v, e in defs.items()}
        pos = nxt


def gr1_holds(game, side, trace, loop):
    """Whether the parts of `side` (and the sys definitions of the fresh variables) hold."""
    n = len(trace)

    def everywhere(f):
        return all(evaluate_on_lasso(f, trace, loop))

    def in_loop(f):
        return any(evaluate_on_lasso(f, trace, loop)[loop:])

    init = all(evaluate_on_lasso(c.formula, trace, loop)[0] for c in getattr(game, f"{side}_init"))
    safe = all(everywhere(c.formula) for c in getattr(game, f"{side}_safety"))
    just = all(in_loop(c.formula) for c in getattr(game, f"{side}_justice"))
    assert n and all(everywhere(c.formula) for c in game.sys_safety
                     if c.origin.startswith("rewrite") and side == "env"), "definitions"
    return init and safe and just


SHAPES = [
    "G(a -> F b)", "F a", "F(a && !b)", "a U b", "a W b", "a R b", "(a || b) U (a && b)",
    "!G !a", "G(a && (b -> F a))", "G(X X a -> X X b)", "G(a -> X X b)", "G(X a -> X X X b)",
    "GF(a && X X b)", "GF(X X X !a)", "X X a", "X a", "X X (a -> X b)", "G(X(a && X !b))",
    # G(p -> X^j phi), p, q, r with X
    "G(a && X b -> F(a && b))", "G(a -> F X b)", "G(a -> X F b)", "G(a -> X X F !b)",
    "G(a -> X(!b U a))", "G(a -> X X (b U a))", "G(a -> ((b <-> X a) U !b))",
    "G(a -> (b W !a))", "G(a -> X(b W !a))", "G(a && b -> X(b R a))", "G(!a || (b U a))",
    "G(X X a -> F b)", "G(X X X a -> (X b W a))", "G(a -> (b U X X a))", "G(a -> G b)",
    "G(a -> X G !b)", "G(a -> F b && X !b)", "G(a -> X(F b && G a))",
    # top-level F, U, W with X in the arguments
    "F X a", "a U X b", "X a W (b && X b)",
]
# G(q U r), G(q W r), G(q R r) and G X^j of them need no monitor: G(q || r) (and G F r)
DECOMPOSED = ["G(a U b)", "G(a W b)", "G((a -> b) R a)", "G(X(a U b))", "G(a U X X b)"]

lassos = st.integers(1, 6).flatmap(lambda n: st.tuples(
    st.lists(st.fixed_dictionaries({v: st.booleans() for v in INPUTS + OUTPUTS}),
             min_size=n, max_size=n),
    st.integers(0, n - 1)))


@pytest.mark.parametrize("side", ["sys", "env"])
@pytest.mark.parametrize("text", SHAPES + DECOMPOSED)
@settings(max_examples=30, deadline=None)
@given(lasso=lassos)
def test_rewrite_is_equivalent_on_lassos(text, side, lasso):
    trace, loop = lasso
    f = parse_formula(text)
    item = Item(f, f.span, text)
    game = sort_into_game("R", INPUTS, OUTPUTS, [item] if side == "env" else [],
                          [item] if side == "sys" else [], source="<test>",
                          check_ownership=False)
    states, states_loop = with_auxiliary(game, trace, loop)
    want = evaluate_on_lasso(f, trace, loop)[0]
    got = gr1_holds(game, side, states, states_loop)
    assert got == want, (text, side, trace, loop, states, states_loop)


def test_every_shape_is_rewritten_with_fresh_variables():
    for text in SHAPES:
        f = parse_formula(text)
        game = sort_into_game("R", INPUTS, OUTPUTS, [], [Item(f, f.span, text)],
                              source="<test>", check_ownership=False)
        needs_none = text == "GF(X X X !a)"      # shifted two steps: GF X !a, no history
        assert bool(game.auxiliary) != needs_none, (text, game.auxiliary)
        assert all("@" in v for v in game.auxiliary), game.auxiliary
        assert game.outputs == OUTPUTS + game.auxiliary, game.outputs


def test_decomposed_shapes_need_no_fresh_variables():
    for text in DECOMPOSED:
        f = parse_formula(text)
        game = sort_into_game("R", INPUTS, OUTPUTS, [], [Item(f, f.span, text)],
                              source="<test>", check_ownership=False)
        assert game.auxiliary == [] or text == "G(a U X X b)", (text, game.auxiliary)


def test_obligation_parts_are_the_documented_ones():
    def parts(text, side="sys"):
        f = parse_formula(text)
        item = [Item(f, f.span, text)]
        game = sort_into_game("R", INPUTS, OUTPUTS, item if side == "env" else [],
                              item if side == "sys" else [], source="<test>",
                              check_ownership=False)
        return {name: [to_text(c.formula) for c in cs] for name, cs in game.parts() if cs}

    assert parts("G(a -> X(!b U a))") == {
        "sys_init": ["!open@1"],
        "sys_safety": ["X open@1 <-> a || open@1 && !a", "open@1 -> a || !b"],
        "sys_justice": ["!open@1 || a"]}
    assert parts("G(a && X b -> F(c && d))") == {
        "sys_init": ["!pending@1"],
        "sys_safety": ["X pending@1 <-> (pending@1 || a && X b) && !(c && d)"],
        "sys_justice": ["!pending@1"]}
    assert parts("G(a -> X X (b W c))", "env") == {
        "sys_init": ["!trigger@1.prev1", "!open@1"],
        "sys_safety": ["X trigger@1.prev1 <-> a", "X open@1 <-> trigger@1.prev1 || open@1 && !c"],
        "env_safety": ["open@1 -> c || b"]}
    assert parts("G(a U b)", "env") == {
        "env_init": ["a || b"], "env_safety": ["X(a || b)"], "env_justice": ["b"]}


GF_IMPLICATIONS = [
    "(GF a && GF !b) -> GF c", "(GF a) -> (GF c && G(c -> X d) && !d)", "!(GF a && GF !a)",
    "(G G F(a && X b)) -> G(a -> X c)", "GF a -> false", "GF a -> (G F X X c && d)",
]


@pytest.mark.parametrize("text", GF_IMPLICATIONS)
@settings(max_examples=30, deadline=None)
@given(lasso=lassos)
def test_gf_implication_is_equivalent_on_lassos(text, lasso):
    """The guarantee holds iff the GR(1) winning condition does: the system's init and
    safety (the monitors' definitions), and all environment goals -> all system goals."""
    trace, loop = lasso
    f = parse_formula(text)
    game = sort_into_game("R", INPUTS, OUTPUTS, [], [Item(f, f.span, text)], source="<test>",
                          check_ownership=False)
    assert game.env_justice and not (game.env_init or game.env_safety), game
    states, states_loop = with_auxiliary(game, trace, loop)

    def in_loop(c):
        return any(evaluate_on_lasso(c.formula, states, states_loop)[states_loop:])

    defined = all(evaluate_on_lasso(c.formula, states, states_loop)[0] for c in game.sys_init) \
        and all(all(evaluate_on_lasso(c.formula, states, states_loop)) for c in game.sys_safety)
    assert defined, "definitions"
    got = not all(map(in_loop, game.env_justice)) or all(map(in_loop, game.sys_justice))
    want = evaluate_on_lasso(f, trace, loop)[0]
    assert got == want, (text, trace, loop, states, states_loop)
