#!/usr/bin/env python3
"""rostest: `ros_clock`'s timer, rate and actionlib status timer on a simulated clock.

The test publishes `/clock` itself, 10 ms of simulated time per tick. It checks that a
timer calls back once per period at the right simulated times, that a rate loop keeps
its period, that the clock's sleepers are woken only when due (about 30 wake-ups in 100
ticks, where rospy wakes every sleeper at every tick), that a clock going back restarts
a timer instead of ending it, and that an action server's status moves onto the clock
at actionlib's frequency.
"""

import sys
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatusArray
from rosgraph_msgs.msg import Clock

from mrs_executor import ros_clock
from mrs_msgs.msg import NavigateAction

TICK = 10_000_000   # [ns of simulated time]


class TestRosClock(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pub = rospy.Publisher("/clock", Clock, queue_size=100)
        cls.now = 1_000_000_000     # [ns]
        deadline = time.monotonic() + 10.0
        while cls.pub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.01)
        cls.advance(0.1)
        cls.clock = ros_clock.sim_clock()

    @classmethod
    def advance(cls, seconds):
        """Publish ticks up to `seconds` of simulated time later, about 5x real time."""
        for _ in range(round(seconds * 1e9 / TICK)):
            cls.now += TICK
            cls.pub.publish(Clock(rospy.Time(nsecs=cls.now)))
            time.sleep(0.002)
        time.sleep(0.1)         # the last callbacks run

    def set_clock(self, t):
        type(self).now = round(t * 1e9)
        self.pub.publish(Clock(rospy.Time(nsecs=self.now)))
        time.sleep(0.1)

    def count_wakeups(self):
        woken = [0]
        tick = self.clock.wakeups.tick

        def counting(now):
            n = tick(now)
            woken[0] += n
            return n
        self.clock.wakeups.tick = counting
        return woken

    def rate_loop(self, hz, looped):
        """A thread sleeping on `ros_clock.Rate(hz)` that appends ROS time to `looped`
        at each wake-up; returns the function that stops it (a last tick wakes it)."""
        done = threading.Event()

        def loop():
            rate = ros_clock.Rate(hz)
            while not done.is_set():
                rate.sleep()
                looped.append(rospy.get_time())
        thread = threading.Thread(target=loop, daemon=True)
        thread.start()
        time.sleep(0.05)

        def stop():
            done.set()
            self.advance(0.1)
            thread.join(2.0)
        return stop

    def tearDown(self):
        self.clock.wakeups.__dict__.pop("tick", None)

    def test_1_timer_and_rate_wake_only_when_due(self):
        self.assertIsNotNone(self.clock, "no SimClock under /use_sim_time")
        fired, looped = [], []
        start = rospy.get_time()
        timer = ros_clock.timer(0.1, lambda event: fired.append(
            (rospy.get_time(), event.current_expected.to_sec())))
        stop = self.rate_loop(20.0, looped)
        woken = self.count_wakeups()
        self.advance(1.0)
        timer.shutdown()
        stop()
        # each call at its period, woken at the tick that reaches it (the test's clock
        # runs on meanwhile, so the callback may read a tick or two later)
        self.assertIn(len(fired), (10, 11), fired)
        for k, (t, expected) in enumerate(fired):
            self.assertAlmostEqual(expected, start + 0.1 * (k + 1), places=6)
            self.assertTrue(expected <= t < expected + 0.03, (t, expected))
        self.assertGreaterEqual(len(looped), 19)
        for k, t in enumerate(looped):
            deadline = start + 0.05 * (k + 1)
            self.assertTrue(deadline - 1e-6 <= t < deadline + 0.03, (k, t, looped))
        # 10 timer and 20 rate wake-ups in 100 ticks (rospy would wake both at each)
        self.assertTrue(28 <= woken[0] <= 34, woken[0])

    def test_2_a_clock_going_back_restarts_a_timer_and_a_rate(self):
        fired, looped = [], []
        timer = ros_clock.timer(0.1, lambda event: fired.append(rospy.get_time()))
        stop = self.rate_loop(20.0, looped)
        self.advance(0.35)
        self.assertEqual(len(fired), 3, fired)
        before = len(looped)
        self.set_clock(0.5)                 # a restarted simulator
        self.advance(0.25)
        timer.shutdown()
        stop()
        after = fired[3:]
        self.assertEqual(len(after), 2, fired)
        self.assertAlmostEqual(after[0], 0.6, places=5)
        self.assertAlmostEqual(after[1], 0.7, places=5)
        # the loop goes on from the new time at its period: 0.55, 0.60, ... (a wake-up
        # at the jump itself, 0.5, starts it over)
        again = [t for t in looped[before:] if t < 0.76]
        self.assertTrue(again and 0.5 - 1e-6 <= again[0] < 0.58, looped[before:])
        self.assertGreaterEqual(len(again), 5, looped[before:])
        gaps = [b - a for a, b in zip(again[1:], again[2:])]
        self.assertTrue(all(0.03 < g < 0.07 for g in gaps), again)

    def test_3_an_action_servers_status_moves_onto_the_clock(self):
        statuses = []
        rospy.Subscriber("/probe/status", GoalStatusArray,
                         lambda msg: statuses.append(msg.header.stamp.to_sec()))
        server = actionlib.SimpleActionServer("/probe", NavigateAction,
                                              execute_cb=lambda goal: None, auto_start=False)
        server.start()
        old = server.action_server.status_timer
        ros_clock.status_on_clock(server)
        self.assertIsInstance(server.action_server.status_timer, ros_clock.Timer)
        self.assertTrue(old._shutdown)
        deadline = time.monotonic() + 5.0
        while not statuses and time.monotonic() < deadline:
            self.advance(0.2)
        del statuses[:]
        self.advance(1.0)
        gaps = [b - a for a, b in zip(statuses, statuses[1:])]
        self.assertIn(len(statuses), (4, 5, 6), statuses)
        self.assertTrue(all(abs(g - 0.2) < 0.03 for g in gaps), gaps)


if __name__ == "__main__":
    rospy.init_node("test_ros_clock")
    rostest.rosrun("mrs_executor", "ros_clock", TestRosClock, sys.argv)
