"""The missions in specs/ stay runnable: each spec loads, its scenario validates and has
every robot and sensor the spec needs, and (with the solver) every robot is realizable
under the robotics initial semantics the runner uses."""

import os

import pytest
from mission_automata import write_automaton

from mrs_mission import plan
from mrs_sim_bridge.scenario import load_scenario
from mrs_synthesis.spec import load_mrs

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", ".."))
MISSIONS = [("home_service.mrs", "home.scenario.yaml", ["R1", "R2", "R3"]),
            ("office.mrs", "office.scenario.yaml", ["Desk", "Courier", "Runner", "Cleaner"]),
            ("office6.mrs", "office6.scenario.yaml",
             ["Desk", "Courier", "Runner", "Cleaner", "Stocker", "Barista"]),
            ("two_robots.mrs", "two_robots.scenario.yaml", ["R1", "R2"])]
TEST_SCENARIO = os.path.join(ROOT, "src", "mrs_mission", "test", "data",
                             "mission_home.scenario.yaml")


@pytest.mark.parametrize("spec,scenario,robots", MISSIONS)
def test_each_mission_spec_fits_its_scenario(spec, scenario, robots, tmp_path):
    games = load_mrs(os.path.join(ROOT, "specs", spec)).games
    world = load_scenario(os.path.join(ROOT, "specs", scenario))
    assert [g.name for g in games] == robots
    fake = {}
    for g in games:
        fake[g.name] = write_automaton(tmp_path / f"{g.name}.automaton.json", {"robot": g.name})
    plans = plan.robot_plans(games, world, fake)
    assert [p.name for p in plans] == robots
    assert all(p.region for p in plans), [(p.name, p.region) for p in plans]


def test_the_rostest_scenario_is_the_demo_world_with_earlier_events():
    demo = load_scenario(os.path.join(ROOT, "specs", "home.scenario.yaml"))
    test = load_scenario(TEST_SCENARIO)
    assert test.robots == demo.robots and test.sensors == demo.sensors
    assert test.effects == demo.effects
    assert [o.id for o in test.objects] == [o.id for o in demo.objects]
    assert all(a.appear_at <= b.appear_at for a, b in zip(test.objects, demo.objects))


@pytest.mark.parametrize("spec,robots", [(m[0], m[2]) for m in MISSIONS])
def test_every_robot_is_realizable(spec, robots):
    solver = pytest.importorskip("mrs_synthesis.solver", reason="the GR(1) solver is not installed")
    games = load_mrs(os.path.join(ROOT, "specs", spec)).games
    got = [(g.name, solver.solve(g, init="robotics").realizable) for g in games]
    assert got == [(r, True) for r in robots]


def test_the_team_check_adapter(tmp_path):
    """The runner's adapter on the real checker: Fig. 2 (specs/two_robots.mrs) fails on
    R1's GF(R2.act2), which R2 never has to make true."""
    pytest.importorskip("mrs_synthesis.solver", reason="the GR(1) solver is not installed")
    from mrs_mission.team import team_check
    from mrs_synthesis.automaton import write_automaton
    from mrs_synthesis.solver import solve
    from mrs_synthesis.strategy import explicit_strategy

    spec = os.path.join(ROOT, "specs", "two_robots.mrs")
    files = {}
    for g in load_mrs(spec).games:
        files[g.name] = str(tmp_path / f"{g.name}.automaton.json")
        write_automaton(explicit_strategy(solve(g, init="robotics")), files[g.name])
    ok, text, settled = team_check(spec, files)
    assert settled
    assert ok is False, text
    lines = text.splitlines()
    assert f"{spec}:9:9: R1's assumption GF(R2.act2) can be violated for ever (on a fair cycle)" \
        in lines, text
    assert lines[-1] == "team check: FAILED (2 violable assumption(s), 0 deadlock(s))", text


def test_the_files_the_readme_missions_section_names_exist():
    section = open(os.path.join(ROOT, "docs", "missions.md")).read()
    import re
    names = set(re.findall(r"`((?:specs|tools|bench)/[\w./-]+)`", section))
    names |= set(re.findall(r"(specs/[\w.-]+\.(?:mrs|yaml))", section))
    assert {"specs/home_service.mrs", "specs/office.mrs", "specs/two_robots.mrs",
            "tools/demo.sh"} <= names, names
    missing = sorted(n for n in names if not os.path.exists(os.path.join(ROOT, n)))
    assert missing == []
