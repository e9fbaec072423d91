#!/usr/bin/env python3
"""rostest: a robot reacts to its sensor while it moves, and keeps its region guarantees
on ground truth at every instant (fast/slow semantics).

Runs `run_mission specs/patrol.mrs --scenario specs/patrol.scenario.yaml --duration 100`
(fast/slow semantics: the default), then reads the bag: each time the intruder sensor
changes while the guard is navigating, its executor reads the change and publishes the
same-step alarm within one executor tick (1 / ~rate = 0.5 s of simulated time); the report
is never on outside the reception on ground truth (an independent reading of the raw bag
and the report's continuous check agree), and the report finds no guarantee violated.
"""

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

import rospy
import rostest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
sys.path.insert(0, os.path.join(HERE, ".."))
import independent  # noqa: E402  (test/independent.py)
from missionrun import run_mission  # noqa: E402  (test/missionrun.py)

SPEC = os.path.join(ROOT, "specs", "patrol.mrs")
SCENARIO = os.path.join(ROOT, "specs", "patrol.scenario.yaml")
REGIONS = os.path.join(ROOT, "maps", "office.regions.yaml")
TICK = 0.5          # [s] the executors' ~rate is 2 Hz (mrs_mission.plan.MissionConfig)
WALL_LIMIT = 150.0  # [s] for the runner; the rostest time-limit is 180 s
HAVE_SOLVER = importlib.util.find_spec("mrs_synthesis.solver") is not None


@unittest.skipUnless(HAVE_SOLVER, "run_mission synthesizes: needs mrs_synthesis.solver")
class TestMissionPatrol(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="mission_patrol_")
        cls.bag = os.path.join(cls.dir, "patrol.bag")
        cmd = ["rosrun", "mrs_mission", "run_mission", SPEC, "--scenario", SCENARIO,
               "--duration", "100", "--out", cls.dir, "--bag", cls.bag,
               "--wall-timeout", str(WALL_LIMIT - 20)]
        cls.result = run_mission(cmd, WALL_LIMIT, ROOT)
        print(cls.result.stdout[-4000:], file=sys.stderr)
        print(cls.result.stderr[-2000:], file=sys.stderr)

    def setUp(self):
        self.assertTrue(os.path.exists(self.bag), f"no bag at {self.bag}")

    def test_0_the_mission_ran_under_fastslow(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr[-2000:])
        self.assertIn("fastslow semantics", self.result.stdout)

    def test_1_a_sensor_change_while_moving_is_answered_within_a_tick(self):
        changes = independent.sensor_changes(self.bag, "Guard", "Intruder")
        self.assertEqual([round(t) for t, _ in changes], [12, 32, 70, 90])
        moving = [(t, v) for t, v in changes if independent.moving_at(self.bag, "Guard", t)]
        self.assertTrue(moving, "no intruder change while the guard was moving")
        for t, v in moving:
            alarm = independent.first_published(self.bag, "Guard", "Alarm", v, t)
            self.assertIsNotNone(alarm, (t, v))
            print(f"Intruder={v} at {t:.2f} s while moving: Alarm={v} published after "
                  f"{alarm - t:.3f} s", file=sys.stderr)
            self.assertLessEqual(alarm - t, TICK, (t, v, alarm))

    def test_2_the_report_is_never_on_outside_the_reception(self):
        self.assertEqual(independent.outside(self.bag, REGIONS, "Guard", "Report", "Reception"), [])

    def test_3_the_report_finds_no_violation_on_ground_truth(self):
        out = os.path.join(self.dir, "report")
        p = subprocess.run(["rosrun", "mrs_mission", "mission_report", self.bag, "-o", out],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "report.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["semantics"], "fastslow")
        self.assertEqual(summary["violated_guarantees"], [])
        totals = summary["continuous"]["totals"]
        self.assertEqual((totals["guarantee_violations"], totals["unread"]), (0, 0), totals)
        checks = {f["text"]: f for f in summary["continuous"]["robots"]["Guard"]}
        self.assertEqual(checks["G(Report -> Reception)"]["verdict"], "held")
        self.assertGreater(checks["G(Report -> Reception)"]["checked"], 10)
        self.assertEqual(checks["G(X Alarm <-> X Intruder)"]["verdict"], "held")


if __name__ == "__main__":
    rospy.init_node("test_mission_patrol", anonymous=True)
    rostest.rosrun("mrs_mission", "mission_patrol", TestMissionPatrol, sys.argv)
