"""Team checks (docs/team.md "Team checks"): the robots' assumptions about each other, on the
paper's Fig. 2, the home-service team, a pair that passes only because of the other's
guarantee, and small teams breaking a safety, an initial assumption or deadlocking."""

import os
import subprocess
import sys

import pytest

from mrs_synthesis.errors import FileError, MrsError
from mrs_synthesis.solver import solve
from mrs_synthesis.spec import load_mrs, loads_mrs
from mrs_synthesis.strategy import explicit_strategy
from mrs_synthesis.team import check_team

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
FIG2 = os.path.join(ROOT, "specs", "paper", "fig2.mrs")
CALL_HELP = os.path.join(ROOT, "src", "mrs_synthesis", "test", "data", "team", "call_help.mrs")
OFFICE_YIELD = os.path.join(ROOT, "src", "mrs_synthesis", "test", "data", "team", "office_yield.mrs")
HELPER_GUARANTEE = "GF(Coming || !Caller.Call);"


def kinds(report):
    return [(f.kind, f.robot, f.location, f.text) for f in report.findings]


def test_fig2_r1s_assumption_about_r2_is_reported_with_a_lasso():
    report = check_team(FIG2)
    assert not report.ok
    assert kinds(report) == [("justice", "R1", f"{FIG2}:4:9", "GF(R2.act2)"),
                             ("justice", "R2", f"{FIG2}:11:9", "GF(R1.act1)")], kinds(report)
    r1 = report.findings[0]
    assert [who for who, _ in r1.prefix] == [None], r1.prefix
    assert r1.cycle, r1
    assert {who for who, _ in r1.cycle} == {"R1", "R2"}, r1.cycle      # both keep stepping
    assert all("act2" not in state["R2"][2] for _, state in r1.prefix + r1.cycle), r1
    text = str(report)
    assert f"{FIG2}:4:9: R1's assumption GF(R2.act2) can be violated for ever (on a fair cycle)" \
        in text.splitlines(), text
    assert text.splitlines()[-1] == "team check: FAILED (2 violable assumption(s), 0 deadlock(s))"


def test_the_home_service_team_passes():
    report = check_team(os.path.join(ROOT, "specs", "home_service.mrs"), init="robotics")
    assert kinds(report) == [], str(report)
    assert report.ok
    assert report.checked == 14, report.checked
    assert [(p.robots, p.free) for p in report.products] == [
        (["R1"], ["R2", "R3"]), (["R2"], ["R1"]), (["R3"], ["R1"]),      # deadlocks
        (["R1", "R2"], ["R3"]), (["R1", "R3"], ["R2"])], report.products  # assumptions
    cones = check_team(os.path.join(ROOT, "specs", "home_service.mrs"), init="robotics",
                       subteams=False)
    assert cones.ok and [p.robots for p in cones.products] == [["R1", "R2", "R3"]]
    assert str(report).splitlines()[-1] == \
        "team check: OK (every assumption about other robots holds, no deadlock)"


def test_the_home_service_team_passes_under_fastslow():
    """Another robot's region is what it is sensed in or commanded to, and it changes while
    the robot moves (the motion assumptions are sensor assumptions of each robot)."""
    spec = load_mrs(os.path.join(ROOT, "specs", "home_service.mrs"), semantics="fastslow")
    report = check_team(spec, init="robotics")
    assert kinds(report) == [], str(report)
    assert report.ok and report.checked == 18, report.checked   # also R2.Postbox vs @in
    sync = check_team(os.path.join(ROOT, "specs", "home_service.mrs"), init="robotics")
    assert report.products[0].states > sync.products[0].states


def test_fastslow_makes_an_instant_evasion_a_violation():
    """R1 keeps out of the postbox while R2 may be there; without R2's promise to keep out
    while R1 is there (and on its way), R1 cannot leave in time: under fast/slow semantics
    R2's guarantee is what R1's assumption needs, and without it R1 is unrealizable."""
    from mrs_synthesis.solver import is_realizable
    text = open(os.path.join(ROOT, "specs", "home_service.mrs")).read()
    promise = "    G(Postbox -> X !R2.Postbox);"
    assert text.count(promise) == 1
    spec = loads_mrs(text.replace(promise, ""), os.path.join(ROOT, "specs", "x.mrs"),
                     semantics="fastslow")
    sync = loads_mrs(text.replace(promise, ""), os.path.join(ROOT, "specs", "x.mrs"))
    assert not is_realizable(spec.robot("R1").game, init="robotics")
    assert is_realizable(sync.robot("R1").game, init="robotics")


def test_call_help_passes_only_because_of_the_helpers_guarantee():
    assert check_team(CALL_HELP).findings == []
    text = open(CALL_HELP).read()
    assert text.count(HELPER_GUARANTEE) == 1
    weaker = loads_mrs(text.replace(HELPER_GUARANTEE, ""), "call_help_weak.mrs")
    report = check_team(weaker)
    assert kinds(report) == [("justice", "Caller", "call_help_weak.mrs:10:5",
                              "GF(Helper.Coming || !Call)")], str(report)
    loop = report.findings[0].cycle
    assert all(state["Caller"][2] == ["Call"] and state["Helper"][2] == [] for _, state in loop), loop


PAIR = """
main R1 {{
  env {{ R2.act2; }}
  sys {{ act1; }}
  asm {{ {asm} }}
  gar {{ G(R2.act2 -> X act1); }}
}}
main R2 {{
  sys {{ act2; }}
  gar {{ {gar} }}
}}
"""


def pair(asm, gar, name="pair.mrs"):
    return loads_mrs(PAIR.format(asm=asm, gar=gar), name)


def test_a_safety_assumption_broken_by_a_reachable_step():
    spec = pair("G(R2.act2 -> X R2.act2);", "!act2; GF act2; GF !act2;")
    report = check_team(spec)
    assert kinds(report) == [("safety", "R1", "pair.mrs:5:9", "G(R2.act2 -> X R2.act2)")], str(report)
    f = report.findings[0]
    assert f.prefix[-1][1]["R1"][0] in (0, 1, 2, 3) and f.cycle == []
    assert f.prefix[-1][1]["R2"][2] == [], f.prefix          # R2 dropped act2
    assert any(state["R2"][2] == ["act2"] for _, state in f.prefix), f.prefix
    assert f.step.endswith("reading R2.act2=0"), f.step


def test_an_initial_assumption_broken_by_the_others_start():
    spec = pair("!R2.act2;", "act2; G act2;")
    report = check_team(spec)
    assert kinds(report) == [("initial", "R1", "pair.mrs:5:9", "!R2.act2")], str(report)
    assert report.findings[0].prefix == [(None, {"R2": (0, None, ["act2"])})]


def test_a_stale_automaton_deadlocks_the_team():
    """R1's automaton was synthesized assuming R2 never acts; R2 now does. No assumption
    of the spec is broken, R1 just has no successor: a deadlock."""
    strong = pair("G(X !R2.act2);", "!act2;")
    weak = pair("GF true;", "!act2; GF act2;")
    r1 = explicit_strategy(solve(strong.robots[0].game))
    report = check_team(weak, {"R1": r1})
    assert kinds(report) == [("deadlock", "R1", "R1", "")], str(report)
    f = report.findings[0]
    assert f.prefix[-1][1]["R2"][2] == ["act2"], f.prefix
    assert f.step.endswith("for inputs R2.act2=1"), f.step
    assert str(f).startswith("R1: deadlock: R1 has no successor in state"), str(f)


def test_cones_of_influence_give_the_whole_products_verdicts():
    spec = load_mrs(OFFICE_YIELD)
    autos = {r.name: explicit_strategy(solve(r.game, init="robotics")) for r in spec.robots}
    cones = check_team(spec, autos, subteams=False)
    whole = check_team(spec, autos, cones=False)
    subteams = check_team(spec, autos)
    assert kinds(cones) == kinds(whole) == kinds(subteams) == []
    assert sorted(p.robots for p in cones.products) == [
        ["Desk", "Courier"], ["Desk", "Courier", "Cleaner"], ["Desk", "Courier", "Runner"]]
    assert whole.products[0].states > max(p.states for p in cones.products)
    bad = loads_mrs(open(OFFICE_YIELD).read().replace(
        "G(X Courier.CorridorMid -> X !CorridorMid);", ""), OFFICE_YIELD)
    got = check_team(bad, init="robotics")
    assert kinds(got) == kinds(check_team(bad, init="robotics", cones=False)) == \
        kinds(check_team(bad, init="robotics", subteams=False))
    assert all(f.certain and not f.free for f in got.findings), str(got)


def test_an_automaton_that_is_not_its_robots_is_refused(tmp_path):
    from mrs_synthesis.automaton import write_automaton
    spec = load_mrs(FIG2)
    path = str(tmp_path / "R2.automaton.json")
    write_automaton(explicit_strategy(solve(spec.robots[1].game)), path)
    with pytest.raises(FileError) as err:
        check_team(spec, {"R1": path})
    assert str(err.value) == f"{path}: error: this is the automaton of robot R2, not of R1", str(err.value)
    with pytest.raises(MrsError, match="automata given for R9, which the spec does not have"):
        check_team(spec, {"R9": path})


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "mrs_synthesis", "synthesize", *args],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)


@pytest.mark.parametrize("spec,code,last", [
    ("specs/paper/fig2.mrs", 1, "team check: FAILED (2 violable assumption(s), 0 deadlock(s))"),
    (os.path.relpath(CALL_HELP, ROOT), 0,
     "team check: OK (every assumption about other robots holds, no deadlock)"),
])
def test_synthesize_check_team(spec, code, last, tmp_path):
    p = run_cli(spec, "--check-team", "-o", str(tmp_path))
    assert p.returncode == code, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].endswith(": REALIZABLE") and lines[1].endswith(": REALIZABLE"), p.stdout
    assert lines[2].startswith("team check: 2 robots"), p.stdout
    assert lines[-1] == last, p.stdout


def test_synthesize_check_team_needs_a_team():
    p = run_cli("src/mrs_synthesis/test/data/solver/sys_deadlock.slugsin", "--check-team")
    assert p.returncode == 2, p.stdout
    assert p.stderr.strip() == ("error: src/mrs_synthesis/test/data/solver/sys_deadlock.slugsin: "
                                "--check-team needs a .mrs specification (a team of robots)"), p.stderr


def test_readme_team_checks_examples_run(tmp_path, monkeypatch):
    """The README's "Team checks" console and Python examples, run as written."""
    import re
    section = open(os.path.join(ROOT, "docs", "team.md")).read()
    (console,) = re.findall(r"```console\n(.*?)```", section, re.S)
    (code,) = re.findall(r"```python\n(.*?)```", section, re.S)
    for name in ("specs", "src", "maps"):
        (tmp_path / name).symlink_to(os.path.join(ROOT, name))
    command, *want = console.splitlines()
    assert command.startswith("$ python -m mrs_synthesis synthesize ")
    p = subprocess.run([sys.executable, *command[2:].split()[1:]], capture_output=True,
                       text=True, cwd=tmp_path, timeout=120)
    assert p.returncode == 1, p.stderr
    got = p.stdout.splitlines()
    cut = want.index("...")
    times = re.compile(r"\d+\.\d+ s$")
    assert [times.sub("", x) for x in got[:cut]] == [times.sub("", x) for x in want[:cut]], p.stdout
    assert got[-1] == want[-1], p.stdout
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(code, "docs/team.md", "exec"), namespace)
    assert namespace["report"].ok is True
    assert [f.location for f in namespace["fig2"].findings] == \
        ["specs/paper/fig2.mrs:4:9", "specs/paper/fig2.mrs:11:9"]


def test_a_robot_whose_sensor_assumptions_allow_no_move_deadlocks():
    spec = loads_mrs("main A { env { s; B.b; } sys { a; } asm { !s; G(s -> X false); } "
                     "gar { G(X s -> X a); } }\n"
                     "main B { env { A.a; } sys { b; } gar { GF b; } }\n", "stuck.mrs")
    report = check_team(spec)
    assert kinds(report) == [("deadlock", "A", "A", "")], str(report)
    f = report.findings[0]
    assert f.prefix[-1][1]["A"][2] == ["a"], f.prefix        # A saw s and acted
    assert f.step.endswith("(its sensor assumptions allow no sensor values)"), f.step


def test_a_product_cut_at_the_limit_is_not_ok():
    report = check_team(CALL_HELP, limit=4, subteams=False)
    assert report.findings == [] and not report.ok
    assert [(p.robots, p.states, p.truncated) for p in report.products] == \
        [(["Caller", "Helper"], 4, True)]
    assert "team check: the product of Caller, Helper was cut at 4 team states; the check " \
        "is incomplete" in str(report).splitlines(), str(report)
    assert str(report).splitlines()[-1] == \
        "team check: INCOMPLETE (nothing found in the team states explored)"


def test_an_automaton_of_another_version_of_the_spec_is_noted(tmp_path):
    from mrs_synthesis.automaton import write_automaton
    old = tmp_path / "team.mrs"
    old.write_text(open(CALL_HELP).read())
    helper = explicit_strategy(solve(load_mrs(str(old)).robots[1].game))
    path = str(tmp_path / "Helper.automaton.json")
    write_automaton(helper, path)
    assert check_team(str(old), {"Helper": path}).notes == []
    old.write_text(open(CALL_HELP).read() + "// edited\n")
    report = check_team(str(old), {"Helper": path})
    assert report.notes == [f"Helper's automaton ({path}) was synthesized from another version "
                            f"of {old}"], report.notes
    assert f"team check: note: {report.notes[0]}" in str(report).splitlines()
