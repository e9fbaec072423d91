#!/usr/bin/env python3
"""rostest: a SIGKILLed run_mission leaves nothing behind.

The runner of the paper's Fig. 2 mission is killed with SIGKILL while its robots run: it
cannot stop anything itself, and its watchdog stops every process group it had started,
in the runner's order (roscore, rosmaster and rosout included); the recorder, stopped with
SIGINT, closes and indexes the bag.
"""

import os
import signal
import sys
import tempfile
import time
import unittest

import psutil
import rosbag
import rospy
import rostest
from test_mission_interrupt import FIG2, Runner, processes_of


def alive(processes):
    """The command lines of `processes` still running (zombies are not)."""
    out = []
    for p in processes:
        try:
            if p.is_running() and p.status() != psutil.STATUS_ZOMBIE:
                out.append(" ".join(p.cmdline()))
        except psutil.NoSuchProcess:
            pass
    return out


class TestRunnerKilled(unittest.TestCase):
    def test_a_killed_runner_leaves_nothing_behind(self):
        out = tempfile.mkdtemp(prefix="mission_killed_")
        run = Runner([*FIG2, "--duration", "600"], out)
        port = run.wait_for(r"== master http://127\.0\.0\.1:(\d+)/").group(1)
        run.wait_for(r"R2\s+state \d+")             # both executors are running
        children = psutil.Process(run.proc.pid).children(recursive=True)
        names = {p.name() for p in children}
        self.assertTrue({"roscore", "rosmaster", "rosout", "record", "sim_bridge"} <= names, names)
        self.assertGreaterEqual(len(children), 12)   # and 6 nodes and the watchdog
        run.proc.send_signal(signal.SIGKILL)
        self.assertEqual(run.finish(), -signal.SIGKILL)
        deadline = time.monotonic() + 60.0
        while (processes_of(out, port) or alive(children)) and time.monotonic() < deadline:
            time.sleep(0.5)
        self.assertEqual(processes_of(out, port), [])
        self.assertEqual(alive(children), [])        # the watchdog too, once it is done
        watchdog = open(os.path.join(out, "logs", "latest", "watchdog.log")).read()
        self.assertIn("watchdog: the mission runner is gone; stopping", watchdog)
        bag = os.path.join(out, "mission.bag")
        self.assertFalse(os.path.exists(bag + ".active"))
        with rosbag.Bag(bag) as b:
            self.assertGreater(b.get_type_and_topic_info().topics["/R1/props"].message_count, 0)


if __name__ == "__main__":
    rospy.init_node("test_mission_runner_killed", anonymous=True)
    rostest.rosrun("mrs_mission", "mission_runner_killed", TestRunnerKilled, sys.argv)
