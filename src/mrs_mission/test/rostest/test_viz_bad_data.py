#!/usr/bin/env python3
"""rostest: mission_viz meets bad data. A /R1/props that claims robot R2, one with 2 names
and 1 value, a /R2/status of robot R9 and a /sim/events at a NaN position are rejected
with warnings on /rosout that count them; the node stays up, keeps publishing, and the
good messages that follow show in its markers."""

import math
import sys
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log
from visualization_msgs.msg import MarkerArray

from mrs_msgs.msg import ExecutorStatus, Propositions, SimEvent


class TestVizBadData(unittest.TestCase):
    def setUp(self):
        self.markers, self.warnings = None, []
        rospy.Subscriber("/mission/markers", MarkerArray, self.on_markers)
        rospy.Subscriber("/rosout", Log, self.on_log)
        self.props = rospy.Publisher("/R1/props", Propositions, queue_size=10)
        self.status = rospy.Publisher("/R2/status", ExecutorStatus, queue_size=10)
        self.events = rospy.Publisher("/sim/events", SimEvent, queue_size=10)
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and not (
                self.markers and self.props.get_num_connections()
                and self.status.get_num_connections() and self.events.get_num_connections()):
            time.sleep(0.1)
        self.assertIsNotNone(self.markers, "mission_viz published nothing")

    def on_markers(self, msg):
        self.markers = msg

    def on_log(self, msg):
        if msg.name == "/mission_viz" and msg.level == Log.WARN:
            self.warnings.append(msg.msg)

    def text(self, ns, mid):
        for m in self.markers.markers:
            if (m.ns, m.id) == (ns, mid):
                return m.text
        return None

    def wait(self, cond, timeout=10.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if cond():
                return True
            time.sleep(0.1)
        return False

    def test_bad_messages_are_rejected_and_good_ones_shown(self):
        self.props.publish(Propositions(robot="R2", names=["Pick"], values=[True]))
        self.assertTrue(self.wait(lambda: any("R1/props rejected (1 so far): robot 'R2' on "
                                              "the topic of R1" in w for w in self.warnings)),
                        self.warnings)
        time.sleep(5.5)          # the warnings are throttled to one per 5 s
        self.props.publish(Propositions(robot="R1", names=["Pick", "Drop"], values=[True]))
        self.assertTrue(self.wait(lambda: any("R1/props rejected (2 so far): 2 names but 1 "
                                              "values" in w for w in self.warnings)),
                        self.warnings)
        time.sleep(5.5)
        self.status.publish(ExecutorStatus(robot="R9", phase=0, state=3))
        self.assertTrue(self.wait(lambda: any("R2/status rejected (1 so far): robot 'R9'"
                                              in w for w in self.warnings)), self.warnings)
        time.sleep(5.5)
        bad = SimEvent(kind="appeared", object="w1", object_type="waste")
        bad.position.x = math.nan
        self.events.publish(bad)
        self.assertTrue(self.wait(lambda: any("sim/events rejected (1 so far): position (nan,"
                                              in w for w in self.warnings)), self.warnings)
        # nothing of them shows
        self.assertEqual(self.text("robots", 0), "R1: no status yet")
        self.assertEqual(self.text("robots", 1), "R2: no status yet")
        self.assertFalse([m for m in self.markers.markers if m.ns == "events"])
        # the node is alive and shows the good messages that follow
        self.props.publish(Propositions(robot="R1", names=["Pick", "Drop"], values=[True, False]))
        self.status.publish(ExecutorStatus(robot="R2", phase=3, state=5, waiting_for=["Mail"]))
        good = SimEvent(kind="appeared", object="w1", object_type="waste", region="Yard")
        good.header.stamp = rospy.Time.now()
        good.position.x, good.position.y = 2.0, 3.0
        self.events.publish(good)
        self.assertTrue(self.wait(lambda: self.text("robots", 0) == "R1: no status yet\non: Pick"
                                  and self.text("robots", 1) == "R2: state 5, WAITING\nwaits "
                                  "for: Mail" and self.text("events", 1) == "w1 (waste) "
                                  "appeared in Yard"),
                        [m.text for m in self.markers.markers if m.ns != "regions"])


if __name__ == "__main__":
    rospy.init_node("test_viz_bad_data")
    rostest.rosrun("mrs_mission", "viz_bad_data", TestVizBadData, sys.argv)
