"""Node `mission_viz`: a mission's markers for rviz
(`rosrun mrs_mission mission_viz _regions:=maps/home.regions.yaml _robots:='[R1, R2]'`).

The markers are built by `mrs_mission.viz.markers.MissionScene` (ROS-free); this node
converts messages to its types and its markers to visualization_msgs.

Subscribes (relative names; the node runs in the root namespace of a mission):
  R/status (mrs_msgs/ExecutorStatus)  per robot of ~robots: state, phase, target region,
                                      what it waits for, its error
  R/props (mrs_msgs/Propositions)     per robot: the actions that are on
  sim/events (mrs_msgs/SimEvent)      the scenario's events
Publishes:
  mission/markers (visualization_msgs/MarkerArray, latched)  every marker (regions, robot
      texts in frame R/base_link, events) at ~rate and after each change
Params:
  ~regions (str, required)  the regions file
  ~robots (list of str, [])  the robots whose executors are shown
  ~rate (float, 1.0 Hz)      steady re-publishing
  ~event_lifetime (float, 20.0 s of simulated time)
A message with another robot's name, names and values of different lengths, or an event
at a non-finite position is ignored with a warning that counts them (at most every 5 s).
"""

from __future__ import annotations

import collections
import threading
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import rospy
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker as MarkerMsg
from visualization_msgs.msg import MarkerArray

from mrs_msgs.msg import ExecutorStatus, Propositions, SimEvent
from mrs_synthesis.errors import FileError, MrsError
from mrs_synthesis.maps.regions import load_regions
from mrs_synthesis.node_edge import (
    error_line,
    param,
    param_names,
    parameter_warnings,
    read_params,
    route_to_rosout,
)

from .viz import markers as mk

KINDS = {mk.LINE_STRIP: MarkerMsg.LINE_STRIP, mk.SPHERE: MarkerMsg.SPHERE,
         mk.TEXT: MarkerMsg.TEXT_VIEW_FACING, mk.TRIANGLE_LIST: MarkerMsg.TRIANGLE_LIST}


NODE = "mission_viz"


@dataclass(frozen=True)
class Config:
    regions: str = param("", required="the regions file")
    robots: tuple[str, ...] = param((), kind="a list of robot names")
    rate: float = param(1.0, above=0)                  # [Hz]
    event_lifetime: float = param(20.0, above=0)       # [s] of simulated time


def read_config(given: Mapping[str, Any]) -> Config:
    """The node's ~params (`given`: its private parameters), checked; ParamError naming
    the first bad one."""
    return read_params(Config, given, NODE)


def to_msg(marker, stamp):
    msg = MarkerMsg()
    msg.header.frame_id = marker.frame
    msg.header.stamp = stamp
    msg.ns = marker.ns
    msg.id = marker.id
    if marker.action == mk.DELETE:
        msg.action = MarkerMsg.DELETE
        return msg
    msg.type = KINDS[marker.kind]
    msg.action = MarkerMsg.ADD
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = marker.position
    msg.pose.orientation.w = 1.0
    msg.scale.x, msg.scale.y, msg.scale.z = marker.scale
    msg.color = ColorRGBA(*marker.color)
    msg.points = [Point(*p) for p in marker.points]
    msg.text = marker.text
    msg.frame_locked = marker.frame != mk.MAP_FRAME
    return msg


class Rejections:
    """Counts rejected messages per topic and warns at most every 5 s of wall time."""

    def __init__(self):
        self.counts = collections.Counter()

    def reject(self, topic, problem):
        self.counts[topic] += 1
        rospy.logwarn_throttle(5.0, f"mission_viz: {topic} rejected ({self.counts[topic]} so "
                                    f"far): {problem}")


class MissionViz:
    def __init__(self, config, scene):
        self.config = config
        self.scene = scene
        self.lock = threading.Lock()
        self.rejections = Rejections()
        self.dirty = threading.Event()
        self.pub = rospy.Publisher("mission/markers", MarkerArray, queue_size=2, latch=True)
        for robot in config.robots:
            rospy.Subscriber(f"{robot}/status", ExecutorStatus, self.on_status, robot)
            rospy.Subscriber(f"{robot}/props", Propositions, self.on_props, robot)
        rospy.Subscriber("sim/events", SimEvent, self.on_event)

    def on_status(self, msg, robot):
        problem = mk.status_problem(robot, msg.robot)
        if problem:
            self.rejections.reject(f"{robot}/status", problem)
            return
        status = mk.RobotStatus(msg.phase, msg.state, msg.region, msg.target_region,
                                tuple(msg.waiting_for), msg.error)
        with self.lock:
            self.scene.set_status(robot, status)
        self.dirty.set()

    def on_props(self, msg, robot):
        problem = mk.props_problem(robot, msg.robot, msg.names, msg.values)
        if problem:
            self.rejections.reject(f"{robot}/props", problem)
            return
        with self.lock:
            self.scene.set_props(robot, list(msg.names), list(msg.values))
        self.dirty.set()

    def on_event(self, msg):
        pos = (msg.position.x, msg.position.y)
        problem = mk.event_problem(pos)
        if problem:
            self.rejections.reject("sim/events", problem)
            return
        event = mk.Event(msg.header.stamp.to_sec(), msg.kind, msg.object, msg.object_type,
                         msg.robot, msg.region, pos)
        with self.lock:
            self.scene.add_event(event)
        self.dirty.set()

    def publish(self):
        now = rospy.Time.now()
        with self.lock:
            markers = self.scene.markers(now.to_sec())
        self.pub.publish(MarkerArray(markers=[to_msg(m, now) for m in markers]))

    def spin(self):
        period = 1.0 / self.config.rate
        last = None
        while not rospy.is_shutdown():
            self.dirty.wait(0.1)
            now = rospy.get_time()
            if self.dirty.is_set() or last is None or now - last >= period or now < last:
                self.dirty.clear()
                self.publish()
                last = now


def main() -> None:
    rospy.init_node(NODE)
    route_to_rosout(rospy, "mrs_mission")
    given = rospy.get_param("~", {})
    for line in parameter_warnings(NODE, given, param_names(Config)):
        rospy.logwarn(line)
    try:
        config = read_config(given)
        regions = load_regions(config.regions)
        try:
            scene = mk.MissionScene([(r.name, r.polygon) for r in regions.regions],
                                    config.robots, config.event_lifetime)
        except ValueError as exc:      # a polygon the markers cannot triangulate
            raise FileError(config.regions, f"cannot draw its regions: {exc}") from None
    except MrsError as exc:
        rospy.logfatal(error_line(NODE, exc))
        raise SystemExit(2) from None
    MissionViz(config, scene).spin()
