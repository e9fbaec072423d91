"""Node `scripted_props`: publishes a script of proposition values as mrs_msgs/Propositions.

Topics:
  ~topic (default `sensors`, so `/R1/sensors` when started in namespace R1), latched,
  on every change and at ~rate.
Params:
  ~robot (str, required)            the robot the propositions belong to
  ~script (list, required)          [{t: seconds, values: {name: bool}}, ...]
  ~topic (str, default "sensors")
  ~rate (float, default 2.0) [Hz]   steady re-publishing rate
  ~wait_for_subscribers (int, 0)    start the script once this many subscribers are connected
Times are ROS time, so simulated time when /use_sim_time is set.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import rospy

from mrs_msgs.msg import Propositions
from mrs_synthesis.errors import MrsError
from mrs_synthesis.node_edge import (
    error_line,
    param,
    param_names,
    parameter_warnings,
    read_params,
    route_to_rosout,
)

from . import ros_clock
from .scripted import ScriptPlayer, Step, parse_script

NODE = "scripted_props"


@dataclass(frozen=True)
class Config:
    robot: str = param("", required="the robot the propositions belong to")
    script: Any = param(None, required="[{t: seconds, values: {name: bool}}, ...]")
    topic: str = "sensors"
    rate: float = param(2.0, above=0)                  # [Hz]
    wait_for_subscribers: int = param(0, at_least=0)


def read_config(given: Mapping[str, Any]) -> tuple[Config, list[Step]]:
    """The node's parameters from the private parameters `given`, and the script's steps
    (`ScriptError` for a malformed script)."""
    config = read_params(Config, given, NODE)
    return config, parse_script(config.script)


def to_msg(robot: str, values: Mapping[str, bool]) -> Propositions:
    msg = Propositions()
    msg.header.stamp = rospy.Time.now()
    msg.robot = robot
    msg.names = list(values)
    msg.values = [bool(v) for v in values.values()]
    msg.state = -1
    return msg


def main() -> None:
    rospy.init_node(NODE)
    route_to_rosout(rospy, "mrs_executor")
    given = rospy.get_param("~", {})
    for line in parameter_warnings(NODE, given, param_names(Config)):
        rospy.logwarn(line)
    try:
        config, steps = read_config(given)
    except MrsError as exc:
        rospy.logfatal(error_line(NODE, exc))
        raise SystemExit(2) from None
    pub = rospy.Publisher(config.topic, Propositions, queue_size=10, latch=True)
    while pub.get_num_connections() < config.wait_for_subscribers and not rospy.is_shutdown():
        rospy.sleep(0.05)
    player = ScriptPlayer(steps)
    start = rospy.Time.now()
    last_pub = None
    rate = ros_clock.Rate(max(config.rate, 20.0))
    while not rospy.is_shutdown():
        now = rospy.Time.now()
        values, changed = player.advance((now - start).to_sec())
        steady = last_pub is None or (now - last_pub).to_sec() >= 1.0 / config.rate
        if values and (changed or steady):
            pub.publish(to_msg(config.robot, values))
            last_pub = now
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break
