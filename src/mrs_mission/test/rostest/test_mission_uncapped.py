#!/usr/bin/env python3
"""rostest: the home-service mission uncapped, checked on its bag.

Runs `run_mission specs/home_service.mrs --scenario specs/home.scenario.yaml
--real-time-factor 0 --processes-per-robot 2 --localizer cpp --duration 100`. Uncapped,
the simulator runs ahead of any robot process that is late; the mission must still be
the mission (docs/missions.md, "Mission speed"):

- every executor chose its initial state within the first simulated second (the bridge
  paces time at real time until they have: `~startup_status`); before, time ran at 40x
  while the last nodes connected, and R1 started after the first waste had appeared;
- no robot halted: neither LOCALIZATION_LOST nor `inside` lost while commanded to stay,
  as when the navigator turned on poses as old as the localizer's last scan, and the
  localizer used one scan of three;
- the first waste item was picked up (at 20 s) and the first mail delivered (at 50-57 s).
"""

import os
import sys
import tempfile
import unittest

import rostest

from mrs_mission.ros_report import read_bag

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
sys.path.insert(0, os.path.join(HERE, ".."))
from missionrun import run_mission  # noqa: E402  (test/missionrun.py)

SPEC = os.path.join(ROOT, "specs", "home_service.mrs")
SCENARIO = os.path.join(ROOT, "specs", "home.scenario.yaml")
WALL_LIMIT = 200.0   # [s] for the runner; the rostest time-limit is 240 s


class TestMissionUncapped(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="mission_uncapped_")
        cls.bag_path = os.path.join(cls.dir, "mission.bag")
        cmd = ["rosrun", "mrs_mission", "run_mission", SPEC, "--scenario", SCENARIO,
               "--real-time-factor", "0", "--processes-per-robot", "2", "--localizer", "cpp",
               "--duration", "100", "--out", cls.dir, "--wall-timeout", str(WALL_LIMIT - 20)]
        cls.result = run_mission(cmd, WALL_LIMIT, ROOT)
        print(cls.result.stdout[-6000:], file=sys.stderr)
        print(cls.result.stderr[-3000:], file=sys.stderr)
        cls.rec = read_bag(cls.bag_path) if os.path.exists(cls.bag_path) else None

    def setUp(self):
        self.assertIsNotNone(self.rec, f"no bag at {self.bag_path}")

    def test_0_every_robot_started_in_the_first_simulated_second(self):
        for robot in ("R1", "R2", "R3"):
            started = [s.t for s in self.rec.status[robot] if s.state >= 0]
            self.assertTrue(started, f"{robot} never chose an initial state")
            self.assertLess(started[0], 1.0, robot)

    def test_1_no_robot_halted(self):
        self.assertIn("end: 100 s of simulated time have passed", self.result.stdout)
        for robot in ("R1", "R2", "R3"):
            halted = [s.error for s in self.rec.status[robot] if s.halted]
            self.assertEqual(halted, [], robot)

    def test_2_the_first_waste_was_picked_up_and_the_first_mail_delivered(self):
        done = {(e.object, e.kind) for e in self.rec.events}
        self.assertIn(("waste1", "picked"), done)
        self.assertIn(("mail1", "delivered"), done)


if __name__ == "__main__":
    rostest.rosrun("mrs_mission", "mission_uncapped", TestMissionUncapped)
