#!/usr/bin/env python3
"""rostest: the office mission through run_mission (fast/slow semantics), checked on its bag.

Runs `run_mission specs/office.mrs --scenario specs/office.scenario.yaml --until-done`,
then reads the bag: both parcels were loaded in the Reception and delivered in the Lab,
both printouts taken and given in the Meeting room, the spill mopped in the Lab; on
ground truth (an independent reading of the raw bag) every action stayed in the region
its guarantee allows and the courier never shared a corridor with the robot it asked for
it; no robot halted; and the report finds no guarantee violated on ground truth.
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

from mrs_mission.analysis import Timeline
from mrs_mission.ros_report import read_bag
from mrs_sim_bridge.scenario import load_scenario

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
sys.path.insert(0, os.path.join(HERE, ".."))
import independent  # noqa: E402  (test/independent.py)
from missionrun import run_mission  # noqa: E402  (test/missionrun.py)

SPEC = os.path.join(ROOT, "specs", "office.mrs")
SCENARIO = os.path.join(ROOT, "specs", "office.scenario.yaml")
REGIONS = os.path.join(ROOT, "maps", "office.regions.yaml")
CONFINED = [("Courier", "Load", "Reception"), ("Courier", "Unload", "Lab"),
            ("Runner", "Take", "PrintRoom"), ("Runner", "Give", "Meeting"),
            ("Cleaner", "Mop", "Lab")]
SHARED = [("CorridorMid", "Runner"), ("CorridorWest", "Cleaner")]
WALL_LIMIT = 290.0   # [s] for the runner; the rostest time-limit is 330 s
HAVE_SOLVER = importlib.util.find_spec("mrs_synthesis.solver") is not None


@unittest.skipUnless(HAVE_SOLVER, "run_mission synthesizes: needs mrs_synthesis.solver")
class TestMissionOffice(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="mission_office_")
        cls.bag = os.path.join(cls.dir, "office.bag")
        cmd = ["rosrun", "mrs_mission", "run_mission", SPEC, "--scenario", SCENARIO,
               "--until-done", "--duration", "400", "--out", cls.dir, "--bag", cls.bag,
               "--wall-timeout", str(WALL_LIMIT - 20)]
        cls.result = run_mission(cmd, WALL_LIMIT, ROOT)
        print(cls.result.stdout[-5000:], file=sys.stderr)
        print(cls.result.stderr[-2000:], file=sys.stderr)
        cls.rec = read_bag(cls.bag) if os.path.exists(cls.bag) else None
        cls.scenario = load_scenario(SCENARIO)

    def setUp(self):
        self.assertIsNotNone(self.rec, f"no bag at {self.bag}")

    def events(self, obj, kind):
        return [(e.robot, e.region) for e in self.rec.events if e.object == obj and e.kind == kind]

    def test_0_every_object_was_handled(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr[-2000:])
        self.assertIn("end: every scenario object is handled", self.result.stdout)
        for parcel in ("parcel1", "parcel2"):
            self.assertEqual(self.events(parcel, "loaded"), [("Courier", "Reception")], parcel)
            self.assertEqual(self.events(parcel, "delivered"), [("Courier", "Lab")], parcel)
        for printout in ("printout1", "printout2"):
            self.assertEqual(self.events(printout, "taken"), [("Runner", "PrintRoom")], printout)
            self.assertEqual(self.events(printout, "delivered"), [("Runner", "Meeting")], printout)
        self.assertEqual(self.events("spill1", "mopped"), [("Cleaner", "Lab")])

    def test_1_every_action_stayed_in_its_region(self):
        for robot, action, region in CONFINED:
            self.assertEqual(independent.outside(self.bag, REGIONS, robot, action, region), [],
                             (robot, action))

    def test_2_the_courier_never_shared_a_corridor(self):
        regions = self.scenario.regions
        for corridor, other in SHARED:
            line = Timeline(self.rec.truth[other])
            together = [p.t for p in self.rec.truth["Courier"]
                        if regions.region_at(p.x, p.y) == corridor
                        and regions.region_at(line.at(p.t).x, line.at(p.t).y) == corridor]
            self.assertEqual(together, [], corridor)
        crossed = {regions.region_at(p.x, p.y) for p in self.rec.truth["Courier"]}
        self.assertTrue({"CorridorMid", "CorridorWest", "Lab"} <= crossed, crossed)

    def test_3_no_robot_halted_and_the_report_finds_no_violation(self):
        for robot in ("Desk", "Courier", "Runner", "Cleaner"):
            self.assertEqual([s for s in self.rec.status[robot] if s.halted], [], robot)
        out = os.path.join(self.dir, "report")
        p = subprocess.run(["rosrun", "mrs_mission", "mission_report", self.bag, "-o", out],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "report.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["violated_guarantees"], [])
        self.assertEqual(summary["continuous"]["totals"]["guarantee_violations"], 0)


if __name__ == "__main__":
    rospy.init_node("test_mission_office", anonymous=True)
    rostest.rosrun("mrs_mission", "mission_office", TestMissionOffice, sys.argv)
