#!/usr/bin/env python3
"""rostest: `ros_clock.follow_tf`, a process's simulated time from a robot's odometry.

The test node follows `R1/base_link`'s transforms on `/R1/tf` and publishes on that topic
itself (the odometry every 20 ms of simulated time, as the simulator bridge does at 50 Hz,
and a localizer's `map -> R1/odom` stamped ahead of it) and on `/clock`. It checks that
rospy's `/clock` subscription is gone (on the master too), that ROS time is the latest
odometry stamp and nothing else (not `/clock`, not the other transforms), that the
transform is in the tf buffer when time reaches it, that a 0.1-s timer calls back at its
period on that time, and that a second source for the process is refused.
"""

import sys
import time
import unittest

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import TransformStamped
from rosgraph_msgs.msg import Clock
from tf2_msgs.msg import TFMessage

from mrs_executor import ros_clock
from mrs_executor.ros_nav_common import shared_tf_buffer

TICK = 20_000_000   # [ns of simulated time]: odometry at 50 Hz


def transform(parent, child, stamp_ns):
    msg = TransformStamped()
    msg.header.stamp = rospy.Time(nsecs=stamp_ns)
    msg.header.frame_id = parent
    msg.child_frame_id = child
    msg.transform.rotation.w = 1.0
    return msg


def wait_for(condition, timeout=5.0):
    deadline = time.monotonic() + timeout
    while not condition() and time.monotonic() < deadline:
        time.sleep(0.01)
    return condition()


class TestRosClockTf(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.buffer = shared_tf_buffer("/R1/tf")
        cls.following = ros_clock.follow_tf("/R1/tf", "R1/base_link")
        cls.tf = rospy.Publisher("/R1/tf", TFMessage, queue_size=100)
        cls.clock = rospy.Publisher("/clock", Clock, queue_size=100)
        wait_for(lambda: cls.tf.get_num_connections() > 0)
        cls.now = 1_000_000_000     # [ns]

    @classmethod
    def odometry(cls, seconds):
        """Publish R1's odometry every TICK up to `seconds` of simulated time later."""
        for _ in range(round(seconds * 1e9 / TICK)):
            cls.now += TICK
            cls.tf.publish(TFMessage([transform("R1/odom", "R1/base_link", cls.now)]))
            time.sleep(0.004)
        time.sleep(0.1)         # the last callbacks run

    def test_1_no_clock_subscription(self):
        from rospy.impl import simtime
        self.assertTrue(self.following)
        self.assertIsNone(simtime._clock_sub)
        _, subscribers, _ = rosgraph.Master(rospy.get_name()).getSystemState()
        self.assertNotIn(rospy.get_name(), dict(subscribers).get("/clock", []))
        self.assertIn(rospy.get_name(), dict(subscribers).get("/R1/tf", []))

    def test_2_time_is_the_odometry_stamp_only(self):
        self.odometry(0.1)
        self.assertEqual(rospy.Time.now().to_nsec(), self.now)
        # the transform of that stamp is in the buffer by then
        self.assertTrue(self.buffer.can_transform("R1/odom", "R1/base_link", rospy.Time.now()))
        before = self.now
        self.clock.publish(Clock(rospy.Time(nsecs=before + 5_000_000_000)))
        # a localizer's transform, stamped ahead (amcl's transform_tolerance), and another
        # robot's odometry on the same message
        self.tf.publish(TFMessage([transform("map", "R1/odom", before + 100_000_000),
                                   transform("R2/odom", "R2/base_link", before + 7 * TICK)]))
        time.sleep(0.3)
        self.assertEqual(rospy.Time.now().to_nsec(), before)
        # several of R1's transforms in one message: the latest counts
        type(self).now += 3 * TICK
        self.tf.publish(TFMessage([transform("R1/odom", "R1/base_link", self.now - TICK),
                                   transform("R1/odom", "R1/base_link", self.now)]))
        self.assertTrue(wait_for(lambda: rospy.Time.now().to_nsec() == self.now),
                        rospy.Time.now().to_nsec())

    def test_3_a_timer_runs_on_that_time(self):
        fired = []
        start = rospy.Time.now().to_nsec()
        timer = ros_clock.timer(0.1, lambda event: fired.append(
            (rospy.Time.now().to_nsec(), event.current_expected.to_nsec())))
        time.sleep(0.05)
        self.odometry(1.0)
        timer.shutdown()
        self.assertIn(len(fired), (9, 10), fired)
        for k, (t, expected) in enumerate(fired):
            self.assertEqual(expected, start + 100_000_000 * (k + 1))
            self.assertTrue(expected <= t < expected + 2 * TICK, (t, expected))

    def test_4_one_source_per_process(self):
        self.assertTrue(ros_clock.follow_tf("/R1/tf", "/R1/base_link"))    # the same again
        with self.assertRaisesRegex(ValueError, "already takes its time from R1/base_link"):
            ros_clock.follow_tf("/R1/tf", "R2/base_link")
        with self.assertRaisesRegex(ValueError, "on /R1/tf, not R1/base_link on /tf"):
            ros_clock.follow_tf("/tf", "R1/base_link")


if __name__ == "__main__":
    rospy.init_node("test_ros_clock_tf")
    rostest.rosrun("mrs_executor", "ros_clock_tf", TestRosClockTf, sys.argv)
