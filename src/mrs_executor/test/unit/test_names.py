"""Graph names of the executor: the robot of a namespace and the sibling robots' topics."""

import pytest

from mrs_executor.names import robot_of_namespace, sibling_topic


@pytest.mark.parametrize("namespace, want", [
    ("/R1/", "R1"), ("/R1", "R1"), ("/team/R1/", "R1"), ("/", ""), ("", "")])
def test_robot_of_namespace(namespace, want):
    assert robot_of_namespace(namespace) == want, robot_of_namespace(namespace)


@pytest.mark.parametrize("namespace, want", [
    ("/R1/", "/R2/props"), ("/R1", "/R2/props"), ("/team/R1/", "/team/R2/props"),
    ("/a/b/R1/", "/a/b/R2/props"), ("/", "/R2/props"), ("", "/R2/props")])
def test_sibling_topic(namespace, want):
    got = sibling_topic(namespace, "R2", "props")
    assert got == want, got
