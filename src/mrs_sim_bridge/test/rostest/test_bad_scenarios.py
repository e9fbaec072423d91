#!/usr/bin/env python3
"""rostest: the node stops with exit status 2 and the one-line error on stderr for a bad
scenario file or parameter (the errors the README documents)."""

import os
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rostest

DATA = os.path.join(rospkg.RosPack().get_path("mrs_sim_bridge"), "test", "data")


def run_bridge(name, *params):
    # a node name of its own: `_param:=` values stay on the parameter server
    cmd = ["rosrun", "mrs_sim_bridge", "sim_bridge", f"__name:={name}", *params]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=60)


class TestBadScenarios(unittest.TestCase):
    def check(self, proc, want):
        self.assertEqual(proc.returncode, 2, proc.stderr)
        lines = [ln for ln in proc.stderr.splitlines() if "pybullet build time" not in ln]
        self.assertEqual(lines, [want])

    def test_bad_key(self):
        with tempfile.NamedTemporaryFile("w", suffix=".scenario.yaml", delete=False) as f:
            f.write(f"regions: {DATA}/rooms.regions.yaml\n"
                    "robots:\n  R1: {pose: [3.0, 2.0, 0.0]}\n"
                    "objects:\n  - {id: w, type: waste, appear_at: soon, position: [1, 1]}\n")
        self.check(run_bridge("bad_key", f"_scenario:={f.name}"),
                   f"{f.name}:5:37: error: objects[0].appear_at: must be a number, got 'soon'")
        os.unlink(f.name)

    def test_missing_file(self):
        self.check(run_bridge("missing_file", "_scenario:=/nonexistent/x.scenario.yaml"),
                   "/nonexistent/x.scenario.yaml: error: no such file")

    def test_bad_parameter(self):
        self.check(run_bridge("bad_param", f"_scenario:={DATA}/box.scenario.yaml", "_scan_beams:=0"),
                   "sim_bridge: ~scan_beams: beams must be an integer in 1..16384, got 0")


if __name__ == "__main__":
    rostest.rosrun("mrs_sim_bridge", "bad_scenarios", TestBadScenarios, sys.argv)
