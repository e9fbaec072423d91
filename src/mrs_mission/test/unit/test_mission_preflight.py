"""The runner's checks before synthesis (spec against scenario), its team-check cache and
its per-run log folders; run_mission through subprocess for the exit status."""

import os
import subprocess
import sys

import pytest

from mrs_mission import preflight
from mrs_sim_bridge.scenario import load_scenario
from mrs_synthesis.spec import load_mrs

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
SPECS = os.path.join(ROOT, "specs")
PATROL = os.path.join(SPECS, "patrol.mrs")

SCENARIO = """\
regions: {root}/maps/office.regions.yaml
robots:
  Guard: {{pose: [1.5, 6.0, 0.0]}}
objects:
  - {{id: intruder1, type: intruder, appear_at: 12.0, region: CorridorMid}}
sensors:
  - {{robot: Guard, name: Intruder, object: {{type: intruder, region: CorridorMid}}}}
"""


def check(tmp_path, replace=(), spec=PATROL, semantics="fastslow"):
    text = SCENARIO.format(root=ROOT)
    for a, b in replace:
        assert a in text, a
        text = text.replace(a, b)
    path = tmp_path / "s.scenario.yaml"
    path.write_text(text)
    return preflight.check_mission(load_mrs(spec, semantics=semantics), load_scenario(path))


def test_the_missions_of_specs_agree_with_their_scenarios():
    for name, scenario in [("home_service", "home"), ("office", "office"), ("patrol", "patrol"),
                           ("two_robots", "two_robots")]:
        for semantics in ("fastslow", "sync"):
            spec = load_mrs(os.path.join(SPECS, f"{name}.mrs"), semantics=semantics)
            got = preflight.check_mission(spec, load_scenario(
                os.path.join(SPECS, f"{scenario}.scenario.yaml")))
            assert got == ([], []), (name, semantics, got)


# (replacements in SCENARIO, the problems' fragments, the notes' fragments)
ROWS = [
    ([("Guard: {pose", "Gaurd: {pose"), ("robot: Guard", "robot: Gaurd")],
     ["robot Guard of the specification has no entry under robots in the scenario (did you "
      "mean `Gaurd`?)"],
     ["robot Gaurd of the scenario is no robot of the specification (did you mean `Guard`?)"]),
    ([("name: Intruder", "name: Intruderr")],
     ["sensor `Intruder` of robot Guard is not under sensors in the scenario (did you mean "
      "`Intruderr`?)"],
     ["the scenario's sensor `Intruderr` of robot Guard is not an input of Guard"]),
    ([("office.regions.yaml", "home.regions.yaml"), ("[1.5, 6.0, 0.0]", "[4.0, 3.0, 0.0]"),
      ("CorridorMid", "Yard")],
     ["the robots would run on another map than the one they were synthesized for"], []),
    ([("[1.5, 6.0, 0.0]", "[10.5, 6.0, 0.0]")],
     ["robot Guard starts in CorridorMid at (10.5, 6), but its initial conditions allow only "
      "CorridorWest"], []),
    ([("sensors:", "effects:\n  - {robot: Guard, action: Alrm, do: remove, object: {type: "
       "intruder}}\nsensors:")],
     ["effects (effects[0]): Guard has no action `Alrm` in the specification (did you mean "
      "`Alarm`?)"], []),
]


@pytest.mark.parametrize("replace, problems, notes", ROWS, ids=[str(i) for i in range(len(ROWS))])
@pytest.mark.parametrize("semantics", ["fastslow", "sync"])
def test_each_disagreement_is_named(tmp_path, replace, problems, notes, semantics):
    got_problems, got_notes = check(tmp_path, replace, semantics=semantics)
    assert len(got_problems) == len(problems), got_problems
    for fragment in problems:
        assert any(fragment in p for p in got_problems), (fragment, got_problems)
    assert len(got_notes) == len(notes), got_notes
    for fragment in notes:
        assert any(fragment in n for n in got_notes), (fragment, got_notes)


def test_every_disagreement_at_once_exit_2_before_synthesis(tmp_path):
    path = tmp_path / "s.scenario.yaml"
    path.write_text(SCENARIO.format(root=ROOT).replace("[1.5, 6.0, 0.0]", "[10.5, 6.0, 0.0]")
                    .replace("name: Intruder", "name: Intruderr"))
    out = tmp_path / "out"
    code = "import sys; from mrs_mission.ros_mission import main; sys.exit(main())"
    p = subprocess.run([sys.executable, "-c", code, PATROL, "--scenario", str(path), "--out",
                        str(out)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, p.stdout + p.stderr
    errors = [line for line in p.stderr.splitlines() if line.startswith(f"{path}: error: ")]
    assert len(errors) == 2, p.stderr
    assert p.stderr.splitlines()[-1] == (f"run_mission: 2 disagreements of {PATROL} and {path}; "
                                         "nothing synthesized or started"), p.stderr
    assert not out.exists() and "Traceback" not in p.stderr, p.stderr


def test_the_team_cache_returns_a_verdict_only_for_its_key(tmp_path):
    cache = preflight.TeamCache(str(tmp_path))
    assert cache.get("k1") is None
    cache.put("k1", True, "team check: OK")
    assert cache.get("k1") == (True, "team check: OK")
    assert cache.get("k2") is None
    (tmp_path / preflight.TEAM_CACHE).write_text("{not json")
    assert cache.get("k1") is None


def test_the_team_cache_key_changes_with_an_automaton_and_with_a_game(tmp_path):
    spec = load_mrs(PATROL, semantics="fastslow")
    automaton = tmp_path / "Guard.automaton.json"
    automaton.write_text("{}")
    key = preflight.team_cache_key(spec, {"Guard": str(automaton)}, "robotics")
    assert key == preflight.team_cache_key(spec, {"Guard": str(automaton)}, "robotics")
    automaton.write_text("{ }")
    assert key != preflight.team_cache_key(spec, {"Guard": str(automaton)}, "robotics")
    sync = load_mrs(PATROL, semantics="sync")
    automaton.write_text("{}")
    assert key != preflight.team_cache_key(sync, {"Guard": str(automaton)}, "robotics")


def test_each_run_gets_a_log_folder_of_its_own(tmp_path):
    from mrs_mission.ros_mission import run_log_folder
    first, second = run_log_folder(str(tmp_path)), run_log_folder(str(tmp_path))
    assert first != second and os.path.isdir(first) and os.path.isdir(second)
    assert os.path.dirname(first) == str(tmp_path / "logs")
    assert os.path.realpath(tmp_path / "logs" / "latest") == second
