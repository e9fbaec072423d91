"""The analyses (`mrs_synthesis.analysis`) against brute force on random small games:
every answer is checked by its definition, on all states and moves enumerated."""

from analysis_helpers import (
    as_set,
    bdd_states,
    clause_formula,
    condition,
    env_keeps,
    fair,
    forcing_game,
    joint,
    reach,
    realizable,
    separated_at_start,
    start_states,
    with_env,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from solver_helpers import Explicit, brute_force, check_automaton, random_games

from mrs_synthesis.analysis.common import Encoded, assumption_groups
from mrs_synthesis.analysis.cooperative import CooperativeStrategy, cooperative_automaton
from mrs_synthesis.analysis.interesting import interesting_run
from mrs_synthesis.analysis.needed import needed_assumptions
from mrs_synthesis.analysis.recovery import recovery_automaton
from mrs_synthesis.analysis.separation import forcing_region, well_separation
from mrs_synthesis.analysis.vacuity import defines_monitor, vacuous_requirements
from mrs_synthesis.analysis.weaken import weakened_assumptions
from mrs_synthesis.bdd.encoding import encode
from mrs_synthesis.game import Conjunct, Game
from mrs_synthesis.logic.formula import TRUE, Var, evaluate
from mrs_synthesis.solver import solve
from mrs_synthesis.strategy import SymbolicStrategy, explicit_graph
from mrs_synthesis.verify import verify_automaton

SETTINGS = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
INIT = st.sampled_from(["default", "robotics"])


def encoded(game):
    return Encoded(encode(game))


@SETTINGS
@given(random_games(primed_justice=True))
def test_forcing_region_is_where_the_environment_cannot_keep_its_assumptions(game):
    ex = Explicit(game)
    enc = encoded(game)
    got = bdd_states(enc.sg, forcing_region(enc).winning)
    assert got == as_set(ex, set(ex.states) - env_keeps(ex)), (got, game)
    # the same as the brute-force GR(1) solver's winning set of the game with goal FALSE
    assert got == brute_force(forcing_game(game))[0]


@SETTINGS
@given(random_games(primed_justice=True), INIT)
def test_separation_verdict_counts_core_and_run(game, init):
    ex = Explicit(game)
    enc = encoded(game)
    sep = well_separation(enc, init)

    def satisfiable(members):
        return any(all(evaluate(c.formula, xv) for m in members for p, c in m.conjuncts
                       if p == "env_init") for xv in ex.xs)

    if not satisfiable(enc.assumptions):
        assert not sep.well_separated and not satisfiable(sep.contradiction), sep
        for m in sep.contradiction:
            assert satisfiable([c for c in sep.contradiction if c is not m]), m
        return
    forced = set(ex.states) - env_keeps(ex)
    start = start_states(ex)
    reached = reach(ex, start)
    assert (sep.reachable, sep.forced) == (len(reached), len(reached & forced)), sep
    assert (sep.initial, sep.starts) == (len(start), len(set(start) & forced)), sep
    assert sep.well_separated == (not reached & forced), sep
    if sep.well_separated:
        return
    witness = frozenset(sep.run.steps[sep.prefix].items())
    assert witness in as_set(ex, forced)
    members = enc.assumptions

    def forces(subset):
        sub = Explicit(with_env(game, subset))
        return witness not in as_set(sub, env_keeps(sub))

    assert forces(sep.core), sep.core
    for m in sep.core:
        assert not forces([c for c in sep.core if c is not m]), m
    assert set(map(id, sep.core)) <= set(map(id, members))
    _check_forcing_run(ex, sep.run, sep.prefix)


def _check_forcing_run(ex, run, prefix):
    """Each step of the run is a legal move; it ends where the environment has no legal
    input, or loops where some justice assumption never holds."""
    index = {frozenset(ex.val[s].items()): s for s in ex.states}
    states = [index[frozenset(v.items())] for v in run.steps]
    for a, b in zip(states, states[1:]):
        assert joint(ex, a, b), (a, b)
    last = states[-1]
    if run.end == "deadlock":
        assert not any(ex.env_ok[(last, xi)] for xi in range(len(ex.xs))), run
    elif run.end == "loop":
        cycle = states[run.loop:] + [states[run.loop]]
        moves = list(zip(cycle, cycle[1:]))
        assert joint(ex, *moves[-1])
        assert any(not any(je[m] for m in moves) for je in ex.je), run
    assert run.notes[prefix].endswith("forces from here"), run.notes


@SETTINGS
@given(random_games(primed_justice=True), INIT)
def test_realizable_only_by_breaking(game, init):
    """The "only by breaking" verdict: realizable, but not when the system must stay where
    the environment can keep its assumptions wherever it can."""
    ex = Explicit(game)
    sep = well_separation(encoded(game), init)
    if sep.well_separated or sep.contradiction or not brute_force(game, init)[1]:
        assert sep.only_by_breaking is None, sep
        return
    keeps = env_keeps(ex)
    honest = Explicit(game)
    for (s, t), ok in list(honest.sys_ok.items()):
        stays = any(honest.sys_ok[(s, (t[0], yi))] and (t[0], yi) in keeps for yi in range(len(ex.ys)))
        honest.sys_ok[(s, t)] = ok and (t in keeps or not stays)
    z = honest.winning()
    sys_init = [s for s in ex.states if all(evaluate(c.formula, ex.val[s]) for c in game.sys_init)]
    if init == "default":
        ok = True
        for xi, xv in enumerate(ex.xs):
            if not all(evaluate(c.formula, xv) for c in game.env_init):
                continue
            cands = [s for s in sys_init if s[0] == xi]
            inside = [s for s in cands if s in keeps]
            ok &= any(s in z for s in (inside or cands))
    else:
        ok = all(s in z for s in start_states(ex))
    assert sep.only_by_breaking == (not ok), (sep, ok)


@SETTINGS
@given(random_games(primed_justice=True), INIT)
def test_needed_assumptions(game, init):
    enc = encoded(game)
    ref = solve(enc.sg, init=init)
    result = needed_assumptions(enc, init, ref)
    assert result.realizable == brute_force(game, init)[1]
    if not result.realizable:
        assert result.uses == []
        return
    z_full = brute_force(game, init)[0]
    for use in result.uses:
        rest = [m for m in enc.assumptions if m is not use.member]
        without = with_env(game, rest)
        z, ok = brute_force(without, init)
        assert (use.kind == "needed") == (not ok), use
        if use.kind == "not needed":
            assert z == z_full, use
        if use.kind == "widens":
            assert z < z_full, use


def _separation_keep(game):
    ex = Explicit(game)
    return as_set(ex, set(start_states(ex)) & env_keeps(ex))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_games(primed_justice=True), INIT)
def test_weakened_assumptions_win_keep_separation_and_are_locally_weakest(game, init):
    if brute_force(game, init)[1]:
        return
    enc = encoded(game)
    w = weakened_assumptions(enc, init)
    if not w.found:
        if w.reason.startswith("no run from an initial state keeps every safety guarantee"):
            ex = Explicit(game)
            assert not set(start_states(ex)) & fair(ex, lambda s, t: joint(ex, s, t), []), w
        return
    sg = enc.sg
    keep = _separation_keep(game)
    initial = [clause_formula(sg, c) for c in w.initial]

    def passes(cubes):
        trial = with_env(game, enc.assumptions, [clause_formula(sg, c) for c in cubes], initial)
        ex = Explicit(trial)
        if not start_states(ex):
            return False
        return realizable(trial, init) and separated_at_start(trial, keep)

    assert passes(w.clauses), (w.text, game)
    if w.cut:
        return
    for k, cube in enumerate(w.clauses):
        assert not passes(w.clauses[:k] + w.clauses[k + 1:]), (w.text, k)
        for v in sg.x + sg.xp:
            if v in cube:
                continue
            for value in (True, False):
                trial = list(w.clauses)
                trial[k] = {**cube, v: value}
                assert not passes(trial), (w.text, k, v, value)


@SETTINGS
@given(random_games(primed_justice=True))
def test_vacuity(game):
    ex = Explicit(game)
    enc = encoded(game)
    result = vacuous_requirements(enc)
    start = start_states(ex)
    assert result.no_start == (not start)
    if not start:
        return
    trivial = {id(m) for m in result.trivial}
    for member in enc.guarantees:
        checked = [(p, c) for p, c in member.conjuncts if not defines_monitor(game, p, c)]
        want = bool(checked) and all(_holds_whatever(ex, game, member, p, c) for p, c in checked)
        assert (id(member) in trivial) == want, member
    everyone = [condition(ex, c.formula) for c in game.env_justice]
    unreachable = [c for c in game.sys_justice
                   if not set(start) & fair(ex, lambda s, t: joint(ex, s, t),
                                            everyone + [condition(ex, c.formula)])]
    assert [id(c) for c in result.unreachable] == [id(c) for c in unreachable]


def _holds_whatever(ex, game, member, part, conjunct):
    own = {id(c) for _, c in member.conjuncts}
    other_init = [c for c in game.sys_init if id(c) not in own]
    f = conjunct.formula
    if part == "sys_init":
        return all(evaluate(f, ex.val[s]) for s in ex.states
                   if all(evaluate(c.formula, ex.val[s]) for c in game.env_init + other_init))
    if part == "sys_safety":
        others = [c for c in game.sys_safety if id(c) not in own]

        def move(s, t):
            return ex.env_ok[(s, t[0])] and all(evaluate(c.formula, ex.val[s], ex.val[t]) for c in others)
        start = [s for s in ex.states
                 if all(evaluate(c.formula, ex.val[s]) for c in game.env_init + other_init)]
        return all(evaluate(f, ex.val[s], ex.val[t]) for s in reach(ex, start, move)
                   for t in ex.states if move(s, t))
    avoid = condition(ex, f)
    bad = fair(ex, lambda s, t: joint(ex, s, t) and not avoid[(s, t)],
               [condition(ex, c.formula) for c in game.env_justice])
    return not bad & reach(ex, start_states(ex))


@SETTINGS
@given(random_games(primed_justice=True), INIT)
def test_recovery_transitions(game, init):
    solution = solve(game, init=init)
    if not solution.realizable:
        return
    automaton = recovery_automaton(solution)
    plain = {k: v for k, v in automaton.items() if k != "recovery"}
    assert check_automaton(game, plain, init) == []
    assert verify_automaton(game, automaton, init).ok
    z = brute_force(game, init)[0]
    states = automaton["states"]
    val = [{**s["inputs"], **s["outputs"]} for s in states]
    seen = set()
    for entry in automaton["recovery"]:
        s, t = entry["state"], entry["successor"]
        assert entry["inputs"] == states[t]["inputs"]
        assert not all(evaluate(c.formula, val[s], val[t]) for c in game.env_safety), entry
        assert all(evaluate(c.formula, val[s], val[t]) for c in game.sys_safety), entry
        assert frozenset(val[t].items()) in z, entry
        key = (s, tuple(sorted(entry["inputs"].items())))
        assert key not in seen
        seen.add(key)


@SETTINGS
@given(random_games(primed_justice=True), INIT)
def test_cooperative_region_and_run(game, init):
    ex = Explicit(game)
    sg = encode(game)
    strategy = CooperativeStrategy(sg, init)
    conds = [condition(ex, c.formula) for c in game.sys_justice + game.env_justice
             if c.formula != TRUE]
    assert bdd_states(sg, strategy.region) == as_set(ex, fair(ex, lambda s, t: joint(ex, s, t), conds))
    automaton, graph = cooperative_automaton(sg, init)
    assert automaton["cooperative"] is True
    run = interesting_run(game, graph)
    helped = set(start_states(ex)) & fair(ex, lambda s, t: joint(ex, s, t), conds)
    if run is not None:
        _check_interesting(ex, game, run, graph)
    elif init == "robotics":
        assert not helped, "the robotics start states include every helped one"


@SETTINGS
@given(random_games(primed_justice=True), INIT)
def test_interesting_run_of_a_strategy(game, init):
    solution = solve(game, init=init)
    if not solution.realizable:
        return
    graph = explicit_graph(SymbolicStrategy(solution))
    run = interesting_run(game, graph)
    assert (run is not None) == _has_fair_cycle(game, graph), run
    if run is not None:
        _check_interesting(Explicit(game), game, run, graph)


def _has_fair_cycle(game, graph):
    """Whether a state reachable in `graph` lies on a cycle meeting every justice
    condition: the generalized Büchi fixpoint on the automaton's graph, explicitly."""
    n = len(graph)
    val = [dict(zip(graph.names, map(bool, graph.bits[k].tolist()))) for k in range(n)]
    succ = [graph.successors(k).tolist() for k in range(n)]
    conds = [c.formula for c in list(game.env_justice) + list(game.sys_justice)] or [TRUE]
    z = set(range(n))
    while True:
        new = set(range(n))
        for f in conds:
            y = set()
            while True:
                y_new = {a for a in range(n) if any((evaluate(f, val[a], val[b]) and b in z) or b in y
                                                   for b in succ[a])}
                if y_new == y:
                    break
                y = y_new
            new &= y
        if new == z:
            break
        z = new
    seen, todo = set(graph.initial), list(graph.initial)
    while todo:
        a = todo.pop()
        for b in succ[a]:
            if b not in seen:
                seen.add(b)
                todo.append(b)
    return bool(z & seen)


def _check_interesting(ex, game, run, graph):
    """The run's steps are transitions of `graph`, from an initial state, and its loop
    meets every justice condition."""
    ids = run.ids
    assert ids[0] in graph.initial
    for a, b in zip(ids + [ids[run.loop]], ids[1:] + [ids[run.loop]]):
        assert b in graph.successors(a).tolist(), (a, b)
    loop = run.steps[run.loop:] + [run.steps[run.loop]]
    for c in list(game.env_justice) + list(game.sys_justice):
        assert any(evaluate(c.formula, a, b) for a, b in zip(loop, loop[1:])), c


def test_conjuncts_without_position_are_members_and_structure_is_kept():
    """Generated conjuncts have no source position: each is its own assumption; the other
    robots' region exclusivity (origin ``mutex``) belongs to none."""
    a, b = Conjunct(Var("x0"), None, "x0", "test"), Conjunct(Var("x0"), None, "x0", "test")
    mutex = Conjunct(Var("x1"), None, "x1", "mutex")
    game = Game("g", ["x0", "x1"], ["y0"], env_safety=[a, b, mutex])
    members, kept = assumption_groups(game)
    assert [m.conjuncts for m in members] == [[("env_safety", a)], [("env_safety", b)]]
    assert kept == [("env_safety", mutex)]
