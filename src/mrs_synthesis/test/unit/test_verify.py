"""verify_automaton: every strategy we produce passes; corrupted automata fail with the
right message (state ids, the conjunct's path:line:col and text)."""

import copy
import sys
from pathlib import Path

import pytest
from solver_helpers import DATA, bench_dir

from mrs_synthesis import cli
from mrs_synthesis.automaton import read_automaton
from mrs_synthesis.inputs import load_games
from mrs_synthesis.solver import solve
from mrs_synthesis.strategy import explicit_strategy
from mrs_synthesis.verify import strongly_connected, verify_automaton

ROOT = Path(__file__).resolve().parents[4]
FIG2 = ROOT / "specs" / "paper" / "fig2.mrs"


def strategy_of(path, robot=0, init="default"):
    game = load_games(path)[robot]
    solution = solve(game, init=init)
    assert solution.realizable, path
    return game, explicit_strategy(solution)


def corpus():
    files = sorted(DATA.glob("*.slugsin")) + sorted((ROOT / "specs").glob("*.mrs"))
    files += [ROOT / "specs" / "paper" / n for n in ("fig2.mrs", "fig6_corrected.mrs")]
    bench = bench_dir()
    if bench is not None:
        files += sorted((bench / "gr1" / "semantics").glob("*.slugsin"))
        files += [bench / "gr1" / "slugs_examples" / n for n in
                  ("fastslow_orig.slugsin", "firefighting.slugsin", "networks.slugsin",
                   "simple_safety_example.slugsin", "semantics_diference.slugsin")]
    return [f for f in files if f.name != "errors.slugsin"]


@pytest.mark.parametrize("init", ["default", "robotics"])
def test_every_strategy_of_the_corpus_verifies(init):
    checked = 0
    for path in corpus():
        for game in load_games(path):
            solution = solve(game, init=init)
            if not solution.realizable:
                continue
            report = verify_automaton(game, explicit_strategy(solution), init=init)
            assert report.ok, (str(path), str(report))
            checked += 1
    assert checked >= 20, checked


def test_ok_report_text():
    game, automaton = strategy_of(DATA / "follow.slugsin")
    assert str(verify_automaton(game, automaton)) == (
        "follow: verified: 2 states (2 reachable), 4 transitions: initial states, both safeties, "
        "every allowed input answered, justice on every cycle")


def _drop_successor(a):
    a["states"][1]["successors"] = [3]


def _flip_output(a):
    a["states"][2]["outputs"]["act1"] = False


def _same_input_twice(a):
    a["states"][0]["successors"] = [0, 2]


def _duplicate_initial_input(a):
    a["initial"] = [0, 2]


FIG2_CORRUPTIONS = [
    (_drop_successor, "answers", "state 1 has no successor for the inputs R2.act2=0, which the "
     "environment's safety allows (1 of 2 allowed inputs answered)"),
    (_flip_output, "transition", f"transition 1 -> 2 violates the guarantee {FIG2}:5:9: G(R2.act2->X(act1))"),
    (_same_input_twice, "transition", "state 0 has two successors, 0 and 2, for the same inputs (R2.act2=0)"),
    (_duplicate_initial_input, "coverage", "initial states 0 and 2 have the same inputs (default "
     "semantics wants one initial state for each)"),
]


@pytest.mark.parametrize("corrupt, check, message", FIG2_CORRUPTIONS)
def test_corrupted_fig2_automata_are_rejected(corrupt, check, message):
    game, automaton = strategy_of(FIG2)
    assert verify_automaton(game, automaton).ok
    bad = copy.deepcopy(automaton)
    corrupt(bad)
    report = verify_automaton(game, bad)
    assert not report.ok
    assert (report.violation.check, report.violation.message) == (check, message), str(report)
    assert str(report) == f"R1: verification failed: {message}"


def test_wrong_initial_state_is_rejected():
    game, automaton = strategy_of(DATA / "follow.slugsin")
    bad = copy.deepcopy(automaton)
    bad["initial"] = [0]                         # the input x=1 has no initial state
    assert verify_automaton(game, bad).violation.message == \
        "no initial state for the admissible initial input x=1 (default semantics)"
    bad["initial"] = [0, 1]
    bad["states"][1]["outputs"]["a"] = False     # a flipped output on an initial state
    assert verify_automaton(game, bad).violation.message == \
        f"initial state 1 violates the guarantee {DATA / 'follow.slugsin'}:12:1: ! ^ a x"


def test_robotics_coverage_names_the_missing_state():
    game, automaton = strategy_of(DATA / "free_output.slugsin", init="robotics")
    assert len(automaton["initial"]) == 4
    dropped = automaton["initial"][2]
    s = automaton["states"][dropped]
    bad = copy.deepcopy(automaton)
    bad["initial"].remove(dropped)
    want = (f"no initial state for the admissible initial state x={int(s['inputs']['x'])}, "
            f"a={int(s['outputs']['a'])}, b={int(s['outputs']['b'])} (robotics semantics)")
    assert verify_automaton(game, bad, init="robotics").violation.message == want
    assert not verify_automaton(game, bad, init="robotics").ok


def test_a_cycle_missing_a_goal_is_rejected():
    game, automaton = strategy_of(DATA / "toggle.slugsin")
    bad = copy.deepcopy(automaton)
    assert [s["outputs"]["a"] for s in bad["states"][2:4]] == [True, True]
    bad["states"][2]["successors"] = [2, 3]      # stay with a on forever from state 2
    report = verify_automaton(game, bad)
    assert (report.violation.check, report.violation.message) == (
        "justice", f"a reachable cycle through states 2 meets every justice assumption but never "
        f"the guarantee {DATA / 'toggle.slugsin'}:10:1: ! a"), str(report)


def test_env_justice_makes_a_cycle_harmless():
    """follow: the goal `a && !a'` fails on the cycle 0 -> 0, but that cycle also misses the
    assumption GF x, so it is not a counterexample; 1 -> 1 misses GF !x."""
    game, automaton = strategy_of(DATA / "follow.slugsin")
    bad = copy.deepcopy(automaton)
    bad["states"][1]["successors"] = [0, 1]
    assert verify_automaton(game, bad).ok


ENV_SAFETY = """\
# The input is never true twice in a row; the output copies it.
[INPUT]
x

[OUTPUT]
a

[ENV_TRANS]
| ! x ! x'

[SYS_TRANS]
! ^ a' x'
"""


def test_a_transition_the_assumptions_forbid_is_rejected(tmp_path):
    path = tmp_path / "no_twice.slugsin"
    path.write_text(ENV_SAFETY)
    game, automaton = strategy_of(path)
    assert verify_automaton(game, automaton).ok
    one = next(s for s in automaton["states"] if s["inputs"]["x"])
    assert [automaton["states"][t]["inputs"]["x"] for t in one["successors"]] == [False]
    bad = copy.deepcopy(automaton)
    bad["states"][one["id"]]["successors"] = [one["id"]]
    assert verify_automaton(game, bad).violation.message == (
        f"transition {one['id']} -> {one['id']} has inputs that the assumption {path}:9:1: | ! x ! x' "
        f"does not allow after state {one['id']} (x=1)")


def test_file_names_must_match_the_game():
    game, automaton = strategy_of(DATA / "follow.slugsin")
    bad = copy.deepcopy(automaton)
    bad["inputs"] = ["y"]
    for s in bad["states"]:
        s["inputs"] = {"y": s["inputs"]["x"]}
    assert verify_automaton(game, bad).violation.message == \
        "the automaton's input `y` is not an input of follow; its inputs are x"
    bad = copy.deepcopy(automaton)
    del bad["states"][0]["goal"]
    assert verify_automaton(game, bad).violation.message == \
        "the automaton file is malformed: state 0: missing goal"


def test_mobile_robot_regions_are_read_by_name():
    """A teleporting robot: a successor's region is moved far away (the topology guarantee)."""
    game, automaton = strategy_of(ROOT / "specs" / "office.mrs", robot=1)
    assert game.name == "Courier" and game.region_var() is not None
    assert verify_automaton(game, automaton).ok
    bad = copy.deepcopy(automaton)
    t = next(t for s in bad["states"] for t in s["successors"] if t not in bad["initial"])
    here = bad["states"][t]["region"]
    bad["states"][t]["region"] = "Lab" if here != "Lab" else "Reception"
    report = verify_automaton(game, bad)
    assert report.violation.check == "transition", str(report)
    assert report.violation.message.startswith("transition ") and \
        " violates the guarantee <topology>: Courier moves from " in report.violation.message, str(report)


def test_strongly_connected_components():
    import numpy as np
    src = np.array([0, 1, 2, 2, 3, 4, 5])
    dst = np.array([1, 2, 0, 3, 4, 3, 5])
    comp = strongly_connected(7, src, dst).tolist()
    assert comp[0] == comp[1] == comp[2] and comp[3] == comp[4], comp
    assert len({comp[0], comp[3], comp[5]}) == 3 and comp[6] == -1, comp
    # a long path: no recursion limit
    n = 3 * sys.getrecursionlimit()
    src = np.arange(n)
    comp = strongly_connected(n + 1, src, (src + 1) % (n + 1))
    assert len(set(comp.tolist())) == n + 1


def test_singleton_components_with_and_without_a_self_loop():
    """A node on no cycle and a node with only a self-loop are both components of their own;
    only the self-loop is an edge inside its component (what the justice check looks at).
    A node that is only a target is labelled, a node on no edge is -1."""
    import numpy as np
    src = np.array([0, 1, 1, 3])
    dst = np.array([1, 1, 2, 0])
    comp = strongly_connected(5, src, dst)
    assert len(set(comp[:4].tolist())) == 4 and comp[4] == -1, comp.tolist()
    inside = (comp[src] == comp[dst]).tolist()
    assert inside == [False, True, False, False], inside
    # parallel edges are edges too (not summed into one entry that could wrap around)
    src = np.zeros(300, np.int64)
    comp = strongly_connected(2, np.append(src, 1), np.append(src + 1, 0))
    assert comp[0] == comp[1] != -1, comp.tolist()


def test_components_equal_mutual_reachability():
    """On random graphs, two nodes share a component iff each reaches the other."""
    import numpy as np
    rng = np.random.default_rng(18)
    for n, m in [(1, 1), (6, 4), (12, 20), (30, 45), (40, 120)]:
        src, dst = rng.integers(0, n, m), rng.integers(0, n, m)
        reach = np.eye(n, dtype=bool)
        reach[src, dst] = True
        for k in range(n):                          # Warshall's transitive closure
            reach |= reach[:, [k]] & reach[[k], :]
        comp = strongly_connected(n, src, dst)
        has_edge = np.zeros(n, bool)
        has_edge[src] = has_edge[dst] = True
        assert ((comp == -1) == ~has_edge).all(), (n, m)
        same = comp[:, None] == comp[None, :]
        mutual = reach & reach.T
        on_edges = has_edge[:, None] & has_edge[None, :]
        assert (same[on_edges] == mutual[on_edges]).all(), (n, m)


def test_cli_verify_flag(tmp_path, capsys):
    rc = cli.main([str(DATA / "follow.slugsin"), "-o", str(tmp_path), "--verify"])
    out, err = capsys.readouterr()
    assert (rc, out) == (0, "follow: REALIZABLE\n"), err
    assert err.startswith("follow: verified: 2 states (2 reachable), 4 transitions"), err


def test_cli_verify_checks_the_written_file(tmp_path, capsys, monkeypatch):
    """A writer that drops a successor: --verify reads the file back, reports, exits 2."""
    import mrs_synthesis.automaton as automaton_module
    write = automaton_module.write_automaton

    def broken_write(automaton, path):
        automaton = copy.deepcopy(automaton)
        automaton["states"][0]["successors"] = automaton["states"][0]["successors"][:1]
        write(automaton, path)

    monkeypatch.setattr(automaton_module, "write_automaton", broken_write)
    rc = cli.main([str(DATA / "follow.slugsin"), "-o", str(tmp_path), "--verify"])
    out, err = capsys.readouterr()
    assert (rc, out) == (2, "follow: REALIZABLE\n"), err
    assert err == ("follow: verification failed: state 0 has no successor for the inputs x=1, which "
                   "the environment's safety allows (1 of 2 allowed inputs answered)\n"), err
    assert read_automaton(tmp_path / "follow.automaton.json")["states"][0]["successors"] == [0]


def test_readme_verification_example(tmp_path):
    import re
    import shlex
    import subprocess
    text = (ROOT / "docs" / "verification.md").read_text()
    section = text.split("\n## Verification\n", 1)[1].split("\n## ", 1)[0]
    (console,) = re.findall(r"```console\n(.*?)```", section, re.S)
    command, *want = console.splitlines()
    argv = shlex.split(command[2:])
    for name in ("specs", "maps"):
        (tmp_path / name).symlink_to(ROOT / name)
    proc = subprocess.run([sys.executable] + argv[1:], capture_output=True, text=True, timeout=120,
                          cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() + proc.stderr.splitlines() == want, (proc.stdout, proc.stderr)
