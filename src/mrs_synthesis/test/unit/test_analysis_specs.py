"""The analyses on the specifications of specs/ and of test/data, the command line flags,
and the automaton file's `recovery` field with its checks (docs/verification.md "Analysing
specifications", "The automaton file")."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from solver_helpers import bench_dir

from mrs_synthesis.analysis import analyze, separation_of
from mrs_synthesis.analysis.cooperative import cooperative_automaton
from mrs_synthesis.analysis.recovery import recovery_automaton
from mrs_synthesis.automaton import check_automaton, read_automaton, write_automaton
from mrs_synthesis.diagnose import diagnose
from mrs_synthesis.inputs import load_games
from mrs_synthesis.slugsin import load_slugsin
from mrs_synthesis.solver import is_realizable, solve
from mrs_synthesis.spec import loads_mrs
from mrs_synthesis.verify import verify_automaton

ROOT = Path(__file__).resolve().parents[4]
DATA = Path(__file__).resolve().parent.parent / "data"
AN = DATA / "analysis"
DIAG = DATA / "diagnose"
# fig6.mrs is the paper's text with its errors (specs/paper/fig6_corrected.mrs beside it)
SPECS = sorted(p for p in (ROOT / "specs").rglob("*.mrs") if p.name != "fig6.mrs")


def game_of(path, robot):
    return next(g for g in load_games(path) if g.name == robot)


def run_cli(*args, cwd=None):
    proc = subprocess.run([sys.executable, "-m", "mrs_synthesis", "synthesize", *map(str, args)],
                          capture_output=True, text=True, timeout=120, cwd=cwd, env=dict(os.environ))
    return proc.returncode, proc.stdout, proc.stderr


# --- well-separation: the robot that wins only by breaking an assumption about another --------

@pytest.mark.parametrize("init", ["default", "robotics"])
def test_the_loader_wins_only_by_breaking_its_assumptions_about_the_conveyor(init):
    path = AN / "conveyor.mrs"
    game = game_of(path, "R1")
    sep = analyze(game, init).separation
    assert (sep.well_separated, sep.only_by_breaking, sep.starts, sep.initial) == (False, True, 2, 2)
    assert [m.where for m in sep.core] == [f"{path}:12:5", f"{path}:13:5"], sep.core
    assert sep.run.end == "deadlock" and sep.prefix == 0, sep.run
    assert [(s["Load"], s["Stop"]) for s in sep.run.steps] == [(False, False), (True, True)]
    assert sep.run.final == (f"no inputs keep the assumptions G(Load -> X R2.Moving) ({path}:12:5), "
                             f"G(Stop -> X !R2.Moving) ({path}:13:5)")
    conveyor = analyze(game_of(path, "R2"), init).separation
    assert (conveyor.well_separated, conveyor.core) == (True, [])
    alone = separation_of(game, init)             # what a mission runner would call
    assert (alone.well_separated, alone.only_by_breaking, alone.core) == (False, True, sep.core)


@pytest.mark.parametrize("path", SPECS, ids=[str(p.relative_to(ROOT)) for p in SPECS])
def test_every_robot_of_the_specs_is_well_separated_and_not_vacuous(path):
    for game in load_games(path):
        a = analyze(game, "robotics")
        assert a.realizable and a.separation.well_separated, "\n".join(a.lines(game))
        assert (a.vacuity.trivial, a.vacuity.unreachable, a.vacuity.together) == ([], [], True)
        assert a.needed is not None and len(a.needed.uses) == len(a.needed.uses)


def test_which_assumptions_the_home_service_patroller_needs():
    game = game_of(ROOT / "specs" / "home_service.mrs", "R1")
    uses = analyze(game, "robotics").needed.uses
    got = [(u.member.where.split(":", 1)[1], u.kind) for u in uses]
    assert got == [("22:5", "needed"), ("22:13", "not needed"), ("22:32", "not needed"),
                   ("22:52", "not needed"), ("23:5", "helps"), ("24:5", "needed"),
                   ("25:5", "needed"), ("26:5", "needed"), ("27:5", "needed"), ("28:5", "needed")], got
    helps = uses[4].detail
    assert "12 of 540 reachable winning states are farther from G(R2.InformR1_mail" in helps, helps


# --- weakened safety assumptions and vacuity of unrealizable robots -------------------------------

@pytest.mark.parametrize("init", ["default", "robotics"])
@pytest.mark.parametrize("path, robot, want", [
    (DIAG / "justice.mrs", "R1", ["G(R2.Call -> X !R2.Call)"]),
    (DIAG / "safety.mrs", "R1", ["G(!Waste -> X !Waste)"]),
    (DIAG / "deadlock.slugsin", "deadlock", ["G X !x"]),
])
def test_weakened_safety_assumption(path, robot, want, init):
    w = analyze(game_of(path, robot), init).weakening
    assert (w.found, w.text, w.cut) == (True, want, False), w


def test_the_printed_assumption_makes_the_robot_realizable():
    path = DIAG / "justice.mrs"
    added = "  sys { Pick; }\n  asm { G(R2.Call -> X !R2.Call); }"
    text = path.read_text().replace("  sys { Pick; }", added, 1)
    spec = loads_mrs(text, str(path))
    assert is_realizable(spec.robots[0].game), text
    assert not is_realizable(game_of(path, "R1"))


def test_no_assumption_helps_a_robot_whose_goal_conflicts_with_a_guarantee():
    path = DIAG / "region.mrs"
    a = analyze(game_of(path, "R1"))
    assert not a.weakening.found and a.weakening.reason.startswith("forbidding"), a.weakening
    assert [c.where() for c in a.vacuity.unreachable] == [f"{path}:8:5"]


def test_contradicting_initial_guarantees_leave_nothing_to_check_for_vacuity():
    a = analyze(game_of(DIAG / "initial.mrs", "R1"))
    assert a.vacuity.no_start and a.vacuity.lines()[0].startswith("vacuity: no state satisfies")


def test_diagnosis_with_the_analysis_section():
    game = game_of(DIAG / "safety.mrs", "R1")
    text = str(diagnose(game, analyze=True))
    section = text.split("\n  Analysis:\n", 1)[1].splitlines()
    assert section[0] == ("    well-separation: well-separated: R1 cannot force its environment to break "
                          "an assumption from any of its 4 reachable states"), section
    assert "        G(!Waste -> X !Waste);" in section, section
    assert "Analysis:" not in str(diagnose(game))


# --- recovery ---------------------------------------------------------------------------------

def _recovery_automaton():
    game = game_of(AN / "recovery.mrs", "R1")
    return game, recovery_automaton(solve(game))


def test_recovery_transition_of_a_sensor_glitch():
    game, automaton = _recovery_automaton()
    assert automaton["recovery"] == [{"state": 1, "inputs": {"Waste": True}, "successor": 1}]
    report = verify_automaton(game, automaton)
    assert report.ok and report.stats["recovery"] == 1, report


def test_no_recovery_where_a_violation_leaves_the_winning_region():
    """A request repeated at once must be acknowledged while it is up, which no move allows:
    no recovery transition for it, the others verified."""
    game = game_of(AN / "no_recovery.mrs", "R1")
    automaton = recovery_automaton(solve(game))
    assert automaton["recovery"] == [] and verify_automaton(game, automaton).ok


def test_recovery_transitions_of_the_office_courier_verify():
    """A grant withdrawn early or a call repeated: the courier recovers where a move of its
    own keeps its guarantees and wins again; every such entry passes verify's check 6."""
    game = game_of(ROOT / "specs" / "office.mrs", "Courier")
    automaton = recovery_automaton(solve(game, init="robotics"))
    report = verify_automaton(game, automaton, "robotics")
    assert report.ok and report.stats["recovery"] == len(automaton["recovery"]) > 0, report


def _tampered(change):
    game, automaton = _recovery_automaton()
    change(automaton)
    return verify_automaton(game, automaton)


MALFORMED = "the automaton file is malformed: "


def _extra_state(a):
    """A state 3 like 1 but not picking (unreachable), and a recovery transition into it."""
    a["states"].append({"id": 3, "inputs": {"Waste": True}, "outputs": {"Pick": False, "Beep": False},
                        "region": None, "goal": 0, "successors": [1, 2]})
    a["recovery"] = [{"state": 1, "inputs": {"Waste": True}, "successor": 3}]


@pytest.mark.parametrize("change, message", [
    (lambda a: a["recovery"].append({"state": 0, "inputs": {"Waste": True}, "successor": 1}),
     "recovery transition 0 -> 1 has inputs the environment's safety allows after state 0 (Waste=1)"),
    (lambda a: a["recovery"].append(dict(a["recovery"][0])),
     "state 1 has two recovery transitions for the same inputs (Waste=1)"),
    (_extra_state, "recovery transition 1 -> 3 violates the guarantee"),
    (lambda a: a["recovery"][0].update(successor=2),
     MALFORMED + "recovery entry 0: `inputs` differ from the inputs of its successor 2"),
    (lambda a: a["recovery"][0].pop("inputs"),
     MALFORMED + "recovery entry 0: must have exactly the keys state, inputs, successor"),
    (lambda a: a["recovery"][0].update(state=9),
     MALFORMED + "recovery entry 0: state and successor must be state ids"),
    (lambda a: a.update(recovery={}), MALFORMED + "`recovery` is not a list"),
])
def test_verify_rejects_bad_recovery_transitions(change, message):
    report = _tampered(change)
    assert not report.ok and report.violation.message.startswith(message), report


def test_optional_fields_survive_the_file(tmp_path):
    _, automaton = _recovery_automaton()
    automaton["cooperative"] = True
    path = tmp_path / "R1.automaton.json"
    write_automaton(automaton, path)
    back = read_automaton(path)
    assert (back["recovery"], back["cooperative"]) == (automaton["recovery"], True)
    assert check_automaton({**back, "cooperative": "yes"}) == "`cooperative` must be true or false"
    del automaton["recovery"], automaton["cooperative"]
    write_automaton(automaton, path)
    assert "recovery" not in read_automaton(path)


# --- the cooperative strategy ---------------------------------------------------------------------

def test_cooperative_strategy_of_an_unrealizable_robot():
    game = game_of(DIAG / "justice.mrs", "R1")
    stats = {}
    automaton, graph = cooperative_automaton(solve(game).symbolic, stats=stats)
    assert automaton["cooperative"] is True and stats["helped_start"], stats
    assert (stats["states"], stats["transitions"]) == (6, 12), stats
    assert not verify_automaton(game, automaton).ok      # not winning: it relies on help


# --- the command line -------------------------------------------------------------------------------

def test_cli_analyze_flags_the_loader():
    rc, out, err = run_cli(AN / "conveyor.mrs", "--analyze", "--json")
    assert rc == 0, err
    lines = err.splitlines()
    assert lines[0] == "R1: analysis (REALIZABLE, default semantics):", lines
    assert lines[1].startswith("  well-separation: NOT well-separated: R1 can force its environment"), lines
    assert "    R1 is realizable only because it can: kept to states from which its environment can " \
           "keep every assumption, it is unrealizable" in lines
    assert any(x.startswith("  well-separation: well-separated: R2 cannot") for x in lines), lines
    summary = json.loads(out.split("\n", 2)[2])["robots"][0]["analysis_summary"]
    assert (summary["well_separated"], summary["only_by_breaking"]) == (False, True), summary


def test_cli_recovery_verify_and_interesting_run(tmp_path):
    rc, out, err = run_cli(AN / "recovery.mrs", "--recovery", "--verify", "--interesting-run", "-o", tmp_path)
    assert (rc, out) == (0, "R1: REALIZABLE\n"), err
    assert read_automaton(tmp_path / "R1.automaton.json")["recovery"] == [
        {"state": 1, "inputs": {"Waste": True}, "successor": 1}]
    assert "every allowed input answered, 1 recovery transition back to winning states, justice" in err
    assert "R1: interesting run (the environment keeps every assumption and the robot meets every goal; " \
           "[state k]: the automaton's state):" in err.splitlines(), err


def test_cli_cooperative_writes_the_strategy(tmp_path):
    rc, out, err = run_cli(DIAG / "justice.mrs", "--cooperative", "-o", tmp_path)
    assert rc == 1, err
    assert read_automaton(tmp_path / "R1.cooperative.automaton.json")["cooperative"] is True
    assert not (tmp_path / "R2.cooperative.automaton.json").exists()
    assert (f"R1: cooperative strategy (if the environment helps; not a winning strategy): 5 states, "
            f"10 transitions, written to {tmp_path / 'R1.cooperative.automaton.json'}") in err.splitlines()


def test_readme_example():
    """The console example of docs/verification.md "Analysing specifications" is what the command prints."""
    import re
    import shlex
    text = (ROOT / "docs" / "verification.md").read_text()
    section = text.split("\n## Analysing specifications\n", 1)[1].split("\n## ", 1)[0]
    (console,) = re.findall(r"```console\n(.*?)```", section, re.S)
    command, *want = console.splitlines()
    rc, out, err = run_cli(*shlex.split(command[2:])[4:], cwd=ROOT)
    assert rc == 0, err
    assert out.splitlines() + err.splitlines() == want, (out, err)


# --- the corpus's robotics examples ---------------------------------------------------------------

@pytest.mark.skipif(bench_dir() is None, reason="../shared/bench is not present")
@pytest.mark.parametrize("name, separated", [("firefighting", True), ("networks", True),
                                             ("simple_safety_example", True)])
def test_slugs_examples(name, separated):
    game = load_slugsin(bench_dir() / "gr1" / "slugs_examples" / f"{name}.slugsin")
    a = analyze(game)
    assert a.separation.well_separated == separated, "\n".join(a.lines(game))
