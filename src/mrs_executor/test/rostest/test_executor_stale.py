#!/usr/bin/env python3
"""rostest: inputs gone stale stop a navigation under way; fresh ones resume it.

The test is R1's sensor: it publishes at 5 Hz, sends Waste (R1 drives to the Yard, a 3 s
trip), falls silent for 2 s (past ~stale_timeout 1 s: R1 must cancel and wait, naming the
inputs), then publishes again (R1 must send the goal again and arrive in state 1).
"""

import sys
import unittest

import rospy
import rostest
from executor_recorder import Recorder, status_matches

from mrs_msgs.msg import Propositions


class TestStale(unittest.TestCase):
    def publish_for(self, pub, seconds, waste):
        end = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            pub.publish(Propositions(robot="R1", names=["Waste", "Thief"], values=[waste, False],
                                     state=-1))
            rospy.sleep(0.2)

    def test_stale_inputs_interrupt_navigation(self):
        pub = rospy.Publisher("/R1/sensors", Propositions, queue_size=10)
        rec = Recorder("R1")
        self.publish_for(pub, 1.0, False)
        self.publish_for(pub, 1.0, True)                 # navigating to the Yard now
        with rec.lock:
            self.assertEqual(rec.statuses[-1].phase, 1, rec.statuses[-1])
            stops = rec.stops
        want = {"phase": 3, "state": 0, "waiting_for": ["Waste", "Thief"]}
        self.assertTrue(rec.wait_until(lambda r: status_matches(r.statuses[-1], want), 5.0))
        self.assertGreater(rec.stops, stops)
        rospy.sleep(0.5)
        self.publish_for(pub, 5.0, True)
        with rec.lock:
            props, goals, last = list(rec.props), list(rec.goals), rec.statuses[-1]
        self.assertEqual(props, [(-1, "Gate", {"Pick": False}), (0, "Gate", {"Pick": False}),
                                 (1, "Yard", {"Pick": True})])
        self.assertEqual(goals, ["Yard", "Yard"])
        self.assertTrue(status_matches(last, {"phase": 0, "state": 1, "error": ""}), last)


if __name__ == "__main__":
    rospy.init_node("test_executor_stale")
    rostest.rosrun("mrs_executor", "executor_stale", TestStale, sys.argv)
