"""The executor node's edge without a ROS master: its ~params, and its error boundary (a
project error halts the robot with the message; any other exception is a bug, logged with
its traceback, the robot stopped and the bug on /R/status). rospy and actionlib are
replaced by fakes that record what the node logs, publishes and cancels."""

import os
import types

import pytest
import rospy

from mrs_executor import ros_executor, ros_scripted_props
from mrs_executor.automaton import load_automaton
from mrs_executor.scripted import ScriptError
from mrs_msgs.msg import ExecutorStatus, Propositions
from mrs_synthesis.errors import FileError, MrsError
from mrs_synthesis.node_edge import ParamError

YARD = os.path.join(os.path.dirname(__file__), "..", "data", "yard.automaton.json")


def test_the_executor_reads_its_parameters_with_their_defaults():
    config = ros_executor.read_config({"automaton": YARD, "rate": 4, "robots": ["R1", "R2"]},
                                      "R1")
    assert (config.robot, config.policy, config.rate, config.nav_retries) == ("R1", "halt", 4.0, 1)
    assert (config.robots, config.base_frame, config.keep_to_regions) == \
        (("R1", "R2"), "R1/base_link", True)
    config = ros_executor.read_config({"automaton": YARD, "robot": "R2", "base_frame": "b"}, "")
    assert (config.robot, config.base_frame) == ("R2", "b")


@pytest.mark.parametrize("given, robot, message", [
    ({}, "R1", "executor: ~automaton: required: the path of the robot's automaton file"),
    ({"automaton": YARD}, "", "executor: ~robot: required in the root namespace"),
    ({"automaton": YARD, "policy": "stop"}, "R1",
     "executor: ~policy: must be one of halt, wait, resync, got 'stop'"),
    ({"automaton": YARD, "rate": 0}, "R1", "executor: ~rate: must be > 0, got 0"),
    ({"automaton": YARD, "nav_retries": -1}, "R1", "executor: ~nav_retries: must be >= 0, got -1"),
    ({"automaton": YARD, "keep_to_regions": "maybe"}, "R1",
     "executor: ~keep_to_regions: must be true or false, got 'maybe'"),
    ({"automaton": YARD, "navigation": "teleport"}, "R1",
     "executor: ~navigation: must be one of navigate, move_base, got 'teleport'"),
])
def test_a_bad_executor_parameter_is_one_line_naming_it(given, robot, message):
    with pytest.raises(ParamError) as err:
        ros_executor.read_config(given, robot)
    assert str(err.value).startswith(message), str(err.value)


def test_scripted_props_reads_its_script_and_rejects_a_bad_rate():
    script = [{"t": 0.0, "values": {"Waste": False}}]
    config, steps = ros_scripted_props.read_config({"robot": "R1", "script": script})
    assert (config.topic, config.rate, len(steps)) == ("sensors", 2.0, 1)
    with pytest.raises(ParamError, match=r"^scripted_props: ~rate: must be a number, got 'x'$"):
        ros_scripted_props.read_config({"robot": "R1", "script": script, "rate": "x"})
    with pytest.raises(ScriptError) as err:
        ros_scripted_props.read_config({"robot": "R1", "script": [{"t": -1, "values": {}}]})
    assert isinstance(err.value, MrsError)


class FakePublisher:
    def __init__(self, name, *_args, **_kwargs):
        self.name = name
        self.sent = []

    def publish(self, msg):
        self.sent.append(msg)

    def get_num_connections(self):
        return 0


class FakeNavigation:
    def __init__(self, *_args):
        self.cancels = 0
        self.goals = []

    def cancel_all_goals(self):
        self.cancels += 1

    def send_goal(self, goal, done_cb=None):
        self.goals.append(goal)


class FakeRospy(types.SimpleNamespace):
    def __init__(self):
        super().__init__(logged=[], publishers={}, Time=types.SimpleNamespace(
            now=lambda: rospy.Time(0)))
        for level in ("logdebug", "loginfo", "logwarn", "logerr", "logfatal"):
            setattr(self, level, self._logger(level))

    def _logger(self, level):
        return lambda text, *args: self.logged.append((level, text % args if args else text))

    def Publisher(self, name, *args, **kwargs):
        self.publishers[name] = FakePublisher(name)
        return self.publishers[name]

    def get_time(self):
        return 1.0

    def resolve_name(self, name):
        return "/R1/" + name


@pytest.fixture
def node(monkeypatch):
    fake = FakeRospy()
    monkeypatch.setattr(ros_executor, "rospy", fake)
    monkeypatch.setattr(ros_executor.actionlib, "SimpleActionClient", FakeNavigation)
    config = ros_executor.read_config({"automaton": YARD, "region": "Yard"}, "R1")
    node = ros_executor.ExecutorNode(config, load_automaton(YARD, robot="R1"))
    node.fake = fake
    return node


def last_status(node):
    return node.fake.publishers["status"].sent[-1]


def test_a_bug_is_logged_with_its_traceback_stops_the_robot_and_is_on_the_status(node):
    def broken(now):
        return {}["no such key"]           # a programming error inside the core
    node.runtime.tick = broken
    node._on_tick(None)
    fatal = [text for level, text in node.fake.logged if level == "logfatal"]
    assert len(fatal) == 1, node.fake.logged
    first, trace = fatal[0].split("\n", 1)
    assert first == "executor R1: internal error: KeyError: 'no such key'", first
    assert trace.startswith("Traceback (most recent call last):") and "in broken" in trace, trace
    assert node.nav.cancels == 1                       # the robot is stopped
    status = last_status(node)
    assert status.phase == ExecutorStatus.HALTED
    assert "internal error: KeyError: 'no such key'" in status.error, status.error
    assert node.runtime.step(2.0, "input Waste=true") == []   # halted for good


def test_a_bug_in_a_callback_outside_the_runtime_stops_the_robot_too(node):
    def broken(*_args):
        raise TypeError("unsupported operand")
    node._message_values = broken
    node._on_sensors(Propositions(robot="R1", names=["Waste"], values=[True]))
    assert any(level == "logfatal" and "Traceback" in text and "TypeError" in text
               for level, text in node.fake.logged), node.fake.logged
    assert node.nav.cancels == 1
    assert last_status(node).phase == ExecutorStatus.HALTED


def test_a_project_error_halts_with_its_message_and_no_traceback(node):
    def bad(now):
        raise FileError("R1.regions.yaml", "no such file")
    node.runtime.tick = bad
    node._on_tick(None)
    assert ("logerr", "executor R1: R1.regions.yaml: error: no such file") in node.fake.logged
    assert not any(level == "logfatal" for level, _ in node.fake.logged)
    assert node.nav.cancels == 1
    status = last_status(node)
    assert status.phase == ExecutorStatus.HALTED and "internal" not in status.error
    assert "R1.regions.yaml: error: no such file" in status.error, status.error


def test_a_start_region_not_of_the_automaton_is_a_parameter_error(monkeypatch):
    monkeypatch.setattr(ros_executor, "rospy", FakeRospy())
    monkeypatch.setattr(ros_executor.actionlib, "SimpleActionClient", FakeNavigation)
    config = ros_executor.read_config({"automaton": YARD, "region": "Attic"}, "R1")
    with pytest.raises(ParamError) as err:
        ros_executor.ExecutorNode(config, load_automaton(YARD, robot="R1"))
    assert str(err.value) == "executor: ~region: start region 'Attic' is not one of Yard, Gate"
