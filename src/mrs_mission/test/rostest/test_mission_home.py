#!/usr/bin/env python3
"""rostest: the home-service mission through run_mission, checked on its bag.

Runs `run_mission specs/home_service.mrs --scenario test/data/mission_home.scenario.yaml
--until-done` (its own roscore, the bridge, 3 localizers, 3 navigators, 3 executors,
rosbag), then reads the bag: every waste item was picked up and dropped in the dustbin
region, both mails were delivered and fetched, the thief was caught, R2's ground truth
never entered the yard, no robot halted, every expected topic has messages, and the
report made from the bag finds no guarantee violated on the recorded steps.
"""

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

import rosbag
import rospy
import rostest

from mrs_mission.plan import bag_topics
from mrs_mission.ros_report import read_bag
from mrs_sim_bridge.scenario import load_scenario

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
sys.path.insert(0, os.path.join(HERE, ".."))
import independent  # noqa: E402  (test/independent.py)
from missionrun import run_mission  # noqa: E402  (test/missionrun.py)

REGIONS = os.path.join(ROOT, "maps", "home.regions.yaml")
# G(action -> region) guarantees of specs/home_service.mrs
CONFINED = [("R1", "Drop", "Dustbin"), ("R1", "Fetch", "Postbox"), ("R1", "Patrol", "Yard"),
            ("R1", "Catch", "Gate"), ("R2", "Deliver", "Postbox")]
SPEC = os.path.join(ROOT, "specs", "home_service.mrs")
SCENARIO = os.path.join(HERE, "..", "data", "mission_home.scenario.yaml")
WALL_LIMIT = 250.0   # [s] for the runner; the rostest time-limit is 290 s


HAVE_SOLVER = importlib.util.find_spec("mrs_synthesis.solver") is not None


@unittest.skipUnless(HAVE_SOLVER, "run_mission synthesizes: needs mrs_synthesis.solver")
class TestMissionHome(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="mission_home_")
        cls.bag_path = os.path.join(cls.dir, "home.bag")
        cmd = ["rosrun", "mrs_mission", "run_mission", SPEC, "--scenario", SCENARIO,
               "--until-done", "--duration", "300", "--out", cls.dir, "--bag", cls.bag_path,
               "--wall-timeout", str(WALL_LIMIT - 20)]
        cls.result = run_mission(cmd, WALL_LIMIT, ROOT)
        print(cls.result.stdout[-6000:], file=sys.stderr)
        print(cls.result.stderr[-3000:], file=sys.stderr)
        cls.rec = read_bag(cls.bag_path) if os.path.exists(cls.bag_path) else None
        cls.scenario = load_scenario(SCENARIO)

    def setUp(self):
        self.assertIsNotNone(self.rec, f"no bag at {self.bag_path}")

    def events(self, obj, kind):
        return [e for e in self.rec.events if e.object == obj and e.kind == kind]

    def test_0_the_runner_ended_because_everything_was_handled(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr[-2000:])
        self.assertIn("end: every scenario object is handled", self.result.stdout)
        self.assertIn(f"== bag: {self.bag_path}", self.result.stdout)
        with rosbag.Bag(self.bag_path) as bag:       # closed and indexed: it opens
            self.assertGreater(bag.get_message_count(), 1000)
        self.assertFalse(os.path.exists(self.bag_path + ".active"))

    def test_1_every_waste_item_was_picked_up_and_dropped_in_the_dustbin(self):
        waste = [o.id for o in self.scenario.objects if o.type == "waste"]
        self.assertEqual(waste, ["waste1", "waste2"])
        for w in waste:
            picked = self.events(w, "picked")
            dropped = self.events(w, "dropped")
            self.assertEqual([e.robot for e in picked], ["R1"], w)
            self.assertEqual([(e.robot, e.region) for e in dropped], [("R1", "Dustbin")], w)
            self.assertLess(picked[0].t, dropped[0].t)

    def test_2_both_deliveries_were_fetched(self):
        for mail in ("mail1", "mail2"):
            delivered = self.events(mail, "delivered")
            fetched = self.events(mail, "fetched")
            self.assertEqual([(e.robot, e.region) for e in delivered], [("R2", "Postbox")], mail)
            self.assertEqual([(e.robot, e.region) for e in fetched], [("R1", "Postbox")], mail)
            self.assertLess(delivered[0].t, fetched[0].t)

    def test_3_the_thief_was_caught(self):
        caught = self.events("thief1", "caught")
        self.assertEqual(len(caught), 1)
        self.assertIn(caught[0].robot, ("R1", "R3"))
        self.assertEqual(caught[0].region, "Gate")

    def test_4_r2_never_entered_the_yard(self):
        regions = self.scenario.regions
        truth = self.rec.truth["R2"]
        self.assertGreater(len(truth), 1000)
        inside = [p for p in truth if regions.region_at(p.x, p.y) == "Yard"]
        self.assertEqual(inside, [])
        self.assertIn("Postbox", {regions.region_at(p.x, p.y) for p in truth})

    def test_5_no_robot_halted(self):
        for robot in ("R1", "R2", "R3"):
            statuses = self.rec.status[robot]
            halted = [s for s in statuses if s.halted]
            self.assertEqual(halted, [], robot)
            self.assertEqual([s.error for s in statuses if s.error and s.state >= 0], [], robot)

    def test_6_every_expected_topic_is_in_the_bag(self):
        class R:
            def __init__(self, name):
                self.name = name
        expected = set(bag_topics([R("R1"), R("R2"), R("R3")]))
        expected -= {"/R3/plan", "/R3/navigate/goal", "/R3/navigate/result"}   # R3 stays put
        missing = sorted(t for t in expected if self.rec.topics.get(t, 0) == 0)
        self.assertEqual(missing, [])
        self.assertFalse(any("particlecloud" in t for t in self.rec.topics))
        self.assertEqual(self.rec.info["robots"], ["R1", "R2", "R3"])
        self.assertEqual(self.rec.info["spec"], SPEC)

    def test_7_the_report_finds_no_violated_guarantee(self):
        out = os.path.join(self.dir, "report")
        p = subprocess.run(["rosrun", "mrs_mission", "mission_report", self.bag_path, "-o", out],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "report.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["semantics"], "fastslow")
        self.assertEqual(summary["violated_guarantees"], [])
        self.assertEqual(summary["halted"], [])
        self.assertEqual(summary["continuous"]["totals"]["guarantee_violations"], 0)
        reacted = [x["robot"] for e in summary["events"] if e["object"] == "waste1"
                   for x in e["reactions"]]
        self.assertEqual(reacted, ["R1"])
        handled = {o["id"]: o["handled_s"] for o in summary["objects"]}
        self.assertTrue(all(t is not None for t in handled.values()), handled)
        for name in ("map.png", "timeline.png", "report.md"):
            self.assertTrue(os.path.getsize(os.path.join(out, name)) > 1000, name)


    def test_8_no_action_outside_its_region_and_no_shared_postbox_on_ground_truth(self):
        for robot, action, region in CONFINED:
            self.assertEqual(independent.outside(self.bag_path, REGIONS, robot, action, region),
                             [], (robot, action))
        regions = self.scenario.regions
        from mrs_mission.analysis import Timeline
        r2 = Timeline(self.rec.truth["R2"])
        shared = [p.t for p in self.rec.truth["R1"] if regions.region_at(p.x, p.y) == "Postbox"
                  and regions.region_at(r2.at(p.t).x, r2.at(p.t).y) == "Postbox"]
        self.assertEqual(shared, [])


if __name__ == "__main__":
    rospy.init_node("test_mission_home", anonymous=True)
    rostest.rosrun("mrs_mission", "mission_home", TestMissionHome, sys.argv)
