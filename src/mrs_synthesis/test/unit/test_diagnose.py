"""diagnose: the reason in words, minimal unrealizable cores (exact members and positions),
on small .mrs and slugsin specifications and the unrealizable semantics probes."""

from pathlib import Path

import pytest
from solver_helpers import DATA, bench_dir

from mrs_synthesis import cli
from mrs_synthesis.diagnose import diagnose, guarantee_groups, restricted_game
from mrs_synthesis.inputs import load_games
from mrs_synthesis.solver import is_realizable

DIAG = Path(__file__).resolve().parent.parent / "data" / "diagnose"

# (file, robot, init, kind, core as [(line, col, text)]); the verdicts: every row is unrealizable.
SAFETY = [(8, 5, "G(X Waste -> X Pick)"), (10, 5, "G(X Waste -> X !Pick)")]
CASES = [
    ("initial.mrs", 0, "default", "initial", [(6, 5, "Pick"), (9, 5, "!Pick")]),
    ("safety.mrs", 0, "default", "safety", SAFETY),
    ("safety.mrs", 0, "robotics", "safety", SAFETY),
    ("justice.mrs", 0, "default", "justice",
     [(9, 5, "G(R2.Call -> !Pick)"), (10, 5, "G(R2.Call -> F Pick)")]),
    ("justice.mrs", 0, "robotics", "safety", [(9, 5, "G(R2.Call -> !Pick)")]),
    ("region.mrs", 0, "default", "justice", [(8, 5, "GF Yard"), (10, 5, "G !Yard")]),
    ("deadlock.slugsin", 0, "default", "safety", [(13, 1, "| ! x' a'"), (14, 1, "| ! x' ! a'")]),
]


def game_of(name, robot=0):
    return load_games(DIAG / name)[robot]


@pytest.mark.parametrize("name, robot, init, kind, core", CASES)
def test_reason_and_core(name, robot, init, kind, core):
    game = game_of(name, robot)
    d = diagnose(game, init=init)
    assert d.kind == kind, str(d)
    want = [f"{DIAG / name}:{line}:{col}: {text}" for line, col, text in core]
    assert [str(m) for m in d.core] == want, str(d)
    # the core is unrealizable and irreducible
    members, kept = guarantee_groups(game)
    assert not is_realizable(restricted_game(game, d.core, kept), init=init)
    for m in d.core:
        rest = [o for o in d.core if o is not m]
        assert is_realizable(restricted_game(game, rest, kept), init=init), str(m)


def test_full_text_of_an_initial_contradiction():
    path = DIAG / "initial.mrs"
    assert str(diagnose(game_of("initial.mrs"))).splitlines()[:5] == [
        "R1: UNREALIZABLE (default semantics): the initial guarantees cannot be met: some start the "
        "initial assumptions allow has no outputs that satisfy them",
        "  For the initial inputs Waste=0 (which the initial assumptions allow) no initial outputs "
        "satisfy the initial guarantees.",
        "  Minimal unrealizable core: 2 of 4 guarantees (there are no assumptions; without any one of "
        "them the rest is realizable):",
        f"    {path}:6:5: Pick",
        f"    {path}:9:5: !Pick",
    ]


def test_justice_reason_names_the_guarantee_and_a_rewrite_stays_one_member():
    d = diagnose(game_of("justice.mrs"))
    where = f"{DIAG / 'justice.mrs'}:10:5"
    assert d.reason == ("a justice guarantee cannot be met: keeping every assumption, the environment "
                        f"can stop the robot from satisfying G(R2.Call -> F Pick) ({where}) while it keeps "
                        "the other guarantees of the core"), d.reason
    response = d.core[1]
    assert response.parts() == ["sys_init", "sys_safety", "sys_justice"]
    assert {c.origin for _, c in response.conjuncts} == {"rewrite"}


def test_topology_is_kept_and_regions_are_named():
    game = game_of("region.mrs")
    members, kept = guarantee_groups(game)
    assert [m.text for m in members] == ["!Beep", "GF Yard", "GF Beep", "G !Yard"]
    assert {c.origin for _, c in kept} == {"topology"} and len(kept) >= 5
    d = diagnose(game, init="robotics")
    assert d.witness == ("The initial state Beep=0, region=Yard (which both initial conditions allow) "
                         "loses; under robotics semantics every such state must win."), d.witness


def test_realizable_game_has_nothing_to_diagnose():
    d = diagnose(load_games(DATA / "follow.slugsin")[0])
    assert (d.kind, d.core, str(d)) == ("realizable", [], "follow: REALIZABLE (default semantics): "
                                        "nothing to diagnose")


PROBES = [
    ("moore_like.slugsin", "default", "safety", [(8, 1, "! ^ y x'")]),
    ("moore_like.slugsin", "robotics", "safety", [(8, 1, "! ^ y x'")]),
    ("sysinit_false.slugsin", "default", "initial", [(8, 1, "0")]),
]


@pytest.mark.parametrize("name, init, kind, core", PROBES)
def test_unrealizable_semantics_probes(name, init, kind, core):
    bench = bench_dir()
    if bench is None:
        pytest.skip("../shared/bench is not present")
    path = bench / "gr1" / "semantics" / name
    d = diagnose(load_games(path)[0], init=init)
    assert (d.kind, [str(m) for m in d.core]) == (kind, [f"{path}:{a}:{b}: {t}" for a, b, t in core]), str(d)


def test_every_probe_of_the_corpus_is_diagnosed_or_realizable():
    bench = bench_dir()
    if bench is None:
        pytest.skip("../shared/bench is not present")
    diagnosed = 0
    for path in sorted((bench / "gr1" / "semantics").glob("*.slugsin")):
        game = load_games(path)[0]
        for init in ("default", "robotics"):
            d = diagnose(game, init=init)
            assert d.realizable == is_realizable(game, init=init), path
            if not d.realizable:
                assert d.core and d.kind in ("initial", "safety", "justice"), str(d)
                assert str(d).startswith(f"{game.name}: UNREALIZABLE ({init} semantics): "), str(d)
                diagnosed += 1
    assert diagnosed == 3, diagnosed


def test_cli_prints_the_diagnosis_after_the_verdicts(capsys):
    rc = cli.main([str(DIAG / "justice.mrs")])
    out, err = capsys.readouterr()
    assert (rc, out) == (1, "R1: UNREALIZABLE\nR2: REALIZABLE\n"), err
    assert err.startswith("R1: UNREALIZABLE (default semantics): a justice guarantee cannot be met"), err
    assert f"    {DIAG / 'justice.mrs'}:9:5: G(R2.Call -> !Pick)\n" in err
    rc = cli.main([str(DIAG / "justice.mrs"), "--realizability"])
    assert (rc, capsys.readouterr()) == (1, ("R1: UNREALIZABLE\nR2: REALIZABLE\n", ""))


def test_readme_example():
    import re
    import shlex
    import subprocess
    import sys
    root = Path(__file__).resolve().parents[4]
    text = (root / "docs" / "verification.md").read_text()
    section = text.split("\n## Diagnosing unrealizable specifications\n", 1)[1].split("\n## ", 1)[0]
    (console,) = re.findall(r"```console\n(.*?)```", section, re.S)
    command, *want = console.splitlines()
    argv = shlex.split(command[2:])
    proc = subprocess.run([sys.executable] + argv[1:], capture_output=True, text=True, timeout=120, cwd=root)
    assert proc.returncode == 1, proc.stderr
    assert proc.stdout.splitlines() + proc.stderr.splitlines() == want, (proc.stdout, proc.stderr)


def test_readme_lasso_example():
    import re
    root = Path(__file__).resolve().parents[4]
    text = (root / "docs" / "verification.md").read_text()
    section = text.split("\n## Diagnosing unrealizable specifications\n", 1)[1].split("\n## ", 1)[0]
    (lasso,) = re.findall(r"```text\n(.*?)```", section, re.S)
    game = load_games(DIAG / "region.mrs")[0]
    got = diagnose(game).counter_run.replace(str(DIAG / "region.mrs"),
                                             "src/mrs_synthesis/test/data/diagnose/region.mrs")
    assert got.splitlines() == lasso.splitlines(), got
