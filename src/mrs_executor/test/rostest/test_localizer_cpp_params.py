#!/usr/bin/env python3
"""rostest: the C++ localizer's answers to its parameters, as the Python localizer's
(docs/navigation.md, "The C++ localizer"): exit status 2 and one line for a bad value, a
warning naming the nearest known name for an unknown one, a note for one of amcl's that it
accepts but does not implement, the refusal of ~map (a file) and of a map whose cells do
not fill its grid; and with good ones it starts
on the latched /map, its global_localization service and initialpose reset it, and
odometry with an infinite pose and a scan with a NaN angle are rejected with a warning
while it serves on."""

import re
import signal
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty

ANSI = re.compile(r"\x1b\[[0-9;]*m")


def lines(text):
    """The log lines of roscpp's console output, without colours and time stamps."""
    out = []
    for line in ANSI.sub("", text).splitlines():
        m = re.match(r"\[ ?(\w+)\] \[[\d.]+(?:, [\d.]+)?\]: (.*)", line)
        if m:
            out.append((m.group(1), m.group(2)))
    return out


def run(name, *params, timeout=30):
    cmd = ["rosrun", "mrs_executor", "localizer_cpp", f"__name:={name}", *params]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


class TestLocalizerCppParams(unittest.TestCase):
    def check_fatal(self, proc, want):
        self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
        fatal = [msg for level, msg in lines(proc.stdout + proc.stderr) if level == "FATAL"]
        self.assertEqual(fatal, [want])

    def test_a_bad_value_stops_it_with_one_line(self):
        self.check_fatal(run("bad_int", "_laser_max_beams:=1.5"),
                         "localizer: ~laser_max_beams: must be an integer, got 1.5")
        self.check_fatal(run("bad_number", "_laser_sigma_hit:=abc"),
                         "localizer: ~laser_sigma_hit: must be a number, got 'abc'")
        self.check_fatal(run("bad_bool", "_tf_broadcast:=2"),
                         "localizer: ~tf_broadcast: must be true or false, got 2")
        self.check_fatal(run("bad_pair", "_min_particles:=10", "_max_particles:=5"),
                         "localizer: ~min_particles: need 1 <= min_particles <= max_particles, "
                         "got 10 and 5")
        self.check_fatal(run("bad_sigma", "_laser_sigma_hit:=0"),     # the Python words
                         "localizer: ~laser_sigma_hit: laser_sigma_hit must be positive, got 0.0")
        self.check_fatal(run("bad_bool_float", "_tf_broadcast:=2.0"),
                         "localizer: ~tf_broadcast: must be true or false, got 2.0")
        # the node's own parameters come first, as in the Python node
        self.check_fatal(run("first", "_seed:=x", "_max_particles:=y"),
                         "localizer: ~seed: must be an integer, got 'x'")
        self.check_fatal(run("hex", "_laser_sigma_hit:=0x10"),
                         "localizer: ~laser_sigma_hit: must be a number, got '0x10'")

    def test_a_map_file_is_refused(self):
        self.check_fatal(run("map_file", "_map:=/tmp/x.yaml"),
                         "localizer: ~map: the C++ localizer reads the map from the latched "
                         "/map only; publish it there (map_server) or run the Python localizer "
                         "for a map file")

    def test_a_malformed_map_stops_it_with_one_line(self):
        grid = OccupancyGrid()
        grid.info.resolution, grid.info.width, grid.info.height = 0.1, 40, 30
        grid.data = [0] * 10
        pub = rospy.Publisher("/bad_map", OccupancyGrid, queue_size=1, latch=True)
        pub.publish(grid)
        self.check_fatal(run("bad_map", "/map:=/bad_map"),
                         "localizer: /map: 10 cells for a 40 x 30 grid")

    def test_unknown_and_unimplemented_parameters_are_named_and_it_runs(self):
        grid = OccupancyGrid()
        grid.header.frame_id = "map"
        grid.info.resolution, grid.info.width, grid.info.height = 0.1, 40, 30
        grid.info.origin.orientation.w = 1.0
        grid.data = [100 if r in (0, 29) or c in (0, 39) else 0
                     for r in range(30) for c in range(40)]
        pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        pub.publish(grid)
        poses = []
        rospy.Subscriber("/cpp/amcl_pose", PoseWithCovarianceStamped, poses.append)
        proc = subprocess.Popen(
            ["rosrun", "mrs_executor", "localizer_cpp", "__ns:=/cpp", "__name:=localizer",
             "_laser_sigma_hitt:=0.1", "_laser_model_type:=beam", "_initial_pose_x:=2.0",
             "_initial_pose_y:=1.5", "_max_particles:=500"],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            rospy.wait_for_service("/cpp/global_localization", 30.0)
            rospy.ServiceProxy("/cpp/global_localization", Empty)()
            deadline = time.monotonic() + 10
            while not poses and time.monotonic() < deadline:
                time.sleep(0.1)
            spread = poses[0].pose.covariance if poses else None
            initial = PoseWithCovarianceStamped()
            initial.header.frame_id = "map"
            initial.pose.pose.position.x, initial.pose.pose.position.y = 3.0, 2.0
            initial.pose.pose.orientation.w = 1.0
            initial.pose.covariance = [0.01 if i in (0, 7, 35) else 0.0 for i in range(36)]
            reset = rospy.Publisher("/cpp/initialpose", PoseWithCovarianceStamped, queue_size=1,
                                    latch=True)
            reset.publish(initial)
            while len(poses) < 2 and time.monotonic() < deadline + 10:
                time.sleep(0.1)
            # bad odometry and a bad scan are rejected, and it serves on
            odom = rospy.Publisher("/cpp/odom", Odometry, queue_size=1)
            scan = rospy.Publisher("/cpp/scan", LaserScan, queue_size=1)
            until = time.monotonic() + 10
            while (odom.get_num_connections() == 0 or scan.get_num_connections() == 0) \
                    and time.monotonic() < until:
                time.sleep(0.05)
            bad_odom = Odometry()
            bad_odom.pose.pose.position.x = float("inf")
            bad_odom.pose.pose.orientation.w = 1.0
            odom.publish(bad_odom)
            bad_scan = LaserScan()
            bad_scan.header.frame_id = "cpp/base_scan"
            bad_scan.angle_min, bad_scan.angle_increment = float("nan"), 0.01
            bad_scan.range_max, bad_scan.ranges = 3.5, [1.0] * 10
            scan.publish(bad_scan)
            time.sleep(0.5)
            rospy.ServiceProxy("/cpp/global_localization", Empty)()   # still serving
            # its pose is published before the service answers, but may still be on its
            # way here: a SIGINT at once could end the node before it is delivered
            until = time.monotonic() + 10
            while len(poses) < 3 and time.monotonic() < until:
                time.sleep(0.05)
        finally:
            proc.send_signal(signal.SIGINT)       # roscpp shuts down and flushes stdout
            out = proc.communicate(timeout=20)[0]
        got = lines(out)
        self.assertIn(("WARN", "localizer: unknown parameter ~laser_sigma_hitt (ignored); the "
                       "nearest known one is ~laser_sigma_hit"), got)
        self.assertIn(("WARN", "localizer: ~laser_model_type is accepted but not implemented "
                       "(ignored): amcl's, see docs/navigation.md"), got)
        self.assertIn(("INFO", "localizer: 40 x 30 map, 500 particles at (2.00, 1.50, 0.00)"), got)
        self.assertIn(("WARN", "localizer: odom rejected (1 so far): the pose is not finite; the "
                       "estimate is kept"), got)
        self.assertIn(("WARN", "localizer: scan rejected (1 so far): its angles or range limits "
                       "are not finite; the estimate is kept"), got)
        self.assertEqual(proc.returncode, 0, out)    # it ran until the SIGINT
        # the global reset spreads the particles over the free space (3.8 m x 2.8 m inside
        # the walls: a variance of about 1.2 and 0.65 m^2), the initial pose gathers them
        self.assertEqual(len(poses), 3, out)     # the last from the reset after the bad data
        self.assertGreater(spread[0], 0.8)
        self.assertGreater(spread[7], 0.4)
        p = poses[1].pose.pose.position
        self.assertAlmostEqual(p.x, 3.0, delta=0.05)
        self.assertAlmostEqual(p.y, 2.0, delta=0.05)
        self.assertLess(poses[1].pose.covariance[0], 0.02)
        self.assertEqual({m.header.frame_id for m in poses}, {"map"})


if __name__ == "__main__":
    rospy.init_node("test_localizer_cpp_params")
    rostest.rosrun("mrs_executor", "localizer_cpp_params", TestLocalizerCppParams, sys.argv)
