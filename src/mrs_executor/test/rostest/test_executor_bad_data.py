#!/usr/bin/env python3
"""rostest: bad data never crashes an executor; it reports on its status and stays stopped.

- R9 is started with R1's automaton: HALTED, the error names the file, zero velocity.
- R1 gets a malformed /R1/sensors message (2 names, 1 value) and one that claims robot R2:
  each is rejected and counted on its status, its inputs keep their last good values (no
  step: Waste=true in the impostor would have been one), and a good message clears it.
"""

import sys
import unittest

import rospy
import rostest
from executor_recorder import Recorder, status_matches

from mrs_msgs.msg import Propositions


def sensors(names, values):
    return Propositions(robot="R1", names=names, values=values, state=-1)


class TestBadData(unittest.TestCase):
    def test_wrong_automaton_halts_with_the_file_named(self):
        r9 = Recorder("R9", gate_sensors=False)
        # (no stop to wait for: an executor that never started sent no goal to cancel,
        # and it has no cmd_vel of its own)
        ok = r9.wait_until(lambda r: r.statuses, 20.0)
        self.assertTrue(ok, [s.error for s in r9.statuses])
        msg = r9.statuses[-1]
        self.assertEqual(msg.phase, 4)
        self.assertIn("yard.automaton.json: error: the automaton is for robot R1, not R9", msg.error)

    def test_malformed_messages_are_rejected_and_counted_and_the_robot_goes_on(self):
        pub = rospy.Publisher("/R1/sensors", Propositions, queue_size=10, latch=True)
        rec = Recorder("R1")   # also subscribes to /R1/sensors; nobody waits for it here
        pub.publish(sensors(["Waste", "Thief"], [False, False]))
        self.assertTrue(rec.wait_until(lambda r: r.statuses[-1].state == 0, 20.0))
        pub.publish(sensors(["Waste", "Thief"], [True]))
        want = {"phase": 0, "state": 0, "waiting_for": [],
                "error": "rejected 1 message(s) on /R1/sensors, the last: 2 names but 1 values"}
        self.assertTrue(rec.wait_until(lambda r: status_matches(r.statuses[-1], want), 20.0),
                        [(s.phase, s.error) for s in rec.statuses])
        impostor = sensors(["Waste", "Thief"], [True, False])
        impostor.robot = "R2"
        pub.publish(impostor)
        want = {"phase": 0, "state": 0, "waiting_for": [],
                "error": "rejected 2 message(s) on /R1/sensors, the last: robot 'R2' on the topic of R1"}
        self.assertTrue(rec.wait_until(lambda r: status_matches(r.statuses[-1], want), 20.0),
                        [(s.phase, s.error) for s in rec.statuses])
        self.assertEqual({s.to_state for s in rec.statuses if s.to_state >= 0} - {0}, set())
        pub.publish(sensors(["Waste", "Thief"], [False, False]))
        self.assertTrue(rec.wait_until(
            lambda r: status_matches(r.statuses[-1], {"phase": 0, "state": 0, "error": ""}), 20.0),
            [(s.phase, s.error) for s in rec.statuses])


if __name__ == "__main__":
    rospy.init_node("test_executor_bad_data")
    rostest.rosrun("mrs_executor", "executor_bad_data", TestBadData, sys.argv)
