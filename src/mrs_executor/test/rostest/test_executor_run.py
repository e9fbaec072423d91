#!/usr/bin/env python3
"""rostest: an executor's run, checked against the expected run written in the .test file.

Params (of this test node):
  ~robot                 the robot whose executor is watched
  ~expected_props        [[state, region, {action: bool}], ...]: /R/props, consecutive
                         duplicates dropped, from the first message on (unchecked if absent)
  ~expected_goals        [region, ...]: the /R/navigate goals, in order
  ~expect_status         [{field: value}, ...]: status messages that must appear, in order
                         (error/trigger match as substrings)
  ~final_status          {field: value} the last status must match
  ~forbid_phases         [phase, ...]: no status message may have one of these phases
  ~expect_stop (bool)    the executor must have stopped the robot: a cancel on
                         /R/navigate/cancel (it has no cmd_vel publisher)
  ~spec_dir              where the paths of assumption locations are resolved; the line at
                         each reported path:line:col must begin there with the assumption
  ~cleanup               a directory to remove afterwards (synthesized automata)
  ~timeout (30) [s], ~settle (1.5) [s]: wait for the expected props, then for stray ones
"""

import os
import shutil
import sys
import unittest

import rospy
import rostest
from executor_recorder import Recorder, status_matches


def subsequence(statuses, wants):
    """Index of the first want not found in order (len(wants) when all are)."""
    i = 0
    for msg in statuses:
        if i < len(wants) and status_matches(msg, wants[i]):
            i += 1
    return i


class TestExecutorRun(unittest.TestCase):
    def test_run(self):
        robot = rospy.get_param("~robot")
        expected = rospy.get_param("~expected_props", None)
        if expected is not None:
            expected = [(s, r, dict(a)) for s, r, a in expected]
        goals = rospy.get_param("~expected_goals", None)
        wants = rospy.get_param("~expect_status", [])
        final = rospy.get_param("~final_status", {})
        rec = Recorder(robot)
        cleanup = rospy.get_param("~cleanup", "")
        if cleanup:
            self.addCleanup(shutil.rmtree, cleanup, True)
        done = rec.wait_until(lambda r: len(r.props) >= len(expected or ())
                              and subsequence(r.statuses, wants) == len(wants),
                              rospy.get_param("~timeout", 30.0))
        rospy.sleep(rospy.get_param("~settle", 1.5))
        with rec.lock:
            props, statuses, nav, stops = list(rec.props), list(rec.statuses), list(rec.goals), rec.stops
        if expected is not None:
            self.assertEqual(props, expected)
        self.assertTrue(done, "timed out")
        if goals is not None:
            self.assertEqual(nav, goals)
        found = subsequence(statuses, wants)
        self.assertEqual(found, len(wants), f"status {wants[found] if found < len(wants) else ''} "
                         f"not seen; statuses: {[self.brief(m) for m in statuses]}")
        if final:
            self.assertTrue(status_matches(statuses[-1], final), self.brief(statuses[-1]))
        forbidden = rospy.get_param("~forbid_phases", [])
        self.assertEqual([self.brief(m) for m in statuses if m.phase in forbidden], [])
        if rospy.get_param("~expect_stop", False):
            self.assertGreater(stops, 0)
        self.check_locations(statuses)

    def check_locations(self, statuses):
        spec_dir = rospy.get_param("~spec_dir", "")
        for msg in statuses:
            if not msg.assumption_location:
                continue
            path, line, col = msg.assumption_location.rsplit(":", 2)
            with open(os.path.join(spec_dir, path), encoding="utf-8") as f:
                text = f.read().splitlines()[int(line) - 1]
            self.assertTrue(text[int(col) - 1:].startswith(msg.assumption),
                            (msg.assumption_location, text, msg.assumption))

    @staticmethod
    def brief(m):
        return (m.phase, m.state, m.trigger, m.error, m.assumption_location, list(m.waiting_for))


if __name__ == "__main__":
    rospy.init_node("test_executor_run")
    rostest.rosrun("mrs_executor", "executor_run", TestExecutorRun, sys.argv)
