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

from dataclasses import dataclass

import rospy

from mrs_msgs.msg import Propositions

from .scripted import ScriptError, ScriptPlayer, parse_script


@dataclass(frozen=True)
class Config:
    robot: str
    steps: tuple
    topic: str
    rate: float
    wait_for_subscribers: int


def read_config():
    robot = rospy.get_param("~robot", "")
    if not robot:
        raise ScriptError("~robot is required")
    steps = parse_script(rospy.get_param("~script", None))
    rate = float(rospy.get_param("~rate", 2.0))
    if rate <= 0:
        raise ScriptError(f"~rate must be positive, got {rate}")
    return Config(robot, tuple(steps), rospy.get_param("~topic", "sensors"), rate,
                  int(rospy.get_param("~wait_for_subscribers", 0)))


def to_msg(robot, values):
    msg = Propositions()
    msg.header.stamp = rospy.Time.now()
    msg.robot = robot
    msg.names = list(values)
    msg.values = [bool(v) for v in values.values()]
    msg.state = -1
    return msg


def main():
    rospy.init_node("scripted_props")
    try:
        config = read_config()
    except ScriptError as exc:
        rospy.logfatal("scripted_props: %s", exc)
        raise SystemExit(2) from None
    pub = rospy.Publisher(config.topic, Propositions, queue_size=10, latch=True)
    while pub.get_num_connections() < config.wait_for_subscribers and not rospy.is_shutdown():
        rospy.sleep(0.05)
    player = ScriptPlayer(config.steps)
    start = rospy.Time.now()
    last_pub = None
    rate = rospy.Rate(max(config.rate, 20.0))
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
