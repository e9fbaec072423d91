#!/usr/bin/env python3
"""rostest: the valuations published by scripted_props arrive in order, as mrs_msgs."""

import sys
import unittest

import rospy
import rostest

from mrs_msgs.msg import Propositions


class TestScriptedProps(unittest.TestCase):
    def test_valuations_arrive_in_order(self):
        seen = []

        def callback(msg):
            value = dict(zip(msg.names, msg.values))
            if not seen or seen[-1][1] != value:
                seen.append((msg, value))

        rospy.Subscriber("/R1/sensors", Propositions, callback)
        deadline = rospy.Time.now() + rospy.Duration(20.0)
        while len(seen) < 3 and rospy.Time.now() < deadline and not rospy.is_shutdown():
            rospy.sleep(0.05)
        values = [v for _, v in seen]
        self.assertEqual(values, [
            {"Waste": False, "Thief": False},
            {"Waste": True, "Thief": False},
            {"Waste": False, "Thief": True},
        ])
        msgs = [m for m, _ in seen]
        self.assertTrue(all(m.robot == "R1" and m.state == -1 for m in msgs))
        stamps = [m.header.stamp.to_sec() for m in msgs]
        self.assertEqual(stamps, sorted(stamps))
        self.assertGreater(stamps[2] - stamps[0], 0.9)


if __name__ == "__main__":
    rospy.init_node("test_scripted_props")
    rostest.rosrun("mrs_executor", "scripted_props_roundtrip", TestScriptedProps, sys.argv)
