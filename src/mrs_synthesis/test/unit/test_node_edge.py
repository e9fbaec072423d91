"""The ROS edge every node shares (mrs_synthesis.node_edge), without ROS: the `~param`
reader, its errors, and the rosout handler's levels."""

import importlib
import logging
import sys
from dataclasses import FrozenInstanceError, dataclass

import pytest

from mrs_synthesis.errors import MrsError
from mrs_synthesis.node_edge import (
    ParamError,
    RosoutHandler,
    bug_text,
    drop_rospy_clock,
    error_line,
    param,
    param_names,
    read_params,
    rosout_function,
    route_to_rosout,
    run_node,
)


@dataclass(frozen=True)
class Config:
    path: str = param("", required="the input file")
    mode: str = param("halt", choices=("halt", "wait"))
    rate: float = param(2.0, above=0)
    retries: int = param(1, at_least=0, at_most=5)
    verbose: bool = False
    names: tuple[str, ...] = ()
    frame: str = ""


def test_defaults_given_values_and_computed_defaults():
    got = read_params(Config, {"path": "a.json"}, "node", defaults={"frame": "R1/base_link"})
    assert got == Config("a.json", "halt", 2.0, 1, False, (), "R1/base_link"), got
    got = read_params(Config, {"path": "a", "mode": "wait", "rate": 5, "retries": 3.0,
                               "verbose": "true", "names": ["R1", "R2"], "frame": "f"}, "node")
    assert got == Config("a", "wait", 5.0, 3, True, ("R1", "R2"), "f"), got
    assert type(got.rate) is float and type(got.retries) is int
    assert read_params(Config, {"path": "a", "names": "R1", "rate": "0.5"}, "n").names == ("R1",)
    with pytest.raises(FrozenInstanceError):
        got.rate = 1.0


@pytest.mark.parametrize("given, message", [
    ({}, "node: ~path: required: the input file"),
    ({"path": ""}, "node: ~path: required: the input file"),
    ({"path": 3}, "node: ~path: must be a string, got 3"),
    ({"path": "a", "mode": "stop"}, "node: ~mode: must be one of halt, wait, got 'stop'"),
    ({"path": "a", "rate": 0}, "node: ~rate: must be > 0, got 0"),
    ({"path": "a", "rate": "fast"}, "node: ~rate: must be a number, got 'fast'"),
    ({"path": "a", "rate": "1_0"}, "node: ~rate: must be a number, got '1_0'"),
    ({"path": "a", "rate": float("inf")}, "node: ~rate: must be a number, got inf"),
    ({"path": "a", "rate": True}, "node: ~rate: must be a number, got True"),
    ({"path": "a", "retries": -1}, "node: ~retries: must be >= 0, got -1"),
    ({"path": "a", "retries": 9}, "node: ~retries: must be <= 5, got 9"),
    ({"path": "a", "retries": 1.5}, "node: ~retries: must be an integer, got 1.5"),
    ({"path": "a", "verbose": "yes"}, "node: ~verbose: must be true or false, got 'yes'"),
    ({"path": "a", "names": [1]}, "node: ~names: must be a list of names, got [1]"),
])
def test_a_bad_value_is_one_line_naming_the_parameter_the_value_and_what_is_expected(given, message):
    with pytest.raises(ParamError) as err:
        read_params(Config, given, "node")
    assert str(err.value) == message, str(err.value)
    assert isinstance(err.value, MrsError) and "\n" not in str(err.value)


@dataclass(frozen=True)
class Checked:
    low: int = 1
    high: int = 10

    def check(self):
        if self.low > self.high:
            raise ValueError(f"need low <= high, got {self.low} and {self.high}")
        return self


def test_a_check_of_the_whole_config_names_the_parameter_it_mentions_first():
    with pytest.raises(ParamError) as err:
        read_params(Checked, {"p_low": 5, "p_high": 2}, "node", prefix="p_")
    assert str(err.value) == "node: ~p_low: need low <= high, got 5 and 2", str(err.value)
    assert err.value.name == "p_low"
    assert param_names(Checked, "p_") == {"p_low", "p_high"}
    assert param_names(Config, skip=("frame",)) == {"path", "mode", "rate", "retries",
                                                     "verbose", "names"}


def test_error_line_names_the_node_once():
    assert error_line("nav", ParamError("x", "must be > 0, got 0", "nav")) == \
        "nav: ~x: must be > 0, got 0"
    assert error_line("nav", MrsError("m.yaml: error: no such file")) == \
        "nav: m.yaml: error: no such file"


class FakeRospy:
    def __init__(self):
        self.lines = []

    def __getattr__(self, name):
        if not name.startswith("log"):
            raise AttributeError(name)
        return lambda text: self.lines.append((name, text))


def test_each_logging_level_goes_to_its_rosout_function():
    assert [rosout_function(level) for level in (5, logging.DEBUG, logging.INFO, logging.WARNING,
                                                 logging.ERROR, logging.CRITICAL)] == \
        ["logdebug", "logdebug", "loginfo", "logwarn", "logerr", "logfatal"]
    ros = FakeRospy()
    (logger,) = route_to_rosout(ros, "test_node_edge.core", level=logging.DEBUG)
    route_to_rosout(ros, "test_node_edge.core", level=logging.DEBUG)   # once only
    logger.debug("d %d", 1)
    logger.info("i")
    logger.warning("w")
    logger.error("e")
    logger.critical("c")
    assert ros.lines == [("logdebug", "d 1"), ("loginfo", "i"), ("logwarn", "w"),
                         ("logerr", "e"), ("logfatal", "c")], ros.lines
    assert sum(isinstance(h, RosoutHandler) for h in logger.handlers) == 1
    assert not logger.propagate


class FakeNode(FakeRospy):
    """rospy as `run_node` uses it: init_node, get_param("~"), spin, the log functions."""

    def __init__(self, params):
        super().__init__()
        self.params = params
        self.calls = []

    def init_node(self, name):
        self.calls.append(("init_node", name))

    def get_param(self, name, default):
        assert name == "~"
        return self.params

    def spin(self):
        self.calls.append(("spin",))


def test_run_node_builds_from_the_private_parameters_then_spins():
    ros, built = FakeNode({"rate": 3.0}), []
    run_node(ros, "nav", "test_node_edge.run", built.append)
    assert built == [{"rate": 3.0}] and ros.calls == [("init_node", "nav"), ("spin",)]


def test_run_node_exits_2_with_one_line_on_a_fatal_error_and_lets_a_bug_through():
    ros = FakeNode({"rate": -1})

    def bad(given):
        read_params(Config, {"path": "p", **given}, "nav")

    with pytest.raises(SystemExit) as info:
        run_node(ros, "nav", "test_node_edge.run", bad)
    assert info.value.code == 2 and ros.calls == [("init_node", "nav")]
    assert ros.lines == [("logfatal", "nav: ~rate: must be > 0, got -1")], ros.lines

    def bug(given):
        raise KeyError("x")

    with pytest.raises(KeyError):          # not the project's error: the node's boundary
        run_node(FakeNode({}), "nav", "test_node_edge.run", bug, fatal=(ParamError,))


def test_a_record_with_an_exception_carries_its_traceback_and_so_does_bug_text():
    ros = FakeRospy()
    (logger,) = route_to_rosout(ros, "test_node_edge.trace")
    try:
        {}["missing"]
    except KeyError as exc:
        logger.exception("failed")
        text = bug_text("executor R1", exc)
    ((level, logged),) = ros.lines
    assert level == "logerr" and "Traceback" in logged and "KeyError: 'missing'" in logged
    first, rest = text.split("\n", 1)
    assert first == "executor R1: internal error: KeyError: 'missing'", first
    assert rest.startswith("Traceback (most recent call last):") and "{}[\"missing\"]" in rest


def test_the_module_needs_no_ros(monkeypatch):
    monkeypatch.setitem(sys.modules, "rospy", None)
    monkeypatch.delitem(sys.modules, "mrs_synthesis.node_edge")
    module = importlib.import_module("mrs_synthesis.node_edge")
    assert module.read_params(Config, {"path": "p"}, "n").path == "p"


def test_a_library_not_built_is_one_clear_error():
    from mrs_synthesis.node_edge import load_library
    with pytest.raises(FileNotFoundError, match=r"^libmrs_nothing\.so is not on "
                                                r"LD_LIBRARY_PATH: build the workspace"):
        load_library("libmrs_nothing.so")
    libc = load_library("libc.so.6", lambda lib: setattr(lib, "declared", True))
    assert libc.declared and load_library("libc.so.6") is libc     # loaded once


def test_rospys_clock_subscription_is_dropped_once():
    """The bridge, the runner and a node on odometry time end rospy's own /clock
    subscription (rospy keeps it in `rospy.impl.simtime._clock_sub`)."""
    from types import SimpleNamespace
    dropped = []
    sub = SimpleNamespace(unregister=lambda: dropped.append(True))
    ros = SimpleNamespace(impl=SimpleNamespace(simtime=SimpleNamespace(_clock_sub=sub)))
    assert drop_rospy_clock(ros) is True
    assert dropped == [True] and ros.impl.simtime._clock_sub is None
    assert drop_rospy_clock(ros) is False                   # none left: nothing to do
    assert drop_rospy_clock(SimpleNamespace(impl=SimpleNamespace(simtime=SimpleNamespace()))) \
        is False                                            # before init_node
    assert dropped == [True]
