#!/usr/bin/env python3
"""rostest: the tutorial's commands (docs/tutorial.md, "Your first mission"), run as written.

In a fresh folder: `python -m mrs_synthesis new`, `maps build` and `maps draw`,
`synthesize --check-team`, `check_scenario`, then `run_mission` for 50 s of simulated time
and `mission_report`. The report must show the first part brought by the Carrier and taken
by the Maker at the Door, no guarantee violated on ground truth at any instant, and no
robot halted.
"""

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
from missionrun import run_mission  # noqa: E402  (test/missionrun.py)

WALL_LIMIT = 170.0  # [s] for the runner; the rostest time-limit is 200 s


def run(cmd, cwd):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120)
    print("$", " ".join(cmd), "\n", p.stdout[-2000:], p.stderr[-2000:], file=sys.stderr)
    return p


class TestMissionTutorial(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = os.path.join(tempfile.mkdtemp(prefix="mission_tutorial_"), "workshop")
        py = sys.executable
        cls.steps = [run([py, "-m", "mrs_synthesis", "new", cls.dir], ROOT)]
        for cmd in ([py, "-m", "mrs_synthesis.maps", "build", "workshop.layout.yaml"],
                    [py, "-m", "mrs_synthesis.maps", "draw", "workshop.yaml", "-o", "workshop.png"],
                    [py, "-m", "mrs_synthesis", "synthesize", "mission.mrs", "-o", "out",
                     "--check-team"],
                    ["rosrun", "mrs_sim_bridge", "check_scenario", "mission.scenario.yaml"]):
            cls.steps.append(run(cmd, cls.dir))
        cls.bag = os.path.join(cls.dir, "mission.bag")
        cmd = ["rosrun", "mrs_mission", "run_mission", "mission.mrs", "--scenario",
               "mission.scenario.yaml", "--duration", "50", "--bag", cls.bag,
               "--wall-timeout", str(WALL_LIMIT - 20)]
        cls.result = run_mission(cmd, WALL_LIMIT, cls.dir)
        print(cls.result.stdout[-3000:], cls.result.stderr[-2000:], file=sys.stderr)

    def test_0_every_step_before_the_mission_succeeds(self):
        for p in self.steps:
            self.assertEqual(p.returncode, 0, (p.args, p.stderr[-1000:]))
        self.assertIn("team check: OK", self.steps[3].stdout)
        self.assertTrue(os.path.getsize(os.path.join(self.dir, "workshop.png")) > 10_000)

    def test_1_the_mission_ran_and_the_part_was_taken(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr[-2000:])
        out = os.path.join(self.dir, "report")
        p = run(["rosrun", "mrs_mission", "mission_report", self.bag, "-o", out], self.dir)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "report.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["semantics"], "fastslow")
        self.assertEqual(summary["violated_guarantees"], [])
        self.assertEqual(summary["halted"], [])
        self.assertEqual(summary["continuous"]["totals"]["guarantee_violations"], 0)
        part1 = {o["id"]: o for o in summary["objects"]}["part1"]
        self.assertIsNotNone(part1["handled_s"], part1)
        self.assertEqual((part1["tag"], part1["holder"]), ("taken", "Maker"), part1)
        kinds = [(e["kind"], e.get("robot")) for e in summary["events"] if e["object"] == "part1"]
        self.assertIn(("brought", "Carrier"), kinds)
        self.assertIn(("taken", "Maker"), kinds)


if __name__ == "__main__":
    rospy.init_node("test_mission_tutorial", anonymous=True)
    rostest.rosrun("mrs_mission", "mission_tutorial", TestMissionTutorial, sys.argv)
