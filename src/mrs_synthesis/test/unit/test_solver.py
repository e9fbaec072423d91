"""The GR(1) solver: slugs' verdicts on the benchmark corpus, the semantics probes, the
heuristics against the plain algorithm, random games against brute force and omega."""

import csv

import pytest
from hypothesis import HealthCheck, given, settings
from solver_helpers import DATA, bench_dir, brute_force, manifest_rows, random_games

from mrs_synthesis.bdd.encoding import encode
from mrs_synthesis.bdd.minterms import keys_to_bits, minterm_keys
from mrs_synthesis.errors import MrsError
from mrs_synthesis.slugsin import load_slugsin
from mrs_synthesis.solver import initial_condition_holds, is_realizable, solve
from mrs_synthesis.solver.omega_peer import omega_solve

QUICK = manifest_rows(max_slugs_s=5.0)


def _verdict(flag):
    return "REALIZABLE" if flag else "UNREALIZABLE"


@pytest.mark.skipif(not QUICK, reason="../shared/bench is not present")
@pytest.mark.parametrize("row", QUICK, ids=[r["file"] for r in QUICK])
def test_slugs_verdicts(row):
    """Every file slugs decides in under 5 s: its default and robotics verdicts."""
    game = load_slugsin(bench_dir() / "gr1" / row["file"])
    solution = solve(game)
    assert _verdict(solution.realizable) == row["slugs_verdict"], row
    if row["slugs_robotics_verdict"]:
        robotics = initial_condition_holds(solution.symbolic, solution.winning, "robotics")
        assert _verdict(robotics) == row["slugs_robotics_verdict"], row


def test_manifest_has_the_expected_quick_files():
    if not QUICK:
        pytest.skip("../shared/bench is not present")
    assert len(QUICK) == 54, len(QUICK)
    assert sum(r["file"].startswith("semantics/") for r in QUICK) == 7


def _data_rows():
    with open(DATA / "verdicts.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("row", _data_rows(), ids=lambda r: r["file"])
def test_golden_verdicts(row):
    game = load_slugsin(DATA / row["file"])
    for init in ("default", "robotics"):
        assert _verdict(solve(game, init=init).realizable) == row[init], (row, init)


SMALL = [r for r in manifest_rows(max_slugs_s=0.25)]


@pytest.mark.skipif(not SMALL, reason="../shared/bench is not present")
@pytest.mark.parametrize("row", SMALL, ids=[r["file"] for r in SMALL])
def test_heuristics_give_the_plain_fixpoint(row):
    """Restriction to Z, recycling and Gauss-Seidel passes: the same Z as the plain algorithm."""
    game = load_slugsin(bench_dir() / "gr1" / row["file"])
    sg = encode(game)
    fast = solve(sg)
    plain = solve(sg, restrict=False, recycle=False)
    assert fast.winning == plain.winning, row["file"]
    assert fast.realizable == plain.realizable


def _states(sg, z):
    """The winning set as a set of frozen valuations."""
    names = sg.x + sg.y
    keys = minterm_keys(sg.backend, z, [names])[0]
    return {frozenset(zip(names, map(bool, row))) for row in keys_to_bits(keys, len(names))}


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_games(primed_justice=True))
def test_random_games_match_brute_force(game):
    """Winning set and both verdicts equal those of explicit enumeration (no BDDs)."""
    solution = solve(game)
    z_want, real_want = brute_force(game, "default")
    assert _states(solution.symbolic, solution.winning) == z_want
    assert solution.realizable == real_want
    _, robotics_want = brute_force(game, "robotics")
    assert solve(solution.symbolic, init="robotics").realizable == robotics_want


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_games(primed_justice=True, slow=True))
def test_random_fastslow_games_match_brute_force(game):
    """slugs' --IROSfastslow semantics (slow outputs): the safe intermediate state of every
    move, against its explicit definition."""
    solution = solve(game)
    z_want, real_want = brute_force(game, "default")
    assert _states(solution.symbolic, solution.winning) == z_want
    assert solution.realizable == real_want


FASTSLOW = {"fastslow_ICRA.slugsin": [], "fastslow_orig.slugsin": [],
            "fastslow_IROS.slugsin": ["r1", "r2", "r3", "r4", "r5", "r6", "r7", "r8", "start", "goal"]}


@pytest.mark.skipif(bench_dir() is None, reason="../shared/bench is not present")
@pytest.mark.parametrize("name", sorted(FASTSLOW))
def test_slugs_fastslow_examples(name):
    """The three fast/slow examples of slugs: realizable under both initial semantics, as
    slugs says (../shared/bench/fastslow/README.md); [OUTPUT_S] outputs are slow."""
    game = load_slugsin(bench_dir() / "fastslow" / name)
    assert game.slow_outputs == FASTSLOW[name]
    for init in ("default", "robotics"):
        assert solve(game, init=init).realizable, init


def test_fastslow_intermediate_state_decides():
    """The same game with and without a slow output: only the slow one is unrealizable."""
    iros, plain = load_slugsin(DATA / "iros_toggle.slugsin"), load_slugsin(DATA / "plain_toggle.slugsin")
    assert (iros.slow_outputs, iros.outputs, plain.slow_outputs) == (["s"], ["s", "f"], [])
    assert (solve(iros).realizable, solve(plain).realizable) == (False, True)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_games(primed_justice=False))
def test_random_games_match_omega(game):
    """omega's GR(1) solver on the same encoding: same winning set, same verdict."""
    sg_omega = encode(game)
    z_omega, real_omega = omega_solve(sg_omega)
    solution = solve(game)
    assert _states(solution.symbolic, solution.winning) == _states(sg_omega, z_omega)
    assert solution.realizable == real_omega


def test_omega_refuses_primed_justice():
    game = load_slugsin(DATA / "follow.slugsin")
    with pytest.raises(MrsError, match="justice uses next values"):
        omega_solve(encode(game))


def test_autoref_backend_agrees():
    for name in ("follow.slugsin", "toggle.slugsin", "sys_deadlock.slugsin"):
        game = load_slugsin(DATA / name)
        a, b = solve(game, backend="cudd"), solve(game, backend="autoref")
        assert (a.realizable, b.realizable) == (b.realizable, a.realizable), name
        assert b.symbolic.backend.name == "autoref"


def test_unknown_backend_and_semantics_are_errors():
    game = load_slugsin(DATA / "toggle.slugsin")
    with pytest.raises(MrsError, match="unknown BDD backend `bdd`; the backends are cudd, autoref"):
        solve(game, backend="bdd")
    with pytest.raises(MrsError, match="unknown initial semantics `moore`"):
        solve(game, init="moore")


def test_early_termination_keeps_the_verdict():
    game = load_slugsin(DATA / "sys_deadlock.slugsin")
    full, early = solve(game), solve(game, early=True)
    assert (full.realizable, early.realizable) == (False, False)
    assert (full.complete, early.complete) == (True, False)
    assert early.goals is None and full.goals is not None
    assert is_realizable(game) is False
    assert is_realizable(load_slugsin(DATA / "toggle.slugsin")) is True


def test_iterates_kept_for_strategies():
    solution = solve(load_slugsin(DATA / "toggle.slugsin"))
    sg = solution.symbolic
    assert len(solution.goals) == 2, solution.goals
    for goal in solution.goals:
        first_y, xs = goal.rings[0]
        assert first_y == sg.bdd.false
        assert len(xs) == len(sg.env_justice) == 1
        assert goal.rings[-1][0] == goal.attractor == solution.winning
    assert solution.stats["passes"] >= 1 and solution.stats["cox"] >= 2, solution.stats
