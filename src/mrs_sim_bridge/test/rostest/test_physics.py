#!/usr/bin/env python3
"""rostest: a robot driven at a wall stops at its radius with the front beam reading the
distance; two robots driven at each other stop in contact."""

import sys
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

WALL_X = 7.9          # inner face of the box's east wall [m]
RADIUS = {"R1": 0.2, "R2": 0.2, "R3": 0.25}
NOISE = 0.01          # the bridge's default scan noise [m]


class TestPhysics(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.truth, cls.scan = {}, {}
        for name in RADIUS:
            rospy.Subscriber(f"/{name}/ground_truth", Odometry,
                             lambda m, n=name: cls.truth.__setitem__(n, m), queue_size=1)
        rospy.Subscriber("/R1/scan", LaserScan, lambda m: cls.scan.__setitem__("R1", m),
                         queue_size=1)
        pubs = {n: rospy.Publisher(f"/{n}/cmd_vel", Twist, queue_size=1) for n in RADIUS}
        wall_deadline = time.monotonic() + 20.0
        while not all(len(cls.truth) == 3 and p.get_num_connections() for p in pubs.values()):
            if time.monotonic() > wall_deadline:
                raise AssertionError("the bridge does not answer")
            time.sleep(0.05)
        ahead = Twist()
        ahead.linear.x = 0.5
        start = rospy.get_time()
        while rospy.get_time() - start < 16.0 and time.monotonic() < wall_deadline + 30:
            for p in pubs.values():
                p.publish(ahead)
            time.sleep(0.02)          # 20 Hz wall, 0.2 s of simulated time at 4x
        cls.end = rospy.get_time() - start
        time.sleep(0.3)

    def test_robot_stops_at_the_wall(self):
        self.assertGreaterEqual(self.end, 16.0)
        pose = self.truth["R1"].pose.pose.position
        gap = WALL_X - pose.x
        self.assertAlmostEqual(gap, RADIUS["R1"], delta=0.01, msg=f"x = {pose.x}")
        self.assertAlmostEqual(pose.y, 1.0, delta=1e-3)
        self.assertLess(abs(self.truth["R1"].twist.twist.linear.x), 0.01)

    def test_front_beam_reads_the_distance_to_the_wall(self):
        scan = self.scan["R1"]
        self.assertEqual(len(scan.ranges), 360)
        front = round((0.0 - scan.angle_min) / scan.angle_increment)
        gap = WALL_X - self.truth["R1"].pose.pose.position.x
        self.assertAlmostEqual(scan.ranges[front], gap, delta=4 * NOISE + 1e-3)
        self.assertEqual(scan.header.frame_id, "R1/base_scan")

    def test_robots_do_not_pass_through_each_other(self):
        x2 = self.truth["R2"].pose.pose.position.x
        x3 = self.truth["R3"].pose.pose.position.x
        self.assertGreater(x2, 2.5)          # both moved
        self.assertLess(x3, 4.5)
        self.assertAlmostEqual(x3 - x2, RADIUS["R2"] + RADIUS["R3"], delta=0.01)


if __name__ == "__main__":
    rospy.init_node("test_physics")
    rostest.rosrun("mrs_sim_bridge", "walls_and_robots", TestPhysics, sys.argv)
