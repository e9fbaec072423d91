"""The robots' URDF (mrs_mission.viz.urdf), the .rviz configuration (viz.rviz_config) and
what `run_mission --rviz` adds to a mission (mrs_mission.rviz)."""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest
import yaml

from mrs_mission import plan
from mrs_mission.rviz import plan_viz
from mrs_mission.viz import colors, rviz_config, urdf
from mrs_sim_bridge.scenario import load_scenario

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..")
HOME_SCENARIO = os.path.join(ROOT, "specs", "home.scenario.yaml")
COMMITTED = os.path.join(os.path.dirname(__file__), "..", "..", "rviz", "home_service.rviz")


def test_urdf_links_and_joint_match_the_bridge_frames():
    root = ET.fromstring(urdf.robot_urdf("R2", 1, radius=0.25, height=0.3, scan_height=0.2))
    assert root.tag == "robot" and root.get("name") == "R2"
    assert [link.get("name") for link in root.iter("link")] == ["R2/base_link", "R2/base_scan"]
    (joint,) = root.iter("joint")
    assert joint.get("type") == "fixed"
    assert joint.find("parent").get("link") == "R2/base_link"
    assert joint.find("child").get("link") == "R2/base_scan"
    assert joint.find("origin").get("xyz") == "0 0 0.2000"
    body = root.find("link").find("visual")
    cyl = body.find("geometry").find("cylinder")
    # the bridge's body: at most 5 cm below the laser, so 0.15 m tall, centred at 0.075 m
    assert (float(cyl.get("radius")), float(cyl.get("length"))) == (0.25, 0.15)
    assert body.find("origin").get("xyz") == "0 0 0.0750"
    rgba = [float(v) for v in root.find("material").find("color").get("rgba").split()]
    assert rgba == pytest.approx(list(colors.robot_rgb(1)) + [1.0], abs=1e-3)


@pytest.mark.parametrize("args, fragment", [
    ((0.0, 0.3, 0.2), "must be positive"),
    ((0.2, 0.3, 0.04), "scan height > 0.05 m"),
])
def test_urdf_rejects_bad_sizes(args, fragment):
    with pytest.raises(ValueError, match=fragment):
        urdf.robot_urdf("R1", 0, *args)


def test_rviz_config_has_the_displays():
    text = rviz_config.rviz_config(["R1", "R2"], (0.0, 0.0, 16.0, 10.0))
    doc = yaml.safe_load(text)
    vm = doc["Visualization Manager"]
    assert vm["Global Options"]["Fixed Frame"] == "map"
    got = [(d["Class"], d.get("Topic") or d.get("Marker Topic") or d.get("Robot Description"))
           for d in vm["Displays"]]
    assert got == [
        ("rviz/Map", "/map"), ("rviz/MarkerArray", "/mission/markers"), ("rviz/TF", None),
        ("rviz/RobotModel", "R1/robot_description"), ("rviz/LaserScan", "/R1/scan"),
        ("rviz/Path", "/R1/plan"),
        ("rviz/RobotModel", "R2/robot_description"), ("rviz/LaserScan", "/R2/scan"),
        ("rviz/Path", "/R2/plan")], got
    view = vm["Views"]["Current"]
    assert view["Class"] == "rviz/TopDownOrtho"
    assert (view["X"], view["Y"]) == (8.0, 5.0)
    # the whole map fits the render panel: 16 m across at most 992 px, 10 m at most 620
    assert view["Scale"] * 16 <= rviz_config.WIDTH - rviz_config.CHROME[0]
    assert view["Scale"] * 10 <= rviz_config.HEIGHT - rviz_config.CHROME[1]
    assert view["Scale"] == pytest.approx(0.95 * 992 / 16, abs=1e-3)
    assert doc["Panels"] == [] and doc["Window Geometry"]["Width"] == rviz_config.WIDTH


def test_view_of_empty_bounds():
    with pytest.raises(ValueError, match="empty"):
        rviz_config.view_of((1.0, 0.0, 1.0, 5.0))


def test_the_committed_rviz_file_is_the_generated_one(tmp_path):
    out = tmp_path / "home.rviz"
    proc = subprocess.run([sys.executable, "-m", "mrs_mission.viz.rviz_config", HOME_SCENARIO,
                           "-o", str(out)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    with open(COMMITTED) as f:
        assert out.read_text() == f.read(), "regenerate src/mrs_mission/rviz/home_service.rviz"


def test_rviz_config_cli_reports_a_bad_scenario(tmp_path):
    bad = tmp_path / "bad.scenario.yaml"
    bad.write_text("robots: 3\n")
    proc = subprocess.run([sys.executable, "-m", "mrs_mission.viz.rviz_config", str(bad)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc
    assert "Traceback" not in proc.stderr and str(bad) in proc.stderr, proc.stderr


def test_plan_viz_of_the_home_mission(tmp_path):
    scenario = load_scenario(HOME_SCENARIO)
    robots = tuple(plan.RobotPlan(r.name, r.pose, "", r.radius, "a.json", True)
                   for r in scenario.robots)
    config = plan.MissionConfig(HOME_SCENARIO, scenario.regions_path, robots, "x.bag",
                                bridge_params=(("scan_height", 0.25),))
    viz = plan_viz(config, scenario, str(tmp_path))
    assert [name for name, _ in viz.params] == ["/R1/robot_description", "/R2/robot_description",
                                                "/R3/robot_description"]
    joint = ET.fromstring(viz.params[0][1]).find("joint")
    assert joint.find("origin").get("xyz") == "0 0 0.2500"        # the bridge's ~scan_height
    assert [p.name for p in viz.processes] == [
        "mission_viz", "R1_robot_state_publisher", "R2_robot_state_publisher",
        "R3_robot_state_publisher", "rviz"]
    assert {p.stage for p in viz.processes} == {"viz"}
    assert viz.processes[0].argv[3:] == (
        "__name:=mission_viz", f"_regions:={os.path.abspath(scenario.regions_path)}",
        "_robots:=[R1, R2, R3]")
    assert viz.processes[1].argv == ("rosrun", "robot_state_publisher", "robot_state_publisher",
                                     "__ns:=/R1", "__name:=robot_state_publisher")
    assert viz.processes[-1].argv == ("rosrun", "rviz", "rviz", "-d", viz.config_path,
                                      "__name:=rviz")
    assert yaml.safe_load(open(viz.config_path))["Visualization Manager"]["Displays"][3][
        "Robot Description"] == "R1/robot_description"


def test_run_mission_rviz_without_a_display_starts_nothing(tmp_path):
    data = os.path.join(ROOT, "src", "mrs_mission", "test", "data", "mission")
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    code = "import sys; from mrs_mission.ros_mission import main; sys.exit(main())"
    p = subprocess.run([sys.executable, "-c", code, os.path.join(data, "tiny.mrs"), "--scenario",
                        os.path.join(data, "tiny.scenario.yaml"), "--rviz", "--out",
                        str(tmp_path / "out")], capture_output=True, text=True, env=env,
                       timeout=120)
    assert p.returncode == 2, p.stdout + p.stderr
    assert p.stderr.strip().splitlines() == [
        "run_mission: --rviz needs a display and DISPLAY is not set (run the mission under "
        "xvfb-run for a headless one)"], p.stderr
    assert p.stdout == "" and not (tmp_path / "out").exists()
