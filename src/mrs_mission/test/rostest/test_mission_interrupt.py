#!/usr/bin/env python3
"""rostest: how run_mission ends when things go wrong, on small missions.

- Ctrl-C (SIGINT) during the paper's Fig. 2 mission: exit status 130, every process it
  started is gone, and the bag is closed, indexed and holds the robots' topics.
- A node killed during that mission: exit status 1, the message names it.
- specs in test/data/mission/halt.mrs: R1 assumes no waste ever comes, the scenario brings
  some at 10 s: R1 halts, exit status 1, the message names R1 and the assumption's line.
"""

import importlib.util
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import psutil
import rosbag
import rospy
import rostest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
DATA = os.path.join(HERE, "..", "data", "mission")
FIG2 = [os.path.join(ROOT, "specs", "two_robots.mrs"), "--scenario",
        os.path.join(ROOT, "specs", "two_robots.scenario.yaml")]


class Runner:
    """run_mission in the background, its output collected line by line."""

    def __init__(self, args, out):
        self.out = out
        self.proc = subprocess.Popen(["rosrun", "mrs_mission", "run_mission", *args, "--out", out],
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                     cwd=ROOT)
        self.lines = []
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self):
        for text in self.proc.stdout:
            self.lines.append(text)

    def text(self):
        return "".join(self.lines)

    def wait_for(self, pattern, timeout=120.0, start=0):
        """The first match of `pattern` in the output from character `start` on."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            m = re.search(pattern, self.text()[start:])
            if m:
                return m
            if self.proc.poll() is not None:
                break
            time.sleep(0.1)
        raise AssertionError(f"{pattern!r} not printed; output:\n{self.text()[-3000:]}")

    def finish(self, timeout=90.0):
        code = self.proc.wait(timeout)
        self.thread.join(5)
        return code


def processes_of(out, port):
    """Processes still running whose command line names the mission's directory or port."""
    found = []
    for p in psutil.process_iter(["cmdline"]):
        cmd = " ".join(p.info["cmdline"] or [])
        if out in cmd or f"-p {port}" in cmd:
            found.append(cmd)
    return found


HAVE_SOLVER = importlib.util.find_spec("mrs_synthesis.solver") is not None


@unittest.skipUnless(HAVE_SOLVER, "run_mission synthesizes: needs mrs_synthesis.solver")
class TestMissionEnds(unittest.TestCase):
    def test_ctrl_c_stops_everything_and_leaves_an_indexed_bag(self):
        out = tempfile.mkdtemp(prefix="mission_int_")
        run = Runner([*FIG2, "--duration", "600"], out)
        port = run.wait_for(r"== master http://127\.0\.0\.1:(\d+)/").group(1)
        run.wait_for(r"R2\s+state \d+")            # both executors are running
        children = psutil.Process(run.proc.pid).children(recursive=True)
        self.assertGreaterEqual(len(children), 8)   # roscore, rosmaster, rosout, bridge, 6 nodes, rosbag
        time.sleep(3.0)
        run.proc.send_signal(signal.SIGINT)
        code = run.finish()
        self.assertEqual(code, 130, run.text()[-2000:])
        self.assertIn("run_mission: interrupted; stopping", run.text())
        time.sleep(1.0)
        self.assertEqual(processes_of(out, port), [])
        bag_path = os.path.join(out, "mission.bag")
        self.assertFalse(os.path.exists(bag_path + ".active"))
        with rosbag.Bag(bag_path) as bag:
            topics = bag.get_type_and_topic_info().topics
        for t in ("/mission/info", "/tf", "/R1/props", "/R2/props", "/R1/status",
                  "/R2/ground_truth"):
            self.assertGreater(topics[t].message_count, 0, t)
        self.assertNotIn("/clock", topics)         # rosbag play --clock publishes it

    def test_a_node_that_dies_is_named(self):
        out = tempfile.mkdtemp(prefix="mission_die_")
        run = Runner([*FIG2, "--duration", "600"], out)
        run.wait_for(r"R2\s+state \d+")
        victim = [p for p in psutil.Process(run.proc.pid).children(recursive=True)
                  if "__ns:=/R2" in p.cmdline() and "__name:=navigator" in p.cmdline()]
        self.assertEqual(len(victim), 1)
        victim[0].kill()
        code = run.finish()
        self.assertEqual(code, 1, run.text()[-2000:])
        self.assertIn("run_mission: R2_navigator died (exit status -9)", run.text())
        self.assertTrue(os.path.exists(os.path.join(out, "mission.bag")))

    def test_a_halted_robot_is_named_with_the_broken_assumption(self):
        out = tempfile.mkdtemp(prefix="mission_halt_")
        run = Runner([os.path.join(DATA, "halt.mrs"), "--scenario",
                      os.path.join(DATA, "tiny.scenario.yaml"), "--duration", "60"], out)
        code = run.finish(timeout=150)
        text = run.text()
        self.assertEqual(code, 1, text[-2000:])
        self.assertRegex(text, r"R1\s+HALTED: invalid input: .*G !Waste.*halt\.mrs:9:17")
        self.assertRegex(text, r"run_mission: robot R1 halted: invalid input")
        with rosbag.Bag(os.path.join(out, "mission.bag")) as bag:
            halted = [m for _, m, _ in bag.read_messages(["/R1/status"]) if m.phase == 4]
        self.assertTrue(halted)
        self.assertEqual(halted[0].assumption_location.split(os.sep)[-1], "halt.mrs:9:17")


if __name__ == "__main__":
    rospy.init_node("test_mission_interrupt", anonymous=True)
    rostest.rosrun("mrs_mission", "mission_interrupt", TestMissionEnds, sys.argv)
