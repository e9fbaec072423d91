"""Robots that already exist (`run_mission --no-sim --robots FILE`, docs/missions.md "Robots
without the simulator"): the file's checks, and the nodes planned for it with every shared
name remapped onto the robot's. No roscore."""

import os
import subprocess
import sys

import pytest

from mrs_mission import plan
from mrs_mission import robots as mr
from mrs_sim_bridge.yaml_marks import YamlFileError

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data", "mission")

GOOD = """\
R1:
  topics: {scan: /hw/r1/laser, odom: /hw/r1/odom, cmd_vel: /hw/r1/vel, sensors: /hw/r1/s}
  frames: {map: world, odom: r1/odom, base: r1/base}
  initial_pose: [2.0, 2.0, 0.5]
  region: Yard
  actions: {Pick: {service: /hw/r1/pick/set, timeout: 3.0}}
  localizer_params: {laser_max_beams: 60}
R2:
  localization: own
  navigation: move_base
  topics: {move_base: /r2/move_base, amcl_pose: /r2/amcl_pose}
"""


def load(tmp_path, text, names=("R1", "R2")):
    path = tmp_path / "robots.yaml"
    path.write_text(text)
    return mr.load_robots(str(path), list(names))


def problem(tmp_path, text, names=("R1", "R2")):
    with pytest.raises(YamlFileError) as info:
        load(tmp_path, text, names)
    return str(info.value).replace(str(tmp_path / "robots.yaml"), "F")


def test_a_good_file_and_its_defaults(tmp_path):
    got = load(tmp_path, GOOD)
    r1, r2 = got["R1"], got["R2"]
    assert r1.topics["scan"] == "/hw/r1/laser" and r1.topics["amcl_pose"] == "/R1/amcl_pose"
    assert r1.frames == {"map": "world", "odom": "r1/odom", "base": "r1/base"}
    assert (r1.localization, r1.navigation, r1.initial_pose) == ("ours", "ours", (2.0, 2.0, 0.5))
    assert r1.actions == {"Pick": {"service": "/hw/r1/pick/set", "timeout": 3.0}}
    assert r2.frames == {"map": "map", "odom": "R2/odom", "base": "R2/base_link"}
    assert (r2.localization, r2.navigation, r2.initial_pose) == ("own", "move_base", None)


@pytest.mark.parametrize("text, expected", [
    ("R1: {topic: {}}\nR2: {localization: own}\n",
     "F:1:6: error: R1.topic: unknown key (did you mean 'topics'?); the keys of a robot:"),
    ("R1: {initial_pose: [0, 0, 0]}\nR2: {localization: own}\nR3: {}\n",
     "F:3:1: error: R3: no robot 'R3' in the specification"),
    ("R1: {initial_pose: [0, 0, 0]}\n",
     "F:1:1: error: no entry for robot R2 of the specification"),
    ("R1: {}\nR2: {localization: own}\n",
     "F:1:5: error: R1: our localizer (localization: ours, the default) needs initial_pose"),
    ("R1: {initial_pose: [0, 0]}\nR2: {localization: own}\n",
     "F:1:20: error: R1.initial_pose: must be [x, y, yaw] in metres and radians, got [0, 0]"),
    ("R1: {initial_pose: [0, 0, 0], navigation: movebase}\nR2: {localization: own}\n",
     "F:1:43: error: R1.navigation: must be one of ours, move_base, got 'movebase' (did you "
     "mean 'move_base'?)"),
    ("R1: {initial_pose: [0, 0, 0], topics: {scan: 'two words'}}\nR2: {localization: own}\n",
     "F:1:46: error: R1.topics.scan: must be a topic name (letters, digits, _ and /), got "
     "'two words'"),
    ("R1: {initial_pose: [0, 0, 0], radius: -1}\nR2: {localization: own}\n",
     "F:1:39: error: R1.radius: must be the robot's radius in metres, got -1"),
])
def test_each_problem_is_one_line_at_its_place(tmp_path, text, expected):
    got = problem(tmp_path, text)
    assert got.startswith(expected), got
    assert "\n" not in got


def config(tmp_path, existing, mobile=True, sensors=()):
    robots = tuple(plan.RobotPlan(n, existing[n].initial_pose or (0.0, 0.0, 0.0), "Yard",
                                  existing[n].radius,
                                  str(tmp_path / f"{n}.automaton.json"), mobile, sensors)
                   for n in existing)
    return plan.MissionConfig(scenario="", regions="/maps/home.regions.yaml", robots=robots,
                              bag=str(tmp_path / "mission.bag"))


def test_every_shared_name_is_remapped_onto_the_robots(tmp_path):
    existing = load(tmp_path, GOOD)
    nodes = mr.plan_nodes(config(tmp_path, existing, sensors=("Waste",)), existing)
    names = [p.spec.name for p in nodes]
    # R2 localizes and navigates itself: only its executor runs
    assert names == ["R1_localizer", "R1_navigator", "R1_executor", "R2_executor"]
    loc, nav, ex1, ex2 = (p.spec.argv for p in nodes)
    assert {"scan:=/hw/r1/laser", "odom:=/hw/r1/odom", "_global_frame_id:=world",
            "_odom_frame_id:=r1/odom", "_base_frame_id:=r1/base", "_initial_pose_a:=0.5",
            "_laser_max_beams:=60", "__ns:=/R1"} <= set(loc)
    assert not any(a.startswith("amcl_pose:=") for a in loc)     # its default name
    assert {"cmd_vel:=/hw/r1/vel", "scan:=/hw/r1/laser", "_base_frame_id:=r1/base"} <= set(nav)
    assert {"sensors:=/hw/r1/s", "_navigation:=navigate", "_global_frame:=world",
            "_base_frame:=r1/base",
            '_actions:={"Pick":{"service":"/hw/r1/pick/set","timeout":3.0}}'} <= set(ex1)
    assert {"_navigation:=move_base", "amcl_pose:=/r2/amcl_pose"} <= set(ex2)
    assert {f"move_base/{t}:=/r2/move_base/{t}" for t in mr.ACTION_TOPICS} <= set(ex2)
    assert nodes[2].ready.subscribes == ("/hw/r1/s",)
    assert nodes[0].ready.subscribes == ("/hw/r1/laser",)


def test_a_robot_that_does_not_move_gets_only_its_executor(tmp_path):
    existing = load(tmp_path, GOOD)
    nodes = mr.plan_nodes(config(tmp_path, existing, mobile=False), existing)
    assert [p.spec.name for p in nodes] == ["R1_executor", "R2_executor"]


def test_the_recorder_takes_the_robots_names_and_no_ground_truth(tmp_path):
    existing = load(tmp_path, GOOD)
    rec = mr.recorder(config(tmp_path, existing), existing)
    topics = rec.spec.argv[rec.spec.argv.index(str(tmp_path / "mission.bag")) + 1:]
    assert {"/R1/props", "/R1/status", "/hw/r1/s", "/hw/r1/odom", "/R1/amcl_pose",
            "/r2/amcl_pose", "/r2/move_base/goal", "/r2/move_base/result"} <= set(topics)
    assert not [t for t in topics if "ground_truth" in t or t == "/hw/r1/laser"]
    assert rec.ready.subscribes == ("/R1/props", "/R2/props")


def run_mission(*args, env=None):
    code = "import sys; from mrs_mission.ros_mission import main; sys.exit(main())"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          timeout=120, env=env)


@pytest.mark.parametrize("args, expected", [
    (["--no-sim"], "--no-sim needs --robots FILE"),
    (["--robots", "r.yaml"], "--robots FILE describes robots that already exist"),
    ([], "the following arguments are required: --scenario"),
    (["--no-sim", "--robots", "r.yaml", "--until-done", "--scenario", "s.yaml"],
     "--no-sim: --scenario, --until-done belong to a simulated mission"),
])
def test_options_that_do_not_go_with_no_sim(args, expected):
    p = run_mission(os.path.join(DATA, "gate_patrol.mrs"), *args)
    assert p.returncode == 2 and expected in p.stderr, p.stderr
    assert "Traceback" not in p.stderr


def test_no_sim_needs_the_robots_master():
    env = {k: v for k, v in os.environ.items() if k != "ROS_MASTER_URI"}
    p = run_mission(os.path.join(DATA, "gate_patrol.mrs"), "--no-sim", "--robots", "r.yaml",
                    env=env)
    assert p.returncode == 2 and "--master URI or ROS_MASTER_URI" in p.stderr, p.stderr


def test_a_bad_robots_file_stops_before_any_process(tmp_path):
    bad = tmp_path / "robots.yaml"
    bad.write_text("R1: {initial_pose: [2, 2, 0], frames: {base_link: x}}\n")
    p = run_mission(os.path.join(DATA, "gate_patrol.mrs"), "--no-sim", "--robots", str(bad),
                    "--master", "http://127.0.0.1:1/", "--out", str(tmp_path / "out"))
    assert p.returncode == 2, p.stderr
    assert p.stderr.strip().splitlines() == [
        f"{bad}:1:40: error: R1.frames.base_link: unknown key (did you mean 'base'?); its "
        "frames: map, odom, base"]
    assert not (tmp_path / "out").exists()


def test_roslaunch_arguments_are_dropped():
    from mrs_mission.ros_mission import without_ros_args
    assert without_ros_args(["a.mrs", "__name:=mission", "__log:=/x.log", "--no-sim"]) == [
        "a.mrs", "--no-sim"]


@pytest.mark.parametrize("flags", [("--one-process-per-robot",), ("--processes-per-robot", "1")])
def test_one_process_per_robot_needs_a_capped_clock(flags):
    p = run_mission(os.path.join(DATA, "gate_patrol.mrs"), "--scenario", "s.yaml",
                    "--real-time-factor", "0", *flags)
    assert p.returncode == 2 and "one process per robot needs a capped" in p.stderr, p.stderr
    assert "--processes-per-robot 2 keeps the localizer apart" in p.stderr, p.stderr


@pytest.mark.parametrize("flags, message", [
    (("--one-process-per-robot", "--processes-per-robot", "2"),
     "--one-process-per-robot and --processes-per-robot 2: choose one"),
    (("--processes-per-robot", "4"), "argument --processes-per-robot: invalid choice: 4"),
    (("--processes-per-robot", "1", "--real-time-factor", "2", "--localizer", "cpp"),
     "--processes-per-robot 1 and --localizer cpp: one process per robot is a Python process"),
    (("--localizer", "rust"), "argument --localizer: invalid choice: 'rust'")])
def test_processes_per_robot_refuses_what_does_not_fit(flags, message):
    p = run_mission(os.path.join(DATA, "gate_patrol.mrs"), "--scenario", "s.yaml", *flags)
    assert p.returncode == 2 and message in p.stderr, p.stderr
