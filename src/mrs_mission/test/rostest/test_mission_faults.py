#!/usr/bin/env python3
"""rostest: faults during one small mission (test/data/mission/tiny.mrs, R1 driving between
the yard and the gate), and where its processes listen.

While R1 drives: every listening socket of every process of the mission (roscpp's rosout
and the recorder included) is on loopback, read from the system's socket table, and only
the recorder subscribes to /clock; then a
NaN and an infinite initial pose go to /R1/initialpose: the localizer rejects both with a
warning and keeps its estimate (every /R1/amcl_pose in the bag is finite), and R1 keeps
going (it completes a navigation afterwards, never halts). Then the recorder is SIGKILLed:
the runner names it and the bag, exits 1, and reindexes the bag it left unclosed, from
which mission_report still makes a report.
"""

import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import psutil
import rosbag
import rospy
import rostest
from test_mission_interrupt import ROOT, Runner

from mrs_mission.master import Master

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "mission")
TINY = [os.path.join(DATA, "tiny.mrs"), "--scenario", os.path.join(DATA, "faults.scenario.yaml")]
BAD_POSES = ["{header: {frame_id: map}, pose: {pose: {position: {x: .nan, y: 3.0}, "
             "orientation: {w: 1.0}}}}",
             "{header: {frame_id: map}, pose: {pose: {position: {x: 4.0, y: 3.0}, "
             "orientation: {w: 1.0}}, covariance: [.inf, 0, 0, 0, 0, 0, 0, 0.1, 0, 0, 0, 0, "
             "0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.1]}}"]


def listening(pid):
    """(process name, address, port) of every listening TCP/UDP socket of `pid` and its
    descendants, from the kernel's socket table (psutil reads /proc/net)."""
    procs = [psutil.Process(pid)] + psutil.Process(pid).children(recursive=True)
    found = []
    for p in procs:
        try:
            for c in p.net_connections(kind="inet"):
                if c.status == psutil.CONN_LISTEN or (c.type == 2 and not c.raddr):
                    found.append((p.name(), c.laddr.ip, c.laddr.port))
        except psutil.NoSuchProcess:
            pass
    return found


PUBLISH = """
import sys, time, rospy, yaml, genpy
from geometry_msgs.msg import PoseWithCovarianceStamped
rospy.init_node("bad_poses", anonymous=True)
pub = rospy.Publisher(sys.argv[1], PoseWithCovarianceStamped, queue_size=10)
deadline = time.monotonic() + 30
while pub.get_num_connections() == 0 and time.monotonic() < deadline:
    time.sleep(0.05)
for text in sys.argv[2:]:
    msg = PoseWithCovarianceStamped()
    genpy.message.fill_message_args(msg, [yaml.safe_load(text)])
    pub.publish(msg)
    time.sleep(0.2)
time.sleep(0.5)
"""


def publish(uri, topic, texts):
    """Publish PoseWithCovarianceStamped messages (YAML) on `topic` of the master `uri`."""
    env = dict(os.environ, ROS_MASTER_URI=uri, ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1")
    subprocess.run([sys.executable, "-c", PUBLISH, topic, *texts], env=env, check=True,
                   timeout=60, capture_output=True)


class TestMissionFaults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="mission_faults_")
        cls.bag = os.path.join(cls.out, "mission.bag")
        # in real time, so that R1 is still on its first way to the gate when the poses come
        run = cls.mission = Runner([*TINY, "--duration", "600", "--real-time-factor", "1"], cls.out)
        uri = run.wait_for(r"== master (http://127\.0\.0\.1:\d+/)").group(1)
        run.wait_for(r"R1\s+-> Gate \(navigating\)")
        cls.names = {p.name() for p in psutil.Process(run.proc.pid).children(recursive=True)}
        cls.listeners = listening(run.proc.pid)
        cls.clock_subscribers = Master(uri).system_state().subscribers.get("/clock")
        cls.before_poses = len(run.text())
        publish(uri, "/R1/initialpose", BAD_POSES)
        # R1 completes its way to the gate after the bad poses came: it is sensed there
        run.wait_for(r"R1\s+state \d+\s+Gate\s+\S+\s+sensed region Gate\n", start=cls.before_poses,
                     timeout=120)
        recorder = [p for p in psutil.Process(run.proc.pid).children(recursive=True)
                    if p.name() == "record"]
        cls.recorders = len(recorder)
        recorder[0].send_signal(signal.SIGKILL)
        cls.code = run.finish(timeout=120)
        cls.text = run.text()

    def test_every_process_listens_on_loopback_only(self):
        self.assertTrue({"rosout", "record", "rosmaster", "sim_bridge", "executor"} <= self.names,
                        self.names)
        self.assertGreaterEqual(len(self.listeners), 15, self.listeners)
        outside = [x for x in self.listeners if not x[1].startswith("127.")]
        self.assertEqual(outside, [])
        for name in ("rosout", "record"):              # roscpp: TCPROS and XML-RPC both
            self.assertGreaterEqual(sum(1 for x in self.listeners if x[0] == name), 2, name)

    def test_only_the_recorder_reads_the_clock(self):
        # the robots' nodes take their time from their odometry, the runner from ground
        # truth, and rosout (of the runner's roscore) runs on the wall clock
        self.assertEqual(self.clock_subscribers, frozenset({"/recorder"}))

    def test_a_nan_initial_pose_is_rejected_and_the_robot_keeps_going(self):
        log = open(os.path.join(self.out, "logs", "latest", "R1_localizer.log"), errors="replace").read()
        self.assertIn("initialpose rejected (1 so far): the pose (nan, 3, 0) is not finite", log)
        self.assertIn("initialpose rejected (2 so far): the covariance is not finite", log)
        self.assertNotIn("\x1b[", log)       # roscpp's colours are off (master.LOG_ENV)
        with rosbag.Bag(self.bag) as bag:
            poses = [m for _, m, _ in bag.read_messages(["/R1/amcl_pose"])]
            truth = [m for _, m, _ in bag.read_messages(["/R1/ground_truth"])]
            phases = {m.phase for _, m, _ in bag.read_messages(["/R1/status"])}
        self.assertGreater(len(poses), 5)
        self.assertTrue(all(math.isfinite(v) for m in poses
                            for v in (m.pose.pose.position.x, m.pose.pose.position.y,
                                      *m.pose.covariance)))
        p, q = poses[-1].pose.pose.position, truth[-1].pose.pose.position
        self.assertLess(math.hypot(p.x - q.x, p.y - q.y), 0.5, (p, q))   # still localized
        self.assertNotIn(4, phases)                   # never HALTED
        self.assertNotRegex(self.text, r"R1\s+HALTED")

    def test_a_killed_recorder_is_reported_and_its_bag_reindexed(self):
        self.assertEqual(self.recorders, 1)
        self.assertEqual(self.code, 1, self.text[-2000:])
        self.assertRegex(self.text, re.escape(f"run_mission: recorder died while recording "
                                              f"{self.bag} (exit status -9)"))
        self.assertIn(f"run_mission: reindexed {self.bag}.active into {self.bag}", self.text)
        self.assertFalse(os.path.exists(self.bag + ".active"))
        with rosbag.Bag(self.bag) as bag:
            topics = bag.get_type_and_topic_info().topics
        for t in ("/mission/info", "/tf", "/R1/props", "/R1/status", "/R1/ground_truth"):
            self.assertGreater(topics[t].message_count, 0, t)
        self.assertNotIn("/clock", topics)         # rosbag play --clock publishes it
        report = subprocess.run(["rosrun", "mrs_mission", "mission_report", self.bag, "-o",
                                 os.path.join(self.out, "report")], capture_output=True, text=True,
                                timeout=180, cwd=ROOT)
        self.assertEqual(report.returncode, 0, report.stderr[-2000:])
        self.assertTrue(os.path.isfile(os.path.join(self.out, "report", "report.md")))


if __name__ == "__main__":
    rospy.init_node("test_mission_faults", anonymous=True)
    time.sleep(0.1)
    rostest.rosrun("mrs_mission", "mission_faults", TestMissionFaults, sys.argv)
