"""Mission planning: which rosrun command lines, in which order, ready when."""

import dataclasses
import os

import pytest
from mission_automata import write_automaton

from mrs_mission import plan
from mrs_mission.master import SystemState
from mrs_sim_bridge.scenario import load_scenario
from mrs_synthesis.errors import FileError
from mrs_synthesis.spec import load_mrs

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..")
HOME_SPEC = os.path.join(ROOT, "specs", "home_service.mrs")
HOME_SCENARIO = os.path.join(ROOT, "specs", "home.scenario.yaml")


def fake_automata(tmp_path, regions):
    out = {}
    for robot, reg in regions.items():
        out[robot] = write_automaton(tmp_path / f"{robot}.automaton.json",
                                     {"robot": robot, "regions": reg})
    return out


@pytest.fixture(scope="module")
def home():
    return load_mrs(HOME_SPEC).games, load_scenario(HOME_SCENARIO)


@pytest.fixture
def config(home, tmp_path):
    games, scenario = home
    regions = ["Yard", "Gate", "Outside", "Postbox", "Dustbin"]
    automata = fake_automata(tmp_path, {"R1": regions, "R2": regions, "R3": []})
    robots = plan.robot_plans(games, scenario, automata)
    return plan.MissionConfig(HOME_SCENARIO, scenario.regions_path, robots,
                              str(tmp_path / "m.bag"), real_time_factor=2.5, seed=7)


def test_robot_plans_come_from_the_scenario_and_the_spec(config):
    got = [(r.name, r.pose[:2], r.region, r.mobile, r.sensors) for r in config.robots]
    assert got == [("R1", (4.0, 3.0), "Yard", True, ("Waste",)),
                   ("R2", (13.0, 8.5), "Outside", True, ("Mailbox",)),
                   ("R3", (10.0, 2.5), "Outside", False, ("Thief",))]


def test_a_robot_or_sensor_the_scenario_lacks_is_an_error_naming_the_scenario(home, tmp_path):
    games, scenario = home
    automata = fake_automata(tmp_path, {"R1": [], "R2": [], "R3": []})
    from dataclasses import replace
    no_r2 = replace(scenario, robots=tuple(r for r in scenario.robots if r.name != "R2"))
    with pytest.raises(FileError, match="robot R2 of the specification has no entry under "
                                        "robots \\(robots: R1, R3\\)"):
        plan.robot_plans(games, no_r2, automata)
    no_thief = replace(scenario, sensors=tuple(s for s in scenario.sensors if s.name != "Thief"))
    with pytest.raises(FileError) as err:
        plan.robot_plans(games, no_thief, automata)
    assert str(err.value) == (f"{scenario.path}: error: no sensor Thief of robot R3 under "
                              "sensors (its sensors: none)")


def test_nodes_start_bridge_first_then_localizers_navigators_executors(config):
    names = [p.spec.name for p in plan.plan_nodes(config)]
    assert names == ["sim_bridge", "R1_localizer", "R2_localizer", "R3_localizer",
                     "R1_navigator", "R2_navigator", "R3_navigator",
                     "R1_executor", "R2_executor", "R3_executor"]
    stages = {p.spec.name: p.spec.stage for p in plan.plan_nodes(config)}
    assert stages["sim_bridge"] == "bridge" and stages["R2_navigator"] == "navigator"


def test_command_lines(config):
    nodes = {p.spec.name: p.spec for p in plan.plan_nodes(config)}
    bridge = nodes["sim_bridge"].argv
    assert bridge[:4] == ("rosrun", "mrs_sim_bridge", "sim_bridge", "__name:=sim_bridge")
    assert f"_scenario:={os.path.abspath(HOME_SCENARIO)}" in bridge
    assert "_real_time_factor:=2.5" in bridge and "_seed:=7" in bridge
    assert ("_wait_for:=[/tf, /tf_static, /R1/ground_truth, /R2/ground_truth, "
            "/R3/ground_truth]") in bridge
    assert "_wait_for_node:=/recorder" in bridge
    loc = nodes["R2_localizer"].argv
    assert loc[:5] == ("rosrun", "mrs_executor", "localizer_cpp", "__ns:=/R2", "__name:=localizer")
    assert {"_initial_pose_x:=13.0", "_initial_pose_y:=8.5", "_initial_pose_a:=3.1416",
            "_seed:=8", "_laser_max_beams:=60"} <= set(loc)
    nav = nodes["R1_navigator"].argv
    assert "_robot_radius:=0.2" in nav and "_max_vel_x:=0.4" in nav
    assert f"_regions:={os.path.abspath(config.regions)}" in nav
    ex1, ex3 = nodes["R1_executor"].argv, nodes["R3_executor"].argv
    assert ex1[:5] == ("rosrun", "mrs_executor", "executor", "__ns:=/R1", "__name:=executor")
    assert {"_robot:=R1", "_policy:=halt", "_rate:=2.0", "_robots:=[R1, R2, R3]",
            "_sensors:=[Waste]", "_region:=Yard"} <= set(ex1)
    assert not any(a.startswith("_region:=") for a in ex3)     # R3 does not move
    assert nodes["R1_executor"].node == "/R1/executor"
    # each robot's transforms also on its own tf topic, which its navigator and executor read
    assert "_robot_tf_topic:=tf" in bridge and "_robot_tf_topic:=tf" in loc
    assert "_tf_topic:=tf" in nav and "_tf_topic:=tf" in ex1 and "_tf_topic:=tf" in ex3


def test_the_cpp_localizer_is_the_same_node_with_the_same_parameters(config):
    python = {p.spec.name: p for p in plan.plan_nodes(dataclasses.replace(config, localizer="python"))}
    cpp = {p.spec.name: p for p in plan.plan_nodes(config)}          # the default
    assert python.keys() == cpp.keys()
    for name, p in python.items():
        q = cpp[name]
        if p.spec.stage != "localizer":
            assert q == p, name
            continue
        assert q.spec.argv[2] == "localizer_cpp" and p.spec.argv[2] == "localizer"
        assert q.spec.argv[3:] == p.spec.argv[3:] and q.spec.node == p.spec.node
        assert q.ready == p.ready


def test_only_the_python_localizer_joins_a_robots_one_process(config):
    assert plan.default_localizer(1) == "python"
    assert plan.default_localizer(2) == plan.default_localizer(3) == "cpp"
    with pytest.raises(ValueError, match="^R1: localizer_cpp cannot run in the robot's one "
                                         "process, only mrs_executor's localizer$"):
        plan.processes_per_robot(plan.plan_nodes(config), 1)
    two = plan.processes_per_robot(plan.plan_nodes(config), 2)      # it stays apart
    assert [p.spec.argv[2] for p in two if p.spec.stage == "localizer"] == ["localizer_cpp"] * 3
    one = plan.processes_per_robot(plan.plan_nodes(dataclasses.replace(config, localizer="python")), 1)
    assert not any(p.spec.stage == "localizer" for p in one)


def test_without_the_simulator_the_nodes_keep_to_tf(config):
    # plan.localizer, navigator and executor as robots.py starts them for a robot of its own
    robot = config.robots[0]
    for spec in (plan.localizer(config, robot, 0).spec, plan.navigator(config, robot).spec,
                 plan.executor(config, robot).spec):
        assert not any("tf_topic:=" in a for a in spec.argv), spec.argv


def test_the_recorder_records_everything_the_report_needs_ground_truth_last(config):
    rec = plan.recorder(config)
    argv = rec.spec.argv
    assert argv[:6] == ("rosrun", "mrs_mission", "record", "__name:=recorder", "-O", config.bag)
    topics = list(argv[6:])
    assert topics[:5] == ["/mission/info", "/tf", "/tf_static", "/sim/events", "/map"]
    assert "/clock" not in topics        # rosbag play --clock publishes it
    assert topics[-3:] == ["/R1/ground_truth", "/R2/ground_truth", "/R3/ground_truth"]
    for robot in ("R1", "R2", "R3"):
        for t in ("props", "status", "sensors", "odom", "amcl_pose", "plan", "navigate/goal",
                  "navigate/result"):
            assert f"/{robot}/{t}" in topics
    assert not any("particlecloud" in t or t.endswith("/scan") for t in topics)
    assert "/R2/particlecloud" in plan.bag_topics(config.robots, particles=True)
    with_scans = plan.bag_topics(config.robots, scans=True)
    assert [t for t in with_scans if t.endswith("/scan")] == ["/R1/scan", "/R2/scan", "/R3/scan"]
    assert with_scans[-3:] == topics[-3:]                  # ground truth still last
    scans_config = dataclasses.replace(config, record_scans=True)
    assert "/R3/scan" in plan.recorder(scans_config).spec.argv
    assert rec.spec.stage == "recorder" and rec.spec.stop_signal == 2   # SIGINT
    assert rec.ready.subscribes == ("/R1/ground_truth", "/R2/ground_truth", "/R3/ground_truth")


def test_ready_checks_name_what_is_missing():
    check = plan.ReadyCheck("/R1/executor", publishes=("/R1/props", "/R1/status"),
                            subscribes=("/R1/sensors",))
    empty = SystemState({}, {}, {})
    assert check.missing(empty) == ["/R1/executor is not registered"]
    partial = SystemState({"/R1/props": frozenset({"/R1/executor"})}, {}, {})
    assert check.missing(partial) == ["/R1/executor does not publish /R1/status",
                                      "/R1/executor does not subscribe to /R1/sensors"]
    full = SystemState({"/R1/props": frozenset({"/R1/executor"}),
                        "/R1/status": frozenset({"/R1/executor"})},
                       {"/R1/sensors": frozenset({"/R1/executor"})}, {})
    assert check.missing(full) == []


def test_param_syntax():
    assert plan.param("a", True) == "_a:=true"
    assert plan.param("a", [1, "x"]) == "_a:=[1, x]"
    assert plan.param("a", 0.1) == "_a:=0.1"
    assert plan.param("a", 3) == "_a:=3"


def test_one_process_per_robot_merges_each_robots_three_nodes(tmp_path):
    """--one-process-per-robot: one `mrs_executor robot` process per robot with each part's
    parameters as its sub-dictionary and the parts' remappings, in the localizer's place."""
    import yaml as _yaml

    from mrs_mission import plan as mplan
    from mrs_mission.procs import ProcessSpec
    loc = mplan.PlannedProcess(ProcessSpec("R1_localizer", (
        "rosrun", "mrs_executor", "localizer", "__ns:=/R1", "__name:=localizer", "scan:=/hw/scan",
        "_initial_pose_x:=2.0", "_seed:=1"), "localizer", "R1", "/R1/localizer"),
        mplan.ReadyCheck("/R1/localizer", ("/R1/amcl_pose",), ("/hw/scan",)))
    nav = mplan.PlannedProcess(ProcessSpec("R1_navigator", (
        "rosrun", "mrs_executor", "navigator", "__ns:=/R1", "__name:=navigator", "scan:=/hw/scan",
        "_regions:=/m/home.regions.yaml"), "navigator", "R1", "/R1/navigator"),
        mplan.ReadyCheck("/R1/navigator", (), ("/R1/navigate/goal",)))
    exe = mplan.PlannedProcess(ProcessSpec("R1_executor", (
        "rosrun", "mrs_executor", "executor", "__ns:=/R1", "__name:=executor",
        "_robots:=[R1, R2]", "_region:=Yard"), "executor", "R1", "/R1/executor"),
        mplan.ReadyCheck("/R1/executor", ("/R1/props", "/R1/status"), ()))
    bridge = mplan.PlannedProcess(ProcessSpec("sim_bridge", ("rosrun", "x", "y"), "bridge"))
    out = mplan.one_process_per_robot([bridge, loc, nav, exe])
    assert [p.spec.name for p in out] == ["sim_bridge", "R1_robot"]
    robot = out[1]
    argv = robot.spec.argv
    assert argv[:5] == ("rosrun", "mrs_executor", "robot", "__ns:=/R1", "__name:=robot")
    assert "scan:=/hw/scan" in argv
    parts = {a.split(":=", 1)[0][1:]: _yaml.safe_load(a.split(":=", 1)[1])
             for a in argv if a.startswith("_") and not a.startswith("__")}
    assert parts == {"localizer": {"initial_pose_x": 2.0, "seed": 1},
                     "navigator": {"regions": "/m/home.regions.yaml"},
                     "executor": {"robots": ["R1", "R2"], "region": "Yard"}}
    assert robot.ready.node == "/R1/robot"
    assert robot.ready.publishes == ("/R1/amcl_pose", "/R1/props", "/R1/status")
    assert robot.ready.subscribes == ("/hw/scan", "/R1/navigate/goal")
    assert robot.spec.stage == "navigator"       # stopped first: its last word is a zero command


def test_two_processes_per_robot_keep_the_localizer_apart():
    """--processes-per-robot 2: the navigator and executor in one process in the
    navigator's place, the localizer as planned; 3 changes nothing."""
    from mrs_mission import plan as mplan
    from mrs_mission.procs import ProcessSpec

    def planned(stage):
        return mplan.PlannedProcess(ProcessSpec(f"R1_{stage}", (
            "rosrun", "mrs_executor", stage, "__ns:=/R1", f"__name:={stage}", f"_{stage}_x:=1"),
            stage, "R1", f"/R1/{stage}"), mplan.ReadyCheck(f"/R1/{stage}", (f"/R1/{stage}_out",), ()))
    bridge = mplan.PlannedProcess(ProcessSpec("sim_bridge", ("rosrun", "x", "y"), "bridge"))
    nodes = [bridge, planned("localizer"), planned("navigator"), planned("executor")]
    out = mplan.processes_per_robot(nodes, 2)
    assert [p.spec.name for p in out] == ["sim_bridge", "R1_localizer", "R1_robot"]
    assert out[1] is nodes[1]
    robot = out[2]
    assert [a for a in robot.spec.argv if a.startswith("_") and not a.startswith("__")] == [
        '_navigator:={"navigator_x":1}', '_executor:={"executor_x":1}']
    assert robot.ready.publishes == ("/R1/navigator_out", "/R1/executor_out")
    assert mplan.processes_per_robot(nodes, 3) == nodes
    assert [p.spec.name for p in mplan.processes_per_robot(nodes, 1)] == ["sim_bridge", "R1_robot"]
    with pytest.raises(ValueError, match="processes per robot: 4; choose from 1, 2, 3"):
        mplan.processes_per_robot(nodes, 4)


def test_one_process_per_robot_refuses_two_remappings_of_one_name():
    from mrs_mission import plan as mplan
    from mrs_mission.procs import ProcessSpec
    a = mplan.PlannedProcess(ProcessSpec("R1_localizer", (
        "rosrun", "p", "localizer", "scan:=/a"), "localizer", "R1"))
    b = mplan.PlannedProcess(ProcessSpec("R1_navigator", (
        "rosrun", "p", "navigator", "scan:=/b"), "navigator", "R1"))
    with pytest.raises(ValueError, match="scan is remapped to /a and to /b"):
        mplan.one_process_per_robot([a, b])
