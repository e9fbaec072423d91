#!/usr/bin/env python3
"""rostest: the navigator as a move_base, seen by standard clients: an actionlib MoveBase
client (feedback, SUCCEEDED at the pose on ground truth, ABORTED for a goal off the map,
PREEMPTED by a cancel, which stops the robot), a navigate goal preempted by a move_base
goal, rviz's move_base_simple/goal moving the robot (and bad ones ABORTED), make_plan, and
the costmap topic."""

import math
import sys
import threading
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseActionResult, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Odometry
from nav_msgs.srv import GetPlan, GetPlanRequest

from mrs_msgs.msg import NavigateAction, NavigateGoal

TIMEOUT = 120.0       # [s of ROS time] per goal


def stamped(x, y, yaw, frame="map"):
    msg = PoseStamped()
    msg.header.frame_id = frame
    msg.header.stamp = rospy.Time.now()
    msg.pose.position.x, msg.pose.position.y = x, y
    msg.pose.orientation.z, msg.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return msg


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class TestMoveBase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.truth = None
        cls.results = []
        rospy.Subscriber("/R1/ground_truth", Odometry, cls.on_truth, queue_size=1)
        rospy.Subscriber("/R1/move_base/result", MoveBaseActionResult, cls.on_result,
                         queue_size=10)
        cls.client = actionlib.SimpleActionClient("/R1/move_base", MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(120.0)), "no /R1/move_base server"
        cls.navigate = actionlib.SimpleActionClient("/R1/navigate", NavigateAction)
        assert cls.navigate.wait_for_server(rospy.Duration(60.0)), "no /R1/navigate server"
        cls.simple = rospy.Publisher("/R1/move_base_simple/goal", PoseStamped, queue_size=1)
        cls.tf = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf)
        # make_plan with no start frame plans from the robot's pose on tf: wait until the
        # localizer's first map -> R1/odom (and the first ground truth) are out
        assert cls.tf.can_transform("map", "R1/base_link", rospy.Time(0),
                                    rospy.Duration(60.0)), "no tf map -> R1/base_link"
        assert rospy.wait_for_message("/R1/ground_truth", Odometry, timeout=60.0)

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth = msg

    @classmethod
    def on_result(cls, msg):
        with cls.lock:
            cls.results.append(msg)

    def where(self):
        with self.lock:
            p = self.truth.pose.pose
        return p.position.x, p.position.y, yaw_of(p.orientation)

    def send(self, x, y, yaw, frame="map"):
        feedback = []
        goal = MoveBaseGoal(target_pose=stamped(x, y, yaw, frame))
        self.client.send_goal(goal, feedback_cb=feedback.append)
        return feedback

    # the tests run in name order; each starts where the previous one left the robot
    def test_1_costmap_and_make_plan(self):
        grid = rospy.wait_for_message("/map", OccupancyGrid, timeout=30.0)
        costmap = rospy.wait_for_message("/R1/move_base/global_costmap/costmap",
                                         OccupancyGrid, timeout=30.0)
        self.assertEqual((costmap.info.width, costmap.info.height),
                         (grid.info.width, grid.info.height))
        self.assertAlmostEqual(costmap.info.resolution, grid.info.resolution, places=6)
        self.assertEqual(costmap.header.frame_id, "map")
        values = set(costmap.data)
        self.assertTrue(values <= set(range(-1, 101)), sorted(values)[:5])
        walls = [i for i, v in enumerate(grid.data) if v > 50]
        self.assertTrue(all(costmap.data[i] == 100 for i in walls))
        self.assertIn(99, values)            # inscribed around the walls
        self.assertIn(0, values)             # free space

        rospy.wait_for_service("/R1/make_plan", timeout=30.0)
        make_plan = rospy.ServiceProxy("/R1/make_plan", GetPlan)
        here = self.where()
        request = GetPlanRequest(goal=stamped(6.0, 7.0, 0.0), tolerance=0.0)  # start: the robot
        plan = make_plan(request).plan
        self.assertGreater(len(plan.poses), 1)
        first, last = plan.poses[0].pose.position, plan.poses[-1].pose.position
        self.assertLess(math.hypot(first.x - here[0], first.y - here[1]), 0.3)
        self.assertAlmostEqual(last.x, 6.0, places=6)
        self.assertAlmostEqual(last.y, 7.0, places=6)
        rospy.wait_for_service("/R1/move_base/make_plan", timeout=30.0)   # move_base's name
        make_plan = rospy.ServiceProxy("/R1/move_base/make_plan", GetPlan)
        wall = GetPlanRequest(start=stamped(2.0, 2.0, 0.0), goal=stamped(0.02, 5.0, 0.0))
        self.assertEqual(len(make_plan(wall).plan.poses), 0)     # a goal in the outer wall
        wall.tolerance = 0.6
        near = make_plan(wall).plan.poses
        self.assertGreater(len(near), 1)
        end = near[-1].pose.position
        self.assertLessEqual(math.hypot(end.x - 0.02, end.y - 5.0), 0.6 + 1e-6)

    def test_2_goal_off_the_map_is_aborted(self):
        self.send(-5.0, -5.0, 0.0)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        text = self.client.get_goal_status_text()
        self.assertIn("invalid goal", text)
        self.assertIn("outside the map", text)

    def test_3_goal_reached_with_feedback(self):
        feedback = self.send(6.0, 7.0, math.pi / 2)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(TIMEOUT)))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED,
                         self.client.get_goal_status_text())
        x, y, yaw = self.where()
        rospy.loginfo("move_base goal (6.0, 7.0, 1.57): ground truth (%.3f, %.3f, %.3f), "
                      "%d feedback messages", x, y, yaw, len(feedback))
        self.assertLess(math.hypot(x - 6.0, y - 7.0), 0.15, (x, y))
        self.assertLess(abs(math.remainder(yaw - math.pi / 2, 2 * math.pi)), 0.25, yaw)
        self.assertGreater(len(feedback), 5)
        self.assertEqual(feedback[-1].base_position.header.frame_id, "map")
        self.assertLess(math.hypot(feedback[-1].base_position.pose.position.x - x,
                                   feedback[-1].base_position.pose.position.y - y), 0.5)

    def test_4_navigate_preempted_by_move_base_then_cancel_stops(self):
        self.navigate.send_goal(NavigateGoal(region="Gate"))
        rospy.sleep(2.0)
        self.assertEqual(self.navigate.get_state(), GoalStatus.ACTIVE)
        start = self.where()
        self.send(2.0, 2.0, 0.0)
        self.assertTrue(self.navigate.wait_for_result(rospy.Duration(10.0)))
        self.assertEqual(self.navigate.get_state(), GoalStatus.PREEMPTED)
        deadline = rospy.get_time() + 30.0    # it turns round, then drives
        moved = 0.0
        while rospy.get_time() < deadline and moved < 0.5:
            rospy.sleep(0.2)
            moving = self.where()
            moved = math.hypot(moving[0] - start[0], moving[1] - start[1])
        taken = rospy.get_time() - deadline + 30.0
        rospy.loginfo("move_base goal (2.0, 2.0) after the navigate goal: from (%.2f, %.2f) "
                      "to (%.2f, %.2f) in %.1f s", start[0], start[1], moving[0], moving[1], taken)
        self.assertGreater(moved, 0.5, "the move_base goal does not drive the robot")
        self.assertEqual(self.client.get_state(), GoalStatus.ACTIVE)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        rospy.sleep(1.0)                      # decelerate
        a = self.where()
        rospy.sleep(2.0)
        b = self.where()
        self.assertLess(math.hypot(b[0] - a[0], b[1] - a[1]), 0.02, (a, b))

    def test_5_move_base_simple_goal_moves_the_robot(self):
        with self.lock:
            before = len(self.results)
        start = self.where()
        # as rviz sends it with R1/odom as its fixed frame: (5.0, 2.0, 0) of the map in
        # R1/odom, which the navigator takes back to the map through tf
        t = self.tf.lookup_transform("map", "R1/odom", rospy.Time(0), rospy.Duration(5.0))
        ox, oy, oyaw = t.transform.translation.x, t.transform.translation.y, \
            yaw_of(t.transform.rotation)
        dx, dy = 5.0 - ox, 2.0 - oy
        c, s = math.cos(oyaw), math.sin(oyaw)
        goal = stamped(c * dx + s * dy, -s * dx + c * dy, -oyaw, "R1/odom")
        rospy.loginfo("move_base_simple/goal in R1/odom: (%.3f, %.3f, %.3f)",
                      goal.pose.position.x, goal.pose.position.y, -oyaw)
        deadline = rospy.get_time() + TIMEOUT
        self.simple.publish(goal)
        done = None
        while rospy.get_time() < deadline and done is None:
            rospy.sleep(0.2)
            with self.lock:
                done = next((r for r in self.results[before:]
                             if r.status.status != GoalStatus.PREEMPTED), None)
        self.assertIsNotNone(done, "no move_base result for the move_base_simple goal")
        self.assertEqual(done.status.status, GoalStatus.SUCCEEDED, done.status.text)
        x, y, _ = self.where()
        rospy.loginfo("move_base_simple/goal (5.0, 2.0): from (%.2f, %.2f) to ground truth "
                      "(%.3f, %.3f)", start[0], start[1], x, y)
        self.assertGreater(math.hypot(x - start[0], y - start[1]), 1.0)
        self.assertLess(math.hypot(x - 5.0, y - 2.0), 0.15, (x, y))

    def test_6_bad_simple_goals_are_aborted_not_a_crash(self):
        start = self.where()
        nan = stamped(float("nan"), 2.0, 0.0)
        zero = stamped(3.0, 3.0, 0.0)
        zero.pose.orientation.w = 0.0           # a zero quaternion, as move_base rejects
        for goal, text in ((nan, "not finite"), (zero, "zero quaternion")):
            with self.lock:
                before = len(self.results)
            self.simple.publish(goal)
            deadline = rospy.get_time() + 20.0
            got = []
            while rospy.get_time() < deadline and not got:
                rospy.sleep(0.1)
                with self.lock:
                    got = [r.status for r in self.results[before:]]
            self.assertEqual([g.status for g in got], [GoalStatus.ABORTED], got)
            self.assertIn(text, got[0].text)
        x, y, _ = self.where()
        self.assertLess(math.hypot(x - start[0], y - start[1]), 0.02)
        self.assertTrue(self.client.wait_for_server(rospy.Duration(5.0)))   # still serving

if __name__ == "__main__":
    rospy.init_node("test_move_base")
    rostest.rosrun("mrs_mission", "move_base", TestMoveBase, sys.argv)
