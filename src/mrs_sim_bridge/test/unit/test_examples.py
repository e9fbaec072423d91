"""The committed example scenario (specs/home.scenario.yaml) loads and plays the paper's
home-service story when the robots' actions are scripted (robots moved by hand)."""

import math
from pathlib import Path

import pytest

from mrs_sim_bridge.scenario import load_scenario
from mrs_sim_bridge.simulation import SimConfig, Simulation

ROOT = Path(__file__).resolve().parents[4]
HOME = ROOT / "specs" / "home.scenario.yaml"


@pytest.fixture(scope="module")
def home():
    sim = Simulation(load_scenario(HOME), SimConfig(scan_rate=1.0, odom_rate=1.0,
                                                    ground_truth_rate=1.0, clock_rate=1.0))
    sim.log = []
    yield sim
    sim.close()


def run_until(sim, t):
    while sim.time < t - 1e-9:
        step = sim.step()
        sim.log += [(e.kind, e.object, e.robot) for e in step.events]


def sensors(sim, robot):
    return sim.rules.sensor_values(robot)


def test_the_home_scenario_is_the_spec_world():
    s = load_scenario(HOME)
    assert s.robot_names() == ["R1", "R2", "R3"]
    assert s.map_path.endswith("maps/home.yaml")
    assert {(x.robot, x.name) for x in s.sensors} == {("R1", "Waste"), ("R2", "Mailbox"),
                                                      ("R3", "Thief")}
    assert {(e.robot, e.action) for e in s.effects} == {
        ("R1", "Pick"), ("R1", "Drop"), ("R2", "Deliver"), ("R1", "Fetch"), ("R1", "Catch"),
        ("R3", "CatchThief")}
    assert s.regions.region_at(*s.robots[0].pose[:2]) == "Yard"
    assert s.regions.region_at(*s.robots[1].pose[:2]) == "Outside"


def test_waste_is_picked_and_dropped_in_the_dustbin(home):
    run_until(home, 19.9)
    assert sensors(home, "R1") == {"Waste": False}
    run_until(home, 20.1)
    assert ("appeared", "waste1", "") in home.log
    waste = home.objects.by_id["waste1"]
    r1 = home.robot("R1")
    assert math.hypot(waste.x - r1.x, waste.y - r1.y) == pytest.approx(0.6)
    assert sensors(home, "R1") == {"Waste": True}
    home.set_actions("R1", {"Pick": True})
    run_until(home, 20.2)
    assert ("picked", "waste1", "R1") in home.log and sensors(home, "R1") == {"Waste": False}
    home.teleport("R1", 15.0, 1.0, 0.0)          # into the Dustbin region
    home.set_actions("R1", {"Pick": False, "Drop": True})
    run_until(home, 20.5)
    assert ("dropped", "waste1", "R1") in home.log
    home.set_actions("R1", {"Drop": False})


def test_mail_is_delivered_and_fetched(home):
    run_until(home, 40.1)
    assert sensors(home, "R2") == {"Mailbox": True}
    home.set_actions("R2", {"Deliver": True})
    run_until(home, 40.5)
    assert ("delivered", "mail1", "R2") not in home.log   # R2 is not at the postbox yet
    home.teleport("R2", 9.0, 9.0, 0.0)
    run_until(home, 40.7)
    assert ("delivered", "mail1", "R2") in home.log and sensors(home, "R2") == {"Mailbox": False}
    home.teleport("R1", 9.5, 8.5, 0.0)
    home.set_actions("R1", {"Fetch": True})
    run_until(home, 41.0)
    assert ("fetched", "mail1", "R1") in home.log
    assert home.objects.by_id["mail1"].holder == "R1"


def test_the_thief_comes_to_the_gate_and_is_caught(home):
    run_until(home, 100.0)
    assert sensors(home, "R3") == {"Thief": False}
    run_until(home, 104.0)
    assert sensors(home, "R3") == {"Thief": True}
    home.teleport("R3", 8.2, 4.5, 0.0)            # in the Gate
    home.set_actions("R3", {"CatchThief": True})
    run_until(home, 104.2)
    assert ("caught", "thief1", "R3") in home.log
    assert sensors(home, "R3") == {"Thief": False}


def readme_section(title):
    text = (ROOT / "docs" / "simulation.md").read_text()
    start = text.index(f"\n## {title}\n")
    end = text.find("\n## ", start + 1)
    return text[start:end if end > 0 else None]


def test_the_readme_scenario_example_loads(tmp_path):
    section = readme_section("Scenarios")
    block = section.split("```yaml\n", 1)[1].split("```", 1)[0]
    text = block.replace("../maps/", f"{ROOT / 'maps'}/")
    path = tmp_path / "example.scenario.yaml"
    path.write_text(text)
    s = load_scenario(path)
    assert s.robot_names() == ["R1", "R3"]
    assert [o.id for o in s.objects] == ["waste1", "thief1"]
    assert s.objects[1].path == ((9.5, 6.5), (8.3, 5.0))
    assert [(e.action, e.do, e.event) for e in s.effects] == [
        ("Pick", "pick", "picked"), ("CatchThief", "remove", "caught")]
    r3 = s.robots[1]
    assert (r3.radius, r3.limits.max_angular_accel) == (0.2, 3.0)


def test_the_readme_parameter_defaults_are_the_code_defaults():
    from mrs_sim_bridge.params import read_params
    section = readme_section("Simulator bridge")
    config, _ = read_params({"scenario": "x"})
    sim = config.sim
    rates = "| 100, 100, 50, 10, 10, 2, 20 Hz |"
    assert rates in section
    got = (sim.physics_rate, sim.clock_rate, sim.odom_rate, sim.ground_truth_rate,
           sim.scan_rate, sim.sensor_rate, sim.scenario_rate)
    assert got == (100, 100, 50, 10, 10, 2, 20), got
    laser = sim.laser
    assert "| 360, 0.12, 8.0, 0.01, 0.2, -pi, 2 pi |" in section
    assert (laser.beams, laser.range_min, laser.range_max, laser.noise, laser.height) == (
        360, 0.12, 8.0, 0.01, 0.2)
    n = sim.odom_noise
    assert "(1 %, 2 %, 0.005 rad/m, 0.02 m/sqrt(m), 0.03 rad/sqrt(rad), 0.01 rad/sqrt(m))" in section
    assert (n.scale_error, n.rot_scale_error, n.yaw_drift, n.sigma_trans, n.sigma_rot,
            n.sigma_rot_per_m) == (0.01, 0.02, 0.005, 0.02, 0.03, 0.01)
