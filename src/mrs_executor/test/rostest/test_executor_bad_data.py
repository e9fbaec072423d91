#!/usr/bin/env python3
"""rostest: bad data never crashes an executor; it reports on its status and stays stopped.

- R9 is started with R1's automaton: HALTED, the error names the file, zero velocity.
- R1 gets a malformed /R1/sensors message (2 names, 1 value): its inputs become missing,
  it waits stopped with the problem on its status, and goes on after a good message.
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
        ok = r9.wait_until(lambda r: r.statuses and r.stops, 20.0)
        self.assertTrue(ok, [s.error for s in r9.statuses])
        msg = r9.statuses[-1]
        self.assertEqual(msg.phase, 4)
        self.assertIn("yard.automaton.json: error: the automaton is for robot R1, not R9", msg.error)

    def test_malformed_message_stops_and_good_one_resumes(self):
        pub = rospy.Publisher("/R1/sensors", Propositions, queue_size=10, latch=True)
        rec = Recorder("R1")   # also subscribes to /R1/sensors; nobody waits for it here
        pub.publish(sensors(["Waste", "Thief"], [False, False]))
        self.assertTrue(rec.wait_until(lambda r: r.statuses[-1].state == 0, 20.0))
        stops = rec.stops
        pub.publish(sensors(["Waste", "Thief"], [True]))
        want = {"phase": 3, "state": 0, "waiting_for": ["Waste", "Thief"],
                "error": "malformed message on /R1/sensors: 2 names but 1 values"}
        self.assertTrue(rec.wait_until(lambda r: status_matches(r.statuses[-1], want), 20.0),
                        [(s.phase, s.error) for s in rec.statuses])
        self.assertTrue(rec.wait_until(lambda r: r.stops > stops, 5.0))
        pub.publish(sensors(["Waste", "Thief"], [False, False]))
        self.assertTrue(rec.wait_until(
            lambda r: status_matches(r.statuses[-1], {"phase": 0, "state": 0, "error": ""}), 20.0),
            [(s.phase, s.error) for s in rec.statuses])


if __name__ == "__main__":
    rospy.init_node("test_executor_bad_data")
    rostest.rosrun("mrs_executor", "executor_bad_data", TestBadData, sys.argv)
