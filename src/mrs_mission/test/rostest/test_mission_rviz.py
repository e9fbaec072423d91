#!/usr/bin/env python3
"""rostest: rviz shows a running mission. The test starts a headless X server (Xvfb, on a
display it picks itself with -displayfd), runs `run_mission --rviz` on it (tiny.mrs with
test/data/mission/viz.scenario.yaml: R1 drives between Yard and Gate, R2 stands still),
joins the mission's master and takes screenshots of the display (Pillow's ImageGrab over
XCB). A screenshot passes when it shows every region of the map in its colour where the
view puts it, and each robot's model in its colour within reach of its ground truth
(`mrs_mission.viz.screen.check_screenshot`); the same screenshot must fail the check
with the robots put 3 m away, so the check is not blind. It also checks the markers
mission_viz publishes, and that each robot_state_publisher publishes /tf_static (the
URDF's laser joint, which must agree with the bridge's).
The last screenshot is saved as OUT/rviz.png (OUT printed on failure)."""

import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Odometry
from PIL import Image, ImageGrab
from visualization_msgs.msg import MarkerArray

from mrs_mission.master import Master, master_env
from mrs_mission.viz import screen
from mrs_synthesis.maps.regions import load_regions

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
DATA = os.path.join(HERE, "..", "data", "mission")
REGIONS = os.path.join(ROOT, "maps", "home.regions.yaml")
ROBOTS = (("R1", 0, 0.2), ("R2", 1, 0.2))      # name, index in the mission, radius [m]
STARTUP = 150.0      # [s] of wall time until the mission records
SHOTS = 180.0        # [s] of wall time for a screenshot that shows everything (rviz
                     # renders in software: 2 to 10 frames per second here)


def start_xvfb():
    """Xvfb on a free display (it writes the number to a pipe); (Popen, ':N')."""
    r, w = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1280x800x24",
                             "-nolisten", "tcp"], pass_fds=(w,), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    os.close(w)
    with os.fdopen(r) as f:
        number = f.readline().strip()
    if not number.isdigit():
        proc.kill()
        raise AssertionError(f"Xvfb gave no display number ({number!r})")
    return proc, f":{number}"


def wait_for_line(path, pattern, proc, timeout):
    """The first match of `pattern` in the file at `path`, waiting while `proc` runs."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with open(path) as f:
            m = re.search(pattern, f.read())
        if m:
            return m
        if proc.poll() is not None:
            break
        time.sleep(0.5)
    with open(path) as f:
        text = f.read()
    raise AssertionError(f"no {pattern!r} in the runner's output (exit {proc.poll()}):\n"
                         f"{text[-3000:]}")


class TestMissionRviz(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="mission_rviz_")
        cls.xvfb, cls.display = start_xvfb()
        cls.log = os.path.join(cls.out, "run_mission.out")
        cmd = ["rosrun", "mrs_mission", "run_mission", os.path.join(DATA, "tiny.mrs"),
               "--scenario", os.path.join(DATA, "viz.scenario.yaml"), "--duration", "100000",
               "--real-time-factor", "1", "--rviz", "--out", cls.out]
        with open(cls.log, "w") as out:
            cls.mission = subprocess.Popen(cmd, cwd=ROOT, stdout=out, stderr=subprocess.STDOUT,
                                           env={**os.environ, "DISPLAY": cls.display},
                                           start_new_session=True)
        try:
            uri = wait_for_line(cls.log, r"== master (\S+);", cls.mission, STARTUP).group(1)
            wait_for_line(cls.log, r"== recording", cls.mission, STARTUP)
            cls.uri = uri
            os.environ.update(dict(master_env(uri)))
            rospy.init_node("test_mission_rviz", argv=[f"__master:={uri}"])
            cls.observe()
        except BaseException:
            cls.stop()
            raise

    @classmethod
    def observe(cls):
        cls.poses = {}
        cls.markers = None
        for name, _, _ in ROBOTS:
            rospy.Subscriber(f"/{name}/ground_truth", Odometry, cls.on_pose, name)
        rospy.Subscriber("/mission/markers", MarkerArray, cls.on_markers)
        cls.buffer = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        regions = [(r.name, r.polygon) for r in load_regions(REGIONS).regions]
        cls.finding, cls.image, cls.paths = None, None, None
        deadline = time.monotonic() + SHOTS
        while time.monotonic() < deadline:
            time.sleep(3.0)
            before = dict(cls.poses)
            image = np.asarray(ImageGrab.grab(xdisplay=cls.display).convert("RGB"))
            after = dict(cls.poses)
            if len(before) < len(ROBOTS) or len(after) < len(ROBOTS):
                continue
            paths = [(n, i, r, [before[n], after[n]]) for n, i, r in ROBOTS]
            cls.finding = screen.check_screenshot(image, regions, paths)
            cls.image, cls.paths, cls.regions = image, paths, regions
            if not cls.finding.problems:
                break
        if cls.image is not None:
            Image.fromarray(cls.image).save(os.path.join(cls.out, "rviz.png"))
        try:
            cls.scan_tf = cls.buffer.lookup_transform("R1/base_link", "R1/base_scan",
                                                      rospy.Time(0), rospy.Duration(5.0))
        except tf2_ros.TransformException as exc:
            cls.scan_tf = exc

    @classmethod
    def on_pose(cls, msg, name):
        p = msg.pose.pose.position
        cls.poses[name] = (p.x, p.y)

    @classmethod
    def on_markers(cls, msg):
        cls.markers = msg

    @classmethod
    def stop(cls):
        """SIGINT to the runner (its ordered stop), then to anything left of its group."""
        if cls.mission.poll() is None:
            os.killpg(cls.mission.pid, signal.SIGINT)
            try:
                cls.mission.wait(60)
            except subprocess.TimeoutExpired:
                os.killpg(cls.mission.pid, signal.SIGKILL)
                cls.mission.wait()
        try:
            os.killpg(cls.mission.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        cls.xvfb.terminate()
        cls.xvfb.wait(10)

    @classmethod
    def tearDownClass(cls):
        rospy.signal_shutdown("test over")
        cls.stop()

    def where(self):
        return f"(screenshot and logs in {self.out})"

    def test_screenshot_shows_regions_and_robots(self):
        self.assertIsNotNone(self.finding, f"no screenshot with both robots' poses {self.where()}")
        self.assertEqual(self.finding.problems, [], self.where())
        # the view fitted from the regions is the configuration's (0.95 * 992 px / 16 m)
        self.assertAlmostEqual(self.finding.view.scale, 58.9, delta=2.0, msg=self.finding.view)
        for name, (count, want) in self.finding.robots.items():
            self.assertGreaterEqual(count, want, (name, self.finding.robots))

    def test_the_check_fails_for_robots_where_they_are_not(self):
        self.assertIsNotNone(self.image, self.where())
        away = [(n, i, r, [(x, y + 3.0 if y < 6.0 else y - 3.0) for x, y in path])
                for n, i, r, path in self.paths]
        finding = screen.check_screenshot(self.image, self.regions, away)
        robots = sorted(p.split(":")[0] for p in finding.problems)
        self.assertEqual(robots, ["robot R1", "robot R2"], finding.problems)

    def test_markers(self):
        self.assertIsNotNone(self.markers, "no /mission/markers message")
        by_ns = {}
        for m in self.markers.markers:
            by_ns.setdefault(m.ns, []).append(m)
        self.assertEqual(len(by_ns["regions"]), 15)           # 5 regions x 3 markers
        texts = sorted(m.text for m in by_ns["robots"])
        self.assertRegex(texts[0], r"^R1: state \d+, (IDLE|NAVIGATING|ACTING) in (Yard|Gate)")
        self.assertRegex(texts[1], r"^R2: state \d+, IDLE\non: (Ready|-)$")
        self.assertEqual([m.header.frame_id for m in by_ns["robots"]],
                         ["R1/base_link", "R2/base_link"])

    def test_robot_state_publishers_publish_the_laser_joint(self):
        # the bridge publishes the same transform; the URDF's must agree with it
        self.assertNotIsInstance(self.scan_tf, Exception, str(self.scan_tf))
        self.assertAlmostEqual(self.scan_tf.transform.translation.z, 0.2, places=3)
        state = Master(self.uri).system_state()
        for name, _, _ in ROBOTS:
            self.assertIn(f"{name}/base_scan",
                          rospy.get_param(f"/{name}/robot_description"))
            self.assertTrue(state.publishes(f"/{name}/robot_state_publisher", "/tf_static"),
                            f"/{name}/robot_state_publisher does not publish /tf_static")


if __name__ == "__main__":
    rostest.rosrun("mrs_mission", "mission_rviz", TestMissionRviz, sys.argv)
